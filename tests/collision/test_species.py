"""Polydisperse mixtures (issue 14, model 3): cascade_theory.collision.species."""

import itertools
import math
import time
from fractions import Fraction
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory import ParameterError, root_function, sigma, sigma_species_certified
from cascade_theory.collision import angular_weight
from cascade_theory.collision.species import (
    SpeciesMixture,
    species_stretching_expressions,
)
from cascade_theory.core.precision import arb_workdps
from cascade_theory.outputs.mixture_table import binary_mixture_table, render_binary_table
from cascade_theory.sim.cascade import mixture_cascade

TABLES = Path(__file__).resolve().parents[2] / "tables"


def rel_close(a, b, digits):
    with mpmath.workdps(digits + 10):
        return abs(a - b) <= mpmath.mpf(10) ** (-digits) * abs(b)


# ---- the collision rule of two species -------------------------------------------------
def test_sympy_factors_are_the_issue_formulas():
    # issue 14: target (1 + r) m_k/(m_k + m_j), projectile (m_k - r m_j)/(m_k + m_j)
    a, c = species_stretching_expressions()
    m1, m2, r = sympy.symbols("m1 m2 r", positive=True)
    assert sympy.simplify(a - (1 + r) * m1 / (m1 + m2)) == 0
    assert sympy.simplify(c - (m1 - r * m2) / (m1 + m2)) == 0
    # equal masses: 1 - p and p with p = (1 - r)/2 (Eq. (sp))
    assert sympy.simplify(a.subs(m2, m1) - (1 + r) / 2) == 0
    assert sympy.simplify(c.subs(m2, m1) - (1 - r) / 2) == 0


def test_stretches_from_a_vector_collision():
    # Independent: solve momentum conservation and the restitution law for 3D vectors with
    # numpy; the speeds must be alpha = a mu^(1/2) |u| and beta = [1 - (1 - c^2) mu]^(1/2) |u|.
    rng = np.random.default_rng(7)
    m = SpeciesMixture(3, 1, "0.3", [1, 7], ["0.5", "0.5"])
    for k, j in itertools.product(range(2), repeat=2):
        mk, mj, r = float(m.masses[k]), float(m.masses[j]), 0.3
        u, n = rng.normal(size=3), rng.normal(size=3)
        n /= np.linalg.norm(n)
        g = u @ n
        # unknowns: normal velocities after, (v1n, v2n); m_k g = m_k v1n + m_j v2n, v1n - v2n = -r g
        v1n, v2n = np.linalg.solve([[mk, mj], [1, -1]], [mk * g, -r * g])
        proj, targ = u - g * n + v1n * n, v2n * n
        mu = g**2 / (u @ u)
        alpha = float(m.target_factor(k, j)) * np.sqrt(mu) * np.linalg.norm(u)
        beta = np.sqrt(1 - (1 - float(m.projectile_factor(k, j)) ** 2) * mu) * np.linalg.norm(u)
        assert np.isclose(np.linalg.norm(targ), alpha, rtol=1e-12)
        assert np.isclose(np.linalg.norm(proj), beta, rtol=1e-12)
        # energy lost, never gained (Eq. (ineq) b, mass-weighted)
        assert mk * proj @ proj + mj * targ @ targ <= mk * u @ u + 1e-12


def test_heavy_projectile_gives_a_light_target_more_speed():
    m = SpeciesMixture(3, 1, "0.5", [1, 10], ["0.5", "0.5"])
    assert m.target_factor(1, 0) == Fraction(15, 11)  # (1 + 1/2) 10/11 > 1
    _, _, a, _ = m.sample_events(np.random.default_rng(3), 20000)
    assert a.max() > 1.2  # alpha = a mu^(1/2) exceeds 1 for head-on impacts


# ---- degenerate cases: Eq. (main) to every digit ------------------------------------------
@pytest.mark.parametrize(
    ("d", "lam", "r", "digits"),
    [
        (3, 1, "0.5", 50),
        (2, 0, 0, 30),
        ("2.5", "0.3", "0.9", 30),
        (2, 1, "0.99", 40),
        (1, 1, 0, 20),
    ],
)
def test_one_species_is_eq_main(d, lam, r, digits):
    one = sigma(SpeciesMixture(d, lam, r, ["2.5"], [1], ["0.7"]), digits=digits)
    ref = sigma(d, lam, r, digits=digits + 5)  # closed form, Eq. (main)
    assert rel_close(one, ref, digits)


