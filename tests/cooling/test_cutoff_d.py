"""The cut-off scaling function phi_d in d = 1, 2, 3 (cascade_theory.cooling.cutoff_d)."""

import dataclasses
import math

import mpmath
import numpy as np
import pytest
import sympy
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.cooling import cutoff_d as cd
from cascade_theory.cooling.cutoff import a_n, one_minus_phi, phi
from cascade_theory.core.params import ParameterError
from cascade_theory.driven.exponent import sigma

# one worker for the cut-off tests: solve_cutoff_d caches its verified solutions per process,
# and several tests here solve the same (lam, d, r)
pytestmark = pytest.mark.xdist_group("cutoff_d")


# ------------------------------------------------------------- derivation ----
def test_ansatz_turns_eq_lbe_into_the_scaling_equation():
    # Eq. (lbe) with f = v^-sigma phi(v/V), V' = -c V^(1+lam): each gain term with
    # stretch a becomes x^lam a^(sigma-d-lam) phi(x/a) and df/dt becomes c x phi'(x),
    # both times v^-sigma V^lam: c phi' = x^(lam-1) <...> (docs/cooling.md).
    v, c, lam, sig, d, a, x = sympy.symbols("v c lam sigma d a x", positive=True)
    t = sympy.Symbol("t")
    V = sympy.Function("V")(t)
    ph = sympy.Function("phi")

    def f(w):
        return w ** (-sig) * ph(w / V)

    dfdt = sympy.diff(f(v), t).subs(sympy.Derivative(V, t), -c * V ** (1 + lam))
    gain = v**lam * a ** (-(d + lam)) * f(v / a)
    lhs = sympy.simplify((dfdt / v ** (-sig) / V**lam).subs(v, x * V))
    rhs = sympy.simplify((gain / v ** (-sig) / V**lam).subs(v, x * V))
    assert sympy.simplify(lhs - c * x * sympy.Derivative(ph(x), x).doit()) == 0
    assert sympy.simplify(rhs - x**lam * a ** (sig - d - lam) * ph(x / a)) == 0


@pytest.mark.parametrize("lam", [1, "1/2"])
def test_normalisation_is_the_papers_in_1d(lam):
    # Sec. VII: c = 2^-lam / lam for d = 1, p = q = 1/2
    sol = cd.solve_cutoff_d(lam, 1, 0)
    lam_f = float(sympy.Rational(str(lam)))
    assert sol.c == pytest.approx(2**-lam_f / lam_f, rel=1e-14)


@pytest.mark.slow
def test_haff_constant_in_3d_hard_spheres():
    # c = 2^-lam <mu^(lam/2)> / lam; <|cos theta|> = 1/2 in 3D, so c = 1/4 at lam = 1
    assert cd.solve_cutoff_d(1, 3, 0).c == pytest.approx(0.25, rel=1e-14)


# ------------------------------------------------------- 1D reproduced ----
@pytest.mark.parametrize("lam", [1, "1/2", "1/4"])
@pytest.mark.parametrize("x", ["0.01", "0.3", "1", "3", "20"])
def test_1d_exact_series_reproduced(lam, x):
    # reference: the exact series of Eq. (phix-g), cutoff.phi (independent method)
    exact = phi(x, lam, digits=15)
    assert abs(cd.phi_d(x, lam, 1, 0) / exact - 1) < 1e-10


@given(x=st.floats(min_value=0.0, max_value=60.0))
@example(x=0.0)
@example(x=60.0)
@example(x=1e-9)
def test_1d_hard_spheres_over_x(x):
    exact = phi(x, 1, digits=15)
    got = cd.phi_d(x, 1, 1, 0)
    assert abs(got - exact) <= 1e-10 * exact


def test_1d_tail_amplitude_is_a1():
    # phi e^(2x) -> a_1 = 3.46275 (Sec. VII; cutoff.a_n), no power prefactor in 1D
    sol = cd.solve_cutoff_d(1, 1, 0)
    ratio = sol.psi(50) * mpmath.exp(100)
    assert abs(ratio / a_n(1, 1, digits=15) - 1) < 1e-10


def test_1d_deficit_is_not_a_power_law():
    # 1D: 1 - phi ~ exp[-A (ln 1/x)^2] (Sec. VII): the local log-slope grows like ln(1/x)
    slopes = []
    for x in ("2^-6", "2^-12"):
        h = mpmath.mpf("1e-3")
        xv = mpmath.mpf(2) ** (-6 if x == "2^-6" else -12)
        up = one_minus_phi(xv * mpmath.exp(h), 1, digits=20)
        down = one_minus_phi(xv * mpmath.exp(-h), 1, digits=20)
        slopes.append(float(mpmath.log(up / down) / (2 * h)))
    assert slopes[1] > 1.5 * slopes[0]


