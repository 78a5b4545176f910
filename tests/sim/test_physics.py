"""Simulation tests that know the physics, not the code (issue 18, item 1).

Every prediction here comes from the scene's ``(d, lam, r)`` through an independent
route: ``p = (1 - r)/2`` (Eq. (rule): the normal relative velocity is reversed and
multiplied by ``r = 1 - 2p``), exact pair sums over known velocities computed here in
numpy, the closed-form angular averages of Eq. (g) (``cascade_theory.collision``) and
Eq. (main) (``cascade_theory.driven.exponent.sigma``).  Nothing is read from the engine's own
state (its ``p``, its counters of dissipated energy) except what it reports as
measured: the velocities, the number of accepted collisions and the tail exponent.

``GasState`` and ``run_gas_until`` are used directly (not ``simulate``) where the gas
must start from known velocities: ``simulate`` always starts from its own uniform
initial condition, and the first-collision statistics need the velocities.
"""

import math
from collections import Counter

import numpy as np
import pytest
from scipy.stats import t as student_t

from cascade_theory.collision import mean_mu_power, post_collision
from cascade_theory.driven.exponent import sigma
from cascade_theory.sim.gas import GasState, run_gas_until
from cascade_theory.sim.run import simulate
from cascade_theory.sim.scene import scene_from_dict


def gas_scene(d, lam, r, particles, seed=7):
    return scene_from_dict(
        {
            "scene": {
                "name": "physics",
                "engine": "gas",
                "d": d,
                "lam": lam,
                "r": r,
                "particles": particles,
                "seed": seed,
            }
        }
    )


def p_of_r(r):
    return (1 - r) / 2  # Eq. (rule): g'.n = -(1 - 2p) g.n = -r g.n


def pair_sum(u, power):
    """sum over pairs i < j of |u_i - u_j|^power (exact, O(N^2) in numpy)."""
    return sum(
        float(np.sum(np.linalg.norm(u[i + 1 :] - u[i], axis=1) ** power)) for i in range(len(u) - 1)
    )


def predicted_rates(u, d, lam, r):
    """Collision rate R and mean dissipation per collision, from r and Eq. (g).

    Pair (i, j) collides at rate (1/N) <|g.n|^lam>_n = (1/N) |g|^lam <mu^(lam/2)> and loses
    p(1-p) (g.n)^2 (Eq. (rule)); so R = (1/N) sum |g|^lam <mu^(lam/2)> and the mean loss per
    collision is p(1-p) <mu^(lam/2+1)> sum |g|^(lam+2) / (<mu^(lam/2)> sum |g|^lam).
    """
    n = len(u)
    p = p_of_r(r)
    rate = mean_mu_power(lam / 2, d) * pair_sum(u, lam) / n
    per_collision = (
        p
        * (1 - p)
        * mean_mu_power(lam / 2 + 1, d)
        * pair_sum(u, lam + 2)
        / (mean_mu_power(lam / 2, d) * pair_sum(u, lam))
    )
    return rate, per_collision


def known_velocities(n, d, seed=1):
    u = np.random.default_rng(seed).normal(size=(n, d))
    return u - u.mean(axis=0)


@pytest.mark.parametrize(
    ("d", "lam", "r"), [(2, 1.0, 0.0), (2, 1.0, 0.5), (3, 1.0, 0.5), (2, 0.0, 0.5), (3, 0.5, 0.5)]
)
def test_collision_rate_and_dissipation_follow_r(d, lam, r):
    """Short runs from the same known velocities: count and energy loss against r.

    Each of M runs starts from the same velocities and lasts T = 10/R (about 10
    collisions among N = 2000 particles).  The count is Poisson with mean M R T; the
    energy lost (measured from the velocities: kinetic energy before minus after) per
    accepted collision is a ratio estimator whose standard error comes from the runs
    (delta method).  Within a run the velocities drift: after k collisions 2k of the N
    particles have changed, which shifts both rates by at most about k/N relative (0.5%,
    added to the tolerance).  A gas whose p is scaled by 0.9 loses p(1-p) 7% smaller at
    r = 0.5 (0.174 against 0.1875), 15 standard errors here.
    """
    n, runs, per_run = 2000, 3000, 10.0
    scene = gas_scene(d, lam, r, n)
    u0 = known_velocities(n, d)
    rate, per_collision = predicted_rates(u0, d, lam, r)
    state = GasState(scene.particles, int(scene.d), scene.lam, scene.r, scene.seed)
    T = per_run / rate
    counts, losses = np.zeros(runs), np.zeros(runs)
    for m in range(runs):
        state.set_velocities(u0)
        before = state.kinetic_energy()
        run_gas_until(state, T, None, 0.0)
        counts[m] = state.collisions
        losses[m] = before - state.kinetic_energy()
    drift = per_run / n  # relative shift of the rates within one run (bound, see above)
    total = counts.sum()
    expected = runs * rate * T
    assert abs(total - expected) < 4 * math.sqrt(expected) + drift * expected  # Poisson
    measured = losses.sum() / total
    sem = math.sqrt(np.var(losses - measured * counts, ddof=1) * runs) / total
    assert abs(measured - per_collision) < 4 * sem + drift * per_collision


