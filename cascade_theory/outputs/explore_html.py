"""The bounds explorer as one self-contained HTML page (Bokeh, inline resources, no network).

``cascade-theory explore --html FILE --d 1,2,3,4`` (or :func:`explore_html`) writes a page
with a choice of ``d``, sliders for ``lam`` (0 to 1) and ``r`` (0 to 0.999), the curve
sigma(r) inside the Sec. V band ``d + 1 + lam <= sigma <= d + 2 + lam``, the quasi-elastic
line ``d + 2 + lam - kappa (1 - r)``, and M_1, M_2 and M_s(mu): ``M_1 >= 0`` and ``M_2 <= 0``
for every mu, so the root ``s = sigma - d - lam`` of Eq. (root) lies in ``[1, 2]``.

The page computes nothing of its own precision: sigma comes from nodes computed by
:func:`~cascade_theory.driven.exponent.sigma` at 15 digits on a grid in ``(lam, r)`` for each
``d`` (``r`` cosine-spaced, denser at both ends), interpolated in the page by a 4-point
Lagrange cubic in ``lam`` and a not-a-knot cubic spline in ``r`` (second derivatives
precomputed here).  The interpolation's largest error is measured against the toolkit at
every midpoint between nodes, in ``r``, in ``lam`` and at the cell centres
(:func:`explore_nodes`), and the page states it (a ``<meta>`` tag, a JSON block and the
readout).  The readout shows :data:`READOUT_DECIMALS` decimals; the build refuses a grid
whose measured error is not below half a unit of the last one.  M_s(mu) is a closed form
(Eq. (sp)) evaluated in the page in double precision; it is drawn, not read out.

Bokeh is an optional extra (``pip install "cascade-theory[web]"``); without it
:func:`explore_html` raises :class:`ModuleNotFoundError` naming the extra.
"""

from __future__ import annotations

import itertools
import json
import math
import time
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

import numpy as np

from ..core.params import ParameterError, exact
from .explore import D_RANGE, LAM_RANGE, R_RANGE, check_value

__all__ = [
    "DATA_ID",
    "READOUT_DECIMALS",
    "WEB_EXTRA",
    "ExploreNodes",
    "explore_html",
    "explore_nodes",
    "interpolate_sigma",
    "lagrange_weights",
    "r_grid",
]

READOUT_DECIMALS = 5  # sigma shown to 5 decimals: 6 significant digits for d < 8
DATA_ID = "cascade-theory-explore-data"  # the id of the page's JSON block
WEB_EXTRA = 'explore --html needs Bokeh: pip install "cascade-theory[web]"'


def r_grid(n: int, r_max: float = R_RANGE[1]) -> list[Fraction]:
    """``n`` nodes in ``[0, r_max]``, cosine-spaced (denser at both ends), exact to 1e-6.

    Examples
    --------
    >>> [float(x) for x in r_grid(5, 0.999)]
    [0.0, 0.146300553, 0.4995, 0.852699447, 0.999]
    """
    if n < 4:
        raise ParameterError("n_r", n, "an integer >= 4")
    top = Fraction(r_max).limit_denominator(10**6)
    xs = [(1 - math.cos(math.pi * k / (n - 1))) / 2 for k in range(n)]
    return [Fraction(round(x * 10**6), 10**6) * top for x in xs]


def lagrange_weights(nodes, x: float) -> tuple[int, list[float]]:
    """The first index and the weights of the 4-point Lagrange cubic at ``x`` (as the page).

    Examples
    --------
    >>> lagrange_weights([0, 0.25, 0.5, 0.75, 1], 0.375)  # the midpoint of 0.25 and 0.5
    (0, [-0.0625, 0.5625, 0.5625, -0.0625])
    """
    xs = [float(v) for v in nodes]
    i = 0
    while i + 1 < len(xs) - 1 and xs[i + 1] <= x:
        i += 1  # the interval [xs[i], xs[i+1]] holding x
    first = min(max(i - 1, 0), len(xs) - 4)
    weights = []
    for j in range(first, first + 4):
        w = 1.0
        for k in range(first, first + 4):
            if k != j:
                w *= (x - xs[k]) / (xs[j] - xs[k])
        weights.append(w)
    return first, weights


