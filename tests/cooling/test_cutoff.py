from fractions import Fraction

import mpmath
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.cooling.cutoff import (
    a_n,
    cutoff_series,
    dphi,
    g,
    h,
    one_minus_phi,
    parse_x,
    phi,
    qq_infinity,
)
from cascade_theory.core.params import ParameterError
from cascade_theory.core.precision import to_mpf

LAMS = [Fraction(1), Fraction(1, 2), Fraction(1, 4)]


def direct_qq(lam, dps):
    """(q; q)_oo by its defining product, independent of the modular transformation."""
    with mpmath.workdps(dps + 10):
        q = mpmath.mpf(2) ** (-mpmath.mpf(lam.numerator) / lam.denominator)
        total, k = mpmath.mpf(0), 1
        while True:
            term = q**k
            if term < mpmath.mpf(10) ** (-dps - 10):
                return mpmath.exp(total)
            total += mpmath.log1p(-term)
            k += 1


def defining_a_n(n, lam, dps):
    """Eq. (an-g) as printed: prod_{k != n} 1/(1 - 2^(lam (n - k))), truncated."""
    with mpmath.workdps(dps + 10):
        b = mpmath.mpf(2) ** (mpmath.mpf(lam.numerator) / lam.denominator)
        prod = mpmath.mpf(1)
        k = 1
        while True:
            if k != n:
                factor = 1 - b ** (n - k)
                prod *= factor
                if k > n and abs(factor - 1) < mpmath.mpf(10) ** (-dps - 10):
                    return 1 / prod
            k += 1


def lam_of(x):
    return mpmath.mpf(x.numerator) / x.denominator


# -- coefficients and products -----------------------------------------------------
@pytest.mark.parametrize("lam", [*LAMS, Fraction(1, 100)])
def test_qq_infinity_modular_equals_direct_product(lam):
    assert mpmath.almosteq(qq_infinity(lam, digits=30), direct_qq(lam, 30), rel_eps=1e-28)


def test_qq_infinity_against_mpmath_qp():
    with mpmath.workdps(30):
        assert mpmath.almosteq(qq_infinity(1, digits=25), mpmath.qp(mpmath.mpf(1) / 2), 1e-24)


@pytest.mark.parametrize("lam", LAMS)
@pytest.mark.parametrize("n", [1, 2, 3, 7, 12])
def test_a_n_against_the_printed_product(n, lam):
    assert mpmath.almosteq(a_n(n, lam, digits=30), defining_a_n(n, lam, 30), rel_eps=1e-28)


def test_a1_printed_value():
    # Sec. VII: a_1 = 3.46275 (lam = 1); a_1 = 1/(1/2; 1/2)_oo.
    value = a_n(1, 1, digits=20)
    assert mpmath.nstr(value, 6) == "3.46275"
    with mpmath.workdps(25):
        assert mpmath.almosteq(value, 1 / mpmath.qp(mpmath.mpf(1) / 2), 1e-19)


def test_a_n_small_lam_is_huge_and_fast_path_agrees():
    value = a_n(1, "0.01", digits=20)
    assert value > mpmath.mpf(10) ** 100
    with mpmath.workdps(30):
        assert mpmath.almosteq(value, 1 / direct_qq(Fraction(1, 100), 25), rel_eps=1e-18)
    assert a_n(500, "0.01", digits=20) != 0
    assert mpmath.sign(a_n(500, "0.01", digits=15)) == -1  # (-1)^(n-1)


@pytest.mark.parametrize("lam", [Fraction(1), Fraction(1, 2)])
def test_sum_of_a_n_is_phi0(lam):
    # phi(0) = 1 (boundary condition of Eq. (scaling-eq)) = sum a_n
    with mpmath.workdps(45):
        total = sum(a_n(n, lam, digits=40) for n in range(1, 80))
        assert abs(total - 1) < mpmath.mpf(10) ** -38
    assert phi(0, lam) == 1 and one_minus_phi(0, lam) == 0 and dphi(0, lam) == 0


