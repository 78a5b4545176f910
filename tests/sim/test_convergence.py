"""The extrapolation and local-exponent code of sim/convergence.py on synthetic data.

Every synthetic data set has a known answer (its limit, exponent or amplitude is
put in by hand), so these tests say whether the measurement code recovers it and
whether its error bars mean what they say.
"""

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.sim.convergence import (
    Point,
    central_window,
    ensemble_extrapolations,
    fit_extrapolation,
    fit_fixed_power,
    fit_log_correction,
    fit_power_correction,
    jackknife_error,
    local_exponent,
    modulated_fit,
    modulation,
    pooled_exponent,
)

X = np.array([50.0, 150, 400, 1200, 3000, 8000])

# fits through scipy.optimize and numpy.linalg: rerun under another BLAS kernel in CI
pytestmark = pytest.mark.machine


@given(
    st.floats(2.0, 6.0),
    st.floats(0.05, 2.0),
    st.floats(0.2, 1.0),
)
@example(3.1952, 0.3, 0.3)  # 2D Maxwell-like: slow approach
@example(5.2337, 2.0, 1.0)  # a fast approach
def test_power_fit_recovers_an_exact_limit(s_inf, a, w):
    y = s_inf + a * X**-w  # the model itself, no noise: the limit must come back
    fit = fit_power_correction(X, y, np.full(len(X), 1e-3))
    assert abs(fit["sigma"] - s_inf) < 1e-5
    assert abs(fit["w"] - w) < 1e-3
    assert fit["dof"] == 3 and fit["chi2"] < 1e-6


@pytest.mark.slow
def test_power_fit_errors_cover_the_known_limit():
    """200 noisy synthetic scans with limit 3.2: the 2-sigma interval covers it ~95% of times."""
    rng = np.random.default_rng(12)
    sem = np.full(len(X), 0.004)
    hits, chi2 = 0, []
    for _ in range(200):
        y = 3.2 + 0.5 * X**-0.4 + rng.normal(0, sem)
        fit = fit_power_correction(X, y, sem)
        hits += abs(fit["sigma"] - 3.2) < 2 * fit["err"]
        chi2.append(fit["chi2"])
    assert 0.88 <= hits / 200 <= 1.0  # binomial: 95% +- 3 standard deviations (0.046)
    assert 2.4 < np.mean(chi2) < 3.6  # chi^2 with 3 dof: mean 3, sd of the mean 0.17


def test_power_fit_rejects_a_wrong_limit():
    """Power: data converging to 3.2 exclude 3.25 (and the unextrapolated last point's 3.21)."""
    rng = np.random.default_rng(3)
    sem = np.full(len(X), 0.002)
    y = 3.2 + 0.5 * X**-0.4 + rng.normal(0, sem)
    fit = fit_power_correction(X, y, sem)
    assert abs(fit["sigma"] - 3.2) < 4 * fit["err"]
    assert abs(fit["sigma"] - 3.25) > 4 * fit["err"]


def test_log_fit_exact_and_its_chi2_sees_a_wrong_form():
    y = 2.0 + 1.0 / np.log(X)
    fit = fit_log_correction(X, y, np.full(len(X), 1e-3))
    assert abs(fit["sigma"] - 2.0) < 1e-9 and fit["chi2"] < 1e-12
    power_data = 3.2 + 0.5 * X**-0.4
    wrong = fit_log_correction(X, power_data, np.full(len(X), 1e-4))
    assert wrong["chi2"] > 10 * wrong["dof"]  # a 1/ln fit to power-law data is rejected


def multinomial_blocks(rng, probabilities, blocks, per_block):
    return np.array([rng.multinomial(per_block, probabilities) for _ in range(blocks)])


def power_law_probabilities(edges, k):
    masses = np.diff(edges ** (1 - k)) / (1 - k)  # int v^-k dv over each bin
    return masses / masses.sum()


@pytest.mark.slow
def test_local_exponent_recovers_sigma_with_an_honest_error():
    """Counts drawn from v^-(sigma - d + 1) in d = 3: pulls within 4 sem, spread about 1."""
    rng = np.random.default_rng(8)
    edges = np.logspace(-1, 3, 41)
    prob = power_law_probabilities(edges, 5.2337 - 2)  # sigma(3, 1, 0) in d = 3
    pulls = []
    for _ in range(30):
        counts = multinomial_blocks(rng, prob, 20, 20000)
        s, sem = local_exponent(counts, edges, 3, (1.0, 100.0))
        pulls.append((s - 5.2337) / sem)
    pulls = np.array(pulls)
    assert np.all(np.abs(pulls) < 4)
    assert 0.6 < np.std(pulls) < 1.5  # the sem is the spread (30 pulls: sd of the sd 0.13)


def test_local_exponent_window_and_refusal():
    assert [round(v, 9) for v in central_window(0.01, 100.0)] == [0.1, 10.0]
    edges = np.logspace(0, 2, 21)
    with pytest.raises(ValueError, match="fewer than 4 bins"):
        local_exponent(np.ones((3, 20)), edges, 2, (1.0, 1.3))


