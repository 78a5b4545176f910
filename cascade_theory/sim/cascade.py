"""The linear tail process (Eqs. (lbe), (cp)) as a weighted branching walk.

An energetic particle of speed ``v`` undergoes cascade events at rate
``v^lam mu^(lam/2)`` with ``mu`` from the angular measure of Eq. (g); each event
replaces it by two particles of speeds ``alpha v`` and ``beta v`` (Eq. (sp)).
Given an event, ``mu`` has the density ``mu^(lam/2) w(mu)``, a
Beta((lam+1)/2, (d-1)/2) distribution, and the total rate is ``m v^lam`` with
``m = <mu^(lam/2)>``.

Rather than a doubling population, one line is followed per source particle:
at each event it continues as the alpha child with probability
``pi = alpha^s0/(alpha^s0 + beta^s0)`` (else the beta child) and its weight is
divided by the probability of the choice, so the expected weighted occupation
equals the occupation of the full branching process whatever ``s0`` is.  The
choice ``s0 = 3/2`` (the middle of the proved range ``1 < s < 2`` of
``sigma - d - lam``) keeps the weights' spread small without using the answer.
Each state contributes ``weight x`` its expected dwell time ``1/(m v^lam)``
to the speed histogram (the conditional expectation of the exponential dwell,
which removes that source of noise).  Lines start at the source speed ``V``
and stop below ``v_min V``; since every move goes down, the sink disturbs
nothing above it.  Batches of lines are independent, so the batch means of
:mod:`~cascade_theory.sim.observe` give an honest interval.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..collision import CollisionModel
from .observe import batch_tail_exponent, log_edges
from .scene import Scene

__all__ = [
    "S0",
    "MixtureCascade",
    "local_slopes",
    "mixture_cascade",
    "run",
    "run_cascade",
    "run_cooling_cascade",
    "species_batch",
]

S0 = 1.5


def _batch(rng, n: int, model: CollisionModel, V: float, v_min: float, edges, m: float):
    counts = np.zeros(len(edges) - 1)
    lam = float(model.lam)
    v = np.full(n, V)
    w = np.ones(n)
    events = 0
    for _ in range(100000):
        if v.size == 0:
            break
        idx = np.searchsorted(edges, v, side="right") - 1
        np.add.at(counts, np.clip(idx, 0, len(counts) - 1), w / (m * v**lam))  # dwell
        a, b = model.sample_stretches_at(rng, v)  # Eq. (sp), impacts weighted by rate
        ta, tb = a**S0, b**S0
        pa = ta / (ta + tb)
        take_a = rng.random(v.size) < pa
        v = np.where(take_a, a, b) * v  # Eq. (cp)
        w = w / np.where(take_a, pa, 1 - pa)
        events += v.size
        alive = v >= v_min
        v, w = v[alive], w[alive]
    else:  # pragma: no cover
        raise RuntimeError("cascade lines did not reach the sink")
    return counts, events


def species_batch(model, rng, n, edges, v_min, s0, tables, V=1.0) -> tuple[np.ndarray, int]:
    """Mixture lines from speed ``V`` (species by fraction) down to ``v_min``, per species.

    The multi-species line of :func:`mixture_cascade`:
    at each event the target species ``j`` is drawn by the pair rates, then the
    line continues as the struck target (``alpha``, species ``j``) or the
    projectile (``beta``, species ``k``) with the balancing weights of the
    tables (``model.cascade_tables(s0)``: cumulative target choice, ``a``, ``c``,
    rates, Perron vector).  Returns the dwell-weighted counts, shape ``(K, bins)``.
    """
    cum, a, c, rate, h = tables
    K, nb = model.species_count, len(edges) - 1
    d, lam = float(model.d), float(model.lam)
    counts = np.zeros((K, nb))
    sp = rng.choice(K, size=n, p=[float(f) for f in model.fractions])
    v, w = np.full(n, float(V)), np.ones(n)
    events = 0
    for _ in range(1_000_000):
        if v.size == 0:
            break
        idx = np.searchsorted(edges, v, side="right") - 1
        ok = (idx >= 0) & (idx < nb)
        np.add.at(counts, (sp[ok], idx[ok]), (w / (rate[sp] * v**lam))[ok])  # expected dwell
        j = (rng.random(v.size)[:, None] > cum[sp]).sum(axis=1)  # target species, by nu_kj
        j = np.minimum(j, K - 1)
        mu = np.ones(v.size) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, v.size)  # Eq. (g)
        alpha = a[sp, j] * np.sqrt(mu)  # the struck target (species j)
        beta = np.sqrt(np.maximum(1 - (1 - c[sp, j] ** 2) * mu, 0))  # the projectile (species k)
        ta, tb = alpha**s0 * h[j], beta**s0 * h[sp]
        pa = ta / (ta + tb)
        take = rng.random(v.size) < pa
        v = np.where(take, alpha, beta) * v  # Eq. (cp), one child followed
        w = w / np.where(take, pa, 1 - pa)
        sp = np.where(take, j, sp)
        events += v.size
        alive = v >= v_min
        v, w, sp = v[alive], w[alive], sp[alive]
    return counts, events


@dataclass
class MixtureCascade:
    """Per-batch, per-species speed histograms of the weighted multi-species cascade."""

    edges: np.ndarray
    counts: np.ndarray  # shape (batches, K, bins)
    events: int
    window: tuple[float, float]
    fits: dict = field(default_factory=dict)


def mixture_cascade(
    model: CollisionModel,
    lines: int = 20000,
    batches: int = 10,
    *,
    seed: int = 0,
    v_min: float = 1e-7,
    window: tuple[float, float] = (1e-5, 1e-2),
    s0: float = 1.5,
) -> MixtureCascade:
    """The linear tail process of the mixture, followed one weighted line per source particle.

    As :mod:`cascade_theory.sim.cascade` for one species: at each event the line
    continues as the struck target (``alpha``, species ``j``) with probability
    ``alpha^s0 h_j/(alpha^s0 h_j + beta^s0 h_k)``, else as the projectile
    (``beta``, species ``k``), its weight divided by that probability, so the
    expected weighted occupation is that of the full branching process whatever
    the choice.  ``h`` is the Perron vector of ``T(s0)`` at the fixed
    ``s0 = 3/2`` (not the answer): it balances the weights across species, as
    ``s0`` balances them across speeds.  Lines can move *up*
    (``alpha > 1`` for a heavy projectile), but never by more than
    ``(1 + r)^(K-1)`` overall (module docstring), so a line stopped below
    ``v_min`` could not have come back above ``2^(K-1) v_min``: the sink
    disturbs nothing in a window above that.
    The fit (sim.observe's batch estimator) is made on the total and on each
    species: ``fits["total"]``, ``fits[k]``.

    Examples
    --------
    >>> from cascade_theory.collision import SpeciesMixture
    >>> res = mixture_cascade(SpeciesMixture(3, 1, 0, [1, 2], ["0.5", "0.5"]), 2000, 4,
    ...                       v_min=1e-5, window=(1e-4, 1e-2))
    >>> 5.0 < res.fits["total"]["sigma_estimate"] < 5.5
    True
    """
    edges = log_edges(v_min, 10.0, per_decade=10)
    rng = np.random.default_rng(seed)
    tables = model.cascade_tables(s0)
    runs = [
        species_batch(model, rng, max(1, lines // batches), edges, v_min, s0, tables)
        for _ in range(batches)
    ]
    counts = np.array([c for c, _ in runs])
    out = MixtureCascade(edges, counts, sum(e for _, e in runs), window)
    d = float(model.d)
    out.fits["total"] = batch_tail_exponent(counts.sum(axis=1), edges, d, window)
    for k in range(model.species_count):
        out.fits[k] = batch_tail_exponent(counts[:, k, :], edges, d, window)
    return out


def _species_shares(counts: np.ndarray, edges: np.ndarray, window: tuple) -> dict:
    """Each species' share of the tail in the fit window: the batch mean and its standard error.

    The shares estimate the tail amplitudes ``A_k`` (normalised to sum 1) of
    :meth:`~cascade_theory.collision.species.SpeciesMixture.amplitudes`, since
    every species has the same exponent.
    """
    inside = (edges[:-1] >= window[0]) & (edges[1:] <= window[1])
    per = counts[:, :, inside].sum(axis=2)  # (batches, K)
    share = per / per.sum(axis=1, keepdims=True)
    sem = share.std(axis=0, ddof=1) / np.sqrt(share.shape[0])
    return {"species_share": share.mean(axis=0).tolist(), "species_share_sem": sem.tolist()}


def local_slopes(
    batch_counts: np.ndarray, edges: np.ndarray, model, window: tuple[float, float]
) -> list[dict]:
    """Local slope of the tail in one-decade windows, against the adiabatic guess.

    Windows of one decade, their centres half a decade apart, inside
    ``window``; in each, the exponent ``sigma`` of ``f ~ v^-sigma`` is fitted
    per batch (binned MLE, :func:`~cascade_theory.sim.observe.batch_tail_exponent`
    without the window systematic) and reported with its standard error and 95%
    t-interval over batches.  The guess is ``sigma`` of the law frozen at the
    window's centre (``model.local_model(v)``, Eq. (root) with ``r(v mu^(1/2))``),
    at 8 digits.

    Examples
    --------
    A pure power law ``f ~ v^-5.5`` in 3D, binned, and a constant law: every
    window measures 5.5 and the guess is Eq. (main) at ``r = 1/2``
    (``sigma(3, 1, 1/2) = 5.4376950...``).

    >>> from cascade_theory.sim.observe import log_edges
    >>> from cascade_theory.collision.restitution import ViscoelasticModel
    >>> class Half:
    ...     def r_np(self, g): return np.full(np.shape(g), 0.5)
    ...     def r_mp(self, g): return __import__("mpmath").mpf("0.5")
    >>> edges = log_edges(1e-4, 1, 10)
    >>> mass = np.diff(edges ** (3 - 5.5)) / (3 - 5.5)  # n(v) = v^(d - 1 - sigma)
    >>> rows = local_slopes(np.array([1e9 * mass] * 4), edges, ViscoelasticModel(3, 1, Half()),
    ...                     (1e-4, 1e-1))
    >>> [round(row["slope"], 6) for row in rows], round(rows[0]["adiabatic"], 6)
    ([5.5, 5.5, 5.5, 5.5, 5.5], 5.437695)
    """
    from ..driven.exponent import sigma
    from .observe import batch_tail_exponent

    lo, hi = (math.log10(w) for w in window)
    rows = []
    for k in range(math.floor(2 * (hi - lo - 1) + 1e-9) + 1):
        a = lo + k / 2
        fit = batch_tail_exponent(
            batch_counts, edges, model.d, (10**a, 10 ** (a + 1)), systematic=False
        )
        centre = 10 ** (a + 0.5)
        guess = sigma(model.local_model(f"{centre:.6e}"), digits=8)
        rows.append(
            {
                "v": centre,
                "window": fit["fit_window"],
                "slope": fit["sigma_estimate"],
                "sem": fit["sigma_sem"],
                "ci": fit["sigma_ci_stat"],
                "adiabatic": float(guess),
            }
        )
    return rows


def run_cascade(scene: Scene, progress: Callable[[int, int], None] | None = None) -> dict:
    """Run a ``cascade`` scene; returns the measured quantities (see ``simulate``).

    Examples
    --------
    >>> from cascade_theory.sim.scene import scene_from_dict
    >>> s = scene_from_dict({"scene": {"engine": "cascade", "d": 3, "lam": 1, "lines": 4000,
    ...                      "batches": 4, "v_min": 1e-4}, "observe": {"tail_exponent": True}})
    >>> res = run_cascade(s)
    >>> 5.1 < res["sigma_estimate"] < 5.4
    True
    """
    start = time.perf_counter()
    model = scene.collision.kernel("cascade")
    V, v_min = scene.source, scene.v_min * scene.source
    K = model.species_count
    # a mixture line can move up, by at most (1 + r)^(K-1) < 2^(K-1) overall
    edges = log_edges(v_min, V * 2.0 ** (K - 1), per_decade=10) if K > 1 else None
    edges = log_edges(v_min, V, per_decade=10) if K == 1 else edges
    m = model.mean_rate()  # <mu^(lam/2)>: the total event rate at unit speed
    rng = np.random.default_rng(scene.seed)
    per = max(1, scene.lines // scene.batches)
    tables = model.cascade_tables(S0) if K > 1 else None

    def one_batch() -> tuple[np.ndarray, int]:
        if K == 1:
            return _batch(rng, per, model, V, v_min, edges, m)
        counts, ev = species_batch(model, rng, per, edges, v_min, S0, tables, V)
        species_counts.append(counts)
        return counts.sum(axis=0), ev  # the pooled tail: every species shares sigma

    species_counts: list[np.ndarray] = []
    batch_counts = []
    events = 0
    interrupted = False
    try:
        for k in range(scene.batches):
            counts, ev = one_batch()
            batch_counts.append(counts)
            events += ev
            if progress:
                progress(k + 1, scene.batches)
    except KeyboardInterrupt:
        interrupted = True
    out: dict = {"events": events, "lines": per * len(batch_counts), "partial": interrupted}
    if interrupted:
        out["partial_reason"] = (
            f"interrupted after {len(batch_counts)} of {scene.batches} batches; "
            "the histogram and the exponent use the completed batches"
        )
    counts = np.array(batch_counts) if batch_counts else np.zeros((0, len(edges) - 1))
    out["histogram"] = {"edges": edges.tolist(), "counts": counts.sum(axis=0).tolist()}
    if scene.observe.get("tail_exponent") and len(batch_counts) >= 2:
        window = (10 * v_min, 1e-2 * V)
        out.update(batch_tail_exponent(counts, edges, scene.d, window))
        out["fit_rule"] = "cascade: [10 v_min V, 1e-2 V]"
        if species_counts:
            out.update(
                _species_shares(np.array(species_counts[: len(batch_counts)]), edges, window)
            )
        if hasattr(model, "local_model") and not interrupted:  # velocity-dependent r
            out["local_slopes"] = local_slopes(counts, edges, model, window)
        elif hasattr(model, "local_model"):  # Ctrl-C: 13 adiabatic solves would delay the stop
            out.setdefault("reasons", {})["local_slopes"] = "interrupted: not computed"
    elif scene.observe.get("tail_exponent"):
        out["reasons"] = {"sigma_estimate": "fewer than two completed batches (interrupted)"}
    out["wall_seconds"] = time.perf_counter() - start
    return out


def run_cooling_cascade(scene: Scene, progress: Callable[[int, int], None] | None = None) -> dict:
    """The freely cooling linear cascade in d = 1, 2, 3: the source is switched off at t = 0.

    With the source on forever before ``t = 0``, the density at time ``t`` after
    switch-off is the stationary occupation restricted to lines older than
    ``t``; each line's dwell segments ``[A_k, A_(k+1))`` (exponential dwell times
    of rate ``m v^lam``, ``m = <mu^(lam/2)>``) contribute their overlap with
    ``[t, oo)``.  The ratio ``n(v, t)/n_s(v)`` should equal ``phi_d(v/V(t))``
    (Eq. (scaling)).

    1D: ``phi`` of :mod:`cascade_theory.cooling.cutoff` and, for ``p = q = 1/2`` and a
    source far above, ``V(t) = (c lam t)^(-1/lam) = 2 t^(-1/lam)`` (Eqs. (Vhaff),
    (decaysoln) with ``c = 2^-lam/lam``).  ``d = 2, 3`` (the paper's model,
    ``0 < lam <= 1``): ``phi_d`` of :mod:`cascade_theory.cooling.cutoff_d` in its
    normalisation ``lam c / <mu^(lam/2)> = 2^-lam``, so that
    ``V(t) = (c lam t)^(-1/lam) = 2 (m t)^(-1/lam)``.

    ``V(t)`` is measured from each snapshot as the speed where the ratio
    crosses 1/2, divided by the ``x`` where ``phi = 1/2``; the collapse
    deviation is then the largest ``|ratio - phi(v/V)|`` where
    ``0.05 <= phi <= 0.95``.
    """
    start = time.perf_counter()
    if scene.d != 1:
        _check_cooling_d(scene)
    times = [float(t) for t in scene.observe["snapshots"]]
    edges = log_edges(scene.v_min * scene.source, scene.source * 2, per_decade=20)
    stationary, late, events = _cooling_lines(scene, times, edges)
    out: dict = {"events": events, "lines": scene.lines, "partial": False, "snapshots": []}
    collapse = _cooling_collapse if scene.d == 1 else _cooling_collapse_d
    out.update(collapse(scene, times, edges, stationary, late, progress))
    out["wall_seconds"] = time.perf_counter() - start
    return out


def _check_cooling_d(scene: Scene) -> None:
    """phi_d exists for the paper's model in d = 2, 3 with 0 < lam <= 1."""
    from ..core.params import ParameterError

    if scene.d not in (2, 3):
        raise ParameterError("scene.d", scene.d, "1, 2 or 3 for the cooling cascade")
    if not 0 < scene.lam <= 1:
        raise ParameterError("scene.lam", scene.lam, "0 < lam <= 1 for the cooling cascade")
    model = scene.collision  # a new model each time the property is read: ask one of them
    if model.paper_reduction() is not model:
        raise ParameterError(
            "collision", scene.collision_table, "the paper's model (no [collision] table)"
        )


