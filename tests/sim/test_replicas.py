"""Simulation ensembles: seeds, the combined interval (coverage on synthetic replicas), CLI."""

import json
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest

from cascade_theory.core.params import ParameterError
from cascade_theory.sim.run import combine_replicas, replica_seeds, simulate_ensemble

QUICK = "cascade-3d-hard-spheres-quick"
SIGMA_3D_HARD = 5.2336526144368813  # Eq. (main), d = 3, lam = 1, r = 0 (Sec. V: 5.23365)

# Synthetic ensembles: N replicas of B batches each, batch estimates normal around TRUTH.
TRIALS, N, B, TRUTH, SPREAD = 2000, 4, 10, 5.0, 0.05
# 3 binomial standard errors of an estimated probability of 0.95 (or 0.05) over TRIALS
COVERAGE_TOL = 3 * np.sqrt(0.95 * 0.05 / TRIALS)  # 0.0146


def _synthetic(rng, sem_scale=1.0):
    batches = rng.normal(TRUTH, SPREAD, size=(N, B))
    est = batches.mean(axis=1)
    sem = batches.std(axis=1, ddof=1) / np.sqrt(B) * sem_scale
    return combine_replicas(est, sem, [0.0] * N, [B] * N)


def test_combined_interval_covers_the_truth_95_percent_of_the_time():
    # A z interval (1.96 instead of t(0.975, 3) = 3.18) covers about 86%, an interval
    # from s / N instead of s / sqrt(N) about 75%: both fail this tolerance.
    rng = np.random.default_rng(1601)
    hits = sum(c.ci[0] <= TRUTH <= c.ci[1] for c in (_synthetic(rng) for _ in range(TRIALS)))
    assert abs(hits / TRIALS - 0.95) < COVERAGE_TOL


def test_heterogeneity_check_has_its_size_and_power():
    rng = np.random.default_rng(1602)
    honest = np.mean([_synthetic(rng).p_heterogeneity < 0.05 for _ in range(TRIALS)])
    assert abs(honest - 0.05) < COVERAGE_TOL  # one-way ANOVA F is exact for normal batches
    small = np.mean([_synthetic(rng, 1 / 3).p_heterogeneity < 0.05 for _ in range(500)])
    assert small > 0.5  # error bars 3 times too small: flagged (about 80%)


def test_combination_by_hand():
    c = combine_replicas([1.0, 2.0, 3.0], [1.0, 1.0, 1.0], [0.25, 0.5, 0.75], [5, 5, 5])
    # mean 2, s = 1, sem = 1/sqrt(3); t(0.975, 2) = 4.302652729749464 (tables)
    half = 4.302652729749464 / np.sqrt(3)
    assert c.estimate == pytest.approx(2.0, rel=1e-15)
    assert c.ci_stat == pytest.approx((2 - half, 2 + half), rel=1e-12)
    assert c.systematic == pytest.approx(0.5, rel=1e-15)  # the mean, not reduced by sqrt(N)
    assert c.ci == pytest.approx((1.5 - half, 2.5 + half), rel=1e-12)
    # F = s^2 / mean(sem^2) = 1 with (2, 12) degrees of freedom; for 2 numerator degrees
    # the survival function is closed: (1 + 2 F / 12)^(-12 / 2) = (7/6)^-6
    assert c.f_ratio == pytest.approx(1.0, rel=1e-15)
    assert c.p_heterogeneity == pytest.approx((7 / 6) ** -6, rel=1e-12)
    unknown = combine_replicas([1.0, 2.0], [1.0, 1.0], [0.1, None], [5, 5])
    assert unknown.systematic is None and unknown.ci == unknown.ci_stat


def test_replica_seeds_are_the_seed_sequence_children():
    seeds = replica_seeds(3, 5)
    by_key = [
        int(np.random.SeedSequence(3, spawn_key=(k,)).generate_state(1, dtype=np.uint32)[0])
        for k in range(5)
    ]
    assert seeds == by_key and len(set(seeds)) == 5
    assert replica_seeds(3, 2) == seeds[:2] and replica_seeds(4, 2) != seeds[:2]


@pytest.mark.parametrize("bad", [0, -1, True, 1.5, [], [2**32], "4"])
def test_bad_replicas_are_refused(bad):
    with pytest.raises(ParameterError, match="replicas"):
        simulate_ensemble(QUICK, bad, workers=1)


def test_four_quick_cascade_replicas_cover_eq_main():
    ens = simulate_ensemble(QUICK, 4, workers=2)
    c = ens.combined
    assert len(ens) == 4 and c["replicas"] == 4 and list(ens.seeds) == replica_seeds(3, 4)
    assert c["sigma_theory"] == pytest.approx(SIGMA_3D_HARD, rel=1e-14)
    lo, hi = c["sigma_ci"]
    assert lo <= SIGMA_3D_HARD <= hi and c["theory_in_interval"]
    assert [r["sigma_estimate"] for r in c["per_replica"]] == [r["sigma_estimate"] for r in ens]
    assert c["sigma_estimate"] == pytest.approx(np.mean([r["sigma_estimate"] for r in ens]))


@pytest.mark.slow
def test_cli_replicas_json_and_out(cli, tmp_path):
    out = cli.run("simulate", QUICK, "--replicas", "2", "--workers", "2", "--json", "--out",
               str(tmp_path / "ens"))  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["replicas"] == 2 and data["seeds"] == replica_seeds(3, 2)
    assert {"sigma_ci", "heterogeneity_p", "combination"} <= set(data)
    assert json.loads((tmp_path / "ens" / "ensemble.json").read_text()) == data


@pytest.mark.parametrize(
    "args",
    [("--replicas", "1"), ("--replicas", "x"), ("--replicas", "2", "--workers", "0"),
     ("--workers", "2",)],
)  # fmt: skip
def test_cli_replicas_bad_input(cli, args, tmp_path):
    out = cli.run("simulate", QUICK, *args, "--out", str(tmp_path / "o"))
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "Traceback" not in out.stderr
    assert not (tmp_path / "o" / "ensemble.json").exists()


def _children(pid: int) -> list[int]:
    path = Path(f"/proc/{pid}/task/{pid}/children")
    return [int(x) for x in path.read_text().split()] if path.exists() else []


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs Linux /proc")
def test_cli_replicas_ctrl_c_exits_130_with_the_workers_gone(cli):
    proc = cli.popen("simulate", "cascade-3d-hard-spheres", "--replicas", "4", "--workers", "2",
                     start_new_session=True)  # fmt: skip
    deadline = time.monotonic() + 60
    while len(_children(proc.pid)) < 2 and time.monotonic() < deadline:
        time.sleep(0.1)
    workers = _children(proc.pid)
    assert len(workers) >= 2, "the pool did not start"
    time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole group
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and err.strip() == "cascade-theory: interrupted"
    for pid in workers:
        assert not Path(f"/proc/{pid}").exists() or "Z" in _state(pid)
    with pytest.raises(ProcessLookupError):
        os.killpg(proc.pid, 0)  # nothing left in the process group


def _state(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(")")[1].split()[0]
    except OSError:
        return "Z"
