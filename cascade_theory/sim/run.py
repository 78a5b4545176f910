"""Run a scene: dispatch to its engine, measure only what the scene asks for.

``simulate(scene)`` returns a :class:`SimResult`, a JSON-ready dictionary:
``scene`` (every default filled in), ``model``, the counts (``collisions`` or
``events``), ``wall_seconds``, ``partial`` (true if interrupted, with
``partial_reason``) and, per observable, ``sigma_estimate``, ``sigma_ci``,
``sigma_theory``, ``theory_in_interval`` and ``verdict`` (tail_exponent),
``histogram`` (distribution), ``energy_series`` and ``energy_ledger_error``
(energy), ``v0`` and ``V`` (cutoff), ``lorentzian`` and ``snapshots``.  The
JSON is strict: a quantity that could not be computed is ``null`` and
``reasons`` says why.

Engines: :data:`ENGINES` maps the scene's ``model`` to a module with
``run(scene, progress) -> dict``; a new engine is a new module and one line
there.  Time in the gas model is measured in initial mean free times ``tau0``
(the inverse of the mean collision frequency per particle at t = 0), and the
injection rate ``gamma`` is per particle per ``tau0``.
"""

from __future__ import annotations

import importlib
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import TypedDict

import numpy as np

from ..core.params import ParameterError
from ..driven.scaling import scaling_exponents
from .scene import Scene, load_scene, scene_from_dict

__all__ = [
    "COMBINATION",
    "ENGINES",
    "MAX_REPLICAS",
    "PARTIAL_REASON",
    "Combined",
    "Ensemble",
    "Result",
    "SimResult",
    "combine_replicas",
    "engine",
    "finish",
    "replica_seeds",
    "result_record",
    "sigma_theory",
    "simulate",
    "simulate_ensemble",
]

ENGINES: dict[str, str] = {
    "gas": "cascade_theory.sim.gas",  # nonlinear DSMC (Sec. VI)
    "cascade": "cascade_theory.sim.cascade",  # linear tail process (Eqs. (lbe), (cp))
    "bins": "cascade_theory.sim.bins",  # 1D velocity bins (Sec. VII)
    "hcs": "cascade_theory.sim.hcs",  # freely cooling gas in scaled velocity (Eq. (cooling))
    "crossover": "cascade_theory.sim.crossover",  # driven -> switch-off -> HCS (Sec. VIII)
}
"""Engine modules by the scene's ``model`` (imported on first use: numba is slow to load)."""


class SimResult(TypedDict, total=False):
    """The keys of a simulation result (every engine; each present only when measured)."""

    scene: dict
    model: str
    partial: bool
    partial_reason: str
    reasons: dict
    wall_seconds: float
    compile_seconds: float
    collisions: int
    candidates: int
    acceptance: float
    collisions_per_second: float
    events: int
    lines: int
    steps: int
    tau0: float
    t_reached: float
    sigma_estimate: float
    sigma_ci: list
    sigma_ci_stat: list
    sigma_sem: float
    sigma_window_systematic: float | None
    sigma_theory: float
    theory_in_interval: bool
    verdict: str
    batches: int
    fit_window: list
    fit_rule: str
    fit_ks_distance: float
    fit_error: str
    per_batch: list
    histogram: dict
    v0: float | None
    V: float | None
    energy_series: list
    energy_ledger_error: float
    momentum_drift: float
    lorentzian: dict
    snapshots: list
    scan: list
    exponent_fit: dict
    exponent_theory: dict
    balance_slope: float


def engine(model: str) -> ModuleType:
    """The engine module of a scene model (``"gas"``, ``"cascade"``, ``"bins"``).

    Examples
    --------
    >>> engine("cascade").__name__
    'cascade_theory.sim.cascade'
    """
    return importlib.import_module(ENGINES[model])


