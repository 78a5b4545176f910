"""Sweeps over grids of (d, lam, r): any ``concurrent.futures.Executor``, results in grid order.

A sweep is a list of independent tasks.  With ``workers=1`` (and no executor)
they run in this process; otherwise on the given executor, or on a local
process pool with one worker per core.  Every task returns decimal strings,
so the results are identical whatever ran them and in whatever order they
finished; they are put back in grid order.

On a cluster
------------
A ``dask.distributed.Client`` can be passed as the executor (its
``get_executor()`` view is a ``concurrent.futures.Executor``), so a sweep runs
on a Dask cluster unchanged (``pip install "cascade_theory[distributed]"``)::

    from dask.distributed import Client
    client = Client("tcp://scheduler-host:8786")   # or Client(LocalCluster())
    rows = sweep_sigma(points, digits=60, executor=client)

The workers need ``cascade_theory`` installed in the same version.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from decimal import Decimal, InvalidOperation
from fractions import Fraction

import mpmath

from ..core.params import ParameterError, Params, check_digits, parse_exact

__all__ = [
    "grid_points",
    "ignore_sigint",
    "local_pool",
    "model_task",
    "owned_pool",
    "parse_axis",
    "parse_exact",
    "run_in_child",
    "run_tasks",
    "sigma_task",
    "sigma_task_cost",
    "stop_pool",
    "sweep_sigma",
]


def parse_axis(text: str, name: str) -> list[Fraction]:
    """Read an axis: a comma-separated list and/or ``start:stop:step`` ranges, exactly.

    List entries may be sums such as ``1-1e-50`` (see :func:`parse_exact`).

    A range includes ``stop`` when it falls on the grid; ranges are exact decimals.

    Examples
    --------
    >>> [str(x) for x in parse_axis("0:0.3:0.1", "r")]
    ['0', '1/10', '1/5', '3/10']
    >>> [str(x) for x in parse_axis("2,3", "d")]
    ['2', '3']
    """
    values: list[Fraction] = []
    for part in str(text).split(","):
        part = part.strip()
        if not part:
            raise ParameterError(name, text, "a list such as 0,0.5,1 or a range start:stop:step")
        if ":" in part:
            bits = part.split(":")
            if len(bits) != 3:
                raise ParameterError(name, part, "a range start:stop:step")
            try:
                start, stop, step = (Fraction(Decimal(b.strip())) for b in bits)
            except (InvalidOperation, ValueError):
                raise ParameterError(name, part, "a range of exact decimals") from None
            if step <= 0 or stop < start:
                raise ParameterError(name, part, "a range with step > 0 and stop >= start")
            count = int((stop - start) / step)
            if count > 100000:
                raise ParameterError(name, part, "a range of at most 100000 points")
            values.extend(start + k * step for k in range(count + 1))
        else:
            values.append(parse_exact(part, name))
    return values


def grid_points(ds: Iterable[object], lams: Iterable[object], rs: Iterable[object]) -> list[Params]:
    """All (d, lam, r) of the grid, in order, validated before any work starts.

    Examples
    --------
    >>> len(grid_points([2, 3], [0, 1], ["0", "0.5"]))
    8
    """
    return [Params(d, lam, r) for d in ds for lam in lams for r in rs]


def sigma_task(args: tuple[Fraction, Fraction, Fraction, int, bool]) -> dict:
    """One grid point: sigma (and, if asked, its certified enclosure) as decimal strings.

    Examples
    --------
    >>> task = (Fraction(3), Fraction(1), Fraction(0), 10, False)
    >>> sigma_task(task)["sigma"]  # angular quadrature of Eq. (root): 5.2336526144
    '5.233652614'
    """
    from ..core.precision import decimal_outward
    from .exponent import sigma, sigma_certified_digits

    d, lam, r, digits, certified = args
    P = Params(d, lam, r)
    value = sigma(P, None, None, digits=digits)
    row = {
        "d": str(d),
        "lam": str(lam),
        "r": str(r),
        "sigma": mpmath.nstr(value, digits, strip_zeros=False),
    }
    if certified:  # Ziv: the enclosure is tightened until it proves all ``digits``
        row["certified"], enc = sigma_certified_digits(P, digits=digits)
        row["lower"] = decimal_outward(enc.lower, digits + 5, "down")
        row["upper"] = decimal_outward(enc.upper, digits + 5, "up")
    return row


def model_task(args: tuple[str, int, bool]) -> dict:
    """One collision model, given by its text form: sigma (and its proved digits) as strings.

    The model travels as text (:meth:`~cascade_theory.collision.CollisionModel.text`),
    so a task pickles to any executor; certified, the digits are correctly
    rounded and proved (Ziv's loop of :func:`~cascade_theory.sigma_certified_digits`).

    Examples
    --------
    >>> sigma_task_row = model_task(("d=3 lam=1 r=uniform:1/2:1/2", 10, False))
    >>> sigma_task_row["sigma"]  # a point law: the paper's sigma(3, 1, 1/2) = 5.437695108
    '5.437695108'
    """
    from ..collision import parse_model
    from ..core.precision import decimal_outward
    from .exponent import sigma, sigma_certified_digits

    text, digits, certified = args
    model = parse_model(text)
    row = {
        "model": text,
        "sigma": mpmath.nstr(sigma(model, digits=digits), digits, strip_zeros=False),
    }
    if certified:
        row["certified"], enc = sigma_certified_digits(model, digits=digits)
        row["lower"] = decimal_outward(enc.lower, digits + 5, "down")
        row["upper"] = decimal_outward(enc.upper, digits + 5, "up")
    return row


def sigma_task_cost(args: tuple[Fraction, Fraction, Fraction, int, bool]) -> float:
    """The predicted cost of a :func:`sigma_task`, relative to a typical point (order only).

    Measured on the 48-point bench grid at 1000 digits: the points with ``r = 0``
    and ``lam < 1`` (``z = 3/4`` in Eq. (main)'s 2F1, where Arb's ball is
    rejected and mpmath's 2F1 is used) cost about 4 times the others (0.17 s
    against 0.03-0.07 s).  Only the order of the work depends on it, never a
    result.

    Examples
    --------
    >>> sigma_task_cost((Fraction(3), Fraction(0), Fraction(0), 1000, False))
    4.0
    >>> sigma_task_cost((Fraction(3), Fraction(1), Fraction(0), 1000, False))
    1.0
    """
    _d, lam, r, _digits, _certified = args
    return 4.0 if r == 0 and lam < 1 else 1.0


def ignore_sigint() -> None:
    """Pool workers leave Ctrl-C to the parent, which cancels the sweep and exits cleanly."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_tasks(
    fn: Callable,
    tasks: Sequence,
    *,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    warm_first: bool = True,
    cost: Callable[[object], float] | None = None,
) -> list:
    """Run ``fn`` over ``tasks``; return the results in task order.

    On an exception (Ctrl-C included) the pending tasks are cancelled; a pool the
    sweep started itself has its workers terminated at once, so an interrupt never
    waits for running chunks and leaves no worker behind.

    Parameters
    ----------
    fn : callable
        A picklable (module-level) function of one task.
    tasks : sequence
        The tasks.
    executor : concurrent.futures.Executor, optional
        Where to run (a process pool, a ``dask.distributed.Client``, ...).  Threads
        of one process take turns (mpmath's and flint's precision are global to a
        process): only processes run tasks in parallel.
    workers : int, optional
        Without an executor: 1 runs in this process; more starts a local process
        pool of that size; the default is one worker per core.
    progress : callable, optional
        Called as ``progress(done, total)`` after each task.
    warm_first : bool, optional
        On a local pool: run one task (the cheapest by ``cost``, else the
        first) in this process before the pool is forked, so the workers
        inherit what its first use imports and caches (flint and mpmath state, for sweeps)
        instead of each paying for it.  Right for many cheap tasks with a
        costly first use (sweeps); wrong for a few long tasks (replicas of a
        simulation), which should all start at once.
    cost : callable, optional
        ``cost(task)``, a predicted relative cost: the tasks are handed out
        largest first (longest-processing-time scheduling, so no costly task is
        left for the end while the other workers idle).  Results stay in task
        order whatever the order of the work.

    Examples
    --------
    >>> run_tasks(abs, [-2, 1, -3], workers=1)
    [2, 1, 3]
    """
    total = len(tasks)
    if workers is not None and (isinstance(workers, bool) or int(workers) < 1):
        raise ParameterError("workers", workers, "an integer >= 1")
    if executor is None and (workers == 1 or total <= 1):
        return _run_here(fn, tasks, progress)
    if hasattr(executor, "get_executor"):  # a dask.distributed Client: its Executor view
        executor = executor.get_executor()
    order = _largest_first(tasks, cost)
    if executor is not None:
        return _run_on(executor, fn, tasks, order, {}, progress)
    known = {}
    if warm_first:  # forked workers then inherit warm caches instead of each paying for them
        k = order[-1] if cost else 0  # the cheapest: the other cores idle meanwhile
        known[k] = fn(tasks[k])
        if progress:
            progress(1, total)
    with owned_pool(workers or os.cpu_count() or 1) as pool:
        return _run_on(pool, fn, tasks, order, known, progress)


