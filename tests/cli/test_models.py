"""The collision models of issue 14 on the command line: ``sigma`` and ``table``.

Reference values come from an independent mpmath quadrature of Eq. (root) over
the angular measure of Eq. (g) (written out here, not the package's solver), or
from the paper's own numbers (Sec. V: 3.19520 and 4.28807 for d = 2).
"""

import json

import mpmath
import pytest

from tests.collision.quadrature import gauss_legendre_nodes, root_by_quadrature


def json_sigma(cli, *args):
    out = cli.run("sigma", *args, "--json")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


# -- the paper's case prints exactly what it printed before issue 14 -------------------------
def test_paper_case_output_unchanged(cli):
    out = cli.run("sigma", "--d", "2", "--lam", "1", "--r", "0.5", "--digits", "20")
    assert out.returncode == 0, out.stderr
    # the output of this command before the models were wired (saved and compared by hand);
    # 4.31121338832395... agrees with root_by_quadrature(2, 1, [(0.5, 1)]) below
    assert out.stdout == (
        "sigma(d=2, lam=1, r=0.5) = 4.3112133883239519489\nbounds: 4 <= sigma <= 5\n"
    )
    data = json_sigma(cli, "--d", "2", "--lam", "1", "--r", "0.5", "--digits", "20")
    assert set(data) == {"d", "lam", "r", "digits", "sigma", "predicted_seconds", "seconds"}
    assert data["predicted_seconds"] > 0 and data["seconds"] > 0  # no "model" key added


def test_paper_value_matches_independent_quadrature(cli):
    data = json_sigma(cli, "--d", "2", "--lam", "1", "--r", "0.5", "--digits", "15")
    ref = root_by_quadrature(2, 1, [("0.5", 1)], guess="4.3")
    assert abs(mpmath.mpf(data["sigma"]) - ref) < mpmath.mpf("1e-13")


# -- random restitution ---------------------------------------------------------------------
@pytest.mark.slow
def test_uniform_restitution_matches_quadrature_over_r(cli):
    data = json_sigma(cli, "--d", "3", "--lam", "1", "--r", "uniform:0:0.5", "--digits", "15")
    assert data["model"] == {
        "model": "random-restitution",
        "d": "3",
        "lam": "1",
        "r": {"law": "uniform", "lo": "0", "hi": "1/2"},
    }
    assert data["predicted_seconds"] > 0 and data["seconds"] > 0  # issue 16: every sigma's JSON
    # Eq. (root) averaged over r uniform on [0, 1/2] (Gauss-Legendre in r, exact for the
    # smooth r-dependence to far below 1e-10), an independent double quadrature
    ref = root_by_quadrature(3, 1, gauss_legendre_nodes(0, "0.5"), guess="5.3", dps=20)
    assert abs(mpmath.mpf(data["sigma"]) - ref) < mpmath.mpf("1e-10")
    # and not the paper's value at the mean r = 1/4 (a law, not a number)
    mean = root_by_quadrature(3, 1, [("0.25", 1)], guess="5.3", dps=20)
    assert abs(mpmath.mpf(data["sigma"]) - mean) > mpmath.mpf("1e-4")


def test_uniform_law_of_zero_width_is_the_paper(cli):
    point = json_sigma(cli, "--d", "2", "--lam", "0", "--r", "0", "--digits", "20")
    law = json_sigma(cli, "--d", "2", "--lam", "0", "--r", "uniform:0:0", "--digits", "20")
    assert law["sigma"] == point["sigma"]  # lo = hi: Eq. (main) to every digit
    assert point["sigma"].startswith("3.19520")  # Sec. V: sigma = 3.19520 (d = 2, Maxwell)


@pytest.mark.slow
def test_certified_uniform_law_and_refused_viscoelastic_law(cli):
    data = json_sigma(
        cli, "--d", "3", "--lam", "1", "--r", "uniform:0:0.5", "--digits", "15", "--certified"
    )
    with mpmath.workdps(30):
        assert mpmath.mpf(data["lower"]) <= mpmath.mpf(data["sigma"]) + mpmath.mpf("1e-14")
        assert mpmath.mpf(data["sigma"]) - mpmath.mpf("1e-14") <= mpmath.mpf(data["upper"])
    # beta:2:3 is certified since issue 14 (tests/collision/test_certified_laws.py)
    out = cli.run("sigma", "--d", "2", "--lam", "1", "--r", "viscoelastic:0.9:0", "--certified")
    assert out.returncode == 2 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1
    assert "certified models:" in out.stderr and "Traceback" not in out.stderr