def sigma_theory(scene: Scene) -> float | None:
    """The exponent the scene's tail should have (15 digits).

    Eq. (main) at the scene's ``(d, lam, r)`` (r exact if written as a string);
    with a ``[collision]`` table, the exponent of the model it names
    (:func:`~cascade_theory.sigma` of ``scene.collision``), or ``None`` for a
    model that has no single exponent (velocity-dependent restitution).

    Examples
    --------
    >>> from cascade_theory.sim.scene import scene_from_dict
    >>> base = {"engine": "gas", "d": 2, "lam": 0.0, "r": 0.0, "particles": 100, "duration": 1.0}
    >>> round(sigma_theory(scene_from_dict({"scene": base})), 5)  # Eq. (main), 2D Maxwell
    3.1952
    >>> table = {"collision": {"restitution": "uniform:0:0.5"}}
    >>> round(sigma_theory(scene_from_dict({"scene": base, **table})), 5)  # E_r of Eq. (main)
    3.27084
    """
    from ..driven.exponent import sigma

    if scene.collision_table:
        model = scene.collision  # no single exponent if r depends on the impact speed
        return float(sigma(model, digits=15)) if model.has_exponent else None
    r = scene.r_exact if isinstance(scene.r_exact, str) else repr(scene.r)
    return float(sigma(repr(float(scene.d)), repr(scene.lam), r, digits=15))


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
        return Result(finish(_run_scan(scene, progress)))
    # the result is a SimResult (a TypedDict: a plain dict for JSON and the CLI)
    out = engine(scene.engine).run(scene, progress)
    result = {"scene": scene.as_dict(), "engine": scene.engine, **out}
    if scene.observe.get("tail_exponent") and (theory := sigma_theory(scene)) is not None:
        result["sigma_theory"] = theory
    if not scene.observe.get("distribution"):
        result.pop("histogram", None)
    return Result(finish(result))


def _verdict(result: dict) -> None:
    """Say in the result itself whether its interval covers Eq. (main) (or the model's sigma)."""
    lo, hi = result["sigma_ci"]
    th = result["sigma_theory"]
    what = "the model's sigma" if result.get("scene", {}).get("collision") else "Eq. (main)"
    covers = bool(lo <= th <= hi)
    result["theory_in_interval"] = covers
    scope = "95% interval"
    if result.get("sigma_window_systematic", 0.0) is None:
        scope = "95% statistical interval (window systematic unknown)"
    if covers:
        result["verdict"] = f"the {scope} [{lo:.5g}, {hi:.5g}] covers {what} {th:.5g}"
    else:
        gap = (lo - th if th < lo else th - hi) / th
        result["verdict"] = (
            f"the {scope} [{lo:.5g}, {hi:.5g}] EXCLUDES {what} sigma = {th:.5g} "
            f"(by {100 * gap:.2f}% of sigma)"
        )


def _strict(value, path: str, reasons: dict):
    """``value`` with every non-finite float replaced by None (its path noted in reasons)."""
    if isinstance(value, dict):
        return {k: _strict(v, f"{path}.{k}" if path else str(k), reasons) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_strict(v, f"{path}[{i}]", reasons) for i, v in enumerate(value)]
    if isinstance(value, float | np.floating) and not math.isfinite(value):
        reasons.setdefault(path, f"not a finite number ({value})")
        return None
    return value


