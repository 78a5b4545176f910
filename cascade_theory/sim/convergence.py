"""The driven gas's approach to Eq. (main): local exponents against V/v0, extrapolated.

Sec. VI of the paper: the driven gas has a power-law tail ``f ~ v^-sigma`` between the
typical speed ``v0`` and the injection scale ``V``.  A finite range bends it at both
ends, so an exponent measured at finite ``V/v0`` is a *local* exponent.  This module
measures it along a gamma scan (smaller injection rates give larger ``V/v0``) and
extrapolates it to ``V/v0 -> oo``.

Local exponent
--------------
Per run, the speed histograms of ``simulate``'s snapshots (taken at equal steps over
the measured part of the run) are grouped into 20 consecutive time blocks.  In each
block a truncated power law is fitted by binned maximum likelihood over the central
half of the log range, ``[v0 x^(1/4), v0 x^(3/4)]`` with ``x = V/v0``.  The estimate
is the block mean, its error the standard error over the blocks.  The window's edges
move away from both ``v0`` and ``V`` as ``x`` grows, so corrections from the core (a
power ``(v0/v)^c``) and from the injection end (a power of ``v/V``) both vanish, like
``x^(-c/4)``.  One-dimensional hard spheres: the tail is a power law times a
modulation periodic in ``ln v`` with period ``ln 2`` (a head-on completely inelastic
collision halves the speed), and the modulation is part of the fitted model
(:func:`modulation`) over the wide window ``[4 v0, V/4]`` (several periods).

Extrapolation
-------------
``sigma_local = sigma_inf + a / ln x`` (:func:`fit_log_correction`), weighted least
squares; the error of ``sigma_inf`` is from the covariance, scaled by
``sqrt(chi^2/dof)`` when that exceeds 1.  Why this form: the corrections are powers
``x^(-c/4)`` with a small and unknown ``c``; the three-parameter fit
``sigma_inf + a x^-w`` (:func:`fit_power_correction`, reported too) does not
determine ``w`` on the measured ranges (its ``w`` runs to a bound), and over a range of
two decades a small power is indistinguishable from the two-parameter ``1/ln x``,
the slowest of these approaches.  The extrapolation carries this choice of form.

Only ``simulate``, ``scene_from_dict`` and ``load_scene`` of the simulation package
are used, and Eq. (main) from :mod:`cascade_theory.driven.exponent`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "SCANS",
    "Point",
    "central_window",
    "convergence_markdown",
    "fit_log_correction",
    "fit_power_correction",
    "local_exponent",
    "main",
    "measure_point",
    "measure_scan",
    "modulated_fit",
    "modulation",
    "plot_convergence",
    "scan_entry",
]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)

# The scans (issue 18, item 2): base scene, injection rates, particles and the number
# of lottery awards in the measured half of each run (default 4000), which fixes the
# duration per rate.
SCANS: dict = {
    "convergence-2d-maxwell": {
        "d": 2,
        "lam": 0.0,
        "particles": 20000,
        "rates": [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6],
    },
    "convergence-2d-hard-spheres": {
        "d": 2,
        "lam": 1.0,
        "particles": 20000,
        "awards": 12000,  # 3x: the central window is sparse in hard spheres
        "rates": [1e-3, 3e-4, 1e-4, 3e-5, 1e-5],
    },
    "convergence-3d-hard-spheres": {
        "d": 3,
        "lam": 1.0,
        "particles": 20000,
        "awards": 12000,  # 3x: the central window is sparse in hard spheres
        "rates": [1e-3, 3e-4, 1e-4, 3e-5, 1e-5],
    },
    "convergence-1d-hard-spheres": {
        "d": 1,
        "lam": 1.0,
        "particles": 20000,
        "rates": [1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5],
        "period": math.log(2),  # v -> v/2 in a head-on completely inelastic collision
    },
}


@dataclass(frozen=True)
class Point:
    """One run of a scan: ``V/v0``, the local exponent and its standard error."""

    rate: float
    V_over_v0: float
    sigma_local: float
    sem: float
    sigma_engine: float | None
    sem_engine: float | None
    wall_seconds: float
    modulation: dict | None = None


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
    lo, hi = window
    idx = np.nonzero((edges[:-1] >= lo * (1 - 1e-12)) & (edges[1:] <= hi * (1 + 1e-12)))[0]
    if len(idx) < 4:
        raise ValueError(f"window [{lo:.4g}, {hi:.4g}] holds fewer than 4 bins")
    sub = edges[idx[0] : idx[-1] + 2]
    est = np.array(
        [modulated_fit(c[idx[0] : idx[-1] + 1], sub, period)[0] + d - 1 for c in block_counts]
    )
    return float(est.mean()), float(est.std(ddof=1) / math.sqrt(len(est)))


def _scene_dict(name: str, spec: dict, rate: float, snapshots: int, seed: int) -> dict:
    awards = spec.get("awards", 4000)  # lottery awards in the measured half
    duration = awards / (rate * spec["particles"] * 0.5)
    times = [duration * (0.5 + 0.5 * (k + 1) / snapshots) for k in range(snapshots)]
    return {
        "scene": {
            "name": f"{name}-{rate:g}",
            "engine": "gas",
            "d": spec["d"],
            "lam": spec["lam"],
            "r": 0.0,
            "particles": spec["particles"],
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


def measure_point(
    name: str, spec: dict, rate: float, *, snapshots: int = 400, blocks: int = 20, seed: int = 1
) -> Point:
    """Run one injection rate of a scan and measure its local exponent."""
    from .run import simulate
    from .scene import scene_from_dict

    res = simulate(scene_from_dict(_scene_dict(name, spec, rate, snapshots, seed)))
    edges = np.asarray(res["histogram"]["edges"])
    snaps = np.array([s["counts"] for s in res["snapshots"]], dtype=float)
    block_counts = np.array([b.sum(axis=0) for b in np.array_split(snaps, blocks)])
    v0, V = res["v0"], res["V"]
    s, sem = local_exponent(
        block_counts, edges, spec["d"], central_window(v0, V), spec.get("period")
    )
    wave = None
    if spec.get("period"):
        wave = modulation(block_counts, edges, spec["d"], (4 * v0, V / 4), spec["period"])
    engine = res.get("sigma_estimate"), res.get("sigma_sem")
    return Point(rate, V / v0, s, sem, *engine, res["wall_seconds"], wave)


def measure_scan(name: str, spec: dict, progress=None) -> list[Point]:
    """All rates of one scan, in order (one gas run each)."""
    points = []
    for rate in spec["rates"]:
        points.append(measure_point(name, spec, rate))
        if progress:
            progress(name, points[-1])
    return points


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


def fit_log_correction(x, y, sem) -> dict:
    """Fit ``y = s_inf + a / ln x`` (weighted linear least squares).

    Examples
    --------
    >>> x = np.array([10.0, 100, 1000])
    >>> fit = fit_log_correction(x, 2.0 + 1.0 / np.log(x), np.full(3, 1e-3))
    >>> round(fit["sigma"], 9), round(fit["a"], 9), fit["dof"]
    (2.0, 1.0, 1)
    """
    x, y, sem = (np.asarray(v, dtype=float) for v in (x, y, sem))
    A = np.column_stack([np.ones_like(x), 1 / np.log(x)]) / sem[:, None]
    par, *_ = np.linalg.lstsq(A, y / sem, rcond=None)
    cov = np.linalg.inv(A.T @ A)
    chi2 = float(np.sum((A @ par - y / sem) ** 2))
    dof = len(x) - 2
    return {
        "sigma": float(par[0]),
        "err": _scaled_error(cov, chi2, dof),
        "a": float(par[1]),
        "chi2": chi2,
        "dof": dof,
    }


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
    lo, hi = window
    idx = np.nonzero((edges[:-1] >= lo * (1 - 1e-12)) & (edges[1:] <= hi * (1 + 1e-12)))[0]
    sub = edges[idx[0] : idx[-1] + 2]
    fits = np.array([modulated_fit(c[idx[0] : idx[-1] + 1], sub, period) for c in block_counts])
    plain = np.array([modulated_fit(c[idx[0] : idx[-1] + 1], sub)[0] for c in block_counts])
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


def _series(points: list[Point], period: float | None):
    """(x, sigma, sem) of a scan; with a period, the modulated fit over [4 v0, V/4].

    With a period, only runs whose window ``[4 v0, V/4]`` spans at least two periods
    (``V/v0 >= 16 e^(2 P)``, 64 for ``P = ln 2``) are used: over a shorter window the
    modulation and the slope cannot be told apart.
    """
    if period:
        use = [pt for pt in points if pt.V_over_v0 >= 16 * math.exp(2 * period) * (1 - 1e-12)]
        sigmas = [pt.modulation["sigma"] for pt in use]
        return [pt.V_over_v0 for pt in use], sigmas, [pt.modulation["sigma_sem"] for pt in use]
    return (
        [pt.V_over_v0 for pt in points],
        [pt.sigma_local for pt in points],
        [pt.sem for pt in points],
    )


def scan_entry(name: str, spec: dict, points: list[Point]) -> dict:
    """The ``convergence.json`` entry of one scan: points, extrapolation, the fits.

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
    period = spec.get("period")
    x, y, e = _series(points, period)
    power, log = fit_power_correction(x, y, e), fit_log_correction(x, y, e)
    if period:
        local = (
            "binned MLE of v^-k exp(a cos(2 pi ln v/ln 2) + b sin(2 pi ln v/ln 2)) "
            "(the modulation fitted, not a systematic) over [4 v0, V/4]"
        )
    else:
        local = "binned MLE of v^-k over the central half of ln(V/v0), [v0 x^(1/4), v0 x^(3/4)]"
    entry = {
        "d": int(spec["d"]),
        "lam": float(spec["lam"]),
        "r": 0.0,
        "sigma_theory": sigma_theory(scene),
        "points": [
            {"V_over_v0": xi, "sigma_local": yi, "sem": ei}
            for xi, yi, ei in zip(x, y, e, strict=True)
        ],
        "extrapolated": {"sigma": log["sigma"], "err": log["err"]},
        "method": (
            f"driven gas, r = 0, lottery injection, N = {spec['particles']}, one run per "
            f"rate {spec['rates']} ({spec.get('awards', 4000)} awards measured each); local "
            f"exponent: {local}, x = V/v0, mean and standard error over 20 time blocks of "
            "400 snapshots; extrapolation: weighted fit sigma_inf + a/ln x, error scaled by "
            "sqrt(chi2/dof) when above 1 (fit_power: sigma_inf + a x^-w with w free, for "
            "comparison)"
        ),
        "fit_power": power,
        "fit_log": log,
        "fit_engine_log": _engine_fit(points),
        "runs": [asdict(pt) for pt in points],
    }
    return entry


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