def changed_rows(before, after):
    """Rows of ``before`` missing from ``after`` and rows of ``after`` missing from ``before``.

    The gas keeps its rows sorted by speed class, so rows move; unchanged velocities
    are copied bit for bit, which makes them recognisable.
    """
    old = Counter(tuple(row) for row in before)
    new = Counter(tuple(row) for row in after)  # a multiset: at r = 0 in 1D both leave alike
    gone = [np.array(row) for row in (old - new).elements()]
    came = [np.array(row) for row in (new - old).elements()]
    return gone, came


def matches_eq_rule(gone, came, p):
    """Is the one collision (gone -> came) Eq. (rule) with this p, for one of the pairings?"""
    for u1, u2 in (gone, gone[::-1]):
        v1 = came[0]
        kick = v1 - u1
        if np.linalg.norm(kick) == 0:
            continue
        w1, w2 = post_collision(u1, u2, kick, p)  # impact direction along the kick
        if np.allclose(w1, v1, rtol=0, atol=1e-12) and np.allclose(w2, came[1], rtol=0, atol=1e-12):
            return True
    return False


@pytest.mark.parametrize(
    ("d", "lam", "r"), [(1, 1.0, 0.0), (2, 1.0, 0.0), (2, 0.0, 0.5), (3, 1.0, 0.5), (3, 0.5, 0.0)]
)
def test_post_collision_velocities_follow_eq_rule(d, lam, r):
    """A run with exactly one collision: the two outgoing velocities are Eq. (rule) with p(r).

    The impact direction is read off the kick; the size of the kick then fixes
    ``1 - p``, so a gas with the wrong p (or a rule 1 - p -> 1 - 0.9p) fails at r = 0 too,
    where the dissipation p(1 - p) is stationary in p and a rate test is weak.
    """
    n = 300
    scene = gas_scene(d, lam, r, n, seed=3)
    u0 = known_velocities(n, d, seed=2)
    rate, _ = predicted_rates(u0, d, lam, r)
    state = GasState(scene.particles, int(scene.d), scene.lam, scene.r, scene.seed)
    singles = 0
    for _ in range(400):
        state.set_velocities(u0)
        run_gas_until(state, 0.5 / rate, None, 0.0)  # P(one collision) = 0.5 e^-0.5 = 0.30
        if state.collisions != 1:
            continue
        gone, came = changed_rows(u0, state.u.copy())
        assert len(gone) == len(came) == 2
        assert matches_eq_rule(gone, came, p_of_r(scene.r))
        singles += 1
        if singles == 20:
            break
    assert singles == 20


@pytest.mark.parametrize("d", [1, 2, 3])
def test_injection_follows_the_scene_rate(d):
    """Maxwellian injection: energy T chi^2_d / 2 at rate gamma per particle per tau0.

    Over the measured part of the run (t in tau0 units) the injected energy is compound
    Poisson: mean gamma N t d T / 2, variance gamma N t T^2 (d^2 + 2d) / 4 (the second
    moment of T chi^2_d / 2).  Only the scene's rate and temperature enter.  With about
    9000 injections the relative standard deviation is 1.4% to 1.8%, so a gas injecting
    at 0.9 gamma is 5.5 to 7 standard deviations off in each of the three runs.
    """
    rate, temperature, n, duration = 0.1, 50.0, 5000, 30.0  # about 9000 injections
    scene = scene_from_dict(
        {
            "scene": {"engine": "gas", "d": d, "lam": 0.0, "particles": n, "duration": duration},
            "effects": {
                "injection": {"kind": "maxwellian", "rate": rate, "temperature": temperature}
            },
            "observe": {"energy": True},
        }
    )
    res = simulate(scene)
    series = np.array(res["energy_series"])  # rows: t / tau0, kinetic, dissipated, injected
    elapsed = series[-1, 0] - series[0, 0]
    injected = series[-1, 3] - series[0, 3]
    events = rate * n * elapsed
    mean = events * d * temperature / 2
    sd = math.sqrt(events * temperature**2 * (d * d + 2 * d) / 4)
    assert abs(injected - mean) < 4 * sd