def modulated_probabilities(edges, k, amp, period, phase=0.3):
    x = np.log(edges)
    fine = np.linspace(x[0], x[-1], 20001)
    dens = np.exp((1 - k) * fine + amp * np.cos(2 * math.pi * fine / period + phase))
    cum = np.concatenate([[0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(fine))])
    masses = np.diff(np.interp(x, fine, cum))
    return masses / masses.sum()


def test_modulated_fit_recovers_exponent_and_amplitude():
    """A log-periodic tail (period ln 2, as in 1D hard spheres) with known k and amplitude.

    The window spans 3.3 periods, so a plain power-law fit is pulled by the unequal
    halves; the modulated fit recovers k = 3 and the amplitude 0.6 (0.26 in log10).
    """
    rng = np.random.default_rng(4)
    edges = np.logspace(0, 1, 11)  # 10 bins per decade, as in the gas histograms
    prob = modulated_probabilities(edges, 3.0, 0.6, math.log(2))
    counts = multinomial_blocks(rng, prob, 20, 200000)
    m = modulation(counts, edges, 1, (1.0, 10.0), math.log(2))
    assert abs(m["sigma"] - 3.0) < 4 * m["sigma_sem"]
    assert abs(m["amplitude"] - 0.6 / math.log(10)) < 4 * m["amplitude_sem"] + 0.01
    assert abs(m["sigma_plain"] - 3.0) > 4 * m["sigma_plain_sem"]  # the plain fit is biased
    k, a, b = modulated_fit(counts.sum(axis=0), edges, math.log(2))
    assert abs(k - 3.0) < 0.01 and abs(math.hypot(a, b) - 0.6) < 0.02


def test_block_means_are_biased_where_counts_are_sparse_and_the_pooled_fit_is_not():
    """Issue 28: a falling power law with about 150 counts per block in the window.

    Each block's maximum-likelihood exponent is biased upwards by about k/n (the
    Pareto estimator's n/(n - 1)), and the mean of 20 blocks keeps that bias; one fit to
    the pooled counts has 20 times the counts and a bias 20 times smaller.  Over 80
    synthetic runs the block mean misses the true sigma by more than 4 of its standard
    errors, the pooled fit by less than 3.
    """
    rng = np.random.default_rng(21)
    edges = np.logspace(0, 2, 21)
    sigma = 4.1492  # 2D hard spheres: speed density v^-(sigma - 1)
    prob = power_law_probabilities(edges, sigma - 1)
    block_means, pooled = [], []
    for _ in range(80):
        counts = multinomial_blocks(rng, prob, 20, 150)
        block_means.append(local_exponent(counts, edges, 2, (1.0, 100.0))[0])
        pooled.append(pooled_exponent(counts.sum(axis=0), edges, 2, (1.0, 100.0)))
    for values, biased in ((block_means, True), (pooled, False)):
        bias = np.mean(values) - sigma
        se = np.std(values, ddof=1) / math.sqrt(len(values))
        assert (bias > 4 * se) if biased else (abs(bias) < 3 * se), (bias, se)


# The 2D hard-sphere scan's layout (cascade_theory/data/convergence.json): its ranges and
# the replica-scatter errors of its points, w = 1/2 (driven.corrections.window_exponents)
X_HS = np.array([85.0, 191, 363, 682, 1176, 3027])
SEM_HS = np.array([0.001, 0.003, 0.007, 0.011, 0.016, 0.026])


def _leave_one_out_closed_form(x, y, sem, w):
    """Leave-one-out limits of a weighted linear fit without refitting (independent method).

    beta_(i) = beta - (X'WX)^-1 x_i w_i r_i / (1 - h_i), with h_i the leverage.
    """
    X = np.column_stack([np.ones_like(x), x**-w])
    wt = 1 / sem**2
    B = np.linalg.inv(X.T @ (wt[:, None] * X))
    beta = B @ X.T @ (wt * y)
    r = y - X @ beta
    h = np.einsum("ij,jk,ik->i", X, B, X) * wt
    return np.array([(beta - B @ X[i] * wt[i] * r[i] / (1 - h[i]))[0] for i in range(len(x))])


def test_jackknife_matches_the_closed_form_leave_one_out():
    rng = np.random.default_rng(5)
    y = 4.15 - 0.4 * X_HS**-0.5 + rng.normal(0, SEM_HS)
    s = _leave_one_out_closed_form(X_HS, y, SEM_HS, 0.5)
    n = len(X_HS)
    expected = math.sqrt((n - 1) / n * np.sum((s - s.mean()) ** 2))  # the jackknife's definition
    assert jackknife_error(X_HS, y, SEM_HS, 0.5) == pytest.approx(expected, rel=1e-9)
    assert math.isnan(jackknife_error(X_HS[:3], y[:3], SEM_HS[:3], 0.5))  # too few points


