"""Observables of the simulations: f(v), the tail exponent, v0, V and the Lorentzian.

f(v) comes in logarithmic bins; the tail exponent with an honest confidence
interval; v0 and V; the 1D Lorentzian of Sec. III.

Tail exponent
-------------
The speeds (or, for the cascade, the weighted dwell times of the lines) are
binned in logarithmic bins.  Within a fit window ``[v_lo, v_hi]`` the speed
density ``n(v) = S_d v^(d-1) f(v) ~ v^(d-1-sigma)`` is fitted by binned maximum
likelihood of a truncated power law (no logarithm of noisy counts, empty bins
allowed), separately in each of ``B`` independent batches (independent lines
for the cascade, consecutive time blocks for the gas).  The estimate is the
batch mean and the statistical 95% interval is ``mean +- t_(0.975, B-1) s /
sqrt(B)`` (``tests/test_observe.py`` checks its coverage on synthetic power
laws); the reported ``sigma_ci`` adds the window systematic (the shift of the
estimate when the fit is restricted to either half of the window), since a
finite range between v0 and V bends the distribution.

Window rule (gas): ``v_hi = V / 4`` with ``V`` the injection scale
(``sqrt(2 <E_award>)`` for lottery injection, the thermal speed ``sqrt(d T)``
for Maxwellian injection).  The lower edge is chosen from the data as Clauset,
Shalizi and Newman (SIAM Rev. 51, 661 (2009), Sec. 3.3) choose ``x_min``: among
the bin edges from ``4 v0`` (``v0`` the median speed) up to ``v_hi / 10`` (at
least a decade is kept), the one whose power-law fit on ``[v_lo, v_hi]`` has the
smallest Kolmogorov-Smirnov distance to the pooled counts
(:func:`ks_lower_edge`).  The first rule, ``v_lo = 4 v0`` fixed, was biased in
2D Maxwell molecules, whose local exponent still drifts from 3.24 to 3.20
between 5 and 100 v0 (the core's correction to the tail decays only like a
small power of v0/v); it was replaced for every gas scene, not for that one.
Cascade: ``v_lo = 10 v_min V`` (the sink does not disturb anything above it, all
moves go down) and ``v_hi = 10^-2 V`` (away from the source transient).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "batch_tail_exponent",
    "cutoff_collapse",
    "density",
    "ks_lower_edge",
    "log_edges",
    "log_histogram",
    "log_periodic_fit",
    "lorentzian_fit",
    "power_law_mle",
]


def log_edges(v_lo: float, v_hi: float, per_decade: int = 10) -> np.ndarray:
    """Logarithmic bin edges covering ``[v_lo, v_hi]``.

    Examples
    --------
    >>> log_edges(1, 100, 2)
    array([  1.        ,   3.16227766,  10.        ,  31.6227766 , 100.        ])
    """
    n = max(1, round(per_decade * math.log10(v_hi / v_lo)))
    return np.logspace(math.log10(v_lo), math.log10(v_hi), n + 1)


def density(counts: np.ndarray, edges: np.ndarray, d: float) -> tuple[np.ndarray, np.ndarray]:
    """``(v, f(v))`` from speed-bin counts: ``f = counts / (width S_d v^(d-1))``, normalised.

    Examples
    --------
    >>> v, f = density(np.array([1.0, 1.0]), np.array([1.0, 2.0, 3.0]), 1)
    >>> float(np.sum(f * 2 * np.diff([1.0, 2.0, 3.0])))  # S_1 = 2
    1.0
    """
    centers = np.sqrt(edges[:-1] * edges[1:])
    s_d = 2 * math.pi ** (d / 2) / math.gamma(d / 2)
    total = counts.sum()
    f = counts / (np.diff(edges) * s_d * centers ** (d - 1) * (total if total else 1))
    return centers, f


def _bin_probabilities(k: float, edges: np.ndarray) -> np.ndarray:
    """Probabilities of the bins for a density v^-k on [edges[0], edges[-1]]."""
    logs = np.log(edges)
    if abs(k - 1) < 1e-12:
        mass = np.diff(logs)
    else:
        a = 1 - k  # int v^-k dv = v^(1-k)/(1-k); scaled by edges[0] for stability
        mass = np.diff(np.exp(a * (logs - logs[0]))) / a
    return mass / mass.sum()


def power_law_mle(counts: np.ndarray, edges: np.ndarray) -> float:
    """Exponent ``k`` of a truncated power law ``v^-k`` fitted to binned counts (MLE).

    Examples
    --------
    >>> edges = np.logspace(0, 2, 21)
    >>> p = _bin_probabilities(2.5, edges)
    >>> round(power_law_mle(1e6 * p, edges), 6)
    2.5
    """
    from scipy.optimize import minimize_scalar

    counts = np.asarray(counts, dtype=float)

    def nll(k):
        p = _bin_probabilities(k, edges)
        return -float(np.sum(counts * np.log(np.maximum(p, 1e-300))))

    res = minimize_scalar(
        nll, bounds=(-10, 30), method="bounded", options={"xatol": 1e-10, "maxiter": 500}
    )
    return float(res.x)


def ks_lower_edge(
    counts: np.ndarray, edges: np.ndarray, lo_min: float, hi: float, *, decades: float = 1.0
) -> tuple[float, float]:
    """Lower fit edge by Kolmogorov-Smirnov minimisation (Clauset, Shalizi, Newman 2009).

    Candidates are the bin edges ``e`` with ``lo_min <= e <= hi 10^-decades``; for
    each, a truncated power law is fitted (binned MLE) to the bins in ``[e, hi]``
    and compared with their empirical distribution function at the bin edges.
    Returns ``(edge, ks)`` with the smallest distance.

    Examples
    --------
    A power law above 10 on a flat core below it: the edge found is at or above
    10 (above it the exact counts fit every window equally well).

    >>> edges = np.logspace(0, 3, 31)
    >>> counts = 1e7 * _bin_probabilities(2.0, edges[10:])
    >>> counts = np.concatenate([np.full(10, counts[0]), counts])
    >>> edge, ks = ks_lower_edge(counts, edges, 1.0, 1000.0)
    >>> bool(edge >= 10 * (1 - 1e-12)), ks < 1e-9
    (True, True)
    """
    counts = np.asarray(counts, dtype=float)
    top = np.nonzero(edges <= hi * (1 + 1e-12))[0][-1]
    best = (math.nan, math.inf)
    for k in np.nonzero((edges >= lo_min * (1 - 1e-12)) & (edges <= hi * 10**-decades))[0]:
        c, e = counts[k:top], edges[k : top + 1]
        if len(c) < 3 or c.sum() <= 0:
            continue
        model = np.cumsum(_bin_probabilities(power_law_mle(c, e), e))
        ks = float(np.max(np.abs(np.cumsum(c) / c.sum() - model)))
        if ks < best[1]:
            best = (float(edges[k]), ks)
    if not math.isfinite(best[1]):
        raise ValueError(f"no candidate lower edge in [{lo_min:.4g}, {hi:.4g}]")
    return best


def _window_sigma(batch_counts, edges, d, window):
    lo, hi = window
    use = (edges[:-1] >= lo * (1 - 1e-12)) & (edges[1:] <= hi * (1 + 1e-12))
    idx = np.nonzero(use)[0]
    if len(idx) < 3:
        raise ValueError(f"fit window [{lo:.4g}, {hi:.4g}] holds fewer than 3 bins")
    sub_edges = edges[idx[0] : idx[-1] + 2]
    estimates = np.array(
        [power_law_mle(c[idx[0] : idx[-1] + 1], sub_edges) + d - 1 for c in batch_counts]
    )
    return estimates, sub_edges


def batch_tail_exponent(
    batch_counts: np.ndarray,
    edges: np.ndarray,
    d: float,
    window: tuple[float, float],
    *,
    systematic: bool = True,
) -> dict:
    """Tail exponent sigma from per-batch speed histograms, with a t-interval over batches.

    ``batch_counts`` has shape ``(B, len(edges) - 1)``; only bins wholly inside
    ``window`` are used.  ``sigma = k + d - 1`` for the speed-density exponent ``k``.

    With ``systematic`` the fit is repeated on each half of the window (in
    ``ln v``); the larger shift of the estimate is the window systematic, added
    to the statistical half-width in ``sigma_ci`` (``sigma_ci_stat`` is the
    statistical interval alone).  A pure power law gives the same exponent on
    both halves; the finite range between v0 and V bends the distribution, and
    the systematic term says by how much.  A window too short to split (a half
    with fewer than 3 bins) has an unknown systematic: ``None``, never 0, with
    the reason under ``reasons`` and ``sigma_ci`` the statistical interval.

    Examples
    --------
    >>> edges = np.logspace(0, 2, 21)
    >>> p = _bin_probabilities(2.5, edges)  # sigma = 2.5 + 2 - 1 in d = 2
    >>> res = batch_tail_exponent(np.array([1e6 * p] * 4), edges, 2, (1, 100))
    >>> round(res["sigma_estimate"], 6), res["batches"]
    (3.5, 4)
    """
    from scipy.stats import t as student_t

    estimates, sub_edges = _window_sigma(batch_counts, edges, d, window)
    B = len(estimates)
    mean = float(estimates.mean())
    sem = float(estimates.std(ddof=1) / math.sqrt(B))
    half = float(student_t.ppf(0.975, B - 1)) * sem
    out = {
        "sigma_estimate": mean,
        "sigma_ci": [mean - half, mean + half],
        "sigma_ci_stat": [mean - half, mean + half],
        "sigma_sem": sem,
        "sigma_window_systematic": None,
        "batches": B,
        "fit_window": [float(sub_edges[0]), float(sub_edges[-1])],
        "per_batch": [float(x) for x in estimates],
    }
    if not systematic:
        return out
    syst = _window_systematic(batch_counts, edges, d, sub_edges, mean)
    out["sigma_window_systematic"] = syst
    if syst is None:
        out["reasons"] = {
            "sigma_window_systematic": "unknown: the fit window is too short to split into "
            "two halves of at least 3 bins; sigma_ci is the statistical interval alone"
        }
    else:
        out["sigma_ci"] = [mean - half - syst, mean + half + syst]
    return out


def _window_systematic(batch_counts, edges, d, sub_edges, mean: float) -> float | None:
    """Largest shift of the estimate on either half of the window (in ln v); None if unsplittable.

    Curvature: a pure power law gives the same exponent on both halves.
    """
    lo, hi = float(sub_edges[0]), float(sub_edges[-1])
    mid = math.sqrt(lo * hi)
    syst = 0.0
    for w in ((lo, mid), (mid, hi)):
        try:
            est, _ = _window_sigma(batch_counts, edges, d, w)
        except ValueError:
            return None
        syst = max(syst, abs(float(est.mean()) - mean))
    return syst


def log_periodic_fit(
    counts: np.ndarray, edges: np.ndarray, window: tuple[float, float], period: float
) -> dict:
    """Amplitude of a modulation periodic in ``log10 v`` on top of a power law.

    Over the bins inside ``window``, ``log10`` of the density (counts per unit
    ``v``) is fitted by a straight line, and its residuals by
    ``a cos(2 pi log10(v)/period) + b sin(...)``.  Returns the slope, the
    amplitude ``hypot(a, b)`` (in ``log10`` counts) and the share of the residual
    variance the sinusoid removes.  For the 1D completely inelastic gas the
    period is ``log10 2`` (see docs/simulations.md).

    Examples
    --------
    >>> edges = log_edges(1, 1e4, 10)
    >>> v = np.sqrt(edges[:-1] * edges[1:])
    >>> counts = np.diff(edges) * v**-3 * 10 ** (0.2 * np.cos(2 * np.pi * np.log10(v) / 0.5))
    >>> fit = log_periodic_fit(counts, edges, (1, 1e4), 0.5)
    >>> round(fit["amplitude"], 3), fit["explained"] > 0.99
    (0.2, True)
    """
    lo, hi = window
    idx = np.nonzero((edges[:-1] >= lo * (1 - 1e-12)) & (edges[1:] <= hi * (1 + 1e-12)))[0]
    idx = idx[np.asarray(counts)[idx] > 0]
    if len(idx) < 5:
        raise ValueError(f"window [{lo:.4g}, {hi:.4g}] holds fewer than 5 occupied bins")
    x = np.log10(np.sqrt(edges[idx] * edges[idx + 1]))
    y = np.log10(np.asarray(counts, dtype=float)[idx] / np.diff(edges)[idx])
    line = np.polyfit(x, y, 1)
    res = y - np.polyval(line, x)
    basis = np.column_stack([np.cos(2 * np.pi * x / period), np.sin(2 * np.pi * x / period)])
    coef, *_ = np.linalg.lstsq(basis, res, rcond=None)
    left = res - basis @ coef
    total = float(np.sum(res**2))
    return {
        "slope": float(line[0]),
        "amplitude": float(np.hypot(*coef)),
        "explained": 1 - float(np.sum(left**2)) / total if total > 0 else 0.0,
        "period": float(period),
    }


def lorentzian_fit(velocities: np.ndarray) -> dict:
    """Fit ``f(v) = 1/(pi v0 (1 + (v/v0)^2))`` (Sec. III): ``v0`` = median of ``|v|``.

    For a Lorentzian the median of ``|v|`` is exactly ``v0``; the result also
    reports the largest deviation of the empirical distribution function from
    the Lorentzian one (Kolmogorov-Smirnov distance) and its 5% critical value.

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> fit = lorentzian_fit(0.1 * rng.standard_cauchy(100000))
    >>> abs(fit["v0"] - 0.1) < 0.002 and fit["ks"] < fit["ks_critical_5pct"]
    True
    """
    v = np.sort(np.asarray(velocities, dtype=float) - np.median(velocities))
    v0 = float(np.median(np.abs(v)))
    cdf = 0.5 + np.arctan(v / v0) / math.pi
    n = len(v)
    emp_hi = np.arange(1, n + 1) / n
    emp_lo = np.arange(0, n) / n
    ks = float(max(np.max(emp_hi - cdf), np.max(cdf - emp_lo)))
    return {"v0": v0, "ks": ks, "ks_critical_5pct": 1.358 / math.sqrt(n), "n": n}


def log_histogram(speeds: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Counts of ``speeds`` in logarithmic ``edges`` (equal steps in log10), fast.

    Examples
    --------
    >>> log_histogram(np.array([1.5, 15.0, 0.0]), log_edges(1, 100, 1)).tolist()
    [1, 1]
    """
    lo, step = math.log10(edges[0]), math.log10(edges[1] / edges[0])
    with np.errstate(divide="ignore"):
        idx = np.floor((np.log10(speeds) - lo) / step)
    n = len(edges) - 1
    keep = (idx >= 0) & (idx < n)
    return np.bincount(idx[keep].astype(np.int64), minlength=n)[:n]