def cascade_exponent(d, lam, r, lines=30000, seed=5):
    scene = scene_from_dict(
        {
            "scene": {
                "name": "tail",
                "engine": "cascade",
                "d": d,
                "lam": lam,
                "r": r,
                "lines": lines,
                "batches": 20,
                "seed": seed,
            },
            "observe": {"tail_exponent": True},
        }
    )
    res = simulate(scene)
    half = float(student_t.ppf(0.9995, res["batches"] - 1)) * res["sigma_sem"]  # 99.9%
    return res["sigma_estimate"], half


def sigma_main(d, lam, r):
    return float(sigma(str(d), str(lam), str(r), digits=15))  # Eq. (main)


@pytest.mark.parametrize(("d", "lam"), [(2, 1.0), (3, 0.0), (3, 1.0)])
def test_cascade_tail_exponent_is_eq_main_and_rejects_the_wrong_r(d, lam):
    """The linear cascade's exponent against Eq. (main), at r = 0 and r = 1/2.

    The tolerance is the 99.9% t-interval over the 20 independent line batches.  Power:
    each run's interval excludes sigma at the other r (the two differ by 0.15 to 0.2,
    about 30 half-widths), so a cascade run at the wrong r is rejected by the same rule.
    """
    for r, wrong in ((0.0, 0.5), (0.5, 0.0)):
        estimate, half = cascade_exponent(d, lam, r)
        assert abs(estimate - sigma_main(d, lam, r)) < half
        assert abs(estimate - sigma_main(d, lam, wrong)) > half


def gas_exponent(r, particles=10000, rate=3e-4):
    duration = 4000 / (rate * particles * 0.5)  # about 4000 awards in the measured half
    scene = scene_from_dict(
        {
            "scene": {
                "name": "tail",
                "engine": "gas",
                "d": 2,
                "lam": 0.0,
                "r": r,
                "particles": particles,
                "duration": duration,
                "warmup": 0.5,
            },
            "effects": {"injection": {"kind": "lottery", "rate": rate}},
            "observe": {"tail_exponent": True},
        }
    )
    res = simulate(scene)
    return res["sigma_estimate"], res["sigma_sem"]


@pytest.mark.slow
def test_gas_tail_exponent_tells_r_apart_by_eq_main():
    """The driven 2D Maxwell gas's exponent is nearest Eq. (main) at its own r.

    At CI size (N = 1e4, V/v0 of 80 to 180) the gas has not reached the regime: its
    local exponent is 0.03 (r = 0) to 0.1 (r = 1/2) above sigma and comes down as
    V/v0 grows (docs/convergence.md measures the approach), so a tolerance from the
    statistical error alone would reject the correct gas.  What the gas shows at this
    size, and what this test checks: each run lies above its own sigma(d, lam, r)
    (beyond 4 standard errors the finite range would have to bend the tail the other
    way), it is nearer that sigma than sigma at the other r, and the r = 1/2 run lies
    above the r = 0 run, as Eq. (main) orders them (sigma = 3.195 and 3.376).  A gas
    run at the wrong r (a restitution off by 1/2) fails the middle condition.
    """
    estimates = {}
    for r, other in ((0.0, 0.5), (0.5, 0.0)):
        estimate, sem = gas_exponent(r)
        own, wrong = sigma_main(2, 0.0, r), sigma_main(2, 0.0, other)
        assert estimate > own - 4 * sem
        assert abs(estimate - own) < abs(estimate - wrong)
        estimates[r] = estimate
    assert estimates[0.5] > estimates[0.0]
