"""Results as objects: one Python call gives the record that ``sigma``, ``phi`` and ``table`` print.

Each test runs the command line in a subprocess and compares its ``--json`` line with
``as_record()`` of the Python call, key for key, ignoring only the timing fields (the
prediction uses a machine factor measured in each process; the seconds are measured).
The numbers are also checked against references computed another way.
"""

import json
from pathlib import Path

import mpmath
import pytest

import cascade_theory as ct
from cascade_theory.outputs.tables import render
from cascade_theory.sim.run import PARTIAL_REASON, Result, result_record

ROOT = Path(__file__).resolve().parents[2]
TIMES = {"predicted_seconds", "seconds"}  # issue 16: cost predicted, then measured

# sigma(2, 1, 0) by the angular quadrature of Eq. (root) (mu = sin^2 theta, mpmath.quad and
# findroot at 75 digits), independent of the 2F1 form: README ref. (a); Sec. VI prints 4.15
SIGMA_2_1_0 = "4.1492191666194199703118714845662268707949353027954"
# sigma(2, 1, 1/2) = 4.3112133883239519489: tests/cli/test_models.py, where it agrees with
# root_by_quadrature(2, 1, [(0.5, 1)]) (the angular quadrature of the law's average)
SIGMA_2_1_HALF = "4.3112133883239519489"
# 1 - phi(2^-200) at lam = 1 by the exact series (cutoff.one_minus_phi, 6,300 working digits):
# tests/cooling/test_method_choice.py, EXACT
ONE_MINUS_PHI_2_200 = "7.003380871384889e-6375"


def cli_json(cli, *args: str) -> list[dict]:
    out = cli.run(*args)
    assert out.returncode == 0, out.stderr
    return [json.loads(line) for line in out.stdout.splitlines() if line.strip()]


def untimed(record: dict) -> dict:
    assert set(record) >= TIMES
    assert record["seconds"] > 0
    assert record["predicted_seconds"] is None or record["predicted_seconds"] > 0
    return {k: v for k, v in record.items() if k not in TIMES}


def same_record(python: dict, cli: dict) -> None:
    assert list(python) == list(cli)  # the same keys in the same order
    assert untimed(python) == untimed(cli)
    assert json.loads(json.dumps(python)) == python  # JSON data, nothing else


# ------------------------------------------------------------------- sigma ----
def test_sigma_result_is_the_sigma_json_line(cli):
    res = ct.sigma_result(2, 1, 0, digits=20, certified=True)
    (line,) = cli_json(cli, "sigma", "--d", "2", "--lam", "1", "--r", "0", "--digits", "20",
                       "--certified", "--json")  # fmt: skip
    same_record(res.as_record(), line)
    with mpmath.workdps(40):
        ref = mpmath.mpf(SIGMA_2_1_0)
        assert mpmath.mpf(res.lower) <= ref <= mpmath.mpf(res.upper)
        assert abs(mpmath.mpf(res.sigma) - ref) <= ref * mpmath.mpf(10) ** -19
    assert res.sigma == mpmath.nstr(ct.sigma(2, 1, 0, digits=20), 20, strip_zeros=False)
    assert res.certified and "Arb" in res.method and res.bounds == (4, 5)


def test_sigma_result_of_a_collision_model_carries_the_model(cli):
    # a point law of r is the paper's model at that r
    res = ct.sigma_result(2, 1, "uniform:1/2:1/2", digits=15)
    (line,) = cli_json(cli, "sigma", "--d", "2", "--lam", "1", "--r", "uniform:1/2:1/2",
                       "--digits", "15", "--json")  # fmt: skip
    same_record(res.as_record(), line)
    assert res.as_record()["model"] == res.model.as_dict()
    assert mpmath.almosteq(mpmath.mpf(res.sigma), mpmath.mpf(SIGMA_2_1_HALF), rel_eps=1e-14)
    assert not res.certified and "lower" not in res.as_record()


