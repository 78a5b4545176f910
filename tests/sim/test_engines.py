"""The engines behind one interface, and each kernel's collision against Eq. (rule).

The reference for every post-collision velocity is
``cascade_theory.collision.post_collision`` (the vector form of Eq. (rule)):
``v1 = u1 - (1 - p) ((u1 - u2).n) n``, ``v2 = u2 + (1 - p) ((u1 - u2).n) n``,
``p = (1 - r)/2``.  A kernel with r off by 10% or a sign error fails these.
"""

import inspect
import json
import math

import numpy as np
import pytest

from cascade_theory.collision import CollisionModel, PaperModel, post_collision
from cascade_theory.core.params import ParameterError
from cascade_theory.sim.gas import GasState, apply_rule, run_gas_until
from cascade_theory.sim.run import ENGINES, engine, finish, simulate
from cascade_theory.sim.scene import scene_from_dict


def test_every_engine_has_the_same_run_interface():
    assert set(ENGINES) == {"gas", "cascade", "bins", "hcs", "crossover"}
    for name in ENGINES:
        params = list(inspect.signature(engine(name).run).parameters)
        assert params == ["scene", "progress"], name


@pytest.mark.parametrize(("d", "r"), [(1, 0.0), (2, 0.3), (3, 0.8)])
def test_gas_rule_matches_post_collision(d, r):
    rng = np.random.default_rng(d)
    p = (1 - r) / 2
    for _ in range(20):
        u = rng.normal(size=(2, d))
        n = rng.normal(size=d)
        n /= np.linalg.norm(n)
        v1, v2 = post_collision(u[0], u[1], n, p)
        apply_rule(u, 0, 1, n, p)
        assert np.allclose(u[0], v1, rtol=0, atol=1e-14)
        assert np.allclose(u[1], v2, rtol=0, atol=1e-14)


def _first_collision(d, lam, r):
    """Two particles with known velocities through the compiled loop until one collision."""
    s = GasState(2, d, lam, r, seed=3)
    u = np.random.default_rng(7).normal(size=(2, d))
    s.set_velocities(u)
    before = s.u.copy()
    step = 1e-3 * s.tau0
    while s.collisions == 0:
        run_gas_until(s, s.t + step, None, 0.0)
    assert s.collisions == 1  # P(two in one step) ~ 1e-6
    return before, s.u.copy(), s.p


@pytest.mark.parametrize(
    ("d", "lam", "r"), [(1, 0.0, 0.0), (2, 1.0, 0.5), (3, 1.0, 0.2), (3, 0.5, 0)]
)
def test_gas_kernel_collision_is_eq_rule(d, lam, r):
    """End to end through the numba loop (uniform and |g.n|-weighted normals).

    The impact direction is random; it is read off the velocity change (parallel
    to n by Eq. (rule)), and then the whole post-collision state must be
    post_collision's for that n and the scene's p = (1 - r)/2.
    """
    before, after, p = _first_collision(d, lam, r)
    assert p == (1 - r) / 2
    assert np.allclose(after.sum(axis=0), before.sum(axis=0), rtol=0, atol=1e-12)  # momentum
    matched = False
    for a0, a1 in ((after[0], after[1]), (after[1], after[0])):  # rows may be re-sorted
        change = before[0] - a0  # = (1 - p) ((u1 - u2).n) n: parallel to n
        if np.linalg.norm(change) == 0:
            continue
        n = change / np.linalg.norm(change)
        v1, v2 = post_collision(before[0], before[1], n, p)
        matched |= bool(np.allclose(a0, v1, atol=1e-12) and np.allclose(a1, v2, atol=1e-12))
    assert matched, "the post-collision state is not Eq. (rule) for any impact direction"


def test_gas_rates_use_the_collision_model():
    # <|n_1|^lam> on the sphere: 1 (lam = 0), 2/pi (2D hard spheres), 1/2 (3D hard spheres)
    assert GasState(10, 1, 0.0, 0.0, seed=1).c_lam == pytest.approx(1.0, rel=1e-15)
    assert GasState(10, 2, 1.0, 0.0, seed=1).c_lam == pytest.approx(2 / math.pi, rel=1e-14)
    assert GasState(10, 3, 1.0, 0.0, seed=1).c_lam == pytest.approx(0.5, rel=1e-14)
    assert GasState(10, 2, 1.0, 0.6, seed=1).p == pytest.approx(0.2, rel=1e-15)  # (1 - r)/2


class _OtherModel(CollisionModel):
    """Not the paper's model: the gas and the bins must refuse it."""

    name = "other"

    def event_average_mp(self, fn):
        return 0

    def sample_stretches(self, rng, n):
        return np.ones(n), np.ones(n)

    def mean_rate(self):
        return 1.0

    def as_dict(self):
        return {"model": "other"}


def test_gas_and_bins_refuse_other_collision_models():
    with pytest.raises(ParameterError, match="the gas engine cannot run"):
        GasState(10, model=_OtherModel(), seed=1)


