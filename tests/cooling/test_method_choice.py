"""Asymptotic methods against exact values: the error bound holds, and it is not loose.

Reference values of 1 - phi are the exact series (cutoff.one_minus_phi, Eq. (phix-g) with
measured cancellation, 16 digits; 2^-200 needs 6,300 working digits, too slow to recompute
in every run). A live check at 2^-50 ties them to the current series.
"""

from fractions import Fraction

import mpmath
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.cooling.asymptotics import (
    SADDLE_MIN_CURVATURE,
    a_n_asymptotic,
    one_minus_phi_asymptotic,
    phi_asymptotic,
)
from cascade_theory.cooling.cutoff import one_minus_phi
from cascade_theory.core.params import ParameterError

# (k, lam, 1 - phi(2^-k)): cutoff.one_minus_phi(f"2^-{k}", lam, digits=16), the exact series
EXACT = [
    (20, "1", "1.034620546286566e-79"),
    (50, "1", "4.209368161509524e-439"),
    (100, "1", "1.381374774282103e-1655"),
    (150, "1", "2.123903419887193e-3635"),
    (200, "1", "7.003380871384889e-6375"),
    (20, "1/2", "1.548890468874137e-55"),
    (50, "1/2", "6.183812562734874e-261"),
    (100, "1/2", "1.769502758988547e-918"),
    (200, "1/2", "1.244016441026357e-3389"),
    (20, "1/10", "1.332879290398324e-80"),
    (40, "1/10", "5.438478550866756e-138"),
    (10, "1/100", "8.104528141917857e-1195"),
]


def _errors():
    rows = []
    with mpmath.workdps(30):
        for k, lam, exact in EXACT:
            res = one_minus_phi_asymptotic(Fraction(1, 2**k), lam, digits=16)
            error = abs(mpmath.mpf(exact) - res.value)
            rows.append((k, lam, error, res.bound, res))
    return rows


@pytest.fixture(scope="module")
def errors():
    return _errors()


def test_reference_values_are_the_current_exact_series():
    # the table above against a live evaluation of the exact series (0.3 s)
    assert mpmath.almosteq(
        one_minus_phi("2^-50", 1, digits=16), mpmath.mpf(EXACT[1][2]), rel_eps=1e-15
    )


def test_saddle_bound_holds_at_every_tested_x(errors):
    for k, lam, error, bound, _ in errors:
        assert error <= bound, (k, lam, error, bound)


def test_saddle_bound_ten_times_smaller_fails_somewhere(errors):
    # power: the bound is within a factor 10 of the true error at some tested x
    assert any(error > bound / 10 for _, _, error, bound, _ in errors)


def test_first_order_only_would_fail_the_bound(monkeypatch):
    # mutation: Laplace's method without its second-order term c2 must break the bound
    import cascade_theory.cooling.asymptotics as asym

    first_order = asym._laplace_corrections

    monkeypatch.setattr(asym, "_laplace_corrections", lambda F: (first_order(F)[0], 0.0))
    rows = _errors()
    assert any(error > bound for _, _, error, bound, _ in rows)


def test_saddle_is_offered_only_with_curvature():
    # at lam = 1 the mean of phi's density is y = 1; just below it F2 is small
    with pytest.raises(ParameterError, match=r"x = 0\.9"):
        one_minus_phi_asymptotic("0.9", 1)
    with pytest.raises(ParameterError, match="x = 2"):
        one_minus_phi_asymptotic(2, 1)  # beyond the mean: no real saddle
    assert SADDLE_MIN_CURVATURE >= 10


def test_tiny_x_answers_fast_with_a_small_bound():
    # acceptance of issue 16: x = 2^-1000 (153,000 working digits for the exact series)
    import time

    start = time.perf_counter()
    res = one_minus_phi_asymptotic("2^-1000", 1, digits=10)
    assert time.perf_counter() - start < 20
    assert res.relative_bound < 1e-10
    # leading order exp(-C (ln 1/x)^2), C = 1/(2 ln 2): log10 = -C (1000 ln 2)^2 / ln 10;
    # the next term, of order w ln w (w = ln 1/x), is 1.6% of it here
    with mpmath.workdps(20):
        leading = -((1000 * mpmath.ln2) ** 2) / (2 * mpmath.ln2) / mpmath.ln(10)
        assert abs(mpmath.log10(res.value) - leading) < 0.03 * abs(leading)


def test_phi_asymptotic_is_one_minus_the_tail():
    tail = one_minus_phi_asymptotic("2^-30", "0.01", digits=12)
    value = phi_asymptotic("2^-30", "0.01", digits=12)
    with mpmath.workdps(30):
        assert value.value == 1 - tail.value or abs(value.value - (1 - tail.value)) < 1e-25
        assert value.bound >= tail.bound


def _a_n_exact(n: int, lam: Fraction, dps: int) -> mpmath.mpf:
    """Eq. (an): prod_{k != n} 1/(1 - b^(n-k)), b = 2^lam, the k > n factors to 10^-dps."""
    with mpmath.workdps(dps + 10):
        b = mpmath.mpf(2) ** (mpmath.mpf(lam.numerator) / lam.denominator)
        value = mpmath.mpf(1)
        for k in range(1, n):
            value /= 1 - b ** (n - k)
        k = n + 1
        while True:
            factor = b ** (n - k)
            if factor < mpmath.mpf(10) ** (-dps - 5):
                break
            value /= 1 - factor
            k += 1
        return value


@given(st.integers(1, 120), st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(1, 5)]))
@example(1, Fraction(1))
@example(120, Fraction(1))
@example(40, Fraction(1, 5))
def test_a_n_bound_holds_and_is_sharp(n, lam):
    res = a_n_asymptotic(n, lam, digits=20)
    exact = _a_n_exact(n, lam, 40)
    with mpmath.workdps(40):
        gap = exact - res.value
        assert abs(gap) <= res.bound
        # one-sided: exact/asymptotic = prod_{k>=n} (1 - q^k) < 1
        assert abs(exact) <= abs(res.value) * (1 + mpmath.mpf(10) ** -19)
        rel = abs(gap / res.value)
        if rel > 1e-18:  # resolvable: the bound is within a factor 10 of the error
            assert rel > res.relative_bound / 10


def test_a_n_refuses_bad_input():
    with pytest.raises(ParameterError, match="n = 0"):
        a_n_asymptotic(0, 1)
    with pytest.raises(ParameterError, match="lam = 0"):
        a_n_asymptotic(5, 0)
