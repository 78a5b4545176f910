"""phi_d over the documented parameter range: the corners that failed, the grid, the refusal."""

import itertools
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory.cooling import cutoff_d as cd
from cascade_theory.core.params import ParameterError, Params

# one worker for the cut-off tests: solve_cutoff_d caches its verified solutions per process,
# and several tests here solve the same (lam, d, r)
pytestmark = pytest.mark.xdist_group("cutoff_d")

# lam x r grid of the acceptance (d = 2, 3); the solutions are cached by solve_cutoff_d
GRID_LAM = ("1/4", "1/2", "3/4", "1")
GRID_R = ("0", "1/2", "9/10", "19/20")


def _acceptance(sol: cd.CutoffSolution) -> None:
    # issue 15, item 1: relative residual <= 1e-8 at 20 points spread over x, and a
    # second resolution agreeing to 1e-10 (MAX_DIGITS_D = 10 digits)
    assert sol.residual <= 1e-8
    assert sol.error <= 1e-10


@pytest.mark.slow
# ------------------------------------------------- the corners that failed ----
@pytest.mark.parametrize("d", [2, 3])
def test_corner_lam_quarter_r_09_verifies(d):
    # raised VerificationError (resolution difference 4e-7 in 2D) while y_cut sat where
    # omega ~ 2e-6: every psi error was amplified by 1/omega(y_cut) into the omega panels
    sol = cd.solve_cutoff_d("1/4", d, "9/10")
    _acceptance(sol)
    assert cd.phi_d(0, "1/4", d, "9/10") == 1


@pytest.mark.slow
def test_corner_lam_tenth_verifies():
    # raised VerificationError (residual 4e-3 at 2 x_min): the event rule stopped at the mu
    # where the alpha gain reaches x ~ 1, but for lam = 1/10 omega saturates only near
    # y ~ 14, so 0.5% of the gain was missing at the smallest y
    sol = cd.solve_cutoff_d("1/10", 2, 0)
    _acceptance(sol)
    res, err = cd.residual_d(sol, 2.5 * sol.x_min)
    assert abs(res) <= 1e-8 and err <= 1e-8


@pytest.mark.slow
def test_residual_at_independent_points_of_the_hardest_verified_corner():
    # 20 points not those of the built-in check (which uses [2 y_min, Y/1.2] in y)
    sol = cd.solve_cutoff_d("1/4", 2, "19/20")
    lam = float(sol.lam)
    ys = np.exp(np.linspace(math.log(3 * sol.x_min**lam), math.log(sol.x_max**lam / 2), 20))
    worst = max(abs(cd.residual_d(sol, float(y) ** (1 / lam))[0]) for y in ys)
    assert worst <= 1e-8


@pytest.mark.slow
# ------------------------------------------------------------------ the grid ----
@settings(max_examples=4)  # each new grid point is a 5-20 s solve
@given(
    lam=st.sampled_from(GRID_LAM),
    r=st.sampled_from(GRID_R),
    d=st.sampled_from([2, 3]),
    u=st.floats(min_value=0.02, max_value=0.9),
)
@example(lam="1/4", r="19/20", d=2, u=0.02)
@example(lam="1", r="19/20", d=3, u=0.9)
def test_grid_residual_normalisation_and_monotone(lam, r, d, u):
    sol = cd.solve_cutoff_d(lam, d, r)
    _acceptance(sol)
    assert cd.phi_d(0, lam, d, r) == 1
    # a point u of the way through ln y from x_min to x_max: residual, and phi decreasing
    lf = float(sol.lam)
    y_lo, y_hi = sol.x_min**lf, sol.x_max**lf
    y = math.exp(math.log(2 * y_lo) + u * math.log(y_hi / (2.4 * y_lo)))
    x = y ** (1 / lf)
    assert abs(cd.residual_d(sol, x)[0]) <= 1e-8
    assert 0 < sol.phi(x * 1.01) <= sol.phi(x) <= 1  # phi = 1 to 15 digits at small x
    # strictly monotone in the form that keeps relative accuracy (omega small, or psi small)
    if sol.omega(y) < 0.5:
        assert 0 < sol.omega(y) < sol.omega(y * 1.01)
    else:
        assert 0 < sol.psi(y * 1.01) < sol.psi(y)


