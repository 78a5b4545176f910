"""Which of the paper's results survive in a binary mixture (issue 14, model 3).

The quasi-elastic limit is checked against the physics: at r = 1 no energy is lost, so
the energies m_k v^2 are a fixed vector of T(2) (Collatz-Wielandt, docs/mixtures.md)
and sigma = d + 2 + lam for any masses; monotonicity in r is certified on a grid by
ordered, disjoint enclosures.
"""

from fractions import Fraction
from itertools import pairwise

import mpmath
import pytest

from cascade_theory import sigma, sigma_species_certified
from cascade_theory.collision.species import SpeciesMixture

CASES = [(3, 1, (1, 10), ("0.5", "0.5")), (2, 0, (1, 4), ("0.1", "0.9"))]


@pytest.mark.parametrize(("d", "lam", "masses", "fractions"), CASES)
def test_quasi_elastic_limit_is_d_plus_2_plus_lam(d, lam, masses, fractions):
    model = SpeciesMixture(d, lam, "0.999999999999", list(masses), list(fractions))
    limit = Fraction(d) + 2 + Fraction(lam)
    gap = mpmath.mpf(limit.numerator) / limit.denominator - sigma(model, digits=20)
    assert 0 < gap < 1e-10  # first order in 1 - r = 1e-12, coefficient O(1)


@pytest.mark.slow
@pytest.mark.parametrize(("d", "lam", "masses", "fractions"), CASES)
def test_sigma_certified_increasing_in_r(d, lam, masses, fractions):
    encs = []
    for r in ("0", "0.3", "0.6", "0.9"):
        model = SpeciesMixture(d, lam, r, list(masses), list(fractions))
        encs.append(sigma_species_certified(model, 10)[1])
    for a, b in pairwise(encs):
        with mpmath.workdps(30):
            assert a.upper < b.lower, (a, b)  # proved: sigma(r_i) < sigma(r_{i+1})
