"""The command line as a new user meets it (issue 19: items 4 to 8, 11 and 13), as subprocesses."""

import json
import os
import re
import signal
import stat
import subprocess
import time
from fractions import Fraction
from pathlib import Path

import pytest

from cascade_theory.core.atomic import strict_json, write_atomic
from cascade_theory.driven.sweep import parse_exact

ROOT = Path(__file__).resolve().parents[2]


def one_error_line(out, needle):
    assert out.returncode == 2, (out.returncode, out.stderr)
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    assert needle in lines[0], lines[0]


def strict_loads(text):
    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


# ----------------------------------------------- item 11: r as a sum, lists ----
def test_parse_exact_sums():
    assert parse_exact("1-1e-50", "r") == Fraction(1) - Fraction(1, 10**50)
    assert parse_exact("1 - 1e-50", "r") == Fraction(1) - Fraction(1, 10**50)
    assert parse_exact("1e-5", "r") == Fraction(1, 100000)  # the exponent's sign is not a sum
    assert parse_exact("0.5+1/4-1e-2", "r") == Fraction(3, 4) - Fraction(1, 100)
    assert parse_exact("-1", "d") == -1
    with pytest.raises(ValueError, match="r = 1-x"):
        parse_exact("1-x", "r")


def test_cli_r_as_a_sum_is_exact(cli):
    a = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "1-1e-20", "--digits", "25", "--json")
    b = cli.run(
        "sigma", "--d", "3", "--lam", "1", "--r", "0." + "9" * 20, "--digits", "25", "--json"
    )
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    sa, sb = strict_loads(a.stdout)["sigma"], strict_loads(b.stdout)["sigma"]
    assert sa == sb
    # quasi-elastic expansion: sigma = 6 - kappa (1 - r) + O((1 - r)^2) with kappa(3, 1) = 2
    # (README ref. (b): angular quadrature of Eq. (root)); the O(1e-40) term is invisible here
    assert sa == "5.999999999999999999980000"


def test_cli_r_sum_refused_with_one_line(cli):
    one_error_line(cli.run("sigma", "--d", "3", "--lam", "1", "--r", "1-1e"), "r = 1-1e")


def test_sigma_list_one_row_each(cli):
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "0,0.5,0.9", "--digits", "12")
    assert out.returncode == 0, out.stderr
    rows = out.stdout.strip().splitlines()
    # angular quadrature of Eq. (root) (mu = sin^2 theta, mpmath.quad + findroot, 45 digits):
    # 5.2336526144368..., 5.4376951081602..., 5.8261584265717...
    assert rows == [
        "sigma(d=3, lam=1, r=0) = 5.23365261444",
        "sigma(d=3, lam=1, r=0.5) = 5.43769510816",
        "sigma(d=3, lam=1, r=0.9) = 5.82615842657",
    ]


def test_an_and_phi_lists_json_lines(cli):
    out = cli.run("an", "--n", "1,2", "--lam", "1", "--digits", "10", "--json")
    assert out.returncode == 0, out.stderr
    rows = [strict_loads(line) for line in out.stdout.splitlines()]
    # a_1 from the product of Eq. (an) truncated at k = 400 (30 digits): 3.4627466194550636...;
    # a_2 = -a_1 exactly (Eq. (an): the k = 1 factor of a_2 is 1/(1 - 2))
    assert [(r["n"], r["a_n"]) for r in rows] == [(1, "3.462746619"), (2, "-3.462746619")]
    out = cli.run("phi", "--x", "1,2^-10", "--lam", "1", "--digits", "10")
    assert out.returncode == 0, out.stderr
    assert [line.split(" = ")[0] for line in out.stdout.splitlines()] == [
        "phi(x=1, lam=1)",
        "phi(x=2^-10, lam=1)",
    ]


def test_help_names_hard_spheres_and_maxwell_molecules(cli):
    out = cli.run("sigma", "--help")
    assert out.returncode == 0
    text = " ".join(out.stdout.split())
    assert "lam = 1 hard spheres" in text and "lam = 0 Maxwell molecules" in text