def test_sigma_result_text_is_the_sigma_output(cli):
    res = ct.sigma_result(2, 1, 0, digits=12)
    out = cli.run("sigma", "--d", "2", "--lam", "1", "--r", "0", "--digits", "12")
    assert out.stdout.splitlines() == res.lines()
    assert res.lines()[0] == "sigma(d=2, lam=1, r=0) = 4.14921916662"


# --------------------------------------------------------------------- phi ----
def test_phi_result_auto_exact_is_the_phi_json_line(cli):
    res = ct.phi_result("300", 1, digits=20, method="auto")
    (line,) = cli_json(cli, "phi", "--x", "300", "--lam", "1", "--digits", "20", "--json")
    same_record(res.as_record(), line)
    assert res.method == "exact" and res.as_record()["method"] == "exact"
    # Sec. VII: phi = sum_n a_n e^(-2^n x) at lam = 1, so phi(300) = a_1 e^(-600) (1 + O(e^-600)),
    # a_1 = 1/(1/2; 1/2)_oo by mpmath.qp: independent of the series of Eq. (phix-g)
    with mpmath.workdps(40):
        ref = mpmath.exp(-600) / mpmath.qp(mpmath.mpf(1) / 2)
        assert mpmath.almosteq(mpmath.mpf(res.phi), ref, rel_eps=mpmath.mpf(10) ** -19)
    assert res.phi == mpmath.nstr(ct.phi("300", 1, digits=20), 20, strip_zeros=False)


def test_phi_result_auto_small_x_picks_the_asymptotic_method(cli):
    # auto: the exact series at 2^-1000 needs 153,000 working digits, predicted far over 60 s
    res = ct.phi_result("2^-1000", 1, digits=10)
    (line,) = cli_json(cli, "phi", "--x", "2^-1000", "--lam", "1", "--digits", "10", "--json")
    same_record(res.as_record(), line)
    assert res.method == "asymptotic" and res.error_bound is not None
    # leading order exp(-C (ln 1/x)^2), C = 1/(2 ln 2), within the 1.6% of the next term
    with mpmath.workdps(20):
        leading = -((1000 * mpmath.ln2) ** 2) / (2 * mpmath.ln2) / mpmath.ln(10)
        assert abs(mpmath.log10(mpmath.mpf(res.one_minus_phi)) - leading) < 0.03 * abs(leading)


def test_phi_result_asymptotic_is_within_its_bound_of_the_exact_series(cli):
    # a budget of 2 s: auto leaves the exact series (about 50 s here) for the saddle point
    res = ct.phi_result("2^-200", 1, digits=12, max_seconds=2)
    (line,) = cli_json(cli, "phi", "--x", "2^-200", "--lam", "1", "--digits", "12",
                       "--max-seconds", "2", "--json")  # fmt: skip
    same_record(res.as_record(), line)
    assert res.method == "asymptotic"
    with mpmath.workdps(30):
        error = abs(mpmath.mpf(res.one_minus_phi) - mpmath.mpf(ONE_MINUS_PHI_2_200))
        bound = mpmath.mpf(res.error_bound[1])
        assert error <= bound + mpmath.mpf(ONE_MINUS_PHI_2_200) * 1e-15  # the reference's digits
        # the saddle point's bound here is 5e-9 relative (second order at ln(1/x) = 139)
        assert bound < mpmath.mpf(ONE_MINUS_PHI_2_200) * 1e-7


def test_phi_result_refuses_like_the_cli():
    with pytest.raises(ct.ParameterError, match="method"):
        ct.phi_result("0.5", 1, method="asymptotic")  # outside the saddle point's regime
    with pytest.raises(ct.ParameterError, match="method"):
        ct.phi_result("0.5", 1, method="fast")