@pytest.mark.parametrize(
    ("d", "lam", "r", "fractions", "radii"),
    [
        (3, 1, "0.5", ["0.2", "0.8"], [1, 3]),
        (2, 0, "0.1", ["0.25", "0.25", "0.5"], [1, 2, 5]),
        ("1.5", "0.5", 0, ["0.9", "0.1"], None),
    ],
)
def test_equal_masses_any_radii_and_fractions_are_eq_main(d, lam, r, fractions, radii):
    K = len(fractions)
    value = sigma(SpeciesMixture(d, lam, r, [3] * K, fractions, radii), digits=40)
    assert rel_close(value, sigma(d, lam, r, digits=45), 40)  # Eq. (main)


def test_equal_masses_root_function_is_eq_root():
    m = SpeciesMixture(3, "0.5", "0.3", [2, 2], ["0.4", "0.6"], [1, 4])
    for s in ("1", "1.37", "2"):
        with mpmath.workdps(40):
            sig = mpmath.mpf(s) + mpmath.mpf("3.5")
        ref = root_function(sig, 3, "0.5", "0.3", digits=30)  # Eq. (main) form of Eq. (root)
        assert abs(m.root_function_quad(s, 30) - ref) < mpmath.mpf(10) ** -28


# ---- the tail matrix, independently -------------------------------------------------------
def quad_averages(d, lam, a, c, s, dps):
    """<mu^(lam/2) alpha^s>, <mu^(lam/2) beta^s>, <mu^(lam/2)> by quadrature of Eq. (g)."""
    with mpmath.workdps(dps):

        def avg(g):
            return mpmath.quad(lambda mu: angular_weight(mu, d) * mu ** (lam / 2) * g(mu), [0, 1])

        wa = avg(lambda mu: (a * mpmath.sqrt(mu)) ** s)
        wb = avg(lambda mu: (1 - (1 - c * c) * mu) ** (s / 2))
        return wa, wb, avg(lambda mu: 1)


def mpf(x):
    x = Fraction(x)
    return mpmath.mpf(x.numerator) / x.denominator


def quad_tail_matrix(model, s, dps=25):
    """M_kj(s) of the tail equation, typed from the module docstring, entries by quadrature."""
    K = model.K
    with mpmath.workdps(dps):
        d, lam = mpf(model.d), mpf(model.lam)
        nu = [
            [mpf(model.fractions[j]) * (mpf(model.radii[k] + model.radii[j]) / 2)
             ** (d - 1) for j in range(K)]
            for k in range(K)
        ]  # fmt: skip
        M = mpmath.matrix(K, K)
        for k, j in itertools.product(range(K), repeat=2):
            a, c = mpf(model.target_factor(k, j)), mpf(model.projectile_factor(k, j))
            wa, wb, w = quad_averages(d, lam, a, c, s, dps)
            M[k, k] += nu[k][j] * (wb - w) / w  # projectile k continues; loss of k
            M[j, k] += nu[k][j] * wa / w  # target j struck by projectile k
        return M


def test_null_vector_of_the_quadrature_tail_matrix():
    # sigma and the amplitudes from the closed forms; M(s) A = 0 with M by quadrature.
    m = SpeciesMixture("2.5", "0.5", "0.4", [1, 6, 2], ["0.3", "0.5", "0.2"], [1, 2, 1])
    sig = sigma(m, digits=25)
    A = m.amplitudes(sig, 25)
    with mpmath.workdps(30):
        s = sig - mpmath.mpf("3")
        M = quad_tail_matrix(m, s)
        residual = M * mpmath.matrix(A)
        assert all(a > 0 for a in A)
        assert max(abs(x) for x in residual) < mpmath.mpf(10) ** -15  # quadrature error ~1e-17
        # power: the root moved by 1e-6 leaves a visible residual
        M2 = quad_tail_matrix(m, s + mpmath.mpf("1e-6"))
        assert max(abs(x) for x in M2 * mpmath.matrix(A)) > mpmath.mpf(10) ** -9


