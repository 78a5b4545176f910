"""The mixture cascade's rate tables against the theory's nu_kj, for unequal radii.

Reference: the rate of a species-k projectile meeting species-j targets is
``nu_kj v^lam mu^(lam/2)`` with ``nu_kj = x_j ((R_k + R_j)/2)^(d-1)`` (the collision
cross-section of two spheres of radii R_k, R_j; docs/mixtures.md), and in 3D for hard spheres
``<mu^(1/2)> = int_0^1 mu^(1/2) mu^(-1/2)/2 dmu = 1/2`` over Eq. (g). With equal radii every
factor ``((R_k + R_j)/2)^(d-1)`` is 1, so only unequal radii can see it.
"""

import numpy as np
import pytest

from cascade_theory.collision.species import SpeciesMixture, _cascade_tables


def test_rates_and_target_choice_follow_nu_kj_for_unequal_radii():
    # x = (3/10, 7/10), R = (1, 3), d = 3: nu = [[0.3 * 1^2, 0.7 * 2^2], [0.3 * 2^2, 0.7 * 3^2]]
    #                                        = [[0.3, 2.8], [1.2, 6.3]] (by hand)
    model = SpeciesMixture(3, 1, "1/2", [1, 4], ["0.3", "0.7"], [1, 3])
    cum, a, c, rate, h = _cascade_tables(model, 1.5)
    nu = np.array([[0.3, 2.8], [1.2, 6.3]])
    assert rate == pytest.approx(nu.sum(axis=1) * 0.5, rel=1e-14)  # [1.55, 3.75]
    assert cum[:, 0] == pytest.approx([0.3 / 3.1, 1.2 / 7.5], rel=1e-14)  # P(target species 0)
    assert cum[:, 1] == pytest.approx([1.0, 1.0], rel=1e-14)
    # the stretch factors: a_kj = (1 + r) m_k/(m_k + m_j), c_kj = (m_k - r m_j)/(m_k + m_j)
    assert a == pytest.approx(np.array([[0.75, 0.3], [1.2, 0.75]]), rel=1e-14)
    assert c == pytest.approx(np.array([[0.25, -0.2], [0.7, 0.25]]), rel=1e-14)
    assert np.all(h > 0) and h.max() == 1.0  # a Perron vector, scaled
