"""Velocity-dependent restitution (issue 14, model 5): the adiabatic prediction only."""

from __future__ import annotations

import itertools

import mpmath
import pytest

from cascade_theory import sigma
from cascade_theory.collision.restitution import AdiabaticModel, ViscoelasticLaw
from cascade_theory.core.params import ParameterError
from tests.collision.laws import ConstantLaw


def test_constant_law_reproduces_eq_main():
    """r(g_n) = 0.5: the quadrature path against Eq. (main), 20 digits."""
    value = sigma(AdiabaticModel(3, 1, ConstantLaw("0.5"), 7), digits=20)
    assert mpmath.nstr(value, 20) == mpmath.nstr(sigma(3, 1, "0.5", digits=20), 20)


@pytest.mark.slow
def test_viscoelastic_local_exponent_falls_with_speed():
    """Faster impacts are more inelastic: sigma(v) decreases, from d + 2 + lam as v -> 0."""
    law = ViscoelasticLaw("0.2")
    values = [sigma(AdiabaticModel(3, 1, law, v), digits=12) for v in ("1e-6", "1", "100", "1000")]
    assert all(a > b for a, b in itertools.pairwise(values))
    assert 6 - values[0] < 0.1  # r(g) >= 1 - 0.2 (1e-6)^(1/5) = 0.987 for every impact
    assert all(5 <= x <= 6 for x in values)  # proved bounds: per event M_1 >= 0 >= M_2


def test_law_leaving_the_unit_interval_refused():
    with pytest.raises(ParameterError, match=r"^r\(g_n\) = "):
        AdiabaticModel(3, 1, ViscoelasticLaw("0.2"), 10**5)
