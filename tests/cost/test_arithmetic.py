"""The cost model's arithmetic (no wall-time assertions: the factor-2 check is in the report)."""

import math

import pytest

from cascade_theory.core.params import ParameterError
from cascade_theory.cost.prediction import (
    CostLaws,
    LogLogTable,
    PowerLaw,
    TermLaw,
    fit_power_law,
    fit_term_law,
    format_seconds,
    load_laws,
    predict_seconds,
)


@pytest.mark.machine
def test_fit_recovers_an_exact_power_law():
    # t = 3e-9 digits^2.2 exactly: the fit must return a and k to rounding
    digits = [100, 300, 1000, 4000]
    law = fit_power_law(digits, [3e-9 * d**2.2 for d in digits])
    assert math.isclose(law.k, 2.2, rel_tol=1e-12) and math.isclose(law.a, 3e-9, rel_tol=1e-9)


def test_fit_is_least_squares_in_log_log():
    # three points off a line in log-log: slope of the regression by hand
    law = fit_power_law([1, 10, 100], [1.0, 10.0, 1000.0])
    assert math.isclose(law.k, 1.5, rel_tol=1e-12)  # slope of (0,0), (1,1), (2,3) in log10
    assert math.isclose(math.log10(law.a), -1 / 6, rel_tol=1e-12)  # mean(y) - k mean(x)


def test_prediction_scales_with_the_factor_and_grows_with_digits():
    model = CostLaws({"sigma": PowerLaw(1e-8, 2.0)}, 1.0)
    assert model.predict("sigma", 1000, factor=1.0) == pytest.approx(1e-2)
    assert model.predict("sigma", 1000, factor=3.0) == pytest.approx(3e-2)
    times = [predict_seconds("sigma", digits=d, factor=1.0) for d in (15, 100, 1000, 10000)]
    assert times == sorted(times) and times[0] < times[-1]


def test_calibration_data_gives_a_plausible_exponent():
    # the Arb path at 1000-4000 digits: time ~ digits^2 to digits^2.5 (theory.md measurements)
    laws = load_laws().laws
    assert 1.5 < laws["sigma"].k < 3.0 and 1.5 < laws["enclosure"].k < 3.0
    assert predict_seconds("enclosure", digits=1000, factor=1.0) > predict_seconds(
        "sigma", digits=1000, factor=1.0
    )


def test_unknown_kind_and_bad_digits_are_refused():
    # phi is predicted since issue 16 item 1; an unknown kind is still refused by name
    with pytest.raises(ParameterError, match="kind = bogus"):
        predict_seconds("bogus", digits=10, factor=1.0)
    with pytest.raises(ParameterError, match="digits"):
        predict_seconds("sigma", digits=0, factor=1.0)
    with pytest.raises(ParameterError, match="x"):
        predict_seconds("phi", digits=10, factor=1.0)  # phi needs x and lam


def test_term_law_fit_recovers_its_parameters():
    # seconds = 2e-3 + terms (1e-4 + 3e-9 dps^1.7) + 5 x 3e-9 dps^1.7, exactly
    law = TermLaw(2e-3, 1e-4, 3e-9, 1.7, 5.0)
    rows = [(n, d, float(law(n, d))) for n in (1, 10, 100, 1000) for d in (25, 200, 1000, 4000)]
    fit = fit_term_law(rows)
    assert abs(fit.k - 1.7) < 1e-3
    for n, d, seconds in rows:
        assert abs(float(fit(n, d)) / seconds - 1) < 1e-3


def test_log_log_table_interpolates_and_extrapolates():
    law = LogLogTable((10, 100, 1000), (1e-3, 1e-2, 1.0))
    assert law(5) == pytest.approx(1e-3)  # flat below the first point
    assert law(100) == pytest.approx(1e-2)
    assert law(316) == pytest.approx(1e-2 * 3.16**2, rel=1e-3)  # slope 2 between 100 and 1000
    k = law.k  # the top three points: log-log slope of (1,-3), (2,-2), (3,0) is 1.5
    assert k == pytest.approx(1.5)
    assert law(10000) == pytest.approx(1.0 * 10**k)


def test_series_prediction_follows_the_cancellation():
    # 1 - phi(2^-k) needs ~ C (k ln 2)^2 / ln 10 working digits (C = 1/(2 ln 2)):
    # 424 at k = 50, 1626 at k = 100; the series time grows with both terms and digits
    times = [
        predict_seconds("one_minus_phi", x=f"2^-{k}", lam=1, digits=15, factor=1.0)
        for k in (10, 50, 100, 200)
    ]
    assert times == sorted(times)
    assert times[-1] / times[1] > 50  # 4x the digits^1.9 and 4x the terms


def test_table_and_simulation_predictions():
    one = predict_seconds("table", points=48, digits=1000, workers=1, factor=1.0)
    two = predict_seconds("table", points=48, digits=1000, workers=2, factor=1.0)
    assert 1.5 < one / two < 2.0  # two workers: half the points each, plus the start-up
    sigma = predict_seconds("sigma", digits=1000, factor=1.0)
    assert one == pytest.approx(48 * sigma * load_laws().rates["grid_over_sigma"])
    # a built-in scene: its typical_seconds (the scene file's own statement)
    from cascade_theory.sim.scene import load_scene

    scene = load_scene("driven-2d-maxwell-quick")
    assert predict_seconds("simulate", scene=scene) == pytest.approx(scene.typical_seconds)
    assert predict_seconds("simulate", scene=scene, replicas=4, workers=2) == pytest.approx(
        2 * scene.typical_seconds
    )


def test_simulation_scales_with_the_work_relative_to_the_scene_file():
    import dataclasses

    from cascade_theory.sim.scene import load_scene

    scene = load_scene("driven-2d-maxwell-quick")
    bigger = dataclasses.replace(scene, particles=scene.particles * 3)
    assert predict_seconds("simulate", scene=bigger) == pytest.approx(3 * scene.typical_seconds)
    unknown = dataclasses.replace(scene, name="my-scene", typical_seconds=None)
    rate = load_laws().rates["sim_gas"]
    assert predict_seconds("simulate", scene=unknown) == pytest.approx(
        rate * scene.particles * scene.duration
    )


@pytest.mark.machine
def test_calibration_fits_its_own_data_within_a_factor_two():
    # the stored fits against the stored measurements (the bench row checks fresh timings)
    import json
    from importlib import resources

    data = json.loads(
        resources.files("cascade_theory").joinpath("data", "cost.json").read_text("utf-8")
    )
    model = load_laws()
    for kind, rows in data["terms"].items():
        for terms, dps, seconds in rows:
            ratio = float(model.terms[kind](terms, dps)) / seconds
            assert 0.45 < ratio < 2.1, (kind, terms, dps, ratio)


def test_format_seconds():
    assert format_seconds(0.5) == "0.5 s"
    assert format_seconds(90) == "1.5 min"
    assert format_seconds(3 * 86400) == "3 days"
