"""Run a scene: dispatch to the model, measure only what the scene asks for.

``simulate(scene)`` returns a JSON-ready dictionary: ``scene`` (every default
filled in), ``model``, the counts (``collisions`` or ``events``),
``wall_seconds``, ``partial`` (true if interrupted) and, per observable,
``sigma_estimate``, ``sigma_ci``, ``sigma_theory`` (tail_exponent),
``histogram`` (distribution), ``energy_series`` and ``energy_ledger_error``
(energy), ``v0`` and ``V`` (cutoff), ``lorentzian`` and ``snapshots``.

Time in the gas model is measured in initial mean free times ``tau0`` (the
inverse of the mean collision frequency per particle at t = 0), and the
injection rate ``gamma`` is per particle per ``tau0``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from .observe import (
    batch_tail_exponent,
    ks_lower_edge,
    log_edges,
    log_histogram,
    lorentzian_fit,
)
from .scene import Scene, load_scene

__all__ = ["scaling_exponents", "sigma_theory", "simulate", "simulate_ensemble"]


def sigma_theory(scene: Scene) -> float:
    """sigma(d, lam, r) of the scene from Eq. (main) (15 digits)."""
    from ..exponent import sigma

    return float(sigma(repr(float(scene.d)), repr(scene.lam), repr(scene.r), digits=15))


def simulate(scene: Scene | str, progress: Callable[[int, int], None] | None = None) -> dict:
    """Run a scene (a :class:`Scene`, a TOML path or a built-in name).

    Examples
    --------
    >>> res = simulate("cascade-3d-hard-spheres-quick")
    >>> res["sigma_ci"][0] < res["sigma_theory"] < res["sigma_ci"][1]
    True
    """
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    if scene.scan is not None:
        return _run_scan(scene, progress)
    if scene.model == "cascade" and scene.switch_off is not None:
        from .cascade import run_cooling_cascade

        out = run_cooling_cascade(scene, progress)
    elif scene.model == "cascade":
        from .cascade import run_cascade

        out = run_cascade(scene, progress)
    elif scene.model == "gas":
        out = _run_gas(scene, progress)
    else:
        from .bins import run_bins

        out = run_bins(scene, progress)
    result = {"scene": scene.as_dict(), "model": scene.model, **out}
    if scene.observe.get("tail_exponent"):
        result["sigma_theory"] = sigma_theory(scene)
    if not scene.observe.get("distribution"):
        result.pop("histogram", None)
    return result


def _run_gas(scene: Scene, progress) -> dict:
    from .gas import GasState, run_gas_until

    start = time.perf_counter()
    state = GasState(scene.particles, int(scene.d), scene.lam, scene.r, scene.seed)
    tau0 = state.tau0
    t_end = scene.duration * tau0
    t_meas = scene.warmup * t_end
    inj_until = math.inf
    if scene.switch_off is not None:
        inj_until = scene.switch_off["at"] * tau0
    obs = scene.observe
    need_hist = obs["tail_exponent"] or obs["distribution"] or obs["cutoff"]
    edges = log_edges(1e-6, 1e8, per_decade=10)
    B = scene.batches
    sample_dt = max(0.25, (1 - scene.warmup) * scene.duration / 2000) * tau0  # <= ~2000 samples
    checkpoints = set()
    if need_hist or obs["lorentzian"] or obs["energy"]:
        k = 0
        while t_meas + k * sample_dt <= t_end * (1 + 1e-12):
            checkpoints.add(t_meas + k * sample_dt)
            k += 1
    checkpoints |= {t * tau0 for t in obs["snapshots"]}
    checkpoints.add(t_end)
    times = sorted(checkpoints)
    block_counts = np.zeros((B, len(edges) - 1))
    medians = []
    velocities = []
    series = []
    snapshots = []
    awards_at_meas = None
    interrupted = False
    try:
        for k, t_next in enumerate(times):
            run_gas_until(state, t_next, scene.injection, inj_until)
            if awards_at_meas is None and t_next >= t_meas:
                awards_at_meas = (state.acc[5], state.acc[6])
            speeds = None
            if need_hist and t_next >= t_meas:
                speeds = state.speeds()
                block = min(B - 1, int(B * (t_next - t_meas) / max(t_end - t_meas, 1e-300)))
                block_counts[block] += log_histogram(speeds, edges)
                medians.append(float(np.median(speeds)))
            if obs["lorentzian"] and t_next >= t_meas and len(velocities) < 20:
                velocities.append(state.u[:, 0].copy())
            if obs["energy"]:
                energy = state.kinetic_energy()
                series.append([t_next / tau0, energy, state.dissipated, state.acc[1]])
            if any(abs(t_next - s * tau0) < 1e-9 * tau0 for s in obs["snapshots"]):
                sp = speeds if speeds is not None else state.speeds()
                snapshots.append({"t": t_next / tau0, "counts": log_histogram(sp, edges).tolist()})
            if progress:
                progress(k + 1, len(times))
    except KeyboardInterrupt:
        interrupted = True
    out: dict = {
        "collisions": state.collisions,
        "candidates": state.candidates,
        "acceptance": state.collisions / max(state.candidates, 1),
        "tau0": tau0,
        "t_reached": state.t / tau0,
        "partial": interrupted,
    }
    if obs["energy"]:
        out["energy_ledger_error"] = state.ledger_error()
        out["momentum_drift"] = float(np.max(np.abs(state.u.sum(axis=0) - state.initial_momentum)))
        out["energy_series"] = series
    if need_hist:
        out["histogram"] = {"edges": edges.tolist(), "counts": block_counts.sum(axis=0).tolist()}
        v0 = float(np.median(medians)) if medians else float("nan")
        V = _injection_scale(scene, state, awards_at_meas)
        out["v0"] = v0
        out["V"] = V
        if obs["tail_exponent"] and medians and np.all(block_counts.sum(axis=1) > 0):
            span = math.log10(V / (16 * v0))  # decades from 4 v0 to V/4
            if span > math.log10(4):
                pooled = block_counts.sum(axis=0)
                keep = min(1.0, span - 0.1)  # decades always kept above the lower edge
                lo, ks = ks_lower_edge(pooled, edges, 4 * v0, V / 4, decades=keep)
                out.update(batch_tail_exponent(block_counts, edges, scene.d, (lo, V / 4)))
                out["fit_ks_distance"] = ks
                out["fit_rule"] = (
                    "gas: upper edge V/4 (V = injection scale); lower edge by KS minimisation "
                    "from 4 v0 up to a decade below V/4 (Clauset et al. 2009), v0 = median speed"
                )
            else:
                out["fit_error"] = f"no power-law range: v0 = {v0:.3g}, V = {V:.3g}"
    if obs["lorentzian"] and velocities:
        out["lorentzian"] = lorentzian_fit(np.concatenate(velocities[-1:]))
    if snapshots:
        out["snapshots"] = snapshots
    wall = time.perf_counter() - start
    out["wall_seconds"] = wall
    out["collisions_per_second"] = state.collisions / wall if wall > 0 else 0.0
    return out


def scaling_exponents(d: int, lam: float, sigma: float) -> dict:
    """Sec. VI: exponents of V and v0 in gamma (constant energy), by the sign of sigma - d - 2.

    Examples
    --------
    >>> scaling_exponents(1, 0.0, 2.0)
    {'V': -0.5, 'v0': 0.5}
    """
    if sigma < d + 2:
        return {"V": -1 / (2 - lam), "v0": (d + 2 - sigma) / ((sigma - d) * (2 - lam))}
    return {"V": -1 / (sigma - d - lam), "v0": 0.0}


def _run_scan(scene: Scene, progress) -> dict:
    start = time.perf_counter()
    rows = []
    base = scene.as_dict()
    base.pop("scan")
    from .scene import scene_from_dict

    for k, rate in enumerate(scene.scan["rates"]):
        data = {
            **base,
            "effects": {
                **base["effects"],
                "injection": {**base["effects"]["injection"], "rate": rate},
            },
        }
        data["observe"] = {**data["observe"], "cutoff": True}
        res = _run_gas(scene_from_dict(data), None)
        rows.append(
            {
                "rate": rate,
                "v0": res["v0"],
                "V": res["V"],
                "collisions": res["collisions"],
                "wall_seconds": res["wall_seconds"],
            }
        )
        if progress:
            progress(k + 1, len(scene.scan["rates"]))
    lg = np.log([r["rate"] for r in rows])
    fit = {q: float(np.polyfit(lg, np.log([r[q] for r in rows]), 1)[0]) for q in ("V", "v0")}
    sig = sigma_theory(scene)
    theory = scaling_exponents(int(scene.d), scene.lam, sig)
    # Eq. (bal) itself, whatever v0 does: ln gamma = const + (lam + d - sigma) ln V
    # + (sigma - d) ln v0; the slope of ln gamma against that combination should be 1.
    combo = [
        (scene.lam + scene.d - sig) * math.log(r["V"]) + (sig - scene.d) * math.log(r["v0"])
        for r in rows
    ]
    bal_slope = float(np.polyfit(combo, lg, 1)[0])
    return {
        "scene": scene.as_dict(),
        "model": "gas",
        "scan": rows,
        "exponent_fit": fit,
        "exponent_theory": theory,
        "balance_slope": bal_slope,
        "collisions": sum(r["collisions"] for r in rows),
        "wall_seconds": time.perf_counter() - start,
        "partial": False,
    }


def _injection_scale(scene: Scene, state, awards_at_meas) -> float:
    if scene.injection is None:
        return float("nan")
    if scene.injection["kind"] == "maxwellian":
        return math.sqrt(scene.d * scene.injection["temperature"])
    count0, energy0 = awards_at_meas if awards_at_meas else (0.0, 0.0)
    count, energy = state.acc[5] - count0, state.acc[6] - energy0
    return math.sqrt(energy / count) if count > 0 else float("nan")  # E/2 to each of a pair


def _simulate_seed(args: tuple[dict, int]) -> dict:
    from .scene import scene_from_dict

    data, seed = args
    data = {**data, "scene": {**data["scene"], "seed": seed}}
    return simulate(scene_from_dict(data))


def simulate_ensemble(
    scene: Scene | str, seeds: Sequence[int], *, executor=None, workers: int | None = None
) -> list[dict]:
    """Run a scene for several seeds on the sweep executor (local pool or Dask)."""
    from ..sweep import run_tasks

    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    tasks = [(scene.as_dict(), int(s)) for s in seeds]
    return run_tasks(_simulate_seed, tasks, executor=executor, workers=workers)
