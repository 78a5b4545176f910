"""What accuracy costs: timing benchmarks (``cascade-theory bench``).

Benchmarks measure; they never assert.  Times are the best of a few warm
runs (mpmath caches constants such as Bernoulli numbers on first use at a new
precision, so a cold first call is not representative); ratios are measured
in one run, since absolute times vary between machines.

Measuring and rendering are apart: ``bench_*`` and :func:`run_bench` return
typed rows (dataclasses) in a :class:`BenchReport`; :func:`render_markdown` turns
a report into the text of docs/accuracy-cost.md (a pure function),
:func:`draw_figures` draws its figures, and :func:`write_report` does both.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import mpmath

from ..core.params import ParameterError, Params, check_digits
from ..core.precision import to_mpf
from ..driven.exponent import Equation, sigma, sigma_enclosure

__all__ = [
    "MODEL_DIGITS",
    "PHI_D_POINT",
    "TOPICS",
    "BenchReport",
    "CostCheck",
    "GasRate",
    "Machine",
    "MixtureTiming",
    "PhiTiming",
    "PhiVsX",
    "SigmaTiming",
    "SimError",
    "SweepTiming",
    "bench_cold_pairs",
    "bench_cost",
    "bench_dask",
    "bench_mixture",
    "bench_phi",
    "bench_sigma",
    "bench_sim",
    "bench_sweep",
    "best_time",
    "draw_figures",
    "render_markdown",
    "run_bench",
    "sweep_cells",
    "worst_cost_check",
    "write_report",
]

TOPICS = ("sigma", "phi", "sweep", "sim", "models", "cost")
"""The benchmark topics, in the order they run."""


@dataclass(frozen=True)
class SigmaTiming:
    """sigma, one evaluation of Eq. (main) and the enclosure at ``digits`` (seconds, ratios)."""

    digits: int
    seconds: float
    eval_seconds: float
    enclosure_seconds: float
    sigma_over_eval: float
    enclosure_over_sigma: float
    findroot_seconds: float | None = None
    findroot_over_sigma: float | None = None
    hyp2f1_seconds: float | None = None
    sigma_over_hyp2f1: float | None = None
    quantity: str = "sigma"


@dataclass(frozen=True)
class MixtureTiming:
    """sigma of a two-species mixture against the paper's model, both at ``digits`` (seconds)."""

    model: str
    digits: int
    seconds: float
    paper_seconds: float
    ratio: float
    quantity: str = "two_species_sigma"


@dataclass(frozen=True)
class PhiTiming:
    """``phi``, ``one_minus_phi`` (at ``x``) or ``a_n`` (index ``n``) at ``digits``."""

    quantity: str
    lam: str
    digits: int
    seconds: float
    x: str | None = None
    n: int | None = None
    working_dps: int | None = None
    depth: float | None = None


@dataclass(frozen=True)
class PhiVsX:
    """``1 - phi(x)`` at 15 digits: chosen precision against the measured cancellation."""

    x: str
    lam: str
    digits: int
    seconds: float
    working_dps: int
    depth: float
    need: float
    chosen_over_need: float
    within_target: bool
    quantity: str = "one_minus_phi_vs_x"


@dataclass(frozen=True)
class SweepTiming:
    """One sweep of the 48-point grid: how it ran, its time and speed-up."""

    mode: str
    workers: int
    points: int
    digits: int
    seconds: float | None
    speedup: float | None
    quantity: str = "sweep"
    skipped: str | None = None


@dataclass(frozen=True)
class GasRate:
    """Gas DSMC collisions per second, ours against plain acceptance-rejection."""

    system: str
    particles: int
    collisions_per_second: float
    plain_collisions_per_second: float
    ratio_to_plain: float
    acceptance: float
    plain_acceptance: float
    seconds: float = 0.0
    digits: int = 0
    quantity: str = "gas_collisions"


@dataclass(frozen=True)
class SimError:
    """The 95% half-width of a simulated sigma and its error, against wall time."""

    engine: str
    work: float
    seconds: float
    half_width: float
    error: float
    digits: int = 0
    quantity: str = "sigma_error"


@dataclass(frozen=True)
class CostCheck:
    """The cost model's prediction against the measured time of one run (issue 16, item 1)."""

    kind: str
    where: str
    predicted: float
    seconds: float
    ratio: float
    within_factor_2: bool
    digits: int = 0
    quantity: str = "cost_check"


@dataclass(frozen=True)
class Machine:
    """Where a benchmark ran."""

    python: str
    machine: str
    cpus: int | None

    @classmethod
    def here(cls) -> Machine:
        """The machine this runs on.

        Examples
        --------
        >>> Machine.here().cpus is None or Machine.here().cpus >= 1
        True
        """
        import os
        import platform

        return cls(platform.python_version(), platform.machine(), os.cpu_count())


Row = (
    SigmaTiming | PhiTiming | PhiVsX | SweepTiming | GasRate | SimError | MixtureTiming | CostCheck
)


@dataclass(frozen=True)
class BenchReport:
    """The rows of a benchmark run and the machine they ran on."""

    rows: tuple[Row, ...]
    machine: Machine

    def of(self, *kinds: type) -> list:
        """The rows of the given types, in order."""
        return [r for r in self.rows if isinstance(r, kinds)]

    def as_dict(self) -> dict:
        """``{"rows": [...], "machine": {...}}`` (fields that were not measured are left out).

        Examples
        --------
        >>> rep = BenchReport((SweepTiming("warm", 1, 48, 60, 0.1, 1.0),), Machine("3", "x", 2))
        >>> rep.as_dict()["rows"][0]["quantity"]
        'sweep'
        """
        rows = [
            {k: v for k, v in dataclasses.asdict(r).items() if v is not None} for r in self.rows
        ]
        return {"rows": rows, "machine": dataclasses.asdict(self.machine)}


