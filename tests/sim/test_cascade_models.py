"""The cascade simulation of each new collision model measures sigma independently.

The engine is :func:`cascade_theory.sim.cascade.run_cascade` (weighted
branching walk, dwell ``1/(m v^lam)``, batch-means interval), on a small scene
object whose ``collision`` is the model: the engine uses only the model's event
sampler (``sample_stretches``) and rate (``mean_rate``).
The only theory it uses is the model's event law; sigma comes from the slope
of the measured speed histogram, so agreement with the root of Eq. (root) is a
check of the derivation by an independent method.
"""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from cascade_theory import sigma
from cascade_theory.collision import (
    AngleModel,
    BetaLaw,
    FunctionAngleLaw,
    PowerAngleLaw,
    RandomRestitutionModel,
    SoftPotentialModel,
    UniformLaw,
)
from cascade_theory.sim.cascade import run_cascade


def cascade_sigma(model, *, lines=50000, batches=10, v_min=1e-4, seed=1) -> dict:
    """Tail exponent measured by ``run_cascade`` on a scene whose collision model is ``model``."""
    scene = SimpleNamespace(
        collision=model,
        d=float(model.d),
        source=1.0,
        v_min=v_min,
        seed=seed,
        lines=lines,
        batches=batches,
        observe={"tail_exponent": True},
    )
    return run_cascade(scene)


def check_against_theory(model, **kw) -> None:
    exact = float(sigma(model, digits=20))
    res = cascade_sigma(model, **kw)
    lo, hi = res["sigma_ci"]
    assert lo <= exact <= hi, (model, exact, res["sigma_estimate"], (lo, hi))
    assert abs(res["sigma_estimate"] - exact) <= 0.003 * exact, (model, exact, res)


HEAD_ON = FunctionAngleLaw(lambda mu: 1 + 3 * mu, lambda mu: 1 + 3 * mu, 4.0, "1 + 3 mu")


@pytest.mark.slow
@pytest.mark.parametrize(
    "model",
    [
        RandomRestitutionModel(3, 1, UniformLaw(0, "0.8")),
        RandomRestitutionModel(2, 0, UniformLaw("0.2", "0.6")),
        RandomRestitutionModel(3, 0, BetaLaw(2, 3)),
        RandomRestitutionModel(2, 1, BetaLaw("0.5", "0.5")),
    ],
    ids=repr,
)
def test_random_restitution_cascade(model):
    check_against_theory(model)


@pytest.mark.parametrize(
    "model",
    [
        AngleModel(3, 1, 0, PowerAngleLaw(2)),
        AngleModel(2, 0, "0.5", PowerAngleLaw("-0.25")),
        pytest.param(AngleModel(3, 0, 0, HEAD_ON), marks=pytest.mark.slow),
    ],
    ids=repr,
)
def test_angle_law_cascade(model):
    check_against_theory(model)


@pytest.mark.parametrize(
    "model",
    [
        SoftPotentialModel(3, "-0.5", 0),
        SoftPotentialModel(2, "-0.25", "0.5"),
        SoftPotentialModel(3, "-0.75", "0.3"),
    ],
    ids=repr,
)
def test_soft_potential_cascade(model):
    check_against_theory(model)


def test_cascade_has_power():
    """A model with r off by 10% (0.5 -> 0.55) is rejected by the same check."""
    model = SoftPotentialModel(2, "-0.25", "0.5")
    wrong = float(sigma(SoftPotentialModel(2, "-0.25", "0.55"), digits=20))
    res = cascade_sigma(model)
    lo, hi = res["sigma_ci"]
    assert not lo <= wrong <= hi or abs(res["sigma_estimate"] - wrong) > 0.003 * wrong
