"""The command line's cost controls: --max-seconds refuses before any work, --method chooses.

Each refusal must come back with exit 2, one line on stderr and nothing on stdout, before
the work would have started: the refused runs below are predicted to take minutes to
hours, and the test allows 30 s for a refusal, most of which is interpreter start-up.
"""

import json
from pathlib import Path

import mpmath
import pytest

ROOT = Path(__file__).resolve().parents[2]


def assert_refused(out, *needles):
    assert out.returncode == 2, out.stderr
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    assert "predicted to take" in lines[0] and "--max-seconds" in lines[0]
    for needle in needles:
        assert needle in lines[0], lines[0]
    assert out.seconds < 30


def test_phi_exact_at_tiny_x_is_refused_with_the_asymptotic_alternative(cli):
    # exact 1 - phi(2^-1000) needs ~153,000 working digits: hours (the cost model)
    out = cli.run("phi", "--x", "2^-1000", "--lam", "1", "--digits", "10", "--method", "exact",
        "--max-seconds", "10",
    )  # fmt: skip
    assert_refused(out, "phi at 10 digits", "--method asymptotic")


def test_sigma_at_huge_digits_is_refused_with_fewer_digits(cli):
    out = cli.run(
        "sigma", "--d", "3", "--lam", "1", "--r", "0", "--digits", "100000", "--max-seconds", "60"
    )
    assert_refused(out, "--digits ")


def test_table_refusal_writes_nothing(cli, tmp_path):
    target = tmp_path / "new" / "t.csv"
    out = cli.run(
        "table", "--d", "2:5:1", "--lam", "0,0.5,1", "--r", "0:0.9:0.3", "--digits", "3000",
        "--format", "csv", "--out", str(target), "--max-seconds", "0.5",
    )  # fmt: skip
    assert_refused(out, "48 points")
    assert not (tmp_path / "new").exists()


def test_simulate_and_validate_refusals_write_nothing(cli, tmp_path):
    out = cli.run("simulate", "driven-2d-maxwell", "--out", str(tmp_path / "sim"),
                       "--max-seconds", "1")  # fmt: skip
    assert_refused(out, "driven-2d-maxwell-quick")
    out = cli.run("validate", "--out", str(tmp_path / "val"), "--max-seconds", "1")
    assert_refused(out, "validation")
    assert list(tmp_path.iterdir()) == []


def test_an_refusal_names_the_asymptotic_method(cli):
    out = cli.run("an", "--n", "200000", "--lam", "1", "--digits", "30", "--method", "exact",
        "--max-seconds", "1",
    )  # fmt: skip
    assert_refused(out, "--method asymptotic")


@pytest.mark.parametrize("value", ["0", "-3", "soon", "inf"])
def test_bad_max_seconds_is_refused(cli, value):
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "0", "--max-seconds", value)
    assert out.returncode == 2 and f"max-seconds = {value}" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_bad_method_is_refused(cli):
    out = cli.run("phi", "--x", "1", "--lam", "1", "--method", "fast")
    assert out.returncode == 2 and "method = fast" in out.stderr
    out = cli.run("phi", "--x", "1", "--lam", "1", "--d", "2", "--method", "asymptotic")
    assert out.returncode == 2 and "method = asymptotic" in out.stderr


def test_acceptance_phi_at_two_to_minus_1000_answers_with_method_and_bound(cli):
    # issue 16 acceptance: under a minute, naming its method and error bound
    out = cli.run("phi", "--x", "2^-1000", "--lam", "1", "--digits", "10")
    assert out.returncode == 0, out.stderr
    assert out.seconds < 60
    assert "method: asymptotic" in out.stdout and "error bound:" in out.stdout
    assert "phi(x=2^-1000, lam=1) = 1.000000000" in out.stdout
    # 1 - phi ~ exp(-C (1000 ln 2)^2 + ...), C = 1/(2 ln 2): exponent -152947 (saddle form)
    assert "e-152947" in out.stdout


def test_asymptotic_json_agrees_with_exact_within_its_bound(cli):
    out = cli.run("phi", "--x", "2^-50", "--lam", "1", "--digits", "12", "--method",
                 "asymptotic", "--json")  # fmt: skip
    asym = json.loads(out.stdout)
    out = cli.run("phi", "--x", "2^-50", "--lam", "1", "--digits", "16", "--method", "exact",
                 "--json")  # fmt: skip
    exact = json.loads(out.stdout)
    assert asym["method"] == "asymptotic" and exact["method"] == "exact"
    for data in (asym, exact):
        assert data["predicted_seconds"] > 0 and data["seconds"] > 0
    with mpmath.workdps(30):
        gap = abs(mpmath.mpf(asym["one_minus_phi"]) - mpmath.mpf(exact["one_minus_phi"]))
        # the printed bound covers the printed digits (rounding included, rounded up)
        assert gap <= mpmath.mpf(asym["error_bound"]["one_minus_phi"])
        gap = abs(mpmath.mpf(asym["phi"]) - mpmath.mpf(exact["phi"]))
        assert gap <= mpmath.mpf(asym["error_bound"]["phi"]) + mpmath.mpf(10) ** -16


def test_an_methods_agree_within_the_bound(cli):
    out = cli.run("an", "--n", "60", "--lam", "1", "--digits", "25", "--method", "asymptotic",
                 "--json")  # fmt: skip
    asym = json.loads(out.stdout)
    out = cli.run("an", "--n", "60", "--lam", "1", "--digits", "25", "--json")
    exact = json.loads(out.stdout)
    assert asym["method"] == "asymptotic" and exact["method"] == "exact"  # auto: exact is cheap
    with mpmath.workdps(40):
        gap = abs(mpmath.mpf(asym["a_n"]) - mpmath.mpf(exact["a_n"]))
        assert gap <= mpmath.mpf(asym["error_bound"])
        # q^60/(1 - q) = 2^-59 relative to |a_60| before rounding; the printed 17 digits add
        # at most half a unit in their last place (5e-17 relative)
        rel = asym["relative_error_bound"]
        assert 2.0**-59 <= rel < 2.0**-59 + 1e-16
        assert gap <= rel * abs(mpmath.mpf(asym["a_n"]))


def test_auto_picks_asymptotic_when_exact_exceeds_the_budget(cli):
    # exact a_3000 at 1000 digits is predicted 1.7-2.9 s here (and takes 2.2-3.2 s): a 2 s
    # budget straddled it and made the test depend on the machine's speed; 0.5 s does not
    out = cli.run("an", "--n", "3000", "--lam", "1", "--digits", "1000", "--max-seconds", "0.5",
                 "--json")  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["method"] == "asymptotic"