def best_time(fn: Callable[[], object], *, repeat: int = 3, min_time: float = 0.05) -> float:
    """Best wall time of ``fn`` over ``repeat`` rounds, each at least ``min_time`` long.

    Examples
    --------
    >>> best_time(lambda: sum(range(100)), repeat=2, min_time=0.001) > 0
    True
    """
    from .prediction import best_time as timed

    fn()  # warm-up
    return timed(fn, repeat, min_time)


def _interleaved(runs: dict[str, Callable[[], object]], rounds: int) -> dict[str, float]:
    """Each run's best time over ``rounds`` rounds that take every run in turn.

    The ratios of a row (sigma against findroot, the enclosure, one hyp2f1) then
    come from the same stretches of machine time: on a shared machine whose
    speed drifts by tens of percent within a minute, timing one quantity after
    the other gave findroot / sigma anywhere from 7 to 12 on the same tree.
    Each run is warmed up once; a round times each at least 0.05 s (a slow run
    once).

    Examples
    --------
    >>> t = _interleaved({"a": lambda: sum(range(10)), "b": lambda: None}, rounds=2)
    >>> sorted(t), all(v > 0 for v in t.values())
    (['a', 'b'], True)
    """
    from .prediction import best_time as timed

    for fn in runs.values():
        fn()  # warm-up
    best = dict.fromkeys(runs, math.inf)
    for _ in range(rounds):
        for name, fn in runs.items():
            best[name] = min(best[name], timed(fn, 1, 0.05))
    return best


def _plain_findroot(P: Params, digits: int) -> Callable[[], object]:
    """Plain ``mpmath.findroot`` on Eq. (main) as printed, started mid-bounds."""

    def run() -> object:
        with mpmath.workdps(digits):
            d, lam, p = to_mpf(P.d), to_mpf(P.lam), to_mpf(P.p)

            def f(sig):
                lhs = (
                    1 - mpmath.hyp2f1((d + lam - sig) / 2, (lam + 1) / 2, (d + lam) / 2, 1 - p**2)
                ) / (1 - p) ** (sig - d - lam)
                rhs = mpmath.gammaprod([(sig - d + 1) / 2, (d + lam) / 2], [sig / 2, (lam + 1) / 2])
                return lhs - rhs  # Eq. (main)

            return mpmath.findroot(f, d + lam + mpmath.mpf(3) / 2)

    return run


def _mpmath_hyp2f1(P: Params, s: mpmath.mpf, dps: int) -> Callable[[], object]:
    """One mpmath ``hyp2f1`` of Eq. (main) at the root (issue 16's unit of cost).

    ``2F1((d + lam - sigma)/2, (lam + 1)/2; (d + lam)/2; 1 - p^2)`` at ``dps`` digits.
    """

    def run() -> object:
        with mpmath.workdps(dps):
            b, c = to_mpf(P.lam + 1) / 2, to_mpf(P.d + P.lam) / 2
            return mpmath.hyp2f1(-s / 2, b, c, to_mpf(1 - P.p * P.p))  # Eq. (main)

    return run


def bench_sigma(
    digits_list: tuple[int, ...] = (15, 50, 200, 1000),
    *,
    d: object = 3,
    lam: object = 1,
    r: object = 0,
    findroot_at: tuple[int, ...] = (1000,),
    progress: Callable[[str], None] | None = None,
) -> list[SigmaTiming]:
    """Time sigma, its enclosure and one root-function evaluation against digits.

    Returns one row per precision with the seconds of each and the ratios
    ``sigma / eval`` (in evaluations of the root function at the target
    precision), ``enclosure / sigma`` and, where measured, ``findroot / sigma``.

    Examples
    --------
    >>> [row.digits for row in bench_sigma((15,), findroot_at=())]
    [15]
    """
    P = Params(d, lam, r)
    eq = Equation(P)
    rows = []
    for digits in digits_list:
        check_digits(digits)
        if progress is not None:
            progress(f"sigma at {digits} digits")
        root = sigma(P, None, None, digits=digits)
        with mpmath.workdps(digits + 20):
            s = root - to_mpf(P.d + P.lam)
        runs = {
            "sigma": partial(sigma, P, None, None, digits=digits),
            "eval": partial(eq.mp, s, digits + 10),
            "enc": partial(sigma_enclosure, P, None, None, digits=digits),
            "hyp": _mpmath_hyp2f1(P, s, digits + 10),
        }
        if digits in findroot_at:
            runs["findroot"] = _plain_findroot(P, digits)
        t = _interleaved(runs, rounds=3 if digits < 2000 else 1)
        t_sigma, t_eval, t_enc, t_hyp = t["sigma"], t["eval"], t["enc"], t["hyp"]
        t_fr = t.get("findroot")
        rows.append(
            SigmaTiming(
                digits,
                t_sigma,
                t_eval,
                t_enc,
                t_sigma / t_eval,
                t_enc / t_sigma,
                t_fr,
                None if t_fr is None else t_fr / t_sigma,
                t_hyp,
                t_sigma / t_hyp,
            )
        )
    return rows


def bench_mixture(digits: int = 50, *, repeat: int = 3) -> list[MixtureTiming]:
    """Two-species sigma at ``digits`` against the paper's model at ``digits`` (issue 14).

    Five restitution coefficients ``r = 0.07, 0.17, ..., 0.47`` in ``d = 3``,
    ``lam = 1``; the mixture has masses 1 and 9 in equal numbers.  The issue's
    budget is a ratio of at most 10.

    Examples
    --------
    >>> row = bench_mixture(15, repeat=1)[0]
    >>> row.quantity, row.digits
    ('two_species_sigma', 15)
    """
    from ..collision.species import SpeciesMixture

    check_digits(digits)
    rs = [f"0.{i}7" for i in range(5)]
    mixtures = [SpeciesMixture(3, 1, r, [1, 9], ["0.5", "0.5"]) for r in rs]
    points = [Params(3, 1, r) for r in rs]
    t_paper = best_time(
        lambda: [sigma(P, None, None, digits=digits) for P in points], repeat=repeat
    )
    t_mix = best_time(lambda: [sigma(m, digits=digits) for m in mixtures], repeat=repeat)
    label = "masses 1, 9; fractions 0.5, 0.5; d = 3, lam = 1; five r"
    return [MixtureTiming(label, digits, t_mix / 5, t_paper / 5, t_mix / t_paper)]


