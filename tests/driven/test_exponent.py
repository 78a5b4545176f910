from decimal import Decimal
from fractions import Fraction

import flint
import mpmath
import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory import (
    ParameterError,
    root_function,
    sigma,
    sigma_bounds,
    sigma_enclosure,
)
from cascade_theory.core.precision import to_mpf
from cascade_theory.driven.exponent import root_function_quad


def g_elementary_3d_hard_spheres(s, p):
    """G(s) for d = 3, lam = 1 in elementary functions (independent of 2F1).

    With b = 1, c = 2: 2F1(-s/2, 1; 2; z) = [1 - (1 - z)^(s/2 + 1)] / ((s/2 + 1) z)
    and R(s) = Gamma((s+2)/2) Gamma(2) / Gamma((s+4)/2) = 2/(s + 2) (Eq. (main)).
    """
    q = 1 - p
    return 2 * q**s / (s + 2) + 2 * (1 - p ** (s + 2)) / ((s + 2) * (1 - p**2)) - 1


def sigma_3d_hs_reference(r, dps):
    with mpmath.workdps(dps):
        p = (1 - mpmath.mpf(Fraction(r).numerator) / Fraction(r).denominator) / 2
        return 4 + mpmath.findroot(lambda s: g_elementary_3d_hard_spheres(s, p), 1.5)


# -- printed values of Sec. V (those the ledger finds correct) ---------------
@pytest.mark.parametrize(
    ("d", "lam", "printed"),
    [(3, 1, "5.23365"), (2, 0, "3.19520"), (3, 0, "4.28807")],  # Sec. V of the paper
)
def test_paper_inelastic_values(d, lam, printed):
    value = sigma(d, lam, 0, digits=20)
    assert abs(value - mpmath.mpf(printed)) <= 0.5e-5


def test_hard_spheres_2d_paper_misprint():
    # Sec. V prints 4.1922; Sec. VI quotes 4.15. The root is 4.1492...
    value = sigma(2, 1, 0, digits=20)
    assert abs(value - mpmath.mpf("4.15")) <= 0.005
    assert abs(value - mpmath.mpf("4.1922")) > 0.04


@pytest.mark.parametrize("r", ["0", "0.5", "0.9", "0.99"])
def test_3d_hard_spheres_against_elementary_form(r):
    ref = sigma_3d_hs_reference(r, 60)  # elementary closed form, mpmath.findroot at 60 digits
    value = sigma(3, 1, r, digits=50)
    with mpmath.workdps(60):
        assert abs(value - ref) < mpmath.mpf(10) ** -49 * ref


# -- one dimension, Eq. (sigma-1d) --------------------------------------------
@pytest.mark.parametrize("lam", [0, "0.3", "0.5", 1])
@pytest.mark.parametrize("r", [0, "0.5", "0.999"])
def test_one_dimension_exact(lam, r):
    # Eq. (sigma-1d): sigma = 2 + lam for every r.
    lam = Fraction(lam)
    value = sigma(1, lam, r, digits=40)
    with mpmath.workdps(60):
        exact = 2 + mpmath.mpf(lam.numerator) / lam.denominator
        assert abs(value - exact) < mpmath.mpf(10) ** -42
    enc = sigma_enclosure(1, lam, r, digits=40)
    assert enc.contains(2 + lam) and enc.rel_width <= 1e-40


def test_d_to_one_limit_is_continuous_at_fixed_r():
    # d - 1 = 1e-8: sigma tends to 2 + lam (Eq. (sigma-1d)) linearly in d - 1.
    a = sigma("1.00000001", 1, "0.5", digits=30)
    b = sigma("1.00000002", 1, "0.5", digits=30)
    assert 0 < a - 3 < 1e-6
    with mpmath.workdps(30):
        assert abs((b - 3) / (a - 3) - 2) < 1e-6


