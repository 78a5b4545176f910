"""The driven gas's approach to Eq. (main): local exponents against V/v0, extrapolated.

Sec. VI of the paper: the driven gas has a power-law tail ``f ~ v^-sigma`` between the
typical speed ``v0`` and the injection scale ``V``.  A finite range bends it at both
ends, so an exponent measured at finite ``V/v0`` is a *local* exponent.  This module
measures it along a gamma scan (smaller injection rates give larger ``V/v0``) and
extrapolates it to ``V/v0 -> oo``.

Local exponent
--------------
Per replica run, one truncated power law is fitted by binned maximum likelihood to the
pooled speed histograms of ``simulate``'s snapshots over the central half of the log
range, ``[v0 x^(1/4), v0 x^(3/4)]`` with ``x = V/v0`` (:func:`pooled_exponent`).  The
error of a rate is the scatter of its replicas; the mean of 20 time blocks' fits is
kept as a cross-check.  The window's edges move away from both ``v0`` and ``V`` as
``x`` grows, so corrections from the core (a power ``(v0/v)^c``) and from the
injection end (a power of ``v/V``) both vanish, like ``x^(-c/4)``.  One-dimensional
hard spheres: the tail is a power law times a modulation periodic in ``ln v`` with
period ``ln 2`` (a head-on completely inelastic collision halves the speed), and the
modulation is part of the fitted model (:func:`modulation`) over the wide window
``[4 v0, V/4]`` (several periods).

Extrapolation
-------------
``sigma_local = sigma_inf + a x^-w`` with ``w`` derived
(:func:`~cascade_theory.driven.corrections.window_exponents`), weighted least squares
(:func:`fit_fixed_power`).  Its error is the larger of the covariance error (scaled by
``sqrt(chi^2/dof)`` when that exceeds 1) and the leave-one-rate-out jackknife
(:func:`jackknife_error`), which does not trust the points' own errors: with a few
replicas per rate a point whose scatter came out small by chance would otherwise pin
the fit.  Each of the two ensembles is extrapolated alone as well
(:func:`ensemble_extrapolations`), the test that this error is honest.  The fits
``sigma_inf + a / ln x`` (:func:`fit_log_correction`) and ``sigma_inf + a x^-w`` with
``w`` free (:func:`fit_power_correction`) are reported for comparison.

Only ``simulate``, ``scene_from_dict`` and ``load_scene`` of the simulation package
are used, and Eq. (main) from :mod:`cascade_theory.driven.exponent`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "ENSEMBLES",
    "LONG_RANGE",
    "SCANS",
    "THERMAL_LINES",
    "Point",
    "cascade_estimate",
    "central_window",
    "combine_point",
    "convergence_markdown",
    "ensemble_agreement",
    "ensemble_extrapolations",
    "fit_extrapolation",
    "fit_fixed_power",
    "fit_log_correction",
    "fit_power_correction",
    "fit_window",
    "jackknife_error",
    "local_exponent",
    "long_range_thermal",
    "main",
    "measure_replica",
    "modulated_fit",
    "modulation",
    "particles_at",
    "plot_convergence",
    "pooled_exponent",
    "replica_tasks",
    "run_replicas",
    "scan_entry",
    "scan_points",
    "thermal_comparison",
]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)

# The scans (issue 18, item 2; ensembles and range, issue 28): base scene, injection
# rates, particles per replica, replicas per ensemble, and the lottery awards of one
# replica's measured half (the duration per rate follows: awards / (rate N / 2)).  Four
# replicas of N = 5000 cost what one run of N = 20000 did, over the same duration; each
# ensemble has eight (2D hard spheres: eight of N = 20000 since the second generation's
# two extrapolations 3.1 errors apart, docs/convergence.md: four gave errors with 3 dof).
SCANS: dict = {
    "convergence-2d-maxwell": {
        "d": 2,
        "lam": 0.0,
        "particles": 5000,
        "replicas": 8,
        "awards": 1000,
        "rates": [1e-3, 3e-4, 1e-4, 3e-5, 1e-5],
    },
    "convergence-2d-hard-spheres": {
        "d": 2,
        "lam": 1.0,
        # N = 5000 gave a tail 0.1 below the thermal cascade's from V/v0 ~ 900 on, which
        # N = 20000 at the same gamma did not (docs/convergence.md): a finite-N effect
        "particles": 20000,
        "replicas": 8,
        "awards": 12000,  # 3x: the central window is sparse in hard spheres
        "rates": [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 2.5e-6],
        # At gamma = 1.5e-6, N = 20000 (V/v0 = 3026) gave 4.096 +- 0.022, 0.060 +- 0.022 below
        # the thermal cascade, and 8 replicas of N = 80000 at 2.5e-6 (V/v0 = 3085) gave 4.165
        # +- 0.015, on it: the finite-N effect N = 5000 showed from V/v0 ~ 900 on
        # (docs/convergence.md).  The largest range runs with N = 80000 (awards per particle
        # kept, so 48000).
        "particles_at": {2.5e-6: 80000},
    },
    "convergence-3d-hard-spheres": {
        "d": 3,
        "lam": 1.0,
        "particles": 5000,
        "replicas": 8,
        "awards": 3000,  # 3x: the central window is sparse in hard spheres
        "rates": [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 2.5e-6, 1e-6],
    },
    "convergence-1d-hard-spheres": {
        "d": 1,
        "lam": 1.0,
        "particles": 5000,
        "replicas": 8,
        "awards": 1000,
        "rates": [3e-3, 1e-3, 3e-4, 1e-4, 3e-5],  # V/v0 >= 64: two periods in [4 v0, V/4]
        "period": math.log(2),  # v -> v/2 in a head-on completely inelastic collision
    },
}
ENSEMBLES = (1, 2)
"""The base seeds of the two independent ensembles of every scan (replica seeds from
:func:`~cascade_theory.sim.run.replica_seeds` of each)."""
THERMAL_LINES = 40000
"""Lines of the thermal-target cascade run beside each gas replica (20 batches)."""
LONG_RANGE = (1e2, 1e3, 1e4, 1e5)
"""``V/v0`` of the thermal cascade with a Maxwellian bulk: the linear theory's approach."""


@dataclass(frozen=True)
class Point:
    """One rate of a scan: ``V/v0``, the local exponent and its standard error.

    With ``replicas > 1`` the values are the replicas' means, ``sem`` is their
    scatter (standard deviation over ``sqrt(replicas)``) and ``sem_blocks`` the time
    blocks' error combined over replicas, kept as a cross-check; ``sigma_thermal``
    and ``sem_thermal`` are the same for the thermal-target cascade run beside
    each replica (:mod:`cascade_theory.sim.thermal`).
    """

    rate: float
    V_over_v0: float
    sigma_local: float
    sem: float
    sigma_engine: float | None
    sem_engine: float | None
    wall_seconds: float
    modulation: dict | None = None
    replicas: int = 1
    sem_blocks: float | None = None
    sigma_thermal: float | None = None
    sem_thermal: float | None = None


