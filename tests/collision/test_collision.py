from fractions import Fraction

import flint
import mpmath
import numpy as np
import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory.collision import (
    PaperModel,
    alpha,
    alpha_np,
    angular_weight,
    beta,
    beta_np,
    collision_symbols,
    m_s,
    m_s_arb,
    mean_mu_power,
    mean_mu_power_mp,
    mean_rate_weight,
    post_collision,
    stretching_expressions,
)
from cascade_theory.core.params import Params
from cascade_theory.core.precision import arb_workdps, to_arb
from cascade_theory.driven.exponent import Equation

unit = st.floats(0, 1, allow_nan=False)


def paper_alpha(mu, p):
    return (1 - p) * mpmath.sqrt(mu)  # Eq. (sp a), typed from the paper


def paper_beta(mu, p):
    return mpmath.sqrt(1 - (1 - p**2) * mu)  # Eq. (sp b), typed from the paper


def test_derived_expressions_equal_the_printed_ones():
    mu, p = collision_symbols()
    a, b = stretching_expressions()
    assert sympy.simplify(a - (1 - p) * sympy.sqrt(mu)) == 0
    assert sympy.simplify(b**2 - (1 - (1 - p**2) * mu)) == 0


@given(unit, unit)
@example(0.0, 0.0)
@example(1.0, 1.0)
@example(1.0, 0.5)
def test_numeric_and_symbolic_agree(mu, p):
    with mpmath.workdps(50):
        m, q = mpmath.mpf(mu), mpmath.mpf(p)
        assert abs(alpha(m, q) - paper_alpha(m, q)) <= mpmath.mpf(10) ** -48
        assert abs(beta(m, q) - paper_beta(m, q)) <= mpmath.mpf(10) ** -48
        a = stretching_expressions()[0]
        subs = {
            collision_symbols()[0]: sympy.Float(mu, 60),
            collision_symbols()[1]: sympy.Float(p, 60),
        }
        assert abs(mpmath.mpf(str(sympy.N(a.subs(subs), 55))) - paper_alpha(m, q)) < 1e-45
    arr_mu = np.array([mu, 0.5 * mu])
    assert np.allclose(alpha_np(arr_mu, p), [float(paper_alpha(x, p)) for x in arr_mu], rtol=1e-14)
    assert np.allclose(beta_np(arr_mu, p), [float(paper_beta(x, p)) for x in arr_mu], rtol=1e-14)


def test_one_dimension_head_on():
    # mu = 1: alpha = q, beta = p (Eq. (cp-1d))
    with mpmath.workdps(30):
        p = mpmath.mpf(1) / 3
        assert mpmath.almosteq(alpha(1, p), 1 - p)
        assert mpmath.almosteq(beta(1, p), p)
        assert m_s(1, 1, p) == 0 or abs(m_s(1, 1, p)) < 1e-29


# -- every numerical form against the sympy expressions (issue 13 item 1) ---------------
def sympy_stretches(mu, p, digits=60):
    """alpha, beta evaluated from the sympy expressions derived from Eq. (rule)."""
    m, q = collision_symbols()
    subs = {
        m: sympy.Rational(mu.numerator, mu.denominator),
        q: sympy.Rational(p.numerator, p.denominator),
    }
    a, b = stretching_expressions()
    with mpmath.workdps(digits):
        return (
            mpmath.mpf(str(sympy.N(a.subs(subs), digits))),
            mpmath.mpf(str(sympy.N(b.subs(subs), digits))),
        )


fractions01 = st.fractions(min_value=0, max_value=1, max_denominator=10**6)


