import csv
import io
import signal
import time
from fractions import Fraction
from pathlib import Path

import mpmath
import pytest

from cascade_theory.core.params import ParameterError
from cascade_theory.driven.exponent import sigma, sigma_certified_digits
from cascade_theory.outputs.tables import (
    Table,
    changed_tables,
    exact_decimal,
    proven_digits,
    publication_tables,
    render,
    sigma_table,
    write_atomic,
)

ROOT = Path(__file__).resolve().parents[2]


def test_committed_tables_are_current():
    # tables/ must equal what the code produces, byte for byte
    assert changed_tables(ROOT / "tables", publication_tables(workers=1)) == []


def test_latex_layout():
    text = render(sigma_table([2, 3], [1], ["0", "0.5"], digits=12, workers=1), "latex")
    for needle in (
        "\\toprule",
        "\\midrule",
        "\\bottomrule",
        "S[table-format=1.11]",
        "\\caption{Tail exponent",
        "12 significant digits",
        "% cascade_theory 0.1.0",
    ):
        assert needle in text
    # sigma(2, 1, 0) by the angular quadrature of Eq. (root) (README ref. (a)): 4.149219166619...;
    # Sec. VI quotes 4.15
    assert "4.14921916662" in text


def test_csv_round_trip_matches_sigma():
    table = sigma_table([2], [0, 1], ["0", "0.9"], digits=20, workers=1)
    text = render(table, "csv")
    assert text.startswith("# cascade_theory ")  # the provenance line, skipped below
    rows = list(csv.DictReader(line for line in io.StringIO(text) if not line.startswith("#")))
    assert [r["r"] for r in rows] == ["0", "0.9", "0", "0.9"]
    for r in rows:
        ref = sigma(r["d"], r["lam"], r["r"], digits=20)
        assert r["sigma"] == mpmath.nstr(ref, 20, strip_zeros=False)


def test_markdown_has_header_and_rows():
    text = render(sigma_table([3], [1], ["0"], digits=6, workers=1), "markdown")
    # sigma(3, 1, 0) = 5.2336526144368... by the angular quadrature of Eq. (root); Sec. V: 5.23365
    assert "| d | lam | r | sigma |" in text and "| 3 | 1 | 0 | 5.23365 |" in text


def test_certified_prints_only_proved_digits():
    table = sigma_table([2], [1], ["0"], digits=30, certified=True, workers=1)
    shown = table.rows[0][3]
    text, enc = sigma_certified_digits(2, 1, 0, digits=30)  # the enclosure that proved the cell
    assert shown == text
    with mpmath.workdps(60):
        value = mpmath.mpf(shown)
        digits = len(shown.replace(".", "").lstrip("0"))
        half_ulp = mpmath.mpf(10) ** (mpmath.floor(mpmath.log10(value)) - digits + 1) / 2
        assert value - half_ulp <= enc.lower and enc.upper <= value + half_ulp


def test_proven_digits_rule():
    # by hand: 1.2344 and 1.2346 round apart at 4 digits (1.234, 1.235), together at 3
    assert proven_digits("1.2344", "1.2346", 5) == "1.23"
    assert proven_digits("1.23441", "1.23449", 6) == "1.234"  # 5 digits: 1.2344 vs 1.2345
    # 0.99994 and 0.99996 round apart at 4 digits (0.9999, 1.000), together at 3 (1.00)
    assert proven_digits("0.99994", "0.99996", 6) == "1.00"
    assert proven_digits("2.5", "2.5", 3) == "2.50"
    with pytest.raises(ParameterError):
        proven_digits("1", "9", 3)


def test_exact_decimal():
    assert [exact_decimal(Fraction(k, 4)) for k in range(5)] == ["0", "0.25", "0.5", "0.75", "1"]


def test_unknown_format():
    t = Table("t", "c", "m", ("a",), ("a",), (("1",),))
    with pytest.raises(ParameterError, match="format"):
        render(t, "html")


def test_atomic_write_leaves_nothing_on_error(tmp_path):
    target = tmp_path / "t.tex"

    with pytest.raises(TypeError):
        write_atomic(target, 123)  # not text: fails while writing
    assert list(tmp_path.iterdir()) == []
    write_atomic(target, "ok\n")
    assert target.read_text() == "ok\n" and len(list(tmp_path.iterdir())) == 1