def test_jackknife_rule_covers_where_errors_come_from_eight_replicas():
    """Errors estimated from 8 replicas per rate: the plain fit under-covers, the rule not.

    2000 synthetic scans with limit 4.15 (binomial sd of a coverage near 0.95: 0.005).
    With errors estimated from R = 8 samples the inverse-variance weights favour the
    points whose scatter came out small, and the covariance error's 95% interval covers
    about 90% (0.90 measured); the larger of covariance and jackknife covers 0.965.
    """
    rng = np.random.default_rng(28)
    R, trials, plain, rule = 8, 2000, 0, 0
    truth = 4.15 - 0.4 * X_HS**-0.5
    for _ in range(trials):
        runs = truth[:, None] + SEM_HS[:, None] * math.sqrt(R) * rng.standard_normal((6, R))
        y, e = runs.mean(1), runs.std(1, ddof=1) / math.sqrt(R)
        fit = fit_extrapolation(X_HS, y, e, 0.5)  # the scans' rule
        dev = abs(fit["sigma"] - 4.15)
        plain += dev < 1.96 * fit["err_covariance"]
        rule += dev < 1.96 * fit["err"]
    assert plain / trials < 0.93  # the problem the rule answers (0.95 - 4 sd)
    assert 0.94 <= rule / trials <= 0.99  # 95% - 2 sd, and not far above it either


def test_ensemble_extrapolations_see_two_limits_apart():
    rng = np.random.default_rng(9)

    def ensemble(limit):
        y = limit - 0.4 * X_HS**-0.5 + rng.normal(0, SEM_HS)
        return [
            Point(1e-3, x, yi, e, None, None, 0.0) for x, yi, e in zip(X_HS, y, SEM_HS, strict=True)
        ]

    same = ensemble_extrapolations({1: ensemble(4.15), 2: ensemble(4.15)}, None, 0.5)
    apart = ensemble_extrapolations({1: ensemble(4.15), 2: ensemble(4.25)}, None, 0.5)
    # each fit's error is the rule's: at least the jackknife and the covariance error
    for fit in (*same["fits"], *apart["fits"]):
        assert fit["err"] == max(fit["err_covariance"], fit["err_jackknife"])
    assert abs(same["z"]) < 3 and same["p_value"] > 0.003
    # 0.1 apart with errors near 0.01 each: far beyond 3 combined errors
    assert apart["diff"] == pytest.approx(-0.1, abs=0.05) and apart["z"] < -3


def test_scan_entry_stores_and_renders_the_extrapolation_test():
    from cascade_theory.sim.convergence import SCANS, convergence_markdown, scan_entry

    rng = np.random.default_rng(11)

    def ensemble():
        y = 4.15 - 0.4 * X_HS**-0.5 + rng.normal(0, SEM_HS)
        return [
            Point(r, x, yi, e, None, None, 0.0, None, 8)
            for r, x, yi, e in zip(range(6), X_HS, y, SEM_HS, strict=True)
        ]

    per = {1: ensemble(), 2: ensemble()}
    pooled = [
        Point(a.rate, a.V_over_v0, (a.sigma_local + b.sigma_local) / 2, a.sem / 2**0.5,
              None, None, 0.0, None, 16)
        for a, b in zip(per[1], per[2], strict=True)
    ]  # fmt: skip
    entry = scan_entry("demo", SCANS["convergence-2d-hard-spheres"], pooled, per,
                       exponents={"leading": 0.5})  # fmt: skip
    ft, ext = entry["fit_theory"], entry["ensembles"]["extrapolations"]
    assert entry["extrapolated"]["err"] == max(ft["err_covariance"], ft["err_jackknife"])
    for fit, k in zip(ext["fits"], (1, 2), strict=True):  # each ensemble alone, same fit
        x, y, e = (
            np.array(v)
            for v in zip(*[(p.V_over_v0, p.sigma_local, p.sem) for p in per[k]], strict=True)
        )
        assert fit["sigma"] == fit_fixed_power(x, y, e, 0.5)["sigma"]
    table = convergence_markdown({"scenes": {"demo": entry}})
    assert "| jackknife error |" in table and f"({ext['z']:+.1f}, " in table


def test_a_rate_with_more_particles_keeps_the_awards_per_particle():
    # the measured half holds awards / (gamma N / 2) time units: 4x the particles at the same
    # awards per particle (4x the awards) is the same duration, and the scene carries its N
    from cascade_theory.sim.convergence import SCANS, _scene_dict, particles_at

    spec = dict(SCANS["convergence-2d-hard-spheres"], particles_at={2.5e-6: 80000})
    big = _scene_dict("x", spec, 2.5e-6, 4, 1)["scene"]
    small = _scene_dict("x", dict(spec, particles_at={}), 2.5e-6, 4, 1)["scene"]
    assert particles_at(spec, 2.5e-6) == big["particles"] == 80000 and small["particles"] == 20000
    assert big["duration"] == pytest.approx(small["duration"], rel=1e-12)
    assert big["duration"] == pytest.approx(12000 / (2.5e-6 * 20000 / 2), rel=1e-12)
