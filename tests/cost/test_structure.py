"""The cost model's structure: per-call terms, monotone laws, the stored fits, the digits ceiling.

No wall-time assertion: whether predictions are within a factor of 2 of measured times is
`cascade-theory bench cost`'s report (docs/cost.md), not a test.
"""

import dataclasses
import itertools
import json
import math
from importlib import resources

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from cascade_theory.core.params import MAX_DIGITS, ParameterError
from cascade_theory.cost.prediction import (
    AffineLaw,
    TermLaw,
    cascade_work,
    check_digits_ceiling,
    digits_ceiling_text,
    fit_affine,
    fit_all,
    fit_term_law,
    load_laws,
    predict_seconds,
)
from cascade_theory.sim.scene import load_scene


def stored() -> dict:
    text = resources.files("cascade_theory").joinpath("data", "cost.json").read_text("utf-8")
    return json.loads(text)


@pytest.mark.machine
def test_fit_affine_recovers_an_exact_line():
    # t = 0.04 + 6e-7 w exactly (the cascade's shape): both parameters to rounding
    work = [1e4, 1e5, 3e5, 1e6]
    law = fit_affine(work, [0.04 + 6e-7 * w for w in work])
    assert law.c0 == pytest.approx(0.04, rel=1e-9) and law.rate == pytest.approx(6e-7, rel=1e-9)


@pytest.mark.machine
def test_fit_affine_weighs_relative_misses():
    # two runs at w = 0 (t = 0.01, 0.02) and two at w = 1000 (t = 10, 12): the line's value
    # at each w minimises sum (v/t - 1)^2, so v = sum(1/t) / sum(1/t^2) (by hand):
    # 150 / 12500 = 0.012 at w = 0 (absolute least squares would give the mean, 0.015)
    # and (1/10 + 1/12) / (1/100 + 1/144) = 10.8197 at w = 1000
    law = fit_affine([0, 0, 1000, 1000], [0.01, 0.02, 10.0, 12.0])
    assert law.c0 == pytest.approx(0.012, rel=1e-9)
    assert law(1000) == pytest.approx((1 / 10 + 1 / 12) / (1 / 100 + 1 / 144), rel=1e-9)
    with pytest.raises(ValueError, match="two or more"):
        fit_affine([1.0], [1.0])


def _between(rows: list) -> list[tuple[float, float]]:
    """The measured ``(terms, dps)`` points and the geometric midpoints of neighbouring ones."""
    points = [(float(n), float(p)) for n, p, _ in rows]
    mids = [(math.sqrt(a[0] * b[0]), math.sqrt(a[1] * b[1])) for a, b in itertools.pairwise(points)]
    return points + mids


@pytest.mark.machine
def test_calibrate_round_trips_its_stored_fits():
    # The stored fits are what calibrate's fitting gives on the stored measurements, compared
    # where the fit determines them: its predictions at the measured points and between them.
    # Two minimisers of the same least squares agree there to far better than the law misses
    # the data; the tolerance is 1% of the fit's RMS log residual (0.18, 0.09 and 0.15 for
    # the series, a_n and the saddle: 0.1-0.2% in seconds). A fit of the wrong loss (seconds
    # instead of log seconds) or a dropped term moves the predictions by tens of percent.
    data = stored()
    refit = fit_all(data["terms"])
    assert refit.keys() == data["fits"].keys()
    for kind, rows in data["terms"].items():
        law, then = TermLaw(**refit[kind]), TermLaw(**data["fits"][kind])
        rms = math.sqrt(sum(math.log(then(n, p) / t) ** 2 for n, p, t in rows) / len(rows))
        for n, p in _between(rows):
            miss = math.log(law(n, p) / then(n, p))
            assert miss == pytest.approx(0, abs=0.01 * rms), (kind, n, p)
        # the parameters the data do not determine are dropped (exactly 0) or fixed at a
        # bound of k in both, never compared as numbers that the last rounding leaves
        for name in ("c0", "c1", "e"):
            assert (refit[kind][name] == 0) == (data["fits"][kind][name] == 0), (kind, name)
    rows = data["sim"]["cascade"]["rows"]
    law = fit_affine([n * math.log(1 / v) for n, v, _ in rows], [t for *_, t in rows])
    assert dataclasses.asdict(law) == pytest.approx(data["sim"]["cascade"]["fit"], rel=1e-9)
    assert load_laws().sims["cascade"] == AffineLaw(**data["sim"]["cascade"]["fit"])


@pytest.mark.machine
def test_term_fits_drop_what_the_data_do_not_determine():
    # Synthetic data from c0 + n (c1 + a p^k) with no per-call precision term (e = 0) and k = 3
    # (the upper bound): the fit drops e and fixes k at its bound; the rest it recovers.
    rows = [(n, p, 0.004 + n * (7e-5 + 9e-11 * p**3)) for n in (2, 40, 400) for p in (20, 200, 900)]
    law = fit_term_law(rows)
    assert law.e == 0.0 and law.k == 3.0
    assert (law.c0, law.c1, law.a) == pytest.approx((0.004, 7e-5, 9e-11), rel=1e-6)
    # the stored series has no per-call constant (its share of every time was below 1e-6)
    # and the saddle no per-call precision term, with k at its bound 3
    fits = stored()["fits"]
    assert fits["series"]["c0"] == 0.0
    assert fits["saddle"]["e"] == 0.0 and fits["saddle"]["k"] == 3.0
    assert all(v > 0 for v in fits["a_n"].values())  # every a_n term is determined