def bench_phi(
    digits_list=(15, 50, 200, 1000, 2000),
    ks=(10, 25, 50, 100, 150, 200),
    *,
    quick: bool = False,
) -> list[PhiTiming | PhiVsX]:
    """Time phi, 1 - phi and a_n against digits, and 1 - phi against x.

    Rows against digits: ``phi(1)``, ``1 - phi(2^-10)`` and ``a_n`` (n = 1, 100,
    500 at lam = 1 and lam = 0.01).  Rows against x: ``1 - phi(2^-k)`` at 15
    digits with the working precision chosen (``working_dps``), the measured
    cancellation depth and the need ``depth + digits``; the target is
    ``working_dps <= 1.1 need + 30``.

    Examples
    --------
    >>> rows = bench_phi((15,), (10,), quick=True)
    >>> sorted({r.quantity for r in rows})
    ['a_n', 'one_minus_phi', 'one_minus_phi_vs_x', 'phi']
    """
    repeat, min_time = (1, 0.0) if quick else (3, 0.05)
    rows: list[PhiTiming | PhiVsX] = []
    for digits in digits_list:
        rows += _phi_at(check_digits(digits), repeat, min_time)
    for k in ks:
        slow = quick or k > 100
        rows.append(_phi_vs_x(k, 1 if slow else repeat, 0.0 if slow else min_time))
    return rows


def _phi_at(digits: int, repeat: int, min_time: float) -> list[PhiTiming]:
    """phi(1), 1 - phi(2^-10) and a_n (n = 1, 100, 500; lam = 1, 0.01) at ``digits``."""
    from ..cooling.cutoff import a_n, cutoff_series

    time_it = partial(best_time, repeat=repeat, min_time=min_time)
    rows = []
    for quantity, x in (("phi", 1), ("one_minus_phi", "2^-10")):
        run = partial(cutoff_series, x, 1, kind=quantity, digits=digits)
        res = run()
        seconds = time_it(run)
        rows.append(
            PhiTiming(
                quantity,
                "1",
                digits,
                seconds,
                x=str(x),
                working_dps=res.working_dps,
                depth=res.depth,
            )
        )
    for lam in ("1", "0.01"):
        for n in (1, 100, 500):
            seconds = time_it(partial(a_n, n, lam, digits=digits))
            rows.append(PhiTiming("a_n", lam, digits, seconds, n=n))
    return rows


def _phi_vs_x(k: int, repeat: int, min_time: float) -> PhiVsX:
    """1 - phi(2^-k) at 15 digits: time, chosen precision and the need depth + digits."""
    from ..cooling.cutoff import cutoff_series

    x = f"2^-{k}"
    run = partial(cutoff_series, x, 1, kind="one_minus_phi", digits=15)
    res = run()
    seconds = best_time(run, repeat=repeat, min_time=min_time)
    need = res.depth + 15
    return PhiVsX(
        x,
        "1",
        15,
        seconds,
        res.working_dps,
        res.depth,
        need,
        res.working_dps / need,
        res.working_dps <= 1.1 * need + 30,
    )


def bench_sweep(digits: int = 60, *, quick: bool = False) -> list[SweepTiming]:
    """Sweep time against workers: a 48-point grid of sigma at ``digits`` digits.

    The grid is d in {2, 3, 4, 5}, lam in {0, 1/2, 1}, r in {0, 0.3, 0.6, 0.9}.
    Rows: warm (best of several runs after a warm-up, so mpmath's caches are
    filled) with 1 worker (in process), 2 workers on a fresh pool per sweep (what
    ``--workers 2`` costs) and 2 workers on a persistent pool; and cold, one
    ``cascade-theory table`` process per worker count, as a user runs it.

    Examples
    --------
    >>> rows = bench_sweep(8, quick=True)
    >>> [r.quantity for r in rows][:2]
    ['sweep', 'sweep']
    """
    from concurrent.futures import ProcessPoolExecutor

    from ..driven.sweep import grid_points, ignore_sigint, sweep_sigma

    check_digits(digits)
    points = grid_points([2, 3, 4, 5], [0, "0.5", 1], [0, "0.3", "0.6", "0.9"])
    repeat = 1 if quick else 5
    sweep_sigma(points, digits=digits, workers=1)  # warm-up

    def timed(**where) -> float:
        return best_time(
            lambda: sweep_sigma(points, digits=digits, **where), repeat=repeat, min_time=0
        )

    one, two = timed(workers=1), timed(workers=2)
    with ProcessPoolExecutor(2, initializer=ignore_sigint) as pool:
        sweep_sigma(points, digits=digits, executor=pool)
        kept = timed(executor=pool)
    rows = [
        SweepTiming(label, workers, 48, digits, seconds, one / seconds)
        for label, workers, seconds in (
            ("warm", 1, one),
            ("warm, fresh pool", 2, two),
            ("warm, persistent pool", 2, kept),
        )
    ]
    if not quick:
        cold = {workers: _cold_table_seconds(digits, workers) for workers in (1, 2)}
        rows += [
            SweepTiming("cold CLI process", w, 48, digits, cold[w], cold[1] / cold[w])
            for w in (1, 2)
        ]
        rows += bench_cold_pairs(1000)
        rows += bench_dask(1000)
    return rows


