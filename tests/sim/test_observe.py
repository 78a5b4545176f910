import itertools

import numpy as np
import pytest

from cascade_theory.sim.observe import (
    _bin_probabilities,
    batch_tail_exponent,
    density,
    ks_lower_edge,
    log_edges,
    log_periodic_fit,
    lorentzian_fit,
    power_law_mle,
)


def test_mle_recovers_exact_binned_power_law():
    edges = np.logspace(0, 3, 31)
    for k in (0.5, 1.0, 2.0, 3.7):
        assert power_law_mle(1e7 * _bin_probabilities(k, edges), edges) == pytest.approx(
            k, abs=1e-6
        )


@pytest.mark.slow
def test_interval_coverage_on_synthetic_power_laws():
    # Pareto samples, speed density v^-k on [1, 100] in d = 2 -> sigma = k + 1.
    # Nominal 95%: over 200 repetitions the count covered is Binomial(200, 0.95): mean 190,
    # sd 3.1; accept 180..199 (more than 3 sd below the mean fails).
    rng = np.random.default_rng(20261213)
    edges = log_edges(1, 100, 10)
    k = 2.3
    covered = 0
    for _ in range(200):
        u = rng.random((10, 3000))
        a = 1 - k
        v = (1 + u * (100.0**a - 1)) ** (1 / a)  # inverse CDF of v^-k on [1, 100]
        counts = np.array([np.histogram(row, edges)[0] for row in v])
        res = batch_tail_exponent(counts, edges, 2, (1, 100), systematic=False)
        lo, hi = res["sigma_ci"]
        covered += lo <= k + 1 <= hi
    assert 180 <= covered <= 199


def test_density_normalisation_in_3d():
    edges = np.array([0.5, 1.0, 2.0])
    v, f = density(np.array([3.0, 1.0]), edges, 3)
    assert float(np.sum(f * 4 * np.pi * v**2 * np.diff(edges))) == pytest.approx(1.0)


def test_lorentzian_fit_rejects_a_gaussian():
    rng = np.random.default_rng(5)
    fit = lorentzian_fit(rng.normal(0, 1, 50000))
    assert fit["ks"] > fit["ks_critical_5pct"]


def test_window_too_small():
    edges = np.logspace(0, 1, 11)
    with pytest.raises(ValueError, match="fewer than 3 bins"):
        batch_tail_exponent(np.ones((3, 10)), edges, 2, (1.0, 1.3))


def _curved_tail_counts(rng, edges, k, batches, n):
    """Multinomial batches from n(v) ~ v^-k (1 + (5/v)^1.2) on [edges[0], edges[-1]].

    A power law with a correction that dies slowly, like the core's in a driven gas.
    The bin probabilities come from a fine trapezoid rule in ln v.
    """
    probs = []
    for a, b in itertools.pairwise(edges):
        t = np.linspace(np.log(a), np.log(b), 201)
        v = np.exp(t)
        y = v ** (1 - k) * (1 + (5 / v) ** 1.2)  # density in ln v
        probs.append(np.sum((y[1:] + y[:-1]) / 2 * np.diff(t)))
    probs = np.array(probs) / np.sum(probs)
    return np.array([rng.multinomial(n, probs) for _ in range(batches)])


def test_ks_lower_edge_removes_the_bias_of_a_fixed_edge():
    # The truth is k = 2.2 (sigma = 3.2 in d = 2).  A fit from v = 1 is biased by the
    # correction (5/v)^1.2 far beyond its statistical interval (only its window
    # systematic, 0.8 wide, saves its coverage); the KS edge sits where the correction
    # is below the noise, and its interval (statistical + systematic) covers the truth.
    rng = np.random.default_rng(7)
    edges = log_edges(1, 1e4, 10)
    counts = _curved_tail_counts(rng, edges, 2.2, 20, 200000)
    fixed = batch_tail_exponent(counts, edges, 2, (1, 1e4))
    assert not fixed["sigma_ci_stat"][0] <= 3.2 <= fixed["sigma_ci_stat"][1]
    assert abs(fixed["sigma_estimate"] - 3.2) > 0.5
    lo, ks = ks_lower_edge(counts.sum(axis=0), edges, 1, 1e4)
    assert lo > 10 and ks < 0.01
    res = batch_tail_exponent(counts, edges, 2, (lo, 1e4))
    assert res["sigma_ci"][0] <= 3.2 <= res["sigma_ci"][1]
    assert abs(res["sigma_estimate"] - 3.2) < 0.05


def test_ks_lower_edge_refuses_an_empty_candidate_range():
    edges = log_edges(1, 100, 10)
    with pytest.raises(ValueError, match="no candidate lower edge"):
        ks_lower_edge(np.ones(20), edges, 50, 100)


def test_log_periodic_fit_finds_the_period_it_is_given_and_not_others():
    # Multinomial counts with bin probabilities v^-3 10^(0.25 cos(2 pi log10(v)/log10 2))
    # x width at the bin centres, on [1, 1e3]: the known period recovers the amplitude
    # 0.25 and the slope -3; a wrong period explains almost nothing.
    rng = np.random.default_rng(3)
    edges = log_edges(1, 1e3, 10)
    v = np.sqrt(edges[:-1] * edges[1:])
    per = np.log10(2)
    prob = np.diff(edges) * v**-3 * 10 ** (0.25 * np.cos(2 * np.pi * np.log10(v) / per))
    counts = rng.multinomial(10**8, prob / prob.sum())
    fit = log_periodic_fit(counts, edges, (1, 1e3), per)
    assert abs(fit["amplitude"] - 0.25) < 0.01 and fit["explained"] > 0.9
    assert abs(fit["slope"] + 3) < 0.05
    other = log_periodic_fit(counts, edges, (1, 1e3), 0.25)
    assert other["explained"] < 0.05
    with pytest.raises(ValueError, match="fewer than 5"):
        log_periodic_fit(counts, edges, (1, 2), per)