def _bin_log_masses(edges_ln: np.ndarray, k: float, a: float, b: float, omega: float):
    """Log of the integral over each bin (x = ln v) of exp((1-k) x + a cos(w x) + b sin(w x))."""
    lo, hi = edges_ln[:-1], edges_ln[1:]
    half = 0.5 * (hi - lo)
    x = 0.5 * (hi + lo)[:, None] + half[:, None] * _GL_X[None, :]
    x0 = edges_ln[0]
    expo = (1 - k) * (x - x0) + a * np.cos(omega * x) + b * np.sin(omega * x)
    top = expo.max()
    return np.log(half * (np.exp(expo - top) @ _GL_W)) + top


def modulated_fit(
    counts: np.ndarray, edges: np.ndarray, period: float | None = None
) -> tuple[float, float, float]:
    """Binned maximum likelihood of ``v^-k exp(a cos(2 pi ln v / P) + b sin(...))``.

    Returns ``(k, a, b)`` (``a = b = 0`` without a period).  ``counts`` are the
    counts in the bins between consecutive ``edges``; the density is per unit ``v``.

    Examples
    --------
    >>> edges = np.logspace(0, 2, 21)
    >>> x = np.log(edges)
    >>> masses = np.diff(edges ** -1.5) / -1.5  # int v^-2.5 dv
    >>> k, a, b = modulated_fit(1e6 * masses / masses.sum(), edges)
    >>> round(k, 6)
    2.5
    """
    from scipy.optimize import minimize, minimize_scalar

    counts = np.asarray(counts, dtype=float)
    edges_ln = np.log(np.asarray(edges, dtype=float))
    omega = 2 * math.pi / period if period else 0.0

    def nll(k, a=0.0, b=0.0):
        logm = _bin_log_masses(edges_ln, k, a, b, omega)
        top = logm.max()
        return -float(np.sum(counts * (logm - top - np.log(np.sum(np.exp(logm - top))))))

    first = minimize_scalar(nll, bounds=(-10, 30), method="bounded", options={"xatol": 1e-10})
    if not period:
        return float(first.x), 0.0, 0.0
    res = minimize(
        lambda par: nll(*par),
        [first.x, 0.0, 0.0],
        method="Nelder-Mead",
        options={"xatol": 1e-9, "fatol": 1e-10, "maxiter": 4000},
    )
    return float(res.x[0]), float(res.x[1]), float(res.x[2])


def central_window(v0: float, V: float) -> tuple[float, float]:
    """The central half of the log range between ``v0`` and ``V``.

    Examples
    --------
    >>> [round(x, 6) for x in central_window(1.0, 1e4)]
    [10.0, 1000.0]
    """
    x = V / v0
    return v0 * x**0.25, v0 * x**0.75


def _window_bins(edges: np.ndarray, window: tuple[float, float], minimum: int = 4):
    """``(i, j)``: the bins ``i .. j - 1`` wholly inside ``window`` (at least ``minimum``)."""
    lo, hi = window
    idx = np.nonzero((edges[:-1] >= lo * (1 - 1e-12)) & (edges[1:] <= hi * (1 + 1e-12)))[0]
    if len(idx) < minimum:
        raise ValueError(f"window [{lo:.4g}, {hi:.4g}] holds fewer than {minimum} bins")
    return int(idx[0]), int(idx[-1]) + 1


def fit_window(v0: float, V: float, period: float | None = None) -> tuple[float, float]:
    """The fitting window of a scan: the central half of ``ln(V/v0)``, or ``[4 v0, V/4]``.

    With a period (1D hard spheres) the wide window spans several periods of the
    modulation, which is fitted.

    Examples
    --------
    >>> fit_window(1.0, 1e4), fit_window(1.0, 1e4, 0.69)
    ((10.0, 1000.0), (4.0, 2500.0))
    """
    return (4 * v0, V / 4) if period else central_window(v0, V)


def cascade_estimate(batch_counts, edges, d: int, window, period=None) -> tuple[float, float]:
    """A cascade's local exponent: the pooled fit and the batches' standard error.

    Examples
    --------
    >>> edges = np.logspace(-1, 3, 41)
    >>> masses = np.diff(edges ** -2.0) / -2.0  # speed density v^-3: sigma = 4 in d = 2
    >>> [round(v, 6) for v in cascade_estimate(np.array([masses] * 3), edges, 2, (1, 100))]
    [4.0, 0.0]
    """
    _, sem = local_exponent(batch_counts, edges, d, window, period)
    return pooled_exponent(np.sum(batch_counts, axis=0), edges, d, window, period), sem


def local_exponent(
    block_counts: np.ndarray,
    edges: np.ndarray,
    d: int,
    window: tuple[float, float],
    period: float | None = None,
) -> tuple[float, float]:
    """``(sigma, sem)``: the block mean of ``k + d - 1`` fitted in ``window``, and its error.

    Only bins wholly inside the window are used; ``sigma = k + d - 1`` since the speed
    density is ``S_d v^(d-1) f(v)``.

    Examples
    --------
    >>> edges = np.logspace(-1, 3, 41)
    >>> masses = np.diff(edges ** -2.0) / -2.0  # speed density v^-3: sigma = 4 in d = 2
    >>> s, sem = local_exponent(np.array([1e6 * masses] * 3), edges, 2, (1, 100))
    >>> round(s, 6), round(sem, 6)
    (4.0, 0.0)
    """
    i, j = _window_bins(edges, window)
    sub = edges[i : j + 1]
    est = np.array([modulated_fit(c[i:j], sub, period)[0] + d - 1 for c in block_counts])
    return float(est.mean()), float(est.std(ddof=1) / math.sqrt(len(est)))


def pooled_exponent(
    counts: np.ndarray, edges: np.ndarray, d: int, window: tuple[float, float], period=None
) -> float:
    """``k + d - 1`` fitted once to the pooled ``counts`` in ``window`` (the replicas' estimate).

    One binned maximum-likelihood fit of all the counts of a run, rather than the
    mean of per-block fits (:func:`local_exponent`): where the window's upper bins
    hold a few counts per block, the per-block fits are biased (upwards, for a
    falling power law: tests/sim/test_convergence.py measures it), and their mean
    keeps the bias however many blocks there are.  The error then comes from the
    scatter of independent replicas, not from the blocks.

    Examples
    --------
    >>> edges = np.logspace(-1, 3, 41)
    >>> masses = np.diff(edges ** -2.0) / -2.0  # speed density v^-3: sigma = 4 in d = 2
    >>> round(pooled_exponent(1e6 * masses, edges, 2, (1, 100)), 6)
    4.0
    """
    i, j = _window_bins(edges, window)
    sub = edges[i : j + 1]
    return modulated_fit(np.asarray(counts)[i:j], sub, period)[0] + d - 1


def particles_at(spec: dict, rate: float) -> int:
    """The particles of a scan's replicas at ``rate``: ``particles``, or ``particles_at[rate]``.

    Examples
    --------
    >>> particles_at({"particles": 20000, "particles_at": {2.5e-6: 80000}}, 2.5e-6)
    80000
    >>> particles_at({"particles": 5000}, 1e-3)
    5000
    """
    return int(spec.get("particles_at", {}).get(rate, spec["particles"]))