def cutoff_collapse(vs, ratios, times, lam: float) -> dict:
    """Collapse of snapshots ``f(v, t)/f_s(v)`` onto the exact ``phi(v/V(t))`` (Sec. VII).

    ``V(t)`` is measured from each snapshot as the speed where the ratio last
    crosses 1/2 downwards (log-linear interpolation; the last crossing is immune
    to noise in the nearly empty core bins), divided by the ``x`` where
    ``phi = 1/2``; the deviation is the largest ``|ratio - phi(v/V)|`` where
    ``0.05 <= phi <= 0.95``.  The tail rate is the slope of ``-ln(ratio)``
    against ``(v/V)^lam`` where the ratio lies in ``(1e-8, 0.05)``, pooled over
    snapshots (theory ``2^lam``, from ``phi ~ a_1 exp(-(2x)^lam)``).
    """
    from ..cooling.asymptotics import x_at_level
    from ..cooling.cutoff import phi

    lam_arg = 1 if lam == 1 else str(lam)
    x_half = float(x_at_level(0.5, lam_arg, digits=10))
    snaps, deviations, xs, ys = [], [], [], []
    for vv, rr, t in zip(vs, ratios, times, strict=True):
        vv, rr = np.asarray(vv, dtype=float), np.asarray(rr, dtype=float)
        snap = {"t": float(t), "v": vv.tolist(), "ratio": rr.tolist()}
        cross = np.nonzero((rr[:-1] >= 0.5) & (rr[1:] < 0.5))[0]
        if cross.size:
            i = cross[-1]
            frac = (rr[i] - 0.5) / (rr[i] - rr[i + 1])
            v_half = math.exp(math.log(vv[i]) + frac * math.log(vv[i + 1] / vv[i]))
            Vt = v_half / x_half
            theory = np.array([float(phi(float(x), lam_arg, digits=8)) for x in vv / Vt])
            band = (theory >= 0.05) & (theory <= 0.95)
            dev = float(np.max(np.abs(rr[band] - theory[band]))) if band.any() else float("nan")
            snap.update({"V": Vt, "phi": theory.tolist(), "max_deviation": dev})
            deviations.append(dev)
            tail = (rr > 1e-8) & (rr < 0.05) & (vv > v_half)
            xs += list((vv[tail] / Vt) ** lam)
            ys += list(np.log(rr[tail]))
        snaps.append(snap)
    out: dict = {"snapshots": snaps}
    if deviations:
        out["collapse_max_deviation"] = max(deviations)
    if len(xs) >= 3:
        out["tail_rate"] = float(-np.polyfit(xs, ys, 1)[0])
        out["tail_rate_theory"] = 2**lam
    return out