@pytest.mark.parametrize(
    "masses",
    [
        [1, 10],
        # m_0 = r m_1 (r = 1/2): c_01 = (m_0 - r m_1)/(m_0 + m_1) = 0, the projectile left at
        # rest, whose entry the mpmath path takes by Gauss's sum and Arb by its own Gauss sum
        [1, 2],
    ],
)
def test_mpmath_and_arb_transfer_matrices_agree(masses):
    import flint

    m = SpeciesMixture(3, 1, "0.5", masses, ["0.3", "0.7"], [1, 2])
    with mpmath.workdps(40):
        T = m.transfer_matrix_mp(mpmath.mpf("1.4"))
        with arb_workdps(40):
            Ta = m.transfer_matrix_arb(flint.arb("1.4"))
            for k, j in itertools.product(range(2), repeat=2):
                assert Ta[k][j].rad() < 1e-35
                assert abs(mpmath.mpf(Ta[k][j].mid()) - T[k, j]) < mpmath.mpf(10) ** -35


@pytest.mark.parametrize("d", [3, 1])
def test_projectile_at_rest_after_impact_is_continuous(d):
    # m_k = r m_j: c_kj = 0 takes Gauss's sum (d > 1) or beta = 0 (1D); the neighbours
    # 1e-30 away take the 2F1 (or |c|^s) path: sigma must not jump.
    at = sigma(SpeciesMixture(d, 1, "0.5", [1, 2], ["0.5", "0.5"]), digits=30)
    for eps in ("1e-30", "-1e-30"):
        near = SpeciesMixture(d, 1, "0.5", [1, Fraction(2) + Fraction(eps)], ["0.5", "0.5"])
        assert rel_close(sigma(near, digits=30), at, 28)


# ---- what survives: bounds, one sigma, amplitudes, 1D ------------------------------------
fraction_sets = st.sampled_from(
    [["0.5", "0.5"], ["0.1", "0.9"], ["0.3", "0.3", "0.4"], ["0.05", "0.15", "0.8"]]
)


@given(
    d=st.sampled_from([2, 3, "1.5", 4]),
    lam=st.sampled_from([0, "0.5", 1]),
    r=st.sampled_from([0, "0.5", "0.9"]),
    fractions=fraction_sets,
    masses=st.lists(st.integers(1, 200), min_size=3, max_size=3),
    perm_seed=st.integers(0, 5),
)
@example(d=3, lam=1, r="0.9", fractions=["0.5", "0.5"], masses=[1, 200, 1], perm_seed=1)
@example(d=2, lam=0, r=0, fractions=["0.1", "0.9"], masses=[200, 1, 1], perm_seed=3)
def test_permuting_species_changes_nothing_and_bounds_hold(d, lam, r, fractions, masses, perm_seed):
    K = len(fractions)
    masses = masses[:K]
    radii = [1 + k for k in range(K)]
    perm = list(itertools.permutations(range(K)))[perm_seed % math.factorial(K)]
    m1 = SpeciesMixture(d, lam, r, masses, fractions, radii)
    m2 = SpeciesMixture(
        d, lam, r, [masses[i] for i in perm], [fractions[i] for i in perm], [radii[i] for i in perm]
    )
    s1, s2 = sigma(m1, digits=25), sigma(m2, digits=25)
    assert rel_close(s1, s2, 24)
    A1, A2 = m1.amplitudes(s1, 20), m2.amplitudes(s2, 20)
    for new, old in enumerate(perm):
        assert abs(A2[new] - A1[old]) < 1e-15
    # d + 1 + lam < sigma < d + 2 + lam (proved in docs/mixtures.md for d > 1)
    low = mpf(m1.d + m1.lam)
    assert low + 1 < s1 < low + 2


def test_one_dimension_without_bounce_back_is_two_plus_lam():
    # m_k >= r m_j for all pairs: momentum conservation is an equality, s = 1 (Eq. (sigma-1d))
    value = sigma(SpeciesMixture(1, "0.5", "0.2", [1, 4], ["0.5", "0.5"]), digits=40)
    assert rel_close(value, mpmath.mpf("2.5"), 40)


