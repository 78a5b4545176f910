"""Soft potentials -1 < lam < 0 (issue 14, model 4): exponent, proofs, limits, bad input."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory import sigma
from cascade_theory.collision import PaperModel, SoftPotentialModel
from cascade_theory.collision.soft import grazing_limit_sigma
from cascade_theory.core.params import ParameterError
from cascade_theory.driven.exponent import sigma_enclosure


def digits_of(x, n=30):
    return mpmath.nstr(x, n)


@pytest.mark.parametrize(("d", "lam", "r"), [(3, 1, 0), (2, 0, "0.5"), ("2.5", "0.5", "0.9")])
def test_paper_range_reproduces_eq_main(d, lam, r):
    """For 0 <= lam <= 1 the soft model is the paper's: Eq. (main) to all 30 digits."""
    assert digits_of(sigma(SoftPotentialModel(d, lam, r), digits=30)) == digits_of(
        sigma(d, lam, r, digits=30)
    )


@pytest.mark.parametrize(
    ("d", "lam", "r"), [(3, "-0.5", 0), (2, "-0.9", "0.3"), (4, "-0.2", "0.7")]
)
def test_closed_form_matches_quadrature(d, lam, r):
    """Eq. (main) at lam < 0 against the quadrature of Eq. (root) over Eq. (g), Eq. (sp)."""
    m = SoftPotentialModel(d, lam, r)
    with mpmath.workdps(30):
        for s in ("1", "1.5", "2"):
            closed = m.root_function_mp(mpmath.mpf(s), 25)
            quad = m.root_function_quad(mpmath.mpf(s), 25)
            assert abs(closed - quad) < mpmath.mpf(10) ** -20


@settings(max_examples=15)
@given(
    d=st.sampled_from([2, 3, "1.5", 5]),
    lam=st.fractions(min_value=-0.99, max_value=0),
    r=st.fractions(min_value=0, max_value=0.99),
)
@example(d=2, lam=-0.99, r=0)
@example(d=3, lam=-0.5, r=0.99)
def test_bounds_and_enclosure(d, lam, r):
    """Proved bounds d + 1 + lam <= sigma <= d + 2 + lam; Arb enclosure contains the value."""
    m = SoftPotentialModel(d, lam, r)
    value = sigma(m, digits=15)
    low = m.d + 1 + m.lam
    with mpmath.workdps(30):
        lo = mpmath.mpf(low.numerator) / low.denominator
        assert lo <= value <= lo + 1
    assert sigma_enclosure(m, digits=12).contains(sigma(m, digits=20))


def test_one_dimension_exact():
    """1D: head-on only, p + q = 1, sigma = 2 + lam (Eq. (sigma-1d)) for lam < 0 too."""
    value = sigma(SoftPotentialModel(1, "-0.5", "0.3"), digits=30)
    assert abs(value - mpmath.mpf("1.5")) < mpmath.mpf(10) ** -29


def test_monotone_in_lam_and_r():
    """sigma increases with lam across lam = 0 and with r (certified on a grid by Arb)."""
    for d in (2, 3):
        prev = None
        for lam in ("-0.9", "-0.6", "-0.3", "0", "0.5", "1"):
            enc = sigma_enclosure(SoftPotentialModel(d, lam, "0.5"), digits=10)
            if prev is not None:
                assert prev.upper < enc.lower
            prev = enc
        prev = None
        for r in ("0", "0.3", "0.6", "0.9"):
            enc = sigma_enclosure(SoftPotentialModel(d, "-0.5", r), digits=10)
            if prev is not None:
                assert prev.upper < enc.lower
            prev = enc


def test_quasi_elastic_limit():
    """r -> 1: sigma -> d + 2 + lam (G(2) = -2 p q <mu^(lam/2+1)>/<mu^(lam/2)> -> 0)."""
    value = sigma(SoftPotentialModel(3, "-0.5", "0.999999"), digits=20)
    assert 0 < mpmath.mpf("4.5") - value < mpmath.mpf("1e-5")


def test_grazing_limit_lam_to_minus_one():
    """As lam -> -1 sigma - d - lam tends to a limit in (1, 2): the values settle."""
    s = [
        sigma(SoftPotentialModel(3, lam, 0), digits=15) - 3 - mpmath.mpf(lam)
        for lam in ("-0.99", "-0.999", "-0.9999")
    ]
    assert all(1 < x < 2 for x in s)
    assert abs(s[2] - s[1]) < abs(s[1] - s[0])


@pytest.mark.parametrize(("d", "r"), [(3, 0), (2, "0.5"), ("1.5", "0.9")])
def test_grazing_limit_two_ways(d, r):
    """lim lam -> -1 of sigma: H(s) = 0 against Eq. (main) at lam = -1 + 1e-12."""
    limit = grazing_limit_sigma(d, r, digits=15)
    near = sigma(SoftPotentialModel(d, "-0.999999999999", r), digits=15)
    assert abs(limit - near) < 1e-10
    assert (
        float(Fraction(d)) < limit < float(Fraction(d)) + 1
    )  # the bounds d + 1 + lam, d + 2 + lam at -1


def test_paper_model_still_refuses_negative_lam():
    # the paper's model is 0 <= lam <= 1; sigma(3, "-0.5", 0) is the soft potential since
    # issue 25 (the CLI's reading), tested in tests/collision/test_registry.py
    with pytest.raises(ParameterError, match="lam"):
        PaperModel(3, "-0.5", 0)
    assert sigma(3, "-0.5", 0, digits=15) == sigma(SoftPotentialModel(3, "-0.5", 0), digits=15)


@pytest.mark.parametrize("lam", [-1, "-1.5"])
def test_lam_at_most_minus_one_refused_with_reason(lam):
    with pytest.raises(ParameterError, match=r"lam = .* -1 < lam <= 1.*grazing"):
        SoftPotentialModel(3, lam, 0)


def test_r_out_of_range_refused():
    with pytest.raises(ParameterError, match="r = 1 "):
        SoftPotentialModel(3, "-0.5", 1)