# -- the two forms of the equation --------------------------------------------
@pytest.mark.parametrize(
    ("d", "lam", "r", "s"),
    [
        (2, 1, 0, "1.3"),
        (3, 0, "0.5", "1.7"),
        ("2.5", "0.3", "0.7", "1.1"),
        ("1.2", 1, "0.2", "1.9"),
        (7, "0.5", "0.9", "1.5"),
    ],
)
def test_root_function_quadrature_matches_2f1(d, lam, r, s):
    # Eq. (root) by quadrature vs Eq. (main) with 2F1 (Euler's integral).
    with mpmath.workdps(40):
        sig = mpmath.mpf(s) + to_mpf(Fraction(d) + Fraction(lam))
    g_quad = root_function_quad(sig, d, lam, r, digits=20)
    g_main = root_function(sig, d, lam, r, digits=20)
    assert abs(g_quad - g_main) < 1e-18


@pytest.mark.slow
def test_root_by_quadrature_matches_sigma():
    value = sigma("2.5", "0.5", "0.3", digits=20)
    with mpmath.workdps(20):
        ref = mpmath.findroot(
            lambda x: root_function_quad(x, "2.5", "0.5", "0.3", digits=18), value + 0.001
        )
    assert abs(value - ref) < 1e-15


def test_root_function_signs_at_bounds():
    # Sec. IV B / V: G > 0 at s = 1 and G < 0 at s = 2 (signs of M_s, proved in symbolic)
    for d, lam, r in [(2, 1, 0), (3, 0, "0.9"), (10, "0.5", "0.5")]:
        lo, hi = sigma_bounds(d, lam)
        assert root_function(to_mpf(lo), d, lam, r, digits=20) > 0
        assert root_function(to_mpf(hi), d, lam, r, digits=20) < 0


# -- hard corners ---------------------------------------------------------------
def test_quasi_elastic_corner_1e_30():
    # sigma = d + 2 + lam - kappa (1 - r) + O((1 - r)^2) with kappa(3, 1) = 2 exactly:
    # c = 2, psi(3) - psi(2) = 1/2, so kappa = 4 / (2 * 1/2 + 2 * 1/2) = 2 (closed form).
    r = Fraction(1) - Fraction(1, 10**30)
    value = sigma(3, 1, r, digits=56)
    with mpmath.workdps(80):
        expected = 6 - 2 * mpmath.mpf(10) ** -30  # remainder O(1e-60)
        assert abs(value - expected) < 6 * mpmath.mpf(10) ** -56


def test_quasi_elastic_corner_not_rounded_to_elastic():
    # Regression: with z = 1 - p^2 rounded to 1, hyp2f1 returns the elastic value and
    # sigma comes out as exactly d + 2 + lam. The precision must resolve 1 - z.
    value = sigma(2, 0, "0.9999999999999999999999999", digits=30)
    gap = 4 - value
    assert 0 < gap < 1e-23


def test_large_d():
    # reference: the bounds d + 1 + lam < sigma < d + 2 + lam (Sec. V) and the Arb proof
    value = sigma(1000, 1, 0, digits=30)
    lo, hi = sigma_bounds(1000, 1)
    assert to_mpf(lo) < value < to_mpf(hi)
    enc = sigma_enclosure(1000, 1, 0, digits=30)
    assert enc.contains(value)


def test_large_d_against_elementary_odd_d():
    # For d = 3, lam = 1 the elementary form holds; for large d the 2F1 vs quadrature
    # check at d = 40 (quadrature split near mu ~ 1/d).
    sig = mpmath.mpf("41.7") + 1
    assert (
        abs(root_function_quad(sig, 40, 1, 0, digits=15) - root_function(sig, 40, 1, 0, digits=15))
        < 1e-13
    )


@pytest.mark.parametrize("lam", [0, 1])
def test_lam_edges(lam):
    # reference: the bounds of Sec. V at the edges lam = 0 (Maxwell), lam = 1 (hard spheres)
    v = sigma(2, lam, "0.5", digits=25)
    lo, hi = sigma_bounds(2, lam)
    assert to_mpf(lo) < v < to_mpf(hi)