def plot_convergence(data: dict, path) -> object:
    """Figure: local exponent minus Eq. (main) against V/v0, with the fitted approach."""
    from ..core.figure_io import pyplot, save

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, (name, entry) in enumerate(sorted(data["scenes"].items())):
        colour = f"C{k}"
        x = np.array([pt["V_over_v0"] for pt in entry["points"]])
        y = np.array([pt["sigma_local"] for pt in entry["points"]]) - entry["sigma_theory"]
        e = np.array([pt["sem"] for pt in entry["points"]])
        label = name.removeprefix("convergence-")
        ax.errorbar(x, y, yerr=e, fmt="o", color=colour, label=label, capsize=2)
        fit = entry["fit_log"]
        grid = np.logspace(math.log10(x.min()), 5, 100)
        ax.plot(
            grid, fit["sigma"] + fit["a"] / np.log(grid) - entry["sigma_theory"], color=colour, lw=1
        )
        ext = entry["extrapolated"]
        ax.errorbar(
            [3e5 * 1.25**k],  # the limit, drawn at the right edge (x = infinity)
            [ext["sigma"] - entry["sigma_theory"]],
            yerr=[ext["err"]],
            fmt="s",
            color=colour,
            capsize=3,
        )
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xscale("log")
    ax.axvline(1.5e5, color="0.6", lw=0.6, ls=":")
    ax.set_xlabel("V / v0 (squares at the right: the extrapolation to V/v0 = infinity)")
    ax.set_ylabel("sigma_local - sigma (Eq. (main))")
    ax.set_title("Driven gas: local tail exponent against the range; lines: fits a + b/ln x")
    ax.legend(fontsize=8)
    return save(fig, path)


