"""The ``gas`` engine: a scene in, the measured quantities out (:func:`run`).

Plans the run (times in initial mean free times), warms up the kernels, advances
the state in pieces and records histograms, medians and snapshots, then fits the tail.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ...collision import CollisionModel
from ..observe import batch_tail_exponent, ks_lower_edge, log_edges, log_histogram, lorentzian_fit
from .kernels import (
    ACC_AWARDED,
    ACC_INJECTED,
    ACC_INJECTIONS,
)
from .kinetics import gas_collision
from .state import GasState, run_gas_until

__all__ = [
    "FIT_RULE",
    "model_sigma",
    "run",
    "warm_up",
]


FIT_RULE = (
    "gas: upper edge V/4 (V = injection scale); lower edge by KS minimisation "
    "from 4 v0 up to a decade below V/4 (Clauset et al. 2009), v0 = median speed"
)


@dataclass
class _Plan:
    """When to stop and what to record: times in natural units (tau0 = 1/frequency)."""

    tau0: float
    t_end: float
    t_meas: float
    inj_until: float
    times: list
    edges: np.ndarray
    need_hist: bool


@dataclass
class _Record:
    """What the run has recorded so far (block histograms, medians, series, snapshots)."""

    block_counts: np.ndarray
    medians: list = field(default_factory=list)
    velocities: list = field(default_factory=list)
    series: list = field(default_factory=list)
    snapshots: list = field(default_factory=list)
    awards_at_meas: tuple | None = None


def warm_up(model: CollisionModel, injection) -> float:
    """Compile (or load from numba's cache) the kernels on a tiny gas; returns the seconds.

    Runs before the scene's state is seeded, so it leaves the random streams alone.
    """
    start = time.perf_counter()
    tiny = GasState(8, model=model, seed=0)
    run_gas_until(tiny, tiny.tau0, injection, math.inf)
    tiny.speeds()
    return time.perf_counter() - start


def _plan(scene, tau0: float) -> _Plan:
    t_end = scene.duration * tau0
    t_meas = scene.warmup * t_end
    inj_until = math.inf if scene.switch_off is None else scene.switch_off["at"] * tau0
    obs = scene.observe
    need_hist = obs["tail_exponent"] or obs["distribution"] or obs["cutoff"]
    sample_dt = max(0.25, (1 - scene.warmup) * scene.duration / 2000) * tau0  # <= ~2000 samples
    checkpoints = set()
    if need_hist or obs["lorentzian"] or obs["energy"]:
        k = 0
        while t_meas + k * sample_dt <= t_end * (1 + 1e-12):
            checkpoints.add(t_meas + k * sample_dt)
            k += 1
    checkpoints |= {t * tau0 for t in obs["snapshots"]}
    checkpoints.add(t_end)
    edges = log_edges(1e-6, 1e8, per_decade=10)
    return _Plan(tau0, t_end, t_meas, inj_until, sorted(checkpoints), edges, need_hist)


def _record(scene, state: GasState, plan: _Plan, rec: _Record, t_next: float) -> None:
    """Everything recorded at one checkpoint."""
    obs, tau0 = scene.observe, plan.tau0
    if rec.awards_at_meas is None and t_next >= plan.t_meas:
        rec.awards_at_meas = (state.acc[ACC_INJECTIONS], state.acc[ACC_AWARDED])
    speeds = None
    if plan.need_hist and t_next >= plan.t_meas:
        speeds = state.speeds()
        B = scene.batches
        span = max(plan.t_end - plan.t_meas, 1e-300)
        block = min(B - 1, int(B * (t_next - plan.t_meas) / span))
        rec.block_counts[block] += log_histogram(speeds, plan.edges)
        rec.medians.append(float(np.median(speeds)))
    if obs["lorentzian"] and t_next >= plan.t_meas and len(rec.velocities) < 20:
        rec.velocities.append(state.u[:, 0].copy())
    if obs["energy"]:
        energy = state.kinetic_energy()
        rec.series.append([t_next / tau0, energy, state.dissipated, state.acc[ACC_INJECTED]])
    if any(abs(t_next - s * tau0) < 1e-9 * tau0 for s in obs["snapshots"]):
        sp = speeds if speeds is not None else state.speeds()
        rec.snapshots.append({"t": t_next / tau0, "counts": log_histogram(sp, plan.edges).tolist()})


def _advance(scene, state: GasState, plan: _Plan, rec: _Record, progress) -> bool:
    """Run through the checkpoints; returns True if interrupted (SIGINT)."""
    try:
        for k, t_next in enumerate(plan.times):
            run_gas_until(state, t_next, scene.injection, plan.inj_until)
            _record(scene, state, plan, rec, t_next)
            if progress:
                progress(k + 1, len(plan.times))
    except KeyboardInterrupt:
        return True
    return False


def _injection_scale(scene, state: GasState, awards_at_meas) -> float:
    if scene.injection is None:
        return math.nan
    if scene.injection["kind"] == "maxwellian":
        return math.sqrt(scene.d * scene.injection["temperature"])
    count0, energy0 = awards_at_meas if awards_at_meas else (0.0, 0.0)
    count = state.acc[ACC_INJECTIONS] - count0
    energy = state.acc[ACC_AWARDED] - energy0
    return math.sqrt(energy / count) if count > 0 else math.nan  # E/2 to each of a pair


def _tail(scene, state: GasState, plan: _Plan, rec: _Record) -> dict:
    """Histogram, v0, V and (if asked) the tail exponent with its window rule."""
    counts = rec.block_counts
    out: dict = {"histogram": {"edges": plan.edges.tolist(), "counts": counts.sum(axis=0).tolist()}}
    reasons = {}
    v0 = float(np.median(rec.medians)) if rec.medians else math.nan
    V = _injection_scale(scene, state, rec.awards_at_meas)
    if not rec.medians:
        reasons["v0"] = "no speed sample after the warm-up"
    if not math.isfinite(V):
        reasons["V"] = "no injection in the measured time (no injection scale)"
    out["v0"], out["V"] = v0, V
    if not scene.observe["tail_exponent"]:
        return {**out, "reasons": reasons}
    if not (rec.medians and np.all(counts.sum(axis=1) > 0)):
        reasons["sigma_estimate"] = "a time block holds no speed sample (run ended early)"
        return {**out, "reasons": reasons}
    span = math.log10(V / (16 * v0))  # decades from 4 v0 to V/4
    if span > math.log10(4):
        pooled = counts.sum(axis=0)
        keep = min(1.0, span - 0.1)  # decades always kept above the lower edge
        lo, ks = ks_lower_edge(pooled, plan.edges, 4 * v0, V / 4, decades=keep)
        out.update(batch_tail_exponent(counts, plan.edges, scene.d, (lo, V / 4)))
        out["fit_ks_distance"] = ks
        out["fit_rule"] = FIT_RULE
    else:
        out["fit_error"] = f"no power-law range: v0 = {v0:.3g}, V = {V:.3g}"
        reasons["sigma_estimate"] = out["fit_error"]
    reasons.update(out.pop("reasons", {}))
    return {**out, "reasons": reasons}


def _counts(state: GasState, interrupted: bool, plan: _Plan) -> dict:
    out = {
        "collisions": state.collisions,
        "candidates": state.candidates,
        "acceptance": state.collisions / max(state.candidates, 1),
        "tau0": plan.tau0,
        "t_reached": state.t / plan.tau0,
        "partial": interrupted,
    }
    if interrupted:
        out["partial_reason"] = (
            f"interrupted at t = {state.t / plan.tau0:.6g} of {plan.t_end / plan.tau0:.6g} tau0 "
            f"after {state.collisions} collisions; observables cover the time run so far"
        )
    return out


def model_sigma(model: CollisionModel) -> float:
    """The model's sigma (15 digits): the theory a gas of that model is measured against.

    The result's ``sigma_theory`` is Eq. (main) at the scene's ``r``; for another
    model the gas reports this value as ``sigma_model``.

    Examples
    --------
    >>> from cascade_theory.collision import RestitutionMixture
    >>> round(model_sigma(RestitutionMixture(2, 0, ["0.5"], [1])), 10)  # one component: Eq. (main)
    3.3757471847
    """
    from ...driven.exponent import sigma

    return float(sigma(model, digits=15))


def run(scene, progress: Callable[[int, int], None] | None = None) -> dict:
    """Run a ``gas`` scene (nonlinear DSMC, Sec. VI); returns the measured quantities.

    ``collisions_per_second`` excludes the compilation of the kernels
    (``compile_seconds``, a warm-up on a tiny gas before the run is seeded).

    Examples
    --------
    >>> from cascade_theory.sim.scene import scene_from_dict
    >>> s = scene_from_dict({"scene": {"engine": "gas", "d": 2, "particles": 500,
    ...                      "duration": 2.0}, "observe": {"energy": True}})
    >>> res = run(s)
    >>> bool(res["energy_ledger_error"] < 1e-12), res["partial"]
    (True, False)
    """
    model = scene.collision
    gas_collision(model)  # refuse a model the kernel cannot run before compiling
    compile_seconds = warm_up(model, scene.injection)
    start = time.perf_counter()
    state = GasState(scene.particles, model=model, seed=scene.seed)
    plan = _plan(scene, state.tau0)
    rec = _Record(np.zeros((scene.batches, len(plan.edges) - 1)))
    interrupted = _advance(scene, state, plan, rec, progress)
    out = _counts(state, interrupted, plan)
    if scene.observe["energy"]:
        out["energy_ledger_error"] = state.ledger_error()
        drift = np.abs(state.momentum() - state.initial_momentum)
        out["momentum_drift"] = float(np.max(drift))
        out["energy_series"] = rec.series
    if plan.need_hist:
        out.update(_tail(scene, state, plan, rec))
    if scene.observe["lorentzian"] and rec.velocities:
        out["lorentzian"] = lorentzian_fit(np.concatenate(rec.velocities[-1:]))
    if rec.snapshots:
        out["snapshots"] = rec.snapshots
    if scene.observe["tail_exponent"] and model.paper_reduction() is not model:
        out["sigma_model"] = model_sigma(model)
    wall = time.perf_counter() - start
    out["wall_seconds"] = wall + compile_seconds
    out["compile_seconds"] = compile_seconds
    out["collisions_per_second"] = state.collisions / wall if wall > 0 else 0.0
    if not out.get("reasons"):
        out.pop("reasons", None)
    return out
