"""Simulation claims on synthetic evidence files: intervals, provenance, missing data.

The files are written to tmp_path; each case is built so that the expected
status follows from the stated rule (issue 18: statistical interval first,
the window systematic only as a stated qualification, unknown never 0,
evidence without current provenance at most qualified).
"""

import json

import pytest

from cascade_theory.claims.evidence import load_evidence
from cascade_theory.claims.sec6_driven import (
    lorentzian_claim,
    scales_1d_claim,
    scales_2d_claim,
    sigma_agreement_claim,
)
from cascade_theory.claims.sec7_time_dependent import cooling_collapse_claim
from cascade_theory.sim.provenance import current_provenance, stale_reasons

DRIVEN = {  # theory values: sigma of Eq. (main), r = 0 (values printed in docs/verification.md)
    "driven-1d-maxwell": 2.0,
    "driven-1d-hard-spheres": 3.0,
    "driven-2d-maxwell": 3.195202133015776,
    "driven-2d-hard-spheres": 4.14921916661942,
    "driven-3d-hard-spheres": 5.233652614436881,
}


def _driven(theory, offset=0.0, half=0.003, systematic=0.01):
    est = theory + offset
    sys_ = systematic if systematic is not None else 0.0
    return {
        "sigma_estimate": est,
        "sigma_ci_stat": [est - half, est + half],
        "sigma_ci": [est - half - sys_, est + half + sys_],
        "sigma_window_systematic": systematic,
        "sigma_theory": theory,
    }


def _write(tmp_path, scenes, provenance=True):
    data = {name: _driven(th) for name, th in DRIVEN.items()}
    data.update(scenes)
    if provenance:
        data["_provenance"] = current_provenance(sorted(k for k in data if k in DRIVEN))
    path = tmp_path / "validation.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def _agreement(path, convergence=None):
    """The claim from a synthetic validation file, with no ensemble file unless given."""
    return sigma_agreement_claim(path, convergence or path.parent / "no-convergence.json")


def test_all_intervals_cover_with_current_provenance_agrees(tmp_path):
    c = _agreement(_write(tmp_path, {}))
    assert c.status == "agrees", c.explanation


def test_without_provenance_at_most_qualified(tmp_path):
    c = _agreement(_write(tmp_path, {}, provenance=False))
    assert c.status == "qualified"
    assert "no provenance recorded" in c.explanation
    assert "provenance_status" in c.verdict.rules


def test_stale_code_hash_caps(tmp_path):
    path = _write(tmp_path, {})
    data = json.loads(path.read_text())
    data["_provenance"]["code_hash"] = "0" * 64
    path.write_text(json.dumps(data))
    c = _agreement(path)
    assert c.status == "qualified" and "code changed" in c.explanation


def test_interval_missing_beyond_the_systematic_disagrees(tmp_path):
    th = DRIVEN["driven-2d-hard-spheres"]
    # 1% low with a statistical half-width 0.003 and a systematic 0.01: misses by 0.028
    path = _write(tmp_path, {"driven-2d-hard-spheres": _driven(th, offset=-0.0415)})
    c = _agreement(path)
    assert c.status == "disagrees"
    assert "beyond the window systematic" in c.explanation


def test_only_the_systematic_covers_is_stated(tmp_path):
    th = DRIVEN["driven-1d-hard-spheres"]
    path = _write(tmp_path, {"driven-1d-hard-spheres": _driven(th, -0.07, 0.0025, 0.45)})
    c = _agreement(path)
    assert c.status == "qualified"
    assert "driven-1d-hard-spheres" in c.explanation
    assert "only the window systematic covers it" in c.explanation


def test_unknown_systematic_is_not_zero(tmp_path):
    th = DRIVEN["driven-2d-maxwell"]
    path = _write(tmp_path, {"driven-2d-maxwell": _driven(th, systematic=None)})
    c = _agreement(path)
    assert c.status == "qualified" and "unknown" in c.explanation


def test_missing_scene_and_missing_file(tmp_path):
    path = _write(tmp_path, {})
    data = json.loads(path.read_text())
    del data["driven-3d-hard-spheres"]
    path.write_text(json.dumps(data))
    c = _agreement(path)
    assert c.status == "qualified" and "driven-3d-hard-spheres" in c.explanation
    missing = _agreement(tmp_path / "absent.json")
    assert missing.status == "unverifiable"


def test_provenance_key_is_not_a_scene(tmp_path):
    ev = load_evidence(_write(tmp_path, {}))
    assert "_provenance" not in ev.scenes and set(DRIVEN) <= set(ev.scenes)
    assert ev.stale(DRIVEN) == []


def _scan_2d(reached: bool, fit_v: float):
    v0 = 1e-6 if reached else 0.2  # (V/v0)^-0.149 < 0.1 needs V/v0 > 5e6
    scan = [{"rate": g, "V": V, "v0": v0} for g, V in ((1e-3, 26.6), (1e-4, 65.3))]
    return {
        "scan": scan,
        "exponent_fit": {"V": fit_v, "v0": 0.0},
        "exponent_theory": {"V": -0.8701560407677781, "v0": 0.0},  # -1/(sigma - 2 - 1)
        "balance_slope": 1.02,
    }