def _scene_dict(name: str, spec: dict, rate: float, snapshots: int, seed: int) -> dict:
    n = particles_at(spec, rate)
    # lottery awards in the measured half, per particle as for spec["particles"]
    awards = spec.get("awards", 4000) * n / spec["particles"]
    duration = awards / (rate * n * 0.5)
    times = [duration * (0.5 + 0.5 * (k + 1) / snapshots) for k in range(snapshots)]
    return {
        "scene": {
            "name": f"{name}-{rate:g}",
            "engine": "gas",
            "d": spec["d"],
            "lam": spec["lam"],
            "r": 0.0,
            "particles": n,
            "seed": seed,
            "duration": duration,
            "warmup": 0.5,
        },
        "effects": {"injection": {"kind": "lottery", "rate": rate}},
        "observe": {
            "tail_exponent": True,
            "distribution": True,
            "cutoff": True,
            "snapshots": times,
        },
    }


def _thermal_local(spec: dict, V: float, v0: float, edges, pooled, seed: int, blocks: int):
    """The thermal-target cascade beside a gas replica: its pooled and batch estimates.

    Same ``v0``, ``V``, window and estimator as the gas replica; the bulk is the
    replica's own measured speed distribution below ``u_cut``, half the window's
    lower edge (so the cascade's sink disturbs nothing in it).  Returns the pooled
    estimate and the batches' standard error (a cross-check).
    """
    from .thermal import Bulk, thermal_cascade

    d, period = spec["d"], spec.get("period")
    window = fit_window(v0, V, period)
    bulk = Bulk(edges, pooled, window[0] / 2)
    out = thermal_cascade(
        d, spec["lam"], 0.0, V, bulk, edges, lines=THERMAL_LINES, batches=blocks, seed=seed
    )
    return cascade_estimate(out["batch_counts"], edges, d, window, period)


def measure_replica(task: tuple) -> dict:
    """One gas replica of one rate, and the thermal-target cascade beside it.

    ``task = (name, spec, rate, seed)``.  Returns the replica's ``V_over_v0``, its
    local exponent (:func:`pooled_exponent` over the window: the central half of
    ``ln(V/v0)``, or with a period ``[4 v0, V/4]`` and the modulation fitted), the
    block mean and error of the same fit over 20 time blocks (a cross-check), the
    engine's own estimate, the modulation per block (with a period), the thermal
    cascade's pooled local exponent at the same ``v0``, ``V`` and window, the pooled
    speed histogram and the seconds.
    """
    import time

    from .run import simulate
    from .scene import scene_from_dict

    name, spec, rate, seed = task
    snapshots, blocks = 400, 20
    start = time.perf_counter()
    res = simulate(scene_from_dict(_scene_dict(name, spec, rate, snapshots, seed)))
    edges = np.asarray(res["histogram"]["edges"])
    snaps = np.array([s["counts"] for s in res["snapshots"]], dtype=float)
    block_counts = np.array([b.sum(axis=0) for b in np.array_split(snaps, blocks)])
    v0, V = res["v0"], res["V"]
    period = spec.get("period")
    window = fit_window(v0, V, period)
    pooled = snaps.sum(axis=0)
    s = pooled_exponent(pooled, edges, spec["d"], window, period)
    s_blocks, sem_blocks = local_exponent(block_counts, edges, spec["d"], window, period)
    wave = modulation(block_counts, edges, spec["d"], window, period) if period else None
    gas_seconds = time.perf_counter() - start
    th, th_sem = _thermal_local(spec, V, v0, edges, pooled, seed, blocks)
    return {
        "rate": rate,
        "seed": seed,
        "V_over_v0": V / v0,
        "v0": v0,
        "V": V,
        "pooled_counts": pooled.tolist(),  # the bulk of the thermal cascade
        "sigma_local": s,
        "sigma_blocks": s_blocks,
        "sem_blocks": sem_blocks,
        "sigma_engine": res.get("sigma_estimate"),
        "sem_engine": res.get("sigma_sem"),
        "modulation": wave,
        "sigma_thermal": th,
        "sem_thermal_batches": th_sem,
        "gas_seconds": gas_seconds,
        "wall_seconds": time.perf_counter() - start,
    }


def _mean_sem(values) -> tuple[float, float]:
    x = np.asarray(values, dtype=float)
    return float(x.mean()), float(x.std(ddof=1) / math.sqrt(len(x)))


def combine_point(rows: list[dict]) -> Point:
    """The replicas of one rate as one :class:`Point`: means, errors from their scatter.

    Examples
    --------
    >>> rows = [{"rate": 1e-3, "V_over_v0": 100.0, "sigma_local": s, "sem_blocks": 0.02,
    ...          "sigma_engine": None, "sem_engine": None, "modulation": None,
    ...          "sigma_thermal": s - 0.01, "wall_seconds": 1.0}
    ...         for s in (4.0, 4.1, 4.2, 4.1)]
    >>> pt = combine_point(rows)
    >>> round(pt.sigma_local, 9), round(pt.sem, 9), round(pt.sem_blocks, 9), pt.replicas
    (4.1, 0.040824829, 0.01, 4)
    """
    if len(rows) < 2:
        raise ValueError("a point needs at least 2 replicas for its scatter")
    R = len(rows)
    x, _ = _mean_sem([r["V_over_v0"] for r in rows])
    s, sem = _mean_sem([r["sigma_local"] for r in rows])
    th, th_sem = _mean_sem([r["sigma_thermal"] for r in rows])
    engine = (None, None)
    if all(r["sigma_engine"] is not None for r in rows):
        engine = _mean_sem([r["sigma_engine"] for r in rows])
    wave = None
    if rows[0]["modulation"]:
        wave = dict(rows[0]["modulation"])
        for key in ("sigma", "sigma_plain", "amplitude"):
            wave[key], wave[f"{key}_sem"] = _mean_sem([r["modulation"][key] for r in rows])
        wave["phase"] = float(np.mean([r["modulation"]["phase"] for r in rows]))
    blocks = math.sqrt(float(np.mean([r["sem_blocks"] ** 2 for r in rows])) / R)
    wall = float(sum(r["wall_seconds"] for r in rows))
    return Point(rows[0]["rate"], x, s, sem, *engine, wall, wave, R, blocks, th, th_sem)


def _scaled_error(cov: np.ndarray, chi2: float, dof: int) -> float:
    scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    return float(math.sqrt(cov[0, 0] * scale))


def fit_power_correction(x, y, sem) -> dict:
    """Fit ``y = s_inf + a x^-w`` (weighted least squares, ``w`` free).

    Returns ``sigma`` (``s_inf``), ``err`` (covariance error, scaled by
    ``sqrt(chi^2/dof)`` when that is above 1), ``a``, ``w``, ``chi2`` and ``dof``.

    Examples
    --------
    >>> x = np.array([10.0, 30, 100, 300, 1000, 3000])
    >>> fit = fit_power_correction(x, 3.2 + 0.5 * x**-0.4, np.full(6, 1e-3))
    >>> round(fit["sigma"], 6), round(fit["w"], 6), fit["dof"]
    (3.2, 0.4, 3)
    """
    from scipy.optimize import curve_fit

    x, y, sem = (np.asarray(v, dtype=float) for v in (x, y, sem))

    def model(xx, s_inf, a, w):
        return s_inf + a * xx**-w

    start = (y[-1], (y[0] - y[-1]) * x[0] ** 0.5, 0.5)
    par, cov = curve_fit(
        model,
        x,
        y,
        p0=start,
        sigma=sem,
        absolute_sigma=True,
        bounds=([-np.inf, -np.inf, 0.01], [np.inf, np.inf, 5.0]),
        maxfev=20000,
    )
    chi2 = float(np.sum(((y - model(x, *par)) / sem) ** 2))
    dof = len(x) - 3
    return {
        "sigma": float(par[0]),
        "err": _scaled_error(cov, chi2, dof),
        "a": float(par[1]),
        "w": float(par[2]),
        "chi2": chi2,
        "dof": dof,
    }