@pytest.mark.slow
def test_beta_law_uncertified_value(cli):
    data = json_sigma(cli, "--d", "3", "--lam", "1", "--r", "beta:1:1", "--digits", "15")
    # Beta(1, 1) is the uniform law on [0, 1): the quadrature over r with Gauss-Legendre on
    # [0, 1] (the integrand is smooth in r at r -> 1 for s > 0)
    ref = root_by_quadrature(3, 1, gauss_legendre_nodes(0, 1), guess="5.3", dps=20)
    assert abs(mpmath.mpf(data["sigma"]) - ref) < mpmath.mpf("1e-9")


# -- angle laws and soft potentials ---------------------------------------------------------
def test_power_angle_law_matches_quadrature(cli):
    data = json_sigma(
        cli, "--d", "3", "--lam", "1", "--r", "0.5", "--angle", "power:2", "--digits", "15"
    )
    assert data["model"]["angle_law"] == {"law": "power", "k": "2"}
    ref = root_by_quadrature(3, 1, [("0.5", 1)], k=2, guess="5.3")
    assert abs(mpmath.mpf(data["sigma"]) - ref) < mpmath.mpf("1e-13")
    paper = root_by_quadrature(3, 1, [("0.5", 1)], guess="5.4")
    assert abs(ref - paper) > mpmath.mpf("1e-3")  # the weight matters


def test_soft_potential_negative_lam_matches_quadrature(cli):
    data = json_sigma(cli, "--d", "3", "--lam=-0.5", "--r", "0.5", "--digits", "15", "--certified")
    assert data["model"]["model"] == "soft" and data["model"]["lam"] == "-1/2"
    ref = root_by_quadrature(3, "-0.5", [("0.5", 1)], guess="4.0")
    assert abs(mpmath.mpf(data["sigma"]) - ref) < mpmath.mpf("1e-13")


# -- species mixtures -----------------------------------------------------------------------
@pytest.mark.slow
def test_equal_masses_give_eq_main_to_every_digit(cli):
    paper = json_sigma(cli, "--d", "2", "--lam", "1", "--r", "0", "--digits", "20")
    mix = json_sigma(
        cli,
        "--d", "2", "--lam", "1", "--r", "0", "--digits", "20",
        "--masses", "3,3", "--fractions", "0.3,0.7",
    )  # fmt: skip
    assert mix["sigma"] == paper["sigma"]
    ref = root_by_quadrature(2, 1, [("0", 1)], guess="4.1")  # Eq. (root) by quadrature
    with mpmath.workdps(25):
        assert abs(mpmath.mpf(mix["sigma"]) - ref) < mpmath.mpf("1e-18")
    assert mix["model"]["fractions"] == ["3/10", "7/10"]


def test_mixture_permutation_and_mass_ratio(cli):
    a = json_sigma(
        cli, "--d", "3", "--lam", "1", "--r", "0.5", "--masses", "1,10", "--fractions", "0.3,0.7"
    )
    b = json_sigma(
        cli, "--d", "3", "--lam", "1", "--r", "0.5", "--masses", "10,1", "--fractions", "0.7,0.3"
    )
    assert a["sigma"] == b["sigma"]  # relabelling the species changes nothing
    paper = json_sigma(cli, "--d", "3", "--lam", "1", "--r", "0.5")
    assert a["sigma"] != paper["sigma"]  # unequal masses: not Eq. (main)
    # the proved bounds d + 1 + lam <= sigma <= d + 2 + lam (docs/models.md)
    assert 5 <= float(a["sigma"]) <= 6


