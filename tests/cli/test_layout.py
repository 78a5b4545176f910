"""The command line is thin: no module of cascade_theory/cli over 400 lines, none using mpmath.

Read from the syntax trees (``ast``), so a lazy import inside a function counts too.  The
numbers, their rounding and the records live in the library's result objects.
"""

import ast
from pathlib import Path

import pytest

CLI = Path(__file__).resolve().parents[2] / "cascade_theory" / "cli"
MODULES = sorted(CLI.glob("*.py"))
MAX_LINES = 400


def mpmath_uses(tree: ast.AST) -> list[str]:
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names if a.name.split(".")[0] == "mpmath"]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            if node.module.split(".")[0] == "mpmath":
                found.append(node.module)
        elif isinstance(node, ast.Name) and node.id == "mpmath":
            found.append("mpmath (a name)")
    return found


def test_the_cli_is_a_package_of_several_modules():
    names = {p.stem for p in MODULES}
    assert {"__init__", "main", "common", "sigma", "phi", "tables"} <= names
    assert "app" not in names


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_no_cli_module_over_400_lines(path):
    assert len(path.read_text(encoding="utf-8").splitlines()) <= MAX_LINES


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_no_cli_module_uses_mpmath(path):
    assert mpmath_uses(ast.parse(path.read_text(encoding="utf-8"))) == []


def test_the_checks_have_power():
    # a module importing mpmath (at the top or lazily) is found; a long one would be counted
    lazy = "def f():\n    import mpmath\n    return mpmath.mpf(1)\n"
    assert mpmath_uses(ast.parse(lazy)) == ["mpmath", "mpmath (a name)"]
    assert mpmath_uses(ast.parse("from mpmath import nstr\n")) == ["mpmath"]
    assert mpmath_uses(ast.parse("from ..core.precision import decimal_outward\n")) == []
    assert len(("x = 1\n" * (MAX_LINES + 1)).splitlines()) > MAX_LINES


def test_the_entry_points_still_import():
    from cascade_theory import cli
    from cascade_theory.cli import main

    assert cli.main is main and callable(main)
    assert [c.name for c in cli.COMMANDS][:3] == ["sigma", "verify", "phi"]
