"""Which of the paper's results survive a power-law angle weight w(mu) = mu^k (issue 14, model 2).

Monotonicity in r is certified on a grid by disjoint, ordered Arb enclosures; the
quasi-elastic limit is checked against the physics (at r = 1 no energy is lost, so
M_2 = 0 and sigma = d + 2 + lam whatever the weight, Eq. (ineq) with s = 2).
"""

from fractions import Fraction
from itertools import pairwise

import mpmath
import pytest

from cascade_theory import sigma, sigma_enclosure
from cascade_theory.collision.angles import AngleModel, PowerAngleLaw

RS = ("0", "0.25", "0.5", "0.75", "0.9")


@pytest.mark.slow
@pytest.mark.parametrize(("d", "lam", "k"), [(3, 1, "1"), (3, 1, "-1/4"), (2, "1/2", "2")])
def test_sigma_certified_increasing_in_r(d, lam, k):
    encs = [sigma_enclosure(AngleModel(d, lam, r, PowerAngleLaw(k)), digits=12) for r in RS]
    for a, b in pairwise(encs):
        assert a.upper < b.lower, (a, b)  # proved: sigma(r_i) < sigma(r_{i+1})


@pytest.mark.parametrize(("d", "lam", "k"), [(3, 1, "1"), (3, 1, "-1/4"), (2, "1/2", "2")])
def test_quasi_elastic_limit_is_d_plus_2_plus_lam(d, lam, k):
    # 1 - r = 1e-12: sigma = d + 2 + lam - O(1e-12) (first order in 1 - r, coefficient O(1))
    value = sigma(AngleModel(d, lam, "0.999999999999", PowerAngleLaw(k)), digits=20)
    limit = Fraction(d) + 2 + Fraction(lam)
    gap = mpmath.mpf(limit.numerator) / limit.denominator - value
    assert 0 < gap < 1e-10