def run_in_child(fn: Callable, /, *args, **kwargs):
    """``fn(*args, **kwargs)`` in a forked worker process; Ctrl-C here stops it at once.

    Python acts on a signal only between bytecodes, and a C call that keeps Python's
    lock defers it until it returns: python-flint's ``hypgeom_2f1`` at 30000 digits
    runs for tens of seconds per call.  In a child, this process stays free to
    act: on Ctrl-C (or any exception) the worker is terminated and the exception
    raised here.  An exception of ``fn`` comes back as itself.

    Examples
    --------
    >>> run_in_child(divmod, 17, 5)
    (3, 2)
    """
    with owned_pool(1) as pool:
        return pool.submit(fn, *args, **kwargs).result()


@contextlib.contextmanager
def owned_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """A :func:`local_pool` for one block: shut down after it, terminated at once on an exception.

    On Ctrl-C (or any exception) inside the block, :func:`stop_pool` cancels the pending
    work and terminates the workers, so nothing waits for a running task.

    Examples
    --------
    >>> with owned_pool(1) as pool:
    ...     pool.submit(abs, -4).result()
    4
    """
    pool = local_pool(workers)
    try:
        yield pool
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown()


def _largest_first(tasks: Sequence, cost: Callable[[object], float] | None) -> list[int]:
    """Task indices, largest predicted cost first (stable: grid order among equals)."""
    if cost is None:
        return list(range(len(tasks)))
    costs = [cost(task) for task in tasks]
    return sorted(range(len(tasks)), key=lambda k: -costs[k])