def _cooling_lines(scene: Scene, times: list, edges: np.ndarray):
    """Stationary occupation and the occupation older than each time, from weighted lines."""
    lam = scene.lam
    model = scene.collision
    m = model.mean_rate()  # <mu^(lam/2)>; exactly 1.0 in 1D (mu = 1)
    V0, v_min = scene.source, scene.v_min * scene.source
    rng = np.random.default_rng(scene.seed)
    n = scene.lines
    nb = len(edges) - 1
    stationary = np.zeros(nb)
    late = np.zeros((len(times), nb))
    v = np.full(n, V0)
    w = np.ones(n)
    age = np.zeros(n)
    events = 0
    while v.size:
        dwell = rng.exponential(1.0, v.size) / (m * v**lam)  # total rate m v^lam
        idx = np.clip(np.searchsorted(edges, v, side="right") - 1, 0, nb - 1)
        np.add.at(stationary, idx, w * dwell)
        end = age + dwell
        for j, t in enumerate(times):
            overlap = np.clip(end - np.maximum(age, t), 0, None)
            np.add.at(late[j], idx, w * overlap)
        a, b = model.sample_stretches_at(rng, v)  # Eq. (sp); 1D: Eq. (cp-1d), no draw
        pa = a**S0 / (a**S0 + b**S0)
        take_a = rng.random(v.size) < pa
        v = np.where(take_a, a, b) * v
        w = w / np.where(take_a, pa, 1 - pa)
        age = end
        events += v.size
        keep = v >= v_min
        v, w, age = v[keep], w[keep], age[keep]
    return stationary, late, events


