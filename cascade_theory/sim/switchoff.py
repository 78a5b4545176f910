"""The gas tail after the switch-off collapses onto the cut-off function phi_d (issue 15, item 1).

For ``v >> v_T`` the tail of the gas obeys the linear equation Eq. (be-a): a
fast particle meets the slow bulk.  After the injection is switched off the
cut-off solution is Eq. (scaling), ``f(v, t) = f_ss(v) phi_d(v / V(t))``, with
``f_ss`` the driven state (dividing by it removes the non-power-law core and
the injection end) and ``V'/V = -c_gas V^lam`` (Eq. (Vhaff)).

Rate constant (derived, not fitted).  The gas DSMC lets every pair collide at
rate ``(1/N) c_lam |g|^lam`` with ``c_lam = <|n_1|^lam> = <mu^(lam/2)>``
(``collision.mean_rate_weight``), time in natural units (``tau0 = 1 /`` the
mean collision frequency).  A particle of speed ``v >> v_T`` therefore meets
the ``N - 1`` others at the total rate ``(N - 1)/N c_lam v^lam``: the rate of
Eq. (be-a) with the bulk density ``(N - 1)/N``.  The cascade's rate is
``<mu^(lam/2)> v^lam``, so ``c_gas = (N - 1)/N c`` with ``c = 2^-lam <mu^(lam/2)>
/ lam`` in phi_d's normalisation (docs/cooling.md), and

    V(t)^-lam = (N - 1)/N 2^-lam <mu^(lam/2)> (t - t_*)       (:func:`haff_rate`).

Measurement (:func:`sample_branches`).  The tail is sparse, so one driven run
is branched: every ``spacing`` tau0 of driving a copy of the state is cooled
without injection and histogrammed at the observation times; the branches are
pooled (tail particles barely meet each other: the branches are in the linear
regime), in ``groups`` consecutive blocks for the delete-one-group jackknife.

Window (chosen before looking at the cooled data, :func:`collapse_window`):
``8 v0 <= v <= V_inj / 2`` with ``v0`` the median speed of the driven state
(the bulk scale, as in :mod:`~cascade_theory.sim.observe`) and ``V_inj`` the
injection scale ``sqrt(<E_award>)``; observation times where the predicted
cut-off ``V`` (from ``V(0) = oo``) falls from ``V_inj / 4`` to ``8 v0``, so that
``V << v_max`` and the drop of phi lies in the window.

Collapse (:func:`collapse`).  At each time ``V`` is fitted (one parameter,
weighted least squares with the jackknife errors of the ratio); reported: the
largest ``|f/f_ss - phi_d(v/V)|`` over the window, ``chi^2`` per degree of
freedom, the same for contrast shapes (the 1D ``phi_1``, ``phi_2`` at another
``lam``), and the slope of ``V^-lam`` against ``t`` with its jackknife error,
against :func:`haff_rate`.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from scipy.optimize import minimize_scalar

from ..core.params import ParameterError
from .gas import ACC_AWARDED, ACC_INJECTIONS, GasState, run_gas_until

__all__ = [
    "BranchCounts",
    "SwitchoffPlan",
    "collapse",
    "collapse_window",
    "fit_cutoff",
    "haff_rate",
    "jackknife_ratio",
    "observation_times",
    "sample_branches",
    "switchoff_figure",
    "tabulated_phi",
]


@dataclass(frozen=True)
class SwitchoffPlan:
    """How the branches are taken: count, driving between them (tau0), jackknife groups, bins."""

    branches: int = 200
    spacing: float = 2.0
    groups: int = 20
    times: int = 6
    per_decade: int = 20

    def __post_init__(self) -> None:
        if not (isinstance(self.groups, int) and 2 <= self.groups):
            raise ParameterError("groups", self.groups, "an integer >= 2")
        if not (isinstance(self.branches, int) and self.branches >= self.groups):
            raise ParameterError("branches", self.branches, f"an integer >= groups = {self.groups}")
        if not (isinstance(self.times, int) and self.times >= 2):
            raise ParameterError("times", self.times, "an integer >= 2 (a slope needs two)")
        if not (isinstance(self.per_decade, int) and self.per_decade >= 1):
            raise ParameterError("per_decade", self.per_decade, "an integer >= 1")
        if not (math.isfinite(self.spacing) and self.spacing > 0):
            raise ParameterError("spacing", self.spacing, "> 0 (tau0 between branches)")


@dataclass
class BranchCounts:
    """Pooled speed counts of the branches: driven state and each observation time, per group.

    ``stationary[g]`` and ``cooled[g, k]`` are counts on ``edges`` of group ``g``;
    ``times`` are natural time units after the switch-off (``times_tau0`` in tau0).
    """

    edges: np.ndarray
    times: np.ndarray
    times_tau0: np.ndarray
    stationary: np.ndarray
    cooled: np.ndarray
    v0: float
    v_inj: float
    v_lo: float
    v_hi: float
    branches: int
    collisions: int

    def as_dict(self) -> dict:
        """JSON-ready record (counts as integer lists)."""
        out = {k: getattr(self, k) for k in ("v0", "v_inj", "v_lo", "v_hi", "branches")}
        out["collisions"] = self.collisions
        for k in ("edges", "times", "times_tau0"):
            out[k] = [float(x) for x in getattr(self, k)]
        out["stationary"] = self.stationary.astype(int).tolist()
        out["cooled"] = self.cooled.astype(int).tolist()
        return out

    @classmethod
    def from_dict(cls, data: dict) -> BranchCounts:
        """Inverse of :meth:`as_dict`."""
        arrays = {k: np.asarray(data[k], dtype=float) for k in ("edges", "times", "times_tau0")}
        arrays["stationary"] = np.asarray(data["stationary"], dtype=float)
        arrays["cooled"] = np.asarray(data["cooled"], dtype=float)
        scalars = {k: data[k] for k in ("v0", "v_inj", "v_lo", "v_hi", "branches", "collisions")}
        return cls(**arrays, **scalars)


def haff_rate(lam: float, c_lam: float, particles: int) -> float:
    """Slope of ``V^-lam`` in natural time: ``(N-1)/N 2^-lam <mu^(lam/2)>`` (module docstring).

    Examples
    --------
    >>> round(haff_rate(1.0, 2 / math.pi, 10**5), 8)  # 2D hard spheres: (1 - 1e-5) / pi
    0.3183067
    """
    return (particles - 1) / particles * 2.0**-lam * c_lam  # Eq. (Vhaff), c_gas lam


def collapse_window(v0: float, v_inj: float) -> tuple[float, float]:
    """The a-priori window ``[8 v0, V_inj / 2]`` (module docstring).

    Examples
    --------
    >>> collapse_window(0.5, 40.0)
    (4.0, 20.0)
    """
    return 8.0 * v0, v_inj / 2.0


def observation_times(v0: float, v_inj: float, rate: float, lam: float, count: int) -> np.ndarray:
    """Natural times where the predicted ``V = (rate t)^(-1/lam)`` runs from ``V_inj/4`` to 8 v0.

    Log-spaced in V; ``rate`` is :func:`haff_rate`.  Raises ``ParameterError``
    if ``V_inj / 4 <= 8 v0`` (no power-law range to collapse).

    Examples
    --------
    >>> observation_times(0.25, 32.0, 0.5, 1.0, 3).round(4).tolist()  # V = 8, 4, 2
    [0.25, 0.5, 1.0]
    """
    big, small = v_inj / 4.0, 8.0 * v0
    if not big > small:  # also NaN: no injection recorded
        raise ParameterError("v_inj", v_inj, f"> 32 v0 = {32 * v0:.6g} (a power-law range)")
    cut = np.geomspace(big, small, count)
    return (cut**-lam) / rate  # V^-lam = rate t, Eq. (Vhaff) with V(0) = oo


def _driven_scales(state: GasState) -> tuple[float, float]:
    """``(v0, V_inj)``: median speed and ``sqrt(<E_award>)`` of the driven run so far."""
    count = state.acc[ACC_INJECTIONS]
    v_inj = math.sqrt(state.acc[ACC_AWARDED] / count) if count > 0 else math.nan
    return float(np.median(state.speeds())), v_inj  # E/2 to each particle of a pair


def sample_branches(
    state: GasState,
    injection,
    plan: SwitchoffPlan,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[BranchCounts, bool]:
    """Branch cooled copies off a driven ``state`` (driven on in place); counts, interrupted.

    The first branch is taken ``plan.spacing`` tau0 after the call; the scales
    (``v0``, ``V_inj``), the window and the times are fixed from the state at the call.
    """
    v0, v_inj = _driven_scales(state)
    rate = haff_rate(state.lam, state.c_lam, len(state.u))
    times = observation_times(v0, v_inj, rate, state.lam, plan.times)
    v_lo, v_hi = collapse_window(v0, v_inj)
    n_bins = max(1, round(plan.per_decade * math.log10(v_hi / v_lo)))
    edges = np.geomspace(v_lo, v_hi, n_bins + 1)
    stationary = np.zeros((plan.groups, n_bins))
    cooled = np.zeros((plan.groups, len(times), n_bins))
    collisions, done, interrupted = 0, 0, False
    try:
        for b in range(plan.branches):
            before = state.collisions
            run_gas_until(state, state.t + plan.spacing * state.tau0, injection, math.inf)
            collisions += state.collisions - before
            g = b * plan.groups // plan.branches
            here = np.histogram(state.speeds(), edges)[0]
            later = np.zeros((len(times), n_bins))
            collisions += _cool_branch(copy.deepcopy(state), times, edges, later)
            stationary[g] += here  # only whole branches are counted (Ctrl-C in between)
            cooled[g] += later
            done += 1
            if progress:
                progress(b + 1, plan.branches)
    except KeyboardInterrupt:
        interrupted = True
    counts = BranchCounts(
        edges,
        times,
        times / state.tau0,
        stationary,
        cooled,
        v0,
        v_inj,
        v_lo,
        v_hi,
        done,
        collisions,
    )
    return counts, interrupted


def _cool_branch(branch: GasState, times: np.ndarray, edges: np.ndarray, out: np.ndarray) -> int:
    """Cool one copy without injection; add its counts at each time to ``out``; its collisions."""
    start, before = branch.t, branch.collisions
    for k, t in enumerate(times):
        run_gas_until(branch, start + t, None, 0.0)
        out[k] += np.histogram(branch.speeds(), edges)[0]
    return branch.collisions - before


def jackknife_ratio(cooled: np.ndarray, stationary: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pooled ratio ``sum cooled / sum stationary`` per bin and its delete-one-group error.

    ``cooled``, ``stationary``: shape ``(groups, bins)``.

    Examples
    --------
    >>> r, e = jackknife_ratio(np.array([[1.0], [3.0]]), np.array([[2.0], [2.0]]))
    >>> r.tolist(), e.round(4).tolist()  # leave-one-out ratios 3/2 and 1/2
    ([1.0], [0.5])
    """
    tot_c, tot_s = cooled.sum(axis=0), stationary.sum(axis=0)
    ratio = np.divide(tot_c, tot_s, out=np.zeros_like(tot_c), where=tot_s > 0)
    g = cooled.shape[0]
    rest_s = tot_s - stationary
    loo = np.divide(tot_c - cooled, rest_s, out=np.zeros_like(cooled), where=rest_s > 0)
    err = np.sqrt((g - 1) / g * np.sum((loo - loo.mean(axis=0)) ** 2, axis=0))
    return ratio, err