def test_the_per_call_terms_are_present():
    # a_n at n = 1 and small lam sums no product factor and at most one modular term:
    # its time is the per-call cost (c0, plus e a dps^k: the exp and log at working
    # precision, at two precisions); it must be positive and grow with the digits
    law = load_laws().terms["a_n"]
    assert law.c0 > 0 and law.e > 0
    assert law(0, 1010) > law(0, 25) > law.c0
    assert load_laws().sims["cascade"].c0 > 0  # a simulation's fixed cost per run


def test_stored_cascade_measurements_fit_within_a_factor_of_two():
    # the law against its own measurements (bench cost checks fresh timings)
    model = load_laws()
    for lines, v_min, seconds in stored()["sim"]["cascade"]["rows"]:
        ratio = model.sims["cascade"](lines * math.log(1 / v_min)) / seconds
        assert 0.5 < ratio < 2.0, (lines, v_min, ratio)


@pytest.mark.parametrize("kind", ["sigma", "enclosure"])
def test_sigma_laws_are_monotone_in_digits(kind):
    times = [predict_seconds(kind, digits=d, factor=1.0) for d in (1, 15, 50, 200, 1000, 4000)]
    assert all(a < b for a, b in itertools.pairwise(times[1:]))
    assert times[0] <= times[1]  # flat below the first calibrated point


@given(st.integers(1, 4000), st.integers(0, 4000))
@example(1, 1)
@example(4000, 0)  # the per-call terms alone still grow with the precision
def test_term_laws_are_monotone_in_precision_and_terms(dps, terms):
    for law in load_laws().terms.values():
        assert isinstance(law, TermLaw)
        assert law(terms, dps + 1) >= law(terms, dps)
        assert law(terms + 1, dps) > law(terms, dps)


@pytest.mark.parametrize("n", [1, 100])
def test_a_n_prediction_grows_with_digits(n):
    times = [predict_seconds("a_n", n=n, lam="0.01", digits=d, factor=1.0) for d in (15, 200, 1000)]
    assert times == sorted(times) and times[0] < times[-1]


def test_the_cascade_is_predicted_by_its_measured_law():
    quick = load_scene("cascade-3d-hard-spheres-quick")
    law = load_laws().sims["cascade"]
    work = quick.lines * math.log(1 / quick.v_min)  # 20000 lines, v_min = 1e-6
    assert cascade_work(quick) == pytest.approx(work)
    assert predict_seconds("simulate", scene=quick, factor=1.0) == pytest.approx(law(work))
    assert predict_seconds("simulate", scene=quick, factor=2.0) == pytest.approx(2 * law(work))
    # 4x the lines: less than 4x the time (the fixed cost), more than 3x if c0 is small
    bigger = dataclasses.replace(quick, lines=4 * quick.lines)
    ratio = predict_seconds("simulate", scene=bigger, factor=1.0) / law(work)
    assert 1 < ratio < 4
    # deeper: ln(1e8) = 18.4 against ln(1e6) = 13.8 collisions' worth per line
    deeper = dataclasses.replace(quick, v_min=1e-8)
    assert predict_seconds("simulate", scene=deeper, factor=1.0) > law(work)


def test_a_cascade_with_effects_keeps_its_scene_file_time():
    # a switch-off and snapshots cost more per line: the law is not applied
    scene = load_scene("cooling-cascade-3d-hard-spheres")
    assert cascade_work(scene) is None
    assert predict_seconds("simulate", scene=scene, factor=1.0) == pytest.approx(
        scene.typical_seconds
    )


def test_the_digits_ceiling_refusal_gives_the_predicted_time():
    law = load_laws().laws["sigma"]
    with pytest.raises(ParameterError) as info:
        check_digits_ceiling(MAX_DIGITS + 1)
    text = str(info.value)
    assert text.startswith(f"digits = {MAX_DIGITS + 1} is out of range: allowed an integer")
    assert f"from 1 to {MAX_DIGITS}" in text and "predicted to take" in text
    assert f"digits^{law.k:.1f}" in text
    assert check_digits_ceiling(MAX_DIGITS) == MAX_DIGITS
    for bad in (0, -3, 2.5, True, "30"):  # the plain refusal of params.check_digits
        with pytest.raises(ParameterError, match="digits"):
            check_digits_ceiling(bad)


def test_the_ceiling_text_scales_with_the_model_and_survives_huge_digits():
    # 10x the ceiling at k ~ 2.1 is ~ 125x the time: hours become days or weeks
    text = digits_ceiling_text(10 * MAX_DIGITS, factor=1.0)
    assert "at 1000000 digits" in text and "at 100000 (" in text
    huge = digits_ceiling_text(10**400, factor=1.0)  # no OverflowError
    assert "years" in huge and "~10^400 digits" in huge
