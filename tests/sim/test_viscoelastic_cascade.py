"""Velocity-dependent restitution in the cascade (issue 14, model 5): the engine's speed-aware
sampler, the local slope of the tail and the adiabatic guess sigma(d, lam, r(v)).

References: the elastic limit r = 1 has alpha^2 + beta^2 = 1 for every event (Eq. (sp) with
p = 0), so s = 2 is the root of Eq. (root) and sigma = d + 2 + lam exactly; a constant law is the
paper's model, whose sigma is Eq. (main).
"""

from __future__ import annotations

import numpy as np
import pytest

from cascade_theory import sigma
from cascade_theory.collision import PaperModel, parse_restitution
from cascade_theory.collision.restitution import (
    ViscoelasticLaw,
    ViscoelasticModel,
    restitution_model,
)
from cascade_theory.core.params import ParameterError
from cascade_theory.sim import cascade
from cascade_theory.sim.scene import Scene, load_scene, scene_from_dict
from tests.collision.laws import ConstantLaw


def _scene(d=3, lines=20000, batches=10, v_min=1e-6, law="viscoelastic:0.9:0"):
    sc = {"engine": "cascade", "d": d, "lam": 1, "lines": lines, "batches": batches, "v_min": v_min}
    return scene_from_dict(
        {"scene": sc, "collision": {"restitution": law}, "observe": {"tail_exponent": True}}
    )


def _run_with(model, monkeypatch, **kw):
    """Run the cascade engine on a collision model that no scene table names."""
    scene = _scene(**kw)
    monkeypatch.setattr(Scene, "collision", property(lambda self: model))
    return cascade.run_cascade(scene)


@pytest.mark.slow
def test_constant_law_is_the_paper_cascade_bit_for_bit(monkeypatch):
    """Same random numbers, same events: the histograms agree to the last bit."""
    paper = _run_with(PaperModel(3, 1, "0.5"), monkeypatch, v_min=1e-5)
    visco = _run_with(ViscoelasticModel(3, 1, ConstantLaw("0.5")), monkeypatch, v_min=1e-5)
    assert visco["histogram"] == paper["histogram"]
    assert visco["sigma_estimate"] == paper["sigma_estimate"]
    # the adiabatic guess of a constant law is Eq. (main) in every window
    exact = float(sigma(3, 1, "0.5", digits=10))
    assert all(abs(row["adiabatic"] - exact) < 1e-7 for row in visco["local_slopes"])
    assert "local_slopes" not in paper


def test_speed_blind_models_sample_as_before():
    """The default sample_stretches_at draws exactly what sample_stretches draws."""
    m = PaperModel(2, "0.5", "0.3")
    a1, b1 = m.sample_stretches_at(np.random.default_rng(3), np.linspace(0.1, 1, 50))
    a2, b2 = m.sample_stretches(np.random.default_rng(3), 50)
    assert np.array_equal(a1, a2) and np.array_equal(b1, b2)


@pytest.mark.slow
def test_elastic_law_c1_zero_gives_d_plus_2_plus_lam():
    """C1 = C2 = 0: r = 1, sigma = d + 2 + lam = 6 (closed form above), measured and guessed."""
    res = cascade.run_cascade(_scene(law="viscoelastic:0:0", lines=40000))
    lo, hi = res["sigma_ci_stat"]
    assert lo <= 6 <= hi
    assert float(sigma(3, 1, "0.9", digits=10)) < lo  # power: r = 0.9 fixed is outside
    for row in res["local_slopes"]:
        assert row["ci"][0] <= 6 <= row["ci"][1] or abs(row["slope"] - 6) < 3 * row["sem"]
        assert abs(row["adiabatic"] - 6) < 1e-7


@pytest.mark.slow
def test_shifted_law_moves_the_measured_slope():
    """C1 = 0.9 against C1 = 0.45 (r(v) shifted towards 1): every window's slope rises.

    Each shift is larger than 4 combined standard errors and has the sign of the shift of
    the adiabatic guess and between 0.4 and 1.6 times its size (the measured slope lags the
    guess, docs/models.md, so the shifts are not equal).
    """
    strong = cascade.run_cascade(_scene(law="viscoelastic:0.9:0", lines=40000))
    weak = cascade.run_cascade(_scene(law="viscoelastic:0.45:0", lines=40000))
    for a, b in zip(strong["local_slopes"], weak["local_slopes"], strict=True):
        shift = b["slope"] - a["slope"]
        assert shift > 4 * np.hypot(a["sem"], b["sem"])
        predicted = b["adiabatic"] - a["adiabatic"]
        assert 0.4 * predicted < shift < 1.6 * predicted


