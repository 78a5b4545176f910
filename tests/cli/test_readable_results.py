"""Issue 27 items 3, 5, 6, 7: results a user can read (huge d, printed bounds, enclosures, d > 1).

CLI behaviour runs in a subprocess, with PYTHONPATH set to this worktree.
"""

import json
import re
from pathlib import Path

import mpmath
import pytest

ROOT = Path(__file__).resolve().parents[2]


# -- item 5: huge d --------------------------------------------------------------------------
def test_huge_d_prints_s_and_the_bounds_in_words(cli):
    out = cli.run("sigma", "--d", "1e400", "--lam", "1", "--r", "0", "--digits", "12")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == "sigma(d=1e400, lam=1, r=0) = 1.00000000000e+400"
    assert lines[1] == "bounds: d + lam + 1 <= sigma <= d + lam + 2"  # Sec. V, no 401-digit integer
    assert max(len(line) for line in lines) < 100
    # reference: sigma itself at 425 digits (the root of Eq. (main) in sigma, not in s), minus
    # d + lam exactly: s = 1.997617682142741994...
    from cascade_theory import sigma

    with mpmath.workdps(450):
        ref = sigma("1e400", 1, 0, digits=425) - mpmath.mpf(10) ** 400 - 1
        assert mpmath.nstr(ref, 12, strip_zeros=False) == "1.99761768214"
    assert lines[2] == "s = sigma - d - lam = 1.99761768214"
    assert 1 <= ref <= 2  # within the paper's bounds


def test_huge_d_json_has_s_at_the_threshold(cli):
    out = cli.run("sigma", "--d", "1000000", "--lam", "1", "--r", "0", "--digits", "20", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    from cascade_theory import sigma

    with mpmath.workdps(60):  # sigma at 40 digits minus d + lam: s to 33 digits
        ref = sigma(10**6, 1, 0, digits=40) - 10**6 - 1
        assert data["s"] == mpmath.nstr(ref, 20, strip_zeros=False)
    assert data["sigma"].startswith("1000002.85494705")


def test_ordinary_d_keeps_its_bounds(cli):
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "0", "--digits", "12", "--json")
    assert "s" not in json.loads(out.stdout)


# -- item 6: every stated bound covers the number as printed ---------------------------------
# 1 - phi(2^-200, lam = 1) by the exact series of Eq. (phix-g) (cascade-theory phi --method
# exact --digits 12: 6473 working digits, confirmed at a second precision)
EXACT_2M200 = "7.00338087138e-6375"