def test_one_dimension_with_bounce_back_leaves_two_plus_lam():
    # m = 1 hits m = 10 with r = 1/2: c = (1 - 5)/11 < 0, the light one bounces back.
    # Independent: 1D transfer matrix typed by hand (mu = 1), det(T(s) - 1) = 0 by findroot.
    m = SpeciesMixture(1, 1, "0.5", [1, 10], ["0.5", "0.5"])
    mass, half = [1, 10], mpmath.mpf(1) / 2
    with mpmath.workdps(40):

        def det(s):
            T = mpmath.matrix(2, 2)
            for k, j in itertools.product(range(2), repeat=2):
                total = mpmath.mpf(mass[k] + mass[j])
                T[k, j] += (3 * half * mass[k] / total) ** s / 2  # target, x_j = 1/2
                T[k, k] += abs((mass[k] - half * mass[j]) / total) ** s / 2  # projectile
            return mpmath.det(T - mpmath.eye(2))

        ref = 2 + mpmath.findroot(det, 1.1)
    value = sigma(m, digits=30)
    assert rel_close(value, ref, 30)
    assert value > mpmath.mpf("3.1")  # sigma = 2 + lam = 3 fails


def test_root_function_decreases_everywhere_although_alpha_exceeds_one():
    # rho(T(s)) is log-convex and -> 0 (every cycle of target factors shrinks, AM-GM), so it
    # decreases for all s > 0, even where single entries T_kj(s) grow like (15/11)^s.
    m = SpeciesMixture(3, 1, "0.5", [1, 10], ["0.5", "0.5"])
    values = [m.root_function_quad(s, 20) for s in range(0, 61, 3)]
    assert abs(values[0] - 1) < 1e-18  # rho(T(0)) = 2: every event makes two particles
    assert all(b < a for a, b in itertools.pairwise(values))
    with mpmath.workdps(20):
        assert m.transfer_matrix_mp(60)[1, 0] > 10**6  # the heavy-on-light entry grows


@pytest.mark.slow
def test_lines_overshoot_the_source_by_at_most_one_plus_r_per_species_step():
    m = SpeciesMixture(3, 1, "0.5", [1, 10], ["0.5", "0.5"])
    res = mixture_cascade(m, 2000, 2, seed=5, v_min=1e-3, window=(1e-2, 1e-1))
    e, counts = res.edges, res.counts.sum(axis=(0, 1))
    assert counts[e[:-1] >= 1.0].sum() > 0  # above the source: the cascade is not monotone
    assert counts[e[:-1] >= 1.5].sum() == 0  # K = 2: at most a_10 = 15/11 above it


# ---- certification and the table --------------------------------------------------------
def test_certified_enclosure_contains_the_verified_value():
    m = SpeciesMixture(2, 1, 0, [1, 5], ["0.1", "0.9"])
    text, enc = sigma_species_certified(m, digits=30)
    value = sigma(m, digits=40)
    assert enc.lower < value < enc.upper
    assert text == mpmath.nstr(value, 30, strip_zeros=False)


@pytest.mark.slow
def test_committed_table_is_current_and_certified():
    text = (TABLES / "sigma-binary-mixtures.csv").read_text()
    rows = [line.split(",") for line in text.splitlines() if not line.startswith(("#", "d,"))]
    assert len(rows) == 120  # d in {2, 3}, lam in {0, 1}, r in {0, 0.5}, 5 ratios, 3 fractions
    regenerated = render_binary_table(binary_mixture_table(digits=20), "csv", 20)
    assert regenerated == text  # regenerate with binary_mixture_table + render_binary_table
    # equal masses give the paper's column (Eq. (main))
    for row in rows:
        if row[3] == "1":
            assert row[5] == mpmath.nstr(sigma(row[0], row[1], row[2], digits=25), 20)


def test_table_renderers_agree():
    rows = binary_mixture_table([2], [0], [0], [1, 10], ["0.5"], digits=10)
    md, csv, tex = (render_binary_table(rows, f, 10) for f in ("md", "csv", "tex"))
    for row in rows:
        assert row.sigma in md and row.sigma in csv and row.sigma in tex
    with pytest.raises(ParameterError, match="fmt"):
        render_binary_table(rows, "html", 10)