def test_non_integer_d():
    # independent method: the Arb sign change of Eq. (main) must contain the secant root
    v = sigma("2.718281828", "0.5", "0.5", digits=30)
    assert sigma_enclosure("2.718281828", "0.5", "0.5", digits=30).contains(v)


@pytest.mark.parametrize("digits", [5, 15, 50, 200, 2000])
def test_digits_range_against_higher_precision(digits):
    value = sigma(3, 1, "0.5", digits=digits)
    ref = sigma_3d_hs_reference("0.5", digits + 20)  # elementary form, independent
    with mpmath.workdps(digits + 20):
        assert abs(value - ref) <= mpmath.mpf(10) ** -digits * ref


def test_sigma_restores_global_precision():
    mpmath.mp.dps = 15
    sigma(2, 1, 0, digits=100)
    sigma_enclosure(2, 1, 0, digits=50)
    assert mpmath.mp.dps == 15 and flint.ctx.prec == 53


def test_bad_input():
    with pytest.raises(ParameterError, match="r"):
        sigma(2, 1, 1)
    with pytest.raises(ParameterError, match="digits"):
        sigma(2, 1, 0, digits=0)
    with pytest.raises(ParameterError, match="lam"):
        sigma_bounds(2, 2)


# -- property tests -------------------------------------------------------------
dims = st.fractions(min_value=1, max_value=30, max_denominator=1000)
lams = st.fractions(min_value=0, max_value=1, max_denominator=1000)
rs = st.fractions(min_value=0, max_value=Fraction(999, 1000), max_denominator=1000)


@given(dims, lams, rs)
@example(Fraction(1), Fraction(0), Fraction(0))
@example(Fraction(1), Fraction(1), Fraction(999, 1000))
@example(Fraction(30), Fraction(1), Fraction(0))
@example(Fraction(1001, 1000), Fraction(1, 2), Fraction(999, 1000))
def test_bounds_and_enclosure(d, lam, r):
    value = sigma(d, lam, r, digits=15)
    lo, hi = sigma_bounds(d, lam)
    man, exp = value.man_exp
    value_exact = Fraction(int(man)) * Fraction(2) ** int(exp)
    slack = Fraction(1, 10**15) * hi  # sigma carries 15 correct digits
    assert lo - slack <= value_exact <= hi + slack
    enc = sigma_enclosure(d, lam, r, digits=15)
    with mpmath.workdps(40):
        assert enc.lower <= enc.upper
        assert enc.rel_width <= mpmath.mpf(10) ** -15
        exact_ish = sigma(d, lam, r, digits=30)
        if d == 1:
            assert enc.contains(2 + lam)
        else:
            assert enc.contains(exact_ish)


@given(dims, lams, rs, st.fractions(min_value=Fraction(1, 100), max_value=1, max_denominator=100))
@example(Fraction(1), Fraction(1, 2), Fraction(1, 2), Fraction(1, 2))
@example(Fraction(2), Fraction(0), Fraction(0), Fraction(1, 100))
def test_monotone_in_d(d, lam, r, step):
    # Sec. V: "The characteristic exponent increases monotonically with d, lam and r"
    assert sigma(d, lam, r, digits=15) < sigma(d + step, lam, r, digits=15)


@given(
    dims.filter(lambda d: d > 1),
    lams,
    rs,
    st.fractions(min_value=Fraction(1, 1000), max_value=1, max_denominator=1000),
)
@example(Fraction(2), Fraction(0), Fraction(0), Fraction(1))
def test_monotone_in_lam(d, lam, r, step):
    lam2 = min(lam + step, Fraction(1))
    if lam2 == lam:
        return
    assert sigma(d, lam, r, digits=15) < sigma(d, lam2, r, digits=15)


@given(
    dims.filter(lambda d: d > 1),
    lams,
    rs,
    st.fractions(min_value=Fraction(1, 1000), max_value=1, max_denominator=1000),
)
@example(Fraction(3), Fraction(1), Fraction(0), Fraction(1, 2))
def test_monotone_in_r(d, lam, r, step):
    r2 = min(r + step, Fraction(9999, 10000))
    assert sigma(d, lam, r, digits=15) < sigma(d, lam, r2, digits=15)


