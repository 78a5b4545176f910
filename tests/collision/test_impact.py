"""The impact average over Eq. (g): closed forms, and a verified-or-raise quadrature."""

from fractions import Fraction

import mpmath
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.collision import PaperModel
from cascade_theory.collision.averages import mean_mu_power_mp
from cascade_theory.collision.impact import impact_average_mp
from cascade_theory.core.precision import VerificationError


@given(st.sampled_from([2, 3, 5]), st.fractions(0, 3, max_denominator=8))
@example(2, Fraction(0))
@example(3, Fraction(1, 2))
def test_mu_powers_against_the_beta_function_closed_form(d, a):
    # <mu^a> over Eq. (g) = B(a + 1/2, (d-1)/2) / B(1/2, (d-1)/2) (mean_mu_power_mp, a closed form)
    with mpmath.workdps(30):
        got = impact_average_mp(lambda mu: mu**a, Fraction(d))
        ref = mean_mu_power_mp(mpmath.mpf(a.numerator) / a.denominator, d)
        assert abs(got - ref) <= mpmath.mpf(10) ** -27 * ref


def test_paper_event_average_of_one_is_the_mean_rate_weight():
    # <mu^(lam/2)> over Eq. (g): Beta-function closed form, d = 3, lam = 1: <|cos|> = 1/2
    with mpmath.workdps(40):
        got = PaperModel(3, 1, 0).event_average_mp(lambda a, b: 1)
        assert abs(got - mpmath.mpf(1) / 2) <= mpmath.mpf(10) ** -37
        got = PaperModel(2, "1/2", "3/10").event_average_mp(lambda a, b: 1)
        assert abs(got - mean_mu_power_mp(mpmath.mpf(1) / 4, 2)) <= mpmath.mpf(10) ** -37


def test_a_kink_is_refused_not_returned_inaccurate():
    # |mu - 0.3| has a kink inside the low interval: tanh-sinh's error estimate there is
    # about 1e-7 at 20 digits, the value off by about 1e-6 (it used to be returned as is)
    with mpmath.workdps(20), pytest.raises(VerificationError, match="not verified"):
        impact_average_mp(lambda mu: abs(mu - mpmath.mpf("0.3")), Fraction(3))


@pytest.mark.parametrize("k", [10, 20])
def test_head_on_peak_resolved(k):
    # fn = 1/beta at p = 2^-k peaks at mu = 1 with width p^2. Closed form in 3D, lam = 1
    # (mu = c^2, c uniform on [0, 1], rate weight c): int_0^1 c / sqrt(1 - (1 - p^2) c^2) dc
    # = (1 - p) / (1 - p^2) = 1 / (1 + p)
    with mpmath.workdps(30):
        p = mpmath.mpf(2) ** -k
        model = PaperModel(3, 1, 1 - Fraction(2, 2**k))  # p = (1 - r) / 2
        got = model.event_average_mp(lambda a, b: 1 / b)
        assert abs(got - 1 / (1 + p)) <= mpmath.mpf(10) ** -26


def test_head_on_peak_too_narrow_is_refused():
    # p = 2^-60: width p^2 ~ 1e-36, below what tanh-sinh resolves at 30 digits; the
    # average is refused (before the check it was returned, wrong in the 18th digit)
    with mpmath.workdps(30), pytest.raises(VerificationError):
        PaperModel(3, 1, 1 - Fraction(2, 2**60)).event_average_mp(lambda a, b: 1 / b)
