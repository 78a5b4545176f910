"""How a sweep hands out its work: warm-up, largest-first order, byte-identical results."""

import os
import sys
from concurrent.futures import ThreadPoolExecutor
from fractions import Fraction
from pathlib import Path
from unittest import mock

import flint
import mpmath
import pytest

from cascade_theory.driven.sweep import (
    grid_points,
    run_tasks,
    sigma_task,
    sigma_task_cost,
    sweep_sigma,
)

ROOT = Path(__file__).resolve().parents[2]


def _pid_of(task):
    return task, os.getpid()


def _cost_of(task):
    return float(task)  # task k costs k: the largest is the last, the cheapest the first


def test_the_parent_warms_up_with_the_cheapest_task_then_forks():
    tasks = [5, 0, 9, 3, 7, 1]
    results = run_tasks(_pid_of, tasks, workers=2, cost=_cost_of)
    assert [task for task, _ in results] == tasks  # task order, whatever ran where
    here = [task for task, pid in results if pid == os.getpid()]
    assert here == [0]  # only the warm-up ran here, and it is the cheapest task
    assert len({pid for _, pid in results}) > 1  # the rest ran in forked workers


def test_without_a_cost_the_warm_up_is_the_first_task():
    results = run_tasks(_pid_of, [4, 2, 8], workers=2)
    assert [task for task, pid in results if pid == os.getpid()] == [4]


def test_tasks_are_handed_out_largest_first_and_come_back_in_order():
    started = []

    def record(task):
        started.append(task)
        return -task

    tasks = [2, 7, 1, 9, 4]
    with ThreadPoolExecutor(1) as pool:  # one worker: the order it runs is the hand-out order
        assert run_tasks(record, tasks, executor=pool, cost=_cost_of) == [-t for t in tasks]
    assert started == [9, 7, 4, 2, 1]
    started.clear()
    with ThreadPoolExecutor(1) as pool:  # no cost: task order (as before)
        run_tasks(record, tasks, executor=pool)
    assert started == tasks


def test_equal_costs_keep_task_order():
    started = []

    def record(task):
        started.append(task)
        return task

    with ThreadPoolExecutor(1) as pool:
        run_tasks(record, [3, 1, 2], executor=pool, cost=lambda task: 1.0)
    assert started == [3, 1, 2]


@pytest.mark.slow
def test_sigma_cost_marks_exactly_the_points_where_mpmath_evaluates_the_2f1():
    # The costly points are those whose Arb ball is rejected, so that mpmath's 2F1 runs at
    # the full 1000 digits (0.17 s a point there against 0.03-0.07 s, measured): the
    # prediction is checked against where that fallback really happens, not against itself.
    import mpmath

    from cascade_theory.driven.exponent import ARB_FROM

    real = mpmath.hyp2f1
    for P in grid_points([2, 5], [0, "0.5", 1], [0, "0.3", "0.9"]):
        task = (P.d, P.lam, P.r, 1000, False)
        high = []

        def spy(*a, _high=high, **k):
            _high.append(mpmath.mp.dps > ARB_FROM)
            return real(*a, **k)

        with mock.patch("mpmath.hyp2f1", side_effect=spy):
            sigma_task(task)
        assert (sigma_task_cost(task) > 1) == any(high), (P.d, P.lam, P.r)


def test_sweep_order_does_not_change_rows():
    points = grid_points([2, 3], [0, "0.5", 1], ["0", "0.6"])
    one = sweep_sigma(points, digits=30, workers=1)
    with ThreadPoolExecutor(2) as pool:
        assert sweep_sigma(points, digits=30, executor=pool) == one
    assert sweep_sigma(points, digits=30, workers=2) == one


def test_threads_take_turns_with_the_global_precision():
    """Threads share mpmath's mp.dps and flint's ctx: without the sweep's lock two tasks
    in workdps at 15 and 300 digits compute at and restore each other's precision (the
    leak this test was written for: mp.dps left at 46 after a thread-pool sweep)."""
    tasks = [
        (Fraction(d), Fraction(1), Fraction(0), digits, False)
        for d in (2, 3) * 4
        for digits in (15, 300)
    ]
    serial = run_tasks(sigma_task, tasks, workers=1)
    with ThreadPoolExecutor(4) as pool:
        threaded = run_tasks(sigma_task, tasks, executor=pool)
    assert threaded == serial
    assert mpmath.mp.dps == 15 and flint.ctx.prec == 53


@pytest.mark.slow
def test_cold_table_at_1000_digits_is_byte_identical_for_1_and_2_workers(cli):
    grid = ["--d", "2:5:1", "--lam", "0,0.5,1", "--r", "0:0.9:0.3", "--digits", "1000"]
    runs = [cli.run("table", *grid, "--format", "csv", "--workers", w, text=False) for w in "12"]
    assert [out.returncode for out in runs] == [0, 0], [out.stderr for out in runs]
    outputs = [out.stdout for out in runs]
    assert outputs[0] == outputs[1]
    assert outputs[0].count(b"\n") >= 48  # every point of the grid, one row each


def test_bench_dask_without_distributed_is_one_row_that_says_why(monkeypatch):
    from cascade_theory.cost import bench

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    rows = bench.bench_dask(8)
    assert len(rows) == 1 and rows[0].seconds is None and rows[0].speedup is None
    assert "not installed" in rows[0].skipped
    report = bench.BenchReport(tuple(rows), bench.Machine("3.11", "x86_64", 2))
    assert "| dask LocalCluster: skipped, dask.distributed is not installed" in (
        bench.render_markdown(report)
    )
    assert "seconds" not in report.as_dict()["rows"][0]  # not measured: left out of the JSON


def test_bench_terminal_table_shows_skipped_and_unmeasured_rows(capsys):
    """The terminal table (not only the report) takes a row without seconds or speed-up:
    the Dask start row has no speed-up, a skipped row has neither (a TypeError before)."""
    from cascade_theory.cli import bench as cli
    from cascade_theory.cost import bench

    rows = (
        bench.SweepTiming("dask LocalCluster (processes): start", 2, 48, 1000, 0.7, None),
        bench.SweepTiming("dask LocalCluster", 2, 48, 1000, None, None, skipped="not installed"),
    )
    cli.print_bench(bench.BenchReport(rows, bench.Machine("3.11", "x86_64", 2)))
    text = capsys.readouterr().out
    assert "0.7" in text and "skipped" in text and "not installed" in text