def tabulated_phi(lam, d, r, points: int = 1000) -> Callable[[np.ndarray], np.ndarray]:
    """``phi_d(x)`` of :func:`~cascade_theory.cooling.cutoff_d.solve_cutoff_d`, vectorised.

    Tabulated on a log grid of ``x`` from ``1e-3`` to ``1e3`` (or ``x_max``) and
    interpolated linearly in ``ln x``; ``1`` below the grid, ``0`` beyond it
    (``phi_d(1e3) < e^-40`` for ``lam >= 1/2``).  Interpolation error below
    ``1e-4`` (spacing ``0.014`` in ``ln x``; tested between the nodes).

    Examples
    --------
    >>> phi = tabulated_phi(1, 3, 0)
    >>> abs(float(phi(np.array([1.0]))[0]) - 0.7378607532) < 1e-4  # cutoff_d.phi_d(1, 1, 3, 0)
    True
    """
    from ..cooling.cutoff_d import solve_cutoff_d

    sol = solve_cutoff_d(lam, d, r)  # verified: residual and a second resolution
    top = min(1e3, sol.x_max)
    lx = np.linspace(math.log(1e-3), math.log(top), points)
    values = np.array([float(sol.phi(math.exp(u))) for u in lx])

    def phi(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        safe = np.log(np.clip(x, 1e-300, None))
        return np.where(x >= top, 0.0, np.interp(safe, lx, values, left=1.0, right=0.0))

    return phi


def fit_cutoff(v: np.ndarray, ratio: np.ndarray, err: np.ndarray, phi) -> dict:
    """Fit ``V`` of ``ratio ~ phi(v / V)`` (weighted least squares, one parameter).

    Returns ``V``, ``max_deviation`` (largest ``|ratio - phi(v/V)|``) and
    ``chi2_dof``; errors below ``floor = 1e-3`` are raised to it (empty bins).

    Examples
    --------
    >>> v = np.geomspace(1, 10, 11)
    >>> fit = fit_cutoff(v, np.exp(-v / 3), np.full(11, 0.01), lambda x: np.exp(-x))
    >>> round(fit["V"], 6), fit["max_deviation"] < 1e-6
    (3.0, True)
    """
    w = 1.0 / np.maximum(err, 1e-3) ** 2

    def chi2(log_v: float) -> float:
        return float(np.sum(w * (ratio - phi(v / math.exp(log_v))) ** 2))  # Eq. (scaling)

    lo, hi = math.log(v[0]) - 3, math.log(v[-1]) + 3
    grid = np.linspace(lo, hi, 61)
    best = grid[int(np.argmin([chi2(u) for u in grid]))]
    res = minimize_scalar(
        chi2, bounds=(best - 0.1, best + 0.1), method="bounded", options={"xatol": 1e-10}
    )
    V = math.exp(res.x)
    dev = float(np.max(np.abs(ratio - phi(v / V))))
    return {"V": V, "max_deviation": dev, "chi2_dof": chi2(res.x) / max(len(v) - 1, 1)}


def _fit_all(counts: BranchCounts, phi, keep: np.ndarray | None = None) -> list[dict]:
    """One fit per observation time (groups ``keep`` only, if given)."""
    sel = slice(None) if keep is None else keep
    v = np.sqrt(counts.edges[1:] * counts.edges[:-1])
    fits = []
    for k in range(len(counts.times)):
        ratio, err = jackknife_ratio(counts.cooled[sel, k], counts.stationary[sel])
        fits.append(fit_cutoff(v, ratio, err, phi))
    return fits


def _haff_slope(times: np.ndarray, V: np.ndarray, lam: float) -> tuple[float, float]:
    """Slope and intercept of ``V^-lam = a t + b`` (Eq. (Vhaff))."""
    slope, icpt = np.polyfit(times, V**-lam, 1)
    return float(slope), float(icpt)


def collapse(counts: BranchCounts, shapes: dict, lam: float, rate: float) -> dict:
    """The collapse onto each shape in ``shapes`` (name -> (phi, lam)); the first is the theory.

    For the first shape also Haff's law: slope of ``V^-lam`` against ``t`` with
    its delete-one-group jackknife error, against ``rate`` (:func:`haff_rate`).
    """
    out: dict = {"shapes": {}}
    for name, (phi, shape_lam) in shapes.items():
        fits = _fit_all(counts, phi)
        V = np.array([f["V"] for f in fits])
        slope, icpt = _haff_slope(counts.times, V, shape_lam)
        out["shapes"][name] = {
            "lam": shape_lam,
            "fits": fits,
            "max_deviation": max(f["max_deviation"] for f in fits),
            "chi2_dof": float(np.mean([f["chi2_dof"] for f in fits])),
            "haff_slope": slope,
            "haff_residual": float(
                np.max(np.abs(V**-shape_lam - (slope * counts.times + icpt)))
                / np.ptp(V**-shape_lam)
            ),
        }
    theory_name = next(iter(shapes))
    phi, _ = shapes[theory_name]
    g = counts.stationary.shape[0]
    slopes = []
    for drop in range(g):
        keep = np.array([j for j in range(g) if j != drop])
        V = np.array([f["V"] for f in _fit_all(counts, phi, keep)])
        slopes.append(_haff_slope(counts.times, V, lam)[0])
    slopes = np.array(slopes)
    err = math.sqrt((g - 1) / g * float(np.sum((slopes - slopes.mean()) ** 2)))
    theory = out["shapes"][theory_name]
    out["theory"] = theory_name
    out["max_deviation"] = theory["max_deviation"]
    out["haff"] = {
        "form": "V^-lam = a t + b (t natural time after the switch-off)",
        "a": theory["haff_slope"],
        "a_error": err,
        "a_theory": rate,
        "a_relative_error": theory["haff_slope"] / rate - 1,
    }
    return out


def switchoff_figure(record: dict, path) -> str:
    """Draw the collapse of a ``switchoff`` record (ratio against v/V, and V^-lam against t)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    counts, coll = BranchCounts.from_dict(record["counts"]), record["collapse"]
    par = {k: Fraction(v) for k, v in coll["params"].items()}
    theory = coll["shapes"][coll["theory"]]
    v = np.sqrt(counts.edges[1:] * counts.edges[:-1])
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for k, fit in enumerate(theory["fits"]):
        ratio, err = jackknife_ratio(counts.cooled[:, k], counts.stationary)
        label = f"t = {counts.times[k]:.2f}"
        left.errorbar(v / fit["V"], ratio, err, fmt="o", ms=3, label=label)
    x = np.geomspace(0.2, 8, 3000)
    phi_d, phi_1 = (
        tabulated_phi(par["lam"], par["d"], par["r"]),
        tabulated_phi(par["lam"], 1, par["r"]),
    )
    half = x[np.argmin(np.abs(phi_1(x) - 0.5))] / x[np.argmin(np.abs(phi_d(x) - 0.5))]
    left.plot(x, phi_d(x), "k-", label=coll["theory"])
    left.plot(x, phi_1(x * half), "k:", label="phi_1 (1D), same half-point")
    left.set(xscale="log", xlabel="v / V(t)", ylabel="f(v, t) / f_ss(v)")
    left.xaxis.set_minor_formatter(NullFormatter())
    left.set_title("2D gas after switch-off, V fitted per time", fontsize=9)
    left.legend(fontsize=7)
    lam, haff = float(par["lam"]), coll["haff"]
    t, V = counts.times, np.array([f["V"] for f in theory["fits"]])
    right.plot(t, V**-lam, "o", label=f"V(t) fitted with {coll['theory']}")
    V1 = np.array([f["V"] for f in coll["shapes"]["phi_1"]["fits"]])
    right.plot(t, V1**-lam, "s", mfc="none", label="V(t) fitted with phi_1")
    icpt = float(np.mean(V**-lam - haff["a_theory"] * t))
    right.plot(t, haff["a_theory"] * t + icpt, "k-", lw=0.8, label="slope predicted")
    right.set(xlabel="t after switch-off (natural units)", ylabel="V^-lam")
    right.set_title(
        f"a = {haff['a']:.4f} +- {haff['a_error']:.4f}, predicted {haff['a_theory']:.4f}",
        fontsize=9,
    )
    right.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)
