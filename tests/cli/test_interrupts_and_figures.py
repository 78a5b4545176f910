"""Issue 19, the last items, as a new user meets them (CLI behaviour as subprocesses).

Item 6: bins runs and gamma scans stopped by SIGINT give strict-JSON partial results that say
what they hold, and the CLI exits 130.  Item 8: the simulation figure as SVG.  Item 12:
``plot sigma-vs-r --d ... --lam ...``.

The interruptions are real SIGINTs: a small wrapper sends the signal to its own process
(``os.kill``) at a chosen point of the run, so the point is reproducible.
"""

import json
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

BINS_SCENE = """
[scene]
name = "{name}"
engine = "bins"
{method}
d = 1
lam = 1.0
r = 0.0
duration = 2.3

[effects.injection]
kind = "maxwellian"
rate = 0.01
temperature = 900.0

[effects.switch_off]
at = 2.0

[observe]
cutoff = true
snapshots = [2.05, 2.1, 2.15, 2.2, 2.25, 2.3]
"""

SCAN_SCENE = """
[scene]
name = "scan-small"
engine = "gas"
d = 1
lam = 0.0
r = 0.0
particles = 2000
seed = 1
duration = 200.0
warmup = 0.5

[effects.injection]
kind = "lottery"
rate = 0.1

[observe]
cutoff = true

[scan]
rates = [0.1, 0.03, 0.01]
"""

# The wrapper: install one trigger that sends SIGINT to this process, then run the CLI.
WRAPPER = """
import contextlib, os, signal, sys
import cascade_theory.cli as cli
import cascade_theory.cli.common as cli_common
from cascade_theory.sim import bins, gas, run

def sigint():
    os.kill(os.getpid(), signal.SIGINT)

def after(n, real):  # the n-th call of real sends SIGINT first
    calls = [0]
    def wrapped(*a, **k):
        calls[0] += 1
        if calls[0] == n:
            sigint()
        return real(*a, **k)
    return wrapped

mode, n = sys.argv[1], int(sys.argv[2])
if mode == "euler":  # deterministic bins: the n-th Euler step
    bins.BinGrid.change = after(n, bins.BinGrid.change)
elif mode == "snapshot":  # any engine: when the n-th progress report arrives
    def bar(hint):
        def update(done, total):
            if done == n:
                sigint()
        return contextlib.nullcontext(), update
    cli_common.progress_bar = bar
elif mode == "mc":  # Monte Carlo bins: the n-th kernel call
    bins.monte_carlo_step = after(n, bins.monte_carlo_step)
elif mode == "scan-engine":  # inside the gas engine's loop, in the n-th run of the scan
    runs, steps = [0], [0]
    real_run, real_until = gas.run, gas.runner.run_gas_until  # the engine calls its own name
    def counted(*a, **k):
        runs[0] += 1
        return real_run(*a, **k)
    def until(*a, **k):
        steps[0] += runs[0] == n
        if steps[0] == 3:  # the run's warm-up, its first checkpoint, then SIGINT
            sigint()
        return real_until(*a, **k)
    gas.run, gas.runner.run_gas_until = counted, until
elif mode == "scan-setup":  # while the n-th run's scene is being built (outside the engine)
    run.scene_from_dict = after(n, run.scene_from_dict)
sys.exit(cli.main(sys.argv[3:]))
"""


def strict_loads(text):
    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


def interrupted_cli(cli, tmp_path, mode, n, scene_text, *extra):
    scene = tmp_path / "scene.toml"
    scene.write_text(textwrap.dedent(scene_text))
    wrapper = tmp_path / "wrapper.py"
    wrapper.write_text(WRAPPER)
    out_dir = tmp_path / f"out-{mode}-{n}"
    args = ["simulate", str(scene), "--json", "--out", str(out_dir), *extra]
    return out_dir, cli.python(wrapper, mode, n, *args, cwd=tmp_path)


def check_partial(out_dir, proc):
    """Exit 130, one line on stderr, strict JSON on stdout and in result.json; the saved result."""
    assert proc.returncode == 130, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    printed = strict_loads(proc.stdout)
    assert printed["partial"] is True
    saved = strict_loads((out_dir / "result.json").read_text())
    assert saved["partial"] is True
    return saved


