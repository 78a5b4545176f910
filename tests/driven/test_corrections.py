"""The spectrum of Eq. (root) continued to complex kappa, and the window's correction exponents.

References: Eq. (main) (its real root is sigma - d - lam, from ``cascade_theory.sigma``);
an independent quadrature of <alpha^kappa + beta^kappa> over the Beta law of mu (Eq. (g));
the 1D lattice Phi = 2^(1 - kappa) in closed form.
"""

import mpmath
import pytest

import cascade_theory as ct
from cascade_theory.core.params import ParameterError
from cascade_theory.driven.corrections import (
    correction_roots,
    phi_spectrum,
    window_exponents,
    zero_count,
)


def _quadrature(kappa, d, lam, r):
    """<alpha^kappa + beta^kappa> - 1 by quadrature over mu ~ Beta((lam+1)/2, (d-1)/2)."""
    p = (1 - mpmath.mpf(r)) / 2
    a, b = (mpmath.mpf(lam) + 1) / 2, (mpmath.mpf(d) - 1) / 2

    def density(mu):
        return mu ** (a - 1) * (1 - mu) ** (b - 1) / mpmath.beta(a, b)

    def stretch(mu):  # alpha = (1-p) mu^(1/2), beta = (1 - (1 - p^2) mu)^(1/2), Eq. (sp)
        return ((1 - p) * mpmath.sqrt(mu)) ** kappa + (1 - (1 - p**2) * mu) ** (kappa / 2)

    return mpmath.quad(lambda mu: stretch(mu) * density(mu), [0, 0.5, 1]) - 1


@pytest.mark.parametrize(("d", "lam", "r"), [(2, 1, 0), (3, 1, "0.5"), (2, 0, 0), (3, "0.5", 0)])
def test_phi_spectrum_matches_an_independent_quadrature_off_the_real_axis(d, lam, r):
    kappa = mpmath.mpc("0.6", "3.3")  # off the real axis, mild endpoint powers for quad
    with mpmath.workdps(30):
        assert abs(phi_spectrum(kappa, d, lam, r) - _quadrature(kappa, d, lam, r)) < 1e-12


def test_the_real_root_is_eq_main_and_1d_is_the_lattice():
    with mpmath.workdps(30):
        s = ct.sigma(3, 1, "0.5", digits=30) - 4
        assert abs(phi_spectrum(s, 3, 1, "0.5")) < 1e-25
        k = mpmath.mpc(1, 2 * mpmath.pi / mpmath.log(2))  # 1D, r = 0: 2^(1 - kappa) = 1
        assert abs(phi_spectrum(k, 1, 1, 0)) < 1e-25


@pytest.mark.slow
def test_nearest_complex_root_of_2d_hard_spheres_is_a_root_and_nearest():
    roots = correction_roots(2, 1, 0, digits=20)
    k1 = roots[0]
    with mpmath.workdps(30):
        assert abs(phi_spectrum(k1, 2, 1, 0)) < 1e-18  # a root at a second precision
    assert all(z.real <= k1.real for z in roots)
    s = float(ct.sigma(2, 1, 0, digits=15)) - 3
    # the argument principle: one zero in a box around k1, none between it and s
    assert zero_count(2, 1, 0, (k1.real - 0.2, k1.real + 0.2, k1.imag - 0.5, k1.imag + 0.5)) == 1
    assert zero_count(2, 1, 0, (k1.real + 0.2, s - 0.2, 0.25, 30)) == 0


@pytest.mark.slow
def test_window_exponents_follow_sigma():
    # 2D Maxwell molecules: (sigma - d)/4 with sigma of Eq. (main) is the smallest of the three
    w = window_exponents(2, 0, 0)
    sigma = float(ct.sigma(2, 0, 0, digits=15))
    assert w["nonlinear"] == pytest.approx((sigma - 2) / 4, abs=1e-12)
    assert w["leading"] == min(w["core"], w["nonlinear"], w["injection"]) == w["nonlinear"]
    assert w["core"] == 0.5 and 0.5 < w["injection"] < 1


def test_one_dimension_is_refused_by_the_root_search():
    with pytest.raises(ParameterError, match="d = 1"):
        correction_roots(1, 1, 0)
    w = window_exponents(1, 1, 0)  # the lattice: no decaying injection term
    assert w["injection"] == 0.0 and w["leading"] == 0.5
