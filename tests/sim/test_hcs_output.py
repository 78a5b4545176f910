"""Issue 27 item 4: homogeneous-cooling results on the terminal and as figures; verdicts printed.

CLI behaviour runs in a subprocess, with PYTHONPATH set to this worktree.
"""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

HCS = """[scene]
name = "hcs-small"
engine = "hcs"
d = 3
lam = 0.0
r = 0.5
particles = 20000
seed = 1
duration = 30.0
warmup = 0.25
batches = 5
typical_seconds = 20
"""

CASCADE = """[scene]
name = "cascade-small"
engine = "cascade"
d = 3
lam = 1.0
r = 0.0
lines = 20000
seed = 1
[observe]
tail_exponent = true
"""


def a2_maxwell(d: float, r: float) -> float:
    # Santos, Physica A 321, 442 (2003): the exact a2 of inelastic Maxwell molecules
    return 6 * (1 - r) ** 2 / (4 * d - 7 + 3 * r * (2 - r))


@pytest.fixture(scope="module")
def hcs_run(cli, tmp_path_factory):
    folder = tmp_path_factory.mktemp("hcs")
    scene = folder / "hcs.toml"
    scene.write_text(HCS, encoding="utf-8")
    out = cli.run("simulate", str(scene), "--out", str(folder / "out"), "--figure", "hcs.svg")
    return folder, out


@pytest.mark.slow
def test_hcs_summary_shows_a2_haff_and_tail(hcs_run):
    _, out = hcs_run
    assert out.returncode == 0, out.stderr
    text = out.stdout
    m = re.search(r"a2 = (\S+)  95% CI \[(\S+), (\S+)\]  exact (\S+) \(Maxwell", text)
    assert m, text
    a2, lo, hi, exact = (float(g) for g in m.groups())
    assert abs(exact - a2_maxwell(3, 0.5)) < 1e-4  # 1.5 / 7.25 = 0.206897
    assert lo < a2 < hi and abs(a2 - exact) < 0.1  # 20000 particles: a rough estimate
    assert "Haff law: T = T_a exp(-zeta (t - t_a))" in text  # Eq. (haff) at lam = 0
    zeta = re.search(r"cooling rate zeta = (\S+)  95% CI \[(\S+), (\S+)\]", text)
    assert zeta and float(zeta.group(2)) <= float(zeta.group(1)) <= float(zeta.group(3))
    assert "tail: fits of F(c) ~ exp(-A c^b)" in text
    assert re.search(r"c = 2 \.\. \S+: b = \S+", text)


@pytest.mark.slow
def test_hcs_out_writes_its_figure_and_plot_simulation_redraws_it(cli, hcs_run):
    folder, out = hcs_run
    assert out.returncode == 0, out.stderr
    figure = folder / "out" / "hcs.svg"
    assert figure.stat().st_size > 1000 and "<svg" in figure.read_text(encoding="utf-8")[:500]
    data = json.loads((folder / "out" / "result.json").read_text(encoding="utf-8"))
    assert data["engine"] == "hcs" and "histogram" not in data
    again = cli.run("plot", "simulation", "--result", str(folder / "out" / "result.json"),
                "--out", str(folder / "again.png"))  # fmt: skip
    assert again.returncode == 0, again.stderr
    assert (folder / "again.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_cascade_verdict_on_the_terminal(cli, tmp_path):
    scene = tmp_path / "c.toml"
    scene.write_text(CASCADE, encoding="utf-8")
    text_out = cli.run("simulate", str(scene))
    json_out = cli.run("simulate", str(scene), "--json")
    assert text_out.returncode == 0 and json_out.returncode == 0, text_out.stderr
    verdict = json.loads(json_out.stdout)["verdict"]  # same seed: the same run
    assert f"  verdict: {verdict}" in text_out.stdout.splitlines()
    # the verdict names Eq. (main) at d = 3, lam = 1, r = 0: sigma = 5.23365 (Sec. V)
    assert "5.2337" in verdict
