"""The homogeneous cooling state (HCS) of the nonlinear gas: engine ``hcs``.

The gas DSMC of :mod:`~cascade_theory.sim.gas` without injection, started from
a Maxwellian and observed in the scaled velocity ``c = v / v_T(t)``,
``v_T^2 = 2 <v^2> / d`` (the HCS is Eq. (cooling): ``f(v, t) = v_T^-d F(c)``).

Scaled frame
------------
The gas runs in chunks of one initial mean free time ``tau0``; after each
chunk the velocities are multiplied back to the initial mean square speed
(:meth:`GasState.set_velocities`), so the numbers never under-flow however far
the gas cools.  Rescaling ``v -> k v`` speeds every collision rate up by
``k^lam``, so a chunk of frame time ``dtau`` is the physical time
``dt = dtau (T / T_init)^(-lam/2)`` with ``T`` the physical temperature at the
chunk's start (exact, no approximation); the frame time counts mean free
times of the scaled gas, i.e. collisions per particle.

Observables (``run(scene)``)
----------------------------
- ``haff``: Eq. (haff) ``T(t) = T_a (1 + (t - t_a)/t0)^(-2/lam)`` (``lam = 0``:
  ``exp(-zeta t)``); in the scaling regime the scaled cooling rate
  ``zeta = -d ln T / d tau`` is constant, ``t0 = 2 / (lam zeta T_a^(lam/2))``;
  the exponent is fitted with ``t0`` from ``zeta`` and compared with ``2/lam``.
- ``a2 = <c^4> / <c^4>_Maxwell - 1`` (``<c^4>_M = d (d + 2) / 4``), averaged
  over the scaling regime.
- ``tail``: the scaled speed density ``F(c)`` (normalised as ``int F d^d c =
  1``) and a fit of ``ln F = ln C - A c^b`` above ``c = 2`` (and above ``c = 3``,
  to show the drift of ``b`` with the window), compared with ``lam`` of Eq. (psi).

Intervals are batch means: the scaling regime (after the warm-up fraction) is
cut into ``batches`` consecutive time blocks, one estimate per block, and the
95% interval is ``mean +- t_{B-1} sd / sqrt(B)`` (blocks much longer than the
velocity correlation time of a few collisions are nearly independent); the tail
exponent ``b`` uses the delete-one-block jackknife over the same blocks.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, stats

from .gas import GasState, paper_model, run_gas_until, warm_up

__all__ = [
    "C_EDGES",
    "EVIDENCE_SCENES",
    "SCAN_R",
    "TAIL_FROM",
    "CoolingFrame",
    "a2_first_sonine",
    "a2_maxwell_exact",
    "a2_of",
    "a2_sonine_b",
    "batch_interval",
    "chunk_cooling_rates",
    "haff_fit",
    "maxwellian_state",
    "run",
    "scaled_density",
    "tail_fit",
    "write_evidence",
    "write_figures",
]

C_EDGES = np.linspace(0.0, 20.0, 401)
"""Bins of the scaled speed c = |v| / v_T (width 0.05)."""
TAIL_FROM = (2.0, 3.0)
"""Lower edges of the two tail-fit windows (in c); the upper edge is the last bin with
at least ``MIN_COUNTS`` counts."""
MIN_COUNTS = 20


def a2_first_sonine(d: int, r: float) -> float:
    """a2 of the hard-sphere HCS in the first Sonine approximation (van Noije & Ernst 1998).

    ``a2 = 16 (1 - r)(1 - 2 r^2) / (9 + 24 d - r (41 - 8 d) + 30 r^2 (1 - r))``,
    T. P. C. van Noije and M. H. Ernst, Granular Matter 1, 57 (1998), Eq. (4.9)
    (in 3D it is half of the ``c*`` of Garzo & Dufty, PRE 59, 5895 (1999)).

    Examples
    --------
    >>> round(a2_first_sonine(3, 0.0), 6)  # 16 / 81
    0.197531
    """
    return 16 * (1 - r) * (1 - 2 * r * r) / (9 + 24 * d - r * (41 - 8 * d) + 30 * r * r * (1 - r))


def a2_sonine_b(d: int, r: float) -> float:
    """a2 of the hard-sphere HCS, first Sonine "method B" (Montanero & Santos 2000).

    ``a2 = 16 (1 - r)(1 - 2 r^2) / (25 + 24 d - r (57 - 8 d) - 2 (1 - r) r^2)``:
    the same truncation, but ``mu_4 / (1 + a2) = (d + 2) mu_2`` linearised in
    ``a2`` instead of ``mu_4 = (d + 2)(1 + a2) mu_2`` (derived exactly in
    ``tests/test_hcs_a2_independent.py``).  Attributed to J. M. Montanero and
    A. Santos, Granular Matter 2, 53 (2000) (reviewed with DSMC data by Santos &
    Montanero, Granular Matter 11, 157 (2009), arXiv:0812.3022); that this is
    their "method B" is from memory, their text could not be retrieved.

    Examples
    --------
    >>> round(a2_sonine_b(3, 0.0), 6)  # 16 / 97
    0.164948
    """
    return 16 * (1 - r) * (1 - 2 * r * r) / (25 + 24 * d - r * (57 - 8 * d) - 2 * (1 - r) * r * r)


def a2_maxwell_exact(d: int, r: float) -> float:
    """Exact a2 of the HCS of inelastic Maxwell molecules (``lam = 0``, uniform impact direction).

    ``a2 = 6 (1 - r)^2 / (4 d - 7 + 3 r (2 - r))`` (A. Santos, Physica A 321,
    442 (2003); the moment equations close for Maxwell molecules, and
    ``tests/test_hcs.py`` re-derives it from Eq. (rule) with sympy).

    Examples
    --------
    >>> a2_maxwell_exact(3, 0.5)
    0.20689655172413793
    """
    return 6 * (1 - r) ** 2 / (4 * d - 7 + 3 * r * (2 - r))


def a2_of(u: np.ndarray) -> float:
    """The fourth cumulant ``<c^4> / <c^4>_M - 1 = d <v^4> / ((d + 2) <v^2>^2) - 1``.

    Examples
    --------
    >>> u = np.random.default_rng(1).normal(size=(400000, 3))
    >>> abs(a2_of(u)) < 0.01  # a Maxwellian
    True
    """
    d = u.shape[1]
    s = np.sum(u * u, axis=1)
    return float(d * np.mean(s * s) / ((d + 2) * np.mean(s) ** 2) - 1)


def batch_interval(values) -> tuple[float, list[float]]:
    """Mean and 95% t-interval of batch estimates (one per time block).

    Examples
    --------
    >>> m, ci = batch_interval([1.0, 1.2, 0.8, 1.0])
    >>> m, [round(x, 4) for x in ci]
    (1.0, [0.7402, 1.2598])
    """
    x = np.asarray(values, dtype=float)
    half = stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x))
    m = float(x.mean())
    return m, [m - float(half), m + float(half)]


def maxwellian_state(model, particles: int, seed: int) -> GasState:
    """A gas state with Maxwellian velocities (unit variance per component, no net momentum)."""
    state = GasState(particles, model=model, seed=seed)
    u = np.random.default_rng(seed + 7919).normal(size=(particles, state.d))
    state.set_velocities(u - u.mean(axis=0))
    return state


@dataclass
class CoolingFrame:
    """The scaled frame of a freely cooling gas: physical time and temperature behind it.

    ``tau`` is frame time (initial mean free times), ``t`` physical time in the
    same unit, ``log_temp`` the physical log temperature relative to the frame's.
    """

    state: GasState
    m2: float = 0.0
    tau: float = 0.0
    t: float = 0.0
    log_temp: float = 0.0
    collisions: int = 0
    ledger_error: float = 0.0
    log_t_series: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self.m2 = float(np.mean(self.state.speed_squares()))

    def step(self, dtau: float) -> None:
        """Cool for frame time ``dtau`` (in tau0) and rescale back to the frame temperature."""
        s = self.state
        lam = s.lam
        run_gas_until(s, s.t + dtau * s.tau0, None, 0.0)
        self.ledger_error = max(self.ledger_error, s.ledger_error())
        self.collisions += s.collisions
        # The total momentum is zero up to round-off, but the rescaling multiplies that
        # residue by sqrt(T_init / T) each chunk while the thermal part stays fixed: left
        # alone it grows by a factor 10 per 2 decades of T and after about 30 decades the
        # gas is one drifting lump (measured: a2 -> -0.5).  It is removed at every chunk.
        u = s.u - s.u.mean(axis=0)
        m2_now = float(np.mean(np.sum(u * u, axis=1)))
        self.t += dtau * math.exp(-lam / 2 * self.log_temp)  # rates scale as T^(lam/2)
        self.log_temp += math.log(m2_now / self.m2)
        self.tau += dtau
        self.log_t_series.append((self.tau, self.t, self.log_temp))
        s.set_velocities(u * math.sqrt(self.m2 / m2_now))

    def scaled(self) -> np.ndarray:
        """The scaled speeds c = |v| / v_T of every particle."""
        s2 = self.state.speed_squares()
        return np.sqrt(s2 * self.state.d / (2 * np.mean(s2)))


def scaled_density(counts: np.ndarray, d: int, edges: np.ndarray = C_EDGES):
    """Bin centres and the density ``F(c)`` with ``int F d^d c = 1`` from speed counts.

    Examples
    --------
    >>> c = np.linalg.norm(np.random.default_rng(2).normal(size=(200000, 2)), axis=1)
    >>> x, F = scaled_density(np.histogram(c / math.sqrt(2), C_EDGES)[0], 2)  # v_T^2 = 2
    >>> bool(abs(F[10] / (math.exp(-x[10] ** 2) / math.pi) - 1) < 0.05)  # pi^(-d/2) e^(-c^2)
    True
    """
    area = 2 * math.pi ** (d / 2) / math.gamma(d / 2)  # surface of the unit sphere
    shell = area * (edges[1:] ** d - edges[:-1] ** d) / d
    centres = 0.5 * (edges[1:] + edges[:-1])
    total = max(float(np.sum(counts)), 1.0)
    return centres, np.asarray(counts, dtype=float) / (total * shell)


def _fit_stretched(counts, d: int, c_lo: float) -> tuple[float, float, float] | None:
    """(A, b, c_hi) of ln F = ln C - A c^b on bins with c >= c_lo and >= MIN_COUNTS counts."""
    x, F = scaled_density(counts, d)
    keep = np.nonzero(np.asarray(counts) >= MIN_COUNTS)[0]
    if keep.size == 0:
        return None
    top = keep[-1]
    sel = (x >= c_lo) & (np.arange(len(x)) <= top) & (np.asarray(counts) > 0)
    if np.count_nonzero(sel) < 6:
        return None
    xs, ys = x[sel], np.log(F[sel])
    err = 1 / np.sqrt(np.asarray(counts, dtype=float)[sel])  # Poisson error of ln F

    def model(c, lnC, A, b):
        return lnC - A * c**b

    try:
        popt, _ = optimize.curve_fit(model, xs, ys, p0=(ys[0], 1.0, 1.5), sigma=err, maxfev=20000)
    except RuntimeError:
        return None
    return float(popt[1]), float(popt[2]), float(x[top])


def tail_fit(block_counts: np.ndarray, d: int, lam: float) -> dict:
    """Fits of exp(-A c^b) to the pooled tail, with jackknife intervals, for each window.

    ``block_counts``: one row of counts on :data:`C_EDGES` per time block; the 95%
    interval of ``b`` is the delete-one-block jackknife (time blocks as the units).
    """
    pooled = block_counts.sum(axis=0)
    x, F = scaled_density(pooled, d)
    keep = np.nonzero(pooled >= MIN_COUNTS)[0]
    out: dict = {"c": x.tolist(), "F": F.tolist(), "counts": pooled.tolist(), "windows": []}
    if keep.size:
        top = keep[-1]
        peak = float(np.max(F[: top + 1]))
        out["c_max"] = float(x[top])
        out["decades"] = math.log10(peak / F[top]) if F[top] > 0 else math.nan
    for c_lo in TAIL_FROM:
        whole = _fit_stretched(pooled, d, c_lo)
        row = {"c_from": c_lo}
        if whole is not None:
            row.update({"A": whole[0], "b": whole[1], "c_to": whole[2]})
            # delete-one-block jackknife: one block's tail is too short for its own fit
            # (per-block fits of b are biased), the pooled fit without it is not
            leave_out = [_fit_stretched(pooled - blk, d, c_lo) for blk in block_counts]
            bs = np.array([f[1] for f in leave_out if f is not None])
            if len(bs) >= 3:
                B = len(bs)
                se = math.sqrt((B - 1) / B * float(np.sum((bs - bs.mean()) ** 2)))
                half = float(stats.t.ppf(0.975, B - 1)) * se
                row["b_ci"] = [whole[1] - half, whole[1] + half]
        row["b_psi"] = lam  # Eq. (psi): psi(z) ~ exp(-|z|^lam)
        out["windows"].append(row)
    return out


def chunk_cooling_rates(tau: np.ndarray, lnT: np.ndarray, lam: float) -> np.ndarray:
    """The cooling coefficient ``zeta`` of each chunk, ``dT/dt = -zeta T^(1 + lam/2)`` (Eq. (haff)).

    A chunk of frame time ``dtau`` starts at the frame temperature and runs the gas
    for that time, cooling as it goes, so its drop is not ``zeta dtau`` but, solving
    Haff's equation over the chunk, ``ln(T_0/T_1) = (2/lam) ln(1 + lam zeta dtau / 2)``:
    ``zeta = (2 / (lam dtau)) (exp(lam ln(T_0/T_1) / 2) - 1)``.  For ``lam = 0`` (and
    as ``dtau -> 0``) it is the plain ``ln(T_0/T_1) / dtau``; the plain quotient with
    chunks of a mean free time under-estimates zeta of hard spheres by tens of percent,
    which biased Haff's ``t0`` and the early blocks' exponent.

    Examples
    --------
    >>> rates = chunk_cooling_rates(np.array([0.0, 1.0]), np.array([0.0, -2 * math.log(1.5)]), 1.0)
    >>> round(float(rates[0]), 12)  # lam = 1: T = (1 + t/2)^-2 over dtau = 1, zeta = 1
    1.0
    """
    dtau, drop = np.diff(tau), -np.diff(lnT)
    if lam == 0:
        return drop / dtau
    return 2 / (lam * dtau) * np.expm1(lam * drop / 2)


def haff_fit(series, lam: float, t_from: float, batches: int) -> dict:
    """Haff's law on the scaling regime (frame time ``tau >= t_from``) of a cooling series.

    ``series`` rows are ``(tau, t, ln T)``.  The scaled cooling rate
    ``zeta`` (``dT/dt = -zeta T^(1 + lam/2)``, :func:`chunk_cooling_rates`) per block
    gives ``zeta`` with an interval; with
    ``t0 = 2 / (lam zeta T_a^(lam/2))`` the exponent ``m`` of
    ``T = T_a (1 + (t - t_a)/t0)^(-m)`` is fitted and compared with ``2/lam``.
    """
    arr = np.array([row for row in series if row[0] >= t_from - 1e-9])
    tau, t, lnT = arr[:, 0], arr[:, 1], arr[:, 2]
    blocks = np.array_split(np.arange(len(tau)), batches)
    rate = chunk_cooling_rates(tau, lnT, lam)
    zetas = [
        float(np.sum(rate[b[:-1]] * np.diff(tau[b])) / (tau[b[-1]] - tau[b[0]]))
        for b in blocks
        if len(b) > 1
    ]
    zeta, zeta_ci = batch_interval(zetas)
    out = {"zeta": zeta, "zeta_ci": zeta_ci, "t_a": float(t[0]), "T_a": float(math.exp(lnT[0]))}
    if lam == 0:  # Eq. (haff), lam -> 0: exponential decay in physical time (= frame time)
        out["law"] = "T = T_a exp(-zeta (t - t_a))"
        resid = lnT - (lnT[0] - zeta * (t - t[0]))
    else:
        t0 = 2 / (lam * zeta * math.exp(lam / 2 * lnT[0]))
        xs = np.log1p((t - t[0]) / t0)
        slopes = [-(lnT[b[-1]] - lnT[b[0]]) / (xs[b[-1]] - xs[b[0]]) for b in blocks if len(b) > 1]
        m, m_ci = batch_interval(slopes)
        fit = float(-np.polyfit(xs, lnT - lnT[0], 1)[0])
        resid = lnT - (lnT[0] - 2 / lam * xs)  # Eq. (haff): T ~ t^(-2/lam)
        out.update({"law": "T = T_a (1 + (t - t_a)/t0)^(-m)", "t0": t0, "m_fit": fit})
        out.update({"m": m, "m_ci": m_ci, "m_theory": 2 / lam})
    out["max_abs_ln_residual"] = float(np.max(np.abs(resid)))
    out["span_decades_T"] = float((lnT[0] - lnT[-1]) / math.log(10))
    return out


@dataclass
class _Cooling:
    """What a cooling run recorded: per-chunk a2, block histograms of c."""

    a2: list = field(default_factory=list)
    a2_tau: list = field(default_factory=list)
    block_counts: np.ndarray | None = None


def _cool(scene, frame: CoolingFrame, progress) -> tuple[_Cooling, bool]:
    """Run the cooling phase chunk by chunk; returns the record and whether it was interrupted."""
    steps = max(round(scene.duration), 2)
    t_meas = scene.warmup * steps
    rec = _Cooling(block_counts=np.zeros((scene.batches, len(C_EDGES) - 1)))
    try:
        for k in range(steps):
            frame.step(1.0)
            if frame.tau >= t_meas - 1e-9:
                c = frame.scaled()
                rec.a2.append(a2_of(frame.state.u))
                rec.a2_tau.append(frame.tau)
                block = min(
                    scene.batches - 1, int(scene.batches * (frame.tau - t_meas) / (steps - t_meas))
                )
                rec.block_counts[block] += np.histogram(c, C_EDGES)[0]
            if progress:
                progress(k + 1, steps)
    except KeyboardInterrupt:
        return rec, True
    return rec, False


def _a2_summary(rec: _Cooling, scene) -> dict:
    blocks = np.array_split(np.asarray(rec.a2), scene.batches)
    a2, ci = batch_interval([b.mean() for b in blocks if len(b)])
    out = {"a2": a2, "a2_ci": ci, "a2_samples": len(rec.a2)}
    d, r, lam = scene.d, scene.r, scene.lam
    if lam == 1.0:
        out["a2_sonine_vne"] = a2_first_sonine(d, r)
        out["a2_sonine_b"] = a2_sonine_b(d, r)
    elif lam == 0.0:
        out["a2_exact"] = a2_maxwell_exact(d, r)
    return out


def run(scene, progress: Callable[[int, int], None] | None = None) -> dict:
    """Run an ``hcs`` scene: the freely cooling gas from a Maxwellian, in scaled velocity.

    Examples
    --------
    >>> from cascade_theory.sim.scene import scene_from_dict
    >>> s = scene_from_dict({"scene": {"engine": "hcs", "d": 3, "lam": 0.0, "r": 0.5,
    ...                      "particles": 20000, "duration": 30, "batches": 5}})
    >>> res = run(s)
    >>> res["partial"], bool(abs(res["a2"] - res["a2_exact"]) < 0.1)
    (False, True)
    """
    model = paper_model(scene.collision)
    compile_seconds = warm_up(model, None)
    start = time.perf_counter()
    frame = CoolingFrame(maxwellian_state(model, scene.particles, scene.seed))
    rec, interrupted = _cool(scene, frame, progress)
    out = {"collisions": frame.collisions, "tau0": frame.state.tau0, "t_reached": frame.tau}
    out["partial"] = interrupted
    if interrupted:
        out["partial_reason"] = f"interrupted at tau = {frame.tau:g} of {scene.duration:g} tau0"
    out["energy_ledger_error"] = frame.ledger_error
    if len(rec.a2) >= 2 * scene.batches:
        out.update(_a2_summary(rec, scene))
        t_from = rec.a2_tau[0]
        out["haff"] = haff_fit(frame.log_t_series, scene.lam, t_from, scene.batches)
        out["tail"] = tail_fit(rec.block_counts, scene.d, scene.lam)
    else:
        out["reasons"] = {"a2": "too few samples in the scaling regime (run ended early)"}
    wall = time.perf_counter() - start
    out.update({"wall_seconds": wall + compile_seconds, "compile_seconds": compile_seconds})
    out["collisions_per_second"] = frame.collisions / wall if wall > 0 else 0.0
    return out


EVIDENCE_SCENES = (
    "hcs-2d-hard-spheres",
    "hcs-3d-hard-spheres",
    "hcs-3d-maxwell",
    "crossover-2d-hard-spheres",
)
SCAN_R = (0.2, 0.4, 0.6, 0.8, 0.9)
"""Restitution coefficients of the a2(r) scan (hard spheres, d = 2 and 3; r = 0 is the scene)."""


def _trim(res: dict) -> dict:
    """A result without the bulky parts: the tail density only up to its last counted bin."""
    out = {k: v for k, v in res.items() if k not in ("scene",)}
    tail = out.get("tail")
    if tail and "c_max" in tail:
        top = round(tail["c_max"] / (C_EDGES[1] - C_EDGES[0])) + 1
        out["tail"] = {**tail, **{k: tail[k][:top] for k in ("c", "F", "counts")}}
    return out


def _scan(d: int) -> list[dict]:
    from .scene import load_scene

    base = load_scene(f"hcs-{d}d-hard-spheres")
    rows = []
    for r in SCAN_R:
        scene = base.replace(r=r, particles=50000, duration=100.0)
        res = run(scene)
        rows.append({"d": d, "r": r, **{k: res[k] for k in ("a2", "a2_ci", "a2_sonine_vne")}})
        rows[-1]["a2_sonine_b"] = res["a2_sonine_b"]
    return rows


def write_evidence(path=None) -> str:
    """Run the evidence scenes and the a2(r) scans; write ``cascade_theory/data/hcs.json``.

    Takes about 6 minutes on the reference machine (two cores shared).
    """
    import json
    from pathlib import Path

    from .provenance import current_provenance
    from .run import simulate

    start = time.perf_counter()
    path = Path(path) if path else Path(__file__).resolve().parent.parent / "data" / "hcs.json"
    scenes = {name: _trim(dict(simulate(name))) for name in EVIDENCE_SCENES}
    scan = _scan(2) + _scan(3)
    data = {
        "_provenance": current_provenance(EVIDENCE_SCENES),
        "scenes": scenes,
        "a2_scan": scan,
        "wall_seconds": time.perf_counter() - start,
    }
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    tmp.replace(path)
    return str(path)


def write_figures(data: dict, folder) -> list[str]:
    """The figures of docs/cooling.md (HCS and Crossover sections) from ``hcs.json`` data.

    With a ``switchoff`` record in the crossover scene also
    ``gas-switchoff-collapse.png`` (:func:`~cascade_theory.sim.switchoff.switchoff_figure`).
    """
    import matplotlib

    matplotlib.use("Agg")
    from pathlib import Path

    import matplotlib.pyplot as plt

    folder = Path(folder)
    names = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in EVIDENCE_SCENES[:3]:
        tail = data["scenes"][name]["tail"]
        c, F = np.array(tail["c"]), np.array(tail["F"])
        ax.semilogy(c[F > 0], F[F > 0], ".", ms=3, label=name)
    cc = np.linspace(0, 6, 200)
    for d in (2, 3):
        ax.semilogy(cc, np.exp(-cc * cc) / math.pi ** (d / 2), "k:", lw=0.8)
    ax.set(xlabel="c = v / v_T", ylabel="F(c)", ylim=(1e-9, 1), title="HCS: scaled distributions")
    ax.legend(fontsize=7)
    names.append(_save(fig, folder / "hcs-tails.png"))
    fig, ax = plt.subplots(figsize=(6, 4))
    rr = np.linspace(0, 1, 101)
    for d, mark in ((2, "o"), (3, "s")):
        rows = [{"r": 0.0, **data["scenes"][f"hcs-{d}d-hard-spheres"]}]
        rows += [row for row in data["a2_scan"] if row["d"] == d]
        r = np.array([row["r"] for row in rows])
        a2 = np.array([row["a2"] for row in rows])
        err = np.array([(row["a2_ci"][1] - row["a2_ci"][0]) / 2 for row in rows])
        ax.errorbar(r, a2, err, fmt=mark, ms=4, label=f"DSMC d = {d}")
        ax.plot(
            rr, [a2_first_sonine(d, x) for x in rr], "-", lw=0.8, label=f"van Noije-Ernst d = {d}"
        )
        ax.plot(rr, [a2_sonine_b(d, x) for x in rr], "--", lw=0.8, label=f"method B d = {d}")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="r", ylabel="a2", title="HCS fourth cumulant, hard spheres")
    ax.legend(fontsize=7)
    names.append(_save(fig, folder / "hcs-a2.png"))
    rows = data["scenes"]["crossover-2d-hard-spheres"]["crossover"]
    tau = np.array([row["tau"] for row in rows])
    fig, ax = plt.subplots(figsize=(6, 4))
    for key in ("rho", "a2", "ks"):
        y = np.array([row[key] for row in rows])
        ax.loglog(tau[1:], np.abs(y[1:]), label=key)
    ax.set(xlabel="mean free times after switch-off", title="Crossover: driven 2D hard spheres")
    ax.legend(fontsize=8)
    names.append(_save(fig, folder / "hcs-crossover.png"))
    switchoff = data["scenes"]["crossover-2d-hard-spheres"].get("switchoff", {})
    if "collapse" in switchoff:  # the branched switch-offs collapsed onto phi_d
        from .switchoff import switchoff_figure

        names.append(switchoff_figure(switchoff, folder / "gas-switchoff-collapse.png"))
    return names


def _save(fig, path) -> str:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return str(path)


def main(argv: list[str] | None = None) -> int:
    """``python -m cascade_theory.sim.hcs --write``: regenerate ``cascade_theory/data/hcs.json``."""
    argv = sys.argv[1:] if argv is None else argv
    if argv != ["--write"]:
        print("usage: python -m cascade_theory.sim.hcs --write", file=sys.stderr)
        return 2
    import json
    from pathlib import Path

    path = write_evidence()
    figures = Path(__file__).resolve().parent.parent.parent / "docs" / "figures"
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    print(f"wrote {path}", *write_figures(data, figures), sep="\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
