"""Issue 13, items 5 and 6: commands defined once, complete help, measuring apart from rendering."""

import argparse
import ast
from pathlib import Path

import pytest

from cascade_theory import cli as app
from cascade_theory.cost import bench

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "cascade_theory"
OWNED = [
    *(f"cli/{p.stem}" for p in sorted((PACKAGE / "cli").glob("*.py"))),
    *("cost/bench", "outputs/plots", "outputs/explore", "outputs/tables", "driven/sweep"),
    *("outputs/apidoc", "core/atomic"),
]


def subcommands() -> dict[str, argparse.ArgumentParser]:
    parser = app.build_parser()
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def test_commands_defined_once():
    names = [c.name for c in app.COMMANDS]
    assert len(names) == len(set(names))
    assert list(subcommands()) == names  # the parser is built from the table, nothing else
    source = "".join(p.read_text() for p in (PACKAGE / "cli").glob("*.py"))
    assert source.count("add_parser(") == 1  # no second definition of any command


def test_every_command_has_help_and_a_handler():
    for name, parser in subcommands().items():
        assert parser.description, name
        assert parser.get_default("func") is not None, name
        for action in parser._actions:
            if action.dest not in ("help", "func"):
                assert action.help, f"{name} {action.dest} has no help"


def test_module_docstring_lists_every_command():
    for command in app.COMMANDS:
        assert f"``{command.name}``" in app.__doc__, command.name


def test_bench_help_lists_every_topic(cli):
    out = cli.run("bench", "--help")
    assert out.returncode == 0
    for topic in ("sigma", "phi", "sweep", "sim"):
        assert topic in out.stdout.split("topics:")[1].split("\n")[0]


def test_docs_check_is_accepted():
    parser = subcommands()["docs"]
    assert parser.parse_args(["--check"]).check is True


def function_lengths(path: Path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            n = node.end_lineno - node.lineno + 1
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(
                getattr(first, "value", None), ast.Constant
            ):
                n -= first.end_lineno - first.lineno + 1  # the docstring is not code
            yield node.name, n


@pytest.mark.parametrize("module", OWNED)
def test_no_function_over_60_lines(module):
    long = [(f, n) for f, n in function_lengths(PACKAGE / f"{module}.py") if n > 60]
    assert long == []


def test_render_markdown_is_pure(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rep = bench.BenchReport(
        (
            bench.SweepTiming("warm", 1, 48, 60, 0.088, 1.0),
            bench.SweepTiming("warm, fresh pool", 2, 48, 60, 0.055, 1.6),
            bench.SigmaTiming(15, 0.01, 0.002, 0.03, 5.0, 3.0),
        ),
        bench.Machine("3.11", "x86_64", 2),
    )
    text = bench.render_markdown(rep)
    assert list(tmp_path.iterdir()) == []  # no figure, no file: rendering only
    assert "| warm, fresh pool | 2 | 0.055 | 1.60 |" in text
    assert "| 15 | 0.01 | 0.002 | 5.00 | 0.03 | 3.00 |  |" in text
    assert "on x86_64 with 2 cores, Python 3.11" in text
    assert bench.render_markdown(rep) == text


def test_bench_sigma_row_in_mpmath_hyp2f1_units():
    # issue 16's unit: sigma's seconds over one mpmath hyp2f1 of Eq. (main) at the root
    row = bench.SigmaTiming(1000, 0.04, 0.01, 0.06, 4.0, 1.5, 0.5, 12.5, 0.02, 2.0)
    text = bench.render_markdown(bench.BenchReport((row,), bench.Machine("3.11", "x86_64", 2)))
    assert "| 1000 | 0.04 | 0.01 | 4.00 | 0.06 | 1.50 | 12.5 | 2.00 |" in text
    (measured,) = bench.bench_sigma((15,), findroot_at=())
    assert measured.hyp2f1_seconds > 0
    assert measured.sigma_over_hyp2f1 == measured.seconds / measured.hyp2f1_seconds


def test_bench_json_rows_are_the_dataclass_fields():
    row = bench.SigmaTiming(15, 0.01, 0.002, 0.03, 5.0, 3.0)
    data = bench.BenchReport((row,), bench.Machine("3.11", "x86_64", 2)).as_dict()
    assert data["rows"][0] == {
        "digits": 15,
        "seconds": 0.01,
        "eval_seconds": 0.002,
        "enclosure_seconds": 0.03,
        "sigma_over_eval": 5.0,
        "enclosure_over_sigma": 3.0,
        "quantity": "sigma",
    }  # findroot was not measured: its fields are left out, as before
    assert data["machine"] == {"python": "3.11", "machine": "x86_64", "cpus": 2}
