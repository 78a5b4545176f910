"""sigma_enclosure for 1e16 <= d <= MAX_D: the 2F1 series with a proved tail, against sigma."""

import flint
import mpmath
import pytest

from cascade_theory.core.precision import VerificationError, arb_workdps
from cascade_theory.driven.exponent import SERIES_D, hyp2f1_minus_one_arb, sigma, sigma_enclosure


@pytest.mark.parametrize(
    ("d", "digits"), [("1e16", 30), ("1e16", 200), ("1e20", 30), ("1e100", 120), ("1e400", 420)]
)
def test_huge_d_enclosure_contains_sigma(d, digits):
    enc = sigma_enclosure(d, 1, 0, digits=digits)
    assert "2F1 summed" in enc.method and enc.rel_width <= mpmath.mpf(10) ** -digits
    assert enc.contains(sigma(d, 1, 0, digits=digits + 10))  # the solver, Eq. (main) via mpmath


def test_huge_d_enclosure_where_the_bounds_suffice_is_unchanged():
    enc = sigma_enclosure("1e100", 1, 0, digits=30)  # d + 1 + lam <= sigma <= d + 2 + lam
    assert "bounds" in enc.method


def test_huge_d_enclosure_at_other_lam_r_lies_within_sec_v_bounds():
    d = 10**20
    enc = sigma_enclosure(str(d), "0.5", "0.3", digits=60)
    assert enc.rel_width <= mpmath.mpf(10) ** -60
    with mpmath.workdps(80):
        dd = mpmath.mpf(d)
        assert dd + 1.5 <= enc.lower and enc.upper <= dd + 2.5  # Sec. V: d+1+lam..d+2+lam
    assert SERIES_D == 10**16


@pytest.mark.parametrize(
    ("a", "b", "c", "z"), [("-0.9", "0.75", "50", "0.6"), ("-1.7", "1", "3", "0.95")]
)
def test_series_ball_contains_mpmath_2f1(a, b, c, z):
    with arb_workdps(60):
        ball = hyp2f1_minus_one_arb(*(flint.arb(x) for x in (a, b, c, z)))
        assert ball.rad() < flint.arb(10) ** -55
        with mpmath.workdps(80):
            ref = mpmath.hyp2f1(*(mpmath.mpf(x) for x in (a, b, c, z))) - 1  # independent
            assert ball.contains(flint.arb(mpmath.nstr(ref, 75)))


def test_series_polynomial_case():
    # 2F1(-1, b; c; z) = 1 - b z / c exactly: the tail after one term is zero
    with arb_workdps(40):
        ball = hyp2f1_minus_one_arb(flint.arb(-1), flint.arb("0.5"), flint.arb(4), flint.arb("0.5"))
        assert ball.contains(flint.arb(-1) / 16) and ball.rad() < flint.arb(10) ** -35


@pytest.mark.parametrize("a", ["0.1", "-2.5"])
def test_series_refuses_outside_its_proof(a):
    with arb_workdps(30), pytest.raises(VerificationError, match="-2 <= a <= 0"):
        hyp2f1_minus_one_arb(flint.arb(a), flint.arb(1), flint.arb(10), flint.arb("0.5"))


@pytest.mark.parametrize(("d", "lam", "r"), [("1e20", "0.5", "0.3"), ("1e16", "0", "0.5")])
def test_sigma_at_huge_d_sums_the_series_where_mpmath_does_not_converge(d, lam, r):
    # Before: mpmath's hyp2f1 raised NoConvergence here after 25-90 s.  Reference: the
    # certified enclosure (Arb, the same series with its proved tail, an independent root finder).
    value = sigma(d, lam, r, digits=40)
    enc = sigma_enclosure(d, lam, r, digits=40)
    assert enc.contains(value)
    assert enc.upper - enc.lower < 1e-17 * value