# ------------------------------------------------------------------- table ----
@pytest.mark.parametrize("certified", [False, True])
def test_table_result_is_the_table_json(cli, certified):
    res = ct.table_result("2", "1", "0,0.5", digits=10, certified=certified, workers=1)
    flags = ["--certified"] if certified else []
    (line,) = cli_json(cli, "table", "--d", "2", "--lam", "1", "--r", "0,0.5", "--digits", "10",
                       "--workers", "1", "--json", *flags)  # fmt: skip
    same_record(res.as_record(), line)
    rows = res.as_record()["rows"]
    assert [row["r"] for row in rows] == ["0", "0.5"]
    for row, ref in zip(rows, (SIGMA_2_1_0, SIGMA_2_1_HALF), strict=True):
        assert mpmath.almosteq(mpmath.mpf(row["sigma"]), mpmath.mpf(ref), rel_eps=1e-9)
        if certified:
            assert mpmath.mpf(row["lower"]) <= mpmath.mpf(ref) <= mpmath.mpf(row["upper"])


def test_table_result_of_models_and_its_formats(cli):
    res = ct.table_result(models=["d=2 lam=1 r=uniform:1/2:1/2"], digits=8, workers=1)
    (line,) = cli_json(cli, "table", "--d", "2", "--lam", "1", "--r", "uniform:1/2:1/2",
                       "--digits", "8", "--workers", "1", "--json")  # fmt: skip
    assert untimed(res.as_record()) == untimed(line)  # the CLI predicts only for a budget
    assert res.as_record()["rows"][0]["sigma"] == "4.3112134"  # SIGMA_2_1_HALF
    table = ct.sigma_table(["2"], ["1"], ["0"], digits=8, workers=1)  # still a plain Table
    assert ct.table_result("2", "1", "0", digits=8, workers=1).text("csv") == render(table, "csv")
    with pytest.raises(ct.ParameterError, match="models"):
        ct.table_result("2", "1", "0", models=["d=2 lam=1 r=0"])


# ------------------------------------------------------------------ shared ----
def test_results_show_themselves_in_a_notebook():
    sigma = ct.sigma_result(2, 1, 0, digits=12)
    phi = ct.phi_result("300", 1, digits=12)
    table = ct.table_result("2", "1", "0", digits=6, workers=1)
    assert "4.14921916662" in sigma._repr_html_()
    assert "9.17765170413e-261" in phi._repr_html_() and "exact" in phi._repr_html_()
    assert "4.14922" in table._repr_html_()


def test_every_public_call_has_a_doctest_of_its_record():
    for fn in (ct.sigma_result, ct.phi_result, ct.table_result):
        assert ">>> " in fn.__doc__ and "as_record()" in fn.__doc__, fn.__name__


def test_the_old_calls_return_what_they_did():
    assert isinstance(ct.sigma(2, 1, 0, digits=12), mpmath.mpf)
    assert isinstance(ct.phi("300", 1, digits=12), mpmath.mpf)
    assert type(ct.sigma_table(["2"], ["1"], ["0"], digits=6, workers=1)).__name__ == "Table"


def test_simulation_result_record_and_attributes():
    res = Result({"engine": "cascade", "sigma_estimate": 5.2, "sigma_ci": [5.1, 5.3],
                  "wall_seconds": 1.5, "partial": True})  # fmt: skip
    assert res.value == 5.2 and res.bounds == (5.1, 5.3) and res.method == "cascade"
    assert res.seconds == 1.5 and res.predicted_seconds is None
    assert res.as_record()["partial_reason"] == PARTIAL_REASON  # what simulate --json prints
    assert result_record({"partial": True, "partial_reason": "the engine's"}) == {
        "partial": True,
        "partial_reason": "the engine's",
    }
    assert "partial_reason" not in result_record({"model": "gas"})


def test_ensemble_record_is_the_combination():
    from cascade_theory.sim.run import Ensemble

    combined = {"scene": {"scene": {"name": "s"}}, "engine": "cascade", "replicas": 2,
                "sigma_estimate": 5.2, "sigma_ci": [5.1, 5.3], "sigma_theory": 5.23}  # fmt: skip
    ens = Ensemble((1, 2), ({}, {}), combined)
    assert ens.as_record() is combined  # what simulate --replicas 2 --json prints
    assert "theory inside the interval: yes" in ens._repr_html_()