def _collapse_snapshot(vv: np.ndarray, rr: np.ndarray, phi, x_half: float) -> dict:
    """V from the last downward crossing of 1/2, phi(v/V) and the largest deviation."""
    cross = np.nonzero((rr[:-1] >= 0.5) & (rr[1:] < 0.5))[0]
    if not cross.size:
        return {}
    i = cross[-1]
    frac = (rr[i] - 0.5) / (rr[i] - rr[i + 1])
    v_half = math.exp(math.log(vv[i]) + frac * math.log(vv[i + 1] / vv[i]))
    Vt = v_half / x_half
    theory = np.array([phi(float(x)) for x in vv / Vt])
    band = (theory >= 0.05) & (theory <= 0.95)
    dev = float(np.max(np.abs(rr[band] - theory[band]))) if band.any() else float("nan")
    tail = (theory > 1e-4) & (theory < 0.05) & (rr > 0) & (vv > v_half)
    log_dev = float(np.max(np.abs(np.log(rr[tail] / theory[tail])))) if tail.any() else None
    return {"V": Vt, "phi": theory.tolist(), "max_deviation": dev, "tail_log_deviation": log_dev}


def _haff_fit(times: list, measured_V: list, lam: float, m: float) -> dict:
    """Haff's law ``V^-lam = c lam (t + t0)`` (Eq. (Vhaff)) fitted to the measured V(t).

    The offset ``t0`` absorbs the finite source speed; in the normalisation of
    ``phi_d`` the slope is ``c lam = 2^-lam <mu^(lam/2)>``.
    """
    if len(measured_V) < 2:
        return {}
    slope, intercept = np.polyfit(times, np.asarray(measured_V) ** -lam, 1)
    theory = 2**-lam * m
    return {
        "haff_fit": {
            "form": "V^-lam = a (t + t0)",
            "a": float(slope),
            "t0": float(intercept / slope),
            "a_theory": theory,
            "a_relative_error": float(slope / theory - 1),
        }
    }