@given(fractions01, fractions01)
@example(Fraction(0), Fraction(0))
@example(Fraction(1), Fraction(0))
@example(Fraction(0), Fraction(1, 2))
@example(Fraction(1), Fraction(1, 2))
@example(Fraction(1), Fraction(1, 4555))  # head-on, small p: beta = p out of 1 - (1 - p^2)
def test_mpmath_and_numpy_forms_equal_sympy(mu, p):
    a_ref, b_ref = sympy_stretches(mu, p)  # sympy.N of the derived expressions, 60 digits
    with mpmath.workdps(50):
        m, q = mpmath.mpf(mu.numerator) / mu.denominator, mpmath.mpf(p.numerator) / p.denominator
        assert abs(alpha(m, q) - a_ref) <= mpmath.mpf(10) ** -48
        # beta = sqrt(1 - (1 - p^2) mu): the radicand carries an absolute rounding error of a
        # few ulp of 1 (about 4e-50 at 50 digits), so beta is off by up to that / (2 beta).
        ulp = mpmath.mpf(10) ** -50
        tol_b = mpmath.mpf(10) ** -48 + min(mpmath.sqrt(8 * ulp), 4 * ulp / max(b_ref, ulp))
        assert abs(beta(m, q) - b_ref) <= tol_b
        assert abs(m_s(2, m, q) - (a_ref**2 + b_ref**2 - 1)) <= mpmath.mpf(10) ** -47
    with arb_workdps(50):
        s = flint.arb(flint.fmpq(3, 2))
        ball = m_s_arb(s, flint.arb(flint.fmpq(mu.numerator, mu.denominator)), to_arb(p))
        with mpmath.workdps(50):
            ref = a_ref**1.5 + b_ref**1.5 - 1  # M_{3/2} from the sympy alpha, beta
            assert ball.rad() < 1e-40 or ball.contains(0)  # exact zero at mu = 0 or p = 1
            assert abs(float(ball.mid()) - float(ref)) < 1e-15
            assert ball.overlaps(flint.arb(mpmath.nstr(ref, 45), 1e-44))
    arr = np.array([float(mu)])
    assert abs(alpha_np(arr, float(p))[0] - float(a_ref)) <= 4e-16
    # beta^2 = 1 - (1 - p^2) mu carries an absolute rounding error <= 4 eps (terms <= 1),
    # so beta is off by at most 4 eps / beta (and never more than (4 eps)^(1/2)).
    eps = float(np.finfo(float).eps)
    tol = min((4 * eps) ** 0.5, 4 * eps / max(float(b_ref), 1e-300)) + eps
    assert abs(beta_np(arr, float(p))[0] - float(b_ref)) <= tol


@given(st.integers(1, 160), st.sampled_from([1, 2, 3, 4, 5, 6]))
@example(126, 1)  # p = 2^-126: p^2 = 2^-252 is far below one ulp of 1 at 50 digits
def test_mpmath_beta_keeps_relative_accuracy_head_on(k, dps_scale):
    # head-on (mu = 1 exactly): beta = p exactly (Eq. (sp)); p = 2^-k is exact in mpmath.
    # The unsplit radicand 1 - (1 - p^2) mu loses p^2 against 1 once p < 10^-(dps/2).
    dps = 10 * dps_scale
    with mpmath.workdps(dps):
        p = mpmath.ldexp(1, -k)
        assert abs(beta(mpmath.mpf(1), p) / p - 1) <= mpmath.mpf(10) ** (2 - dps)


unit_vectors = st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3).filter(
    lambda v: sum(x * x for x in v) > 1e-2
)


