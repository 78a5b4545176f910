"""a2 of the hard-sphere HCS checked independently of the engine (sim/hcs.py, sim/gas.py).

- The Sonine forms: the collision moments mu_2, mu_4 of the Boltzmann operator with kernel
  |g.n| (Eq. (be-a), lam = 1) and Eq. (rule), for f = Maxwellian (1 + a2 S_2(c^2)), are
  integrated here exactly with sympy (centre of mass V and relative velocity g separate:
  V ~ N(0, 1/4), g ~ N(0, 1) per component in units of v_T); the first-Sonine a2 follows from
  the moment equation mu_4 = (d + 2)(1 + a2) mu_2 of the scaled HCS, linearised in a2 in two
  ways, and must equal the closed forms of sim/hcs.py.
- The DSMC a2: the engine against the plain-numpy DSMC of tests/sim/hcs_reference_dsmc.py, which
  shares no code with the engine (slow).
"""

from __future__ import annotations

import math
from functools import cache

import pytest
import sympy as S  # noqa: N812

from cascade_theory.sim.hcs import a2_first_sonine, a2_sonine_b
from cascade_theory.sim.hcs import run as run_hcs
from cascade_theory.sim.scene import scene_from_dict
from tests.sim.hcs_reference_dsmc import run_reference

V1, V2, W, G, C, SN, ALPHA, A2, A3 = S.symbols("V1 V2 W G C S alpha a2 a3")
GENS = (V1, V2, W, G, C, SN, A2, A3)


def _poly(expr) -> S.Poly:
    return S.Poly(expr, *GENS, domain="QQ[alpha]")


