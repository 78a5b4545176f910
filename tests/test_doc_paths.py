"""The docs name only code that exists (issue 26, item 7: docs follow the move).

Reference: the paths below are typed by hand (a module that was moved, one that exists);
the check itself reads the repository's README.md and docs/*.md.
"""

from pathlib import Path

from cascade_theory.outputs.doc_paths import missing_paths

ROOT = Path(__file__).resolve().parents[1]


def test_every_path_the_docs_name_exists():
    assert missing_paths(ROOT) == []


def test_the_check_finds_a_moved_module_in_each_form(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "README.md").write_text(
        "`cascade_theory/exponent.py`, `cascade_theory.cutoff_d.solve_cutoff_d`, "
        "`cascade_theory.cooling.cutoff_d.solve_cutoff_d`, `cooling/cutoff_d.py`, "
        "`cascade_theory.sigma`, `tests/FILE.py`"
    )
    (tmp_path / "docs" / "changelog.md").write_text("`cascade_theory/bench.py` (history)")
    assert missing_paths(tmp_path) == [
        "README.md: cascade_theory/exponent.py",
        "README.md: cascade_theory.cutoff_d.solve_cutoff_d",
    ]


def test_the_readme_says_how_to_run_the_notebook_with_what_the_extra_installs():
    import tomllib

    readme = (ROOT / "README.md").read_text()
    assert "jupyter execute docs/tutorial.ipynb" in readme  # nbclient's jupyter-execute
    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert any(dep.startswith("nbclient") for dep in extra["optional-dependencies"]["notebook"])


def test_the_simulations_doc_names_every_engine():
    from cascade_theory.sim.run import ENGINES

    text = (ROOT / "docs" / "simulations.md").read_text()
    section = text[text.index("**Engines**") :].split("\n\n")[0]
    assert all(f"`{name}`" in section for name in ENGINES)
