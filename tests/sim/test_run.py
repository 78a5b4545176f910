import json

import numpy as np
import pytest

from cascade_theory.sim.gas import GasState, plain_rejection_rate, run_gas_until
from cascade_theory.sim.run import simulate, simulate_ensemble
from cascade_theory.sim.scene import scene_from_dict


def gas_scene(**kw):
    base = {
        "scene": {"engine": "gas", "d": 2, "lam": 1.0, "particles": 2000, "duration": 20.0},
        "observe": {"energy": True},
    }
    for key, value in kw.items():
        base.setdefault(key, {}).update(value) if isinstance(value, dict) else None
    return scene_from_dict(base)


@pytest.mark.parametrize(("d", "lam"), [(1, 0.0), (2, 1.0), (3, 0.5)])
def test_energy_ledger_and_momentum(d, lam):
    s = GasState(3000, d, lam, 0.2, seed=4)
    p0 = s.u.sum(axis=0).copy()
    run_gas_until(s, 30 * s.tau0, None, 0.0)  # free cooling: momentum exactly conserved
    assert s.ledger_error() < 1e-12
    assert np.max(np.abs(s.u.sum(axis=0) - p0)) < 1e-10
    assert s.kinetic_energy() < s.initial_energy  # it cooled
    run_gas_until(s, 60 * s.tau0, {"kind": "lottery", "rate": 0.01}, 1e30)
    assert s.ledger_error() < 1e-11  # kinetic + dissipated - injected = initial
    assert np.max(np.abs(s.u.sum(axis=0) - p0)) < 1e-10  # the pair kick keeps momentum


def test_maxwellian_injection_and_switch_off():
    res = simulate(
        scene_from_dict(
            {
                "scene": {"engine": "gas", "d": 1, "lam": 1.0, "particles": 2000, "duration": 40.0},
                "effects": {
                    "injection": {"kind": "maxwellian", "rate": 0.01, "temperature": 100.0},
                    "switch_off": {"at": 20.0},
                },
                "observe": {"energy": True, "snapshots": [20.0, 40.0]},
            }
        )
    )
    series = np.array(res["energy_series"])
    injected = series[:, 3]
    assert injected[-1] > 0 and np.all(np.diff(injected[series[:, 0] > 20.0001]) == 0)
    assert [snap["t"] for snap in res["snapshots"]] == [20.0, 40.0]
    assert res["energy_ledger_error"] < 1e-11


def test_same_seed_same_result_bit_for_bit():
    scene = scene_from_dict(
        {
            "scene": {
                "engine": "gas",
                "d": 2,
                "lam": 1.0,
                "particles": 3000,
                "duration": 10.0,
                "seed": 7,
            },
            "effects": {"injection": {"kind": "lottery", "rate": 0.01}},
            "observe": {"distribution": True, "energy": True},
        }
    )
    a, b = simulate(scene), simulate(scene)
    assert a["histogram"] == b["histogram"] and a["energy_series"] == b["energy_series"]
    c = simulate(scene.replace(seed=8))
    assert c["histogram"] != a["histogram"]


def test_unasked_observables_cost_nothing():
    res = simulate(
        scene_from_dict({"scene": {"engine": "gas", "d": 2, "particles": 500, "duration": 2.0}})
    )
    for key in ("histogram", "energy_series", "sigma_estimate", "lorentzian", "snapshots"):
        assert key not in res


def test_majorant_beats_plain_rejection_with_a_tail():
    s = GasState(5000, 2, 1.0, 0.0, seed=2)
    run_gas_until(s, 200 * s.tau0, {"kind": "lottery", "rate": 0.003}, 1e30)
    accepted, _ = plain_rejection_rate(s, 100000)
    ours = s.collisions / s.candidates
    assert ours > 0.3 and ours > 5 * accepted / 100000


def test_cascade_quick_scene_covers_theory():
    res = simulate("cascade-3d-hard-spheres-quick")
    lo, hi = res["sigma_ci"]
    assert lo <= res["sigma_theory"] <= hi  # Eq. (main): 5.23365...
    assert abs(res["sigma_estimate"] / res["sigma_theory"] - 1) < 0.01