def bench_dask(digits: int = 1000, *, processes: bool = True) -> list[SweepTiming]:
    """The 48-point grid on a fresh 2-worker Dask ``LocalCluster``: first and second sweep.

    Rows: the sweep in this process (1 worker, after a warm-up sweep), the
    cluster's start, its first sweep (the workers import ``cascade_theory`` and
    warm their caches) and a second sweep on the same client, computed again
    (``pure=False``: Dask would otherwise return the first sweep's results for
    the same tasks); the speed-ups are against the in-process sweep.  Without
    ``dask.distributed`` one row says it was skipped and why.

    Examples
    --------
    >>> import sys
    >>> rows = bench_dask(8, processes=False)
    >>> rows[0].skipped if "distributed" not in sys.modules else [r.workers for r in rows]
    [1, 2, 2, 2]
    """
    from ..driven.sweep import grid_points, sweep_sigma

    try:
        from distributed import Client, LocalCluster
    except ImportError:
        why = "dask.distributed is not installed (pip install cascade_theory[distributed])"
        return [SweepTiming("dask LocalCluster", 2, 48, digits, None, None, skipped=why)]
    check_digits(digits)
    points = grid_points([2, 3, 4, 5], [0, "0.5", 1], [0, "0.3", "0.6", "0.9"])
    sweep_sigma(points, digits=digits, workers=1)  # warm-up

    def timed(**where) -> float:
        start = time.perf_counter()
        sweep_sigma(points, digits=digits, **where)
        return time.perf_counter() - start

    one = timed(workers=1)
    start = time.perf_counter()
    options = {"n_workers": 2, "threads_per_worker": 1, "dashboard_address": None}
    with LocalCluster(processes=processes, **options) as cluster, Client(cluster) as client:
        up = time.perf_counter() - start
        pool = client.get_executor(pure=False)  # else Dask hands back the first sweep's results
        first, second = timed(executor=pool), timed(executor=pool)
    at = f"at {digits} digits"
    dask = f"dask LocalCluster ({'processes' if processes else 'threads'})"
    return [
        SweepTiming(f"in process, warm, {at}", 1, 48, digits, one, 1.0),
        SweepTiming(f"{dask}: start", 2, 48, digits, up, None),
        SweepTiming(f"{dask}: first sweep {at}", 2, 48, digits, first, one / first),
        SweepTiming(f"{dask}: second sweep {at}", 2, 48, digits, second, one / second),
    ]


def bench_cold_pairs(digits: int = 1000, pairs: int = 5) -> list[SweepTiming]:
    """Cold ``cascade-theory table`` processes, 1 and 2 workers in turn: the median speed-up.

    The runs alternate (1, 2, 1, 2, ...) and the ratio is taken pair by pair,
    so a drift in the machine's load between runs does not bias it; the row
    gives the median time of each and the median of the pair ratios.
    """
    import statistics

    one, two = [], []
    for _ in range(pairs):
        one.append(_cold_table_seconds(digits, 1))
        two.append(_cold_table_seconds(digits, 2))
    ratio = statistics.median(a / b for a, b in zip(one, two, strict=True))
    mode = f"cold CLI at {digits} digits, {pairs} paired runs"
    return [
        SweepTiming(mode, 1, 48, digits, statistics.median(one), 1.0),
        SweepTiming(mode, 2, 48, digits, statistics.median(two), ratio),
    ]


def _cold_table_seconds(digits: int, workers: int) -> float:
    """Wall time of one ``cascade-theory table`` process over the 48-point grid."""
    import subprocess
    import sys

    grid = ["--d", "2:5:1", "--lam", "0,0.5,1", "--r", "0:0.9:0.3", "--digits", str(digits)]
    command = [sys.executable, "-m", "cascade_theory", "table", *grid, "--format", "csv"]
    start = time.perf_counter()
    subprocess.run([*command, "--workers", str(workers)], check=True, capture_output=True)
    return time.perf_counter() - start


def bench_sim(*, quick: bool = False) -> list[GasRate | SimError]:
    """Gas collisions per second (ours and plain acceptance-rejection) and sigma error vs time.

    Rows ``gas_collisions``: 2D Maxwell molecules and 2D hard spheres with a developed
    tail (after 300 mean free times of lottery injection at gamma = 1e-3), N = 1e5
    (2e4 with ``quick``), one core; ``plain_collisions_per_second`` is plain
    acceptance-rejection with the global bound on the same state.  Rows
    ``sigma_error``: the 95% half-width of sigma against wall time for the
    cascade model (lines) and the gas (duration); ideal is ``t^-1/2``.

    Examples
    --------
    >>> rows = bench_sim(quick=True)
    >>> {r.quantity for r in rows} >= {"gas_collisions", "sigma_error"}
    True
    """
    rows: list[GasRate | SimError] = [
        _gas_rate(lam, name, quick)
        for lam, name in ((0.0, "2D Maxwell molecules"), (1.0, "2D hard spheres, developed tail"))
    ]
    lines = (2000, 8000) if quick else (5000, 20000, 80000, 320000)
    for work in lines:
        rows += _sim_error("cascade", "cascade-2d-hard-spheres", "lines", work, batches=20)
    durations = (100.0, 200.0) if quick else (200.0, 400.0, 800.0, 1600.0)
    for work in durations:
        rows += _sim_error(  # the bench's own fixed gas (the quick scene's parameters may move)
            "gas",
            "driven-2d-maxwell-quick",
            "duration",
            work,
            particles=20000,
            warmup=0.5,
            batches=20,
            injection_rate=1e-3,
        )
    return rows


