"""Issue 27 item 8 (CLI parts): --r help names every law, "interrupted" with no empty line, legends.

CLI behaviour runs in a subprocess, with PYTHONPATH set to this worktree.
"""

import signal
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("command", ["sigma", "table"])
def test_r_help_lists_every_law_spelling(cli, command):
    from cascade_theory.collision import law_names, parse_law

    out = cli.run(command, "--help")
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


LONG_CASCADE = """
[scene]
name = "long-cascade"
engine = "cascade"
d = 3
lam = 1
seed = 1
lines = 4000000
batches = 40
v_min = 1e-10

[observe]
tail_exponent = true
"""
"""A plain cascade of about two minutes whose summary after an interrupt is quick (the
viscoelastic scene spends about 30 s on its local slopes' adiabatic sigma after Ctrl-C)."""


@pytest.mark.parametrize("command", ["verify", "simulate"])
def test_interrupted_has_no_empty_line_before_it(cli, command, tmp_path):
    scene = tmp_path / "long.toml"
    scene.write_text(LONG_CASCADE)
    args = ["verify"] if command == "verify" else ["simulate", str(scene)]
    status, out, err, seconds = interrupt(cli, args, cpu=3)  # the import is < 1 s of CPU
    assert status == 130, (status, err)
    assert not err.startswith("\n") and "\n\n" not in err, repr(err)
    assert seconds < 5, "Ctrl-C waited for the running work"  # verify waited 21 s before
    if command == "verify":
        assert err == "cascade-theory: interrupted\n"
    else:  # simulate prints its partial result, then says so on stderr
        assert err == "cascade-theory: interrupted; the results above are partial\n", repr(err)
        assert out.startswith("scene long-cascade (cascade)")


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


@pytest.mark.slow
def test_ctrl_c_at_30000_digits_acts_at_once(cli):
    """At 30000 digits flint's 2F1 keeps Python's lock for seconds per call (0.4-6.7 s to act
    before); the point now runs in a child, and the parent stops it at once."""
    p = cli.popen("sigma", "--d", "3", "--lam", "1", "--r", "0.5", "--digits", "30000")
    cli.wait_cpu(p, 6)  # the import is < 1 s: the rest is inside the root's Arb calls
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert time.monotonic() - sent < 1.5, "waited for the running 2F1"
    assert p.returncode == 130 and err == "cascade-theory: interrupted\n", (p.returncode, err)
    assert out == ""