def test_ensemble_through_the_executor():
    rows = simulate_ensemble("cascade-3d-hard-spheres-quick", [1, 2], workers=2)
    assert len(rows) == 2 and rows[0]["sigma_estimate"] != rows[1]["sigma_estimate"]
    again = simulate_ensemble("cascade-3d-hard-spheres-quick", [1], workers=1)[0]
    rows[0].pop("wall_seconds"), again.pop("wall_seconds")
    assert rows[0] == again  # same seed, same numbers, whichever process ran it


@pytest.mark.slow
def test_cli_simulate_json_and_out(cli, tmp_path):
    out = cli.run("simulate", "cascade-3d-hard-spheres-quick", "--json", "--out", tmp_path)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    for key in ("scene", "sigma_estimate", "sigma_ci", "sigma_theory", "events", "wall_seconds"):
        assert key in data
    assert (tmp_path / "result.json").exists()


def test_cli_scenes_and_refusal(cli):
    out = cli.run("scenes")
    assert out.returncode == 0 and "cascade-2d-maxwell" in out.stdout
    out = cli.run("simulate", "nope")
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1


@pytest.fixture(scope="module")
def quick_validation(tmp_path_factory):
    from cascade_theory.sim.report import validate

    folder = tmp_path_factory.mktemp("validation")
    path = validate(folder, quick=True)
    data = json.loads((folder / "validation-quick.json").read_text())
    return folder, path.read_text(), data


@pytest.mark.slow
def test_validate_quick_writes_report(quick_validation):
    """Every quick row's own 95% interval covers Eq. (main), with a known systematic."""
    folder, text, data = quick_validation
    assert "| cascade-3d-hard-spheres-quick | cascade | 3 |" in text
    assert (folder / "figures" / "validation" / "driven-2d-maxwell-quick.png").exists()
    names = [n for n in data if n != "_provenance"]
    assert set(names) == {"cascade-3d-hard-spheres-quick", "driven-2d-maxwell-quick"}
    for name in names:
        res = data[name]
        lo, hi = res["sigma_ci"]
        assert res["sigma_window_systematic"] is not None, name  # estimable, not assumed 0
        assert lo <= res["sigma_theory"] <= hi, f"{name}: {res['verdict']}"  # Eq. (main)
        row = next(line for line in text.splitlines() if line.startswith(f"| {name} |"))
        assert "| yes |" in row, row


@pytest.mark.slow
def test_quick_validation_has_provenance(quick_validation):
    from cascade_theory.sim.provenance import stale_reasons

    _, _, data = quick_validation
    names = [n for n in data if n != "_provenance"]
    assert stale_reasons(data["_provenance"], names) == []


@pytest.mark.slow
@pytest.mark.machine
def test_quick_validation_agrees_with_the_stored_evidence(quick_validation):
    """The quick scenes rerun now against cascade_theory/data/validation.json.

    Same code and seed give the same numbers; if the code changed the random
    streams, the two estimates are independent and their difference has the
    standard deviation hypot(sem_now, sem_stored): 3 of them is the tolerance.
    """
    from pathlib import Path

    import cascade_theory

    _, _, data = quick_validation
    stored_path = Path(cascade_theory.__file__).parent / "data" / "validation.json"
    stored = json.loads(stored_path.read_text())
    for name in (n for n in data if n != "_provenance"):
        now, then = data[name], stored[name]
        tol = 3 * float(np.hypot(now["sigma_sem"], then["sigma_sem"]))
        assert abs(now["sigma_estimate"] - then["sigma_estimate"]) <= tol, name
        assert now["sigma_theory"] == pytest.approx(then["sigma_theory"], rel=1e-14)


def test_scan_scene_fits_exponents():
    from cascade_theory.driven.scaling import scaling_exponents

    scene = scene_from_dict(
        {
            "scene": {"engine": "gas", "d": 1, "lam": 0.0, "particles": 3000, "duration": 200.0},
            "effects": {"injection": {"kind": "lottery", "rate": 1e-2}},
            "scan": {"rates": [1e-2, 3e-3]},
        }
    )
    res = simulate(scene)
    assert len(res["scan"]) == 2 and set(res["exponent_fit"]) == {"V", "v0"}
    assert res["exponent_theory"] == scaling_exponents(1, 0.0, 2.0)  # Sec. VI: -1/2, +1/2
    assert res["exponent_fit"]["V"] < 0 < res["exponent_fit"]["v0"]