@pytest.mark.slow
def test_grid_profile_is_monotone_on_a_dense_x_grid():
    # phi_d decreasing and 1 - phi_d increasing on 200 points, 3D lam = 1/2, r = 9/10
    sol = cd.solve_cutoff_d("1/2", 3, "9/10")
    xs = np.exp(np.linspace(math.log(sol.x_min * 1.1), math.log(sol.x_max / 1.1), 200))
    values = [sol.phi(float(x)) for x in xs]
    assert all(b <= a for a, b in itertools.pairwise(values))
    assert values[-1] < 1e-200 and values[0] == 1
    small = [sol.omega(float(x) ** 0.5) for x in xs if sol.omega(float(x) ** 0.5) < 0.5]
    large = [sol.psi(float(x) ** 0.5) for x in xs if sol.omega(float(x) ** 0.5) >= 0.5]
    assert all(b > a for a, b in itertools.pairwise(small))  # 1 - phi to its own digits
    assert all(b < a for a, b in itertools.pairwise(large))  # phi to its own digits
    assert len(small) > 50 and len(large) > 50


# ------------------------------------------------ the corner, now resolved ----
# lam < 1/4 with r >= 9/10 (d = 2, 3) was refused: the 28- and 20-node solutions differed
# by 2.5e-9 at (1/10, 9/10) up to 5 at (1/10, 19/20) (2D) with outer panels of width 1/2.
# Not roundoff: they converge as the outer panels are narrowed (docs/cooling.md, Sec. 3).
CORNER_ACCEPTED = [("1/10", 2, "19/20"), ("1/5", 2, "19/20"), ("1/10", 3, "19/20")]


def _refused(lam, d, r) -> bool:
    # the rule of docs/cooling.md: in lam < 1/4, r >= 9/10, refused unless
    # lam >= 1/10 and r <= 19/20
    lam, r = Fraction(lam), Fraction(r)
    in_corner = d != 1 and lam < Fraction(1, 4) and r >= Fraction(9, 10)
    return in_corner and not (lam >= Fraction(1, 10) and r <= Fraction(19, 20))


@pytest.mark.slow
@pytest.mark.parametrize(("lam", "d", "r"), CORNER_ACCEPTED)
def test_corner_points_verify_with_refined_outer_panels(lam, d, r):
    assert not _refused(lam, d, r)
    sol = cd.solve_cutoff_d(lam, d, r)
    _acceptance(sol)
    assert cd.phi_d(0, lam, d, r) == 1
    # and at points not those of the built-in check, over the whole range of x
    lf = float(sol.lam)
    ys = np.exp(np.linspace(math.log(3 * sol.x_min**lf), math.log(sol.x_max**lf / 1.5), 5))
    assert max(abs(cd.residual_d(sol, float(y) ** (1 / lf))[0]) for y in ys) <= 1e-8


def _params_setup(lam, d, r):
    P = Params(d, lam, r)
    return P, cd._setup(P)


@pytest.mark.slow
def test_half_unit_outer_panels_do_not_resolve_the_corner():
    # the bug: 1/2-wide outer panels, 28 against 20 nodes, (1/10, 2D, 19/20); the check
    # that now refines them must see it (difference far above 10^-MAX_DIGITS_D)
    P, S = _params_setup("1/10", 2, "19/20")
    a, b = cd._make(P, S, 28, 0.5), cd._make(P, S, 20, 0.5)
    assert cd._resolution_error(b, a, cd._check_points(S, 40)) > 1e-6
    assert cd.solve_cutoff_d("1/10", 2, "19/20").outer_width < 0.5


@pytest.mark.slow
def test_corner_value_is_the_limit_of_the_refinement():
    # the refined solution against one on outer panels half as wide again, 36 nodes:
    # a finer discretisation of the same equation agrees to 1e-10
    sol = cd.solve_cutoff_d("1/5", 2, "19/20")
    fine = cd._make(*_params_setup("1/5", 2, "19/20"), 36, sol.outer_width / 2)
    ys = np.exp(np.linspace(math.log(2 * sol.x_min**0.2), math.log(sol.x_max**0.2 / 1.2), 15))
    for y in ys:
        a, b = (sol.omega(y), fine.omega(y)) if sol.omega(y) < 0.5 else (sol.psi(y), fine.psi(y))
        assert abs(a / b - 1) < 1e-10