def _gauss(k: int) -> S.Expr:
    """<x^k> for x ~ N(0, 1/4): a component of the centre-of-mass velocity V."""
    return S.Integer(0) if k % 2 else S.Rational(1, 4) ** (k // 2) * S.factorial2(k - 1)


def _average(d: int, monomial: tuple[int, ...]) -> S.Expr:
    """The average of one monomial V1^i V2^j W^k G^l cos^m sin^n (times powers of a2, a3).

    V1 = V.ghat, V2 = V.m (m the unit vector of n orthogonal to g), W = |V_rest|^2 ~
    chi^2_{d-2}/4; G = |g| with g ~ N(0, I_d); n = cos(theta) ghat + sin(theta) m with
    the measure sin^(d-2) theta dtheta on (0, pi/2) (the half sphere g.n > 0; the common
    constants cancel in a2).
    """
    i, j, k, el, m, n = monomial[:6]
    if d == 2 and k:
        return S.Integer(0)
    w = S.prod([S.Rational(d - 2 + 2 * q, 4) for q in range(k)])  # chi^2 moments
    g = 2 ** S.Rational(el, 2) * S.gamma(S.Rational(d + el, 2)) / S.gamma(S.Rational(d, 2))
    x, y = S.Rational(m + 1, 2), S.Rational(n + d - 1, 2)
    theta = S.gamma(x) * S.gamma(y) / S.gamma(x + y) / 2  # int_0^(pi/2) cos^m sin^(n+d-2)
    return _gauss(i) * _gauss(j) * w * g * theta


@cache
def collision_moments(d: int, order: int = 2) -> tuple[S.Expr, ...]:
    """(mu_2, mu_4) (``order`` 2) or (mu_2, mu_4, mu_6) (``order`` 3), linear in the a_k.

    ``mu_p = -<|g.n| (c1'^p + c2'^p - c1^p - c2^p)>`` over f(c1) f(c2) with
    ``f = phi (1 + a2 S_2(c^2) [+ a3 S_3(c^2)])``, up to one common positive constant;
    c1,2 = V +- g/2, g' = g - (1 + alpha)(g.n) n (Eq. (rule), a = (1 + alpha)/2).
    """
    A = _poly(V1**2 + V2**2 + W + G**2 / 4)
    B = _poly(G * V1)  # V.g
    Bp = B - _poly((1 + ALPHA) * G * C * (V1 * C + V2 * SN))  # V.g', Eq. (rule)
    Ap = _poly(V1**2 + V2**2 + W + (G**2 - (1 - ALPHA**2) * G**2 * C**2) / 4)  # |g'|^2
    x = S.Symbol("x")
    weight = _poly(1)  # linear in the a_k: the product f(c1) f(c2) to first order
    for coef, k in ((A2, 2), (A3, 3))[: order - 1]:
        sk = S.assoc_laguerre(k, S.Rational(d, 2) - 1, x)  # S_k(x) = L_k^(d/2 - 1)(x)
        both = sk.subs(x, A.as_expr() + B.as_expr()) + sk.subs(x, A.as_expr() - B.as_expr())
        weight += _poly(coef) * _poly(both)
    out = []
    for k in range(1, order + 1):  # c^(2k): c1^(2k) + c2^(2k) = (A + B)^k + (A - B)^k
        change = (Ap + Bp) ** k + (Ap - Bp) ** k - (A + B) ** k - (A - B) ** k
        integrand = _poly(-G * C) * weight * change
        total = S.Integer(0)
        for mono, coeff in integrand.terms():
            if mono[-2] + mono[-1] <= 1:  # linear in a2, a3
                term = A2 ** mono[-2] * A3 ** mono[-1]
                total += integrand.domain.to_sympy(coeff) * _average(d, mono) * term
        out.append(S.expand(S.simplify(total)))
    return tuple(out)


def first_sonine(d: int) -> tuple[S.Expr, S.Expr]:
    """(method A, method B) a2 from mu_4 = (d + 2)(1 + a2) mu_2, linearised two ways.

    A (van Noije & Ernst): the equation itself, to first order in a2.
    B: the equation divided by (1 + a2), ``mu_4 / (1 + a2) = (d + 2) mu_2``, to first order.
    """
    mu2, mu4 = collision_moments(d)
    m20, m21 = mu2.coeff(A2, 0), mu2.coeff(A2, 1)
    m40, m41 = mu4.coeff(A2, 0), mu4.coeff(A2, 1)
    num = m40 - (d + 2) * m20
    method_a = num / ((d + 2) * (m20 + m21) - m41)
    method_b = num / ((d + 2) * m21 - m41 + m40)
    return S.simplify(method_a), S.simplify(method_b)


def second_sonine(d: int, r) -> tuple[float, float]:
    """(a2, a3) of the second Sonine approximation: the c^4 and c^6 equations, linearised.

    The scaled HCS requires ``mu_p = (p / d) mu_2 <c^p>`` (p = 4, 6), with ``<c^p>`` the
    moments of ``phi (1 + a2 S_2 + a3 S_3)`` (integrated here); products are linearised.
    """
    mu2, mu4, mu6 = (m.subs(ALPHA, r) for m in collision_moments(d, 3))
    x = S.Symbol("x", positive=True)
    f = 1 + sum(a * S.assoc_laguerre(k, S.Rational(d, 2) - 1, x) for a, k in ((A2, 2), (A3, 3)))
    dens = x ** (S.Rational(d, 2) - 1) * S.exp(-x) / S.gamma(S.Rational(d, 2))
    c4, c6 = (S.integrate(x**k * f * dens, (x, 0, S.oo)) for k in (2, 3))

    def linear(e):
        e = S.expand(e)
        return (
            e.coeff(A2, 0).coeff(A3, 0)
            + A2 * e.coeff(A2, 1).coeff(A3, 0)
            + A3 * e.coeff(A3, 1).coeff(A2, 0)
        )

    eqs = [linear(mu4 - S.Rational(4, d) * mu2 * c4), linear(mu6 - S.Rational(6, d) * mu2 * c6)]
    sol = S.solve(eqs, [A2, A3])
    return float(sol[A2]), float(sol[A3])


@pytest.mark.parametrize("d", [2, 3])
def test_cooling_rate_correction_is_three_sixteenths(d):
    # zeta = zeta_0 (1 + 3 a2 / 16) in every d (van Noije & Ernst, Granular Matter 1, 57
    # (1998)); mu_2 vanishes at alpha = 1 (energy conserved) and is proportional to 1 - alpha^2
    mu2, _ = collision_moments(d)
    assert S.simplify(mu2.coeff(A2, 1) / mu2.coeff(A2, 0) - S.Rational(3, 16)) == 0
    assert S.simplify(mu2.coeff(A2, 0) / (1 - ALPHA**2)).free_symbols == set()


@pytest.mark.parametrize("d", [2, 3])
def test_both_sonine_closed_forms_are_the_linearised_moment_equation(d):
    method_a, method_b = first_sonine(d)
    for r in (S.Rational(0), S.Rational(1, 5), S.Rational(4, 5), S.Rational(9, 10)):
        assert float(method_a.subs(ALPHA, r)) == pytest.approx(a2_first_sonine(d, float(r)), 1e-12)
        assert float(method_b.subs(ALPHA, r)) == pytest.approx(a2_sonine_b(d, float(r)), 1e-12)
    # power: the two linearisations differ by more than 20% at r = 0 (16/81 vs 16/97 in 3D)
    assert float(method_a.subs(ALPHA, 0)) > 1.15 * float(method_b.subs(ALPHA, 0))


@pytest.mark.slow
def test_engine_a2_agrees_with_the_independent_dsmc_at_weak_dissipation():
    # 2D, r = 0.8, where the engine's a2 is 15% more negative than both first-Sonine forms
    # (docs/cooling.md section 6).  Reference: the independent DSMC (no shared code); its
    # own step error is below its interval (share 0.04 vs 0.02, same section).  Tolerance:
    # 1.5 times the combined 95% half-width (about 3 sigma: a 95% criterion would fail one
    # run in twenty).  Power: a2 falls steeply with r there (-0.026 at r = 0.8, -0.004 at
    # r = 0.72 by both first-Sonine forms), so an engine with r off
    # by 10% is more than 0.02 away, twice the largest tolerance allowed below.
    scene = scene_from_dict(
        {
            "scene": {
                "engine": "hcs", "d": 2, "lam": 1.0, "r": 0.8, "particles": 10000,
                "duration": 60.0, "warmup": 0.25, "batches": 10, "seed": 3,
            }
        }
    )  # fmt: skip
    engine = run_hcs(scene)
    ref = run_reference(2, 0.8, particles=10000, collisions=100.0, seed=3)
    assert ref.clipped == 0
    half = math.hypot((engine["a2_ci"][1] - engine["a2_ci"][0]) / 2, (ref.ci[1] - ref.ci[0]) / 2)
    assert half < 0.007
    assert abs(engine["a2"] - ref.a2) < 1.5 * half


@pytest.mark.slow
def test_second_sonine_a2_meets_the_independent_dsmc_at_r_08_in_2d():
    # Reference: the independent DSMC of tests/sim/hcs_reference_dsmc.py, 2D, r = 0.8,
    # N = 5e4, 300 collisions per particle, share 0.04: a2 = -0.0260 [-0.0265, -0.0254]
    # (docs/cooling.md section 6).  The first Sonine forms (-0.0219, -0.0224) lie outside;
    # the second one, with a3 of the size of a2, inside.
    a2, a3 = second_sonine(2, S.Rational(4, 5))
    assert -0.0265 < a2 < -0.0254
    assert a3 < -0.005  # same order as a2: why the first Sonine forms miss
    assert not -0.0265 < a2_first_sonine(2, 0.8) < -0.0254
