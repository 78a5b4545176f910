"""The 2D gas DSMC after the switch-off collapses onto phi_d (issue 15, item 1; sim/switchoff.py).

References: the gas's pair rate (1/N) <|g.n|^lam> (sim/gas.py docstring) with <|n_1|^lam> =
<mu^(lam/2)> = 2/pi for 2D hard spheres and 1/2 in 3D (Eq. (g): Beta(1/2, (d-1)/2) moments,
closed form Gamma((lam+1)/2) Gamma(d/2) / (Gamma(1/2) Gamma((d+lam)/2))); a particle of speed v
against a bulk at rest then survives without a collision with probability exp(-rate t) (Poisson
clock, closed form); phi_d is the verified solution of cascade_theory.cooling.cutoff_d
(an independent
method: collocation checked by its residual); Haff's law in phi_d's normalisation is
V^-lam = 2^-lam <mu^(lam/2)> t (docs/cooling.md, Eq. (Vhaff)).
"""

from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.claims.sec8_outlook import HCS_EVIDENCE, gas_switchoff_claim
from cascade_theory.cooling.cutoff_d import solve_cutoff_d
from cascade_theory.core.params import ParameterError
from cascade_theory.sim import switchoff
from cascade_theory.sim.crossover import run as run_crossover
from cascade_theory.sim.gas import GasState, run_gas_until
from cascade_theory.sim.provenance import current_provenance
from cascade_theory.sim.scene import scene_from_dict
from cascade_theory.sim.switchoff import (
    BranchCounts,
    collapse,
    fit_cutoff,
    haff_rate,
    jackknife_ratio,
    observation_times,
    tabulated_phi,
)

MEAN_RATE_2D = 2 / math.pi  # <|cos theta|> over the 2D impact measure, Eq. (g)


@pytest.fixture(scope="module")
def phi2():
    return tabulated_phi(1, 2, 0)


@pytest.fixture(scope="module")
def phi1():
    return tabulated_phi(1, 1, 0)


def test_haff_rate_is_the_gas_rate_times_two_to_minus_lam():
    """(N-1)/N 2^-lam <mu^(lam/2)>: the 2D value 1/pi; a missing 2^-lam would double it."""
    assert haff_rate(1.0, MEAN_RATE_2D, 10**5) == pytest.approx((1 - 1e-5) / math.pi, rel=1e-14)
    assert GasState(100, 2, 1.0, 0.0, seed=1).c_lam == pytest.approx(MEAN_RATE_2D, rel=1e-12)
    assert GasState(100, 3, 1.0, 0.0, seed=1).c_lam == pytest.approx(0.5, rel=1e-12)


def test_a_fast_particle_meets_the_bulk_at_rate_c_lam_v():
    """The derived rate constant, measured on the engine: survival of fast particles, no fit.

    N = 100000 particles, 4000 of speed 10 in random directions, the rest nearly at rest
    (|u| <= 1e-3).  A fast particle's total rate is (1/N) c_lam sum_j |v - u_j|: v per slow
    partner, 10 <|2 sin(theta/2)|> = 40/pi per fast one (2D).  At rate t = 1 the surviving
    fraction is exp(-1) = 0.368 with binomial sd 0.0076; a 10% error in the rate moves it by 0.037.
    """
    n, fast, v = 100000, 4000, 10.0
    rng = np.random.default_rng(5)
    u = rng.uniform(-7e-4, 7e-4, size=(n, 2))
    angle = rng.uniform(0, 2 * math.pi, fast)
    u[:fast] = v * np.column_stack([np.cos(angle), np.sin(angle)])
    state = GasState(n, 2, 1.0, 0.0, seed=3)
    state.set_velocities(u)
    rate = MEAN_RATE_2D / n * ((n - fast) * v + (fast - 1) * 40 / math.pi)
    run_gas_until(state, 1.0 / rate, None, 0.0)
    alive = np.count_nonzero(np.abs(state.speeds() - v) < 1e-9) / fast
    sd = math.sqrt(math.exp(-1) * (1 - math.exp(-1)) / fast)
    assert abs(alive - math.exp(-1)) < 4 * sd


@given(st.floats(0.05, 2.0), st.floats(5.0, 200.0), st.floats(0.1, 1.0), st.integers(2, 8))
@example(0.3264, 29.30, 0.3183, 6)  # the scene's driven state
@example(0.05, 5.0, 1.0, 2)  # V_inj / 4 = 1.25 > 8 v0 = 0.4
@example(1.0, 32.0, 1.0, 2)  # V_inj / 4 = 8 v0: no range
def test_observation_times_put_the_predicted_cutoff_from_v_inj_over_4_to_8_v0(v0, v_inj, a, k):
    if v_inj <= 32 * v0:
        with pytest.raises(ParameterError, match="v_inj"):
            observation_times(v0, v_inj, a, 1.0, k)
        return
    times = observation_times(v0, v_inj, a, 1.0, k)
    V = 1 / (a * times)  # Eq. (Vhaff), lam = 1, V(0) = oo
    assert V[0] == pytest.approx(v_inj / 4, rel=1e-12)
    assert V[-1] == pytest.approx(8 * v0, rel=1e-12)
    assert np.all(np.diff(times) > 0)