class Result(dict):
    """A simulation result: a plain dict (JSON, the CLI) that also shows itself in Jupyter.

    Examples
    --------
    >>> res = Result({"engine": "cascade", "sigma_estimate": 5.2})
    >>> res["engine"], isinstance(res, dict)
    ('cascade', True)
    """

    @property
    def value(self) -> float | None:
        """The fitted tail exponent, None when the scene fits none."""
        return self.get("sigma_estimate")

    @property
    def bounds(self) -> tuple[float, float] | None:
        """The 95% interval of the fitted exponent, None when the scene fits none."""
        ci = self.get("sigma_ci")
        return None if ci is None else tuple(ci)

    @property
    def method(self) -> str:
        """The engine that ran the scene (the scene's ``engine`` key)."""
        return self.get("engine")

    @property
    def seconds(self) -> float | None:
        """The measured wall time of the run."""
        return self.get("wall_seconds")

    @property
    def predicted_seconds(self) -> float | None:
        """The cost model's prediction, when the caller recorded one (``predicted_seconds``)."""
        return self.get("predicted_seconds")

    def as_record(self) -> dict:
        """The JSON record of ``cascade-theory simulate --json`` (:func:`result_record`)."""
        return result_record(self)

    def _repr_html_(self) -> str:
        from ..outputs.notebook import sim_result_html

        return sim_result_html(self)

    def to_pandas(self, what: str = "summary"):
        """Observables as a DataFrame (``"summary"``, ``"histogram"``, ``"per_batch"``)."""
        from ..outputs.notebook import sim_result_to_pandas

        return sim_result_to_pandas(self, what)


PARTIAL_REASON = (
    "interrupted (SIGINT): every value describes the run up to the interruption; "
    "values that could not be measured are null"
)
"""A partial result's ``partial_reason`` when its engine gives none."""


def result_record(result) -> dict:
    """A simulation result (a mapping or a dataclass) as the JSON record the CLI prints.

    A partial result says why it is partial (the engine's own reason, when it gives one).

    Examples
    --------
    >>> result_record({"model": "bins", "partial": True})["partial_reason"][:11]
    'interrupted'
    """
    import dataclasses

    if dataclasses.is_dataclass(result) and not isinstance(result, type):
        data = dataclasses.asdict(result)
    else:
        data = dict(result)
    if data.get("partial"):
        data.setdefault("partial_reason", PARTIAL_REASON)
    return data


def finish(result: dict) -> SimResult:
    """The result as strict JSON data: verdict on the theory, non-finite numbers as null.

    Examples
    --------
    >>> finish({"v0": float("nan"), "reasons": {"v0": "no sample"}})
    {'v0': None, 'reasons': {'v0': 'no sample'}}
    >>> finish({"x": [1.0, float("inf")]})["reasons"]
    {'x[1]': 'not a finite number (inf)'}
    """
    reasons = dict(result.get("reasons") or {})
    if "sigma_estimate" in result and "sigma_theory" in result:
        _verdict(result)
    elif result.get("partial") and result.get("scene", {}).get("observe", {}).get("tail_exponent"):
        reasons.setdefault("sigma_estimate", "interrupted before the exponent could be fitted")
    clean = _strict({k: v for k, v in result.items() if k != "reasons"}, "", reasons)
    if reasons:
        clean["reasons"] = reasons
    return clean


def _run_scan(scene: Scene, progress) -> dict:
    """One gas run per injection rate, then the exponents of V and v0 in gamma (Sec. VI).

    Stopped by SIGINT (Ctrl-C), the scan keeps the rates whose runs completed
    (the interrupted run is left out) and says so in ``partial_reason``; the
    exponents are fitted only if two or more rates completed.
    """
    start = time.perf_counter()
    rows, stop = _scan_rows(scene, progress)
    out: dict = {"scene": scene.as_dict(), "engine": "gas", "scan": rows}
    if len(rows) >= 2:
        out.update(_scan_fit(scene, rows))
    else:
        out["reasons"] = {"exponent_fit": "fewer than two completed rates (interrupted)"}
    out["collisions"] = sum(r["collisions"] for r in rows)
    out["wall_seconds"] = time.perf_counter() - start
    out["partial"] = stop is not None
    if stop is not None:
        out["partial_reason"] = _scan_partial_reason(scene, rows, stop)
    return out


