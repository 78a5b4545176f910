import itertools
from fractions import Fraction

import mpmath
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.cooling.asymptotics import (
    g_asymptotic,
    g_constants,
    lam0_tail_exponent,
    one_minus_phi_saddle,
    small_x_fit,
    tail_ratio,
    x_at_level,
)
from cascade_theory.cooling.cutoff import g, one_minus_phi, phi
from cascade_theory.core.params import ParameterError


def test_g_constants_for_hard_spheres():
    C, _ = g_constants(1, digits=20)
    with mpmath.workdps(25):
        assert mpmath.almosteq(C, 1 / (2 * mpmath.log(2)), 1e-19)  # Sec. VII: C = (2 ln 2)^-1


@pytest.mark.parametrize("lam", [Fraction(1), Fraction(1, 2)])
def test_g_asymptote_remainder_is_one_over_s(lam):
    # Derived remainder: g/asymptote = 1 + 1/(s (1 - q)) + O(1/s^2) + oscillation
    with mpmath.workdps(30):
        q = mpmath.mpf(2) ** (-mpmath.mpf(lam.numerator) / lam.denominator)
        for s in (10**4, 10**6):
            rel = g(s, lam, digits=25) / g_asymptotic(s, lam, digits=25) - 1
            assert abs(rel * s * (1 - q) - 1) < 0.01
        assert abs(g(10**20, lam, digits=25) / g_asymptotic(10**20, lam, digits=25) - 1) < 1e-12


def test_tail_ratio_tends_to_one():
    # phi ~ a_1 e^(-2x); the second pole gives (a_2/a_1) e^(-2x) = -e^(-2x) for lam = 1
    with mpmath.workdps(30):
        for x in (10, 20):
            gap = tail_ratio(x, 1, digits=25) - 1
            assert mpmath.almosteq(gap, -mpmath.exp(-2 * x), rel_eps=1e-3)


@pytest.mark.slow
@given(st.integers(30, 120))
@example(30)
@example(120)
def test_saddle_point_form(k):
    ratio = one_minus_phi(Fraction(1, 2**k), 1, digits=10) / one_minus_phi_saddle(
        Fraction(1, 2**k), 1
    )
    assert abs(ratio - 1) < 0.2 / k  # relative error O(1 / ln(1/x))


def test_small_x_coefficient_is_c_not_c_over_4():
    fit = small_x_fit(1, ks=(20, 30, 40, 60, 80, 100), digits=10)
    assert abs(fit["A_fit"] / fit["A_derived"] - 1) < 0.01
    assert abs(fit["A_fit"] / fit["A_paper"] - 1) > 2
    local = [p["local_A"] for p in fit["points"]]
    assert all(a > b for a, b in itertools.pairwise(local))  # decreasing to C
    assert local[-1] > fit["A_derived"]


def test_lam0_tail_exponent():
    # c = 1/2, p = 1/2: (1 - 2^-sigma)/sigma = 1/2 at sigma = 1 exactly
    assert mpmath.almosteq(lam0_tail_exponent("0.5", digits=20), 1, 1e-19)
    value = lam0_tail_exponent("0.3", "0.2", digits=25)
    with mpmath.workdps(30):
        resid = mpmath.mpf("0.3") * value - 1 + mpmath.mpf("0.2") ** (value + 1)
        resid += mpmath.mpf("0.8") ** (value + 1)
        assert abs(resid) < 1e-24
    with pytest.raises(ParameterError, match=r"c = 0\.7"):
        lam0_tail_exponent("0.7")  # above ln 2
    with pytest.raises(ParameterError, match="p = 1"):
        lam0_tail_exponent("0.3", 1)


def test_x_at_level():
    x = x_at_level(0.5, 1, digits=10)
    assert abs(phi(x, 1, digits=12) - mpmath.mpf("0.5")) < 1e-8
    with pytest.raises(ParameterError, match="level"):
        x_at_level(1.5, 1)


@pytest.mark.parametrize(("level", "lam"), [(0.999, 1), (0.1, Fraction(1, 4)), (0.5, 1)])
def test_x_at_level_brackets_the_level_to_its_digits(level, lam):
    # phi - level changes sign across x (1 -+ 10^-digits), phi evaluated at 30 digits (a
    # second precision); 0.999 is where phi is flat and the root worst conditioned.
    digits = 10
    x = x_at_level(level, lam, digits=digits)
    step = mpmath.mpf(10) ** -digits
    with mpmath.workdps(40):
        assert phi(x * (1 - step), lam, digits=30) > level > phi(x * (1 + step), lam, digits=30)