def test_jackknife_error_of_a_binomial_ratio_matches_the_binomial_sd():
    """Ratio of thinned counts (p = 0.3): the jackknife error against sqrt(p (1-p) / n)."""
    rng = np.random.default_rng(11)
    stat = rng.poisson(500, size=(20, 40)).astype(float)
    cooled = rng.binomial(stat.astype(int), 0.3).astype(float)
    ratio, err = jackknife_ratio(cooled, stat)
    expected = math.sqrt(0.3 * 0.7 / (20 * 500))
    assert abs(np.mean(ratio) - 0.3) < 3 * expected / math.sqrt(40)
    assert np.median(err) == pytest.approx(expected, rel=0.15)  # 20 groups: about 16% scatter


@pytest.mark.slow
def test_tabulated_phi_agrees_with_the_solution_between_the_nodes():
    sol = solve_cutoff_d(Fraction(1, 2), 2, 0)
    phi = tabulated_phi(Fraction(1, 2), 2, 0)
    xs = np.exp(np.random.default_rng(2).uniform(math.log(1e-3), math.log(300), 60))
    assert max(abs(float(phi(np.array([x]))[0]) - float(sol.phi(x))) for x in xs) < 1e-4


@pytest.mark.slow
def test_fit_recovers_V_and_phi_1_needs_another_V(phi2, phi1):
    """On one window the two shapes differ by less than 0.01 (so the shape alone cannot tell
    them apart at the measured noise); what tells them apart is the scale V: phi_1 needs a V
    larger by about its half-point ratio 1.184 / 0.873 = 1.36 (cutoff_d), which breaks the Haff
    slope."""
    v = np.geomspace(2.6, 14.7, 15)  # the scene's window at 20 bins per decade
    ratio = phi2(v / 5.0)
    exact = fit_cutoff(v, ratio, np.full(15, 0.01), phi2)
    assert exact["V"] == pytest.approx(5.0, rel=1e-6) and exact["max_deviation"] < 1e-6
    other = fit_cutoff(v, ratio, np.full(15, 0.01), phi1)
    assert other["V"] / 5.0 > 1.25


def _synthetic(phi, rate, t_star, rng, groups=20, per_group=2000):
    """Branch counts whose ratio is phi(v / V(t)), V^-1 = rate (t - t_star), binomial thinning."""
    edges = np.geomspace(2.6, 14.7, 16)
    v = np.sqrt(edges[1:] * edges[:-1])
    times = np.linspace(0.43, 1.2, 6)
    stat = rng.poisson(per_group * (v / v[0]) ** -2.15, size=(groups, 15)).astype(float)
    cooled = np.zeros((groups, 6, 15))
    for k, t in enumerate(times):
        p = np.clip(phi(v * rate * (t - t_star)), 0, 1)
        cooled[:, k] = rng.binomial(stat.astype(int), p)
    return BranchCounts(edges, times, times, stat, cooled, 0.33, 29.3, 2.6, 14.7, 200, 0)


@pytest.mark.slow
def test_collapse_recovers_the_haff_slope_and_its_error(phi2, phi1):
    """Synthetic branches at the scene's statistics: slope within 3 jackknife errors, and a
    10% wrong rate would be many errors away."""
    rate = 1 / math.pi
    counts = _synthetic(phi2, rate, -0.08, np.random.default_rng(7))
    res = collapse(counts, {"phi_2": (phi2, 1.0), "phi_1": (phi1, 1.0)}, 1.0, rate)
    haff = res["haff"]
    assert abs(haff["a"] - rate) < 3 * haff["a_error"]
    assert 0.1 * rate > 5 * haff["a_error"]
    assert res["max_deviation"] < 0.05
    wrong_d = res["shapes"]["phi_1"]
    assert abs(wrong_d["haff_slope"] / rate - 1) > 0.1  # phi_1's V scale is not phi_2's


def test_scene_plan_is_the_documented_one():
    plan = switchoff.SwitchoffPlan()
    assert (plan.branches, plan.spacing, plan.groups, plan.times) == (200, 2.0, 20, 6)


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"groups": 1}, "groups"),
        ({"branches": 10}, "branches"),
        ({"times": 1}, "times"),
        ({"per_decade": 0}, "per_decade"),
        ({"spacing": 0.0}, "spacing"),
        ({"spacing": math.nan}, "spacing"),
    ],
)
def test_a_bad_plan_is_refused_naming_the_parameter(change, name):
    with pytest.raises(ParameterError, match=name):
        switchoff.SwitchoffPlan(**change)


