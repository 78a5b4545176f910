"""docs/tutorial.ipynb runs headless in a real kernel, in under two minutes (issue 17)."""

import time
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")
pytest.importorskip("pandas")
pytest.importorskip("ipywidgets")

NOTEBOOK = Path(__file__).resolve().parents[2] / "docs" / "tutorial.ipynb"
BUDGET_SECONDS = 120  # the acceptance: under two minutes in CI


def read():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    return nb


def test_stored_without_outputs():
    nb = read()
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code, "the tutorial has code cells"
    assert all(c.outputs == [] and c.execution_count is None for c in code)


@pytest.mark.slow
def test_tutorial_executes_in_a_real_kernel(tmp_path):
    nb = read()
    client = nbclient.NotebookClient(
        nb,
        timeout=BUDGET_SECONDS,
        kernel_name="python3",  # ipykernel's native kernel: this interpreter (sys.executable)
        resources={"metadata": {"path": str(tmp_path)}},  # files it might write land here
    )
    start = time.perf_counter()
    client.execute()  # raises CellExecutionError on the first failing cell
    elapsed = time.perf_counter() - start
    assert elapsed < BUDGET_SECONDS, f"took {elapsed:.1f} s"
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    mimes = [m for o in outputs for m in o.get("data", {})]
    assert "text/latex" in mimes and "application/vnd.jupyter.widget-view+json" in mimes
    html = "".join(o["data"]["text/html"] for o in outputs if "text/html" in o.get("data", {}))
    # the table, the simulation figure and the ledger rendered as HTML
    assert "Tail exponent" in html and "data:image/png;base64," in html and "claims:" in html
    assert list(tmp_path.iterdir()) == []  # the tutorial writes nothing
