"""The gas DSMC with collision models beyond the paper's (issue 14): random r, species mixtures.

Predictions come from the law of ``r`` and the species' masses and radii through
independent routes: exact pair sums over known velocities (numpy, O(N^2)), the
closed-form angular averages ``<mu^a>`` of Eq. (g), the law's moments in closed form
(``E[r^2]`` of a uniform law: ``(hi^3 - lo^3)/(3 (hi - lo))``) and the two-body
inelastic rule written in the centre-of-mass frame.  The engine reports only what it
measures: velocities, accepted collisions.

Maxwell molecules (``lam = 0``) have no speed classes, so the rows never move and a
single collision can be read off row by row (``r = -(g'.n)/(g.n)``, ``n`` along the
kick); the class path (``lam > 0``) is tested through rates and dissipation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from cascade_theory.collision import (
    BetaLaw,
    PaperModel,
    RandomRestitutionModel,
    RestitutionMixture,
    UniformLaw,
    mean_mu_power,
)
from cascade_theory.collision.species import SpeciesMixture
from cascade_theory.core.params import ParameterError
from cascade_theory.sim.gas import GasState, run_gas_until
from cascade_theory.sim.run import simulate
from cascade_theory.sim.scene import scene_from_dict


def known_velocities(n, d, seed=1):
    u = np.random.default_rng(seed).normal(size=(n, d))
    return u - u.mean(axis=0)


def pair_sums(u, weight, powers):
    """sum over pairs i < j of weight(i, j) |u_i - u_j|^power, for each power (exact)."""
    out = np.zeros(len(powers))
    for i in range(len(u) - 1):
        g = np.linalg.norm(u[i + 1 :] - u[i], axis=1)
        w = weight(i, np.arange(i + 1, len(u)))
        out += [float(np.sum(w * g**p)) for p in powers]
    return out


def single_collisions(model, u0, species=None, wanted=400, t_run=None, seed=3):
    """(before, after) velocity pairs of runs with exactly one collision (lam = 0: rows fixed)."""
    state = GasState(len(u0), model=model, seed=seed)
    t_run = t_run or 2.0 / (len(u0) - 1)  # pair events at rate (N - 1)/2: mean 1
    found = []
    for _ in range(40 * wanted):
        state.set_velocities(u0, species)
        run_gas_until(state, t_run, None, 0.0)
        if state.collisions == 1:
            found.append(state.u.copy())
            if len(found) == wanted:
                return found
    raise AssertionError("too few single collisions")


def restitution_of(u0, v):
    """The pair that collided and ``r = -(g'.n)/(g.n)`` with ``n`` along the kick (equal masses)."""
    rows = np.flatnonzero(np.any(v != u0, axis=1))
    assert len(rows) == 2
    i, j = rows
    n = v[i] - u0[i]
    n /= np.linalg.norm(n)
    g, g_after = u0[i] - u0[j], v[i] - v[j]
    tangential = (g - (g @ n) * n) - (g_after - (g_after @ n) * n)
    assert np.max(np.abs(tangential)) < 1e-12  # only the normal part changes
    return (i, j), -(g_after @ n) / (g @ n)


# ------------------------------------------------------------ random r ----
LAWS = {
    "uniform": (UniformLaw("0.5", "0.9"), stats.uniform(0.5, 0.4).cdf),
    "beta": (BetaLaw(2, 5), stats.beta(2, 5).cdf),
}


@pytest.mark.parametrize("name", sorted(LAWS))
def test_each_collision_draws_r_from_the_law(name):
    """400 single collisions: the r read off the velocities follow the law (KS test).

    Against Uniform[0.5, 0.9] a law with hi 10% off (0.99) has KS distance 0.18 and one
    with r scaled by 0.9 has 0.125, against the 0.1% critical value 1.95/sqrt(400) = 0.098;
    one r per run (not per collision) would give one value repeated.
    """
    law, cdf = LAWS[name]
    u0 = known_velocities(2, 2, seed=4)
    found = single_collisions(RandomRestitutionModel(2, 0, law), u0, t_run=1.0)
    rs = np.array([restitution_of(u0, v)[1] for v in found])
    assert np.all((rs >= 0) & (rs < 1)) and len(set(rs.tolist())) == len(rs)
    assert stats.kstest(rs, cdf).pvalue > 1e-3


def test_finite_law_draws_each_value_with_its_weight():
    """r in {0.2, 0.8} with weights 1 : 3; 400 draws, 0.8 expected 300 +- 8.7 (binomial)."""
    u0 = known_velocities(2, 3, seed=6)
    model = RestitutionMixture(3, 0, ["0.2", "0.8"], [1, 3])
    rs = np.array([restitution_of(u0, v)[1] for v in single_collisions(model, u0, t_run=1.0)])
    high = np.isclose(rs, 0.8, atol=1e-9)
    assert np.all(high | np.isclose(rs, 0.2, atol=1e-9))
    assert abs(high.sum() - 300) < 4 * math.sqrt(400 * 0.75 * 0.25)


def mean_loss_runs(state, u0, T, runs, species=None):
    """Counts and energy lost (from the velocities and masses) in runs of length T from u0."""
    counts, losses = np.zeros(runs), np.zeros(runs)
    for m in range(runs):
        state.set_velocities(u0, species)
        before = state.kinetic_energy()
        run_gas_until(state, T, None, 0.0)
        assert state.ledger_error() < 1e-12  # the ledger uses the r that was applied
        counts[m] = state.collisions
        losses[m] = before - state.kinetic_energy()
    return counts, losses


def check_rate_and_loss(counts, losses, rate, T, per_collision, drift):
    """Poisson count; ratio estimator of the loss per collision with its delta-method error."""
    total, expected = counts.sum(), len(counts) * rate * T
    assert abs(total - expected) < 4 * math.sqrt(expected) + drift * expected
    measured = losses.sum() / total
    sem = math.sqrt(np.var(losses - measured * counts, ddof=1) * len(counts)) / total
    assert abs(measured - per_collision) < 4 * sem + drift * per_collision


@pytest.mark.parametrize(("d", "lam"), [(2, 1.0), (3, 0.5), (2, 0.0)])
def test_mean_dissipation_is_e_of_one_minus_r_squared(d, lam):
    """Mean loss per collision = E[1 - r^2]/4 <mu^(lam/2+1)> S(lam+2) / (<mu^(lam/2)> S(lam)).

    Uniform[0.5, 0.9]: E[r^2] = (0.9^3 - 0.5^3)/1.2 = 0.50333, E[1 - r^2] = 0.49667.  A
    law with hi 10% higher (0.99) gives 0.4250 (-14%), r scaled by 0.9 gives 0.5923
    (+19%), a fixed r at the mean 0.7 gives 0.51 (+2.7%, not resolved: the loss depends
    on the law only through E[r^2]).  1000 runs of about 20 collisions: the standard
    error is about 1%; the velocities drift by at most 20/N = 1% within a run.
    """
    n, runs, per_run = 2000, 1000, 20.0
    u0 = known_velocities(n, d)
    state = GasState(n, model=RandomRestitutionModel(d, lam, UniformLaw("0.5", "0.9")), seed=9)
    s_lam, s_lam2 = pair_sums(u0, lambda i, j: 1.0, [lam, lam + 2])
    rate = mean_mu_power(lam / 2, d) * s_lam / n
    e_one_minus_r2 = 1 - (0.9**3 - 0.5**3) / (3 * 0.4)
    per_collision = (
        e_one_minus_r2
        / 4
        * mean_mu_power(lam / 2 + 1, d)
        * s_lam2
        / (mean_mu_power(lam / 2, d) * s_lam)
    )
    T = per_run / rate
    counts, losses = mean_loss_runs(state, u0, T, runs)
    check_rate_and_loss(counts, losses, rate, T, per_collision, per_run / n)


# ----------------------------------------------------------- mixtures ----
BINARY = SpeciesMixture(2, 1, "0.5", masses=[1, 10], fractions=["0.5", "0.5"], radii=[1, 3])


def test_post_collision_with_masses_is_the_centre_of_mass_rule():
    """One collision between species of masses 1 and 10 against the rule in the CM frame.

    ``V = (m_1 u_1 + m_2 u_2)/M``, ``g' = g - (1 + r)(g.n) n``, ``v_1 = V + m_2 g'/M``,
    ``v_2 = V - m_1 g'/M``, with ``n`` along the kick: swapped masses or a wrong r fail.
    """
    model = SpeciesMixture(2, 0, "0.5", masses=[1, 10], fractions=["0.5", "0.5"])
    u0 = known_velocities(2, 2, seed=8)
    species = np.array([0.0, 1.0])
    m = np.array([1.0, 10.0])
    for v in single_collisions(model, u0, species, wanted=20, t_run=1.0):
        n = (v[0] - u0[0]) / np.linalg.norm(v[0] - u0[0])
        g = u0[0] - u0[1]
        cm = (m[0] * u0[0] + m[1] * u0[1]) / m.sum()
        g_after = g - 1.5 * (g @ n) * n
        np.testing.assert_allclose(v[0], cm + m[1] / m.sum() * g_after, rtol=0, atol=1e-12)
        np.testing.assert_allclose(v[1], cm - m[0] / m.sum() * g_after, rtol=0, atol=1e-12)
        momentum = m[0] * (v[0] - u0[0]) + m[1] * (v[1] - u0[1])
        assert np.max(np.abs(momentum)) < 1e-12


def test_pair_types_collide_in_proportion_to_the_radius_factor():
    """Maxwell molecules, two of each species, radii 1 and 3 (d = 2): ((R_a + R_b)/2)^(d-1).

    Pairs 00, 01 (four of them), 11 have factors 1, 2, 3: probabilities 1/12, 8/12,
    3/12.  Equal radii would give 1/6, 4/6, 1/6 (chi-square 95 for 600 collisions).
    """
    model = SpeciesMixture(2, 0, 0, masses=[1, 1], fractions=["0.5", "0.5"], radii=[1, 3])
    u0 = known_velocities(4, 2, seed=2)
    species = np.array([0.0, 0.0, 1.0, 1.0])
    kinds = {"00": 0, "01": 0, "11": 0}
    for v in single_collisions(model, u0, species, wanted=600, t_run=0.5):
        (i, j), _ = restitution_of(u0, v)
        kinds["".join(sorted(f"{int(species[i])}{int(species[j])}"))] += 1
    observed = [kinds["00"], kinds["01"], kinds["11"]]
    assert stats.chisquare(observed, np.array([1, 8, 3]) / 12 * 600).pvalue > 1e-3


def test_mixture_rate_and_dissipation_follow_masses_and_radii():
    """Class path (hard spheres, d = 2): the count and mean loss from exact pair sums.

    Pair (i, j) of species (a, b) collides at rate (1/N) f_ab <|g.n|>, with
    f_ab = ((R_a + R_b)/2)^(d-1) over its largest value (the unit of time), and loses
    (1/2) mu_ij (1 - r^2) (g.n)^2, mu_ij = m_i m_j/(m_i + m_j).  Equal-mass losses
    (mu = 1/2) would be 0.182 of these at masses 1 and 10 in the cross pairs.
    """
    n, runs, per_run = 1200, 800, 12.0
    u0 = known_velocities(n, 2, seed=3)
    state = GasState(n, model=BINARY, seed=4)
    species = np.repeat([0.0, 1.0], n // 2)
    m = np.array([1.0, 10.0])[species.astype(int)]
    factor = (np.array([[1.0, 2.0], [2.0, 3.0]]) / 3.0)[species.astype(int)][:, species.astype(int)]
    s1, s3 = pair_sums(u0, lambda i, j: factor[i, j], [1.0, 3.0])
    mu3 = pair_sums(u0, lambda i, j: factor[i, j] * m[i] * m[j] / (m[i] + m[j]), [3.0])[0]
    c1 = mean_mu_power(0.5, 2)
    rate = c1 * s1 / n
    per_collision = 0.5 * (1 - 0.25) * mean_mu_power(1.5, 2) * mu3 / (c1 * s1)
    T = per_run / rate
    counts, losses = mean_loss_runs(state, u0, T, runs, species)
    check_rate_and_loss(counts, losses, rate, T, per_collision, per_run / n)
    assert s3 > 0


def test_mixture_conserves_momentum_and_energy_ledger_with_injection():
    state = GasState(3000, model=BINARY, seed=1)
    assert np.max(np.abs(state.momentum())) < 1e-12 * 3000
    scale = float(np.sum(state.masses * np.linalg.norm(state.u, axis=1)))
    run_gas_until(state, 200 * state.tau0, {"kind": "lottery", "rate": 0.01}, 1e300)
    assert state.collisions > 2e5
    scale = max(scale, float(np.sum(state.masses * np.linalg.norm(state.u, axis=1))))
    assert np.max(np.abs(state.momentum() - state.initial_momentum)) < 1e-12 * scale
    assert state.ledger_error() < 1e-12
    assert np.bincount(state.species).tolist() == [1500, 1500]


# -------------------------------------------------------------- scenes ----
def gas_scene(collision, **scene):
    base = {"engine": "gas", "d": 2, "lam": 1.0, "particles": 400, "duration": 5.0}
    return {
        "scene": {**base, **scene},
        "observe": {"energy": True},
        "collision": collision,
    }


@pytest.mark.parametrize(
    ("table", "model"),
    [
        ({"restitution": "uniform:0:0.5"}, RandomRestitutionModel),
        ({"restitution": "beta:2:3"}, RandomRestitutionModel),
        ({"restitution": {"values": ["0.2", "0.6"], "weights": [1, 1]}}, RestitutionMixture),
        ({"masses": [1, 4], "fractions": ["0.25", "0.75"], "radii": [1, 2]}, SpeciesMixture),
        ({"restitution": "0.5"}, PaperModel),
    ],
)
def test_gas_scene_runs_the_model_of_its_collision_table(table, model):
    scene = scene_from_dict(gas_scene(table))
    assert isinstance(scene.collision, model)
    res = simulate(scene)
    assert res["collisions"] > 500 and res["energy_ledger_error"] < 1e-12
    assert res["scene"]["collision"] == table


@pytest.mark.parametrize(
    ("table", "engine", "key"),
    [
        ({"angle_law": "power:2"}, "gas", "collision.angle_law"),
        ({"masses": [1, 2], "fractions": ["0.5", "0.6"]}, "gas", r"collision \(fractions\)"),
        ({"masses": [1, 0], "fractions": ["0.5", "0.5"]}, "gas", r"collision \(masses\)"),
        ({"masses": [1, 2]}, "gas", "collision"),
        ({"masses": 2, "fractions": [1]}, "gas", "collision.masses"),
        (
            {"masses": [1, 2], "fractions": ["0.5", "0.5"], "restitution": "uniform:0:1"},
            "gas",
            "collision.restitution",
        ),
        (
            {"restitution": {"values": ["0.2"], "weights": [1, 2]}},
            "gas",
            r"collision.restitution \(weights\)",
        ),
        (
            {"restitution": {"values": ["1.2"], "weights": [1]}},
            "gas",
            r"collision.restitution \(r\)",
        ),
        ({"restitution": {"value": ["0.2"]}}, "gas", "collision.restitution.value"),
    ],
)
def test_bad_tables_are_refused_naming_the_key(table, engine, key):
    data = gas_scene(table, engine=engine)
    if engine == "cascade":
        data["scene"] = {"engine": "cascade", "d": 2, "lam": 1}
        data["observe"] = {}
    with pytest.raises(ParameterError, match=rf"^{key} = "):
        scene_from_dict(data)


def test_gas_refuses_models_it_cannot_run():
    from cascade_theory.collision import AngleModel, PowerAngleLaw

    with pytest.raises(ParameterError, match="the gas engine cannot run the angle-law model"):
        GasState(10, model=AngleModel(2, 1, 0, PowerAngleLaw(1)), seed=1)