# ------------------------------------------------------------- the ledger claim ----
def _collapse_record(dev=0.0125, a=0.3163, a_err=0.0016, dev_1=0.0134, slope_1=0.2355):
    """A switch-off collapse record of the shape crossover.switchoff_collapse writes (rule input;
    the default numbers are those of the scene run in docs/cooling.md, Sec. 7)."""
    fits = [{"V": 5.0, "max_deviation": dev, "chi2_dof": 0.7}] * 6
    return {
        "theory": "phi_2",
        "max_deviation": dev,
        "params": {"lam": "1", "d": "2", "r": "0"},
        "haff": {"a": a, "a_error": a_err, "a_theory": 0.3183, "a_relative_error": a / 0.3183 - 1},
        "shapes": {
            "phi_2": {"lam": 1.0, "fits": fits, "max_deviation": dev, "chi2_dof": 0.74,
                      "haff_slope": a},
            "phi_1": {"lam": 1.0, "fits": fits, "max_deviation": dev_1, "chi2_dof": 1.8,
                      "haff_slope": slope_1},
            "phi_2_lam_1/2": {"lam": 0.5, "fits": fits, "max_deviation": 0.137, "chi2_dof": 198.0,
                              "haff_slope": 1.29},
        },
    }  # fmt: skip


def _evidence_with(tmp_path, record):
    data = json.loads(HCS_EVIDENCE.read_text(encoding="utf-8"))
    data["_provenance"] = current_provenance(list(data["_provenance"]["scene_hashes"]))
    if record is not None:
        data["scenes"]["crossover-2d-hard-spheres"]["switchoff"] = {"collapse": record}
    else:
        data["scenes"]["crossover-2d-hard-spheres"].pop("switchoff", None)
    path = tmp_path / "hcs.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def test_claim_without_the_record_is_unverifiable(tmp_path):
    assert gas_switchoff_claim(tmp_path / "absent.json").status == "unverifiable"
    assert gas_switchoff_claim(_evidence_with(tmp_path, None)).status == "unverifiable"


def test_claim_on_the_measured_record_agrees(tmp_path):
    claim = gas_switchoff_claim(_evidence_with(tmp_path, _collapse_record()))
    assert claim.status == "agrees"
    assert "0.0125" in claim.computed and "0.3183" in claim.computed


@pytest.mark.parametrize(
    "change",
    [
        {"dev": 0.08},  # the collapse misses the acceptance
        {"a": 0.3183 * 1.1},  # a 10% wrong Haff slope: 20 errors
    ],
)
def test_claim_disagrees_when_the_collapse_or_the_haff_slope_fails(tmp_path, change):
    claim = gas_switchoff_claim(_evidence_with(tmp_path, _collapse_record(**change)))
    assert claim.status == "disagrees"


def test_claim_is_qualified_when_phi_1_cannot_be_told_apart(tmp_path):
    record = _collapse_record(slope_1=0.3170)  # phi_1 with the derived slope too
    assert gas_switchoff_claim(_evidence_with(tmp_path, record)).status == "qualified"


# ------------------------------------------------------------------ the engine ----
@pytest.fixture(scope="module")
def small_run():
    """The crossover engine at N = 20000 (200 tau0 driven): its switch-off record."""
    scene = scene_from_dict(
        {
            "scene": {"engine": "crossover", "d": 2, "particles": 20000, "duration": 230.0},
            "effects": {"injection": {"kind": "lottery", "rate": 1e-3}, "switch_off": {"at": 200}},
        }
    )
    return run_crossover(scene)["switchoff"]


@pytest.mark.slow
def test_engine_collapses_onto_phi_2_with_the_derived_haff_slope(small_run):
    """N = 20000, 200 branches (errors about twice the scene's): the collapse, Haff within three
    jackknife errors (a 10% wrong rate is 11 errors), and both wrong shapes rejected.

    The collapse bounds are the spread of this small run, not the scene's acceptance (0.05):
    over seeds 1-18 of each random stream (numba's and the kernel's xoshiro256+), max_deviation
    ranged 0.027-0.064 and chi2/dof 0.6-2.9; the wrong shape phi_2 at lam = 1/2 gives 0.18 and
    about 60."""
    coll = small_run["collapse"]
    haff, shapes = coll["haff"], coll["shapes"]
    assert haff["a_theory"] == pytest.approx((1 - 1 / 20000) / math.pi, rel=1e-12)
    assert coll["max_deviation"] <= 0.08
    assert shapes["phi_2"]["chi2_dof"] < 4
    assert abs(haff["a"] - haff["a_theory"]) < 3 * haff["a_error"]
    assert 0.1 * haff["a_theory"] > 8 * haff["a_error"]
    assert abs(shapes["phi_1"]["haff_slope"] - haff["a_theory"]) > 10 * haff["a_error"]
    assert shapes["phi_2_lam_1/2"]["max_deviation"] > 0.05


@pytest.mark.slow
def test_engine_record_is_whole_and_its_window_a_priori(small_run):
    counts = BranchCounts.from_dict(small_run["counts"])
    assert counts.branches == 200
    assert counts.v_lo == pytest.approx(8 * counts.v0) and counts.v_hi == counts.v_inj / 2
    V = 1 / (small_run["collapse"]["haff"]["a_theory"] * counts.times)  # predicted, V(0) = oo
    assert V[0] == pytest.approx(counts.v_inj / 4) and V[-1] == pytest.approx(counts.v_lo)
    # every branch counted at every time: the cooled totals never exceed the particle count
    assert counts.cooled.sum(axis=(0, 2)).max() <= 200 * 20000
