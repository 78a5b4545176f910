"""The ledger's "nonlinear gas converges to sigma" claim on synthetic convergence files.

Rule (issue 18 item 2): agrees if |extrapolated - theory| <= 2 err for every
scene, disagrees if > 3 err for any, otherwise qualified; no file: unverifiable;
no current provenance: at most qualified.
"""

import json

import pytest

from cascade_theory.claims.sec6_driven import convergence_claim
from cascade_theory.sim.provenance import current_provenance

# sigma of Eq. (main) at r = 0 (docs/verification.md, sigma-hs-2d / sigma-hs-3d / sigma-mm-2d)
THEORY = {
    "driven-2d-hard-spheres": (2, 1.0, 4.14921916661942),
    "driven-3d-hard-spheres": (3, 1.0, 5.233652614436881),
    "driven-2d-maxwell": (2, 0.0, 3.195202133015776),
}


def _scene(name, deviations_in_err, err=0.002):
    d, lam, th = THEORY[name]
    return {
        "d": d,
        "lam": lam,
        "r": 0.0,
        "sigma_theory": th,
        "points": [
            {"V_over_v0": x, "sigma_local": th - 0.05 / x**0.5, "sem": 0.001}
            for x in (100.0, 400.0, 1600.0)
        ],
        "extrapolated": {"sigma": th + deviations_in_err * err, "err": err},
        "method": "local exponent against V/v0, extrapolated in (V/v0)^-1/2",
    }


def _write(tmp_path, deviations, provenance=True, err=0.002):
    scenes = {n: _scene(n, dev, err) for n, dev in zip(THEORY, deviations, strict=True)}
    data = {"scenes": scenes}
    if provenance:
        data["_provenance"] = current_provenance(list(THEORY))
    path = tmp_path / "convergence.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("deviations", "expected"),
    [
        ((0.5, -1.0, 1.99), "agrees"),  # every scene within 2 err
        ((0.5, -2.5, 1.0), "qualified"),  # one scene between 2 and 3 err
        ((0.5, -2.5, 3.2), "disagrees"),  # one scene beyond 3 err
        ((-3.5, 0.0, 0.0), "disagrees"),
    ],
)
def test_convergence_rule(tmp_path, deviations, expected):
    c = convergence_claim(_write(tmp_path, deviations))
    assert c.id == "sim-gas-convergence" and c.status == expected, c.explanation
    assert "convergence_status" in c.verdict.rules


def test_without_provenance_at_most_qualified(tmp_path):
    c = convergence_claim(_write(tmp_path, (0.0, 0.0, 0.0), provenance=False))
    assert c.status == "qualified" and "no provenance recorded" in c.explanation
    # a disagreement is not lifted by the cap
    assert convergence_claim(_write(tmp_path, (5.0, 0, 0), provenance=False)).status == (
        "disagrees"
    )


def test_unknown_error_is_qualified(tmp_path):
    path = _write(tmp_path, (0.0, 0.0, 0.0))
    data = json.loads(path.read_text())
    data["scenes"]["driven-2d-maxwell"]["extrapolated"]["err"] = None
    path.write_text(json.dumps(data))
    c = convergence_claim(path)
    assert c.status == "qualified" and "unknown" in c.explanation


def test_missing_or_malformed_file_is_unverifiable(tmp_path):
    assert convergence_claim(tmp_path / "absent.json").status == "unverifiable"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"scenes": {"x": {"d": 2}}}))
    assert convergence_claim(bad).status == "unverifiable"
    empty = tmp_path / "empty.json"
    empty.write_text(json.dumps({"scenes": {}}))
    assert convergence_claim(empty).status == "unverifiable"


def test_computed_names_each_scene(tmp_path):
    c = convergence_claim(_write(tmp_path, (0.0, 0.0, 0.0)))
    for name in THEORY:
        assert name in c.computed


