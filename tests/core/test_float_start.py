"""The scipy-free double-precision start: the 2F1 connection formula and the bracket solver."""

from __future__ import annotations

import math

import mpmath
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory.core.float_start import DEGENERATE_GAP, bracket_root, hyp2f1_near_one


def _mp_2f1(a: float, b: float, c: float, w: float) -> float:
    """The reference: mpmath's hyp2f1 at 40 digits (an independent implementation)."""
    with mpmath.workdps(40):
        return float(mpmath.hyp2f1(a, b, c, 1 - mpmath.mpf(w)))


@settings(max_examples=200, deadline=None)
@given(
    s=st.floats(0.5, 6.0),
    lam=st.floats(0.0, 1.0),
    d=st.floats(1.0, 50.0),
    p=st.floats(1e-6, 0.5),
)
@example(s=1.0, lam=1.0, d=3.0, p=0.5)  # hard spheres, r = 0
@example(s=2.0, lam=0.0, d=2.0, p=0.25)  # Maxwell molecules
@example(s=1.5, lam=0.5, d=1.0, p=1e-6)  # quasi-elastic: 1 - z = p^2 = 1e-12
@example(s=2.0, lam=1.0, d=3.0, p=0.5)  # m = 2 exactly: the bracket's end s = 2 in odd d
@example(s=1.0, lam=0.3, d=2.0, p=0.1)  # m = 1 exactly: the bracket's end s = 1 in even d
@example(s=1.999, lam=1.0, d=3.0, p=0.3)  # m = 2 - 5e-4, inside the degenerate gap
@example(s=1.49799998, lam=1.0, d=45.5, p=0.5)  # just outside the gap: 1.7e-10 (review)
@example(s=2.8677898, lam=0.4997, d=40.1302, p=0.5)  # near the gap: 1.2e-10 (review)
def test_matches_mpmath_on_the_exponent_equation(s, lam, d, p):
    """Eq. (main)'s 2F1(-s/2, (lam+1)/2; (d+lam)/2; 1 - p^2) against mpmath.

    Relative 1e-10 where the connection formula applies (its cancellation
    near an integer ``m = c - a - b`` grows with the size of the two terms: 2e-11 seen at
    d = 48.5, m = 24.02);
    1e-8 within DEGENERATE_GAP of an integer, where the value is extrapolated
    from shifted ``c`` (error of order the square of the 1e-4 consistency bound).
    """
    a, b, c, w = -s / 2, (lam + 1) / 2, (d + lam) / 2, p * p
    got = hyp2f1_near_one(a, b, c, w)
    m = c - a - b
    gap = abs(m - round(m))
    if math.isnan(got):  # refused only where the extrapolation is not consistent
        assert gap < DEGENERATE_GAP
        return
    # just outside the gap the two connection terms still cancel: 1.7e-10 seen at
    # d = 45.5, m = 1e-3 + 23 (eps times terms of size 1/gap, times the gamma factors)
    rel = 1e-8 if gap < DEGENERATE_GAP else 5e-10 if gap < 3 * DEGENERATE_GAP else 1e-10
    assert got == pytest.approx(_mp_2f1(a, b, c, w), rel=rel, abs=1e-14)


def test_closed_form_a1_b1():
    """2F1(1, 1; 2; z) = -ln(1 - z)/z (DLMF 15.4.2): m = 0, the degenerate case.

    At w = 1/4 the extrapolation in c is consistent and accurate; at w = 1e-9 the
    function varies in c like w^(c-2) = exp(-20.7 (c-2)), too fast for the shift: NaN.
    """
    assert hyp2f1_near_one(1.0, 1.0, 2.0, 0.25) == pytest.approx(-math.log(0.25) / 0.75, rel=1e-8)
    assert math.isnan(hyp2f1_near_one(1.0, 1.0, 2.0, 1e-9))


def test_terminating_series():
    """a = -1: 2F1(-1, b; c; z) = 1 - b z / c exactly (the series stops), m = c - b + 1."""
    for b, c, w in ((1.0, 2.0, 0.25), (0.75, 1.75, 0.1), (1.0, 2.6, 0.2)):
        want = 1 - b * (1 - w) / c
        rel = 1e-8 if abs(c - b + 1 - round(c - b + 1)) < DEGENERATE_GAP else 1e-12
        assert hyp2f1_near_one(-1.0, b, c, w) == pytest.approx(want, rel=rel)


def test_gauss_sum_at_z_one():
    """w = 0 is Gauss's sum G(c) G(c-a-b) / (G(c-a) G(c-b)) (DLMF 15.4.20) when c - a - b > 0."""
    a, b, c = -0.75, 1.0, 2.0
    want = math.gamma(c) * math.gamma(c - a - b) / (math.gamma(c - a) * math.gamma(c - b))
    assert hyp2f1_near_one(a, b, c, 0.0) == pytest.approx(want, rel=1e-14)
    assert math.isnan(hyp2f1_near_one(2.0, 1.0, 2.5, 0.0))  # c - a - b < 0: diverges at z = 1