def _gas_rate(lam: float, name: str, quick: bool) -> GasRate:
    """Collisions per second of the gas DSMC on a developed tail, and of plain rejection."""
    import math

    from ..sim.gas import GasState, plain_rejection_rate, run_gas_until

    n = 20000 if quick else 100000
    inj = {"kind": "lottery", "rate": 1e-3}
    state = GasState(n, 2, lam, 0.0, seed=1)
    run_gas_until(state, (30 if quick else 300) * state.tau0, inj, 1e300)
    c0, t0 = state.collisions, time.perf_counter()
    run_gas_until(state, state.t + (5 if quick else 20) * state.tau0, inj, 1e300)
    ours = (state.collisions - c0) / (time.perf_counter() - t0)
    trials = 200000 if quick else 2000000
    t1 = time.perf_counter()
    accepted, _ = plain_rejection_rate(state, trials)
    plain = accepted / (time.perf_counter() - t1)
    return GasRate(
        name,
        n,
        ours,
        plain,
        ours / plain if plain > 0 else math.inf,
        state.collisions / state.candidates,
        accepted / trials,
    )


def _sim_error(
    engine: str, scene: str, key: str, work: float, injection_rate: float | None = None, **extra
) -> list[SimError]:
    """The scene with ``[scene] key = work``: its 95% half-width and error (none if no fit)."""
    from ..sim.run import simulate
    from ..sim.scene import load_scene, scene_from_dict

    base = load_scene(scene).as_dict()
    table = {**base, "scene": {**base["scene"], key: work, **extra}}
    if injection_rate is not None:
        effects = dict(table.get("effects", {}))
        effects["injection"] = {**effects.get("injection", {}), "rate": injection_rate}
        table["effects"] = effects
    res = simulate(scene_from_dict(table))
    if "sigma_ci_stat" not in res:
        return []
    half = (res["sigma_ci_stat"][1] - res["sigma_ci_stat"][0]) / 2
    error = abs(res["sigma_estimate"] - res["sigma_theory"])
    return [SimError(engine, work, res["wall_seconds"], half, error)]


def _cost_cases(quick: bool) -> list[tuple[str, str, dict, Callable[[], object]]]:
    """``(kind, where, prediction parameters, run)`` over the grids of the other topics."""
    from ..cooling.asymptotics import a_n_asymptotic, one_minus_phi_asymptotic
    from ..cooling.cutoff import a_n, cutoff_series

    P = Params(3, 1, 0)
    digits = (15, 50, 200) if quick else (15, 50, 200, 1000)
    cases = []
    for d in digits:
        cases.append(("sigma", "3, 1, 0", {"digits": d}, partial(sigma, P, None, None, digits=d)))
        run = partial(sigma_enclosure, P, None, None, digits=d)
        cases.append(("enclosure", "3, 1, 0", {"digits": d}, run))
        for kind, x in (("phi", "1"), ("one_minus_phi", "2^-10")):
            run = partial(cutoff_series, x, 1, kind=kind, digits=d)
            cases.append((kind, f"x = {x}", {"x": x, "lam": 1, "digits": d}, run))
        for lam in ("1", "0.01"):
            for n in (1, 100, 500):
                run = partial(a_n, n, lam, digits=d)
                cases.append(
                    ("a_n", f"n = {n}, lam = {lam}", {"n": n, "lam": lam, "digits": d}, run)
                )
    for k in (10, 25, 50, 100) if quick else (10, 25, 50, 100, 150, 200):
        x = f"2^-{k}"
        run = partial(cutoff_series, x, 1, kind="one_minus_phi", digits=15)
        cases.append(("one_minus_phi", f"x = {x}", {"x": x, "lam": 1, "digits": 15}, run))
    for x, lam in (("2^-100", "1"), ("2^-1000", "1"), ("2^-30", "0.01")):
        where = {"x": x, "lam": lam, "digits": 10}
        run = partial(one_minus_phi_asymptotic, x, lam, digits=10)
        cases.append(("one_minus_phi_asymptotic", f"x = {x}, lam = {lam}", where, run))
    where = {"n": 3000, "lam": "1", "digits": 1000}
    run = partial(a_n_asymptotic, 3000, 1, digits=1000)
    cases.append(("a_n_asymptotic", "n = 3000", where, run))
    return cases


MODEL_DIGITS = 30
"""Digits of bench cost's row per model family (and its enclosure, if certifiable)."""
PHI_D_POINT = (3, "1/2", "1/2")
"""``(d, lam, r)`` of bench cost's ``cutoff_d`` row (one cold solve)."""


def _model_cases(quick: bool) -> list[tuple[str, str, dict, Callable[[], object]]]:
    """One row per collision-model family (its calibration model), and ``phi`` in d > 1.

    Quick: only the families predicted under 0.1 s on the calibration machine.
    """
    from .prediction import (
        CALIBRATION_MODELS,
        calibration_model,
        model_runs,
        phi_d_run,
        predict_seconds,
    )

    cases = []
    for path in CALIBRATION_MODELS:
        count = 2 if path in ("mixture", "species") else 1
        model = calibration_model(path, count)
        params = {"digits": MODEL_DIGITS, "model": model}
        if quick and predict_seconds("sigma", factor=1.0, **params) > 0.1:
            continue
        where = f"{path}, size {model.cost_hint().size}"
        for kind, run in model_runs(path, count, MODEL_DIGITS).items():
            cases.append((kind, where, params, run))
    if not quick:
        d, lam, r = PHI_D_POINT
        where = f"cutoff_d: d = {d}, lam = {lam}, r = {r}"
        cases.append(("phi_d", where, {"d": d}, phi_d_run(d, lam, r)))
    return cases


def worst_cost_check(rows: Sequence[CostCheck]) -> CostCheck:
    """The row whose ratio predicted/measured is farthest from 1 (either way).

    Examples
    --------
    >>> rows = [CostCheck("sigma", "", 1.0, 2.0, 0.5, True)]
    >>> rows.append(CostCheck("phi", "", 3.0, 1.0, 3.0, False))
    >>> worst_cost_check(rows).kind
    'phi'
    """
    return max(rows, key=lambda r: abs(math.log(r.ratio)))


