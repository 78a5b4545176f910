"""The conformance battery: what every collision model must deliver at every door (issue 25).

``battery(model)`` lists the checks; each is a function of the model alone, so a
new model (or a law registered with one :func:`cascade_theory.register_law` call)
gets the whole battery from one line, as emcee's moves do.  A model that declares
a capability it lacks fails: ``certifiable`` without a working Arb root function,
an engine in ``engines`` whose kernel view or run fails, a text form that does not
read back.

Independent references: the model's quadrature of Eq. (root) over its events
(:meth:`~cascade_theory.collision.CollisionModel.root_function_quad`, a different
formula from its closed form), the bounds of Sec. V (``G(1) >= 0 >= G(2)``, proved
for every family in its module docstring), mpmath at twice the precision for the
Arb enclosure, the paper's model at degenerate parameters, and a seeded cascade run
whose 99.9% interval (Student t over batches, plus the window systematic) must cover
sigma.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import pytest
from scipy.stats import t as student_t

import cascade_theory as ct
from cascade_theory.collision import is_law_text, parse_model
from cascade_theory.sim.run import simulate
from cascade_theory.sim.scene import scene_from_dict

__all__ = ["CHECKS", "battery", "scene_of"]


def _needs_exponent(model) -> None:
    if not model.has_exponent:
        pytest.skip(f"the {model.name} model has no exponent (velocity-dependent r)")


def check_root_function(model) -> None:
    """The model's fastest root function agrees with its quadrature of Eq. (root).

    At one generic ``s``, to 12 digits (two distinct formulas agreeing there by accident is
    not a risk; a wrong Gamma argument or weight moves G by percents at every s).
    """
    _needs_exponent(model)
    s = "1.37"
    fast = model.root_function_mp(s, 15)
    quad = model.root_function_quad(s, 15)  # nested quadratures: their cost grows with digits
    assert abs(fast - quad) < mpmath.mpf(10) ** -12, (model, s, fast, quad)


def check_bounds(model) -> None:
    """``d + 1 + lam <= sigma <= d + 2 + lam``: ``G(1) >= 0 >= G(2)`` and the root between."""
    _needs_exponent(model)
    low = Fraction(model.d) + 1 + Fraction(model.lam)
    low = mpmath.mpf(low.numerator) / low.denominator
    value = ct.sigma(model, digits=20)
    assert low <= value <= low + 1, (model, value)
    assert model.root_function_quad(1, 15) >= -(mpmath.mpf(10) ** -13)
    assert model.root_function_quad(2, 15) <= mpmath.mpf(10) ** -13


def check_certificate(model) -> None:
    """A certifiable model's enclosure contains sigma; its certified digits are the rounding."""
    _needs_exponent(model)
    if not model.certifiable:
        with pytest.raises(NotImplementedError):
            ct.sigma_enclosure(model, digits=10)
        return
    enc = ct.sigma_enclosure(model, digits=15)
    reference = ct.sigma(model, digits=30)  # mpmath, twice the precision
    assert enc.contains(reference), (model, enc, reference)
    assert enc.rel_width < mpmath.mpf(10) ** -14
    text, _ = ct.sigma_certified_digits(model, digits=12)
    assert text == mpmath.nstr(reference, 12, strip_zeros=False)


def check_reduction(model) -> None:
    """Where the model is the paper's (degenerate parameters), sigma is the paper's."""
    reduced = model.paper_reduction()
    if reduced is None:
        pytest.skip(f"{model.text()} is not the paper's model at these parameters")
    assert reduced.paper_reduction() is reduced
    diff = ct.sigma(model, digits=25) - ct.sigma(reduced, digits=25)
    assert abs(diff) < mpmath.mpf(10) ** -23, (model, reduced)


def check_text(model) -> None:
    """The text form reads back to the same model, at every door that reads text."""
    text = model.text()
    again = parse_model(text)
    assert again.text() == text and again.as_dict() == model.as_dict()
    data = scene_of(model, "cascade")
    from_scene = scene_from_dict(data).collision
    assert from_scene.as_dict() == model.as_dict()


def scene_of(model, engine: str, **scene) -> dict:
    """A scene dictionary that runs ``model`` on ``engine`` (its ``[collision]`` table)."""
    options = model.options()
    table: dict = {}
    r = options["r"]
    if is_law_text(r):
        table["restitution"], r = r, "0"
    if "angle" in options:
        table["angle_law"] = options["angle"]
    for key in ("masses", "fractions", "radii"):
        if key in options:
            table[key] = options[key].split(",")
    d = Fraction(options["d"])
    base = {
        "name": "conformance",
        "engine": engine,
        "d": int(d) if d.denominator == 1 else float(d),
        "lam": float(Fraction(options["lam"])),
        "r": r,
        "seed": 7,
    }
    data = {"scene": base | scene, "observe": {"tail_exponent": True}}
    if table:
        data["collision"] = table
    return data


def interval_999(res: dict, batches: int) -> tuple[float, float]:
    """The batch estimator's 99.9% interval: t(0.9995, batches - 1) SEs plus the systematic."""
    half = student_t.ppf(0.9995, batches - 1) * res["sigma_sem"]
    half += res.get("sigma_window_systematic") or 0.0
    return res["sigma_estimate"] - half, res["sigma_estimate"] + half


def check_engines(model) -> None:
    """Every engine the model names runs it; a quick run's 99.9% interval covers sigma."""
    assert model.engines, model
    for engine in sorted(model.engines):
        model.kernel(engine)  # the view exists (a declared engine must give it)
    if "cascade" not in model.engines:
        return
    batches = 10
    data = scene_of(model, "cascade", lines=4000, batches=batches, v_min=1e-6)
    res = simulate(scene_from_dict(data))
    if not model.has_exponent:  # a velocity-dependent r: local slopes, no single exponent
        assert res["local_slopes"] and all(
            math.isfinite(row["slope"]) for row in res["local_slopes"]
        )
        return
    lo, hi = interval_999(res, batches)
    exact = float(ct.sigma(model, digits=15))
    assert lo <= exact <= hi, (model.text(), lo, exact, hi)


CHECKS = {
    "root function vs quadrature": check_root_function,
    "sigma inside the bounds": check_bounds,
    "enclosure and certified digits": check_certificate,
    "reduction to the paper's model": check_reduction,
    "text round trip": check_text,
    "engines": check_engines,
}


def battery(model) -> None:
    """Run every check of the battery on ``model`` (skipped checks say why)."""
    for name, check in CHECKS.items():
        try:
            check(model)
        except pytest.skip.Exception:
            continue
        except AssertionError as exc:
            raise AssertionError(f"{name}: {exc}") from exc
