import json

import mpmath
import pytest

TIMES = {"predicted_seconds", "seconds"}  # issue 16: cost predicted, then measured


def test_sigma_human(cli):
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "0", "--digits", "12")
    assert out.returncode == 0, out.stderr
    # sigma(3, 1, 0) = 5.2336526144368812942... by the angular quadrature of Eq. (root)
    # (mu = sin^2 theta, mpmath.quad + findroot, 45 digits); Sec. V prints 5.23365
    assert "5.23365261444" in out.stdout
    assert "bounds: 5 <= sigma <= 6" in out.stdout


def test_sigma_json_certified(cli):
    out = cli.run(
        "sigma", "--d", "2", "--lam", "0", "--r", "0", "--digits", "25", "--certified", "--json"
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert set(data) == {"d", "lam", "r", "digits", "sigma", "lower", "upper"} | TIMES
    assert data["digits"] == 25
    digits = data["sigma"].replace(".", "").lstrip("0")
    assert len(digits) == 25
    with mpmath.workdps(40):
        lower, upper = mpmath.mpf(data["lower"]), mpmath.mpf(data["upper"])
        value = mpmath.mpf(data["sigma"])
        assert lower < upper and (upper - lower) / lower <= mpmath.mpf(10) ** -25
        # the 25-digit string is within rounding (half a unit in the 25th digit) of the interval
        assert lower - mpmath.mpf(10) ** -24 <= value <= upper + mpmath.mpf(10) ** -24
        # Sec. V: 3.19520; the angular quadrature of Eq. (root) gives 3.19520213301577599444744
        assert abs(mpmath.mpf(data["sigma"]) - mpmath.mpf("3.19520")) < 1e-5
        assert lower <= mpmath.mpf("3.195202133015775994447435977655") <= upper


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["sigma", "--d", "2", "--lam", "1", "--r", "1"], "r = 1"),
        (["sigma", "--d", "0.5", "--lam", "1", "--r", "0"], "d = 0.5"),
        (["sigma", "--d", "2", "--lam", "nan", "--r", "0"], "lam = nan"),
        (["sigma", "--d", "2", "--lam", "1", "--r", "0", "--digits", "0"], "digits = 0"),
        (["sigma", "--d", "2", "--lam", "1", "--r", "0", "--digits", "x"], "digits = x"),
        (["sigma", "--d", "2"], "required"),
        (["nonsense"], "invalid choice"),
        (["bench", "nothing"], "topic"),
    ],
)
def test_bad_input_exit_2_one_line(cli, args, needle):
    out = cli.run(*args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, out.stderr
    assert needle in lines[0]
    assert "Traceback" not in out.stderr
    assert out.stdout == ""


# one claim of each status (cheap ones: the whole ledger is the `ledger` fixture's, in process)
VERIFY_IDS = {"sigma-hs-2d": "disagrees", "sigma-hs-3d": "agrees",
              "homogeneity-index": "unverifiable", "sym-ineq-sum": "qualified"}  # fmt: skip


def test_verify_json(cli):
    out = cli.run("verify", "--json", *(a for cid in VERIFY_IDS for a in ("--id", cid)))
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    keys = {
        "id",
        "section",
        "statement",
        "seed_value",
        "computed",
        "status",
        "method",
        "explanation",
    }
    assert all(set(c) == keys for c in data["claims"])
    assert data["summary"]["total"] == len(data["claims"]) == len(VERIFY_IDS)
    # sigma-hs-2d: the paper prints 4.1317 for Eq. (main)'s 4.1492 (sigma(2, 1, 0))
    assert {c["id"]: c["status"] for c in data["claims"]} == VERIFY_IDS


def test_bench_json_quick_smoke(cli):
    out = cli.run("bench", "sigma", "--digits", "15,30", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert [row["digits"] for row in data["rows"]] == [15, 30]
    assert all(row["seconds"] > 0 and row["quantity"] == "sigma" for row in data["rows"])
    assert "machine" in data


def test_phi_json_keys(cli):
    out = cli.run("phi", "--x", "2^-100", "--lam", "1", "--digits", "15", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {"x", "lam", "digits", "phi", "one_minus_phi"} <= set(data)
    # Eq. (phix) summed directly with the products of Eq. (an) at 1750 digits (README ref. (c)):
    # 1 - phi(2^-100) = 1.3813747742821027094e-1655
    assert data["one_minus_phi"].endswith("e-1655")
    assert data["one_minus_phi"].startswith("1.38137477428210")


def test_an_json_keys(cli):
    out = cli.run("an", "--n", "1", "--lam", "1", "--digits", "10", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    # the product of Eq. (an) truncated at k = 400 (30 digits): 3.4627466194550636115;
    # Sec. VII: a_1 = 3.46275
    assert data["n"] == 1 and data["a_n"].startswith("3.46274661")


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("phi", "--x", "1", "--lam", "0"), "lam = 0"),
        (("phi", "--x", "-1", "--lam", "1"), "x = -1"),
        (("an", "--n", "0", "--lam", "1"), "n = 0"),
        (("an", "--n", "x", "--lam", "1"), "n = x"),
    ],
)
def test_phi_an_refusals(cli, args, needle):
    out = cli.run(*args)
    assert out.returncode == 2
    assert needle in out.stderr and len(out.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_plot_list_and_render(cli, tmp_path):
    out = cli.run("plot", "--list")
    assert out.returncode == 0 and "sigma-vs-r" in out.stdout and "phi" in out.stdout
    target = tmp_path / "s.pdf"
    out = cli.run("plot", "sigma-vs-r", "--out", str(target))
    assert out.returncode == 0, out.stderr
    assert target.read_bytes().startswith(b"%PDF")
    out = cli.run("plot", "nope")
    assert out.returncode == 2 and "figure = nope" in out.stderr


@pytest.mark.slow
def test_explore_save(cli, tmp_path):
    target = tmp_path / "e.png"
    out = cli.run("explore", "--d", "2", "--lam", "0", "--r", "0.3", "--save", str(target))
    assert out.returncode == 0, out.stderr
    assert target.read_bytes().startswith(b"\x89PNG")
    out = cli.run("explore", "--d", "12", "--save", str(target))
    assert out.returncode == 2 and "d = 12" in out.stderr


@pytest.mark.slow
def test_bench_report_quick(cli, tmp_path):
    target = tmp_path / "accuracy-cost.md"
    out = cli.run("bench", "phi", "--quick", "--report", str(target))
    assert out.returncode == 0, out.stderr
    text = target.read_text()
    assert "precision follows the cancellation" in text
    assert (tmp_path / "figures" / "accuracy-cost" / "phi-vs-x.png").exists()