def _table_cases() -> list[tuple[str, str, dict, Callable[[], object]]]:
    from ..driven.sweep import grid_points, sweep_sigma

    points = grid_points([2, 3, 4, 5], [0, "0.5", 1], [0, "0.3", "0.6", "0.9"])
    return [
        (
            "table",
            f"48 points, {w} worker{'s' if w > 1 else ''}",
            {"points": 48, "digits": 60, "workers": w},
            partial(sweep_sigma, points, digits=60, workers=w),
        )
        for w in (1, 2)
    ]


def bench_cost(*, quick: bool = False, kinds: Iterable[str] | None = None) -> list[CostCheck]:
    """The cost model's prediction against the measured time, across the other topics' grids.

    Kinds: sigma and the enclosure (bench_sigma's digits), phi(1), 1 - phi(2^-10) and
    a_n (bench_phi's), 1 - phi(2^-k) (bench_phi's k), the asymptotic methods, the
    48-point table (bench_sweep's, in process), the quick cascade scene, and one
    point per collision-model family (sigma and, if certifiable, the enclosure at
    :data:`MODEL_DIGITS`; ``cost.calibration_model``) and one cold solve of
    ``cutoff_d`` (``phi_d``, :data:`PHI_D_POINT`).  ``kinds`` keeps only the rows of
    those kinds (``"sigma"``, ``"enclosure"``, ``"phi"``, ``"table"``, ``"simulate"``, ...;
    all by default).

    Examples
    --------
    >>> rows = bench_cost(quick=True, kinds=["sigma"])
    >>> [r.digits for r in rows if r.where == "3, 1, 0"]
    [15, 50, 200]
    >>> {r.kind for r in rows}
    {'sigma'}
    """
    from ..sim.run import simulate
    from ..sim.scene import load_scene
    from .prediction import load_laws, measure, predict_seconds, reference_time

    calibrated = load_laws().reference_seconds
    rows = []
    scene = load_scene("cascade-3d-hard-spheres-quick")
    sim_case = ("simulate", scene.name, {"scene": scene}, partial(simulate, scene))
    cases = [*_cost_cases(quick), *_table_cases(), sim_case, *_model_cases(quick)]
    if kinds is not None:
        wanted, known = set(kinds), {case[0] for case in cases}
        if not wanted <= known:
            raise ParameterError(
                "kinds",
                ", ".join(sorted(wanted - known)),
                "kinds among " + ", ".join(sorted(known)),
            )
        cases = [case for case in cases if case[0] in wanted]
    for kind, where, params, run in cases:
        # the machine factor just before the run, as a command measures it before its work
        predicted = predict_seconds(kind, factor=reference_time() / calibrated, **params)
        seconds = measure(run, 5)  # as calibrate measures: warm, 5 rounds unless slow
        ratio = predicted / seconds
        rows.append(
            CostCheck(kind, where, predicted, seconds, ratio, 0.5 <= ratio <= 2.0,
                      params.get("digits", 0))
        )  # fmt: skip
    return rows


def run_bench(
    topics: Sequence[str] = TOPICS,
    *,
    digits: Sequence[int] | None = None,
    quick: bool = False,
    include_max: bool = False,
) -> BenchReport:
    """Run the benchmark topics (see :data:`TOPICS`); ``digits`` overrides each topic's list.

    Examples
    --------
    >>> rep = run_bench(["sigma"], digits=[15])
    >>> [type(r).__name__ for r in rep.rows]
    ['SigmaTiming']
    """
    unknown = [t for t in topics if t not in TOPICS]
    if unknown:
        raise ParameterError("topic", unknown[0], "one of: " + ", ".join(TOPICS))
    explicit = tuple(digits) if digits else None

    def digits_for(full: tuple[int, ...]) -> tuple[int, ...]:
        return explicit or ((15, 50, 200) if quick else full)

    rows: list[Row] = []
    if "sigma" in topics:
        sig = digits_for((15, 50, 200, 1000) + ((5000,) if include_max else ()))
        rows += bench_sigma(sig, findroot_at=tuple(x for x in sig if x == 1000))
    if "phi" in topics:
        ks = (10, 25, 50, 100) if quick else (10, 25, 50, 100, 150, 200)
        rows += bench_phi(digits_for((15, 50, 200, 1000, 2000)), ks, quick=quick)
    if "sweep" in topics:
        rows += bench_sweep(60, quick=quick)
    if "sim" in topics:
        rows += bench_sim(quick=quick)
    if "models" in topics:
        rows += bench_mixture(50)
    if "cost" in topics:
        rows += bench_cost(quick=quick)
    return BenchReport(tuple(rows), Machine.here())