# -- g and h ------------------------------------------------------------------------
@pytest.mark.parametrize("s", [Fraction(1, 10), 1, 7, 1000])
def test_g_against_qpochhammer(s):
    # g(s) = 1/(-s/2; 1/2)_oo for lam = 1
    with mpmath.workdps(30):
        ref = 1 / mpmath.qp(
            -mpmath.mpf(s.numerator if isinstance(s, Fraction) else s)
            / (s.denominator if isinstance(s, Fraction) else 1)
            / 2,
            mpmath.mpf(1) / 2,
        )
        assert mpmath.almosteq(g(s, 1, digits=25), ref, rel_eps=1e-23)


@pytest.mark.slow
@pytest.mark.parametrize("lam", [Fraction(1), Fraction(1, 2)])
def test_h_zero_is_the_normalisation(lam):
    # int_0^oo phi dy = 1/(b - 1): integrate Eq. (phix-eq) in y; quadrature of phi
    b = 2 ** float(lam)
    with mpmath.workdps(15):
        quad = mpmath.quad(lambda y: phi(y ** (1 / lam_of(lam)), lam, digits=15), [0, 1, 4, 20])
        quad += mpmath.quad(lambda y: phi(y ** (1 / lam_of(lam)), lam, digits=15), [20, 80])
    assert abs(quad - 1 / (b - 1)) < 1e-12
    with mpmath.workdps(30):
        exact_b = mpmath.mpf(2) ** lam_of(lam)
        assert abs(h(0, lam, digits=28) - 1 / (exact_b - 1)) < 1e-25
        assert abs(h("1e-20", lam, digits=20) - 1 / (exact_b - 1)) < 1e-18


@pytest.mark.slow
@pytest.mark.parametrize(("s", "lam"), [(Fraction(1, 2), Fraction(1)), (3, Fraction(1, 2))])
def test_h_is_the_laplace_transform_of_phi(s, lam):
    with mpmath.workdps(15):
        sv = mpmath.mpf(s.numerator if isinstance(s, Fraction) else s) / (
            s.denominator if isinstance(s, Fraction) else 1
        )
        quad = mpmath.quad(
            lambda y: mpmath.exp(-sv * y) * phi(y ** (1 / lam_of(lam)), lam, digits=15),
            [0, 1, 4, 20, 80],
        )
    assert abs(quad - h(s, lam, digits=15)) < 1e-12


@pytest.mark.parametrize("lam", [Fraction(1), Fraction(1, 2)])
@pytest.mark.parametrize("n", [1, 2, 5])
def test_residues_of_h_are_a_n(n, lam):
    # (s + b^n) h(s) at s = -b^n + eps with g as the direct product (independent of a_n)
    with mpmath.workdps(60):
        b = mpmath.mpf(2) ** lam_of(lam)
        eps = mpmath.mpf(10) ** -30
        s = -(b**n) + eps
        prod, k = mpmath.mpf(1), 1
        while True:
            term = s / b**k
            prod *= 1 + term
            if abs(term) < mpmath.mpf(10) ** -70:
                break
            k += 1
        residue = eps * (1 - 1 / prod) / s
        assert mpmath.almosteq(residue, a_n(n, lam, digits=40), rel_eps=1e-25)


# -- phi, 1 - phi, dphi --------------------------------------------------------------
@pytest.mark.slow
@given(st.integers(-60, 6), st.sampled_from(LAMS))
@example(-60, Fraction(1))
@example(6, Fraction(1))
@example(0, Fraction(1, 4))
def test_functional_equation(k, lam):
    # phi'(y) = b [phi(b y) - phi(y)] (Eq. (phix-eq) for general lam) in x: with y = x^lam,
    # dphi/dx x^(1-lam) / lam = b [phi(2x) - phi(x)] = b [(1 - phi(x)) - (1 - phi(2x))].
    x = Fraction(2) ** k
    with mpmath.workdps(40):
        lhs = dphi(x, lam, digits=20) * to_mpf(x) ** (1 - lam_of(lam)) / lam_of(lam)
        b = mpmath.mpf(2) ** lam_of(lam)
        if k < 0:
            rhs = b * (one_minus_phi(x, lam, digits=20) - one_minus_phi(2 * x, lam, digits=20))
        else:
            rhs = b * (phi(2 * x, lam, digits=20) - phi(x, lam, digits=20))
        assert abs(lhs - rhs) <= abs(rhs) * mpmath.mpf(10) ** -17