# ---- the multi-species cascade measures the same sigma ------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize(
    ("d", "lam", "r", "masses", "fractions"),
    [
        (3, 1, "0.5", [1, 4], ["0.5", "0.5"]),
        (2, 0, 0, [1, 10], ["0.3", "0.7"]),
        (3, 0, "0.5", [1, 3], ["0.8", "0.2"]),
    ],
)
def test_cascade_simulation_measures_sigma(d, lam, r, masses, fractions):
    model = SpeciesMixture(d, lam, r, masses, fractions)
    exact_sigma = float(sigma(model, digits=20))
    res = mixture_cascade(model, 100000, 20, seed=1, v_min=1e-8, window=(1e-6, 1e-2))
    fit = res.fits["total"]
    lo, hi = fit["sigma_ci"]
    assert lo < exact_sigma < hi
    assert abs(fit["sigma_estimate"] - exact_sigma) < 0.003 * exact_sigma
    for k in range(model.K):  # all species share one sigma
        lo, hi = res.fits[k]["sigma_ci"]
        assert lo < exact_sigma < hi


@pytest.mark.slow
def test_cascade_simulation_measures_the_amplitudes():
    # A_k ~ R^-1 y (Perron vector): the share of species 0 in the tail, 20 batches, 4 SE
    model = SpeciesMixture(3, 0, "0.5", [1, 3], ["0.8", "0.2"])
    A0 = float(model.amplitudes(sigma(model, digits=20), 15)[0])
    res = mixture_cascade(model, 40000, 20, seed=2, v_min=1e-8, window=(1e-6, 1e-2))
    e = res.edges
    inside = (e[:-1] >= 1e-6) & (e[1:] <= 1e-2)
    per = res.counts[:, :, inside].sum(axis=2)
    share = per[:, 0] / per.sum(axis=1)
    sem = share.std(ddof=1) / np.sqrt(share.size)
    assert abs(share.mean() - A0) < 4 * sem
    assert abs(0.8 - A0) > 10 * sem  # power: the amplitudes are not the number fractions


def test_sampling_matches_the_event_average():
    # E_event[alpha^s + beta^s - 1] = event_average_mp(M_s)/mean_rate; 4e5 samples, 5 SE
    m = SpeciesMixture(3, 1, "0.5", [1, 4], ["0.3", "0.7"], [1, 2])
    a, b = m.sample_stretches(np.random.default_rng(11), 400_000)
    with mpmath.workdps(20):
        rate = m.event_average_mp(lambda x, y: 1)
    assert abs(float(rate) - m.mean_rate()) < 1e-12
    for s in (1.0, 1.5):
        x = a**s + b**s - 1
        with mpmath.workdps(20):
            ref = float(m.event_average_mp(lambda x, y, s=s: x**s + y**s - 1) / rate)
        assert abs(x.mean() - ref) < 5 * x.std() / np.sqrt(x.size)


# ---- bad input and cost --------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"masses": [1, 2], "fractions": ["0.5", "0.6"]}, "fractions"),
        ({"masses": [1, 0], "fractions": ["0.5", "0.5"]}, "masses"),
        ({"masses": [1, -2], "fractions": ["0.5", "0.5"]}, "masses"),
        ({"masses": [1, 2], "fractions": ["1"]}, "fractions"),
        ({"masses": [1, 2], "fractions": ["0.5", "0.5"], "radii": [1]}, "radii"),
        ({"masses": [1, 2], "fractions": ["0.5", "0.5"], "radii": [1, 0]}, "radii"),
        ({"masses": [], "fractions": []}, "masses"),
        ({"masses": [1, 2], "fractions": [0, 1]}, "fractions"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, name):
    with pytest.raises(ParameterError, match=f"^{name} = "):
        SpeciesMixture(3, 1, 0, **kwargs)


def test_two_species_cost_at_most_ten_times_the_paper():
    def best(fn):
        times = []
        for _ in range(3):
            t = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t)
        return min(times)

    paper = best(lambda: [sigma(3, 1, f"0.{i}7", digits=50) for i in range(5)])
    mix = best(
        lambda: [
            sigma(SpeciesMixture(3, 1, f"0.{i}7", [1, 9], ["0.5", "0.5"]), digits=50)
            for i in range(5)
        ]
    )
    assert mix < 10 * paper, (mix, paper)
