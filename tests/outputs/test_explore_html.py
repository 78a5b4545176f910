"""Issue 29: the bounds explorer as one self-contained HTML page, and its honest numbers.

References, independent of the code under test: ``ct.sigma`` at 15 digits (recomputed here at
the nodes and at fresh points); the interpolation rebuilt here with scipy (a Lagrange cubic in
lam from ``scipy.interpolate.lagrange``, a not-a-knot ``CubicSpline`` in r), not with the
module's own evaluation; the bounds of Sec. V typed as ``d + 1 + lam`` and ``d + 2 + lam``.
"""

import json
import random
import re
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

import cascade_theory as ct

pytest.importorskip("bokeh")

ROOT = Path(__file__).resolve().parents[2]


class Resources(HTMLParser):
    """Every src/href of the page, and the text of every <script type=application/json>."""

    def __init__(self):
        super().__init__()
        self.links, self.blocks, self.metas, self._in = [], {}, {}, None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.links += [(tag, k, v) for k, v in attrs.items() if k in ("src", "href") and v]
        if tag == "meta" and "name" in attrs:
            self.metas[attrs["name"]] = attrs.get("content")
        if tag == "script" and attrs.get("type") == "application/json":
            self._in = attrs.get("id")
            self.blocks[self._in] = ""

    def handle_endtag(self, tag):
        if tag == "script":
            self._in = None

    def handle_data(self, data):
        if self._in is not None:
            self.blocks[self._in] += data


def parse(path):
    parser = Resources()
    parser.feed(path.read_text(encoding="utf-8"))
    return parser


def page_json(parser):
    return json.loads(parser.blocks["cascade-theory-explore-data"])


def rebuild(data, i, lam, r):
    """The page's method rebuilt with scipy: Lagrange cubic in lam, not-a-knot spline in r."""
    from scipy.interpolate import CubicSpline, lagrange

    lams = np.array(data["lams"])
    k = int(np.clip(np.searchsorted(lams, lam, side="right") - 1, 0, len(lams) - 2))
    first = min(max(k - 1, 0), len(lams) - 4)
    table = np.array(data["sigma"][i])[first : first + 4]
    column = [lagrange(lams[first : first + 4], table[:, j])(lam) for j in range(table.shape[1])]
    return float(CubicSpline(np.array(data["rs"]), column, bc_type="not-a-knot")(r))


# -- fast: a d = 1 page on a small grid (sigma = 2 + lam exactly, so the grid passes) ------
@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return ct.explore_html(tmp_path_factory.mktemp("h") / "e.html", [1], n_r=6, n_lam=4, workers=1)


def test_the_page_loads_nothing_from_the_network(small):
    parser = parse(small)
    external = [x for x in parser.links if re.match(r"\s*(https?:)?//", x[2], re.I)]
    assert external == []
    assert '<script type="text/javascript" src=' not in small.read_text(encoding="utf-8")
    assert small.stat().st_size < 4_000_000  # a few MB at most


def test_the_metadata_states_the_measured_error(small):
    parser = parse(small)
    data = page_json(parser)
    assert float(parser.metas["cascade-theory-max-interpolation-error"]) == pytest.approx(
        data["max_interpolation_error"], rel=1e-3, abs=1e-300
    )
    assert data["midpoints_measured"] == 5 * 4 + 6 * 3 + 5 * 3  # r-, lam-midpoints, centres
    assert data["sigma"][0][-1] == [3.0] * 6  # d = 1: sigma = 2 + lam, lam = 1


def test_without_the_extra_the_cli_exits_2_with_one_line(cli, tmp_path):
    code = (
        "import sys; sys.modules['bokeh'] = None\n"
        "from cascade_theory.cli import main\n"
        f"sys.exit(main(['explore', '--html', {str(tmp_path / 'x.html')!r}, '--d', '1']))\n"
    )
    run = cli.python("-c", code)
    assert run.returncode == 2
    assert run.stderr.strip().splitlines() == [
        'cascade-theory: error: explore --html needs Bokeh: pip install "cascade-theory[web]"'
    ]
    assert not (tmp_path / "x.html").exists()


def test_the_library_names_the_extra_too(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "bokeh", None)
    with pytest.raises(ModuleNotFoundError, match=r'pip install "cascade-theory\[web\]"'):
        ct.explore_html(tmp_path / "x.html", [1], n_r=5, n_lam=4, workers=1)


@pytest.mark.slow
def test_the_cli_writes_the_page(cli, tmp_path):
    out = tmp_path / "sub" / "out.html"
    run = cli.run("explore", "--html", str(out), "--d", "1,2", "--workers", "2", timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == str(out)
    assert page_json(parse(out))["d_labels"] == ["1", "2"]


# -- slow: the default grid at d = 1, 2, 3, 4 ----------------------------------------------
@pytest.fixture(scope="module")
def page(tmp_path_factory):
    return ct.explore_html(tmp_path_factory.mktemp("p") / "explore.html", [1, 2, 3, 4], r="0.9")


@pytest.mark.slow
def test_the_nodes_are_toolkit_values(page):
    data = page_json(parse(page))
    rng = random.Random(29)
    for _ in range(25):
        i, j, k = (rng.randrange(len(data[key])) for key in ("ds", "lams", "rs"))
        want = ct.sigma(data["d_labels"][i], str(data["lams"][j]), repr(data["rs"][k]), digits=15)
        assert data["sigma"][i][j][k] == pytest.approx(float(want), rel=2e-15)


@pytest.mark.slow
def test_the_bounds_in_the_data_are_those_of_sec_v(page):
    data = page_json(parse(page))
    for i, d in enumerate(data["ds"]):
        for j, lam in enumerate(data["lams"]):
            assert data["lower"][i][j] == pytest.approx(d + 1 + lam, abs=1e-15)
            assert data["upper"][i][j] == pytest.approx(d + 2 + lam, abs=1e-15)


@pytest.mark.slow
def test_the_stated_error_is_honest_at_fresh_points(page):
    from cascade_theory.outputs.explore_html import ExploreNodes, interpolate_sigma

    data = page_json(parse(page))
    stated = data["max_interpolation_error"]
    assert stated < 0.5 * 10.0 ** -data["readout_decimals"]  # below the readout's digits
    nodes = ExploreNodes(data["ds"], data["lams"], data["rs"], np.array(data["sigma"]),
                         np.array(data["m2"]), data["kappa"])  # fmt: skip
    rng = random.Random(2929)
    rs, lams = data["rs"], data["lams"]
    points = [(i, rng.uniform(0, 1), rng.uniform(0, rs[-1])) for i in (1, 2, 3) for _ in range(12)]
    # and midpoints the page was not built from: r-midpoints at off-node lam
    points += [(1, 0.93, (a + b) / 2) for a, b in zip(rs[-8:], rs[-7:], strict=False)]
    points += [(2, (lams[0] + lams[1]) / 3, (rs[0] + rs[1]) / 2)]
    worst = 0.0
    for i, lam, r in points:
        mine = rebuild(data, i, lam, r)
        assert interpolate_sigma(nodes, i, lam, r) == pytest.approx(mine, abs=1e-12)
        exact = float(ct.sigma(data["d_labels"][i], repr(lam), repr(r), digits=15))
        worst = max(worst, abs(mine - exact))
    assert worst <= stated


def test_a_grid_too_coarse_for_the_readout_is_refused(tmp_path):
    out = tmp_path / "coarse.html"
    with pytest.raises(ct.ParameterError, match=r"the measured error there is .*5 decimals"):
        ct.explore_html(out, [2], n_r=6, n_lam=4, workers=1)
    assert not out.exists()