def _phi_and_half(lam, d, r):
    """``phi_d`` as a float function (0 beyond ``x_max``) and the ``x`` where it is 1/2."""
    from scipy.optimize import brentq

    from ..cooling.cutoff_d import solve_cutoff_d

    sol = solve_cutoff_d(lam, d, r)  # verified (residual, second resolution)

    def phi(x: float) -> float:
        return 0.0 if x >= sol.x_max else float(sol.phi(x))

    return phi, brentq(lambda x: phi(x) - 0.5, 1e-6, sol.x_max, xtol=1e-14)


def _cooling_collapse_d(scene: Scene, times, edges, stationary, late, progress) -> dict:
    """The collapse onto phi_d (d = 2, 3) and Haff's law for V(t).

    For contrast, each snapshot is also collapsed onto the one-dimensional
    ``phi_1`` (same ``lam``, ``r``; its own half-point): ``max_deviation_phi_1``
    says how well the simulation tells the two shapes apart.
    """
    lam, model = scene.lam, scene.collision
    phi, x_half = _phi_and_half(model.lam, model.d, model.r)
    phi_1, x_half_1 = _phi_and_half(model.lam, 1, model.r)
    centers = np.sqrt(edges[:-1] * edges[1:])
    filled = stationary > 0
    snaps = []
    for j, t in enumerate(times):
        vv, rr = centers[filled], late[j][filled] / stationary[filled]
        snap = {"t": t, "v": vv.tolist(), "ratio": rr.tolist()}
        snap.update(_collapse_snapshot(vv, rr, phi, x_half))
        if "max_deviation" in snap:
            snap["max_deviation_phi_1"] = _collapse_snapshot(vv, rr, phi_1, x_half_1)[
                "max_deviation"
            ]
        snaps.append(snap)
        if progress:
            progress(j + 1, len(times))
    out: dict = {"snapshots": snaps, "phi_normalisation": "lam c / <mu^(lam/2)> = 2^-lam"}
    for key, snap_key in (
        ("collapse_max_deviation", "max_deviation"),
        ("collapse_max_deviation_phi_1", "max_deviation_phi_1"),
        ("tail_log_deviation", "tail_log_deviation"),
    ):
        values = [snap[snap_key] for snap in snaps if snap.get(snap_key) is not None]
        if values:
            out[key] = max(values)
    measured_V = [snap["V"] for snap in snaps if "V" in snap]
    out.update(_haff_fit(times[: len(measured_V)], measured_V, lam, model.mean_rate()))
    # V = (c lam t)^(-1/lam), Eq. (Vhaff)
    out.update(_power_fit(times, measured_V, lam, 2 * model.mean_rate() ** (-1 / lam)))
    return out