# ------------------------------------------------------------ item 6: bins ----
def bins_scene(name="bins-small", method=""):
    return BINS_SCENE.format(name=name, method=method)


@pytest.mark.slow
def test_bins_interrupted_in_the_driven_phase_says_there_is_no_steady_state(cli, tmp_path):
    out_dir, proc = interrupted_cli(cli, tmp_path, "euler", 50, bins_scene())
    res = check_partial(out_dir, proc)
    reason = res["partial_reason"]
    assert "driven phase" in reason and "no steady state" in reason, reason
    assert "steady" not in res and "snapshots" not in res and "cutoff_fit" not in res
    assert 0 < res["t_reached"] < 2.0  # stopped before the switch-off at t = 2
    assert res["steps"] == 49  # the interrupted step is not counted: 49 whole steps
    assert res["mass_error"] < 1e-12  # the state is a whole step (Eq. (be-1d) conserves mass)


@pytest.mark.slow
def test_bins_interrupted_while_cooling_keeps_the_steady_state_and_its_snapshots(cli, tmp_path):
    out_dir, proc = interrupted_cli(cli, tmp_path, "snapshot", 2, bins_scene())
    res = check_partial(out_dir, proc)
    reason = res["partial_reason"]
    assert "2 of 6 cooling snapshots" in reason and "no V(t) fit" in reason, reason
    assert len(res["snapshots"]) == 2 and "cutoff_fit" not in res
    assert 2.0 <= res["t_reached"] < 2.3
    # the steady state is the complete run's: the same integrator up to the switch-off
    from cascade_theory.sim.run import simulate
    from cascade_theory.sim.scene import load_scene

    full = simulate(load_scene(str(tmp_path / "scene.toml")))
    assert full["partial"] is False and "partial_reason" not in full
    assert res["steady"] == full["steady"]
    assert res["snapshots"] == full["snapshots"][:2]


@pytest.mark.slow
def test_bins_monte_carlo_interrupted_and_its_twin_interrupted(cli, tmp_path):
    scene = bins_scene("bins-mc", 'method = "monte-carlo"\neta = 5e-3')
    # 200 checkpoints of 0.01 in the driven phase, then one per snapshot: 2.05, 2.1, (2.15)
    out_dir, proc = interrupted_cli(cli, tmp_path, "mc", 203, scene)
    res = check_partial(out_dir, proc)
    assert "2 of 6 cooling snapshots" in res["partial_reason"], res["partial_reason"]
    assert "no Monte Carlo/deterministic agreement" in res["partial_reason"]
    assert "steady_agreement" not in res and len(res["snapshots"]) == 2
    # SIGINT in the deterministic twin, after the Monte Carlo run has finished
    out_dir, proc = interrupted_cli(cli, tmp_path, "euler", 10, scene)
    res = check_partial(out_dir, proc)
    assert "during the deterministic twin" in res["partial_reason"], res["partial_reason"]
    assert len(res["snapshots"]) == 6 and "cutoff_fit" in res
    assert "steady_agreement" not in res