def _linear_fit(columns, y, sem) -> tuple[dict, np.ndarray]:
    """Weighted least squares of ``y = s_inf + sum_i a_i columns_i``: fit and parameters.

    The error of ``s_inf`` is scaled as in :func:`_scaled_error`.
    """
    y, sem = np.asarray(y, dtype=float), np.asarray(sem, dtype=float)
    A = np.column_stack([np.ones_like(y), *columns]) / sem[:, None]
    par, *_ = np.linalg.lstsq(A, y / sem, rcond=None)
    cov = np.linalg.inv(A.T @ A)
    chi2 = float(np.sum((A @ par - y / sem) ** 2))
    dof = len(y) - len(par)
    return {
        "sigma": float(par[0]),
        "err": _scaled_error(cov, chi2, dof),
        "a": float(par[1]),
        "chi2": chi2,
        "dof": dof,
    }, par


def fit_fixed_power(x, y, sem, w) -> dict:
    """Fit ``y = s_inf + a x^-w`` (or ``+ sum_i a_i x^-w_i``), the ``w`` fixed.

    Weighted linear least squares.  The form of the finite-range correction derived
    in :mod:`cascade_theory.driven.corrections` (``w`` from :func:`~cascade_theory.
    driven.corrections.window_exponents`); the error is scaled by ``sqrt(chi^2/dof)``
    when that exceeds 1.  ``a`` is the first amplitude (``amplitudes`` all of them).

    Examples
    --------
    >>> x = np.array([100.0, 1000, 10000])
    >>> fit = fit_fixed_power(x, 3.2 + 0.4 * x**-0.3, np.full(3, 1e-3), 0.3)
    >>> round(fit["sigma"], 9), round(fit["a"], 9), fit["w"], fit["dof"]
    (3.2, 0.4, 0.3, 1)
    """
    x = np.asarray(x, dtype=float)
    ws = [float(v) for v in np.atleast_1d(w)]
    fit, par = _linear_fit([x**-wi for wi in ws], y, sem)
    fit["amplitudes"] = [float(v) for v in par[1:]]
    fit["w"] = ws[0] if np.ndim(w) == 0 else ws
    return fit


def jackknife_error(x, y, sem, w) -> float:
    """Leave-one-rate-out jackknife error of ``sigma_inf`` in :func:`fit_fixed_power`.

    ``sqrt((n-1)/n * sum_i (s_i - mean s)^2)``, with ``s_i`` the fit without point
    ``i``.  It measures how much the limit depends on each rate, whatever the points'
    stated errors say, so it also catches a point whose error is too small, and part
    of a form that does not describe the points.  ``nan`` with fewer than four points
    (a fit without one point would have no degree of freedom).

    Examples
    --------
    Exact data give no spread; one displaced point gives more than the covariance
    error (already scaled by its chi-square) says:

    >>> x, e = np.array([100.0, 300, 1000, 3000, 10000]), np.full(5, 1e-3)
    >>> y = 3.2 + 0.4 * x**-0.3
    >>> float(jackknife_error(x, y, e, 0.3)) < 1e-12
    True
    >>> y[0] += 0.01
    >>> jackknife_error(x, y, e, 0.3) > fit_fixed_power(x, y, e, 0.3)["err"]
    True
    """
    x, y, sem = (np.asarray(v, dtype=float) for v in (x, y, sem))
    n = len(x)
    if n < 4:
        return math.nan
    keep = ~np.eye(n, dtype=bool)
    s = np.array([fit_fixed_power(x[k], y[k], sem[k], w)["sigma"] for k in keep])
    return float(math.sqrt((n - 1) / n * np.sum((s - s.mean()) ** 2)))


def fit_log_correction(x, y, sem) -> dict:
    """Fit ``y = s_inf + a / ln x`` (weighted linear least squares).

    Examples
    --------
    >>> x = np.array([10.0, 100, 1000])
    >>> fit = fit_log_correction(x, 2.0 + 1.0 / np.log(x), np.full(3, 1e-3))
    >>> round(fit["sigma"], 9), round(fit["a"], 9), fit["dof"]
    (2.0, 1.0, 1)
    """
    return _linear_fit([1 / np.log(np.asarray(x, dtype=float))], y, sem)[0]


def modulation(
    block_counts: np.ndarray, edges: np.ndarray, d: int, window: tuple[float, float], period: float
) -> dict:
    """The log-periodic modulation fitted with the power law, per block, over ``window``.

    Returns the block means (and standard errors) of the exponent with the modulation
    (``sigma``) and without (``sigma_plain``), and of the modulation's amplitude in
    ``log10`` counts (``amplitude``, from the mean cosine and sine coefficients).

    Examples
    --------
    >>> edges = np.logspace(0, 3, 31)
    >>> x = np.log(np.sqrt(edges[:-1] * edges[1:]))
    >>> counts = np.diff(edges) * np.exp(-3 * x + 0.5 * np.cos(2 * np.pi * x / np.log(2)))
    >>> m = modulation(np.array([1e6 * counts] * 3), edges, 1, (1, 1000), np.log(2))
    >>> 2.9 < m["sigma"] < 3.1 and m["amplitude"] > 0.1
    True
    """
    i, j = _window_bins(edges, window, minimum=1)
    sub = edges[i : j + 1]
    fits = np.array([modulated_fit(c[i:j], sub, period) for c in block_counts])
    plain = np.array([modulated_fit(c[i:j], sub)[0] for c in block_counts])
    root_b = math.sqrt(len(fits))
    a, b = fits[:, 1].mean(), fits[:, 2].mean()
    return {
        "window": [float(sub[0]), float(sub[-1])],
        "period_ln": float(period),
        "sigma": float(fits[:, 0].mean() + d - 1),
        "sigma_sem": float(fits[:, 0].std(ddof=1) / root_b),
        "sigma_plain": float(plain.mean() + d - 1),
        "sigma_plain_sem": float(plain.std(ddof=1) / root_b),
        "amplitude": float(math.hypot(a, b) / math.log(10)),
        "amplitude_sem": float(
            np.hypot(fits[:, 1].std(ddof=1), fits[:, 2].std(ddof=1)) / root_b / math.log(10)
        ),
        "phase": float(math.atan2(b, a)),
    }


def _usable(points: list[Point], period: float | None) -> list[Point]:
    """With a period, only runs whose window ``[4 v0, V/4]`` spans two periods (x >= 64)."""
    if not period:
        return list(points)
    return [pt for pt in points if pt.V_over_v0 >= 16 * math.exp(2 * period) * (1 - 1e-12)]


def _series(points: list[Point], period: float | None):
    """(x, sigma, sem) of a scan's usable points (with a period, x >= 64: :func:`_usable`).

    With a period the local exponent is the modulated fit over ``[4 v0, V/4]``, and a
    window shorter than two periods cannot tell the modulation from the slope.
    """
    use = _usable(points, period)
    return [pt.V_over_v0 for pt in use], [pt.sigma_local for pt in use], [pt.sem for pt in use]