def local_pool(workers: int) -> ProcessPoolExecutor:
    """A process pool of ``workers`` whose workers leave Ctrl-C to the parent.

    Workers are forked where the platform allows it (Linux; the default there
    before Python 3.14): they start at once with this process's imports and
    caches instead of importing everything again.

    Examples
    --------
    >>> pool = local_pool(1)
    >>> pool.submit(abs, -3).result()
    3
    >>> pool.shutdown()
    """
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else None)
    return ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=ignore_sigint)


def _run_here(fn: Callable, tasks: Sequence, progress) -> list:
    out = []
    for k, task in enumerate(tasks):
        out.append(fn(task))
        if progress:
            progress(k + 1, len(tasks))
    return out


def _run_on(
    executor: Executor, fn: Callable, tasks: Sequence, order: list[int], known: dict, progress
) -> list:
    """The tasks not in ``known`` (index -> result) on ``executor``, in the given ``order``.

    One task a submission up to 16 a worker (the idle worker takes the next
    task, so uneven task costs balance out), chunks of ``tasks / (16 workers)``
    beyond that (the submission overhead stays below a percent).
    """
    total = len(tasks)
    n_workers = getattr(executor, "_max_workers", None) or os.cpu_count() or 1
    todo = [k for k in order if k not in known]
    size = max(1, len(todo) // (16 * n_workers))
    chunks = [todo[k : k + size] for k in range(0, len(todo), size)]
    results: list = [known.get(k) for k in range(total)]
    futures: dict = {}
    try:
        for chunk in chunks:
            futures[executor.submit(_run_chunk, fn, [tasks[k] for k in chunk])] = chunk
        done = len(known)
        for future in as_completed(futures):
            for k, value in zip(futures[future], future.result(), strict=True):
                results[k] = value
            done += len(futures[future])
            if progress:
                progress(done, total)
    except BaseException:
        for future in futures:
            future.cancel()
        raise
    return results


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """Cancel a process pool's pending work and terminate its workers now.

    A second Ctrl-C during the clean-up is ignored, so the clean-up always
    finishes and no worker is left orphaned.

    Examples
    --------
    >>> pool = ProcessPoolExecutor(1, initializer=ignore_sigint)
    >>> pool.submit(abs, -1).result()
    1
    >>> stop_pool(pool)
    """
    import signal
    import threading

    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        terminate = getattr(pool, "terminate_workers", None)  # Python >= 3.14
        if terminate is not None:
            terminate()
        else:
            processes = getattr(pool, "_processes", None) or {}
            for process in list(processes.values()):
                process.terminate()
        pool.shutdown(wait=True, cancel_futures=True)
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)


_PRECISION = threading.Lock()
"""Held while a chunk runs: mpmath's ``mp.dps`` and python-flint's ``ctx`` are global to a
process, not to a thread, so two threads in ``workdps`` would compute at and restore each
other's precision.  In a process pool each worker has its own (uncontended) lock; on threads
(a ``ThreadPoolExecutor``, a Dask cluster with ``processes=False``) chunks take turns."""


def _new_precision_lock() -> None:
    """A forked child gets a fresh lock (another thread may have held it at the fork)."""
    global _PRECISION
    _PRECISION = threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_new_precision_lock)


def _run_chunk(fn: Callable, tasks: list) -> list:
    """``fn`` over ``tasks`` in one worker, holding that process's :data:`_PRECISION` lock."""
    with _PRECISION:
        return [fn(task) for task in tasks]


def sweep_sigma(
    points: Sequence[Params],
    *,
    digits: int = 30,
    certified: bool = False,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[dict]:
    """Sigma at every grid point (see :func:`run_tasks` for where it runs).

    Examples
    --------
    >>> rows = sweep_sigma(grid_points([2], [1], [0]), digits=8, workers=1)
    >>> rows[0]["sigma"]  # angular quadrature of Eq. (root): 4.1492191666194
    '4.1492192'
    """
    digits = check_digits(digits)
    tasks = [(P.d, P.lam, P.r, digits, certified) for P in points]
    where = {"executor": executor, "workers": workers, "progress": progress}
    return run_tasks(sigma_task, tasks, **where, cost=sigma_task_cost)