def test_one_minus_phi_at_two_to_minus_100():
    # Issue 4: of order 1e-1655 at x = 2^-100, lam = 1.
    low = one_minus_phi("2^-100", 1, digits=15)
    high = one_minus_phi("2^-100", 1, digits=40)
    assert mpmath.mpf(10) ** -1656 < low < mpmath.mpf(10) ** -1654
    with mpmath.workdps(45):
        assert abs(low - high) <= high * mpmath.mpf(10) ** -15


@pytest.mark.slow
@given(st.integers(-120, -5), st.sampled_from(LAMS))
@example(-120, Fraction(1))
def test_working_precision_follows_the_cancellation(k, lam):
    res = cutoff_series(Fraction(2) ** k, lam, kind="one_minus_phi", digits=15)
    need = res.depth + res.digits
    assert need <= res.working_dps <= 1.1 * need + 30


def test_large_x_no_underflow():
    value = phi(300, 1, digits=20)
    with mpmath.workdps(30):
        asym = a_n(1, 1, digits=25) * mpmath.exp(-600)  # phi ~ a_1 e^(-2x)
        assert 0 < value < mpmath.mpf(10) ** -200
        assert abs(value / asym - 1) < 1e-18
    with mpmath.workdps(30):
        # lam = 1/2: phi ~ a_1 exp(-(2x)^(1/2)); next pole is down by exp(-(b^2 - b) y) ~ 1e-36
        ref = a_n(1, "0.5", digits=25) * mpmath.exp(-mpmath.sqrt(2 * 10**4))
        assert abs(phi(10**4, "0.5", digits=15) / ref - 1) < 1e-14


@pytest.mark.slow
def test_small_lam():
    # lam = 0.01: terms ~ 1e103; the functional equation still holds
    lam = Fraction(1, 100)
    x = Fraction(10) ** 200
    with mpmath.workdps(40):
        lhs = dphi(x, lam, digits=15) * to_mpf(x) ** (1 - lam_of(lam)) / lam_of(lam)
        b = mpmath.mpf(2) ** lam_of(lam)
        rhs = b * (phi(2 * x, lam, digits=20) - phi(x, lam, digits=20))
        assert abs(lhs - rhs) <= abs(rhs) * mpmath.mpf(10) ** -12
    assert 0 < one_minus_phi("0.001", lam, digits=10) < mpmath.mpf(10) ** -1000


def test_phi_plus_one_minus_phi():
    for x in (Fraction(1, 10), 1, 3):
        with mpmath.workdps(40):
            total = phi(x, 1, digits=30) + one_minus_phi(x, 1, digits=30)
            assert abs(total - 1) < mpmath.mpf(10) ** -29


# -- refusals -----------------------------------------------------------------------------
def test_refusals():
    with pytest.raises(ParameterError, match=r"lam = 0 .*lam0_tail_exponent"):
        phi(1, 0)
    with pytest.raises(ParameterError, match="lam = 0"):
        a_n(1, 0)
    with pytest.raises(ParameterError, match="x = -1"):
        phi(-1, 1)
    with pytest.raises(ParameterError, match="n = 0"):
        a_n(0, 1)
    with pytest.raises(ParameterError, match="kind"):
        cutoff_series(1, 1, kind="psi")
    with pytest.raises(ParameterError, match="s = -3"):
        g(-3, 1)
    with pytest.raises(ParameterError, match="lam = 2"):
        phi(1, 2)
    assert parse_x("2^-100") == Fraction(1, 2**100)
    assert parse_x("10**3") == 1000