def test_viscoelastic_law_is_read_from_a_scene():
    m = _scene().collision
    assert isinstance(m, ViscoelasticModel) and m.law == ViscoelasticLaw("0.9", 0)
    assert restitution_model(3, 1, parse_restitution("viscoelastic:0.9:0.1")).name == "viscoelastic"


def test_no_exponent_for_a_velocity_dependent_law():
    m = ViscoelasticModel(3, 1, ViscoelasticLaw("0.9"))
    with pytest.raises(ParameterError, match="velocity-dependent"):
        sigma(m, digits=10)
    with pytest.raises(TypeError, match="speeds"):
        m.sample_stretches(np.random.default_rng(0), 3)


def test_law_leaving_the_unit_interval_is_refused():
    with pytest.raises(ParameterError, match=r"^r\(g_n\) = "):
        ViscoelasticModel(3, 1, ViscoelasticLaw("1.2"))  # r(1) = -0.2
    m = ViscoelasticModel(3, 1, ViscoelasticLaw("0.9"))
    with pytest.raises(ParameterError, match=r"^r\(g_n\) = "):
        m.sample_stretches_at(np.random.default_rng(0), np.array([1e3]))


def test_g_n_is_the_normal_speed():
    """r depends on g_n = v mu^(1/2): alpha = (1 - p) mu^(1/2) with p = (1 - r(g_n))/2."""
    law = ViscoelasticLaw("0.9")
    m = ViscoelasticModel(3, 1, law)
    v = np.full(2000, 0.5)
    a, b = m.sample_stretches_at(np.random.default_rng(8), v)
    mu = np.random.default_rng(8).beta(1.0, 1.0, 2000)  # Beta((lam+1)/2, (d-1)/2), the same draws
    p = (1 - law.r_np(v * np.sqrt(mu))) / 2
    assert np.allclose(a, (1 - p) * np.sqrt(mu), rtol=0, atol=1e-15)
    assert np.allclose(b, np.sqrt(1 - (1 - p**2) * mu), rtol=0, atol=1e-15)


@pytest.mark.slow
def test_recorded_viscoelastic_run_is_reproduced():
    """The ledger's recorded local slopes (claims/sec8_models.py) come from this scene."""
    from cascade_theory.claims.sec8_models import VISCOELASTIC_RUN

    res = cascade.run(load_scene("cascade-3d-viscoelastic"))
    rows = res["local_slopes"]
    assert len(rows) == len(VISCOELASTIC_RUN)
    for row, (v, slope, sem, guess) in zip(rows, VISCOELASTIC_RUN, strict=True):
        assert f"{row['v']:.3g}" == v
        assert round(row["slope"], 4) == slope and round(row["sem"], 4) == sem
        assert round(row["adiabatic"], 4) == guess


def test_cli_sigma_refuses_a_velocity_dependent_law(cli):
    """One line on stderr, exit 2, no traceback: r(g_n) has no exponent."""
    result = cli.call("sigma", "--d", "3", "--lam", "1", "--r", "viscoelastic:0.9:0")
    err = result.stderr
    assert result.returncode == 2
    assert err.count("\n") == 1 and err.startswith("cascade-theory: error: r = viscoelastic:9/10:0")
    assert "Traceback" not in err


def test_interrupted_viscoelastic_cascade_skips_the_local_slopes():
    # Ctrl-C after two batches: the partial result says why it has no local slopes (13
    # adiabatic solves of several seconds each would otherwise delay the stop)
    from cascade_theory.sim.cascade import run_cascade
    from cascade_theory.sim.scene import load_scene

    def stop_after_two(done, total):
        if done == 2:
            raise KeyboardInterrupt

    scene = load_scene("cascade-3d-viscoelastic")
    res = run_cascade(scene, stop_after_two)
    assert res["partial"] and "local_slopes" not in res
    assert res["reasons"]["local_slopes"] == "interrupted: not computed"
    assert res["lines"] == 2 * (scene.lines // scene.batches)  # the two completed batches
