from concurrent.futures import ThreadPoolExecutor
from fractions import Fraction

import pytest

from cascade_theory.core.params import ParameterError
from cascade_theory.driven.sweep import grid_points, parse_axis, run_tasks, sweep_sigma


def test_parse_axis_ranges_are_exact_and_inclusive():
    assert parse_axis("0:0.9:0.1", "r") == [Fraction(k, 10) for k in range(10)]
    assert parse_axis("0:1:0.3", "r") == [
        Fraction(0),
        Fraction(3, 10),
        Fraction(6, 10),
        Fraction(9, 10),
    ]  # stop off the grid
    assert parse_axis("1,2.5,1/3", "d") == [Fraction(1), Fraction(5, 2), Fraction(1, 3)]
    assert parse_axis("0:0.2:0.1,0.99", "r")[-1] == Fraction(99, 100)


@pytest.mark.parametrize("text", ["", "1:2", "1:0:0.1", "0:1:0", "a:b:c", "1,,2"])
def test_parse_axis_refusals(text):
    with pytest.raises(ParameterError):
        parse_axis(text, "r")


def test_out_of_domain_refused_before_work():
    with pytest.raises(ParameterError, match="r = 1"):
        grid_points([2], [1], parse_axis("0:1:0.5", "r"))


def _slow_identity(x):
    import time

    time.sleep(0.01 * (5 - x))  # finish in reverse order
    return x


def test_results_come_back_in_grid_order():
    with ThreadPoolExecutor(4) as pool:
        assert run_tasks(_slow_identity, list(range(5)), executor=pool) == list(range(5))


def test_identical_for_any_number_of_workers():
    points = grid_points([2, 3], [0, 1], ["0", "0.5", "0.9"])
    one = sweep_sigma(points, digits=20, workers=1)
    two = sweep_sigma(points, digits=20, workers=2)
    assert one == two
    assert [row["d"] for row in one] == ["2"] * 6 + ["3"] * 6


def test_progress_and_worker_validation():
    seen = []
    run_tasks(abs, [1, -2, 3], workers=1, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(1, 3), (2, 3), (3, 3)]
    with pytest.raises(ParameterError, match="workers = 0"):
        run_tasks(abs, [1, 2], workers=0)


def test_dask_local_cluster_matches_local():
    distributed = pytest.importorskip("distributed")
    points = grid_points([2, 3], [1], ["0", "0.5"])
    local = sweep_sigma(points, digits=25, workers=1)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = sweep_sigma(points, digits=25, executor=client)
    assert remote == local
