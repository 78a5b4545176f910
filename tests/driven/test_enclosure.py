from fractions import Fraction

import flint
import mpmath
import pytest

from cascade_theory import Enclosure, sigma, sigma_certified_digits, sigma_enclosure
from cascade_theory.core.params import Params
from cascade_theory.core.precision import (
    arb_workdps,
    decimal_nearest,
    decimal_outward,
    mpf_fraction,
    to_arb,
)
from cascade_theory.driven.exponent import Equation


@pytest.mark.parametrize(
    ("d", "lam", "r"),
    [
        (3, 1, Fraction(1) - Fraction(1, 10**30)),  # c - a - b = (d - 1 + s)/2 within 1e-30 of 2
        (2, 0, Fraction(1) - Fraction(1, 10**25)),
        ("1.00000001", 1, 0),
        (1000, "0.5", "0.3"),
    ],
)
def test_hard_corners_certified(d, lam, r):
    enc = sigma_enclosure(d, lam, r, digits=30)
    assert enc.rel_width <= 1e-30
    assert enc.contains(sigma(d, lam, r, digits=45))


def test_enclosure_signs_are_proven_independently():
    # Re-prove the sign change from the returned endpoints with Arb, outside the routine.
    P = Params(2, 1, 0)
    enc = sigma_enclosure(P, None, None, digits=40)
    eq = Equation(P)
    with arb_workdps(80):
        lo = eq.arb(to_arb(enc.lower) - 3)
        hi = eq.arb(to_arb(enc.upper) - 3)
        assert lo > 0 and hi < 0


def test_arb_vs_mpmath_high_precision():
    enc = sigma_enclosure(3, 0, "0.5", digits=300)
    assert enc.contains(sigma(3, 0, "0.5", digits=310))
    assert enc.rel_width <= mpmath.mpf(10) ** -300


def test_arb_precision_restored():
    before = flint.ctx.prec
    sigma_enclosure(2, 1, "0.9", digits=100)
    assert flint.ctx.prec == before


def test_decimal_outward_encloses():
    enc = sigma_enclosure(2, 1, 0, digits=20)
    lo = Fraction(decimal_outward(enc.lower, 25, "down"))
    hi = Fraction(decimal_outward(enc.upper, 25, "up"))
    assert lo <= Fraction(*enc.lower.man_exp[:1]) * Fraction(2) ** enc.lower.man_exp[1]
    assert hi >= Fraction(*enc.upper.man_exp[:1]) * Fraction(2) ** enc.upper.man_exp[1]


def test_str():
    assert str(sigma_enclosure(1, 0, 0, digits=5)) == "[2.0, 2.0]"


# -- issue 19 item 2: certified digits (Ziv's strategy) ------------------------------------
TABLE_POINTS = [
    (d, lam, r)
    for d in (2, 3)
    for lam in ("0", "0.5", "1")
    for r in ("0", "0.25", "0.5", "0.75", "0.9")
]


def test_certified_table_keeps_every_digit_regression():
    # Regression: `table --d 2,3 --lam 0,0.5,1 --r 0,0.25,0.5,0.75,0.9 --digits 15 --certified`
    # printed 14 digits in 14 of 30 cells: an enclosure of width 1e-15 straddled a boundary.
    straddled = 0
    for d, lam, r in TABLE_POINTS:
        text, enc = sigma_certified_digits(d, lam, r, digits=15)
        assert len(text.replace(".", "")) == 15  # sigma > 1: 15 digits, trailing zeros kept
        assert enc.rounded(15) == text
        # independent value: the secant solver at 40 digits, rounded exactly (Decimal)
        reference = sigma(d, lam, r, digits=40)
        assert decimal_nearest(reference, 15) == text
        assert enc.contains(reference)
        straddled += sigma_enclosure(d, lam, r, digits=15).rounded(15) is None
    assert straddled > 0  # the grid does contain the cases the issue found


def test_certified_digits_paper_values():
    # Sec. V of the paper: 5.23365 (3D hard spheres) and 3.19520 (2D Maxwell), r = 0.
    assert sigma_certified_digits(3, 1, 0, digits=6)[0] == "5.23365"
    assert sigma_certified_digits(2, 0, 0, digits=6)[0] == "3.19520"  # trailing zero kept


def test_certified_digits_one_dimension_exact():
    # Eq. (sigma-1d): sigma = 2 + lam exactly; 7/3 to 5 digits is 2.3333 (closed form).
    assert sigma_certified_digits(1, Fraction(1, 3), "0.5", digits=5)[0] == "2.3333"
    assert sigma_certified_digits(1, "0.5", 0, digits=3)[0] == "2.50"


def test_certified_digits_near_elastic():
    # 6 - 2e-60 (kappa(3, 1) = 2, closed form) rounds to 6.000... at 30 digits.
    text, _ = sigma_certified_digits(3, 1, "0." + "9" * 60, digits=30)
    assert text == "6." + "0" * 29


def test_enclosure_midpoint_width_and_digits():
    lo, hi = mpmath.mpf("3.1952021330157"), mpmath.mpf("3.19520213301586")
    enc = Enclosure(lo, hi, 14, "example")
    exact_lo, exact_hi = mpf_fraction(lo), mpf_fraction(hi)
    assert mpf_fraction(enc.midpoint) == (exact_lo + exact_hi) / 2  # exact arithmetic
    assert mpf_fraction(enc.width) == exact_hi - exact_lo
    assert enc.rounded(13) == "3.195202133016" and enc.rounded(14) is None
    assert enc.certified_digits == "3.195202133016"
    proved = sigma_enclosure(2, 0, 0, digits=20)
    assert proved.certified_digits.startswith("3.1952021330157")
    assert len(proved.certified_digits) >= 20  # at least 19 significant digits proved


def test_decimal_nearest_rounds_exactly():
    # Half to even on the exact rational value (Decimal arithmetic as the reference).
    assert decimal_nearest(Fraction(125, 100), 2) == "1.2"
    assert decimal_nearest(Fraction(135, 100), 2) == "1.4"
    assert decimal_nearest(Fraction(1250001, 1000000), 2) == "1.3"
    assert decimal_nearest(mpmath.mpf(0.1), 20) == "0.10000000000000000555"  # binary 0.1
    assert decimal_nearest(Fraction(999999, 1000), 3) == "1000"  # rounds up a decade
