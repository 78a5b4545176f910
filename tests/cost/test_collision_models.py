"""Cost predictions for every collision model and for phi in d > 1 (issue 25, defect 1).

The cost model asks a model for its :meth:`~cascade_theory.collision.CollisionModel.cost_hint`
(never its class) and predicts from that family's law, fitted to ``data/cost_models.json``.
No wall-time assertion here: the refusals use budgets far below the predictions (a second
or more against hundredths), and the fits are tested against their stored measurements;
how the predictions compare with this machine's times is `cascade-theory bench cost`'s
report (docs/cost.md).
"""

import ast
import json
import math
from importlib import resources
from pathlib import Path

import pytest

from cascade_theory.collision import CostHint, PaperModel, RandomRestitutionModel, UniformLaw
from cascade_theory.collision.restitution import (
    AdiabaticModel,
    ViscoelasticLaw,
    ViscoelasticModel,
)
from cascade_theory.core.params import ParameterError
from cascade_theory.cost import prediction as cost
from cascade_theory.cost.bench import _model_cases
from cascade_theory.cost.prediction import (
    CALIBRATION_MODELS,
    MODELS_COMMAND,
    TermLaw,
    calibration_model,
    fit_families,
    fit_term_law,
    load_laws,
    predict_seconds,
)

ROOT = Path(__file__).resolve().parents[2]


def assert_refused(out, *needles):
    """Exit 2, one line on stderr naming the prediction and the budget, nothing on stdout."""
    assert out.returncode == 2, out.stderr
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    assert "predicted to take" in lines[0] and "--max-seconds" in lines[0]
    for needle in needles:
        assert needle in lines[0], lines[0]
    assert out.seconds < 30


def stored() -> dict:
    text = resources.files("cascade_theory").joinpath("data", "cost_models.json")
    return json.loads(text.read_text("utf-8"))


def scale() -> float:
    """cost_models.json's seconds in the units of cost.json's reference (what predict uses)."""
    return load_laws().reference_seconds / stored()["reference"]["seconds"]


# ------------------------------------------------------------- the hints ----
def test_every_model_class_names_a_calibrated_path():
    model = load_laws()
    known = set(model.families) | {"paper", "none"}
    models = [
        calibration_model(p, 2 if p in ("mixture", "species") else 1) for p in CALIBRATION_MODELS
    ]
    models += [
        PaperModel(3, 1, 0),
        AdiabaticModel(3, 1, ViscoelasticLaw("0.1"), 1),
        ViscoelasticModel(3, 1, ViscoelasticLaw("0.9")),
    ]
    for m in models:
        hint = m.cost_hint()
        assert isinstance(hint, CostHint) and hint.path in known, (m, hint)
        assert hint.size >= 1
        assert model.predict_model("sigma", hint, 30, factor=1.0) >= 0
    assert calibration_model("mixture", 3).cost_hint() == CostHint("mixture", 3)
    assert calibration_model("species", 3).cost_hint() == CostHint("species", 9)
    assert AdiabaticModel(3, 1, ViscoelasticLaw("0.1"), 1).cost_hint().path == "quadrature"
    assert ViscoelasticModel(3, 1, ViscoelasticLaw("0.9")).cost_hint().path == "none"


