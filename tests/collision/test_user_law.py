"""A new restitution law, defined and registered here with one call, through every door.

The law: ``r`` on ``[lo, hi]`` with the ramp density ``2 (r - lo)/(hi - lo)^2``, spelled
``ramp:LO:HI``.  Nothing else in the package knows it: ``ct.sigma``, ``sigma --certified``
on the command line, a table, a cost prediction, a cascade scene and the whole conformance
battery take it from :func:`cascade_theory.register_law` alone (issue 25).

Reference: Eq. (root) integrated by an independent quadrature (tests/collision/quadrature.py
``root_by_quadrature``: mpmath over Eq. (g)) at 24 Gauss-Legendre nodes in ``r`` weighted
by the ramp density, not the package's solver.
"""

from fractions import Fraction

import flint
import mpmath
import numpy as np
import pytest

import cascade_theory as ct
from cascade_theory.collision import RandomRestitutionModel, unregister_law
from cascade_theory.core.params import exact
from cascade_theory.core.precision import to_arb, to_mpf
from tests.collision.conformance import battery, interval_999, scene_of
from tests.collision.quadrature import gauss_legendre_nodes, root_by_quadrature


class RampLaw:
    """``r`` on ``[lo, hi]`` (``hi < 1``) with density ``2 (r - lo)/(hi - lo)^2``."""

    def __init__(self, lo, hi):
        self.lo, self.hi = exact(lo, "lo"), exact(hi, "hi")
        if not 0 <= self.lo < self.hi < 1:
            raise ct.ParameterError("hi", hi, f"lo < hi < 1 with lo = {lo} >= 0")
        self.p_min = (1 - self.hi) / 2

    def text(self):
        return f"ramp:{self.lo}:{self.hi}"

    def as_dict(self):
        return {"law": "ramp", "lo": str(self.lo), "hi": str(self.hi)}

    def model(self, d, lam):
        return RandomRestitutionModel(d, lam, self)

    def expect_mp(self, g):
        lo, hi = to_mpf(self.lo), to_mpf(self.hi)
        return mpmath.quad(lambda r: g(r) * 2 * (r - lo), [lo, hi]) / (hi - lo) ** 2

    def mean_q_power_mp(self, s):
        return self.expect_mp(lambda r: ((1 + r) / 2) ** s)

    def expect_arb(self, g):
        lo, hi = to_arb(self.lo), to_arb(self.hi)
        value = flint.acb.integral(lambda r, an: g(r, an) * 2 * (r - lo), lo, hi)
        return value.real / (hi - lo) ** 2

    def mean_q_power_arb(self, s):
        return self.expect_arb(lambda r, an: ((1 + r) / 2).pow(s, analytic=an))

    def sample(self, rng, n):
        return float(self.lo) + float(self.hi - self.lo) * np.sqrt(rng.random(n))


@pytest.fixture
def ramp():
    ct.register_law("ramp", RampLaw)  # the one call
    yield "ramp:0.2:0.6"
    unregister_law("ramp")


def reference(d, lam):
    """sigma of the ramp law by the independent quadrature of Eq. (root)."""
    lo, hi = Fraction(1, 5), Fraction(3, 5)
    nodes = []
    for r, w in gauss_legendre_nodes("0.2", "0.6"):
        density = 2 * (r - to_mpf(lo)) / to_mpf(hi - lo)  # times (hi - lo): w sums to 1
        nodes.append((r, w * density))
    return root_by_quadrature(d, lam, nodes, guess=d + lam + 1.5, dps=20)


@pytest.mark.slow
def test_sigma_of_the_registered_law(ramp):
    value = ct.sigma(3, 1, ramp, digits=15)
    assert abs(value - reference(3, 1)) < 1e-9
    # the law lies between its ends: sigma grows with r (Sec. V: 5.23 at r = 0, 5.44 at 1/2)
    assert ct.sigma(3, 1, "0.2", digits=15) < value < ct.sigma(3, 1, "0.6", digits=15)


@pytest.mark.slow
def test_cli_certifies_the_registered_law(cli, ramp):
    # in this process: the law is registered here, not in a fresh interpreter
    result = cli.call(
        "sigma", "--d", "3", "--lam", "1", "--r", ramp, "--certified", "--digits", "12"
    )
    out = result.stdout
    assert result.returncode == 0
    line = next(x for x in out.splitlines() if x.startswith("certified:"))
    lower, _, upper = line.split("certified: ")[1].split("  (")[0].partition(" <= sigma <= ")
    assert mpmath.mpf(lower) <= reference(3, 1) <= mpmath.mpf(upper)


@pytest.mark.slow
def test_table_of_the_registered_law(ramp):
    t = ct.model_table([f"d={d} lam=1 r={ramp}" for d in (2, 3)], digits=10, workers=1)
    assert t.headers == ("d", "lam", "lo", "hi", "sigma")
    assert abs(mpmath.mpf(t.rows[1][-1]) - reference(3, 1)) < 1e-9


def test_cost_prediction_of_the_registered_law(ramp):
    from cascade_theory.cost.prediction import predict_seconds

    model = ct.parse_model(f"d=3 lam=1 r={ramp}")
    seconds = predict_seconds("sigma", digits=15, model=model)
    assert 0 < seconds < 600


@pytest.mark.slow
def test_cascade_scene_of_the_registered_law(ramp):
    from cascade_theory.sim.run import simulate
    from cascade_theory.sim.scene import scene_from_dict

    model = ct.parse_model(f"d=3 lam=1 r={ramp}")
    data = scene_of(model, "cascade", lines=4000, batches=10, v_min=1e-6)
    assert data["collision"] == {"restitution": "ramp:1/5:3/5"}
    res = simulate(scene_from_dict(data))
    lo, hi = interval_999(res, 10)
    assert lo <= float(reference(3, 1)) <= hi


@pytest.mark.slow
def test_the_registered_law_passes_the_battery(ramp):
    battery(ct.parse_model(f"d=3 lam=1 r={ramp}"))
