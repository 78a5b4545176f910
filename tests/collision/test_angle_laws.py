"""Impact-angle laws w(mu) (issue 14, model 2): closed form, quadrature, proofs, bad input."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory import sigma
from cascade_theory.collision import AngleModel, FunctionAngleLaw, PowerAngleLaw
from cascade_theory.core.params import ParameterError
from cascade_theory.driven.exponent import sigma_enclosure

ONE = FunctionAngleLaw(lambda mu: 1, lambda mu: np.ones_like(mu), 1.0, "1")


@pytest.mark.slow
@pytest.mark.parametrize(("d", "lam", "r"), [(3, 1, 0), (2, 0, "0.5"), ("2.5", "0.5", "0.9")])
def test_uniform_weight_reproduces_eq_main(d, lam, r):
    """w = 1: Eq. (main) to all 30 digits (mu^0), and to 20 digits through the quadrature."""
    closed = sigma(AngleModel(d, lam, r, PowerAngleLaw(0)), digits=30)
    assert mpmath.nstr(closed, 30) == mpmath.nstr(sigma(d, lam, r, digits=30), 30)
    quad = sigma(AngleModel(d, lam, r, ONE), digits=20)
    assert mpmath.nstr(quad, 20) == mpmath.nstr(sigma(d, lam, r, digits=20), 20)


@pytest.mark.parametrize(
    ("d", "lam", "r", "k"), [(3, 1, 0, "1"), (2, 0, "0.5", "-0.25"), (3, 0, 0, 3)]
)
def test_power_law_closed_form_matches_quadrature(d, lam, r, k):
    """Eq. (main) at lam + 2k against quadrature of w = mu^k over Eq. (g) with Eq. (sp)."""
    kk = Fraction(k)
    law = FunctionAngleLaw(
        lambda mu: mu ** (mpmath.mpf(kk.numerator) / kk.denominator),
        lambda mu: mu ** float(kk),
        1.0,
    )
    closed = sigma(AngleModel(d, lam, r, PowerAngleLaw(k)), digits=20)
    if kk >= 0:  # a bounded weight: the quadrature path
        quad = sigma(AngleModel(d, lam, r, law), digits=15)
        assert abs(closed - quad) < mpmath.mpf(10) ** -14
    m = AngleModel(d, lam, r, PowerAngleLaw(k))
    with mpmath.workdps(25):
        s = closed - (m.d + m.lam)
        assert abs(m.root_function_quad(s, 20)) < mpmath.mpf(10) ** -17


@settings(max_examples=12)
@given(
    d=st.sampled_from([2, 3, "1.5"]),
    lam=st.sampled_from([0, 1, "-0.5"]),
    r=st.fractions(min_value=0, max_value=0.95),
    k=st.fractions(min_value=-0.2, max_value=5),
)
@example(d=3, lam=1, r=Fraction(0), k=Fraction(5))
@example(d=2, lam=Fraction(-1, 2), r=Fraction(0), k=Fraction(-1, 5))
def test_bounds_and_certified_enclosure(d, lam, r, k):
    """Proved: d + 1 + lam <= sigma <= d + 2 + lam for any angle law; Arb contains the value."""
    m = AngleModel(d, lam, r, PowerAngleLaw(k))
    value = sigma(m, digits=15)
    shift = m.d + m.lam
    with mpmath.workdps(30):
        assert 1 <= value - mpmath.mpf(shift.numerator) / shift.denominator <= 2
    assert sigma_enclosure(m, digits=12).contains(sigma(m, digits=20))


def test_one_dimension_exact():
    """1D: every impact head-on, the angle law cannot act: sigma = 2 + lam."""
    for law in (PowerAngleLaw(3), ONE):
        value = sigma(AngleModel(1, 1, "0.4", law), digits=20)
        assert abs(value - 3) < mpmath.mpf(10) ** -19


def test_head_on_bias_lowers_sigma():
    """Certified on a grid: sigma decreases in k, towards d + 1 + lam (all head-on) as k grows."""
    for d, lam, r in ((2, 0, 0), (3, 1, "0.5")):
        prev = None
        for k in ("-0.4", "0", "0.5", "2", "20"):
            if lam + 2 * Fraction(k) <= -1:
                continue
            enc = sigma_enclosure(AngleModel(d, lam, r, PowerAngleLaw(k)), digits=10)
            if prev is not None:
                assert enc.upper < prev.lower
            prev = enc
        assert prev.lower - (d + 1 + Fraction(lam)) < mpmath.mpf("0.1")


def test_head_on_law_sampling_matches_its_density():
    """Rejection sampling of w = 1 + 3 mu: the mean of mu against the quadrature of the density."""
    law = FunctionAngleLaw(lambda mu: 1 + 3 * mu, lambda mu: 1 + 3 * mu, 4.0)
    m = AngleModel(3, 0, 0, law)
    mu = m.sample_mu(np.random.default_rng(3), 200000)
    # E[mu] under (1 + 3 mu) Beta(1/2, 1) density: <mu + 3 mu^2>/<1 + 3 mu> = (1/3 + 3/5)/2
    expected = (1 / 3 + 3 / 5) / 2
    assert abs(mu.mean() - expected) < 5 * mu.std() / np.sqrt(mu.size)


def test_grazing_power_refused():
    with pytest.raises(ParameterError, match=r"^k = -1/2 .*grazing"):
        AngleModel(3, 0, 0, PowerAngleLaw("-0.5"))


def test_unknown_law_refused():
    with pytest.raises(ParameterError, match=r"^law = "):
        AngleModel(3, 0, 0, "mu^2")


def test_user_law_has_no_certificate():
    with pytest.raises(NotImplementedError, match="user angle law"):
        sigma_enclosure(AngleModel(3, 1, 0, ONE), digits=10)