# ------------------------------------------------------------ item 6: scans ----
@pytest.mark.slow
def test_scan_interrupted_inside_the_engine_keeps_the_completed_rates(cli, tmp_path):
    out_dir, proc = interrupted_cli(cli, tmp_path, "scan-engine", 2, SCAN_SCENE)
    one = check_partial(out_dir, proc)
    assert [row["rate"] for row in one["scan"]] == [0.1]
    assert "rate 2 of 3" in one["partial_reason"] and "left out" in one["partial_reason"]
    assert "no exponent fit" in one["partial_reason"] and "collisions" in one["partial_reason"]
    assert "exponent_fit" not in one and "exponent_fit" in one["reasons"]
    out_dir, proc = interrupted_cli(cli, tmp_path, "scan-engine", 3, SCAN_SCENE)
    two = check_partial(out_dir, proc)
    assert [row["rate"] for row in two["scan"]] == [0.1, 0.03]
    assert "rate 3 of 3" in two["partial_reason"] and "uses those 2 rates" in two["partial_reason"]
    # two points fix the fitted slope: ln(V2/V1) / ln(gamma2/gamma1) (closed form)
    import math

    r1, r2 = two["scan"]
    slope = math.log(r2["V"] / r1["V"]) / math.log(r2["rate"] / r1["rate"])
    assert two["exponent_fit"]["V"] == pytest.approx(slope, rel=1e-9)
    # the seeded first run is the same whether the scan stopped at rate 2 or 3
    keys = ("rate", "v0", "V", "collisions")
    assert {k: one["scan"][0][k] for k in keys} == {k: r1[k] for k in keys}
    assert two["collisions"] == r1["collisions"] + r2["collisions"]  # completed runs only
    # a scan (here the two completed rates) is drawn too, in the format of the path
    from cascade_theory.sim.report import plot_result

    (fig,) = plot_result(two, tmp_path / "scan.svg")
    assert "<svg" in fig.read_text()


@pytest.mark.slow
def test_scan_interrupted_outside_the_engine(cli, tmp_path):
    out_dir, proc = interrupted_cli(cli, tmp_path, "scan-setup", 2, SCAN_SCENE)
    res = check_partial(out_dir, proc)
    assert [row["rate"] for row in res["scan"]] == [0.1]
    assert "rate 2 of 3" in res["partial_reason"], res["partial_reason"]


