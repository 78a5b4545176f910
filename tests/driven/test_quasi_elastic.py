from fractions import Fraction

import mpmath
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory import (
    ParameterError,
    quasi_elastic_kappa,
    sigma,
    sigma_enclosure,
    sigma_quasi_elastic,
)
from cascade_theory.core.precision import to_mpf


def test_kappa_closed_form_3d_hard_spheres():
    # c = (d + lam)/2 = 2: psi(3) - psi(2) = 1/2, so kappa = 2 (lam+1) / [2 * 1/2 + 2 * 1/2] = 2.
    assert abs(quasi_elastic_kappa(3, 1, digits=40) - 2) < mpmath.mpf(10) ** -40


def test_kappa_closed_form_2d_maxwell():
    # d = 2, lam = 0: c + 1 = 2 and (lam+3)/2 = (d+1)/2 = 3/2; psi(2) = 1 - gamma and
    # psi(3/2) = 2 - gamma - 2 ln 2, so kappa = 2 / (2 (2 ln 2 - 1)) = 1 / (2 ln 2 - 1).
    with mpmath.workdps(50):
        ref = 1 / (2 * mpmath.log(2) - 1)
    assert abs(quasi_elastic_kappa(2, 0, digits=40) - ref) < mpmath.mpf(10) ** -39


@pytest.mark.parametrize(("d", "lam"), [(2, 1), (3, 0), ("1.5", "0.5"), (10, 1), (2, 0)])
def test_remainder_is_quadratic(d, lam):
    # (sigma - leading) / (1 - r)^2 must tend to a constant: compare 1 - r = 1e-4 and 1e-5.
    ratios = []
    for e in (Fraction(1, 10**4), Fraction(1, 10**5), Fraction(1, 10**6)):
        exact = sigma(d, lam, 1 - e, digits=40)
        approx = sigma_quasi_elastic(d, lam, 1 - e, digits=40)
        with mpmath.workdps(40):
            ratios.append((exact - approx) / to_mpf(e) ** 2)
    # a constant plus O(1 - r) (or O((1-r)^(d-1)) for d < 2): successive ratios converge.
    assert abs(ratios[1] - ratios[2]) < 0.2 * abs(ratios[0] - ratios[1]) + 1e-12
    assert abs(ratios[2]) < 100


def test_kappa_diverges_as_d_to_one():
    k1 = quasi_elastic_kappa("1.001", 1, digits=20)
    k2 = quasi_elastic_kappa("1.0001", 1, digits=20)
    with mpmath.workdps(20):
        assert abs(k2 / k1 - 10) < 0.05  # kappa ~ const / (d - 1)


def test_kappa_refuses_d_one():
    with pytest.raises(ParameterError, match="diverges"):
        quasi_elastic_kappa(1, 0)


# -- issue 19 item 1: sigma near r = 1 ---------------------------------------------------
QUASI_ELASTIC_GAPS = [20, 45, 60, 100, 300]  # 1 - r = 10^-n
QUASI_ELASTIC_DIGITS = [15, 31, 60, 200]


@pytest.mark.parametrize("digits", QUASI_ELASTIC_DIGITS)
@pytest.mark.parametrize("n", QUASI_ELASTIC_GAPS)
@pytest.mark.parametrize(("d", "lam"), [(2, 1), (3, 1), (2, 0), ("1.5", "0.5")])
def test_sigma_near_elastic_regression_zero_division(d, lam, n, digits):
    # Regression: for 1 - r <= 1e-45 and digits >= 31 the first Newton step did not move
    # the double-precision start and the secant divided by x - x_prev = 0.
    # Independent check: the kappa expansion, remainder O((1 - r)^2) with a coefficient
    # below 100 (test_remainder_is_quadratic measures it at 1 - r = 1e-4 .. 1e-6).
    r = "0." + "9" * n
    value = sigma(d, lam, r, digits=digits)
    approx = sigma_quasi_elastic(d, lam, r, digits=digits)
    with mpmath.workdps(digits + 20):
        tol = mpmath.mpf(10) ** -digits * value + 100 * mpmath.mpf(10) ** (-2 * n)
        assert abs(value - approx) <= tol
        if n < digits:  # the elastic value d + 2 + lam is wrong at these digits
            elastic = to_mpf(Fraction(d) + 2 + Fraction(lam))
            assert abs(value - elastic) > 10 * mpmath.mpf(10) ** -digits * value