def test_cascade_speeds_are_the_stretch_factors_of_eq_rule():
    """PaperModel.sample_stretches against post_collision: u1 of unit speed, u2 = 0.

    With cos^2 of the angle between u1 and n equal to mu, post_collision gives
    |v2| = alpha and |v1| = beta (Eq. (sp)); the same generator state gives the same mu.
    """
    for d, lam, r in ((2, 1.0, 0.0), (3, 0.0, 0.5), (3, 1.0, 0.3)):
        model = PaperModel(d, lam, r)
        a, b = model.sample_stretches(np.random.default_rng(4), 200)
        mu = np.random.default_rng(4).beta((lam + 1) / 2, (d - 1) / 2, 200)
        n = np.zeros((200, 2))
        n[:, 0] = 1.0
        u1 = np.column_stack([np.sqrt(mu), np.sqrt(1 - mu)])
        v1, v2 = post_collision(u1, np.zeros_like(u1), n, (1 - r) / 2)
        assert np.allclose(a, np.linalg.norm(v2, axis=1), rtol=1e-13)
        assert np.allclose(b, np.linalg.norm(v1, axis=1), rtol=1e-13)


def test_cascade_engine_draws_from_the_collision_model(monkeypatch):
    calls = []
    original = PaperModel.sample_stretches

    def spy(self, rng, n):
        calls.append(n)
        return original(self, rng, n)

    monkeypatch.setattr(PaperModel, "sample_stretches", spy)
    scene = scene_from_dict(
        {"scene": {"engine": "cascade", "d": 3, "lines": 40, "batches": 2, "v_min": 1e-2}}
    )
    res = simulate(scene)
    assert sum(calls) == res["events"]  # every event's speeds came from the model


def test_bins_targets_are_the_1d_rule():
    """Each ordered bin pair's target is v1 of post_collision in 1D, split exactly."""
    from cascade_theory.sim.bins import BinGrid

    for r in (0.0, 0.4):
        p = (1 - r) / 2
        g = BinGrid(1e-2, 10.0, 6, p=p)
        va, vb = np.meshgrid(g.v, g.v, indexing="ij")
        v1, _ = post_collision(va.reshape(-1, 1), vb.reshape(-1, 1), np.ones((va.size, 1)), p)
        target = v1.ravel()
        split = g.w_lo * g.v[g.lo] + g.w_hi * g.v[g.hi]
        inside = (target >= g.v[0]) & (target <= g.v[-1])
        assert np.allclose(split[inside], target[inside], rtol=1e-12, atol=1e-15)
        assert np.allclose(g.w_lo + g.w_hi, 1.0)
        slack = 1e-12 * np.abs(target) + 1e-15
        assert np.all((g.v[g.lo] <= target + slack)[inside])  # the two neighbouring bins
        assert np.all((g.v[g.hi] >= target - slack)[inside])


def test_bins_refuse_other_collision_models(monkeypatch):
    from cascade_theory.sim import bins, scene

    s = scene_from_dict(
        {
            "scene": {"engine": "bins", "d": 1, "duration": 2.0},
            "effects": {"injection": {"kind": "maxwellian", "rate": 0.01}, "switch_off": {"at": 1}},
            "observe": {"snapshots": [1.5, 2.0]},
        }
    )
    monkeypatch.setattr(scene.Scene, "collision", property(lambda self: _OtherModel()))
    with pytest.raises(ParameterError, match="PaperModel"):
        bins.run(s)


def test_interrupted_gas_run_is_strict_json_and_says_why():
    scene = scene_from_dict(
        {
            "scene": {"engine": "gas", "d": 2, "particles": 500, "duration": 20.0, "warmup": 0.5},
            "effects": {"injection": {"kind": "lottery", "rate": 0.01}},
            "observe": {"tail_exponent": True, "cutoff": True, "snapshots": [1.0]},
        }
    )

    def stop(done, total):  # SIGINT at the first checkpoint (t = 1, before the warm-up ends)
        raise KeyboardInterrupt

    res = simulate(scene, progress=stop)
    text = json.dumps(res, allow_nan=False)  # strict: no NaN or Infinity
    assert res["partial"] is True and "interrupted at t =" in res["partial_reason"]
    assert res["v0"] is None and "v0" in res["reasons"]
    assert "sigma_estimate" not in res and "sigma_estimate" in res["reasons"]
    assert "NaN" not in text


def test_finish_says_when_the_interval_excludes_the_theory():
    res = finish({"sigma_estimate": 3.24, "sigma_ci": [3.22, 3.26], "sigma_theory": 3.1952})
    assert res["theory_in_interval"] is False and "EXCLUDES" in res["verdict"]
    res = finish({"sigma_estimate": 3.2, "sigma_ci": [3.19, 3.21], "sigma_theory": 3.1952})
    assert res["theory_in_interval"] is True and "covers" in res["verdict"]
    res = finish(
        {
            "sigma_estimate": 3.2,
            "sigma_ci": [3.19, 3.21],
            "sigma_theory": 3.1952,
            "sigma_window_systematic": None,
        }
    )
    assert "systematic unknown" in res["verdict"]


def test_collisions_per_second_excludes_compilation():
    scene = scene_from_dict(
        {"scene": {"engine": "gas", "d": 2, "particles": 2000, "duration": 5.0}}
    )
    res = simulate(scene)
    assert res["compile_seconds"] > 0
    run_seconds = res["wall_seconds"] - res["compile_seconds"]
    assert res["collisions_per_second"] == pytest.approx(res["collisions"] / run_seconds, rel=1e-9)