@dataclass
class ExploreNodes:
    """Toolkit values on the page's grid, the spline data, and the measured error.

    Attributes
    ----------
    ds, lams, rs : list
        The grid (exact values); ``sigma[i][j][k]`` is sigma at ``(ds[i], lams[j], rs[k])``.
    sigma, m2 : numpy.ndarray
        Node values (15-digit toolkit values as doubles) and the not-a-knot spline's second
        derivatives in ``r``, shape ``(len(ds), len(lams), len(rs))``.
    kappa : list
        ``kappa(d, lam)`` at the lam nodes (``None`` at ``d = 1``, where it diverges).
    errors : dict
        Largest ``|interpolated - toolkit|`` at the midpoints, by kind (``"r"``, ``"lam"``,
        ``"centre"``) and by ``d``; ``max_error`` is the largest of all.
    """

    ds: list
    lams: list
    rs: list
    sigma: np.ndarray
    m2: np.ndarray
    kappa: list
    errors: dict = field(default_factory=dict)
    max_error: float = math.nan
    kappa_max_error: float = math.nan
    probes: int = 0
    seconds: float = 0.0


def _second_derivatives(rs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """The not-a-knot cubic spline's second derivatives at the nodes, along the last axis."""
    from scipy.interpolate import CubicSpline

    c = CubicSpline(rs, ys, axis=-1, bc_type="not-a-knot").c  # shape (4, ..., n - 1)
    c = np.moveaxis(c, 1, -1) if ys.ndim > 1 else c
    h = rs[-1] - rs[-2]
    last = 6 * c[0][..., -1:] * h + 2 * c[1][..., -1:]
    return np.concatenate([2 * c[1], last], axis=-1)


def _spline(rs: np.ndarray, ys: np.ndarray, m2: np.ndarray, x: float) -> float:
    """The cubic with node values ``ys`` and second derivatives ``m2`` at ``x`` (as the page)."""
    k = int(np.clip(np.searchsorted(rs, x, side="right") - 1, 0, len(rs) - 2))
    h = rs[k + 1] - rs[k]
    a, b = rs[k + 1] - x, x - rs[k]
    return float(
        m2[k] * a**3 / (6 * h)
        + m2[k + 1] * b**3 / (6 * h)
        + (ys[k] / h - m2[k] * h / 6) * a
        + (ys[k + 1] / h - m2[k + 1] * h / 6) * b
    )


def interpolate_sigma(nodes: ExploreNodes, d_index: int, lam: float, r: float) -> float:
    """Sigma at ``(ds[d_index], lam, r)`` interpolated exactly as the page does.

    Examples
    --------
    >>> nodes = explore_nodes([2], n_r=9, n_lam=4, workers=1)
    >>> abs(interpolate_sigma(nodes, 0, 1.0, 0.0) - 4.14921916661942) < 1e-12  # a node
    True
    """
    first, w = lagrange_weights(nodes.lams, lam)
    rs = np.array([float(x) for x in nodes.rs])
    ys = sum(wj * nodes.sigma[d_index, first + j] for j, wj in enumerate(w))
    m2 = sum(wj * nodes.m2[d_index, first + j] for j, wj in enumerate(w))
    return _spline(rs, ys, m2, r)


def _probes(nodes: ExploreNodes) -> list[tuple[str, int, Fraction, Fraction]]:
    """Every midpoint between nodes: in r (on lam nodes), in lam (on r nodes), cell centres."""
    mid = lambda xs: [(a + b) / 2 for a, b in itertools.pairwise(xs)]  # noqa: E731
    out = []
    for i in range(len(nodes.ds)):
        out += [("r", i, lam, r) for lam in nodes.lams for r in mid(nodes.rs)]
        out += [("lam", i, lam, r) for lam in mid(nodes.lams) for r in nodes.rs]
        out += [("centre", i, lam, r) for lam in mid(nodes.lams) for r in mid(nodes.rs)]
    return out


def _toolkit(points: list[tuple], workers: int | None) -> list[float]:
    """ct.sigma at 15 digits at every ``(d, lam, r)`` (exact), as doubles."""
    from ..core.params import Params
    from ..driven.sweep import sweep_sigma

    rows = sweep_sigma([Params(*p) for p in points], digits=15, workers=workers)
    return [float(row["sigma"]) for row in rows]


def _kappa(d: Fraction, lams: list) -> list | None:
    from ..driven.exponent import quasi_elastic_kappa

    if d == 1:
        return None
    return [float(quasi_elastic_kappa(d, lam, digits=15)) for lam in lams]


def explore_nodes(ds, *, n_r: int = 41, n_lam: int = 9, workers: int | None = None):
    """The page's nodes and the measured interpolation error (see the module docstring).

    Parameters
    ----------
    ds : sequence
        The dimensions the page offers (each ``1 <= d <= 10``; strings are exact).
    n_r, n_lam : int
        Nodes in ``r`` (cosine-spaced on ``[0, 0.999]``) and in ``lam`` (uniform on [0, 1]).
    workers : int, optional
        Processes for the toolkit values (default: one per core).

    Returns
    -------
    ExploreNodes

    Examples
    --------
    >>> nodes = explore_nodes([1], n_r=5, n_lam=4, workers=1)  # d = 1: sigma = 2 + lam
    >>> float(nodes.sigma[0, 3, 0]), nodes.max_error < 1e-12
    (3.0, True)
    """
    start = time.perf_counter()
    ds = [exact(d, "d") for d in ds]
    for d in ds:
        check_value(d, "d", D_RANGE)
    if n_lam < 4:
        raise ParameterError("n_lam", n_lam, "an integer >= 4")
    lams = [Fraction(j, n_lam - 1) * Fraction(LAM_RANGE[1]) for j in range(n_lam)]
    rs = r_grid(n_r)
    grid = [(d, lam, r) for d in ds for lam in lams for r in rs]
    nodes = ExploreNodes(ds, lams, rs, np.empty(0), np.empty(0), [_kappa(d, lams) for d in ds])
    probes = _probes(nodes)
    values = _toolkit(grid + [(ds[i], lam, r) for _, i, lam, r in probes], workers)
    nodes.sigma = np.array(values[: len(grid)]).reshape(len(ds), n_lam, n_r)
    nodes.m2 = _second_derivatives(np.array([float(r) for r in rs]), nodes.sigma)
    _measure(nodes, probes, values[len(grid) :])
    nodes.seconds = time.perf_counter() - start
    return nodes


def _measure(nodes: ExploreNodes, probes: list, exact_values: list[float]) -> None:
    """Fill ``errors``, ``max_error`` and ``kappa_max_error`` from the probes."""
    errors: dict = {"r": 0.0, "lam": 0.0, "centre": 0.0, "by_d": {}}
    for (kind, i, lam, r), value in zip(probes, exact_values, strict=True):
        err = abs(interpolate_sigma(nodes, i, float(lam), float(r)) - value)
        errors[kind] = max(errors[kind], err)
        key = str(nodes.ds[i])
        errors["by_d"][key] = max(errors["by_d"].get(key, 0.0), err)
    nodes.errors, nodes.probes = errors, len(probes)
    nodes.max_error = max(errors["r"], errors["lam"], errors["centre"])
    nodes.kappa_max_error = _kappa_error(nodes)


def _kappa_error(nodes: ExploreNodes) -> float:
    """Largest error of the Lagrange cubic in lam of kappa, at the lam midpoints."""
    worst = 0.0
    for d, kappas in zip(nodes.ds, nodes.kappa, strict=True):
        if kappas is None:
            continue
        for a, b in itertools.pairwise(nodes.lams):
            lam = (a + b) / 2
            first, w = lagrange_weights(nodes.lams, float(lam))
            value = sum(wj * kappas[first + j] for j, wj in enumerate(w))
            worst = max(worst, abs(value - float(_kappa(d, [lam])[0])))
    return worst


def page_data(nodes: ExploreNodes) -> dict:
    """The JSON block the page reads: nodes, spline data, bounds, the measured error."""
    from .. import __version__

    as_float = [float(d) for d in nodes.ds]
    lams = [float(lam) for lam in nodes.lams]
    return {
        "generator": f"cascade_theory {__version__} (outputs.explore_html)",
        "method": "15-digit ct.sigma nodes; Lagrange cubic in lam, not-a-knot spline in r",
        "ds": as_float,
        "d_labels": [str(d) for d in nodes.ds],
        "lams": lams,
        "rs": [float(r) for r in nodes.rs],
        "sigma": nodes.sigma.tolist(),
        "m2": nodes.m2.tolist(),
        "kappa": nodes.kappa,
        "lower": [[d + 1 + lam for lam in lams] for d in as_float],
        "upper": [[d + 2 + lam for lam in lams] for d in as_float],
        "readout_decimals": READOUT_DECIMALS,
        "max_interpolation_error": nodes.max_error,
        "interpolation_errors": nodes.errors,
        "kappa_max_interpolation_error": nodes.kappa_max_error,
        "midpoints_measured": nodes.probes,
        "seconds_to_build": round(nodes.seconds, 2),
    }


_JS = """
const D = window.__ctExplore || (window.__ctExplore = JSON.parse(
  document.getElementById(data_id).textContent));
const i = D.d_labels.indexOf(d_select.value), lam = lam_slider.value, r = r_slider.value;
const d = D.ds[i], L = D.lams, R = D.rs, n = R.length;
let a = 0;  // the 4-point Lagrange cubic in lam (as interpolate_sigma)
while (a + 1 < L.length - 1 && L[a + 1] <= lam) a += 1;
const f = Math.min(Math.max(a - 1, 0), L.length - 4), w = [];
for (let j = f; j < f + 4; j++) {
  let p = 1.0;
  for (let k = f; k < f + 4; k++) if (k != j) p *= (lam - L[k]) / (L[j] - L[k]);
  w.push(p);
}
const mix = (t) => { const out = new Array(t[0].length).fill(0);
  for (let j = 0; j < 4; j++) for (let k = 0; k < out.length; k++) out[k] += w[j] * t[f + j][k];
  return out; };
const y = mix(D.sigma[i]), m = mix(D.m2[i]);
const spline = (x) => { let k = 0;  // the not-a-knot cubic spline in r
  while (k < n - 2 && R[k + 1] <= x) k += 1;
  const h = R[k + 1] - R[k], A = R[k + 1] - x, B = x - R[k];
  return m[k] * A ** 3 / (6 * h) + m[k + 1] * B ** 3 / (6 * h)
    + (y[k] / h - m[k] * h / 6) * A + (y[k + 1] / h - m[k + 1] * h / 6) * B; };
const xs = [], ys = [], qs = [];
let kappa = null;
if (D.kappa[i] !== null) {
  kappa = 0; for (let j = 0; j < 4; j++) kappa += w[j] * D.kappa[i][f + j]; }
for (let k = 0; k <= 400; k++) { const x = R[n - 1] * k / 400; xs.push(x); ys.push(spline(x));
  qs.push(kappa === null ? NaN : d + 2 + lam - kappa * (1 - x)); }
curve.data = {x: xs, y: ys, q: qs};
const sigma = spline(r), lo = d + 1 + lam, hi = d + 2 + lam, s = sigma - d - lam;
band.data = {x: [0, 1], lower: [lo, lo], upper: [hi, hi]};
point.data = {x: [r], y: [sigma]};
fig.y_range.start = lo - 0.1; fig.y_range.end = hi + 0.1;
const p = (1 - r) / 2, mus = [], M1 = [], M2 = [], Ms = [];
for (let k = 0; k <= 200; k++) { const mu = k / 200;
  const al = (1 - p) * Math.sqrt(mu), be = Math.sqrt((1 - mu) + p * p * mu);  // Eq. (sp)
  mus.push(mu); M1.push(al + be - 1); M2.push(al * al + be * be - 1);
  Ms.push(al ** s + be ** s - 1); }
ms.data = {mu: mus, m1: M1, m2: M2, ms: Ms};
let cross = null;
for (let k = 1; k < 200; k++) if (Ms[k] > 0 && Ms[k + 1] <= 0) { cross = mus[k]; break; }
const dec = D.readout_decimals, err = D.max_interpolation_error.toExponential(1);
state.data = {d: [d], lam: [lam], r: [r], sigma: [sigma], lower: [lo], upper: [hi], s: [s],
  kappa: [kappa], mu_cross: [cross], min_m1: [Math.min(...M1)], max_m2: [Math.max(...M2)]};
readout.text = `<b>sigma(d=${D.d_labels[i]}, lam=${lam.toFixed(3)}, r=${r.toFixed(3)}) = `
  + `${sigma.toFixed(dec)}</b> &nbsp; (interpolated from 15-digit toolkit nodes; `
  + `largest error measured at the midpoints ${err})<br>`
  + `Sec. V: ${lo.toFixed(3)} &le; sigma &le; ${hi.toFixed(3)}. `
  + `M<sub>1</sub>(mu) &ge; 0 and M<sub>2</sub>(mu) &le; 0 for every mu, so the root `
  + `s = sigma - d - lam = ${s.toFixed(dec)} of Eq. (root) lies in [1, 2]; `
  + (cross === null ? `` : `M<sub>s</sub> &gt; 0 for mu &lt; ${cross.toFixed(3)}, &lt; 0 beyond, `)
  + `its angular mean vanishes.`
  + (kappa === null ? ` In d = 1 sigma = 2 + lam for every r.`
     : ` Quasi-elastic: sigma = d + 2 + lam - kappa (1 - r), kappa = ${kappa.toFixed(4)}.`);
"""


def _controls(nodes: ExploreNodes, d, lam, r):
    """The d choice, the lam and r sliders and the readout (Bokeh widgets)."""
    from bokeh.models import Div, Select, Slider

    labels = [str(x) for x in nodes.ds]
    start = str(exact(d, "d")) if d is not None else labels[-1]
    if start not in labels:
        raise ParameterError("d", d, "one of the page's dimensions " + ", ".join(labels))
    lam0, r0 = check_value(lam, "lam", LAM_RANGE), check_value(r, "r", R_RANGE)
    r_max = float(nodes.rs[-1])
    return (
        Select(title="d", value=start, options=labels, name="d_select", width=120),
        Slider(title="lam", start=0, end=1, step=0.01, value=lam0, name="lam_slider", width=300),
        Slider(
            title="r",
            start=0,
            end=r_max,
            step=0.001,
            value=r0,
            name="r_slider",
            width=300,
            format="0[.]000",
        ),
        Div(text="", name="readout", width=1000),
    )


def _figures(sources: dict):
    """sigma(r) in its band with the quasi-elastic line, and M_1, M_2, M_s against mu."""
    from bokeh.plotting import figure

    fig = figure(width=560, height=420, x_range=(0, 1), y_range=(1.9, 13.1),
                 title="sigma(r) in its Sec. V band",
                 x_axis_label="r", y_axis_label="sigma", name="sigma_figure")  # fmt: skip
    fig.varea("x", "lower", "upper", source=sources["band"], alpha=0.15, color="#1f77b4",
              legend_label="d + 1 + lam <= sigma <= d + 2 + lam", name="band_area")  # fmt: skip
    fig.line("x", "y", source=sources["curve"], line_width=2, legend_label="sigma(r)")
    fig.line("x", "q", source=sources["curve"], line_dash="dashed", color="#ff7f0e",
             legend_label="d + 2 + lam - kappa (1 - r)")  # fmt: skip
    fig.scatter("x", "y", source=sources["point"], size=9, color="black")
    fig.legend.location = "bottom_right"
    ms = figure(width=440, height=420, x_range=(0, 1), y_range=(-0.55, 0.45),
                title="M_s(mu) = alpha^s + beta^s - 1",
                x_axis_label="mu", name="ms_figure")  # fmt: skip
    for key, color, label in (("m1", "#2ca02c", "M_1 >= 0"), ("m2", "#9467bd", "M_2 <= 0"),
                              ("ms", "#d62728", "M_s, s = sigma - d - lam")):  # fmt: skip
        ms.line("mu", key, source=sources["ms"], color=color, line_width=2, legend_label=label)
    ms.line([0, 1], [0, 0], color="gray")
    ms.legend.location = "bottom_left"
    return fig, ms


def _document(nodes: ExploreNodes, d, lam, r):
    """The Bokeh document: controls, figures, and the callback that recomputes them."""
    from bokeh.document import Document
    from bokeh.events import DocumentReady, Tap
    from bokeh.layouts import column, row
    from bokeh.models import ColumnDataSource, CustomJS, Div

    d_select, lam_slider, r_slider, readout = _controls(nodes, d, lam, r)
    names = {"curve": ("x", "y", "q"), "band": ("x", "lower", "upper"), "point": ("x", "y"),
             "ms": ("mu", "m1", "m2", "ms"), "state": ("d", "lam", "r", "sigma")}  # fmt: skip
    sources = {k: ColumnDataSource({c: [] for c in v}, name=k) for k, v in names.items()}
    fig, ms = _figures(sources)
    args = dict(sources, d_select=d_select, lam_slider=lam_slider, r_slider=r_slider,
                readout=readout, fig=fig, data_id=DATA_ID)  # fmt: skip
    update = CustomJS(args=args, code=_JS)
    for widget in (d_select, lam_slider, r_slider):
        widget.js_on_change("value", update)
    tap = "r_slider.value = Math.min(Math.max(cb_obj.x, 0), r_slider.end);"
    fig.js_on_event(Tap, CustomJS(args={"r_slider": r_slider}, code=tap))
    note = Div(text=_note(nodes), width=1000, name="note")
    doc = Document()
    doc.add_root(column(row(d_select, lam_slider, r_slider), readout, row(fig, ms), note))
    doc.js_on_event(DocumentReady, update)
    return doc


def _note(nodes: ExploreNodes) -> str:
    """How the page got its numbers (shown under the figures)."""
    by_d = ", ".join(f"d = {k}: {v:.1e}" for k, v in nodes.errors["by_d"].items())
    return (
        f"<p><b>How these numbers were made.</b> sigma at {nodes.sigma.size} nodes "
        f"({len(nodes.lams)} lam uniform on [0, 1] &times; {len(nodes.rs)} r cosine-spaced on "
        f"[0, {float(nodes.rs[-1])}] per d) is cascade_theory's ct.sigma at 15 digits; the page "
        "interpolates (a 4-point Lagrange cubic in lam, a not-a-knot cubic spline in r). "
        f"Largest error against ct.sigma, measured at all {nodes.probes} midpoints between "
        f"nodes (in r, in lam and at cell centres): <b>{nodes.max_error:.2e}</b> ({by_d}); "
        f"kappa's in lam: {nodes.kappa_max_error:.1e}. M_s(mu) is the closed form of Eq. (sp) "
        "in double precision. Nothing is loaded from the network.</p>"
    )


def _html(nodes: ExploreNodes, d, lam, r) -> str:
    """The page's text: Bokeh's file_html with inline resources, plus the metadata."""
    from bokeh.embed import file_html
    from bokeh.resources import INLINE

    html = file_html(_document(nodes, d, lam, r), INLINE, title="cascade_theory bounds explorer")
    data = json.dumps(page_data(nodes), separators=(",", ":")).replace("</", "<\\/")
    head = (
        f'<meta name="cascade-theory-max-interpolation-error" content="{nodes.max_error:.3e}">\n'
        f'<script type="application/json" id="{DATA_ID}">{data}</script>\n'
    )
    if "<head>" not in html:  # pragma: no cover - Bokeh's template has one
        raise RuntimeError("Bokeh's page has no <head>")
    return html.replace("<head>", "<head>\n" + head, 1)


def explore_html(path, ds=(1, 2, 3), *, d=None, lam=1, r="0.5", n_r: int = 41,
                 n_lam: int = 9, workers: int | None = None) -> Path:  # fmt: skip
    """Write the bounds explorer as one self-contained HTML page (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The ``.html`` file (written atomically).
    ds : sequence
        The dimensions the page offers; ``d`` is the one it opens on (default the last).
    lam, r : number or str
        Where the sliders start.
    n_r, n_lam, workers : int
        As for :func:`explore_nodes`.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = explore_html(pathlib.Path(tempfile.mkdtemp()) / "x.html", [1], n_r=5, n_lam=4,
    ...                    workers=1)  # needs the [web] extra (Bokeh)
    >>> "cascade-theory-max-interpolation-error" in out.read_text(encoding="utf-8")
    True
    """
    from ..core.atomic import write_atomic

    try:
        import bokeh  # noqa: F401
    except ModuleNotFoundError:
        raise ModuleNotFoundError(WEB_EXTRA, name="bokeh") from None
    nodes = explore_nodes(ds, n_r=n_r, n_lam=n_lam, workers=workers)
    tolerance = 0.5 * 10.0**-READOUT_DECIMALS
    if not nodes.max_error < tolerance:
        worst = max(nodes.errors["by_d"], key=nodes.errors["by_d"].get)
        raise ParameterError(
            "d", worst, f"d where {n_r} r nodes interpolate to below {tolerance:g}",
            f"the measured error there is {nodes.max_error:.2e}, more than the readout's "
            f"{READOUT_DECIMALS} decimals allow; from Python, explore_html(..., n_r={2 * n_r - 1})",
        )  # fmt: skip
    path = Path(path)
    write_atomic(path, _html(nodes, d, lam, r))
    return path
