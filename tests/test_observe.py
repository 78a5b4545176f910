import numpy as np
import pytest

from cascade_theory.sim.observe import (
    _bin_probabilities,
    batch_tail_exponent,
    density,
    log_edges,
    lorentzian_fit,
    power_law_mle,
)


def test_mle_recovers_exact_binned_power_law():
    edges = np.logspace(0, 3, 31)
    for k in (0.5, 1.0, 2.0, 3.7):
        assert power_law_mle(1e7 * _bin_probabilities(k, edges), edges) == pytest.approx(
            k, abs=1e-6
        )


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