@given(unit_vectors, unit_vectors, st.floats(0, 1))
@example([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0)  # head-on, elastic: the velocities swap
@example([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5)  # grazing (mu = 0): nothing happens
@example([0.6, 0.8, 0.0], [1.0, 0.0, 0.0], 0.5)
def test_post_collision_against_the_rule(u, n, p):
    u1, n = np.array(u), np.array(n)
    u2 = np.zeros(3)  # the slow particle at rest, as in Eq. (sp)
    v1, v2 = post_collision(u1, u2, n, p)
    speed = np.linalg.norm(u1)
    n_hat = n / np.linalg.norm(n)
    mu = min(float(np.dot(u1, n_hat) ** 2 / speed**2), 1.0)  # rounding may exceed 1
    a_ref, b_ref = sympy_stretches(Fraction(mu), Fraction(p), 30)  # Eq. (sp) from sympy
    # squared speeds: the square root would amplify the rounding of mu near beta = 0
    assert abs(v2 @ v2 - float(a_ref) ** 2 * speed**2) <= 1e-13 * speed**2
    assert abs(v1 @ v1 - float(b_ref) ** 2 * speed**2) <= 1e-13 * speed**2
    assert np.allclose(v1 + v2, u1 + u2, atol=1e-14)  # momentum conservation
    r = 1 - 2 * p  # Eq. (rule): the normal relative velocity is multiplied by -r
    assert abs(np.dot(v1 - v2, n_hat) + r * np.dot(u1 - u2, n_hat)) <= 1e-12 * speed
    tangential = (v1 - v2) - np.dot(v1 - v2, n_hat) * n_hat
    assert np.allclose(tangential, (u1 - u2) - np.dot(u1 - u2, n_hat) * n_hat, atol=1e-12)


def test_post_collision_moving_partner_by_galilean_invariance():
    # Eq. (rule) depends on u1 - u2 only: shifting both by w shifts both outcomes by w.
    rng = np.random.default_rng(3)
    u1, u2, n, w = rng.normal(size=(4, 5, 2))
    a1, a2 = post_collision(u1, u2, n, 0.3)
    b1, b2 = post_collision(u1 + w, u2 + w, n, 0.3)
    assert np.allclose(b1 - w, a1, atol=1e-14) and np.allclose(b2 - w, a2, atol=1e-14)


def mu_moment_by_angle(a, d, dps=30):
    """<mu^a> with mu = cos^2(theta) and the sphere's measure sin^(d-2) theta dtheta.

    An independent form of Eq. (g) (uniform direction on the sphere, no Beta function).
    """
    with mpmath.workdps(dps):
        a, d = mpmath.mpf(a.numerator) / a.denominator, mpmath.mpf(d)
        w = lambda t: mpmath.sin(t) ** (d - 2)  # noqa: E731
        num = mpmath.quad(lambda t: mpmath.cos(t) ** (2 * a) * w(t), [0, mpmath.pi / 2])
        return num / mpmath.quad(w, [0, mpmath.pi / 2])


moment_powers = st.fractions(min_value=0, max_value=3, max_denominator=20)
integer_dims = st.integers(min_value=2, max_value=12)


@given(moment_powers, integer_dims)
@example(Fraction(0), 2)
@example(Fraction(1, 2), 3)  # <|cos theta|> in 3D = 1/2
@example(Fraction(1), 3)  # <cos^2 theta> in 3D = 1/3
def test_mean_mu_power_against_quadrature_of_eq_g(a, d):
    ref = mu_moment_by_angle(a, d)  # Eq. (g) as the sphere's measure, quadrature in theta
    with mpmath.workdps(30):
        a_mp = mpmath.mpf(a.numerator) / a.denominator
        assert abs(mean_mu_power_mp(a_mp, d) - ref) < 1e-25
        # tanh-sinh copes with the integrable endpoint singularities of Eq. (g) to ~1e-12
        assert abs(mpmath.quad(lambda mu: mu**a_mp * angular_weight(mu, d), [0, 1]) - ref) < 1e-12
    assert abs(mean_mu_power(float(a), d) - float(ref)) <= 1e-13
    assert abs(mean_rate_weight(2 * float(a), d) - float(ref)) <= 1e-13
    assert abs(PaperModel(d, 0, 0).mean_rate() - 1) == 0  # lam = 0: every impact at rate 1


def test_mean_mu_power_one_dimension():
    # Eq. (g) tends to a point mass at mu = 1 (head-on only) as d -> 1.
    assert mean_mu_power(0.7, 1) == 1.0
    with mpmath.workdps(20):
        assert mean_mu_power_mp("0.7", 1) == 1
        assert abs(mean_mu_power_mp("0.7", "1.000001") - 1) < 1e-5


model_dims = st.fractions(min_value=Fraction(11, 10), max_value=12, max_denominator=100)
model_lams = st.fractions(min_value=0, max_value=1, max_denominator=100)
model_rs = st.fractions(min_value=0, max_value=Fraction(95, 100), max_denominator=100)
model_ss = st.fractions(min_value=Fraction(1, 2), max_value=Fraction(5, 2), max_denominator=100)


@settings(max_examples=8)
@given(model_dims, model_lams, model_rs, model_ss)
@example(Fraction(3), Fraction(1), Fraction(0), Fraction(2))
@example(Fraction(2), Fraction(0), Fraction(1, 2), Fraction(1))
# (d - 1 + s)/2 = 1 exactly: Arb's 2F1 is NaN at every precision (its connection formula's
# pole), so Eq. (main) in Arb takes the proved power series in z (main_equation.hyp2f1_arb)
@example(Fraction(23, 10), Fraction(0), Fraction(1, 20), Fraction(7, 10))
def test_model_quadrature_against_eq_main(d, lam, r, s):
    # PaperModel's quadrature of Eq. (root) vs the closed form Eq. (main): mpmath and Arb.
    P = Params(d, lam, r)
    eq = Equation(P)
    with mpmath.workdps(30):
        s_mp = mpmath.mpf(s.numerator) / s.denominator
        g_quad = PaperModel(P).root_function_quad(s_mp, 25)
        g_main = eq.mp(s_mp, 25)
        assert abs(g_quad - g_main) < mpmath.mpf(10) ** -22
    with arb_workdps(40):
        ball = eq.arb(flint.arb(flint.fmpq(s.numerator, s.denominator)))
        assert ball.rad() < 1e-30
        assert abs(float(ball.mid()) - float(g_quad)) < 1e-15
        assert ball.overlaps(flint.arb(mpmath.nstr(g_quad, 30), 1e-22))