@pytest.mark.parametrize("lam", [1.0, 0.5])
def test_cooling_cascade_collapses_onto_phi(lam):
    scene = scene_from_dict(
        {
            "scene": {
                "engine": "cascade",
                "d": 1,
                "lam": lam,
                "lines": 20000,
                "v_min": 1e-9,
                "duration": 1000.0,
            },
            "effects": {"switch_off": {"at": 1.0}},
            "observe": {"cutoff": True, "snapshots": [200.0, 400.0]},
        }
    )
    res = simulate(scene)
    assert res["collapse_max_deviation"] < 0.05  # issue acceptance
    # V(t) = (c lam t)^(-1/lam), c = 2^-lam/lam (Sec. VII): exponent -1/lam within 10%
    assert abs(res["cutoff_decay_exponent"] * lam + 1) < 0.1
    assert abs(res["cutoff_fit"]["A"] / 2 - 1) < 0.3


@pytest.mark.slow
def test_bins_conserve_and_collapse():
    from cascade_theory.sim.bins import cooling_run
    from cascade_theory.sim.observe import cutoff_collapse

    res = cooling_run(gamma=1e-2, v_inj=30.0, t_steady=4.0, t_cool=0.3, snapshots=4, per_decade=10)
    assert res["mass_error"] < 1e-12 and abs(res["momentum"]) < 1e-12  # exact splitting
    v, fs = res["v"], res["f_steady"]
    ok = (v > 0) & (fs > 0)
    coll = cutoff_collapse(
        [v[ok]] * 4,
        [s["f"][ok] / fs[ok] for s in res["snapshots"]],
        [s["t"] for s in res["snapshots"]],
        1.0,
    )
    assert coll["collapse_max_deviation"] < 0.1  # a short range: the full scene gets 0.02
    assert 1.5 < coll["tail_rate"] < 2.5  # phi ~ a_1 exp(-2x)


def test_bins_scene_refusals():
    from cascade_theory.sim.bins import run_bins

    s = scene_from_dict(
        {
            "scene": {"engine": "bins", "d": 1, "duration": 2.0},
            "effects": {"injection": {"kind": "lottery", "rate": 0.01}},
        }
    )
    with pytest.raises(ValueError, match="maxwellian"):
        run_bins(s)


@pytest.mark.slow
def test_bins_monte_carlo_conserves_and_agrees_with_deterministic():
    from cascade_theory.sim.bins import cooling_run, cooling_run_mc

    common = {
        "gamma": 1e-2,
        "v_inj": 30.0,
        "t_steady": 3.0,
        "t_cool": 0.2,
        "snapshots": 2,
        "per_decade": 10,
    }
    mc = cooling_run_mc(**common, eta=2e-3, seed=3)
    assert mc["mass_error"] < 1e-12 and abs(mc["momentum"]) < 1e-12  # both bins move each event
    det = cooling_run(**common, top=5.0)
    v = mc["v"]
    band = (v > 1) & (v < 7.5) & (det["f_steady"] > 0)
    # the Monte Carlo mean is the deterministic step: steady states agree in the power-law range
    assert np.max(np.abs(mc["f_steady"][band] / det["f_steady"][band] - 1)) < 0.15
    again = cooling_run_mc(**common, eta=2e-3, seed=3)
    assert np.array_equal(again["f_steady"], mc["f_steady"])  # same seed, same result


def test_scene_method_keys():
    from cascade_theory.core.params import ParameterError

    with pytest.raises(ParameterError, match=r"scene\.method"):
        scene_from_dict({"scene": {"engine": "bins", "d": 1, "method": "exact"}})


def _pair_sum(u, power):
    """sum over pairs i < j of |u_i - u_j|^power (exact, O(N^2))."""
    total = 0.0
    for i in range(len(u) - 1):
        total += float(np.sum(np.linalg.norm(u[i + 1 :] - u[i], axis=1) ** power))
    return total


def _sphere_moment(d, a):
    """<|n_1|^a> on the unit sphere: Gamma(d/2) Gamma((a+1)/2) / (sqrt(pi) Gamma((d+a)/2))."""
    from math import exp, lgamma, log, pi

    return exp(lgamma(d / 2) + lgamma((a + 1) / 2) - 0.5 * log(pi) - lgamma((d + a) / 2))