def _scan_rows(scene: Scene, progress) -> tuple[list[dict], dict | None]:
    """The completed rows of a scan, and (if SIGINT stopped it) where it stopped."""
    rows: list[dict] = []
    base = scene.as_dict()
    base.pop("scan")
    gas = engine("gas")
    rates = scene.scan["rates"]
    for k, rate in enumerate(rates):
        data = {
            **base,
            "effects": {
                **base["effects"],
                "injection": {**base["effects"]["injection"], "rate": rate},
            },
        }
        data["observe"] = {**data["observe"], "cutoff": True}
        try:
            res = gas.run(scene_from_dict(data), None)
        except KeyboardInterrupt:  # outside the engine's own loop (set-up, compilation)
            return rows, {"index": k, "rate": rate, "collisions": None}
        if res.get("partial"):  # the engine caught SIGINT and returned what it had
            return rows, {"index": k, "rate": rate, "collisions": res.get("collisions")}
        keys = ("v0", "V", "collisions", "wall_seconds")
        rows.append({"rate": rate, **{key: res[key] for key in keys}})
        if progress:
            progress(k + 1, len(rates))
    return rows, None


def _scan_fit(scene: Scene, rows: list[dict]) -> dict:
    """Fitted and Sec. VI exponents of V and v0 in gamma, and the slope of Eq. (bal)."""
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
    return {"exponent_fit": fit, "exponent_theory": theory, "balance_slope": bal_slope}


def _scan_partial_reason(scene: Scene, rows: list[dict], stop: dict) -> str:
    """What an interrupted scan holds, in words."""
    n = len(scene.scan["rates"])
    lost = "" if stop["collisions"] is None else f", {stop['collisions']} collisions"
    held = (
        f"the exponent fit uses those {len(rows)} rates"
        if len(rows) >= 2
        else "no exponent fit (it needs two completed rates)"
    )
    count = {0: "no completed rate", 1: "1 completed rate"}.get(
        len(rows), f"{len(rows)} completed rates"
    )
    return (
        f"interrupted (SIGINT) during the run at gamma = {stop['rate']:g} "
        f"(rate {stop['index'] + 1} of {n}; that run is left out{lost}): the scan holds "
        f"{count}; {held}"
    )


def _simulate_seed(args: tuple[dict, int]) -> dict:
    data, seed = args
    data = {**data, "scene": {**data["scene"], "seed": seed}}
    return simulate(scene_from_dict(data))


def replica_seeds(seed: int, replicas: int) -> list[int]:
    """The seeds of ``replicas`` independent replicas of a scene with seed ``seed``.

    Replica ``k`` runs with the first 32-bit word of numpy's
    ``SeedSequence(seed).spawn(replicas)[k]`` (spawn key ``(k,)``): the streams
    are independent by construction of ``SeedSequence``, reproducible from the
    scene's seed alone, and replica ``k`` has the same seed whatever the number
    of replicas, so adding replicas keeps the earlier ones.

    Examples
    --------
    >>> replica_seeds(3, 2) == replica_seeds(3, 4)[:2]
    True
    >>> len(set(replica_seeds(3, 100)))
    100
    """
    children = np.random.SeedSequence(int(seed)).spawn(int(replicas))
    return [int(c.generate_state(1, dtype=np.uint32)[0]) for c in children]


@dataclass(frozen=True)
class Combined:
    """Replica estimates combined into one interval (see :func:`combine_replicas`)."""

    estimate: float
    sem: float
    ci_stat: tuple[float, float]
    systematic: float | None
    ci: tuple[float, float]
    f_ratio: float
    p_heterogeneity: float