@settings(max_examples=10)
@given(
    lam=st.fractions(Fraction(1, 100), Fraction(1, 4)),
    r=st.fractions(Fraction(9, 10), Fraction(999, 1000)),
    d=st.sampled_from([2, 3]),
)
@example(lam=Fraction(1, 10), r=Fraction(99, 100), d=2)  # measured: 1.3e-6
@example(lam=Fraction(1, 20), r=Fraction(19, 20), d=2)  # measured: 7.1e-7
@example(lam=Fraction(2499, 10000), r=Fraction(951, 1000), d=3)
@example(lam=Fraction(99, 1000), r=Fraction(9, 10), d=3)
def test_refusal_is_the_rest_of_the_corner(lam, r, d):
    if not _refused(lam, d, r):
        return  # solved, not refused (each solve is 30-90 s: tested above)
    name = "r" if r > Fraction(19, 20) else "lam"
    with pytest.raises(ParameterError, match=rf"^{name} = ") as info:
        cd.phi_d(1, lam, d, r)
    assert "do not resolve" in str(info.value)
    assert ("0 <= r <= 19/20" if name == "r" else "1/10 <= lam") in str(info.value)


@pytest.mark.slow
def test_refusal_is_only_the_corner():
    # the rectangle lam < 1/4, r >= 9/10 is unchanged; inside it lam >= 1/10, r <= 19/20
    # is solved (above) and its edges outside it are solved: lam = 1/4, and r = 4/5
    assert cd.UNVERIFIED_CORNER == (Fraction(1, 4), Fraction(9, 10))
    assert cd.CORNER_RESOLVED == (Fraction(1, 10), Fraction(19, 20))
    _acceptance(cd.solve_cutoff_d("1/4", 2, "19/20"))
    _acceptance(cd.solve_cutoff_d("1/10", 2, "4/5"))


# reference: phi_d and 1 - phi_d of the solver before the outer refinement (commit
# cc3f9a8), there verified to residual 1e-8 and resolution 1e-10: the 32 grid points are
# resolved at the first outer width (1/2), so their values must not move.
PINNED = [
    ("1/4", 2, "19/20", "332128", "0.03679504549", False),
    ("1/4", 2, "19/20", "2.0758e+08", "2.06439402e-36", False),
    ("1/4", 2, "19/20", "0.00020758", "2.524705363e-25", True),
    ("1", 3, "9/10", "3.31759", "0.1360093846", False),
    ("1", 3, "9/10", "175", "6.285138515e-147", False),
    ("1", 3, "9/10", "0.016588", "8.313209874e-10", True),
    ("1/2", 2, "0", "27.7286", "0.1194867787", False),
    ("1/2", 2, "0", "0.000693216", "1.805216906e-12", True),
    ("1/4", 3, "9/10", "219501", "0.03695478819", False),
    ("1/4", 3, "9/10", "7.50312e+09", "1.774467978e-118", False),
]


@pytest.mark.slow
@pytest.mark.parametrize(("lam", "d", "r", "x", "ref", "deficit"), PINNED)
def test_grid_values_unchanged_by_the_refinement(lam, d, r, x, ref, deficit):
    value = (cd.one_minus_phi_d if deficit else cd.phi_d)(x, lam, d, r)
    assert abs(value / mpmath.mpf(ref) - 1) < 1e-9  # 10 digits, rounded
    assert cd.solve_cutoff_d(lam, d, r).outer_width == 0.5


@pytest.mark.slow
# ----------------------------------------------------------- asymptotics ----
@pytest.mark.parametrize(("d", "a"), [(2, 4 / 3), (3, 8 / 3)])
def test_tail_rate_extrapolated_hard_spheres(d, a):
    # a = 4/3 (2D), 8/3 (3D) from the closed form (docs/cooling.md, Sec. 2); the
    # extrapolation in y^-nu removes the O(y^-nu) correction that the Y/2 value carries (0.5%)
    A = cd.measure_asymptotics(1, d, 0)
    assert abs(A.tail_rate_extrapolated / a - 1) < 1e-4
    assert abs(A.tail_rate_measured / a - 1) > 1e-3  # the uncorrected value is visibly off


def test_tail_rate_profile_approaches_a_from_below_3d():
    sol = cd.solve_cutoff_d(1, 3, 0)
    prof = cd.tail_rate_profile(sol, [20.0, 80.0, 320.0])
    assert prof[0] < prof[1] < prof[2] < 8 / 3 * (1 + 1e-4)


@pytest.mark.slow
def test_phi_d_precision_is_restored():
    with mpmath.workdps(15):
        cd.phi_d("0.5", 1, 2, 0)
    assert mpmath.mp.dps == 15
