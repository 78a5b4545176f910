import mpmath
import numpy as np
import sympy
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.collision import (
    alpha,
    alpha_np,
    beta,
    beta_np,
    collision_symbols,
    m_s,
    stretching_expressions,
)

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