def _weighted_mean(y, e) -> dict:
    """Weighted mean, its error (scaled by sqrt(chi2/dof) when above 1), chi2 and dof."""
    y, e = np.asarray(y, dtype=float), np.asarray(e, dtype=float)
    w = 1 / e**2
    mean = float(np.sum(w * y) / np.sum(w))
    chi2 = float(np.sum(w * (y - mean) ** 2))
    dof = len(y) - 1
    err = _scaled_error(np.array([[1 / float(np.sum(w))]]), chi2, dof)
    return {"mean": mean, "err": err, "chi2": chi2, "dof": dof}


def thermal_comparison(points: list[Point], period: float | None) -> dict | None:
    """Gas against the thermal-target cascade at the same ``V/v0``, rate by rate.

    At every rate, ``gas - thermal`` (error: both scatters combined) is what the
    nonlinear gas adds to the linear theory at that range.  Returns the rows and
    their weighted mean (error scaled by ``sqrt(chi2/dof)`` when above 1), with
    ``chi2`` of a constant difference; ``None`` when the points carry no thermal
    values.  (The limit itself comes from :func:`fit_fixed_power`: the
    difference need not be constant.)

    Examples
    --------
    >>> pts = [Point(1e-3, x, 3.2 + 1 / math.log(x), 0.01, None, None, 0.0, None, 4, 0.01,
    ...              3.2 + 1 / math.log(x) + dy, 0.01) for x, dy in ((100.0, 0.01), (1e3, -0.01))]
    >>> c = thermal_comparison(pts, None)
    >>> round(c["gas_minus_thermal"], 9), c["dof"], [round(r["z"], 6) for r in c["rates"]]
    (0.0, 1, [-0.707107, 0.707107])
    """
    use = [pt for pt in _usable(points, period) if pt.sigma_thermal is not None]
    if len(use) < 1:
        return None
    _, y, e = _series(use, period)
    diff = [yi - pt.sigma_thermal for yi, pt in zip(y, use, strict=True)]
    err = [math.hypot(ei, pt.sem_thermal) for ei, pt in zip(e, use, strict=True)]
    wm = _weighted_mean(diff, err)
    rows = [
        {
            "rate": pt.rate,
            "V_over_v0": pt.V_over_v0,
            "gas": yi,
            "thermal": pt.sigma_thermal,
            "thermal_sem": pt.sem_thermal,
            "gas_minus_thermal": di,
            "err": ei,
            "z": di / ei,
        }
        for pt, yi, di, ei in zip(use, y, diff, err, strict=True)
    ]
    return {
        "err": wm["err"],
        "gas_minus_thermal": wm["mean"],
        "chi2": wm["chi2"],
        "dof": wm["dof"],
        "rates": rows,
    }


def ensemble_agreement(ensembles: dict, period: float | None) -> dict:
    """Two independent ensembles of a scan, rate by rate: differences in combined errors.

    Returns the rows (``diff``, ``err``, ``z``), ``chi2`` (sum of ``z^2``), ``dof`` (the
    number of rates) and the chi-square p-value: the test that the errors are honest.

    Examples
    --------
    >>> a = [Point(1e-3, 100.0, 4.00, 0.03, None, None, 0.0)]
    >>> b = [Point(1e-3, 100.0, 4.04, 0.04, None, None, 0.0)]
    >>> r = ensemble_agreement({1: a, 2: b}, None)
    >>> round(r["rows"][0]["z"], 6), r["dof"]
    (-0.8, 1)
    """
    from scipy.stats import chi2 as chi2_dist

    (ka, a), (kb, b) = sorted(ensembles.items())
    rates = {pt.rate for pt in _usable(a, period)} & {pt.rate for pt in _usable(b, period)}
    a = [pt for pt in a if pt.rate in rates]
    b = [pt for pt in b if pt.rate in rates]
    _, ya, ea = _series(a, period)
    _, yb, eb = _series(b, period)
    rows = []
    for pa, ya_i, ea_i, yb_i, eb_i in zip(a, ya, ea, yb, eb, strict=True):
        err = math.hypot(ea_i, eb_i)
        rows.append({"rate": pa.rate, "diff": ya_i - yb_i, "err": err, "z": (ya_i - yb_i) / err})
    chi2 = float(sum(r["z"] ** 2 for r in rows))
    return {
        "ensembles": [ka, kb],
        "rows": rows,
        "chi2": chi2,
        "dof": len(rows),
        "p_value": float(chi2_dist.sf(chi2, len(rows))),
        "max_abs_z": float(max(abs(r["z"]) for r in rows)),
    }


def fit_extrapolation(x, y, sem, w) -> dict:
    """The scans' extrapolation: :func:`fit_fixed_power`, its error the larger of two.

    ``err`` is the larger of the covariance error (``err_covariance``, scaled by
    ``sqrt(chi^2/dof)`` when that exceeds 1) and the leave-one-rate-out jackknife
    (``err_jackknife``, :func:`jackknife_error`; with fewer than four points only the
    former).

    Examples
    --------
    >>> x = np.array([100.0, 300, 1000, 3000, 10000])
    >>> y = 3.2 + 0.4 * x**-0.3 + np.array([0.002, -0.001, 0.0, 0.001, -0.002])
    >>> fit = fit_extrapolation(x, y, np.full(5, 1e-3), 0.3)
    >>> fit["err"] == max(fit["err_covariance"], fit["err_jackknife"])
    True
    """
    fit = fit_fixed_power(x, y, sem, w)
    fit["err_covariance"] = fit["err"]
    fit["err_jackknife"] = jackknife_error(x, y, sem, w)
    if math.isfinite(fit["err_jackknife"]):
        fit["err"] = max(fit["err"], fit["err_jackknife"])
    return fit


def _extrapolation(x, y, e, exponents: dict | None, log: dict):
    """The derived-form fit (with ``exponents``), the extrapolation it gives and its text."""
    if exponents is None:
        how = (
            "extrapolation: weighted fit sigma_inf + a/ln x, error scaled by sqrt(chi2/dof) "
            "when above 1 (fit_power: sigma_inf + a x^-w with w free, for comparison)"
        )
        return None, {"sigma": log["sigma"], "err": log["err"]}, how
    fit = fit_extrapolation(x, y, e, exponents["leading"])
    how = (
        f"extrapolation: weighted fit sigma_inf + a x^-w with w = {exponents['leading']:.4f} "
        "derived (driven.corrections.window_exponents: the smallest of the core 1/2, the "
        "nonlinear (sigma - d)/4 and the injection end (s - Re kappa_1)/4); error the "
        "larger of the covariance error (scaled by sqrt(chi2/dof) when above 1) and the "
        "leave-one-rate-out jackknife; each ensemble extrapolated alone beside it; the gas "
        "against the thermal-target cascade at the same v0, V and window (thermal), and "
        "for comparison the fits sigma_inf + a/ln x (fit_log) and sigma_inf + a x^-w, w "
        "free (fit_power)"
    )
    return fit, {"sigma": fit["sigma"], "err": fit["err"]}, how