def test_mixture_certified_human_output(cli):
    out = cli.run(
        "sigma", "--d", "2", "--lam", "1", "--r", "0.5", "--digits", "20",
        "--masses", "1,10", "--fractions", "0.5,0.5", "--radii", "1,2", "--certified",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith("sigma(species-mixture: d=2, lam=1, r=0.5) = ")
    assert '"radii": ["1", "2"]' in lines[1]
    assert lines[2].startswith("certified: ")


# -- bad input: exit 2, one line, nothing written -------------------------------------------
BASE = ["--d", "2", "--lam", "1"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        ([*BASE, "--r", "0.5", "--masses", "1,10", "--fractions", "0.5,0.6"], "fractions"),
        ([*BASE, "--r", "0.5", "--masses", "1,10", "--fractions", "0.33,0.66"], "fractions"),
        ([*BASE, "--r", "0.5", "--masses", "0,10", "--fractions", "0.5,0.5"], "masses"),
        ([*BASE, "--r", "0.5", "--masses", "-1,10", "--fractions", "0.5,0.5"], "masses"),
        ([*BASE, "--r", "uniform:0.6:0.2"], "lo = 0.6"),
        ([*BASE, "--r", "uniform:0:1.2"], "hi = 1.2"),
        ([*BASE, "--r", "beta:0:1"], "a = 0"),
        (["--d", "2", "--lam=-1", "--r", "0.5"], "lam = -1"),
        (["--d", "2", "--lam=-1.5", "--r", "uniform:0:0.5"], "lam = -1.5"),
        ([*BASE, "--r", "gauss:0:1"], "unknown restitution law"),
        ([*BASE, "--r", "0.5", "--angle", "cos:2"], "unknown angle law"),
        ([*BASE, "--r", "0.5", "--angle", "power:-1.5"], "k"),
        ([*BASE, "--r", "0.5", "--fractions", "0.5,0.5"], "--masses"),
        ([*BASE, "--r", "uniform:0:0.5", "--masses", "1,2", "--fractions", "0.5,0.5"], "one model"),
    ],
)
def test_bad_model_input_exits_2_one_line(cli, args, needle, tmp_path):
    out = cli.run("sigma", *args)
    assert out.returncode == 2, out.stdout
    assert out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1 and needle in out.stderr
    assert "Traceback" not in out.stderr
    target = tmp_path / "t.csv"
    out = cli.run("table", *args, "--format", "csv", "--out", str(target))
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
    assert not target.exists()  # nothing written


# -- table ----------------------------------------------------------------------------------
def test_table_with_model_options(cli, tmp_path):
    target = tmp_path / "mix.csv"
    out = cli.run(
        "table", "--d", "2", "--lam", "0", "--r", "0.5", "--masses", "1,1",
        "--fractions", "0.5,0.5", "--format", "csv", "--certified", "--digits", "12",
        "--out", str(target),
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    lines = target.read_text().splitlines()
    assert lines[0].startswith("# ") and "species-mixture" in lines[0]
    # masses, fractions and radii are columns since issue 25 (they were a % comment)
    assert lines[1] == "d,lam,r,m_1,m_2,x_1,x_2,R_1,R_2,sigma,lower,upper"
    cells = lines[2].split(",")
    assert cells[:9] == ["2", "0", "0.5", "1", "1", "0.5", "0.5", "1", "1"]
    cells = cells[6:]
    # equal masses: the paper's 2D Maxwell value at r = 0.5 by the quadrature of Eq. (root)
    ref = root_by_quadrature(2, 0, [("0.5", 1)], guess="3.4")
    assert abs(mpmath.mpf(cells[3]) - ref) < mpmath.mpf("1e-10")


@pytest.mark.slow
def test_table_binary_mixtures_reproduces_committed_file(cli, tmp_path):
    from pathlib import Path

    target = tmp_path / "bm.csv"
    out = cli.run("table", "--binary-mixtures", "--format", "csv", "--out", str(target))
    assert out.returncode == 0, out.stderr
    committed = Path(__file__).resolve().parents[2] / "tables" / "sigma-binary-mixtures.csv"
    assert target.read_text() == committed.read_text()
    refused = cli.run("table", "--binary-mixtures", "--d", "2")
    assert refused.returncode == 2 and "fixed grid" in refused.stderr


def test_table_without_axes_names_them(cli):
    out = cli.run("table", "--lam", "1", "--r", "0")
    assert out.returncode == 2 and "required: --d" in out.stderr


@pytest.mark.slow
def test_uniform_law_up_to_one_as_the_issue_writes_it(cli):
    # `--r uniform:0:1` (issue 14's own example): r = 1 has probability zero.  Reference:
    # Eq. (main) (times q^s) averaged over r in [0, 1] by mpmath.quad, root by findroot at
    # 25 digits: 4.347740816444934388166461
    out = cli.run(
        "sigma", "--d", "2", "--lam", "1", "--r", "uniform:0:1", "--digits", "20", "--json"
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["sigma"] == "4.3477408164449343882"
    point = cli.run("sigma", "--d", "2", "--lam", "1", "--r", "uniform:1:1")
    assert point.returncode == 2 and len(point.stderr.strip().splitlines()) == 1