def test_cli_table_to_file(cli, tmp_path):
    out = tmp_path / "s.tex"
    res = cli.run(
        "table",
        "--d",
        "2,3",
        "--lam",
        "0,1",
        "--r",
        "0:0.2:0.1",
        "--digits",
        "12",
        "--format",
        "latex",
        "--workers",
        "2",
        "--out",
        str(out),
    )
    assert res.returncode == 0, res.stderr
    assert out.read_text().count("\\\\") == 13  # header + 12 rows


def test_cli_table_refuses_before_work(cli, tmp_path):
    out = tmp_path / "s.csv"
    res = cli.run("table", "--d", "2", "--lam", "1", "--r", "0:1:0.5", "--out", str(out))
    assert res.returncode == 2 and "r = 1" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.slow
def test_cli_table_interrupt_is_clean(cli, tmp_path):
    out = tmp_path / "big.csv"
    proc = cli.popen(
        "table",
        "--d",
        "1.5:9.5:0.5",
        "--lam",
        "0:1:0.1",
        "--r",
        "0:0.99:0.01",
        "--digits",
        "200",
        "--workers",
        "2",
        "--format",
        "csv",
        "--out",
        str(out),
    )
    time.sleep(3)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1] == "cascade-theory: interrupted"
    assert list(tmp_path.iterdir()) == []  # no partial file


@pytest.mark.slow
def test_cli_tables_check(cli):
    res = cli.run("tables", "--workers", "1", cwd=ROOT)
    assert res.returncode == 0, res.stderr
    assert "12 files in tables/ are current" in res.stdout


def test_csv_provenance_and_certified_bounds():
    table = sigma_table([2], [1], ["0"], digits=20, certified=True, workers=1)
    lines = render(table, "csv").splitlines()
    assert lines[0].startswith("# cascade_theory 0.1.0: sigma(d, lam, r), digits proved")
    assert lines[1] == "d,lam,r,sigma,lower,upper"
    row = dict(zip(lines[1].split(","), lines[2].split(","), strict=True))
    # sigma(2, 1, 0) by the angular quadrature of Eq. (root) (mu = sin^2 theta, mpmath.quad
    # and findroot at 75 digits), independent of the 2F1 form: README ref. (a)
    with mpmath.workdps(60):
        ref = mpmath.mpf("4.1492191666194199703118714845662268707949353027954")
        assert mpmath.mpf(row["lower"]) <= ref <= mpmath.mpf(row["upper"])
        assert mpmath.mpf(row["upper"]) - mpmath.mpf(row["lower"]) < mpmath.mpf(10) ** -19
    plain = render(sigma_table([2], [1], ["0"], digits=8, workers=1), "csv").splitlines()
    assert plain[1] == "d,lam,r,sigma"  # no bounds without a certificate


def test_latex_names_its_packages():
    text = render(sigma_table([2], [1], ["0"], digits=6, workers=1), "latex")
    comments = [line for line in text.splitlines() if line.startswith("%")]
    assert any("booktabs" in c and "siunitx" in c for c in comments)


def test_exact_decimal_keeps_every_digit():
    # 1 - 10^-150 has 150 nines; the old 100-digit context rounded it to 1
    assert exact_decimal(1 - Fraction(1, 10**150)) == "0." + "9" * 150


def test_certified_table_proves_every_requested_digit():
    # Issue 19 item 2: at 15 digits, 14 of these 30 enclosures straddled a rounding
    # boundary and the cell showed 14 digits.  Every cell must now show 15 significant
    # digits, and they must be the correct rounding of the residual-verified root
    # (mpmath secant solver at 30 digits, an independent method from the Arb proof).
    t = sigma_table(
        [2, 3],
        [0, "0.5", 1],
        [0, "0.25", "0.5", "0.75", "0.9"],
        digits=15,
        certified=True,
        workers=1,
    )
    assert len(t.rows) == 30
    for row in t.rows:
        cell = row[-1]
        assert len(cell.replace(".", "").lstrip("0")) == 15, cell
        ref = sigma(row[0], row[1], row[2], digits=30)
        assert cell == mpmath.nstr(ref, 15, strip_zeros=False), (row, ref)
