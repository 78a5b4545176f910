import contextlib
import io
import os
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import flint
import mpmath
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default", max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile("default")


@pytest.fixture(autouse=True)
def _reset_precision():
    """Every test starts and ends at mpmath's and python-flint's defaults."""
    mpmath.mp.dps = 15
    flint.ctx.default()
    yield
    assert mpmath.mp.dps == 15, "a routine leaked mpmath precision"
    assert flint.ctx.prec == 53, "a routine leaked python-flint precision"
    mpmath.mp.dps = 15
    flint.ctx.default()


ROOT = Path(__file__).resolve().parents[1]


class CLI:
    """``cascade-theory`` as a user meets it: in a subprocess, or in this process.

    ``run(*args)`` is ``python -m cascade_theory ARGS`` in a subprocess (the code under
    test on ``PYTHONPATH``, the repository as the working directory unless ``cwd`` says
    otherwise); it returns the ``CompletedProcess`` (``returncode``, ``stdout``,
    ``stderr``) with the wall time in ``seconds``.  ``env`` entries are added to the
    environment, and an entry ``None`` removes that variable.  ``popen(*args)`` starts
    the same command and returns the ``Popen`` (for signals); ``python(*argv)`` and
    ``python_popen(*argv)`` do the same for this interpreter on a script or ``-c`` code;
    ``call(*args)`` runs ``main(args)`` in this process (``returncode``, ``stdout``,
    ``stderr``).
    """

    root = ROOT

    def environ(self, env=None):
        full = {**os.environ, "PYTHONPATH": str(ROOT)}
        for key, value in (env or {}).items():
            if value is None:
                full.pop(key, None)
            else:
                full[key] = value
        return full

    def python(self, *argv, stdin=None, env=None, cwd=None, timeout=600, text=True):
        start = time.perf_counter()
        out = subprocess.run(
            [sys.executable, *map(str, argv)],
            input=stdin,
            capture_output=True,
            text=text,
            timeout=timeout,
            env=self.environ(env),
            cwd=cwd or ROOT,
        )
        out.seconds = time.perf_counter() - start
        return out

    def run(self, *args, stdin=None, env=None, cwd=None, timeout=600, text=True):
        return self.python(
            "-m", "cascade_theory", *args, stdin=stdin, env=env, cwd=cwd, timeout=timeout, text=text
        )

    def popen(self, *args, env=None, cwd=None, **kwargs):
        return self.python_popen("-m", "cascade_theory", *args, env=env, cwd=cwd, **kwargs)

    def python_popen(self, *argv, env=None, cwd=None, **kwargs):
        return subprocess.Popen(
            [sys.executable, *map(str, argv)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=self.environ(env),
            cwd=cwd or ROOT,
            **kwargs,
        )

    @staticmethod
    def wait_cpu(proc, seconds, timeout=300):
        """Wait until ``proc`` and its live children have used ``seconds`` of CPU time.

        A wall-clock wait would measure the machine's load as well: under CI's load a child
        may not yet have imported the package after 8 s, so a test that must interrupt a run
        in progress waits for the run's CPU (user + system, read from /proc) instead.
        """
        tick = os.sysconf("SC_CLK_TCK")

        def cpu(pid):
            try:
                stat = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
                kids = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
            except (FileNotFoundError, ProcessLookupError):
                return 0.0
            return (int(stat[11]) + int(stat[12])) / tick + sum(cpu(int(k)) for k in kids)

        start = time.monotonic()
        while cpu(proc.pid) < seconds:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() - start < timeout, f"the child used < {seconds} s of CPU"
            time.sleep(0.1)

    def call(self, *args):
        from cascade_theory.cli import main

        stdout, stderr = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            try:
                code = main([str(a) for a in args])
            except SystemExit as stop:
                code = stop.code
        return SimpleNamespace(returncode=code, stdout=stdout.getvalue(), stderr=stderr.getvalue())


@pytest.fixture(scope="session")
def cli():
    """The one way the tests run the command line (see :class:`CLI`)."""
    return CLI()


@pytest.fixture(scope="session")
def ledger():
    """The claims ledger, checked once per test session (it takes several seconds)."""
    from cascade_theory.claims import check_all

    claims = check_all()
    mpmath.mp.dps = 15
    flint.ctx.default()
    return claims


# Doctests (the package's, docs/tutorial.md) that took over about 3 s in a fast-tier run:
# the full suite runs them, the fast tier leaves them out (a docstring has no marker).
SLOW_DOCTESTS = {
    "cascade_theory.driven.corrections.correction_roots",
    "cascade_theory.driven.corrections.window_exponents",
    "cascade_theory.cost.bench.bench_sim",
    "cascade_theory.cost.bench.bench_sweep",
    "cascade_theory.cooling.cutoff_d.log_slope",
    "cascade_theory.cooling.cutoff_d.phi_d",
    "cascade_theory.collision.restitution.ViscoelasticModel",
    "cascade_theory.outputs.plots_cooling.plot_phi_d_vs_phi1",
    "cascade_theory.sim.cascade.local_slopes",
    "cascade_theory.sim.hcs.run",
    "cascade_theory.sim.report.plot_result",
    "cascade_theory.sim.report.write_result",
    "cascade_theory.sim.run.sigma_theory",
    "cascade_theory.sim.run.simulate_ensemble",
    "api.md",  # docs/api.md: every public docstring's examples, one doctest
    "tutorial.md",  # docs/tutorial.md, a physicist's session run as one doctest
}


@pytest.hookimpl(tryfirst=True)  # before `-m` deselects: the ledger's tests count as slow
def pytest_collection_modifyitems(config, items):
    """Mark the ledger's tests and the slow doctests slow; keep shared fixtures computed once.

    Every test that uses the session's ``ledger`` (which checks every claim, tens of
    seconds) is marked ``slow``, so the fast tier (``-m "not slow"``) leaves it out. Under
    ``--dist loadgroup`` the ledger's tests run on one worker, and the tests of a module
    with a module-scoped fixture stay on one worker together; all others are spread test
    by test.
    """
    xdist = config.pluginmanager.hasplugin("xdist")
    for item in items:
        if isinstance(item, pytest.DoctestItem) and item.name in SLOW_DOCTESTS:
            item.add_marker(pytest.mark.slow)
        defs = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
        # the suite's own fixtures (pytest's and plugins' have an empty baseid)
        scopes = {name: fd[-1].scope for name, fd in defs.items() if fd and fd[-1].baseid}
        scopes.pop("cli", None)  # a stateless runner: no reason to keep its tests together
        if "ledger" in scopes:
            item.add_marker(pytest.mark.slow)
            if xdist:
                item.add_marker(pytest.mark.xdist_group("ledger"))
        elif xdist and any(scope != "function" for scope in scopes.values()):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
