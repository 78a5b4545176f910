"""The freely cooling linear cascade in d = 2, 3 collapses onto phi_d of cutoff_d (issue 15 item 1).

References: phi_d is the verified solution of the cut-off equation
(cascade_theory.cooling.cutoff_d, an
independent method: Chebyshev collocation, checked by its residual); Haff's law in phi_d's
normalisation is V^-lam = c lam (t + t0) with c lam = 2^-lam <mu^(lam/2)> (cutoff_d docstring),
<mu^(lam/2)> = 1/2 for 3D hard spheres and 2/pi for 2D (Eq. (g): Beta(1/2, (d-1)/2) moments).
"""

from __future__ import annotations

import math

import pytest

from cascade_theory.claims.sec8_outlook import COOLING_RUNS
from cascade_theory.core.params import ParameterError
from cascade_theory.sim import cascade
from cascade_theory.sim.scene import load_scene, scene_from_dict

# <mu^(lam/2)> over Eq. (g), closed form:
# Gamma((lam+1)/2) Gamma(d/2) / (Gamma(1/2) Gamma((d+lam)/2))
MEAN_RATE = {
    (2, 1): 2 / math.pi,
    (3, 1): 0.5,
    (3, 0.5): math.gamma(0.75) * math.gamma(1.5) / (math.gamma(0.5) * math.gamma(1.75)),
}


def _cooling(d, lam, lines, **extra):
    data = {
        "scene": {
            "engine": "cascade",
            "d": d,
            "lam": lam,
            "lines": lines,
            "v_min": 1e-9,
            "duration": 1000.0,
        },
        "effects": {"switch_off": {"at": 1.0}},
        "observe": {"cutoff": True, "snapshots": [200.0, 400.0, 600.0]},
    }
    data.update(extra)
    return scene_from_dict(data)


@pytest.mark.slow
def test_3d_collapse_onto_phi_d():
    """A smaller run than the scene's: the collapse holds, and the 1D shape fits worse."""
    res = cascade.run(_cooling(3, 1, 60000))
    assert res["collapse_max_deviation"] <= 0.05
    assert res["collapse_max_deviation_phi_1"] > res["collapse_max_deviation"]
    assert res["phi_normalisation"] == "lam c / <mu^(lam/2)> = 2^-lam"


@pytest.mark.slow
def test_haff_slope_is_c_lam():
    """V^-lam grows like 2^-lam <mu^(lam/2)> t; a 10% error in c would be 20 times the tolerance."""
    res = cascade.run(_cooling(2, 1, 60000))
    fit = res["haff_fit"]
    assert math.isclose(fit["a_theory"], 2**-1 * MEAN_RATE[(2, 1)], rel_tol=1e-12)
    assert abs(fit["a"] / fit["a_theory"] - 1) < 0.02


@pytest.mark.slow
@pytest.mark.parametrize("run", COOLING_RUNS, ids=[r[0] for r in COOLING_RUNS])
def test_recorded_cooling_runs_are_reproduced(run):
    """The ledger's recorded numbers (claims/sec8_outlook.py) come from the built-in scenes.

    Power: the 1D shape, matched at its own half-point, misses by 1.5 (2D) or 2 (3D) times as
    much as phi_d, and Haff's slope is within 1% of c lam.
    """
    name, d, lam, dev, dev1, haff, tail = run
    scene = load_scene(name)
    assert (scene.d, scene.lam, scene.typical_seconds is not None) == (d, lam, True)
    res = cascade.run(scene)
    assert round(res["collapse_max_deviation"], 4) == dev <= 0.05  # issue 15 acceptance
    assert round(res["collapse_max_deviation_phi_1"], 4) == dev1 > (1.5 if d == 2 else 2) * dev
    assert abs(haff) < 0.01
    assert round(res["haff_fit"]["a_relative_error"], 4) == haff
    assert round(res["tail_log_deviation"], 2) == tail
    assert math.isclose(res["haff_fit"]["a_theory"], 2**-lam * MEAN_RATE[(d, lam)], rel_tol=1e-12)


def test_cooling_beyond_three_dimensions_refused():
    with pytest.raises(ParameterError, match=r"^scene.d = 4"):
        cascade.run(_cooling(4, 1, 100))


def test_cooling_needs_the_papers_model():
    scene = _cooling(3, 1, 100, collision={"restitution": "uniform:0:0.5"})
    with pytest.raises(ParameterError, match=r"^collision = "):
        cascade.run(scene)


def test_one_dimension_unchanged():
    """d = 1 keeps the 1D phi of cutoff.py (no phi_1 contrast, no Haff fit key)."""
    res = cascade.run(_cooling(1, 1, 5000))
    assert "haff_fit" not in res and "collapse_max_deviation_phi_1" not in res
    assert res["cutoff_fit"]["A_theory"] == 2.0
