"""The 1D velocity-bin Boltzmann integrator (Sec. VII): steady state, switch-off, free cooling.

The velocity axis is a symmetric logarithmic grid ``v_k`` holding (real)
numbers of particles ``f_k``.  For every ordered pair of bins ``(a, b)`` the
collision rate is ``|v_a - v_b|^lam f_a f_b`` (Eq. (be-1d)); the particle from
``a`` leaves with ``p v_a + q v_b`` (Eq. (rule-1d)), and that velocity is split
between its two neighbouring bins so that mass and momentum are conserved
exactly (linear weights).  Summed over ordered pairs the momentum change
``q (v_b - v_a)`` cancels by antisymmetry.

The integrator is deterministic: the expected transfer of every pair in each
step (explicit Euler with an adaptive step,
``dt <= cfl / max_a sum_b |v_a - v_b|^lam f_b``), so the collapse is measured
without Monte Carlo noise.  The paper's Monte Carlo over bin pairs is not
built yet: a batched multinomial version was tried and dropped, because fixed
mass quanta overdraw the nearly empty tail bins and break conservation.

Injection (steady state): particles are removed uniformly at rate ``gamma`` and
re-injected from a Gaussian of standard deviation ``V_inj``; after switch-off
the gas cools freely.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

__all__ = ["BinGrid", "cooling_run", "run_bins"]


class BinGrid:
    """A symmetric log grid and the pair targets of the collision rule.

    Examples
    --------
    >>> g = BinGrid(1e-3, 10.0, 10, p=0.5)
    >>> g.v.size, bool(np.allclose(g.v, -g.v[::-1]))
    (82, True)
    """

    def __init__(self, w_min: float, w_max: float, per_decade: int, p: float, lam: float = 1.0):
        n = max(2, round(per_decade * math.log10(w_max / w_min))) + 1
        w = np.logspace(math.log10(w_min), math.log10(w_max), n)
        self.v = np.concatenate([-w[::-1], w])
        self.p, self.lam = p, lam
        M = self.v.size
        va, vb = np.meshgrid(self.v, self.v, indexing="ij")
        target = p * va + (1 - p) * vb  # Eq. (rule-1d): the particle from bin a
        hi = np.clip(np.searchsorted(self.v, target, side="right"), 1, M - 1)
        lo = hi - 1
        w_hi = (target - self.v[lo]) / (self.v[hi] - self.v[lo])
        exact = np.isclose(target, self.v[lo], rtol=0, atol=0)
        w_hi = np.where(exact, 0.0, w_hi)
        self.lo, self.hi = lo.ravel(), hi.ravel()
        self.w_lo, self.w_hi = (1 - w_hi).ravel(), w_hi.ravel()
        kernel = np.abs(va - vb) ** lam
        np.fill_diagonal(kernel, 0.0)
        self.kernel = kernel

    def rates(self, f: np.ndarray) -> np.ndarray:
        """Ordered pair rates ``|v_a - v_b|^lam f_a f_b``."""
        return self.kernel * np.outer(f, f)

    def change(self, pair_transfer: np.ndarray) -> np.ndarray:
        """Net change of every bin for given ordered-pair transfers (mass moved out of a)."""
        flat = pair_transfer.ravel()
        M = self.v.size
        gain = np.bincount(self.lo, weights=flat * self.w_lo, minlength=M)
        gain += np.bincount(self.hi, weights=flat * self.w_hi, minlength=M)
        return gain - pair_transfer.sum(axis=1)

    def gaussian(self, sd: float) -> np.ndarray:
        """A Gaussian of standard deviation ``sd`` as bin masses (sum 1, mean 0)."""
        edges = np.concatenate([[self.v[0]], (self.v[1:] + self.v[:-1]) / 2, [self.v[-1]]])
        from scipy.special import erf

        cdf = 0.5 * (1 + erf(edges / (sd * math.sqrt(2))))
        mass = np.diff(cdf)
        return mass / mass.sum()


def cooling_run(
    *,
    lam: float = 1.0,
    r: float = 0.0,
    gamma: float = 1e-3,
    v_inj: float = 30.0,
    t_steady: float = 30.0,
    t_cool: float = 3.0,
    snapshots: int = 4,
    per_decade: int = 16,
    cfl: float = 0.2,
    progress: Callable[[int, int], None] | None = None,
) -> dict:
    """Drive to a steady state, switch injection off, record equally spaced snapshots.

    Returns the grid, the steady state ``f_s`` (averaged over the last tenth of
    the driven phase), the snapshots ``f(v, t)``, the conservation errors and
    the step counts.
    """
    start = time.perf_counter()
    p = (1 - r) / 2
    grid = BinGrid(1e-4, 20 * v_inj, per_decade, p, lam)
    f = grid.gaussian(1.0)
    inj = grid.gaussian(v_inj)
    mass0, mom0 = f.sum(), float(np.dot(f, grid.v))
    lam_max = grid.kernel.max()
    t, steps = 0.0, 0
    acc_steady, acc_time = np.zeros_like(f), 0.0
    t_end = t_steady + t_cool
    snap_times = [t_steady + t_cool * (k + 1) / snapshots for k in range(snapshots)]
    snaps = []
    next_snap = 0
    while t < t_end - 1e-12:
        rates = grid.rates(f)
        loss_rate = rates.sum(axis=1) / np.maximum(f, 1e-300)
        dt = cfl / max(float(loss_rate.max()), 1e-12)
        dt = min(dt, 0.1 / max(lam_max * f.sum(), 1e-12) if lam == 0 else dt)
        target = snap_times[next_snap] if next_snap < len(snap_times) else t_end
        if t < t_steady:
            target = min(target, t_steady)
        dt = min(dt, target - t)
        df = grid.change(rates * dt)
        if t < t_steady:
            df += gamma * dt * (inj * f.sum() - f)
        f = np.maximum(f + df, 0.0)
        t += dt
        steps += 1
        if t_steady * 0.9 <= t <= t_steady:
            acc_steady += f * dt
            acc_time += dt
        if next_snap < len(snap_times) and abs(t - snap_times[next_snap]) < 1e-12:
            snaps.append({"t": t - t_steady, "f": f.copy()})
            next_snap += 1
            if progress:
                progress(next_snap, len(snap_times))
    f_s = acc_steady / acc_time
    return {
        "v": grid.v,
        "f_steady": f_s,
        "snapshots": snaps,
        "steps": steps,
        "mass_error": abs(f.sum() - mass0) / mass0,
        "momentum": float(np.dot(f, grid.v)) - mom0,
        "wall_seconds": time.perf_counter() - start,
    }


def run_bins(scene, progress=None) -> dict:
    """Run a ``bins`` scene: steady state, switch-off, free cooling, and the collapse.

    The scene's ``effects.injection`` must be ``maxwellian`` (``V_inj = sqrt(T)``,
    rate gamma), ``effects.switch_off.at`` ends the driven phase, and
    ``observe.snapshots`` are the times (after the start) of the cooling
    snapshots.  Time is in the units of Eq. (be-1d) (unit kernel).

    ``V(t)`` from each snapshot (see :func:`~cascade_theory.sim.observe.cutoff_collapse`)
    is fitted to Eq. (decaysoln) in the form ``V = V0 (1 + a t)^b`` (least
    squares, errors from the covariance; theory ``b = -1/lam``) and, for
    ``lam = 1``, to ``1/V = 1/V0 + c t`` (theory ``c = 1 - p^2 - q^2 = 1/2`` with
    ``int phi dx = 1``).
    """
    from scipy.optimize import curve_fit

    from .observe import cutoff_collapse

    if scene.injection is None or scene.injection["kind"] != "maxwellian":
        raise ValueError("a bins scene needs effects.injection with kind = 'maxwellian'")
    if scene.switch_off is None:
        raise ValueError("a bins scene needs effects.switch_off")
    t_steady = scene.switch_off["at"]
    snaps_abs = sorted(float(t) for t in scene.observe["snapshots"])
    if not snaps_abs or snaps_abs[0] <= t_steady:
        raise ValueError("observe.snapshots must lie after effects.switch_off.at")
    t_cool = snaps_abs[-1] - t_steady
    n = len(snaps_abs)
    # equally spaced snapshots (the scene lists them; the integrator lands on them)
    res = cooling_run(
        lam=scene.lam,
        r=scene.r,
        gamma=scene.injection["rate"],
        v_inj=math.sqrt(scene.injection["temperature"]),
        t_steady=t_steady,
        t_cool=t_cool,
        snapshots=n,
        progress=progress,
    )
    v, fs = res["v"], res["f_steady"]
    ok = (v > 0) & (fs > 1e-300)
    vs = [v[ok]] * n
    rs = [snap["f"][ok] / fs[ok] for snap in res["snapshots"]]
    ts = [snap["t"] for snap in res["snapshots"]]
    coll = cutoff_collapse(vs, rs, ts, scene.lam)
    out = {
        "steps": res["steps"],
        "mass_error": res["mass_error"],
        "momentum": res["momentum"],
        "partial": False,
        "snapshots": coll["snapshots"],
        "steady": {"v": v[ok].tolist(), "f": fs[ok].tolist()},
    }
    for key in ("collapse_max_deviation", "tail_rate", "tail_rate_theory"):
        if key in coll:
            out[key] = coll[key]
    tt = np.array([s["t"] for s in coll["snapshots"] if "V" in s])
    Vs = np.array([s["V"] for s in coll["snapshots"] if "V" in s])
    if len(Vs) >= 4:

        def form(t, V0, a, b):
            return V0 * (1 + a * t) ** b

        popt, pcov = curve_fit(
            form,
            tt,
            Vs,
            p0=(2 * Vs[0], 1 / tt[0], -1 / scene.lam),
            bounds=([0, 0, -10], [np.inf, np.inf, 0]),
            maxfev=20000,
        )
        err = np.sqrt(np.diag(pcov))
        out["cutoff_decay_exponent"] = float(popt[2])
        out["cutoff_fit"] = {
            "form": "V = V0 (1 + a t)^b (Eq. decaysoln: b = -1/lam, a = c lam V0^lam)",
            "V0": float(popt[0]),
            "V0_err": float(err[0]),
            "a": float(popt[1]),
            "a_err": float(err[1]),
            "b": float(popt[2]),
            "b_err": float(err[2]),
            "b_theory": -1 / scene.lam,
        }
        if scene.lam == 1:
            (slope, _), cov = np.polyfit(tt, 1 / Vs, 1, cov=True)
            p = (1 - scene.r) / 2
            out["cutoff_fit"].update(
                {
                    "c": float(slope),
                    "c_err": float(math.sqrt(cov[0, 0])),
                    "c_theory": 1 - p**2 - (1 - p) ** 2,  # Sec. VII, with int phi dx = 1
                }
            )
    out["wall_seconds"] = res["wall_seconds"]
    return out