def ensemble_extrapolations(ensembles: dict, period: float | None, w: float) -> dict:
    """Each of two independent ensembles extrapolated alone, and their difference.

    The same fit and error as the scan's extrapolation (:func:`fit_extrapolation`).
    ``z`` is the difference in the combined errors and ``p_value`` its two-sided normal
    probability: the test that the extrapolation's error is honest, as
    :func:`ensemble_agreement` is for the points.

    Examples
    --------
    >>> xs = (100.0, 300.0, 1000.0, 3000.0, 10000.0)
    >>> a = [Point(1e-3, x, 3.20 + 0.4 * x**-0.3, 1e-3, None, None, 0.0) for x in xs]
    >>> b = [Point(1e-3, x, 3.21 + 0.4 * x**-0.3, 1e-3, None, None, 0.0) for x in xs]
    >>> r = ensemble_extrapolations({1: a, 2: b}, None, 0.3)
    >>> [round(f["sigma"], 6) for f in r["fits"]], round(r["diff"], 6), r["p_value"] < 1e-6
    ([3.2, 3.21], -0.01, True)
    """
    from scipy.stats import norm

    (ka, a), (kb, b) = sorted(ensembles.items())
    fits = [fit_extrapolation(*_series(pts, period), w) for pts in (a, b)]
    diff = fits[0]["sigma"] - fits[1]["sigma"]
    err = math.hypot(fits[0]["err"], fits[1]["err"])
    return {
        "ensembles": [ka, kb],
        "fits": [
            {key: f[key] for key in ("sigma", "err", "err_covariance", "err_jackknife", "chi2")}
            | {"dof": f["dof"]}
            for f in fits
        ],
        "diff": diff,
        "err": err,
        "z": diff / err,
        "p_value": float(2 * norm.sf(abs(diff / err))),
    }


def _method(spec: dict, ensembles: int, how: str) -> str:
    """The ``method`` text of a scan entry."""
    if spec.get("period"):
        local = (
            "binned MLE of v^-k exp(a cos(2 pi ln v/ln 2) + b sin(2 pi ln v/ln 2)) "
            "(the modulation fitted, not a systematic) over [4 v0, V/4]"
        )
    else:
        local = "binned MLE of v^-k over the central half of ln(V/v0), [v0 x^(1/4), v0 x^(3/4)]"
    runs = (
        f"{ensembles} independent ensembles of {spec.get('replicas', 1)} replicas per rate"
        if ensembles
        else "one run per rate"
    )
    more = "".join(f" (N = {n} at gamma = {r:g})" for r, n in spec.get("particles_at", {}).items())
    return (
        f"driven gas, r = 0, lottery injection, N = {spec['particles']}{more}, {runs} "
        f"{spec['rates']} ({spec.get('awards', 4000)} awards measured each); local exponent: "
        f"{local}, x = V/v0, per replica one fit to its pooled histogram of 400 snapshots "
        "(the mean of 20 time blocks' fits kept as a cross-check); error: the replicas' "
        f"scatter; {how}"
    )


def scan_entry(
    name: str,
    spec: dict,
    points: list[Point],
    ensembles: dict | None = None,
    long_range: list | None = None,
    exponents: dict | None = None,
) -> dict:
    """The ``convergence.json`` entry of one scan: points, extrapolation, the fits.

    ``points`` are the rates with every replica of both ensembles pooled;
    ``ensembles`` (base seed -> points) gives the agreement test of
    :func:`ensemble_agreement`; ``long_range`` the thermal cascade with a
    Maxwellian bulk at larger ``V/v0`` (:func:`long_range_thermal`).
    ``exponents`` (:func:`~cascade_theory.driven.corrections.window_exponents`) gives
    the derived form ``sigma_inf + a x^-w`` (``fit_theory``), which is then
    ``extrapolated``; without it the ``1/ln x`` fit is.  The thermal cascade's
    comparison (:func:`thermal_comparison`) is reported beside it, an independent check.

    Examples
    --------
    Synthetic points approaching 3.2 like ``1/ln x`` (no simulation is run):

    >>> pts = [Point(1e-3, x, 3.2 + 0.1 / math.log(x), 1e-3, None, None, 0.0)
    ...        for x in (100.0, 300.0, 1000.0, 3000.0)]
    >>> entry = scan_entry("demo", SCANS["convergence-2d-maxwell"], pts)
    >>> round(entry["extrapolated"]["sigma"], 9), round(entry["sigma_theory"], 4)
    (3.2, 3.1952)
    >>> "| demo |" in convergence_markdown({"scenes": {"demo": entry}})
    True
    """
    from .run import sigma_theory
    from .scene import scene_from_dict

    scene = scene_from_dict(_scene_dict(name, spec, spec["rates"][0], 1, 1))
    theory = sigma_theory(scene)
    period = spec.get("period")
    x, y, e = _series(points, period)
    power, log = fit_power_correction(x, y, e), fit_log_correction(x, y, e)
    thermal = thermal_comparison(points, period)
    theory_fit, extrapolated, how = _extrapolation(x, y, e, exponents, log)
    entry = {
        "d": int(spec["d"]),
        "lam": float(spec["lam"]),
        "r": 0.0,
        "sigma_theory": theory,
        "points": [
            {"V_over_v0": xi, "sigma_local": yi, "sem": ei}
            for xi, yi, ei in zip(x, y, e, strict=True)
        ],
        "extrapolated": extrapolated,
        "method": _method(spec, len(ensembles or {}), how),
        "fit_power": power,
        "fit_log": log,
        "fit_engine_log": _engine_fit(points),
        "runs": [asdict(pt) | {"particles": particles_at(spec, pt.rate)} for pt in points],
    }
    if thermal is not None:
        entry["thermal"] = thermal
    if theory_fit is not None:
        entry["fit_theory"] = theory_fit
        entry["window_exponents"] = exponents
    if ensembles:
        entry["ensembles"] = ensemble_agreement(ensembles, period)
        if exponents is not None:
            entry["ensembles"]["extrapolations"] = ensemble_extrapolations(
                ensembles, period, exponents["leading"]
            )
        entry["ensemble_runs"] = {
            str(k): [asdict(pt) for pt in pts] for k, pts in sorted(ensembles.items())
        }
    if long_range:
        entry["long_range_thermal"] = long_range
    return entry


def long_range_thermal(spec: dict, ranges=LONG_RANGE, seed: int = 7) -> list[dict]:
    """The thermal cascade with a Maxwellian bulk (median ``v0 = 1``) at ``V/v0 = ranges``.

    The linear theory's local exponent in the same window as the gas's, where no gas
    run reaches: it should approach Eq. (main) as ``V/v0`` grows.
    """
    from .observe import log_edges
    from .thermal import maxwellian_bulk, thermal_cascade

    d, period = spec["d"], spec.get("period")
    edges = log_edges(1e-6, 1e8, per_decade=10)  # the gas's bins
    rows = []
    for x in ranges:
        window = fit_window(1.0, x, period)
        out = thermal_cascade(
            d, spec["lam"], 0.0, float(x), maxwellian_bulk(d, 1.0, window[0] / 2), edges,
            lines=THERMAL_LINES, batches=20, seed=seed,
        )  # fmt: skip
        s, sem = cascade_estimate(out["batch_counts"], edges, d, window, period)
        rows.append({"V_over_v0": float(x), "sigma_local": s, "sem": sem})
    return rows


def _engine_fit(points: list[Point]) -> dict | None:
    """The same 1/ln extrapolation of the engine's own (KS-window) estimates."""
    usable = [pt for pt in points if pt.sigma_engine is not None]
    if len(usable) < 3:
        return None
    return fit_log_correction(
        [pt.V_over_v0 for pt in usable],
        [pt.sigma_engine for pt in usable],
        [pt.sem_engine for pt in usable],
    )