# --------------------------------------- item 4: markup, width, --status ----
def test_verify_escapes_markup_and_filters_by_status(cli, ledger):
    """The human table of a selection filtered by status (cheap claims: ``--id`` selects)."""
    from cascade_theory.claims.parallel import COSTS

    def brackets(c):
        return re.findall(r"\[[^\]]*\]", c.explanation)

    wanted = ("disagrees", "qualified")
    cheap = [c for c in ledger if c.id not in COSTS]  # each under about 1.5 s
    shown = [c for c in cheap if c.status in wanted and brackets(c)]
    shown += [c for c in cheap if c.id == "sigma-hs-2d"]  # Eq. (main) against 4.1317
    hidden = [c for c in cheap if c.status not in wanted][:3]
    assert shown and hidden
    ids = [a for c in shown + hidden for a in ("--id", c.id)]
    out = cli.run("verify", *ids, "--status", "disagrees", "--status", "qualified",
                  env={"COLUMNS": "4000"})  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "disagrees" in out.stdout and "sigma-hs-2d" in out.stdout
    found = [b for c in shown for b in brackets(c)]
    assert found, "the ledger has bracketed explanations to show"
    for text in found:  # rich markup would swallow e.g. "[phi(2^lam y) - phi(y)]"
        assert text in out.stdout
    table_ids = set(re.findall(r"^│ (\S+)", out.stdout, flags=re.M))
    assert {c.id for c in shown} == table_ids  # and not one of the hidden


@pytest.mark.slow
def test_prove_follows_the_terminal_width(cli):
    out = cli.run("prove", env={"COLUMNS": "90"})
    assert out.returncode == 0, out.stderr
    assert max(len(line) for line in out.stdout.splitlines()) <= 90


# ------------------------------------------------------ item 5: file modes ----
@pytest.mark.parametrize("mask", [0o022, 0o027, 0o077])
def test_atomic_writer_follows_the_umask(tmp_path, mask):
    old = os.umask(mask)
    try:
        path = write_atomic(tmp_path / "sub" / "f.csv", "x\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o666 & ~mask  # what open() would give


def test_cli_table_out_follows_the_umask(cli, tmp_path):
    target = tmp_path / "t.csv"
    script = (
        "import os, sys; os.umask(0o022); from cascade_theory.cli import main; "
        f"sys.exit(main(['table', '--d', '2', '--lam', '1', '--r', '0', '--digits', '6', "
        f"'--format', 'csv', '--workers', '1', '--out', {str(target)!r}]))"
    )
    out = cli.python("-c", script)
    assert out.returncode == 0, out.stderr
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o644


# ------------------------------------------- item 6: strict JSON, interrupts ----
def test_strict_json_has_no_nan():
    text = strict_json({"v0": float("nan"), "V": float("inf"), "rows": [1.0, float("-inf")]})
    data = strict_loads(text)
    assert data["v0"] is None and data["V"] is None and data["rows"] == [1.0, None]
    assert set(data["null_reasons"]) == {"v0", "V", "rows[1]"}


@pytest.mark.slow
def test_cli_simulate_json_is_strict_when_values_are_missing(cli):
    # an interrupted gas run has no median speed yet: v0 = NaN (sim/run.py); the CLI must
    # still print valid JSON that says why the value is missing
    script = (
        "import sys; import cascade_theory.sim.run as run; from cascade_theory.cli import main\n"
        "real = run.simulate\n"
        "def fake(scene, progress=None):\n"
        "    out = real('cascade-3d-hard-spheres-quick')\n"
        "    out.update(v0=float('nan'), partial=True)\n"
        "    return out\n"
        "run.simulate = fake\n"
        "sys.exit(main(['simulate', 'cascade-3d-hard-spheres-quick', '--json']))\n"
    )
    out = cli.python("-c", script)
    assert out.returncode == 130, out.stderr
    data = strict_loads(out.stdout)
    assert data["v0"] is None and "v0" in data["null_reasons"]
    assert "interrupted" in data["partial_reason"]


def _children(pid):
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True)
    return [int(x) for x in out.stdout.split()]


@pytest.mark.slow
def test_table_interrupt_terminates_the_pool_at_once(cli, tmp_path):
    args = ["table", "--d", "2:7:1", "--lam", "0,0.5,1", "--r", "0:0.9:0.1", "--digits", "1000"]
    args += ["--certified", "--workers", "2", "--format", "csv", "--out", str(tmp_path / "t.csv")]
    proc = cli.popen(*args)
    start, workers = time.monotonic(), []
    while len(workers) < 2 and time.monotonic() - start < 120:
        time.sleep(0.3)
        workers = _children(proc.pid)
    assert len(workers) == 2, "the pool did not start"
    time.sleep(1.0)  # the workers are inside their first chunks (tens of seconds each)
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    try:
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert time.monotonic() - sent < 8, "waited for the running chunks"
    assert proc.returncode == 130
    assert err.strip().splitlines()[-1] == "cascade-theory: interrupted" and "Traceback" not in err
    time.sleep(0.5)
    assert not [pid for pid in workers if Path(f"/proc/{pid}").exists()], "orphaned workers"
    assert list(tmp_path.iterdir()) == []