# ---------------------------------------------- item 8: simulation figure as SVG ----
@pytest.mark.slow
def test_simulation_figure_as_svg(cli, tmp_path):
    scene = tmp_path / "c.toml"
    scene.write_text(
        '[scene]\nname = "c"\nmodel = "cascade"\nd = 3\nlines = 2000\n'
        "[observe]\ndistribution = true\ntail_exponent = true\n"
    )
    out = tmp_path / "run"
    proc = cli.run("simulate", str(scene), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert (out / "distribution.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    target = tmp_path / "figs" / "f.svg"
    proc = cli.run("plot", "simulation", "--result", str(out / "result.json"), "--out", str(target))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == str(target)
    text = target.read_text()
    assert text.lstrip().startswith("<?xml") and "<svg" in text
    proc = cli.run("plot", "simulation", "--result", str(out / "result.json"), "--out", "f.gif")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr and ".svg" in proc.stderr


def test_write_result_writes_the_figure_as_svg(tmp_path):
    from cascade_theory.core.params import ParameterError
    from cascade_theory.sim.report import write_result
    from cascade_theory.sim.run import simulate
    from cascade_theory.sim.scene import scene_from_dict

    res = simulate(
        scene_from_dict(
            {
                "scene": {"engine": "cascade", "d": 3, "lines": 2000},
                "observe": {"distribution": True},
            }
        )
    )
    paths = write_result(res, tmp_path / "a", figure="distribution.svg")
    assert [p.name for p in paths] == ["result.json", "histogram.csv", "distribution.svg"]
    assert "<svg" in paths[-1].read_text()
    with pytest.raises(ParameterError, match="figure"):
        write_result(res, tmp_path / "b", figure="distribution.gif")
    assert not (tmp_path / "b").exists()  # refused before anything is written


@pytest.mark.slow
def test_bins_figures_as_svg(tmp_path):
    from cascade_theory.sim.report import plot_result
    from cascade_theory.sim.run import simulate
    from cascade_theory.sim.scene import load_scene

    scene = tmp_path / "b.toml"
    scene.write_text(textwrap.dedent(bins_scene()))
    res = simulate(load_scene(str(scene)))
    paths = plot_result(res, tmp_path / "cool.svg")
    assert [p.name for p in paths] == ["cool-snapshots.svg", "cool-collapse.svg", "cool-vt.svg"]
    assert all("<svg" in p.read_text() for p in paths)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("plot", "simulation"), "--result"),
        (("plot", "simulation", "--result", "/nonexistent/result.json"), "cannot read"),
        (("plot", "phi", "--result", "x.json"), "--result applies to simulation"),
        # issue 19 item 8's command: options without a figure name listed the figures, exit 0
        (("plot", "--out", "/nonexistent/dir/f.png"), "needs a figure name"),
    ],
)
def test_plot_simulation_refusals_are_one_line(cli, tmp_path, args, needle):
    proc = cli.run(*args, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr and needle in lines[0], lines
    assert list(tmp_path.iterdir()) == []  # nothing written


@pytest.mark.slow
def test_plot_simulation_of_a_result_without_figure_data_says_why(cli, tmp_path):
    # the quick scene measures the exponent only (no distribution): nothing to draw
    proc = cli.run("simulate", "cascade-3d-hard-spheres-quick", "--out", str(tmp_path / "q"))
    assert proc.returncode == 0, proc.stderr
    result = tmp_path / "q" / "result.json"
    proc = cli.run("plot", "simulation", "--result", str(result), "--out", str(tmp_path / "f.svg"))
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    (line,) = proc.stderr.strip().splitlines()
    assert "without figure data" in line and "observe.distribution" in line, line
    assert not (tmp_path / "f.svg").exists()


# -------------------------------------------- item 12: plot sigma-vs-r --d --lam ----
@pytest.mark.slow
def test_plot_sigma_vs_r_takes_d_and_lam_lists(cli, tmp_path):
    # text as <text> elements (not paths), so the legend can be read from the SVG
    rc = tmp_path / "mpl"
    rc.mkdir()
    (rc / "matplotlibrc").write_text("svg.fonttype: none\n")
    target = tmp_path / "s.svg"
    args = ("plot", "sigma-vs-r", "--d", "2,1.5", "--lam", "0.5", "--out", str(target))
    proc = cli.run(*args, env={"MPLCONFIGDIR": str(rc)})
    assert proc.returncode == 0, proc.stderr
    text = target.read_text()
    # one curve per (d, lam): d = 2 and d = 3/2, each with lam = 1/2; not the defaults
    assert "d = 2, lam = 1/2" in text and "d = 3/2, lam = 1/2" in text
    assert "hard spheres" not in text and "Maxwell" not in text


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("plot", "sigma-vs-r", "--d", "2,0.5"), "d = 0.5"),
        (("plot", "sigma-vs-r", "--lam", "1,abc"), "lam"),
        (("plot", "phi", "--d", "2"), "apply to sigma-vs-r"),
    ],
)
def test_plot_sigma_vs_r_refusals_are_one_line(cli, tmp_path, args, needle):
    proc = cli.run(*args, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr and needle in lines[0], lines
    assert list(tmp_path.iterdir()) == []  # refused before drawing


# ------------------------------------- simulate: --figure, the printed reason ----
@pytest.mark.slow
def test_simulate_figure_option_names_the_file_and_its_type(cli, tmp_path):
    scene = tmp_path / "c.toml"
    scene.write_text(
        '[scene]\nname = "c"\nmodel = "cascade"\nd = 3\nlines = 2000\n'
        "[observe]\ndistribution = true\ntail_exponent = true\n"
    )
    out = tmp_path / "out"
    proc = cli.run("simulate", str(scene), "--out", str(out), "--figure", "tail.svg")
    assert proc.returncode == 0, proc.stderr
    assert (out / "tail.svg").read_text().lstrip().startswith("<?xml")
    assert not (out / "distribution.png").exists()


def test_simulate_bad_figure_name_is_refused_before_the_run(cli, tmp_path):
    out = tmp_path / "never"
    proc = cli.run(
        "simulate", "cascade-3d-hard-spheres-quick", "--out", str(out), "--figure", "f.gif"
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "figure = f.gif" in proc.stderr
    assert not out.exists()  # nothing ran, nothing written


def test_interrupted_bins_run_prints_the_engine_reason_not_a_generic_one(cli, tmp_path):
    # The engine's partial_reason (what the partial result holds) must reach stdout unchanged.
    out_dir, proc = interrupted_cli(cli, tmp_path, "euler", 50, bins_scene())
    saved = check_partial(out_dir, proc)
    printed = strict_loads(proc.stdout)
    assert printed["partial_reason"] == saved["partial_reason"]
    assert "steady" in printed["partial_reason"]