def test_asymptotic_bounds_cover_the_printed_values(cli):
    out = cli.run(
        "phi", "--x", "2^-200", "--lam", "1", "--digits", "10", "--method", "asymptotic", "--json"
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    with mpmath.workdps(6500):
        exact = mpmath.mpf(EXACT_2M200)
        printed = mpmath.mpf(data["one_minus_phi"])
        rel = abs(printed - exact) / abs(printed)
        assert rel > 3e-9  # the printing's rounding: 4.1e-9 (issue 27)
        assert rel <= data["relative_error_bound_one_minus_phi"]  # was 1.04e-9
        assert abs(printed - exact) <= mpmath.mpf(data["error_bound"]["one_minus_phi"])
        # phi printed as 1.000000000 is 7.0e-6375 from phi = 1 - exact: the bound says so
        gap = abs(mpmath.mpf(data["phi"]) - (1 - exact))
        assert gap <= mpmath.mpf(data["error_bound"]["phi"])  # was 7.4e-6384


def test_asymptotic_bounds_against_the_exact_series_in_process():
    from cascade_theory.cooling.result import phi_result

    asym = phi_result("2^-30", 1, digits=10, method="asymptotic")
    exact = phi_result("2^-30", 1, digits=30, method="exact")  # the series of Eq. (phix-g)
    with mpmath.workdps(200):
        ref = mpmath.mpf(exact.one_minus_phi)
        printed = mpmath.mpf(asym.one_minus_phi)
        assert abs(printed - ref) <= asym.relative_error_bound * abs(printed)
        assert abs(printed - ref) <= mpmath.mpf(asym.error_bound[1])
        assert abs(mpmath.mpf(asym.phi) - (1 - ref)) <= mpmath.mpf(asym.error_bound[0])
    line = next(x for x in asym.lines() if x.startswith("error bound:"))
    assert "as printed" in line


@pytest.mark.parametrize(("n", "digits"), [(60, 25), (40, 20), (80, 30)])
def test_an_relative_bound_covers_the_printed_value(cli, n, digits):
    """The printed a_n rounds to fewer digits than asked: the relative bound counts it (it was
    the bound before rounding, 1.7e-18 at n = 60 against an actual 1.1e-17)."""
    from cascade_theory.cooling.cutoff import a_n

    out = cli.run("an", "--n", n, "--lam", "1", "--digits", digits, "--method", "asymptotic",
                  "--json")  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    with mpmath.workdps(80):
        exact = a_n(n, 1, digits=60)  # Eq. (an): the exact finite product, not the asymptotics
        printed = mpmath.mpf(data["a_n"])
        rel = abs(printed - exact) / abs(printed)
        assert rel > 2.0 ** (1 - n)  # the rounding exceeds the truncation q^n/(1 - q)
        assert rel <= data["relative_error_bound"]
        assert abs(printed - exact) <= mpmath.mpf(data["error_bound"])
    assert "as printed" in cli.run("an", "--n", n, "--lam", "1", "--digits", digits,
                                   "--method", "asymptotic").stdout  # fmt: skip


# -- item 7: enclosures say which digits are proved ------------------------------------------
def test_enclosure_repr_tells_the_ends_apart():
    from cascade_theory.driven.exponent import sigma_enclosure

    enc = sigma_enclosure(3, 1, 0, digits=30)
    ends = re.findall(r"mpf\('([^']+)'\)", repr(enc))
    assert len(ends) == 2 and ends[0] != ends[1]
    with mpmath.workdps(60):
        low, high = mpmath.mpf(ends[0]), mpmath.mpf(ends[1])
        assert low < high
        # the ends as shown are within a tenth of the width of the true ends
        assert abs(low - enc.lower) < enc.width / 10 and abs(high - enc.upper) < enc.width / 10


def test_certified_line_says_how_many_digits_are_proved(cli):
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "0.5", "--certified")
    assert out.returncode == 0, out.stderr
    line = next(x for x in out.stdout.splitlines() if x.startswith("proved: "))
    m = re.fullmatch(r"proved: (\d+) digits, ([0-9.]+) \(every number in the enclosure .*\)", line)
    assert m, line
    n, text = int(m.group(1)), m.group(2)
    assert n >= 29 and len(text.replace(".", "")) == n
    # reference: sigma(3, 1, 1/2) at 60 digits (Sec. V: 5.44), correctly rounded to n digits
    from cascade_theory import sigma

    with mpmath.workdps(80):
        assert text == mpmath.nstr(sigma(3, 1, "0.5", digits=60), n, strip_zeros=False)
    # the enclosure line is unchanged (lower <= sigma <= upper), both ends round to the text
    enc = next(x for x in out.stdout.splitlines() if x.startswith("certified: "))
    lower, _, upper = enc[len("certified: ") :].split("  (")[0].partition(" <= sigma <= ")
    with mpmath.workdps(80):
        for end in (lower, upper):
            assert mpmath.nstr(mpmath.mpf(end), n, strip_zeros=False) == text


# -- item 3: phi in d > 1 below the solution's range -----------------------------------------
@pytest.mark.slow
def test_phi_d2_below_x_min_refuses_as_python_does(cli):
    from cascade_theory.cooling.cutoff_d import one_minus_phi_d
    from cascade_theory.core.params import ParameterError

    out = cli.run("phi", "--d", "2", "--lam", "1", "--x", "1e-12")
    with pytest.raises(ParameterError) as exc:  # the Python refusal, word for word
        one_minus_phi_d("1e-12", 1, 2, 0)
    assert out.returncode == 2, (out.stdout, out.stderr)
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and str(exc.value) in lines[0], lines
    assert "x_min of the solution" in lines[0]
    # the Python call refuses too (it returned one_minus_phi None), naming x as typed
    from cascade_theory.cooling.result import phi_result

    with pytest.raises(ParameterError, match=r"x = 2\^-30 is out of range: allowed x = 0 or"):
        phi_result("2^-30", 1, d=2)