@pytest.mark.slow
# ------------------------------------------------------ acceptance, d > 1 ----
@pytest.mark.parametrize(("lam", "d", "r"), [(1, 3, 0), ("1/2", 2, "1/2")])
def test_verified_solution(lam, d, r):
    sol = cd.solve_cutoff_d(lam, d, r)
    assert sol.residual <= 1e-8
    assert sol.error <= 1e-10
    assert cd.phi_d(0, lam, d, r) == 1


@pytest.mark.slow
def test_residual_at_20_points_independent_of_the_verification():
    # 20 points spread over x (not those of the built-in check), mpmath quadrature
    # over Eq. (g) on the interpolant
    sol = cd.solve_cutoff_d("1/2", 2, "1/2")
    xs = np.exp(np.linspace(math.log(3 * sol.x_min), math.log(sol.x_max / 2), 20))
    worst = max(abs(cd.residual_d(sol, float(x))[0]) for x in xs)
    assert worst <= 1e-8


@pytest.mark.slow
def test_residual_has_power():
    # a relative perturbation of 1e-6 of the nodal values must show in the residual
    sol = cd.solve_cutoff_d(1, 3, 0)
    wobble = 1 + 1e-6 * np.sin(np.arange(sol.values.size))
    bad = dataclasses.replace(sol, values=sol.values * wobble)
    assert abs(cd.residual_d(bad, "0.7")[0]) > 1e-8
    assert abs(cd.residual_d(sol, "0.7")[0]) < 1e-12


@pytest.mark.slow
def test_solution_of_other_r_fails_the_equation():
    # the r = 0 solution checked against the equation of r = 0.1 (same grid otherwise)
    sol = cd.solve_cutoff_d(1, 3, 0)
    other = cd.solve_cutoff_d(1, 3, "0.1", verify=False)
    mixed = dataclasses.replace(other, values=sol.values)
    assert abs(cd.residual_d(mixed, "0.7")[0]) > 1e-4


# -------------------------------------------------------------- asymptotics ----
def test_tail_power_closed_form():
    # a = K Gamma(nu) (K lam (1-p^2)/2)^-nu / B(nu, (d-1)/2); 3D hard spheres, r = 0:
    # K = 2, nu = 1, B(1, 1) = 1: a = 2 / (3/4) = 8/3; 2D: B(1, 1/2) = 2, a = 4/3
    assert cd.tail_power(1, 3, 0) == pytest.approx(8 / 3, rel=1e-14)
    assert cd.tail_power(1, 2, 0) == pytest.approx(4 / 3, rel=1e-14)


@pytest.mark.slow
def test_large_and_small_x_forms_measured_3d():
    A = cd.measure_asymptotics(1, 3, 0)
    # tail: (ln phi e^(2x))' y^nu -> a = 8/3, corrections O(1/y) at y = 175
    assert abs(A.tail_rate_measured / (8 / 3) - 1) < 0.01
    assert abs(A.nu_measured - 1) < 0.01
    # small x: 1 - phi ~ C x^(s + 3), s = sigma(3, 1, 0) - 4 from Eq. (main)
    s = float(sigma(3, 1, 0, digits=20)) - 4
    assert abs(A.small_power_measured - (s + 3)) < 1e-3
    # amplitude C: the alpha-gain source integral over the whole solution, a
    # different functional of the solution than omega near x = 0
    assert abs(A.small_amplitude_predicted / A.small_amplitude - 1) < 1e-4


