"""Ctrl-C during a gas run (issue 19, item 6): the kernel runs in bounded chunks.

Before, one numba call ran from one checkpoint to the next (a duration-1e5 run ignored
SIGINT for over 60 s).  Now SIGINT is seen between two chunks of at most
``CHUNK_EVENTS`` events; the partial result is strict JSON and says what it holds.
The chunks continue one random stream, so seeded results do not depend on the chunk
size (checked bit for bit below against one uninterrupted call).
"""

from __future__ import annotations

import json
import signal
import subprocess
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from cascade_theory.collision import PaperModel, RandomRestitutionModel, UniformLaw
from cascade_theory.collision.species import SpeciesMixture
from cascade_theory.sim import gas
from cascade_theory.sim.gas import GasState, kernels, run_gas_until

ROOT = Path(__file__).resolve().parents[2]

LONG_SCENE = """\
[scene]
name = "long-gas"
engine = "gas"
d = 2
lam = 1.0
r = 0.0
particles = 20000
duration = 100000.0

[effects.injection]
kind = "lottery"
rate = 1e-4

[observe]
tail_exponent = true
cutoff = true
"""


def strict_loads(text: str):
    def refuse(name):
        raise ValueError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


READY = """
import pathlib, sys
from cascade_theory.sim.gas import runner  # the engine calls its own name
_until = runner.run_gas_until
def _marked(*args, **kwargs):  # gas.run's first call is warm_up's tiny gas: once it returns,
    out = _until(*args, **kwargs)  # the kernel is compiled and the measured run comes next
    pathlib.Path("ready").touch()
    return out
runner.run_gas_until = _marked
"""


def interrupt_after(cli, code: str, wait: float, tmp_path: Path) -> tuple[subprocess.Popen, float]:
    """Run ``code``; ``wait`` seconds after its gas run starts, SIGINT; returns the stop delay.

    The start is the end of the first ``run_gas_until`` call (``gas.warm_up``, which
    compiles; a marker file), not a fixed time: in a fresh environment numba compiles for
    longer than any fixed wait.
    """
    proc = cli.python_popen("-c", READY + code, cwd=tmp_path)
    start = time.monotonic()
    while not (tmp_path / "ready").exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - start < 300, "the gas run never started"
        time.sleep(0.1)
    time.sleep(wait)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    try:
        proc.out, proc.err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    return proc, time.monotonic() - sent


@pytest.mark.slow
def test_cli_simulate_stops_within_seconds_of_sigint(cli, tmp_path):
    """Inside a 130 s kernel stretch (0 to the warm-up end 4e4 tau0), SIGINT stops the run.

    The old kernel would have run to 4e4 tau0 before Python saw the signal.  The
    allowed delay (5 s) covers one chunk on a loaded machine and writing the result.
    """
    scene = tmp_path / "long.toml"
    scene.write_text(LONG_SCENE)
    out = tmp_path / "out"
    args = ["simulate", str(scene), "--json", "--out", str(out)]
    code = f"from cascade_theory.cli import main\nsys.exit(main({args!r}))\n"
    proc, delay = interrupt_after(cli, code, 3.0, tmp_path)
    assert delay < 5.0, f"SIGINT took {delay:.1f} s to stop the gas"
    assert proc.returncode == 130
    assert "Traceback" not in proc.err
    data = strict_loads(proc.out)
    assert data["partial"] is True and "interrupted" in data["partial_reason"]
    assert 0 < data["t_reached"] < 4e4 and data["collisions"] > 0
    assert data["v0"] is None and "sigma_estimate" not in data
    written = list(out.rglob("*.json"))
    assert written and all(strict_loads(p.read_text())["partial"] for p in written)


@pytest.mark.slow
def test_python_run_returns_a_partial_result_that_says_what_it_holds(cli, tmp_path):
    scene = tmp_path / "long.toml"
    scene.write_text(LONG_SCENE)
    script = textwrap.dedent(
        f"""
        import json
        from cascade_theory.sim.run import simulate
        res = simulate({str(scene)!r})
        print(json.dumps(res, allow_nan=False))
        """
    )
    proc, delay = interrupt_after(cli, script, 3.0, tmp_path)
    assert delay < 5.0 and proc.returncode == 0, proc.err
    data = strict_loads(proc.out)
    reason = data["partial_reason"]
    assert data["partial"] is True and reason.startswith("interrupted at t = ")
    assert f"after {data['collisions']} collisions" in reason
    assert 0 < data["t_reached"] < 4e4
    assert "sigma_estimate" in data["reasons"] and "v0" in data["reasons"]


MODELS = {
    "maxwell": PaperModel(2, 0, "0.5"),
    "lam-half-3d": PaperModel(3, "0.5", "0.2"),
    "hard-spheres-1d": PaperModel(1, 1, 0),
    "hard-spheres-2d": PaperModel(2, 1, "0.3"),
    "uniform-r": RandomRestitutionModel(2, 1, UniformLaw(0, "0.8")),
    "binary": SpeciesMixture(2, 1, "0.5", masses=[1, 5], fractions=["0.5", "0.5"], radii=[1, 2]),
}


@pytest.mark.parametrize("name", sorted(MODELS))
def test_chunked_run_is_bit_identical_to_one_call(name):
    """Chunks of 7 events (pausing at every stage of the loop) against one call per stop.

    Each stop is a checkpoint as in a scene (the injection clock restarts there, as
    before the chunking); inside a stop, the pieces must continue the same stream.
    """
    injection = {"kind": "lottery", "rate": 0.02}
    states = []
    for chunk in (10**12, 7):
        s = GasState(400, model=MODELS[name], seed=5)
        for stop in (3.0, 7.0, 12.0):
            run_gas_until(s, stop * s.tau0, injection, 1e300, chunk=chunk)
            assert s.t == stop * s.tau0
        states.append(s)
    whole, pieces = states
    assert whole.collisions > 1000 and whole.acc[gas.ACC_INJECTIONS] > 0
    np.testing.assert_array_equal(whole.x, pieces.x)
    np.testing.assert_array_equal(whole.acc, pieces.acc)


def test_a_paused_call_leaves_a_consistent_gas_before_t_stop():
    """What a KeyboardInterrupt between chunks sees: t advanced, ledger exact."""
    s = GasState(500, model=PaperModel(2, 1, "0.5"), seed=2)
    carry = np.zeros(3)
    args = (*s.classes, s.lam, s.c_lam, s.p, 0.0, 1e9 * s.tau0, 1, 0.01 / s.tau0, 0.0, 1e300)
    k = s.kinetics
    t = kernels.run_kernel(s.x, s.d, *args, s.acc, np.zeros(2), np.zeros(2), k.law_kind, k.law_par,
                 k.masses, k.rate_f, carry, 5000, s.stream)  # fmt: skip
    s.t = t
    assert 0 < t < 1e9 * s.tau0 and carry[kernels.CARRY_PAUSED] == 1.0
    assert s.candidates + s.acc[kernels.ACC_INJECTIONS] == 5000
    assert s.ledger_error() < 1e-12