def test_the_cost_model_asks_the_model_and_never_checks_its_class():
    tree = ast.parse((ROOT / "cascade_theory" / "cost" / "prediction.py").read_text("utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "isinstance":
            names = ast.unparse(node.args[1])
            assert not any(w in names for w in ("Model", "Mixture", "Law")), names


def test_an_unknown_path_is_refused_with_the_calibrated_ones():
    with pytest.raises(ParameterError, match="cost path = gauss") as exc:
        load_laws().predict_model("sigma", CostHint("gauss"), 30, factor=1.0)
    assert "uniform" in str(exc.value) and "paper" in str(exc.value)
    with pytest.raises(ParameterError, match="for enclosure"):  # no certificate to predict
        load_laws().predict_model("enclosure", CostHint("quadrature"), 30, factor=1.0)


def test_the_paper_path_is_the_sigma_law_and_a_model_scales_with_its_size():
    m = load_laws()
    paper = predict_seconds("sigma", digits=60, model=PaperModel(2, 1, "1/2"), factor=1.0)
    assert paper == predict_seconds("sigma", digits=60, factor=1.0)
    sizes = [
        predict_seconds("sigma", digits=60, model=calibration_model("mixture", k), factor=1.0)
        for k in (1, 2, 3)
    ]
    assert sizes[0] < sizes[1] < sizes[2]
    assert m.predict_model("sigma", CostHint("none"), 60, factor=1.0) == 0.0


# ------------------------------------------------------- the stored fits ----
@pytest.mark.machine
def test_every_family_fit_is_within_a_factor_2_of_its_stored_measurements():
    # The promise of issue 25: within 2x for every model family at the tested points.
    data, model = stored(), load_laws()
    assert set(data["rows"]) == set(CALIBRATION_MODELS) == set(model.families)
    for path, kinds in data["rows"].items():
        for kind, rows in kinds.items():
            law = model.families[path][kind]
            for size, digits, seconds in rows:
                ratio = law(size, digits) / (seconds * scale())
                assert 0.5 <= ratio <= 2.0, (path, kind, size, digits, ratio)


@pytest.mark.slow
@pytest.mark.machine
def test_the_stored_fits_are_what_fitting_the_stored_rows_gives():
    data = stored()
    refit = fit_families(data["rows"])
    for path, kinds in data["rows"].items():
        for kind, rows in kinds.items():
            law, then = TermLaw(**refit[path][kind]), TermLaw(**data["fits"][path][kind])
            for size, digits, _ in rows:
                assert law(size, digits) == pytest.approx(then(size, digits), rel=1e-3)
            assert then.e == 0.0  # no per-call precision term in a family's law


@pytest.mark.machine
def test_random_r_is_predicted_from_its_own_measurements_not_the_papers():
    # Defect: sigma of beta:2:3 was predicted by sigma(3, 1, 0)'s law, 800 times too low.
    rows = {tuple(r[:2]): r[2] * scale() for r in stored()["rows"]["beta"]["sigma"]}
    beta = calibration_model("beta")
    for (_, digits), seconds in rows.items():
        predicted = predict_seconds("sigma", digits=digits, model=beta, factor=1.0)
        paper = predict_seconds("sigma", digits=digits, factor=1.0)
        assert 1 / 20 <= predicted / seconds <= 20
        assert seconds / paper > 20  # the old prediction misses by far more than that
    # a uniform law at 400 digits (the defect ran 17 s on 0.03 s predicted)
    uniform = RandomRestitutionModel(3, 1, UniformLaw("0.6", "0.95"))
    top = max(r[2] for r in stored()["rows"]["uniform"]["sigma"]) * scale()
    assert predict_seconds("sigma", digits=400, model=uniform, factor=1.0) > top


def test_phi_d_is_predicted_from_its_stored_solves():
    rows = stored()["phi_d"]["rows"]
    for d, _, _, seconds in rows:
        predicted = predict_seconds("phi_d", d=d, factor=1.0)
        assert 0.5 <= predicted / (seconds * scale()) <= 2.0, (d, seconds)
    # the impact quadrature of d > 1: several times the d = 1 solve
    assert predict_seconds("phi_d", d=3, factor=1.0) > 2 * predict_seconds("phi_d", d=1, factor=1.0)


def test_the_data_file_records_how_it_was_measured():
    data = stored()
    assert data["command"] == MODELS_COMMAND and "calibrate_models" in MODELS_COMMAND
    assert data["source"].startswith("cost.calibrate_models")
    assert set(data["models"]) == set(CALIBRATION_MODELS)


# -------------------------------------------------------- the CLI refuses ----
@pytest.mark.parametrize(
    ("r", "digits", "budget"),
    [
        ("beta:2:3", "15", "0.02"),
        ("uniform:0:0.5", "15", "0.02"),
        # a finite law is a sum of Eq. (main) since issue 25 (ms): 3000 digits, ~0.1 s
        ("values:0.2,0.8:weights:1,3", "3000", "0.001"),
    ],
)
def test_sigma_of_a_random_r_is_refused_before_any_work(cli, r, digits, budget):
    # predicted 50-100 times the budget; the old prediction (sigma(3, 1, 0)'s law, ~2 ms)
    # let a random-r sigma run for seconds and exit 0
    out = cli.run(
        "sigma", "--d", "3", "--lam", "1", "--r", r, "--digits", digits, "--max-seconds", budget
    )
    assert_refused(out, "sigma of ", f"{digits} digits", "cheaper:")


def test_sigma_of_a_uniform_law_at_400_digits_is_refused(cli):
    # predicted about 17 s (it ran 17 s on 0.03 s predicted); whether a --digits option
    # fits 1 s depends on the machine factor, so only the refusal is asserted
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "uniform:0.6:0.95", "--digits", "400",
        "--max-seconds", "1",
    )  # fmt: skip
    assert_refused(out, "random-restitution at 400 digits", "cheaper:")


def test_a_certified_species_mixture_is_refused_with_its_own_law(cli):
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "0", "--masses", "1,10",
        "--fractions", "0.5,0.5", "--digits", "3000", "--certified", "--max-seconds", "0.01",
    )  # fmt: skip
    assert_refused(out, "species-mixture at 3000 digits")


def test_a_model_table_is_refused_before_any_work(cli):
    out = cli.run("table", "--d", "2,3", "--lam", "1", "--r", "beta:2:3", "--max-seconds", "0.02")
    assert_refused(out, "a table of random-restitution", "(2 points)")