def test_sigma_near_elastic_exact_kappa_3d_hard_spheres():
    # kappa(3, 1) = 2 exactly (closed form, test_kappa_closed_form_3d_hard_spheres):
    # sigma = 6 - 2e-100 + O(1e-200) at 1 - r = 1e-100.
    value = sigma(3, 1, Fraction(1) - Fraction(1, 10**100), digits=150)
    with mpmath.workdps(200):
        assert abs(value - (6 - 2 * mpmath.mpf(10) ** -100)) < 6 * mpmath.mpf(10) ** -150


def test_cli_sigma_sixty_nines_certified(cli):
    # The command of issue 19 item 1 ended in a ZeroDivisionError traceback (exit 1).
    args = ["sigma", "--d", "3", "--lam", "1", "--r", "0." + "9" * 60, "--digits", "30"]
    out = cli.run(*args, "--certified")
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr
    assert "6.00000000000000000000000000000" in out.stdout  # 6 - 2e-60 to 30 digits


@pytest.mark.parametrize(
    ("d", "lam", "gap", "digits"),
    [
        (Fraction(1) + Fraction(1, 10**8), Fraction(3, 25), Fraction(9, 10**60), 9),
        (Fraction(1) + Fraction(1, 10**10), Fraction(19, 20), Fraction(2, 10**222), 5),
    ],
)
def test_near_one_dimension_and_elastic_regression_flat_root_function(d, lam, gap, digits):
    # Regression: with d -> 1 and r -> 1 together G is nearly flat (|G'| ~ 1e-9) and the
    # root failed verification at low digits. Independent check: the kappa expansion
    # (1 - r << d - 1 here, kappa ~ 1/(d - 1), remainder O((1 - r)^2) ~ 1e-100).
    value = sigma(d, lam, 1 - gap, digits=digits)
    approx = sigma_quasi_elastic(d, lam, 1 - gap, digits=digits + 20)
    with mpmath.workdps(digits + 20):
        assert abs(value - approx) <= mpmath.mpf(10) ** -digits * approx


near_one = st.integers(min_value=1, max_value=14).map(lambda k: 1 + Fraction(1, 10**k))
dims_any = st.one_of(st.fractions(min_value=1, max_value=30, max_denominator=1000), near_one)


@pytest.mark.slow
@given(
    dims_any,
    st.fractions(min_value=0, max_value=1, max_denominator=100),
    st.integers(min_value=1, max_value=400),
    st.integers(min_value=1, max_value=9),
    st.sampled_from([1, 5, 15, 31, 60, 120, 200]),
)
@example(1 + Fraction(1, 10**8), Fraction(3, 25), 60, 9, 9)
@example(Fraction(3), Fraction(1), 300, 1, 200)
@example(Fraction(2), Fraction(1), 45, 1, 31)
@example(Fraction(88, 3), Fraction(0), 19, 1, 1)
def test_near_elastic_any_point_verified_and_enclosed(d, lam, n, k, digits):
    # independent evaluations: twice the digits (secant) and an Arb enclosure (Eq. (main))
    r = 1 - Fraction(k, 10**n)
    value = sigma(d, lam, r, digits=digits)
    finer = sigma(d, lam, r, digits=digits + 15)
    with mpmath.workdps(digits + 30):
        assert abs(value - finer) <= mpmath.mpf(10) ** -digits * finer
    enc = sigma_enclosure(d, lam, r, digits=digits)
    if d == 1:
        assert enc.contains(2 + lam)  # Eq. (sigma-1d): exactly 2 + lam
    else:  # finer is itself rounded (relative 1e-(digits+15)): it may sit just past an end
        with mpmath.workdps(digits + 30):
            slack = mpmath.mpf(10) ** -(digits + 15) * finer
            assert enc.lower - slack <= finer <= enc.upper + slack
    # d = 88/3, lam = 0, 1 - r = 1e-19, digits = 1 (hypothesis): the enclosure is Sec. V's
    # bounds and sigma lies 1e-19 below the upper one, closer than finer's own rounding.