# -------------------------------------------------- item 7: explore headless ----
def test_explore_without_display_says_so(cli):
    out = cli.run("explore", env={"DISPLAY": None, "WAYLAND_DISPLAY": None, "MPLBACKEND": None})
    one_error_line(out, "no display")
    assert "--save" in out.stderr and out.stdout == ""


# ------------------------------------------------------- item 8: --out paths ----
@pytest.mark.parametrize(
    "args",
    [
        ("plot", "phi", "--out", "/proc/nope/f.png"),
        ("table", "--d", "2", "--lam", "1", "--r", "0", "--out", "/proc/nope"),
        ("simulate", "cascade-3d-hard-spheres-quick", "--out", "/proc/nope"),
        ("explore", "--save", "/proc/nope/e.png"),
        ("bench", "sigma", "--digits", "15", "--report", "/proc/nope/r.md"),
    ],
)
def test_unwritable_out_is_one_line_exit_2(cli, args):
    start = time.monotonic()
    out = cli.run(*args)
    one_error_line(out, "cannot write")
    assert out.stdout == ""
    assert time.monotonic() - start < 30  # refused before the work


@pytest.mark.slow
def test_out_creates_folders_and_writes_svg(cli, tmp_path):
    target = tmp_path / "new" / "dir" / "ms.svg"
    out = cli.run("plot", "ms-sign-map", "--out", str(target))
    assert out.returncode == 0, out.stderr
    assert target.read_text().lstrip().startswith("<?xml") and "<svg" in target.read_text()
    target = tmp_path / "e" / "explorer.svg"
    out = cli.run("explore", "--d", "2", "--lam", "0", "--r", "0.3", "--save", str(target))
    assert out.returncode == 0, out.stderr
    assert "<svg" in target.read_text()


# ---------------------------------------------------------- item 13: tables ----
def test_tables_outside_the_repository(cli, tmp_path):
    start = time.monotonic()
    out = cli.run("tables", cwd=tmp_path)
    one_error_line(out, "no tables/ folder")
    assert time.monotonic() - start < 30  # said before computing any table


def test_scenes_lists_description_and_typical_time(cli):
    # issue 19 item 9: each built-in scene with its one-line description and run time
    from cascade_theory.sim.scene import builtin_scenes, load_scene

    out = cli.run("scenes")
    assert out.returncode == 0, out.stderr
    for name in builtin_scenes():
        s = load_scene(name)
        assert s.description and s.description in out.stdout, name
        assert f"~{s.typical_seconds:.0f} s" in out.stdout, name


@pytest.mark.slow
def test_phi_in_two_dimensions_and_its_limits(cli):
    # issue 15: `phi --d 2 --lam 1 --r 0 --x 0.5`; the wiring is checked against the Python
    # function (whose accuracy tests/cooling/test_cutoff_d.py checks by its residual), 1D output is
    # the exact series' unchanged, and more digits than the solver carries are refused.
    import mpmath

    from cascade_theory.cooling.cutoff import phi
    from cascade_theory.cooling.cutoff_d import phi_d

    out = cli.run("phi", "--d", "2", "--lam", "1", "--r", "0", "--x", "0.5", "--json")
    assert out.returncode == 0, out.stderr
    row = json.loads(out.stdout)
    assert row["phi"] == mpmath.nstr(phi_d("0.5", 1, 2, 0, digits=10), 10, strip_zeros=False)
    assert row["method"] == "cutoff_d" and row["d"] == "2"
    one_d = cli.run("phi", "--lam", "1", "--x", "0.5", "--json")
    assert json.loads(one_d.stdout)["phi"] == mpmath.nstr(
        phi("0.5", 1, digits=30), 30, strip_zeros=False
    )
    refused = cli.run("phi", "--d", "2", "--lam", "1", "--x", "0.5", "--digits", "20")
    assert refused.returncode == 2 and "digits" in refused.stderr
    assert len(refused.stderr.strip().splitlines()) == 1


def test_sigma_at_huge_d_answers_or_refuses_in_one_line(cli):
    # issue 16 item 5: d = 1e400 used to end in an OverflowError traceback; sigma sits in
    # d + 1 + lam <= sigma <= d + 2 + lam, so its 15 digits are those of d itself
    out = cli.run("sigma", "--d", "1e400", "--lam", "1", "--r", "0", "--digits", "15")
    assert out.returncode == 0, out.stderr
    assert "= 1.00000000000000e+400" in out.stdout
    refused = cli.run("sigma", "--d", "1e5000", "--lam", "1", "--r", "0")
    assert refused.returncode == 2 and len(refused.stderr.strip().splitlines()) == 1
    assert "d = 1e5000" in refused.stderr
