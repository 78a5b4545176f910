"""Jupyter displays, DataFrames and the widget explorer (issue 17), without a notebook frontend."""

import base64
import io
import re
import subprocess
import sys
from fractions import Fraction
from html.parser import HTMLParser

import mpmath
import numpy as np
import pytest

from cascade_theory.claims import Claim, Status, Verdict
from cascade_theory.claims.base import Ledger
from cascade_theory.core.params import ParameterError
from cascade_theory.driven.exponent import sigma, sigma_enclosure
from cascade_theory.driven.sweep import grid_points, sweep_sigma
from cascade_theory.outputs import notebook as nb
from cascade_theory.outputs.tables import Table, kappa_table, render, sigma_table

pd = pytest.importorskip("pandas")

# sigma(2, 1, 0) by the angular quadrature of Eq. (root) (mu = sin^2 theta, mpmath.quad and
# findroot at 75 digits), independent of the 2F1 form: README ref. (a)
SIGMA_2_1_0 = "4.1492191666194199703118714845662268707949353027954"
# sigma(3, 1, 0), the same angular quadrature (tests/outputs/test_explore.py, explore.py doctest)
SIGMA_3_1_0 = 5.23365261443688

VOID = {"img", "br", "hr", "meta", "input", "col", "wbr"}


class Strict(HTMLParser):
    """Well-formedness: every tag closed in order; collects the text and the img sources."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.text, self.images, self.tags = [], [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        if tag == "img":
            self.images.append(dict(attrs)["src"])
        if tag not in VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        assert self.stack, f"</{tag}> closes nothing"
        assert self.stack[-1] == tag, f"</{tag}> closes <{self.stack[-1]}>"
        self.stack.pop()

    def handle_data(self, data):
        self.text.append(data)


def parse(text: str) -> Strict:
    parser = Strict()
    parser.feed(text)
    parser.close()
    assert parser.stack == [], f"unclosed tags {parser.stack}"
    return parser


def cells(text: str) -> list[str]:
    """The text of every <td>, in order."""
    return [html_unescape(c) for c in re.findall(r"<td[^>]*>(.*?)</td>", text)]


def html_unescape(s):
    import html

    return html.unescape(re.sub(r"<[^>]+>", "", s))


def test_strict_parser_has_power():
    with pytest.raises(AssertionError):
        parse("<div><table></div></table>")
    with pytest.raises(AssertionError):
        parse("<div><p>open")


@pytest.fixture(scope="module")
def table():
    return sigma_table([2, 3], [1], ["0", "0.5"], digits=12, workers=1)


# ---------------------------------------------------------------- tables ----
def test_table_html(table):
    text = table._repr_html_()
    p = parse(text)
    assert p.tags.count("tr") == 1 + len(table.rows)  # header + one row per grid point
    got = cells(text)
    assert got[:4] == ["2", "1", "0", mpmath.nstr(mpmath.mpf(SIGMA_2_1_0), 12)]
    assert "Tail exponent" in "".join(p.text)  # the caption
    assert table.method in "".join(p.text)


def test_table_html_escapes():
    t = Table("t", "a < b & c", "m <x>", ("$n$",), ("<n>",), (("<b>1</b>",), ("{x & y}",)))
    p = parse(t._repr_html_())
    assert "b" not in p.tags  # the cell's markup is text, not a tag
    assert cells(t._repr_html_()) == ["<b>1</b>", "x & y"]
    assert "a < b & c" in "".join(p.text)


def test_certified_table_html_has_bounds():
    t = sigma_table([2], [1], ["0"], digits=10, certified=True, workers=1)
    row = cells(t._repr_html_())
    lower, upper = mpmath.mpf(row[4]), mpmath.mpf(row[5])
    with mpmath.workdps(60):
        assert lower <= mpmath.mpf(SIGMA_2_1_0) <= upper


def latex_well_formed(text: str, n_columns: int) -> None:
    """What the table path checks without a compiler, and environment/brace balance."""
    body = "\n".join(line for line in text.splitlines() if not line.startswith("%"))
    envs = re.findall(r"\\(begin|end)\{(\w+)\}", body)
    stack = []
    for kind, env in envs:
        if kind == "begin":
            stack.append(env)
        else:
            assert stack.pop() == env
    assert stack == []
    depth = 0
    for ch in body.replace("\\{", "").replace("\\}", ""):
        depth += {"{": 1, "}": -1}.get(ch, 0)
        assert depth >= 0
    assert depth == 0
    rows = body.split("\\midrule")[1].split("\\bottomrule")[0].strip().splitlines()
    assert all(row.count("&") == n_columns - 1 and row.endswith("\\\\") for row in rows)
    assert "S[table-format=" in body and "\\toprule" in body


def test_table_latex_is_the_publication_latex(table):
    text = table._repr_latex_()
    assert text == render(table, "latex")
    latex_well_formed(text, 4)
    assert any("booktabs" in c and "siunitx" in c for c in text.splitlines() if c[:1] == "%")
    assert mpmath.nstr(mpmath.mpf(SIGMA_2_1_0), 12) in text


def test_latex_check_has_power():
    with pytest.raises(AssertionError):
        latex_well_formed(
            render(Table("t", "c", "m", ("a", "b"), ("a", "b"), (("1", "2"),)), "latex"), 3
        )


def test_table_to_pandas_round_trips_through_csv(table):
    df = table.to_pandas()
    # pandas' own CSV reader on the table's CSV: an independent route to the same frame
    ref = pd.read_csv(io.StringIO(render(table, "csv")), comment="#")
    pd.testing.assert_frame_equal(df, ref.astype("float64"))  # read_csv makes d, lam, r int64
    assert list(df.dtypes) == [np.dtype("float64")] * 4
    assert df.attrs["name"] == "sigma" and df.attrs["method"] == table.method
    assert df.loc[0, "sigma"] == pytest.approx(float(SIGMA_2_1_0), abs=1e-11)
    exact = table.to_pandas(exact=True)
    assert [tuple(r) for r in exact.itertuples(index=False)] == list(table.rows)
    assert all(dt.kind == "O" for dt in exact.dtypes)


def test_to_pandas_exact_parameters_and_text_cells():
    t = kappa_table([1, 3], [1], digits=8)
    df = t.to_pandas()
    assert np.isnan(df.loc[0, "kappa"])  # "{diverges}" at d = 1
    # (6 - sigma)/(1 - r) at 1 - r = 1e-12 for d = 3, lam = 1: 2.000000000 (kappa_table doctest)
    assert df.loc[1, "kappa"] == pytest.approx(2.0, abs=1e-7)
    assert t.to_pandas(exact=True).loc[0, "kappa"] == "diverges"
    third = Table("t", "c", "m", ("r",), ("r",), (("1/3",),))
    assert third.to_pandas().loc[0, "r"] == 1 / 3


def test_certified_table_to_pandas():
    t = sigma_table([2], [1], ["0"], digits=10, certified=True, workers=1)
    df = t.to_pandas()
    assert list(df.columns) == ["d", "lam", "r", "sigma", "lower", "upper"]
    ref = pd.read_csv(io.StringIO(render(t, "csv")), comment="#")
    pd.testing.assert_frame_equal(df, ref.astype("float64"))
    assert df.loc[0, "lower"] <= float(SIGMA_2_1_0) <= df.loc[0, "upper"]


def test_sweep_to_pandas():
    rows = sweep_sigma(grid_points([2, 3], [1], [0]), digits=12, certified=True, workers=1)
    df = nb.sweep_to_pandas(rows)
    assert list(df.columns) == ["d", "lam", "r", "sigma", "certified", "lower", "upper"]
    assert df["sigma"].tolist() == pytest.approx([float(SIGMA_2_1_0), SIGMA_3_1_0], abs=1e-11)
    exact = nb.sweep_to_pandas(rows, exact=True)
    assert exact.to_dict("records") == rows


# ------------------------------------------------------------- enclosure ----
def exact_fraction(x: mpmath.mpf) -> Fraction:
    man, exp = x.man_exp
    return Fraction(int(man)) * Fraction(2) ** int(exp)


def test_enclosure_html_and_latex():
    enc = sigma_enclosure(2, 1, 0, digits=20)
    text = nb.enclosure_html(enc)
    parse(text)
    interval = cells(text)[1]
    lo, hi = (Fraction(x) for x in interval.strip("[]").split(", "))
    ref = Fraction(SIGMA_2_1_0)
    assert lo <= ref <= hi and hi - lo < Fraction(1, 10**18)
    # printed ends rounded outward: they still enclose the proved interval
    assert lo <= exact_fraction(enc.lower) and exact_fraction(enc.upper) <= hi
    assert enc.method in text
    latex = nb.enclosure_latex(enc)
    m = re.fullmatch(r"\$\\sigma \\in \[([0-9.]+), ([0-9.]+)\]\$", latex)
    assert m and (Fraction(m[1]), Fraction(m[2])) == (lo, hi)


def test_enclosure_one_dimension_is_exact():
    # Eq. (sigma-1d): sigma = 2 + lam in d = 1, an exact enclosure
    assert nb.enclosure_latex(sigma_enclosure(1, "1/2", 0, digits=8)) == "$\\sigma \\in [2.5, 2.5]$"


# ---------------------------------------------------------------- claims ----
def synthetic_claims():
    a = Claim(
        "a<1>",
        "V",
        "s < 2 & s > 1",
        "4.15",
        "4.149",
        Verdict(Status.AGREES, "", ("r1",)),
        "quadrature",
        "ok",
    )
    b = Claim(
        "b",
        "VII",
        "phi(0) = 1",
        None,
        "0.98",
        Verdict(Status.DISAGREES, "off", ("r2", "r3")),
        "series",
        "wrong by 2%",
    )
    return Ledger([a, b])


def test_claim_html():
    a = synthetic_claims()[0]
    text = a._repr_html_()
    p = parse(text)
    got = cells(text)
    assert got[1::2] == ["agrees", "s < 2 & s > 1", "4.15", "4.149", "quadrature", "ok", "r1"]
    assert "a<1>" in "".join(p.text)


def test_ledger_html_and_pandas():
    ledger = synthetic_claims()
    text = ledger._repr_html_()
    p = parse(text)
    assert "2 claims: 1 agrees, 1 disagrees" in "".join(p.text)
    assert p.tags.count("tr") == 3
    df = ledger.to_pandas()
    assert len(df) == 2 and all(dt.kind == "O" for dt in df.dtypes)
    for record, c in zip(df.to_dict("records"), ledger, strict=True):
        assert {k: v for k, v in record.items() if k != "rules"} == c.as_dict()
        assert record["rules"] == ", ".join(c.verdict.rules)
    assert df.loc[1, "seed_value"] is None
    assert df.loc[1, "rules"] == "r2, r3"


def test_check_all_returns_a_ledger(ledger):
    assert isinstance(ledger, Ledger)
    parse(ledger._repr_html_())
    df = ledger.to_pandas()
    assert df["id"].tolist() == [c.id for c in ledger]
    assert df["status"].tolist() == [str(c.status) for c in ledger]


# ------------------------------------------------------------ simulations ----
@pytest.fixture(scope="module")
def sim():
    from cascade_theory.sim.run import simulate
    from cascade_theory.sim.scene import load_scene, scene_from_dict

    data = load_scene("cascade-3d-hard-spheres-quick").as_dict()
    data["observe"]["distribution"] = True
    scene = scene_from_dict(data)
    return scene, simulate(scene)


def test_scene_html(sim):
    scene, _ = sim
    text = nb.scene_html(scene)
    parse(text)
    got = cells(text)
    for key, value in scene.as_dict()["scene"].items():
        assert got[got.index(key) + 1] == str(value)


def test_sim_result_html_with_figure(sim):
    _, res = sim
    text = nb.sim_result_html(res)
    p = parse(text)
    assert len(p.images) == 1
    png = base64.b64decode(p.images[0].split(",", 1)[1])
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    got = cells(text)
    assert float(got[got.index("sigma_theory") + 1]) == pytest.approx(SIGMA_3_1_0, abs=1e-5)
    assert "theory inside the interval: yes" in "".join(p.text)  # as simulate's doctest finds
    assert nb.sim_figure_png({**res, "histogram": None}) is None


def test_sim_result_html_says_no_when_theory_is_outside():
    res = {
        "scene": {"scene": {"name": "s"}},
        "sigma_estimate": 5.0,
        "sigma_ci": [4.9, 5.1],
        "sigma_theory": 5.2336,
        "partial": True,
    }
    p = parse(nb.sim_result_html(res))
    assert "theory inside the interval: no" in "".join(p.text)
    assert "partial" in "".join(p.text)


def test_sim_result_to_pandas(sim):
    _, res = sim
    summary = nb.sim_result_to_pandas(res)
    assert summary.dtypes["value"] == np.dtype("float64")
    for key in ("events", "sigma_estimate", "sigma_theory", "wall_seconds"):
        assert summary.loc[key, "value"] == res[key]
    assert (summary.loc["sigma_ci_low", "value"], summary.loc["sigma_ci_high", "value"]) == tuple(
        res["sigma_ci"]
    )
    hist = nb.sim_result_to_pandas(res, "histogram")
    assert [*hist["v_low"].tolist(), hist["v_high"].iloc[-1]] == res["histogram"]["edges"]
    assert hist["count"].tolist() == res["histogram"]["counts"]
    assert hist["count"].dtype == np.dtype("float64")  # summed line weights
    batches = nb.sim_result_to_pandas(res, "per_batch")
    assert batches["sigma"].tolist() == res["per_batch"]
    ints = nb.sim_result_to_pandas({"histogram": {"edges": [1.0, 2.0], "counts": [7]}}, "histogram")
    assert ints["count"].dtype == np.dtype("int64")
    with pytest.raises(ParameterError, match="what"):
        nb.sim_result_to_pandas(res, "nothing")


# --------------------------------------------------------- widget explorer ----
@pytest.fixture(scope="module")
def widget():
    pytest.importorskip("ipywidgets")
    from cascade_theory.outputs.explore_widgets import WidgetExplorer

    return WidgetExplorer(3, 1, 0.5)


def test_widget_update_draws_the_panels(widget):
    before = widget.image.value
    widget.sliders["d"].value = 2.0
    widget.sliders["lam"].value = 0.0
    widget.sliders["r"].value = 0.9
    assert widget.values == (2.0, 0.0, 0.9)
    assert widget.image.value != before and widget.image.value[:8] == b"\x89PNG\r\n\x1a\n"
    xs, ys = widget.panels.curve.get_data()
    for k in (0, 40, 79):  # the plotted sigma(r) against the exponent module
        assert abs(ys[k] - float(sigma(2, 0, float(xs[k]), digits=15))) < 1e-10
    assert mpmath.nstr(sigma(2, 0, 0.9, digits=12), 12) in widget.panels.readout.get_text()
    assert widget.update()[:8] == b"\x89PNG\r\n\x1a\n"


def test_widget_point_and_band(widget):
    widget.sliders["d"].value = 3.0
    widget.sliders["lam"].value = 1.0
    widget.sliders["r"].value = 0.0
    assert float(widget.current_sigma) == pytest.approx(SIGMA_3_1_0, abs=1e-11)
    px, py = widget.panels.point.get_data()
    assert px[0] == 0.0 and py[0] == pytest.approx(SIGMA_3_1_0, abs=1e-11)
    assert all(5 <= y <= 6 for y in widget.panels.curve.get_data()[1])  # d+1+lam, d+2+lam


def test_widget_refuses_out_of_range():
    pytest.importorskip("ipywidgets")
    from cascade_theory.outputs.explore_widgets import WidgetExplorer

    with pytest.raises(ParameterError, match="r = 1"):
        WidgetExplorer(3, 1, 1)


# ------------------------------------------------------------ optional deps ----
def test_core_import_never_loads_pandas_or_ipywidgets():
    code = (
        "import sys, cascade_theory, cascade_theory.outputs.notebook, "
        "cascade_theory.outputs.tables, "
        "cascade_theory.claims, cascade_theory.outputs.explore_widgets\n"
        "bad = [m for m in ('pandas', 'ipywidgets') if m in sys.modules]\n"
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_missing_pandas_names_the_extra(monkeypatch, table):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    with pytest.raises(ImportError, match=re.escape('pip install ".[notebook]"')):
        table.to_pandas()


def test_enclosure_displays_itself_in_jupyter():
    # IPython calls these methods; they must give the renderers' output
    enc = sigma_enclosure(3, 1, 0, digits=12)
    assert enc._repr_html_() == nb.enclosure_html(enc)
    assert enc._repr_latex_() == nb.enclosure_latex(enc)


def test_scene_displays_itself_in_jupyter():
    from cascade_theory.sim.scene import load_scene

    scene = load_scene("cascade-3d-hard-spheres-quick")
    assert scene._repr_html_() == nb.scene_html(scene)