@pytest.mark.parametrize("w", [-1e-3, 0.3, 1.0])
def test_outside_the_range_is_refused(w):
    with pytest.raises(ValueError, match="outside"):
        hyp2f1_near_one(-0.5, 1.0, 2.0, w)


def test_bracket_root_cases():
    """Roots with known values; an endpoint root; a non-finite function gives None."""
    assert bracket_root(lambda s: 1.5 - s, 1.0, 2.0) == pytest.approx(1.5, abs=1e-15)
    cube = bracket_root(lambda s: 2.0 - s**3, 1.0, 2.0)
    assert cube == pytest.approx(2.0 ** (1 / 3), rel=4e-16)  # closed form
    assert bracket_root(lambda s: 1.0 - s, 1.0, 2.0) == 1.0  # root at the left end
    assert bracket_root(lambda s: -s, 1.0, 2.0) == 1.0  # no sign change: the nearer end
    assert bracket_root(lambda s: math.nan, 1.0, 2.0) is None


@settings(max_examples=100, deadline=None)
@given(root=st.floats(1.0, 2.0), k=st.integers(1, 9))
@example(root=1.0 + 2**-40, k=9)  # a flat odd-power root next to the left end
def test_bracket_root_finds_odd_power_roots(root, k):
    """G(s) = (root - s)^(2k-1) (flat for large k; false position alone stalls there)."""
    n = 2 * k - 1
    found = bracket_root(lambda s: (root - s) ** n, 1.0, 2.0)
    # G below the double-precision threshold within |s - root| <= 1e-300^(1/n): accept that set.
    assert abs(found - root) <= max(8e-16, (1e-300) ** (1 / n) * 2)


def test_large_c_is_refused_not_garbage():
    """For large c the gamma ratios' rounding (eps times c ln c) swamps F - 1 ~ ab/c: the
    value must be NaN (the caller's mpmath fallback), never a finite wrong number.
    Reference: mpmath at 40 digits; d = 1e14, p = 1e-8 once gave F = 2.117 for 1.0000."""
    for d, p in ((1e3, 0.5), (1e8, 1e-5), (1e12, 1e-7), (1e14, 1e-8)):
        a, b, c, w = -0.75, 1.0, (d + 1) / 2, p * p
        got = hyp2f1_near_one(a, b, c, w)
        want = _mp_2f1(a, b, c, w)
        assert math.isnan(got) or abs(got - want) <= 1e-7 * abs(want - 1)


@pytest.mark.parametrize(
    "d, lam, r",
    [
        (2, 1, 0),  # the bracket end s = 1 is degenerate in even d
        (3, 1, 0),  # s = 2 is degenerate in odd d
        (3, "1/2", "0.9"),
        (5, 0, "0.5"),
        (40, "0.3", "0.2"),
        (1000, 1, "0.99"),
        (10**6, 1, "0.99999"),
        (10**8, 1, "0.99998"),  # once a wrong start 1.99921 (true 1.999998), slope 3e4x steep
        (10**12, "1/2", "0.9999999"),
    ],
)
def test_float_root_matches_the_mpmath_root(d, lam, r):
    """The double-precision start: root and slope of G against sigma (30 digits) and a
    40-digit central difference of G (mpmath), independent of the float code."""
    from cascade_theory import sigma
    from cascade_theory.core.params import Params, exact
    from cascade_theory.driven.exponent import Equation

    P = Params(exact(d, "d"), exact(lam, "lam"), exact(r, "r"))
    eq = Equation(P)
    root, slope = eq.float_root()
    with mpmath.workdps(40):
        shift = P.d + P.lam
        want = sigma(P, None, None, digits=30) - mpmath.mpf(shift.numerator) / shift.denominator
        h = mpmath.mpf(10) ** -12  # central difference at 40 digits: error ~ h^2, 1e-24
        dG = (eq.mp(want + h, 40) - eq.mp(want - h, 40)) / (2 * h)
    assert abs(root - float(want)) <= 1e-9 * float(want)
    assert slope == pytest.approx(float(dG), rel=1e-4)


def test_bracket_root_g_tol_stops_at_the_first_small_value():
    """``g_tol``: the first |G(s)| <= g_tol ends the search (a simple root, G known to ~1e-15)."""
    seen = []

    def G(s):
        seen.append(s)
        return s**-6 - 1.8**-6  # convex: false position comes from one side

    root = bracket_root(G, 1.0, 2.0, g_tol=1e-13)
    assert abs(G(root)) <= 1e-13 and all(abs(G(s)) > 1e-13 for s in seen[:-2])
    assert abs(root - 1.8) <= 1e-13 / (6 * 1.8**-7) * 1.01  # |G'(1.8)| = 6 / 1.8^7