def _chi2_p(fit: dict) -> float:
    """The chi-square p-value of a fit (1 without degrees of freedom)."""
    from scipy.stats import chi2

    return float(chi2.sf(fit["chi2"], fit["dof"])) if fit["dof"] > 0 else 1.0


def plot_convergence(data: dict, path) -> object:
    """Figure: the gas and the thermal-target cascade against V/v0, and their difference.

    Left: local exponent minus Eq. (main), the gas (filled, with the derived fit
    ``sigma_inf + a x^-w`` when present, else ``1/ln x``) and the thermal cascade at the
    same ``v0``, ``V`` and window (open), and the thermal cascade with a Maxwellian bulk
    at larger ranges (crosses).  Right: gas minus thermal cascade, rate by rate.
    """
    from ..core.figure_io import pyplot, save

    plt = pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    for k, (name, entry) in enumerate(sorted(data["scenes"].items())):
        colour, label = f"C{k}", name.removeprefix("convergence-")
        th0 = entry["sigma_theory"]
        x = np.array([pt["V_over_v0"] for pt in entry["points"]])
        y = np.array([pt["sigma_local"] for pt in entry["points"]]) - th0
        e = np.array([pt["sem"] for pt in entry["points"]])
        ax.errorbar(x, y, yerr=e, fmt="o", color=colour, label=f"{label}: gas", capsize=2)
        fit = entry.get("fit_theory") or entry["fit_log"]
        grid = np.logspace(math.log10(x.min()), 5, 100)
        shape = grid ** -fit["w"] if "fit_theory" in entry else 1 / np.log(grid)
        if _chi2_p(fit) >= 0.01:  # a form its own chi2 rejects is not drawn
            ax.plot(grid, fit["sigma"] + fit["a"] * shape - th0, color=colour, lw=1)
        thermal = entry.get("thermal")
        if thermal:
            tx = np.array([r["V_over_v0"] for r in thermal["rates"]])
            ty = np.array([r["thermal"] for r in thermal["rates"]]) - th0
            te = np.array([r["thermal_sem"] for r in thermal["rates"]])
            ax.errorbar(tx * 1.06, ty, yerr=te, fmt="o", mfc="none", color=colour, capsize=2)
            d = np.array([r["gas_minus_thermal"] for r in thermal["rates"]])
            de = np.array([r["err"] for r in thermal["rates"]])
            bx.errorbar(tx * (1 + 0.05 * k), d, yerr=de, fmt="o", color=colour, label=label)
        long = entry.get("long_range_thermal", [])
        if long:
            lx = [r["V_over_v0"] for r in long]
            ly = [r["sigma_local"] - th0 for r in long]
            ax.errorbar(lx, ly, yerr=[r["sem"] for r in long], fmt="x", color=colour, capsize=2)
    for a in (ax, bx):
        a.axhline(0, color="k", lw=0.8)
        a.set_xscale("log")
        a.set_xlabel("V / v0")
    ax.set_ylim(-0.16, 0.13)
    ax.set_ylabel("local exponent - sigma (Eq. (main))")
    ax.set_title(
        "filled: gas; open: thermal cascade, same v0, V; x: Maxwellian bulk; lines: the "
        "derived form\n(drawn where its chi2 keeps it; points beyond the axes are in the tables)",
        fontsize=8,
    )
    ax.legend(fontsize=7)
    bx.set_ylabel("gas - thermal-target cascade")
    bx.set_title("what the nonlinear gas adds to the linear theory", fontsize=9)
    bx.legend(fontsize=7)
    return save(fig, path)


