"""Random restitution (issue 14, model 1): uniform and Beta laws of r, parser, bad input."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory import sigma
from cascade_theory.collision import (
    BetaLaw,
    PaperModel,
    PointLaw,
    RandomRestitutionModel,
    RestitutionMixture,
    UniformLaw,
    parse_restitution,
    restitution_model,
)
from cascade_theory.core.params import ParameterError
from cascade_theory.driven.exponent import quasi_elastic_kappa, sigma_enclosure


@pytest.mark.parametrize(("d", "lam", "r"), [(3, 1, 0), (2, 0, "0.5"), ("2.5", "0.5", "0.9")])
def test_point_mass_reproduces_eq_main(d, lam, r):
    """lo = hi: Eq. (main) to all 30 digits (the general solver path against the paper's)."""
    m = RandomRestitutionModel(d, lam, UniformLaw(r, r))
    assert mpmath.nstr(sigma(m, digits=30), 30) == mpmath.nstr(sigma(d, lam, r, digits=30), 30)


@pytest.mark.slow
@pytest.mark.parametrize(
    "law", [UniformLaw(0, "0.8"), UniformLaw("0.3", "0.5"), BetaLaw(2, 3), BetaLaw("0.5", "1.5")]
)
def test_reduced_form_matches_nested_quadrature(law):
    """Closed E[q^s] + quadrature of 2F1 over r against quadrature over (r, mu) of Eq. (sp)."""
    m = RandomRestitutionModel(2, 1, law)
    with mpmath.workdps(20):
        for s in ("1.5",):
            reduced = m.root_function_mp(mpmath.mpf(s), 15)
            nested = m.root_function_quad(mpmath.mpf(s), 12)
            assert abs(reduced - nested) < mpmath.mpf(10) ** -11


def test_mean_q_power_beta_closed_form():
    """E[q^s] = 2^-s 2F1(-s, a; a+b; -1) against direct quadrature of the Beta density."""
    law = BetaLaw(2, 3)
    with mpmath.workdps(30):
        s = mpmath.mpf("1.5")
        direct = mpmath.quad(lambda r: ((1 + r) / 2) ** s * 12 * r * (1 - r) ** 2, [0, 1])
        assert abs(law.mean_q_power_mp(s) - direct) < mpmath.mpf(10) ** -25


def test_finite_law_two_points_brackets():
    """The finite law (RestitutionMixture) lies between its components (same rate for every r)."""
    mix = sigma(RestitutionMixture(3, 1, [0, "0.8"], [1, 1]), digits=15)
    assert sigma(3, 1, 0, digits=15) < mix < sigma(3, 1, "0.8", digits=15)


@pytest.mark.slow
@settings(max_examples=3)
@given(
    d=st.sampled_from([2, 3, "1.5"]),
    lam=st.sampled_from([0, 1, "0.5", "-0.5"]),
    lo=st.fractions(min_value=0, max_value=Fraction(9, 10), max_denominator=20),
    width=st.fractions(min_value=0, max_value=Fraction(1, 10), max_denominator=20),
)
@example(d=2, lam=0, lo=Fraction(0), width=Fraction(0))
@example(d=3, lam=1, lo=Fraction(9, 10), width=Fraction(1, 20))
def test_bounds_and_certified_enclosure(d, lam, lo, width):
    """d + 1 + lam <= sigma <= d + 2 + lam (per event M_1 >= 0 >= M_2); Arb contains the value."""
    m = RandomRestitutionModel(d, lam, UniformLaw(lo, lo + width))
    value = sigma(m, digits=15)
    shift = m.d + m.lam
    with mpmath.workdps(30):
        s = value - mpmath.mpf(shift.numerator) / shift.denominator
    assert 1 <= s <= 2
    assert sigma_enclosure(m, digits=10).contains(sigma(m, digits=18))


def test_one_dimension_exact():
    """1D: alpha = q, beta = p, p + q = 1 for every r: sigma = 2 + lam whatever the law."""
    for law in (UniformLaw(0, "0.9"), BetaLaw(2, 5)):
        value = sigma(RandomRestitutionModel(1, "0.5", law), digits=25)
        assert abs(value - mpmath.mpf("2.5")) < mpmath.mpf(10) ** -24


@pytest.mark.slow
def test_monotone_in_the_law():
    """sigma increases as the law moves up (certified by Arb on a grid of uniform laws)."""
    for d, lam in ((3, 1),):
        prev = None
        for lo, hi in ((0, "0.2"), ("0.2", "0.4"), ("0.2", "0.6"), ("0.5", "0.9")):
            enc = sigma_enclosure(RandomRestitutionModel(d, lam, UniformLaw(lo, hi)), digits=8)
            if prev is not None:
                assert prev.upper < enc.lower
            prev = enc


def test_quasi_elastic_limit_uses_the_mean():
    """r in [1 - 2e, 1 - e]: sigma = d + 2 + lam - kappa E[1 - r] + O(e^2) (kappa of Sec. V)."""
    e = Fraction(1, 10**6)
    m = RandomRestitutionModel(3, 1, UniformLaw(1 - 2 * e, 1 - e))
    with mpmath.workdps(30):
        predicted = 6 - quasi_elastic_kappa(3, 1, digits=20) * mpmath.mpf(3) / 2 * 1e-6
        assert abs(sigma(m, digits=20) - predicted) < 1e-10


@pytest.mark.slow
def test_beta_law_exponent_between_bounds_and_certified():
    """Beta laws now have an Arb root function (end pieces + acb.integral): certified."""
    m = RandomRestitutionModel(2, 0, BetaLaw(2, 3))
    value = sigma(m, digits=12)
    assert 3 < value < 4
    assert sigma_enclosure(m, digits=10).contains(value)


def test_parse_restitution():
    assert parse_restitution("uniform:0:1/2") == UniformLaw(0, Fraction(1, 2))
    assert parse_restitution("beta:2:3") == BetaLaw(2, 3)
    assert parse_restitution(" 0.5 ") == PointLaw(Fraction(1, 2))
    assert restitution_model(3, 1, parse_restitution("0.5")) == PaperModel(3, 1, "0.5")


@pytest.mark.parametrize(
    ("text", "name"),
    [
        ("uniform:0.6:0.4", "lo"),
        ("uniform:0:1.2", "hi"),
        ("uniform:-0.1:0.5", "lo"),
        ("beta:0:3", "a"),
        ("beta:2:-1", "b"),
        ("gauss:0:1", "r"),
        ("uniform:0", "r"),
        ("1", "r"),
        ("uniform:x:0.5", "lo"),
    ],
)
def test_bad_laws_name_the_parameter(text, name):
    with pytest.raises(ParameterError, match=rf"^{name} = "):
        parse_restitution(text)


def test_lam_minus_one_refused():
    with pytest.raises(ParameterError, match="grazing"):
        RandomRestitutionModel(3, -1, UniformLaw(0, "0.5"))