def _cooling_collapse(scene: Scene, times, edges, stationary, late, progress) -> dict:
    """The collapse onto phi and the fit of V(t) (p = 1/2 only: Eq. (decaysoln))."""
    from .observe import cutoff_collapse

    lam, p = scene.lam, float(scene.collision.p)
    centers = np.sqrt(edges[:-1] * edges[1:])
    filled = stationary > 0
    vs, rs = [], []
    for j in range(len(times)):
        vs.append(centers[filled])
        rs.append(late[j][filled] / stationary[filled])
        if progress:
            progress(j + 1, len(times))
    coll = cutoff_collapse(vs, rs, times, lam) if p == 0.5 else {"snapshots": []}
    out: dict = {"snapshots": coll["snapshots"]}
    measured_V = [snap["V"] for snap in coll["snapshots"] if "V" in snap]
    for key in ("collapse_max_deviation", "tail_rate", "tail_rate_theory"):
        if key in coll:
            out[key] = coll[key]
    # V = (c lam t)^(-1/lam), c lam = 2^-lam (Eq. (decaysoln), p = 1/2 only)
    out.update(_power_fit(times, measured_V, lam, 2.0 if p == 0.5 else None))
    return out


def _power_fit(times, measured_V: list, lam: float, A_theory: float | None) -> dict:
    """``V = A t^b`` fitted in log-log to the measured V(t), against ``b = -1/lam``."""
    if len(measured_V) < 2:
        return {}
    slope, intercept = np.polyfit(np.log(times[: len(measured_V)]), np.log(measured_V), 1)
    return {
        "cutoff_decay_exponent": float(slope),
        "cutoff_fit": {
            "form": "V = A t^b",
            "A": float(math.exp(intercept)),
            "b": float(slope),
            "A_theory": A_theory,
            "b_theory": -1 / lam,
        },
    }


def run(scene: Scene, progress: Callable[[int, int], None] | None = None) -> dict:
    """Run a ``cascade`` scene: the stationary cascade, or the cooling one with a switch-off."""
    if scene.switch_off is not None:
        return run_cooling_cascade(scene, progress)
    return run_cascade(scene, progress)