@given(dims, lams, rs, st.integers(min_value=3, max_value=60))
@example(Fraction(3), Fraction(1), Fraction(0), 30)
def test_k_digits_agree_with_2k_digits(d, lam, r, k):
    # independent evaluation: the same root at twice the precision
    a = sigma(d, lam, r, digits=k)
    b = sigma(d, lam, r, digits=2 * k)
    with mpmath.workdps(2 * k + 5):
        assert abs(a - b) <= mpmath.mpf(10) ** -k * b


# -- issue 19 item 12: arrays, lists and Decimal where a scalar is ---------------------------
def test_sigma_vectorised_point_by_point():
    rs = np.array([0.0, 0.5, 0.75])
    out = sigma(3, 1, rs, digits=20)
    assert out.shape == (3,) and out.dtype == object
    for r, value in zip(rs, out, strict=True):
        assert value == sigma(3, 1, float(r), digits=20)
    grid = sigma([[2], [3]], [0, "0.5", 1], "0.5", digits=15)  # broadcast to (2, 3)
    assert grid.shape == (2, 3)
    assert grid[1, 2] == sigma(3, 1, "0.5", digits=15)
    assert sigma((2, 3), 1, Decimal("0.5"), digits=15)[0] == sigma(2, 1, "0.5", digits=15)


def test_sigma_vectorised_validates_every_point():
    with pytest.raises(ParameterError, match="r = 1"):
        sigma(2, 1, ["0.5", 1], digits=15)


@pytest.mark.parametrize("d", [2, 3, 5, 7, 513, 515])
@pytest.mark.parametrize("lam", [Fraction(1, 3), Fraction(1)])
def test_arb_gamma_ratio_against_mpmath_gammaprod(d, lam):
    """Eq. (main)'s gamma ratio in Arb (a rising factorial for odd d up to 513, two gammas
    beyond and for even d) against mpmath's gammaprod, an independent implementation."""
    from cascade_theory.core.params import Params
    from cascade_theory.driven.exponent import Equation

    eq = Equation(Params(Fraction(d), lam, Fraction(0)))
    s = mpmath.mpf("1.4142135623730950488016887242097")
    with mpmath.workdps(60):
        lamf = mpmath.mpf(lam.numerator) / lam.denominator
        want = mpmath.gammaprod(
            [(s + lamf + 1) / 2, (d + lamf) / 2], [(s + lamf + d) / 2, (lamf + 1) / 2]
        )
        old = flint.ctx.dps
        flint.ctx.dps = 60
        try:
            ball = eq._arb_gamma_ratio(flint.arb(mpmath.nstr(s, 40)))
        finally:
            flint.ctx.dps = old
        got = mpmath.mpf(ball.mid().str(55, radius=False))
        assert abs(got / want - 1) < mpmath.mpf(10) ** -38


@pytest.mark.slow
def test_quadrature_start_stops_at_its_noise():
    """The viscoelastic law frozen at v = 3.16e-5 (claim outlook-viscoelastic): false position
    converges from one side there, and waiting for the bracket to close took 63 quadratures of
    G at 15 digits for a start the Newton step refines anyway."""
    import mpmath

    from cascade_theory.collision.restitution import ViscoelasticLaw, ViscoelasticModel
    from cascade_theory.driven.exponent import ModelEquation, sigma

    local = ViscoelasticModel(3, 1, ViscoelasticLaw("0.9", "0")).local_model("3.16e-5")
    eq = ModelEquation(local)
    calls = []
    plain = eq.mp
    eq.mp = lambda s, dps: calls.append(dps) or plain(s, dps)
    root, slope = eq.float_root()
    assert len(calls) <= 20  # 16 for the root, 2 for the slope (was 63 + 2)
    # the final sigma is the secant's, verified by its residual at two precisions
    s_final = sigma(local, digits=14) - 4
    assert abs(root - float(s_final)) < 1e-12
    assert slope < 0 and mpmath.isfinite(slope)
