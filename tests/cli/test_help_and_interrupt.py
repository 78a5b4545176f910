"""Issue 27 item 8 (CLI parts): --r help names every law, "interrupted" with no empty line, legends.

CLI behaviour runs in a subprocess, with PYTHONPATH set to this worktree.
"""

import signal
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_r_help_lists_every_law_spelling(cli):
    from cascade_theory.collision import law_names, parse_law

    out = cli.run("sigma", "--help")
    assert out.returncode == 0
    text = " ".join(out.stdout.split())  # argparse wraps the help
    # the registry's names (values, uniform, beta, viscoelastic), each with its spelling
    shapes = {
        "values": "values:R1,R2,...:weights:W1,W2,...",
        "uniform": "uniform:LO:HI",
        "beta": "beta:A:B",
        "viscoelastic": "viscoelastic:C1:C2",
    }
    assert set(law_names()) == set(shapes)
    for name in law_names():
        assert shapes[name] in text, name
    # each spelling, filled with numbers, is one the registry reads
    for filled in ("values:0.2,0.6:weights:1,3", "uniform:0:1/2", "beta:2:3"):
        assert parse_law(filled) is not None


def test_r_help_follows_the_registry():
    from cascade_theory.cli.common import law_spellings
    from cascade_theory.collision import register_law, unregister_law
    from cascade_theory.collision.registry import parse_law

    factory = type(parse_law("uniform:0:1/2"))
    register_law("rampxxvii", factory)
    try:
        assert law_spellings().endswith(", rampxxvii:...")
    finally:
        unregister_law("rampxxvii")
    assert "rampxxvii" not in law_spellings()


def interrupt(cli, args, cpu):
    """Start the CLI, wait for ``cpu`` s of its CPU time, SIGINT; (status, out, err, seconds)."""
    p = cli.popen(*args)
    cli.wait_cpu(p, cpu)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    return p.returncode, out, err, time.monotonic() - sent


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["verify"], "cascade-theory: interrupted\n"),
        (["simulate", "cascade-3d-viscoelastic"], None),  # 28 s: still running after 5 s
    ],
)
def test_interrupted_has_no_empty_line_before_it(cli, args, message):
    status, out, err, _ = interrupt(cli, args, cpu=5)  # the import is < 1 s of CPU
    assert status == 130, (status, err)
    assert not err.startswith("\n") and "\n\n" not in err, repr(err)
    if message is not None:
        assert err == message
    else:  # simulate prints its partial result, then says so on stderr
        assert err == "cascade-theory: interrupted; the results above are partial\n", repr(err)
        assert out.startswith("scene cascade-3d-viscoelastic (cascade)")


def test_mixture_panels_have_legends():
    from cascade_theory.outputs.explore import MixtureExplorer

    ex = MixtureExplorer(3, 1, 0.5, mass_ratio=10, x1=0.5, n=5)
    for ax, curve in ((ex.panels.ax_mass, "mixture at x1 = 0.5"),
                      (ex.panels.ax_x1, "mixture at m2/m1 = 10")):  # fmt: skip
        legend = ax.get_legend()
        assert legend is not None
        texts = [t.get_text() for t in legend.get_texts()]
        assert curve in texts and "equal masses: Eq. (main)" in texts
        assert "band d + 1 + lam <= sigma <= d + 2 + lam" in texts  # Sec. V bounds
    ex.set(x1=0.25)  # a move relabels the curve of the other panel
    texts = [t.get_text() for t in ex.panels.ax_mass.get_legend().get_texts()]
    assert "mixture at x1 = 0.25" in texts