# ------------------------------------------------------------------ report ----
def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> list[str]:
    """A Markdown table's lines."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def _g(x: float) -> str:
    return f"{x:.3g}"


def _md_models(rep: BenchReport) -> list[str]:
    rows = rep.of(MixtureTiming)
    if not rows:
        return []
    header = ["model", "digits", "two-species sigma (s)", "paper's sigma (s)", "ratio"]
    body = [(r.model, r.digits, _g(r.seconds), _g(r.paper_seconds), f"{r.ratio:.2f}") for r in rows]
    return [
        "## Two-species sigma at 50 digits against the paper's model",
        "",
        "Issue 14's budget: at most 10 times the paper's model at the same digits.",
        "",
        *_table(header, body),
        "",
    ]


def _md_sigma(rep: BenchReport) -> list[str]:
    sig = rep.of(SigmaTiming)
    if not sig:
        return []
    header = [
        "digits",
        "sigma (s)",
        "one evaluation (s)",
        "sigma / evaluation",
        "enclosure (s)",
        "enclosure / sigma",
        "findroot / sigma",
        "sigma / mpmath hyp2f1",
    ]
    body = [
        (
            r.digits,
            _g(r.seconds),
            _g(r.eval_seconds),
            f"{r.sigma_over_eval:.2f}",
            _g(r.enclosure_seconds),
            f"{r.enclosure_over_sigma:.2f}",
            "" if r.findroot_over_sigma is None else f"{r.findroot_over_sigma:.1f}",
            "" if r.sigma_over_hyp2f1 is None else f"{r.sigma_over_hyp2f1:.2f}",
        )
        for r in sig
    ]
    return [
        "## sigma(3, 1, 0) against digits",
        "",
        "The ideal is a small multiple of one evaluation of Eq. (main) at the target "
        "precision (a Newton-like iteration whose early steps run at low precision costs "
        "about two to four full evaluations). Issue 16's unit is the last column: sigma "
        "in evaluations of mpmath's hyp2f1 of Eq. (main) at the root (budget 2.5 at 1000 "
        "digits), with findroot at least 10 times sigma and the enclosure at most 2 times.",
        "",
        *_table(header, body),
        "",
        "![sigma](figures/accuracy-cost/sigma.png)",
        "",
    ]


def _md_phi_vs_x(rep: BenchReport) -> list[str]:
    vx = rep.of(PhiVsX)
    if not vx:
        return []
    body = [
        (r.x, f"{r.depth:.0f}", r.working_dps, f"{r.chosen_over_need:.3f}", _g(r.seconds))
        for r in vx
    ]
    return [
        "## 1 - phi(2^-k) against x: precision follows the cancellation",
        "",
        "The depth grows like (ln 1/x)^2; the ideal cost is that of summing the series "
        "once at depth + digits (about a hundred terms at that precision).",
        "",
        *_table(["x", "depth", "working dps", "chosen / need", "seconds"], body),
        "",
        "![phi against x](figures/accuracy-cost/phi-vs-x.png)",
        "",
    ]


def _md_phi(rep: BenchReport) -> list[str]:
    rows = [r for r in rep.of(PhiTiming) if r.quantity != "a_n"]
    rows += [r for r in rep.of(PhiTiming) if r.quantity == "a_n"]
    if not rows:
        return []
    body = [
        (r.quantity, r.x if r.x is not None else r.n, r.lam, r.digits, _g(r.seconds)) for r in rows
    ]
    return [
        "## phi, 1 - phi and a_n against digits",
        "",
        "Ideal: the cost of one exponential per term at that precision (mpmath with gmpy2 "
        "grows a little faster than linearly in the digits). a_n for lam = 0.01 is no "
        "dearer than for lam = 1: the modular form of (q; q)_oo converges in one term.",
        "",
        *_table(["quantity", "x or n", "lam", "digits", "seconds"], body),
        "",
        "![phi and a_n](figures/accuracy-cost/phi-an.png)",
        "",
    ]


def sweep_cells(r: SweepTiming) -> tuple[str, int, str, str]:
    """A sweep row's cells (mode, workers, seconds, speed-up) for the report and the terminal.

    Unmeasured values are empty cells; a skipped row says why in its mode.

    Examples
    --------
    >>> sweep_cells(SweepTiming("dask", 2, 48, 1000, None, None, skipped="not installed"))
    ('dask: skipped, not installed', 2, '', '')
    """
    return (
        r.mode if r.skipped is None else f"{r.mode}: skipped, {r.skipped}",
        r.workers,
        "" if r.seconds is None else _g(r.seconds),
        "" if r.speedup is None else f"{r.speedup:.2f}",
    )


def _md_sweep(rep: BenchReport) -> list[str]:
    sw = rep.of(SweepTiming)
    if not sw:
        return []
    body = [sweep_cells(r) for r in sw]
    return [
        "## Sweeps against workers (48 points at 60 digits unless the mode says)",
        "",
        "Ideal: time / workers. The grid is light (about 2 ms a point warm), so pool "
        "start-up shows.",
        "",
        *_table(["mode", "workers", "seconds", "speedup"], body),
        "",
    ]


def _md_sim(rep: BenchReport) -> list[str]:
    gc, se = rep.of(GasRate), rep.of(SimError)
    if not (gc or se):
        return []
    header = [
        "system",
        "collisions/s",
        "acceptance",
        "plain acceptance-rejection/s",
        "plain acceptance",
        "ratio",
    ]
    body = [
        (
            r.system,
            _g(r.collisions_per_second),
            f"{r.acceptance:.2f}",
            _g(r.plain_collisions_per_second),
            _g(r.plain_acceptance),
            f"{r.ratio_to_plain:.1f}",
        )
        for r in gc
    ]
    lines = ["## Simulations", "", *_table(header, body)]
    if se:
        err = [(r.engine, f"{r.work:g}", _g(r.seconds), _g(r.half_width), _g(r.error)) for r in se]
        lines += [
            "",
            "The sigma uncertainty against CPU time (dotted: t^-1/2, the ideal):",
            "",
            *_table(["model", "work", "seconds", "95% half-width", "abs. error"], err),
            "",
            "![sim error](figures/accuracy-cost/sim-error.png)",
            "",
        ]
    return lines


def _md_cost(rep: BenchReport) -> list[str]:

    rows = rep.of(CostCheck)
    if not rows:
        return []
    inside = sum(r.within_factor_2 for r in rows)
    worst = worst_cost_check(rows)
    lines = [
        "## The cost model: predicted against measured",
        "",
        "`cascade_theory.cost.prediction.predict_seconds` before each run, against the run's time "
        f"(docs/cost.md). Within a factor of 2: {inside} of {len(rows)} rows; the worst is "
        f"{worst.kind} ({worst.where}, {worst.digits} digits) at {worst.ratio:.2f}.",
        "",
    ]
    lines += _table(
        ("kind", "where", "digits", "predicted (s)", "measured (s)", "predicted/measured"),
        [
            (r.kind, r.where, r.digits or "", _g(r.predicted), _g(r.seconds), f"{r.ratio:.2f}")
            for r in rows
        ],
    )
    return [*lines, ""]


def render_markdown(rep: BenchReport) -> str:
    """The text of docs/accuracy-cost.md for a benchmark report (pure: no files, no timing).

    Examples
    --------
    >>> row = SweepTiming("warm", 1, 48, 60, 0.088, 1.0)
    >>> rep = BenchReport((row,), Machine("3.11", "x86_64", 2))
    >>> print(render_markdown(rep).splitlines()[-2])
    | warm | 1 | 0.088 | 1.00 |
    """
    m = rep.machine
    lines = [
        "# What accuracy costs",
        "",
        "Generated by `cascade-theory bench --report docs/accuracy-cost.md` on "
        f"{m.machine} with {m.cpus} cores, Python "
        f"{m.python}. Times are best-of-several warm runs; ratios are "
        "measured in one run (absolute times vary between machines).",
        "",
    ]
    for part in (_md_sigma, _md_phi_vs_x, _md_phi, _md_sweep, _md_sim, _md_models, _md_cost):
        lines += part(rep)
    return "\n".join(lines) + "\n"


def _fig_sigma(rep: BenchReport, folder: Path) -> list[Path]:
    from ..outputs.plots import figure, save

    sig = rep.of(SigmaTiming)
    if not sig:
        return []
    fig, ax = figure((5.2, 4))
    d = [r.digits for r in sig]
    for key, label in (
        ("seconds", "sigma"),
        ("enclosure_seconds", "Arb enclosure"),
        ("eval_seconds", "one evaluation of Eq. (main)"),
    ):
        ax.loglog(d, [getattr(r, key) for r in sig], "o-", label=label)
    ax.set_xlabel("digits")
    ax.set_ylabel("seconds")
    ax.legend(frameon=False, fontsize=8)
    return [save(fig, folder / "sigma.png")]


def _fig_phi_vs_x(rep: BenchReport, folder: Path) -> list[Path]:
    from ..outputs.plots import figure, save

    vx = rep.of(PhiVsX)
    if not vx:
        return []
    fig, (a1, a2) = figure((9, 3.8), ncols=2)
    depth = [r.depth for r in vx]
    a1.loglog(depth, [r.seconds for r in vx], "o-")
    a1.set_xlabel("cancellation depth (digits)")
    a1.set_ylabel("seconds for 1 - phi at 15 digits")
    a2.plot(depth, [r.working_dps for r in vx], "o-", label="chosen precision")
    a2.plot(depth, [r.need for r in vx], "--", label="need = depth + digits")
    a2.plot(depth, [1.1 * r.need + 30 for r in vx], ":", label="target 1.1 need + 30")
    a2.set_xlabel("cancellation depth (digits)")
    a2.set_ylabel("decimal digits")
    a2.legend(frameon=False, fontsize=8)
    return [save(fig, folder / "phi-vs-x.png")]


def _fig_phi(rep: BenchReport, folder: Path) -> list[Path]:
    from ..outputs.plots import figure, save

    rows = rep.of(PhiTiming)
    if not rows:
        return []
    fig, ax = figure((5.2, 4))
    for q in ("phi", "one_minus_phi"):
        sel = [r for r in rows if r.quantity == q]
        if sel:
            ax.loglog(
                [r.digits for r in sel], [r.seconds for r in sel], "o-", label=f"{q}({sel[0].x})"
            )
    for lam in ("1", "0.01"):
        for n in (1, 500):
            sel = [r for r in rows if r.quantity == "a_n" and r.lam == lam and r.n == n]
            if sel:
                ax.loglog(
                    [r.digits for r in sel],
                    [r.seconds for r in sel],
                    "s--",
                    label=f"a_{n}, lam = {lam}",
                )
    ax.set_xlabel("digits")
    ax.set_ylabel("seconds")
    ax.legend(frameon=False, fontsize=7)
    return [save(fig, folder / "phi-an.png")]


def _fig_sim(rep: BenchReport, folder: Path) -> list[Path]:
    import numpy as np

    from ..outputs.plots import figure, save

    se = rep.of(SimError)
    if not se:
        return []
    fig, ax = figure((5.2, 4))
    for engine in ("cascade", "gas"):
        sel = [r for r in se if r.engine == engine]
        if sel:
            t = np.array([r.seconds for r in sel])
            hw = np.array([r.half_width for r in sel])
            ax.loglog(t, hw, "o-", label=f"{engine}: 95% half-width")
            ax.loglog(t, hw[0] * (t / t[0]) ** -0.5, ":", color="0.5")
    ax.set_xlabel("wall seconds")
    ax.set_ylabel("sigma uncertainty")
    ax.legend(frameon=False, fontsize=8)
    return [save(fig, folder / "sim-error.png")]


def draw_figures(rep: BenchReport, folder: str | Path) -> list[Path]:
    """The report's figures (PNG) in ``folder``; returns their paths."""
    folder = Path(folder)
    return [
        p for draw in (_fig_sigma, _fig_phi_vs_x, _fig_phi, _fig_sim) for p in draw(rep, folder)
    ]


def write_report(rep: BenchReport, path: str | Path) -> Path:
    """Write the Markdown report to ``path``, its figures to ``figures/accuracy-cost/`` beside it.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> rep = BenchReport((SweepTiming("warm", 1, 48, 60, 0.1, 1.0),), Machine("3", "x", 2))
    >>> out = write_report(rep, pathlib.Path(tempfile.mkdtemp()) / "a.md")
    >>> out.read_text().splitlines()[0]
    '# What accuracy costs'
    """
    from ..core.atomic import write_atomic

    path = Path(path)
    draw_figures(rep, path.parent / "figures" / "accuracy-cost")
    return write_atomic(path, render_markdown(rep))