@pytest.mark.parametrize(("d", "lam"), [(1, 1.0), (2, 1.0), (3, 1.0), (2, 0.5), (3, 0.0), (4, 1.0)])
def test_collision_and_dissipation_rates_equal_the_exact_pair_sums(d, lam):
    """The class sampler (and the |g.n|-weighted normal for hard spheres) is exact.

    A nearly elastic gas (r = 1 - 2e-6) at a Maxwellian is stationary, so the accepted
    collisions in time T are Poisson with mean T (1/N) sum_{i<j} <|g.n|^lam>_n, and the
    dissipated energy has mean T p(1-p) (1/N) sum_{i<j} <|g.n|^(lam+2)>_n; both pair
    sums are computed exactly at the start and the end.  A sampler with the wrong
    angular law changes the second (E cos^2 is 2/3 under cos weighting in 2D, 1/2
    uniform) and a wrong bound changes the first.
    """
    n = 1500
    s = GasState(n, d, lam, 1 - 2e-6, seed=11)
    u = np.random.default_rng(5).normal(size=(n, d))
    s.set_velocities(u - u.mean(axis=0))
    p = s.p

    def rates(v):
        rate = _sphere_moment(d, lam) * _pair_sum(v, lam) / n
        loss = p * (1 - p) * _sphere_moment(d, lam + 2) * _pair_sum(v, lam + 2) / n
        loss2 = (p * (1 - p)) ** 2 * _sphere_moment(d, lam + 4) * _pair_sum(v, lam + 4) / n
        return rate, loss, loss2

    before = rates(s.u.copy())
    T = 30000 / before[0]  # about 3e4 collisions
    run_gas_until(s, T, None, 0.0)
    after = rates(s.u.copy())
    rate, loss, loss2 = ((a + b) / 2 for a, b in zip(before, after, strict=True))
    assert abs(before[0] / after[0] - 1) < 0.01  # stationary, as assumed
    k = s.collisions
    assert abs(k - rate * T) < 4.5 * np.sqrt(rate * T)  # Poisson count
    dissipated = s.dissipated
    assert abs(dissipated - loss * T) < 4.5 * np.sqrt(loss2 * T)  # compound Poisson


def test_validation_report_carries_the_convergence_scans():
    # issue 18 item 2: the driven gas's approach to Eq. (main) in docs/validation.md; the pull
    # (3.2 - 3.0)/0.1 = +2.0 is computed by hand
    from cascade_theory.sim.report import _SECTIONS, render_markdown

    conv = {
        "_provenance": {"created": "2026-01-01"},
        "scenes": {
            "scan-x": {
                "sigma_theory": 3.0,
                "extrapolated": {"sigma": 3.2, "err": 0.1},
                "fit_log": {"chi2": 1.0, "dof": 2},
                "points": [{"V_over_v0": 50.0}, {"V_over_v0": 900.0}],
            },
            "scan-y": {  # issue 28: the derived form's fit is the one shown
                "sigma_theory": 3.0,
                "extrapolated": {"sigma": 2.9, "err": 0.05},
                "fit_log": {"chi2": 9.0, "dof": 2},
                "fit_theory": {"chi2": 2.5, "dof": 3},
                "points": [{"V_over_v0": 60.0}, {"V_over_v0": 3000.0}],
            },
        },
    }
    text = render_markdown(
        {"quick": True, "sections": {s: [] for s in _SECTIONS}, "convergence": conv}
    )
    assert "| scan-x | 50 to 900 | 3.2000 +- 0.1000 | 3.0000 | +2.0 | 1.0/2 |" in text
    assert "| scan-y | 60 to 3000 | 2.9000 +- 0.0500 | 3.0000 | -2.0 | 2.5/3 |" in text
    assert "figures/convergence.png" in text
    assert "## The driven gas" not in render_markdown(
        {"quick": True, "sections": {s: [] for s in _SECTIONS}}
    )


def test_a_result_shows_itself_in_jupyter():
    pytest.importorskip("pandas")
    from cascade_theory.outputs.notebook import sim_result_html
    from cascade_theory.sim.run import simulate

    res = simulate("cascade-3d-hard-spheres-quick")
    assert isinstance(res, dict) and res._repr_html_() == sim_result_html(res)
    assert "sigma_estimate" in res.to_pandas().index
