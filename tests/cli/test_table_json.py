"""``cascade-theory table --json``: strict JSON rows, the cost keys, refusals before any work.

The CLI runs in a subprocess; the values are checked against :func:`sigma` called here,
independently of the sweep that computed the table, and against the paper's values.
"""

import json
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import mpmath
import pytest

from cascade_theory.core.params import Params
from cascade_theory.driven.exponent import sigma

ROOT = Path(__file__).resolve().parents[2]


def strict(text: str) -> dict:
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def assert_one_line_error(out, *needles):
    assert out.returncode == 2, out.stderr
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]


def test_rows_carry_exact_parameters_and_sigma_at_the_requested_digits(cli):
    out = cli.run("table", "--d", "2,3", "--lam", "0,1", "--r", "0,0.3", "--digits", "20", "--json",
                 "--workers", "1")  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = strict(out.stdout)
    assert set(data) >= {"table", "method", "certified", "digits", "rows"}
    assert data["digits"] == 20 and data["certified"] is False
    rows = data["rows"]
    assert [(r["d"], r["lam"], r["r"]) for r in rows] == [
        (d, lam, r) for d in ("2", "3") for lam in ("0", "1") for r in ("0", "0.3")
    ]  # exact decimals as strings: 0.3 is 3/10, not the double 0.299999...
    for row in rows:
        assert set(row) == {"d", "lam", "r", "sigma"}
        P = Params(Fraction(row["d"]), Fraction(row["lam"]), Fraction(row["r"]))
        expected = mpmath.nstr(sigma(P, None, None, digits=20), 20, strip_zeros=False)
        assert row["sigma"] == expected
        assert len(row["sigma"].replace(".", "").lstrip("0")) == 20  # the requested digits
    # the paper's model: sigma(2, 1, 0) = 4.1492191666194 (angular quadrature of Eq. (root)),
    # sigma(3, 1, 0) = 5.2336526144 (same quadrature; Sec. IV's value 5.23)
    by = {(r["d"], r["lam"], r["r"]): r["sigma"] for r in rows}
    assert by["2", "1", "0"].startswith("4.1492191666194")
    assert by["3", "1", "0"].startswith("5.2336526144")


def test_cost_keys_are_the_prediction_and_the_measured_time(cli):
    out = cli.run("table", "--d", "3", "--lam", "1", "--r", "0", "--digits", "30", "--json",
                    "--workers", "1")  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = strict(out.stdout)
    assert isinstance(data["predicted_seconds"], float) and data["predicted_seconds"] > 0
    assert isinstance(data["seconds"], float) and 0 < data["seconds"] < out.seconds


def test_certified_rows_carry_the_enclosure(cli):
    out = cli.run("table", "--d", "2,3", "--lam", "1", "--r", "0", "--digits", "15", "--certified",
                 "--json", "--workers", "1")  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = strict(out.stdout)
    assert data["certified"] is True
    for row in data["rows"]:
        assert set(row) == {"d", "lam", "r", "sigma", "lower", "upper"}
        lower, upper = Decimal(row["lower"]), Decimal(row["upper"])
        P = Params(Fraction(row["d"]), Fraction(row["lam"]), Fraction(row["r"]))
        with mpmath.workdps(40):  # sigma to 30 digits, independently, lies inside
            value = Decimal(mpmath.nstr(sigma(P, None, None, digits=30), 30))
        assert lower <= value <= upper
        assert (upper - lower) / value < Decimal("1e-15")
        # the enclosure proves all 15 digits: the printed value is sigma rounded to them
        assert row["sigma"] == mpmath.nstr(sigma(P, None, None, digits=15), 15, strip_zeros=False)


def test_out_writes_the_json_file(cli, tmp_path):
    target = tmp_path / "new" / "t.json"
    out = cli.run("table", "--d", "2", "--lam", "1", "--r", "0", "--digits", "12", "--json",
                 "--out", str(target), "--workers", "1")  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout == ""
    data = strict(target.read_text())
    assert data["rows"] == [{"d": "2", "lam": "1", "r": "0", "sigma": "4.14921916662"}]


@pytest.mark.parametrize(
    "args, needle",
    [
        (("--d", "0", "--lam", "1", "--r", "0"), "allowed real d >= 1"),
        (("--d", "3", "--lam", "1", "--r", "1"), "allowed 0 <= r < 1"),
        (("--d", "3", "--lam", "1", "--r", "0", "--digits", "0"), "digits = 0"),
        # past MAX_DIGITS the refusal carries the cost model's prediction (docs/cost.md)
        (("--d", "3", "--lam", "1", "--r", "0", "--digits", "200000"),
         "one sigma is predicted to take"),
        (("--binary-mixtures",), "--json is not available with --binary-mixtures"),
        (("--d", "3", "--lam", "1", "--r", "0", "--masses", "1,2"),
         "--masses needs --fractions"),  # --json of a model table works since issue 25
    ],
)  # fmt: skip
def test_bad_input_exits_2_with_one_line(cli, args, needle):
    out = cli.run("table", *args, "--json")
    assert_one_line_error(out, needle)


def test_max_seconds_refusal_comes_before_any_work(cli, tmp_path):
    target = tmp_path / "new" / "t.json"
    out = cli.run(
        "table", "--d", "2:5:1", "--lam", "0,0.5,1", "--r", "0:0.9:0.3", "--digits", "3000",
        "--json", "--out", str(target), "--max-seconds", "0.5",
    )  # fmt: skip
    assert_one_line_error(out, "predicted to take", "--max-seconds", "48 points")
    assert not (tmp_path / "new").exists()
    assert out.seconds < 30  # predicted minutes of work; interpreter start-up is most of this