@pytest.mark.slow
def test_phi_in_d_greater_than_1_is_refused_before_the_solve(cli):
    # one cold solve of cutoff_d: seconds; it ran 7 s under --max-seconds 1
    out = cli.run(
        "phi", "--d", "3", "--lam", "0.5", "--r", "0.5", "--x", "1", "--max-seconds", "0.05"
    )
    assert_refused(out, "phi (d = 3, r = 1/2, 1 solve of cutoff_d)")
    out = cli.run(
        "phi", "--d", "2", "--lam", "0.5,1", "--r", "0", "--x", "1", "--max-seconds", "0.05"
    )
    assert_refused(out, "2 solves of cutoff_d")


@pytest.mark.slow
def test_phi_in_d_greater_than_1_checks_its_parameters_before_predicting(cli):
    out = cli.run("phi", "--d", "5", "--lam", "1", "--x", "1", "--max-seconds", "0.01")
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert "d = 5 is out of range" in out.stderr and "predicted" not in out.stderr


def test_a_viscoelastic_r_gives_its_own_error_not_a_budget_refusal(cli):
    out = cli.run(
        "sigma", "--d", "3", "--lam", "1", "--r", "viscoelastic:0.9:0", "--max-seconds", "0.01"
    )
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert "no exponent" in out.stderr and "predicted to take" not in out.stderr


@pytest.mark.slow
def test_phi_json_away_from_the_paper_series_has_its_prediction_and_time(cli):
    # d = 1, r = 1/2 takes the cutoff_d path of d > 1 (the cheapest solve, about 2 s)
    out = cli.run("phi", "--d", "1", "--r", "0.5", "--lam", "1", "--x", "0.5,1", "--json")
    assert out.returncode == 0, out.stderr
    first, second = (json.loads(line) for line in out.stdout.splitlines())
    assert first["method"] == "cutoff_d"
    assert first["predicted_seconds"] == pytest.approx(predict_seconds("phi_d", d=1), rel=2)
    assert second["predicted_seconds"] == 0.0  # the same lam: the solve is cached
    assert first["seconds"] > 0 and second["seconds"] >= 0
    assert math.isfinite(first["seconds"])


# ---------------------------------------------------------------- bench ----
def test_bench_cost_has_a_row_for_every_model_family_and_phi_d():
    cases = _model_cases(quick=False)
    paths = {where.split(",")[0] for kind, where, *_ in cases if kind == "sigma"}
    assert paths == set(CALIBRATION_MODELS)
    enclosed = {where.split(",")[0] for kind, where, *_ in cases if kind == "enclosure"}
    assert enclosed == {p for p, grids in CALIBRATION_MODELS.items() if "enclosure" in grids}
    assert [kind for kind, *_ in cases].count("phi_d") == 1
    for kind, _, params, _ in cases:  # each row is predicted from the model's hint
        assert predict_seconds(kind, factor=1.0, **params) > 0
    quick = [(kind, params) for kind, _, params, _ in _model_cases(quick=True)]
    assert quick and "phi_d" not in {kind for kind, _ in quick}
    for kind, params in quick:  # only the fast families
        if kind == "sigma":
            assert predict_seconds("sigma", factor=1.0, **params) <= 0.1


def test_the_family_grids_fit_their_paths():
    # every path calibrated for the enclosure is certifiable, and every calibration model is
    # the path it is measured for
    for path, grids in CALIBRATION_MODELS.items():
        for count in {c for g in grids.values() for c, _ in g}:
            model = calibration_model(path, count)
            assert model.cost_hint().path == path
            runs = cost.model_runs(path, count, 15)
            assert ("enclosure" in runs) == ("enclosure" in grids), path


@pytest.mark.machine
def test_fixed_parameters_stay_fixed_and_the_rest_is_recovered():
    # c0 + size a digits^k with c1 = e = 0 given: the fit recovers c0, a, k and keeps the zeros
    rows = [(1, d, 0.4 + 2e-5 * d**1.7) for d in (15, 30, 60, 120, 400)]
    law = fit_term_law(rows, {"c1": 0.0, "e": 0.0})
    assert law.c1 == 0.0 and law.e == 0.0
    assert (law.c0, law.a, law.k) == pytest.approx((0.4, 2e-5, 1.7), rel=1e-5)
    # a size that varies determines c1: c0 + n (c1 + a d^k)
    rows = [(n, d, 0.01 + n * (0.3 + 1e-4 * d**1.2)) for n in (1, 2, 4) for d in (15, 60, 120)]
    law = fit_term_law(rows, {"e": 0.0})
    assert (law.c0, law.c1, law.a, law.k) == pytest.approx((0.01, 0.3, 1e-4, 1.2), rel=1e-4)


def test_bench_cost_refuses_an_unknown_kind_before_measuring():
    from cascade_theory.cost.bench import bench_cost

    with pytest.raises(
        ParameterError, match=r"kinds = sigmaa is out of range: allowed kinds among .*sigma"
    ):
        bench_cost(quick=True, kinds=["sigma", "sigmaa"])