def combine_replicas(
    estimates: Sequence[float],
    sems: Sequence[float],
    systematics: Sequence[float | None],
    batches: Sequence[int],
) -> Combined:
    """The mean of ``N >= 2`` replica estimates with a Student-t interval from their spread.

    The replicas are independent and identically distributed, so the
    equal-weight mean is efficient and ``mean +- t(0.975, N - 1) s / sqrt(N)``
    (``s`` the replicas' sample standard deviation) is an exact 95% interval
    for normal estimates whatever each replica's own error bar says.  Weighting
    by the replicas' ``1 / sem^2`` is not used: each ``sem`` is itself estimated
    from a few batches, and weights from noisy variances favour replicas whose
    error is underestimated (an interval that undercovers).  The replicas'
    ``sems`` serve a check instead, the one-way analysis of variance of the
    batches: ``F = s^2 / mean(sem_i^2)`` follows Fisher's F with ``N - 1`` and
    ``sum(B_i - 1)`` degrees of freedom (``B_i`` the batches of replica ``i``)
    when the replicas agree within their own error bars; a small
    ``p_heterogeneity`` says the per-replica error bars are too small for the
    spread seen (a plain chi-square with the estimated ``sem_i`` in place of
    the true ones would raise false alarms several times too often).  The fit-window
    systematic is common to all replicas (the same window rule has the same
    bias), so it does not average down: the mean of the replicas' systematics
    is added to the statistical half-width linearly, as a single run does
    (None if any replica's is unknown).

    Examples
    --------
    >>> c = combine_replicas([5.0, 5.2, 5.1, 5.3], [0.1] * 4, [0.0] * 4, [10] * 4)
    >>> round(c.estimate, 12), round(c.sem, 12)  # mean, s / 2 with s = sqrt(0.05 / 3)
    (5.15, 0.064549722437)
    >>> [round(x, 4) for x in c.ci]  # t(0.975, 3) = 3.182446
    [4.9446, 5.3554]
    """
    from scipy import stats

    x = np.asarray(estimates, dtype=float)
    n = len(x)
    if n < 2:
        raise ParameterError("replicas", n, "at least 2 replica estimates to combine")
    mean = float(x.mean())
    sem = float(x.std(ddof=1) / math.sqrt(n))
    half = float(stats.t.ppf(0.975, n - 1)) * sem
    ratio = float(x.var(ddof=1) / np.mean(np.asarray(sems, dtype=float) ** 2))
    p = float(stats.f.sf(ratio, n - 1, sum(int(b) - 1 for b in batches)))
    syst = None if any(s is None for s in systematics) else float(np.mean(systematics))
    wide = half + (syst or 0.0)
    return Combined(
        mean, sem, (mean - half, mean + half), syst, (mean - wide, mean + wide), ratio, p
    )


@dataclass(frozen=True)
class Ensemble(Sequence):
    """Replicas of one scene: the per-replica results (in seed order) and their combination.

    A sequence of the replica results (``ensemble[k]`` is replica ``k``'s
    :func:`simulate` result); ``combined`` is the ensemble result (JSON-ready,
    see :func:`simulate_ensemble`).
    """

    seeds: tuple[int, ...]
    results: tuple[dict, ...]
    combined: dict

    def __len__(self) -> int:
        """The number of replicas."""
        return len(self.results)

    def __getitem__(self, k):
        """Replica ``k``'s result."""
        return self.results[k]

    def as_record(self) -> dict:
        """The JSON record of ``cascade-theory simulate --replicas N --json``: the combination."""
        return self.combined

    def _repr_html_(self) -> str:
        from ..outputs.notebook import sim_result_html

        return sim_result_html(self.combined, figure=False)