@pytest.mark.slow
def test_tail_rate_below_hard_spheres():
    # lam = 1/2, d = 2, r = 1/2 (p = 1/4): a = K Gamma(nu) (K lam (1 - p^2)/2)^-nu / B(nu, (d-1)/2)
    # with K = 2^lam, nu = (lam + 1)/2 (docs/cooling.md, Sec. 2), evaluated here in mpmath at
    # 30 digits: 1.655546688922...; the lam inside the bracket is a factor lam^-nu = 1.68 here,
    # invisible at lam = 1. The solved phi_d's own tail, (ln psi e^(K y))' y^nu extrapolated in
    # y^-nu, must approach it: at lam = 1/2 the extrapolation leaves a 0.5% correction of higher
    # order (y^-2nu is not far from y^-nu), hence the 2% tolerance.
    with mpmath.workdps(30):
        lam, d, p = mpmath.mpf(1) / 2, 2, mpmath.mpf(1) / 4
        K, nu = 2**lam, (lam + 1) / 2
        a = K * mpmath.gamma(nu) * (K * lam * (1 - p**2) / 2) ** -nu / mpmath.beta(nu, (d - 1) / 2)
    assert cd.tail_rate(0.5, 2.0, 0.25) == pytest.approx(float(a), rel=1e-13)
    A = cd.measure_asymptotics("1/2", 2, "1/2")
    assert A.tail_rate == pytest.approx(float(a), rel=1e-13)
    assert abs(A.tail_rate_extrapolated / float(a) - 1) < 0.02
    assert abs(A.nu_measured - 0.75) < 0.01  # the exponent of y in the tail rate's decay


def test_small_x_power_formula():
    # s + 1 + 2 lam with s from Eq. (main): 2D, lam = 1/2, r = 1/2
    s = float(sigma(2, "1/2", "1/2", digits=20)) - 2.5
    assert cd.small_x_power("1/2", 2, "1/2") == pytest.approx(s + 2, rel=1e-14)


# --------------------------------------------------------------- bad input ----
@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"lam": 0, "d": 2, "r": 0}, "lam"),
        ({"lam": 1, "d": 4, "r": 0}, "d"),
        ({"lam": 1, "d": 2, "r": 1}, "r"),
    ],
)
def test_bad_parameters(kwargs, name):
    with pytest.raises(ParameterError, match=rf"^{name} = "):
        cd.solve_cutoff_d(**kwargs)


def test_bad_x_and_digits():
    with pytest.raises(ParameterError, match=r"^x = "):
        cd.phi_d(-1, 1, 1, 0)
    with pytest.raises(ParameterError, match=r"^x = "):
        cd.phi_d(1e6, 1, 1, 0)
    with pytest.raises(ParameterError, match=r"^digits = "):
        cd.phi_d(1, 1, 1, 0, digits=cd.MAX_DIGITS_D + 1)


@pytest.mark.parametrize(("lam", "d"), [(1.0, 2.0), (0.5, 3.0), (0.25, 2.0)])
@pytest.mark.parametrize("mu", [1e-6, 0.3, 0.999])
def test_event_density_is_eq_g_times_the_rate_weight(lam, d, mu):
    # reference: the collision module's Eq. (g) density, rate weight and <mu^(lam/2)>
    from cascade_theory.collision import angular_weight, mean_mu_power_mp, rate_weight

    ref = (
        angular_weight(mpmath.mpf(mu), d)
        * rate_weight(mpmath.mpf(mu), mpmath.mpf(lam))
        / mean_mu_power_mp(mpmath.mpf(lam) / 2, d)
    )
    assert float(cd.event_density(mu, lam, d)) == pytest.approx(float(ref), rel=1e-13)


# ------------------------------------------------------------ log_slope ----
@given(power=st.floats(-5, 40), y=st.floats(1e-6, 1e6))
@example(power=30.8, y=1e-2)  # the rho of lam = 1/10, r = 19/20 (2D), deep in the omega panels
@example(power=0.0, y=1.0)
def test_log_slope_of_a_power_is_the_power(power, y):
    # closed form: ln y^k is linear in ln y, so the central difference is exact up to rounding
    # of the two logarithms (|k ln y| 1e-16 / 2h < 1e-10)
    assert abs(cd.log_slope(lambda t: mpmath.mpf(t) ** power, y) - power) < 1e-8 * (1 + abs(power))


@pytest.mark.parametrize("y", [0.5, 3.0, 40.0])
def test_log_slope_is_in_ln_y(y):
    # closed form: d ln e^y / d ln y = y; the central difference in ln y with step h gives
    # y sinh(h)/h = y (1 + h^2/6), h = 1e-3 (a derivative in y would give 1, in ln f alone y/y)
    assert cd.log_slope(mpmath.exp, y) == pytest.approx(y * math.sinh(1e-3) / 1e-3, rel=1e-10)


@pytest.mark.parametrize("y", [0.0, -1.0])
def test_log_slope_refuses_nonpositive_y(y):
    with pytest.raises(ParameterError, match=r"^y = "):
        cd.log_slope(mpmath.exp, y)