@pytest.mark.parametrize(("p_value", "expected"), [(0.3, "agrees"), (0.004, "qualified")])
def test_ensembles_that_disagree_leave_the_claim_qualified(tmp_path, p_value, expected):
    # issue 28: two independent ensembles must agree before a comparison with their errors
    # can agree; every extrapolation is within 2 err here
    path = _write(tmp_path, (0.5, -1.0, 1.0))
    data = json.loads(path.read_text())
    for entry in data["scenes"].values():
        entry["ensembles"] = {"p_value": 0.5, "max_abs_z": 1.0}
        entry["thermal"] = {"gas_minus_thermal": 0.001, "err": 0.002, "chi2": 3.0, "dof": 4}
    data["scenes"]["driven-2d-hard-spheres"]["ensembles"]["p_value"] = p_value
    path.write_text(json.dumps(data))
    c = convergence_claim(path)
    assert c.status == expected, c.explanation
    assert "two ensembles: p = " in c.computed and "thermal-target cascade +0.0010" in c.computed
    if expected == "qualified":
        assert "driven-2d-hard-spheres: the two ensembles differ" in c.explanation


def _ensemble_file(tmp_path, deviation_in_err, fit_chi2=3.0, long_range_dev=0.0):
    path = _write(tmp_path, (deviation_in_err, 0.0, 0.0))
    data = json.loads(path.read_text())
    for entry in data["scenes"].values():
        entry["ensembles"] = {"p_value": 0.5, "max_abs_z": 1.0}
        entry["thermal"] = {"gas_minus_thermal": 0.0, "err": 0.002, "chi2": 3.0, "dof": 4}
        entry["fit_theory"] = {"chi2": 3.0, "dof": 4}
        th = entry["sigma_theory"]
        entry["long_range_thermal"] = [{"V_over_v0": 1e5, "sigma_local": th, "sem": 0.002}]
    scan = data["scenes"]["driven-2d-hard-spheres"]
    scan["fit_theory"]["chi2"] = fit_chi2
    scan["long_range_thermal"][0]["sigma_local"] += long_range_dev
    path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize(
    ("dev", "fit_chi2", "long_dev", "expected", "says"),
    [
        (5.0, 3.0, 0.0, "disagrees", "misses the theory by 5.0 errors"),
        (5.0, 25.0, 0.0, "qualified", "the derived form is rejected by its chi2 (25.0/4"),
        (5.0, 3.0, 0.02, "qualified", "the estimator misses Eq. (main) on the linear theory"),
        (1.0, 3.0, 0.004, "agrees", ""),  # 2 errors of the estimator check: kept
    ],
)
def test_a_rejected_form_or_estimator_is_no_measurement(
    tmp_path, dev, fit_chi2, long_dev, expected, says
):
    # issue 28: an extrapolation with a rejected form, or an estimator that misses Eq. (main)
    # on the linear theory, neither agrees nor disagrees: the scan is qualified
    c = convergence_claim(_ensemble_file(tmp_path, dev, fit_chi2, long_dev))
    assert c.status == expected, c.explanation
    assert says in c.explanation


@pytest.mark.parametrize(
    ("dev", "z", "expected", "says"),
    [
        (1.0, 1.5, "agrees", ""),
        (1.0, 3.0, "qualified", "extrapolations differ by +3.0 errors (p = 0.0027)"),
        # a disagreement whose error is not confirmed stays a disagreement (weakest wins)
        (5.0, 3.0, "disagrees", "misses the theory by 5.0 errors"),
        (1.0, None, "agrees", ""),  # an older file without the per-ensemble extrapolations
    ],
)
def test_ensembles_own_extrapolations_confirm_the_error(tmp_path, dev, z, expected, says):
    # issue 28: the points of two ensembles may agree while their extrapolations do not
    # (2D hard spheres, two generations 3.1 errors apart): then the extrapolation's error is
    # not confirmed and the scan is at most qualified
    path = _ensemble_file(tmp_path, dev)
    data = json.loads(path.read_text())
    if z is not None:
        data["scenes"]["driven-2d-hard-spheres"]["ensembles"]["extrapolations"] = {"z": z}
    path.write_text(json.dumps(data))
    c = convergence_claim(path)
    assert c.status == expected, c.explanation
    assert says in c.explanation
    if z is not None:
        assert f"their extrapolations {z:+.1f} errors apart" in c.computed