@pytest.mark.parametrize(
    ("reached", "fit_v", "expected"),
    [(False, -0.39, "qualified"), (True, -0.39, "disagrees"), (True, -0.87, "agrees")],
)
def test_scales_2d_qualification_is_computed(tmp_path, reached, fit_v, expected):
    name = "scaling-gamma-2d-hard-spheres"
    data = {name: _scan_2d(reached, fit_v), "_provenance": current_provenance([name])}
    path = tmp_path / "v.json"
    path.write_text(json.dumps(data))
    assert scales_2d_claim(path).status == expected


@pytest.mark.parametrize(("V", "expected"), [(26.5, "qualified"), (105.0, "agrees")])
def test_scales_1d_magnitude_is_computed(tmp_path, V, expected):
    name = "scaling-gamma-1d-maxwell"
    res = {
        "scan": [{"rate": 1e-4, "V": V, "v0": 0.0105}],
        "exponent_fit": {"V": -0.48, "v0": 0.50},
        "exponent_theory": {"V": -0.5, "v0": 0.5},  # -1/(2 - lam), (d+2-sigma)/... at lam = 0
    }
    path = tmp_path / "v.json"
    path.write_text(json.dumps({name: res, "_provenance": current_provenance([name])}))
    assert scales_1d_claim(path).status == expected


@pytest.mark.parametrize(("ks", "expected"), [(0.0030, "agrees"), (0.0050, "disagrees")])
def test_lorentzian_can_disagree(tmp_path, ks, expected):
    name = "driven-1d-maxwell"
    res = {"lorentzian": {"ks": ks, "ks_critical_5pct": 0.0043, "n": 100000, "v0": 0.0113}}
    path = tmp_path / "v.json"
    path.write_text(json.dumps({name: res, "_provenance": current_provenance([name])}))
    assert lorentzian_claim(path).status == expected


def _cooling(lam, deviation, exponent):
    return {
        "scene": {"scene": {"lam": lam}},
        "collapse_max_deviation": deviation,
        "cutoff_decay_exponent": exponent,
        "tail_rate": 2**lam,
    }


@pytest.mark.parametrize(
    ("deviation", "exponent", "expected"),
    [(0.02, -1.0, "agrees"), (0.08, -1.0, "disagrees"), (0.02, -0.8, "disagrees")],
)
def test_cooling_collapse_can_disagree(tmp_path, deviation, exponent, expected):
    names = [
        "cooling-1d-hard-spheres",
        "cooling-1d-hard-spheres-deterministic",
        "cooling-cascade-hard-spheres",
        "cooling-cascade-lam-half",
    ]
    data = {n: _cooling(1, 0.02, -1.0) for n in names[:3]}
    data[names[3]] = _cooling(0.5, deviation, 2 * exponent)  # Haff: V ~ t^(-1/lam) = t^-2
    data["_provenance"] = current_provenance(names)
    path = tmp_path / "v.json"
    path.write_text(json.dumps(data))
    assert cooling_collapse_claim(path).status == expected


def test_shipped_evidence_is_judged_by_its_provenance(ledger):
    ev = load_evidence()
    sim = [c for c in ledger if c.id.startswith("sim-") and c.id != "sim-gas-convergence"]
    assert len(sim) == 5
    for c in sim:
        assert "provenance_status" in c.verdict.rules, c.id
    if stale_reasons(ev.provenance, None):
        for c in sim:
            assert c.status != "agrees" and "Status capped" in c.explanation, c.id


def _ensembles(tmp_path, deviation_in_err, extrapolated_off=0.0):
    """A convergence file whose 2D hard-sphere scan ends deviation_in_err errors from theory."""
    th = DRIVEN["driven-2d-hard-spheres"]
    entry = {
        "d": 2,
        "lam": 1.0,
        "r": 0.0,
        "sigma_theory": th,
        "points": [{"V_over_v0": 2500.0, "sigma_local": th + deviation_in_err * 0.01, "sem": 0.01}],
        "extrapolated": {"sigma": th + extrapolated_off, "err": 0.02},
        "method": "synthetic",
        "ensembles": {"p_value": 0.4, "max_abs_z": 1.1},
    }
    data = {"_provenance": current_provenance([]), "scenes": {"convergence-2d-hs": entry}}
    path = tmp_path / "convergence.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(("dev", "expected"), [(1.5, "agrees"), (-3.5, "disagrees")])
def test_the_ensembles_state_their_level_of_agreement(tmp_path, dev, expected):
    # the extrapolation 4 of its errors low: a disagreement at the largest range stands
    c = _agreement(_write(tmp_path, {}), _ensembles(tmp_path, dev, extrapolated_off=-0.08))
    assert c.status == expected, c.explanation
    assert "convergence-2d-hs: at V/v0 = 2500 the ensemble gives" in c.computed
    assert f"{dev:+.1f} err" in c.computed


def test_a_finite_range_offset_whose_extrapolation_agrees_is_qualified(tmp_path):
    # 5 errors off at the largest range, but the scan's derived extrapolation agrees (and
    # the file carries no check that fails): an offset of finite range, not a disagreement
    c = _agreement(_write(tmp_path, {}), _ensembles(tmp_path, 5.0))
    assert c.status == "qualified", c.explanation
    assert "a finite-range offset: the derived extrapolation agrees" in c.explanation