def simulate_ensemble(
    scene: Scene | str,
    replicas: int | Sequence[int],
    *,
    executor=None,
    workers: int | None = None,
) -> Ensemble:
    """Independent replicas of a scene, run in parallel and combined into one interval.

    Parameters
    ----------
    scene : Scene or str
        A scene, a TOML path or a built-in name.
    replicas : int or sequence of int
        The number of replicas (seeds from :func:`replica_seeds` of the
        scene's seed) or the seeds themselves.
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Where to run (see :func:`cascade_theory.driven.sweep.run_tasks`).
    workers : int, optional
        Without an executor: 1 runs in this process, more a local pool.

    Returns
    -------
    Ensemble
        The replica results and ``combined``: ``replicas``, ``seeds``,
        ``per_replica`` and, with a tail exponent in every replica, the
        combination of :func:`combine_replicas` (``sigma_estimate``,
        ``sigma_sem``, ``sigma_ci_stat``, ``sigma_window_systematic``,
        ``sigma_ci``, ``heterogeneity_f``, ``heterogeneity_p``) with the
        verdict on Eq. (main).

    Raises
    ------
    KeyboardInterrupt
        A replica was interrupted: the ensemble stops (pool workers terminated).

    Examples
    --------
    >>> ens = simulate_ensemble("cascade-3d-hard-spheres-quick", 2, workers=1)
    >>> len(ens), ens.combined["replicas"], ens.seeds == tuple(replica_seeds(3, 2))
    (2, 2, True)
    """
    from ..driven.sweep import run_tasks

    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    seeds = _seeds_of(scene, replicas)
    start = time.perf_counter()
    tasks = [(scene.as_dict(), s) for s in seeds]
    results = run_tasks(_simulate_seed, tasks, executor=executor, workers=workers, warm_first=False)
    if any(r.get("partial") for r in results):  # Ctrl-C reached a replica run here
        raise KeyboardInterrupt
    combined = _ensemble_result(scene, seeds, results, time.perf_counter() - start)
    return Ensemble(tuple(seeds), tuple(results), combined)


def _seeds_of(scene: Scene, replicas: int | Sequence[int]) -> list[int]:
    """The replica seeds: derived from the scene's seed, or given."""
    if isinstance(replicas, bool | str) or not isinstance(replicas, int | Sequence):
        raise ParameterError("replicas", replicas, "an integer >= 1 or a list of seeds")
    if isinstance(replicas, int):
        if not 1 <= replicas <= MAX_REPLICAS:
            raise ParameterError("replicas", replicas, f"an integer from 1 to {MAX_REPLICAS}")
        return replica_seeds(scene.seed, replicas)
    seeds = [int(s) for s in replicas]
    if not seeds or any(not 0 <= s < 2**32 for s in seeds):
        raise ParameterError("replicas", replicas, "a non-empty list of seeds 0 <= seed < 2^32")
    return seeds


def _ensemble_result(scene: Scene, seeds: list[int], results: list[dict], wall: float) -> dict:
    """The ensemble's JSON result: per-replica rows and, if every replica has one, the exponent."""
    keys = ("sigma_estimate", "sigma_sem", "sigma_ci", "sigma_window_systematic")
    rows = [{"seed": s, **{k: r.get(k) for k in keys}} for s, r in zip(seeds, results, strict=True)]
    out: dict = {
        "scene": scene.as_dict(),
        "engine": scene.engine,
        "replicas": len(seeds),
        "seeds": seeds,
        "per_replica": rows,
        "wall_seconds": wall,
        "partial": False,
        "combination": COMBINATION,
    }
    usable = all(r.get("sigma_estimate") is not None and r.get("sigma_sem") for r in results)
    if len(results) >= 2 and usable:
        c = combine_replicas(
            *([r.get(k) for r in results] for k in (*keys[:2], keys[3], "batches"))
        )
        out.update(
            sigma_estimate=c.estimate,
            sigma_sem=c.sem,
            sigma_ci_stat=list(c.ci_stat),
            sigma_window_systematic=c.systematic,
            sigma_ci=list(c.ci),
            heterogeneity_f=c.f_ratio,
            heterogeneity_p=c.p_heterogeneity,
            sigma_theory=results[0]["sigma_theory"],
        )
    elif scene.observe.get("tail_exponent"):
        why = "needs 2 or more replicas" if len(results) < 2 else "a replica has no exponent"
        out["reasons"] = {"sigma_estimate": f"no combined exponent: {why}"}
    return Result(finish(out))


MAX_REPLICAS = 10000
"""The largest number of replicas of one ensemble."""

COMBINATION = (
    "mean of the replicas with a Student-t 95% interval from their spread (N - 1 degrees of "
    "freedom), plus the mean fit-window systematic added linearly; heterogeneity: one-way "
    "ANOVA F of the replicas' spread against their own standard errors"
)
"""How an ensemble combines its replicas (see :func:`combine_replicas`)."""