def _summary_rows(data: dict) -> list[str]:
    lines = [
        "| scan | sigma (Eq. (main)) | V/v0 range | largest V/v0: local exponent "
        "| gas - thermal cascade (weighted mean, chi2/dof) | extrapolated (derived form "
        "sigma_inf + a x^-w; w) | minus Eq. (main) | in err units "
        "| two ensembles: chi2/dof, p, max abs z "
        "| 1/ln x fit (chi2/dof) | power fit, w free: sigma_inf, w, chi2/dof |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, entry in sorted(data["scenes"].items()):
        pts = entry["points"]
        last = max(pts, key=lambda pt: pt["V_over_v0"])
        ext, fp, fl = entry["extrapolated"], entry["fit_power"], entry["fit_log"]
        dev = ext["sigma"] - entry["sigma_theory"]
        th = entry.get("thermal")
        th_txt = (
            f"{th['gas_minus_thermal']:+.4f} +- {th['err']:.4f} ({th['chi2']:.1f}/{th['dof']})"
            if th
            else "-"
        )
        ft = entry.get("fit_theory")
        w_txt = f"; {ft['w']:.3f} ({ft['chi2']:.1f}/{ft['dof']})" if ft else " (1/ln x)"
        en = entry.get("ensembles")
        en_txt = (
            f"{en['chi2']:.1f}/{en['dof']}, {en['p_value']:.2f}, {en['max_abs_z']:.1f}"
            if en
            else "-"
        )
        lines.append(
            f"| {name} | {entry['sigma_theory']:.4f} "
            f"| {min(pt['V_over_v0'] for pt in pts):.0f} to {last['V_over_v0']:.0f} "
            f"| {last['sigma_local']:.4f} +- {last['sem']:.4f} | {th_txt} "
            f"| {ext['sigma']:.4f} +- {ext['err']:.4f}{w_txt} | {dev:+.4f} "
            f"| {dev / ext['err']:+.1f} "
            f"| {en_txt} | {fl['sigma']:.4f} +- {fl['err']:.4f} ({fl['chi2']:.1f}/{fl['dof']}) "
            f"| {fp['sigma']:.3f} +- {fp['err']:.3g}, {fp['w']:.2f}, {fp['chi2']:.1f}/{fp['dof']} |"
        )
    return lines


def _run_rows(data: dict) -> list[str]:
    lines = [
        "| scan | gamma | replicas (N) | V/v0 | local exponent (replica scatter; blocks) "
        "| thermal cascade | gas - thermal | engine (KS window) | modulation "
        "(log10 amplitude; sigma with / without) | CPU s |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, entry in sorted(data["scenes"].items()):
        for run in entry["runs"]:
            eng = run["sigma_engine"]
            eng_txt = f"{eng:.4f} +- {run['sem_engine']:.4f}" if eng is not None else "none"
            m = run.get("modulation")
            wave = (
                f"{m['amplitude']:.3f} +- {m['amplitude_sem']:.3f}; {m['sigma']:.4f} +- "
                f"{m['sigma_sem']:.4f} / {m['sigma_plain']:.4f} +- {m['sigma_plain_sem']:.4f}"
                if m
                else "-"
            )
            blocks = run.get("sem_blocks")
            err = f"{run['sem']:.4f}" + (f"; {blocks:.4f}" if blocks is not None else "")
            th = run.get("sigma_thermal")
            th_txt, gap = "-", "-"
            if th is not None:
                th_txt = f"{th:.4f} +- {run['sem_thermal']:.4f}"
                err_gap = math.hypot(run["sem"], run["sem_thermal"])
                gap = f"{run['sigma_local'] - th:+.4f} +- {err_gap:.4f}"
            reps = f"{run.get('replicas', 1)}" + (
                f" ({run['particles']})" if "particles" in run else ""
            )
            lines.append(
                f"| {name} | {run['rate']:g} | {reps} | {run['V_over_v0']:.0f} "
                f"| {run['sigma_local']:.4f} +- {err} | {th_txt} | {gap} | {eng_txt} | {wave} "
                f"| {run['wall_seconds']:.0f} |"
            )
    return lines


def _long_range_rows(data: dict) -> list[str]:
    lines = [
        "| scan | V/v0 | thermal cascade, Maxwellian bulk: local exponent | minus Eq. (main) |",
        "|---|---|---|---|",
    ]
    for name, entry in sorted(data["scenes"].items()):
        for row in entry.get("long_range_thermal", []):
            dev = row["sigma_local"] - entry["sigma_theory"]
            lines.append(
                f"| {name} | {row['V_over_v0']:.0f} | {row['sigma_local']:.4f} +- "
                f"{row['sem']:.4f} | {dev:+.4f} |"
            )
    return lines if len(lines) > 2 else []


def _extrapolation_rows(data: dict) -> list[str]:
    """The extrapolation's two errors and each ensemble's own extrapolation."""
    lines = [
        "| scan | extrapolated | covariance error | jackknife error | ensemble 1 alone "
        "| ensemble 2 alone | difference (z, p) |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, entry in sorted(data["scenes"].items()):
        ft, ext = entry.get("fit_theory"), entry.get("ensembles", {}).get("extrapolations")
        if not ft or not ext or "err_jackknife" not in ft:
            continue
        a, b = ext["fits"]
        lines.append(
            f"| {name} | {ft['sigma']:.4f} +- {ft['err']:.4f} | {ft['err_covariance']:.4f} "
            f"| {ft['err_jackknife']:.4f} | {a['sigma']:.4f} +- {a['err']:.4f} "
            f"| {b['sigma']:.4f} +- {b['err']:.4f} "
            f"| {ext['diff']:+.4f} ({ext['z']:+.1f}, {ext['p_value']:.2f}) |"
        )
    return lines if len(lines) > 2 else []


def convergence_markdown(data: dict) -> str:
    """The tables of docs/convergence.md (pure: renders ``data``; example in :func:`scan_entry`)."""
    long, extra = _long_range_rows(data), _extrapolation_rows(data)
    tables = [*_summary_rows(data), "", *([*extra, ""] if extra else []), *_run_rows(data)]
    return "\n".join([*tables, "", *long] if long else tables) + "\n"


def replica_tasks(name: str, spec: dict) -> list[tuple]:
    """Every replica run of a scan: ``(name, spec, rate, seed)``, both ensembles.

    Examples
    --------
    >>> tasks = replica_tasks("convergence-2d-maxwell", SCANS["convergence-2d-maxwell"])
    >>> len(tasks), len({t[3] for t in tasks})  # 5 rates x 2 ensembles x 8 replicas
    (80, 16)
    """
    from .run import replica_seeds

    return [
        (name, spec, rate, seed)
        for base in ENSEMBLES
        for seed in replica_seeds(base, spec["replicas"])
        for rate in spec["rates"]
    ]


def _task_cost(task: tuple) -> float:
    """Relative cost of a replica run (its duration times particles; hard spheres 3x)."""
    name, spec, rate, seed = task
    scene = _scene_dict(name, spec, rate, 1, seed)["scene"]
    return scene["duration"] * scene["particles"] * (3.0 if spec["lam"] else 1.0)


def _cache_path(cache, task: tuple):
    from pathlib import Path

    name, spec, rate, seed = task
    n = particles_at(spec, rate)
    return Path(cache) / f"{name}-N{n}-{rate:g}-{seed}.json" if cache else None


def run_replicas(tasks: list[tuple], cache=None, workers: int = 2, progress=None) -> dict:
    """Run (or read from ``cache``) every replica task, largest first; task -> record."""
    import json
    from concurrent.futures import as_completed

    from ..core.atomic import write_atomic
    from ..driven.sweep import owned_pool

    done, todo = {}, []
    for task in tasks:
        path = _cache_path(cache, task)
        if path is not None and path.exists():
            done[task[0], task[2], task[3]] = json.loads(path.read_text())
        else:
            todo.append(task)
    todo.sort(key=lambda t: -_task_cost(t))
    with owned_pool(workers) as pool:
        futures = {pool.submit(measure_replica, t): t for t in todo}
        for future in as_completed(futures):
            task, row = futures[future], future.result()
            done[task[0], task[2], task[3]] = row
            path = _cache_path(cache, task)
            if path is not None:
                write_atomic(path, json.dumps(row, indent=1))
            if progress:
                progress(task, row)
    return done


def scan_points(name: str, spec: dict, records: dict) -> tuple[list[Point], dict]:
    """The pooled points of a scan and its points per ensemble, from the replica records."""
    from .run import replica_seeds

    per = {
        base: [
            combine_point([records[name, rate, s] for s in replica_seeds(base, spec["replicas"])])
            for rate in spec["rates"]
        ]
        for base in ENSEMBLES
    }
    seeds = [s for base in ENSEMBLES for s in replica_seeds(base, spec["replicas"])]
    pooled = [combine_point([records[name, rate, s] for s in seeds]) for rate in spec["rates"]]
    return pooled, per


def main(argv=None) -> int:
    """Run the scans' replicas, write convergence.json, the figure and the tables.

    ``python -m cascade_theory.sim.convergence [--cache DIR] [--workers N] [--json PATH]
    [--figure PATH] [--markdown PATH]``; replica runs already in the cache are not
    repeated (one file per run).
    """
    import argparse
    import json
    import time
    from pathlib import Path

    from ..core.atomic import write_atomic
    from ..driven.corrections import window_exponents
    from .provenance import current_provenance

    parser = argparse.ArgumentParser(prog="cascade_theory.sim.convergence")
    here = Path(__file__).resolve().parents[1]
    parser.add_argument("--cache", default=None)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", default=str(here / "data" / "convergence.json"))
    parser.add_argument("--figure", default=None)
    parser.add_argument("--markdown", default=None)
    args = parser.parse_args(argv)
    if args.cache:
        Path(args.cache).mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    tasks = [t for name, spec in SCANS.items() for t in replica_tasks(name, spec)]
    records = run_replicas(
        tasks,
        args.cache,
        args.workers,
        lambda t, row: print(t[0], t[2], t[3], round(row["wall_seconds"], 1), flush=True),
    )
    scenes = {}
    for name, spec in SCANS.items():
        pooled, per = scan_points(name, spec, records)
        exponents = window_exponents(spec["d"], spec["lam"], 0)
        scenes[name] = scan_entry(name, spec, pooled, per, long_range_thermal(spec), exponents)
    cpu = sum(row["wall_seconds"] for row in records.values())
    data = {
        "_provenance": current_provenance(sorted(SCANS)),
        "_generation": {
            "replica_runs": len(records),
            "cpu_seconds_in_runs": cpu,
            "wall_seconds_this_call": time.perf_counter() - start,  # runs from --cache: none
            "workers": args.workers,
        },
        "scenes": scenes,
    }
    write_atomic(args.json, json.dumps(data, indent=1, sort_keys=True) + "\n")
    if args.figure:
        plot_convergence(data, args.figure)
    if args.markdown:
        write_atomic(args.markdown, convergence_markdown(data))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