def _summary_rows(data: dict) -> list[str]:
    lines = [
        "| scan | sigma (Eq. (main)) | V/v0 range | largest V/v0: local exponent "
        "| extrapolated (1/ln x) | minus theory | in err units | chi2/dof "
        "| power fit, w free: sigma_inf, w, chi2/dof | engine series, 1/ln x |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, entry in sorted(data["scenes"].items()):
        pts = entry["points"]
        last = max(pts, key=lambda pt: pt["V_over_v0"])
        ext, fp, fl = entry["extrapolated"], entry["fit_power"], entry["fit_log"]
        dev = ext["sigma"] - entry["sigma_theory"]
        fe = entry.get("fit_engine_log")
        eng = f"{fe['sigma']:.4f} +- {fe['err']:.4f} ({fe['chi2']:.1f}/{fe['dof']})" if fe else "-"
        lines.append(
            f"| {name} | {entry['sigma_theory']:.4f} "
            f"| {min(pt['V_over_v0'] for pt in pts):.0f} to {last['V_over_v0']:.0f} "
            f"| {last['sigma_local']:.4f} +- {last['sem']:.4f} "
            f"| {ext['sigma']:.4f} +- {ext['err']:.4f} | {dev:+.4f} | {dev / ext['err']:+.1f} "
            f"| {fl['chi2']:.1f}/{fl['dof']} "
            f"| {fp['sigma']:.3f} +- {fp['err']:.3g}, {fp['w']:.2f}, {fp['chi2']:.1f}/{fp['dof']} "
            f"| {eng} |"
        )
    return lines


def _run_rows(data: dict) -> list[str]:
    lines = [
        "| scan | gamma | V/v0 | local exponent | sem | engine (KS window) | modulation "
        "(log10 amplitude; sigma with / without) | wall s |",
        "|---|---|---|---|---|---|---|---|",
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
            lines.append(
                f"| {name} | {run['rate']:g} | {run['V_over_v0']:.0f} | {run['sigma_local']:.4f} "
                f"| {run['sem']:.4f} | {eng_txt} | {wave} | {run['wall_seconds']:.0f} |"
            )
    return lines


def convergence_markdown(data: dict) -> str:
    """The tables of docs/convergence.md (pure: renders ``data``; example in :func:`scan_entry`)."""
    return "\n".join([*_summary_rows(data), "", *_run_rows(data)]) + "\n"


def _load_or_measure(name: str, spec: dict, cache) -> list[Point]:
    import json
    from pathlib import Path

    from ..core.atomic import write_atomic

    path = Path(cache) / f"{name}.json" if cache else None
    if path is not None and path.exists():
        return [Point(**row) for row in json.loads(path.read_text())]
    points = measure_scan(name, spec, lambda n, pt: print(n, pt, flush=True))
    if path is not None:
        write_atomic(path, json.dumps([asdict(pt) for pt in points], indent=1))
    return points


def main(argv=None) -> int:
    """Run the scans (one at a time), write convergence.json, the figure and the tables.

    ``python -m cascade_theory.sim.convergence [--cache DIR] [--json PATH] [--figure PATH]
    [--markdown PATH]``; runs already in the cache are not repeated.
    """
    import argparse
    import json
    from pathlib import Path

    from ..core.atomic import write_atomic
    from .provenance import current_provenance

    parser = argparse.ArgumentParser(prog="cascade_theory.sim.convergence")
    here = Path(__file__).resolve().parents[1]
    parser.add_argument("--cache", default=None)
    parser.add_argument("--json", default=str(here / "data" / "convergence.json"))
    parser.add_argument("--figure", default=None)
    parser.add_argument("--markdown", default=None)
    args = parser.parse_args(argv)
    scenes = {
        name: scan_entry(name, spec, _load_or_measure(name, spec, args.cache))
        for name, spec in SCANS.items()
    }
    data = {"_provenance": current_provenance(sorted(SCANS)), "scenes": scenes}
    write_atomic(args.json, json.dumps(data, indent=1, sort_keys=True) + "\n")
    if args.figure:
        plot_convergence(data, args.figure)
    if args.markdown:
        write_atomic(args.markdown, convergence_markdown(data))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
