"""Jupyter displays and DataFrames: pure functions of the objects a user holds.

Every renderer takes a result and returns text (HTML or LaTeX); nothing here
computes physics.  The classes of the toolkit delegate to these functions in
their ``_repr_html_``, ``_repr_latex_`` and ``to_pandas`` methods, so that a
table, a claim, the ledger or an enclosure shows itself in a notebook.  The
objects are read by their public attributes only (a table's ``headers`` and
``rows``, an enclosure's ``lower``, ``upper``, ``digits`` and ``method``, a
scene's ``as_dict()``, a simulation result's keys), so this module imports
none of the modules that use it.

pandas is optional: the ``to_pandas`` converters import it when called and
raise an :class:`ImportError` that names ``pip install ".[notebook]"``.

Examples
--------
>>> from cascade_theory.driven.exponent import sigma_enclosure
>>> enc = sigma_enclosure(2, 1, 0, digits=12)
>>> "4.149219166" in enclosure_html(enc)  # angular quadrature of Eq. (root): 4.1492191666194
True
"""

from __future__ import annotations

import base64
import html
import importlib
import io
import math
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import Any

import mpmath

from ..core.params import ParameterError

__all__ = [
    "NOTEBOOK_EXTRA",
    "claim_html",
    "enclosure_html",
    "enclosure_latex",
    "ledger_html",
    "ledger_to_pandas",
    "record_html",
    "require",
    "scene_html",
    "sim_figure_png",
    "sim_result_html",
    "sim_result_to_pandas",
    "sweep_to_pandas",
    "table_html",
    "table_to_pandas",
]

NOTEBOOK_EXTRA = 'pip install ".[notebook]"'

_STATUS_COLOUR = {
    "agrees": "#1a7f37",
    "qualified": "#9a6700",
    "disagrees": "#cf222e",
    "unverifiable": "#57606a",
}
_STYLE = "border-collapse:collapse;font-size:90%"
_CELL = "padding:2px 8px;border-bottom:1px solid #ddd"


def require(module: str) -> Any:
    """Import an optional dependency, or raise an ImportError naming the notebook extra.

    Examples
    --------
    >>> require("math").sqrt(4.0)
    2.0
    >>> require("no_such_module_xyz")
    Traceback (most recent call last):
    ...
    ImportError: no_such_module_xyz is needed for this notebook feature: pip install ".[notebook]"
    """
    try:
        return importlib.import_module(module)
    except ImportError as err:
        raise ImportError(
            f"{module} is needed for this notebook feature: {NOTEBOOK_EXTRA}"
        ) from err


def _e(x: object) -> str:
    return html.escape(str(x), quote=True)


def _html_table(headers: Sequence[str], rows: Iterable[Sequence[object]], caption: str = "") -> str:
    """A well-formed HTML table; every header and cell is escaped."""
    head = "".join(f'<th style="{_CELL}">{_e(h)}</th>' for h in headers)
    body = "".join(
        "<tr>" + "".join(f'<td style="{_CELL}">{c}</td>' for c in row) + "</tr>" for row in rows
    )
    cap = f"<caption>{_e(caption)}</caption>" if caption else ""
    return (
        f'<table style="{_STYLE}">{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'
    )


def _footer(text: str) -> str:
    from .. import __version__

    return (
        f'<p style="font-size:80%;color:#57606a">cascade_theory {_e(__version__)}: {_e(text)}</p>'
    )


# ------------------------------------------------------------------ tables ----
def table_html(table) -> str:
    """A :class:`~cascade_theory.outputs.tables.Table` as HTML: caption, headers, rows, method.

    A certified table adds the columns ``lower`` and ``upper`` (its proved
    enclosures, rounded outward), as its CSV does.

    Examples
    --------
    >>> from cascade_theory.outputs.tables import Table
    >>> t = Table("t", "A caption.", "a method", ("$n$",), ("n",), (("1",), ("{x}",)))
    >>> print(table_html(t)[:60])
    <div><table style="border-collapse:collapse;font-size:90%"><
    """
    headers = tuple(table.headers) + (("lower", "upper") if table.bounds else ())
    rows = []
    for k, row in enumerate(table.rows):
        cells = [c.strip("{}") for c in row] + (list(table.bounds[k]) if table.bounds else [])
        rows.append([_e(c) for c in cells])
    return f"<div>{_html_table(headers, rows, table.caption)}{_footer(table.method)}</div>"


def _number(cell: str) -> float:
    """A table cell as a float (exact decimals and ``a/b``); NaN for a text cell."""
    try:
        return float(Fraction(cell))
    except (ValueError, ZeroDivisionError):
        return math.nan


def _columns(headers: Sequence[str], rows: Sequence[Sequence[str]], exact: bool):
    pd = require("pandas")
    data = {}
    for j, name in enumerate(headers):
        cells = [row[j] for row in rows]
        if exact:
            data[name] = pd.Series(cells, dtype=object)
        else:
            data[name] = pd.Series([_number(c) for c in cells], dtype="float64")
    return pd.DataFrame(data, columns=list(headers))


def table_to_pandas(table, *, exact: bool = False):
    """A table as a DataFrame, one column per header (and ``lower``, ``upper`` if certified).

    Parameters
    ----------
    table : cascade_theory.outputs.tables.Table
        The table.
    exact : bool
        ``False``: float64 columns (a text cell such as ``diverges`` becomes NaN);
        ``True``: the printed strings, unchanged (object columns), which keep
        every digit and the exact ``a/b`` parameters.

    Returns
    -------
    pandas.DataFrame
        ``attrs`` holds the table's ``name``, ``caption`` and ``method``.

    Examples
    --------
    >>> from cascade_theory.outputs.tables import Table
    >>> t = Table("t", "A caption.", "a method", ("$n$",), ("n",), (("1/4",), ("{x}",)))
    >>> table_to_pandas(t)["n"].tolist()
    [0.25, nan]
    """
    headers = tuple(table.headers) + (("lower", "upper") if table.bounds else ())
    rows = [
        [c.strip("{}") for c in row] + (list(table.bounds[k]) if table.bounds else [])
        for k, row in enumerate(table.rows)
    ]
    frame = _columns(headers, rows, exact)
    frame.attrs.update(name=table.name, caption=table.caption, method=table.method)
    return frame


def sweep_to_pandas(rows: Sequence[Mapping[str, str]], *, exact: bool = False):
    """The rows of :func:`~cascade_theory.driven.sweep.sweep_sigma` as a DataFrame.

    Columns ``d``, ``lam``, ``r``, ``sigma`` (and ``certified``, the proved
    digits, with ``lower``, ``upper`` for a certified sweep); float64, or the
    decimal strings with ``exact=True``.

    Examples
    --------
    >>> rows = [{"d": "2", "lam": "1", "r": "0", "sigma": "4.1492192"}]
    >>> sweep_to_pandas(rows).dtypes["sigma"]
    dtype('float64')
    """
    headers = list(rows[0]) if rows else ["d", "lam", "r", "sigma"]
    return _columns(headers, [[row[h] for h in headers] for row in rows], exact)


# ----------------------------------------------------------------- records ----
def _record_cell(value: object) -> str:
    if isinstance(value, float):
        return _e(f"{value:.3g}")
    if isinstance(value, dict):
        return ", ".join(f"{_e(k)}: {_record_cell(v)}" for k, v in value.items())
    if isinstance(value, list):
        return _e(f"{len(value)} items")
    return _e("null" if value is None else value)


def record_html(title: str, record: Mapping) -> str:
    """A result's JSON record (its ``as_record()``) as a two-column HTML table.

    Floats (timings, relative bounds) show three digits; strings (the printed
    numbers) show every digit; a nested record shows as ``key: value`` pairs.

    Examples
    --------
    >>> html_text = record_html("sigma", {"sigma": "4.1492", "seconds": 0.012345})
    >>> "4.1492" in html_text and "0.0123" in html_text and "<caption>sigma" in html_text
    True
    """
    rows = [[_e(key), _record_cell(value)] for key, value in record.items()]
    return f"<div>{_html_table(['', ''], rows, title)}</div>"


# --------------------------------------------------------------- enclosure ----
def _bounds(enc) -> tuple[str, str]:
    """The enclosure's ends as decimals rounded outward, ``digits + 3`` significant digits."""
    from ..core.precision import decimal_outward

    n = int(enc.digits) + 3
    return decimal_outward(enc.lower, n, "down"), decimal_outward(enc.upper, n, "up")


def _rel_width(enc) -> str:
    with mpmath.workdps(30):
        width = (enc.upper - enc.lower) / enc.lower
        return mpmath.nstr(width, 3)


def enclosure_html(enc) -> str:
    """A certified enclosure of sigma as HTML: the interval, its width and how it was proved.

    Examples
    --------
    >>> from cascade_theory.driven.exponent import sigma_enclosure
    >>> "Arb" in enclosure_html(sigma_enclosure(3, 1, 0, digits=10))
    True
    """
    lo, hi = _bounds(enc)
    rows = [
        ["sigma in", f"[{_e(lo)}, {_e(hi)}]"],
        ["relative width", _e(_rel_width(enc))],
        ["requested", f"10<sup>-{int(enc.digits)}</sup>"],
        ["certified by", _e(enc.method)],
    ]
    return f"<div>{_html_table(['enclosure', ''], rows)}</div>"


def enclosure_latex(enc) -> str:
    r"""The enclosure as inline LaTeX: ``$\sigma \in [\ldots]$`` (ends rounded outward).

    Examples
    --------
    >>> from cascade_theory.driven.exponent import sigma_enclosure
    >>> enclosure_latex(sigma_enclosure(1, 1, 0, digits=5))  # Eq. (sigma-1d): sigma = 3
    '$\\sigma \\in [3, 3]$'
    """
    lo, hi = _bounds(enc)
    return f"$\\sigma \\in [{lo}, {hi}]$"


# ------------------------------------------------------------------ claims ----
def _badge(status: str) -> str:
    colour = _STATUS_COLOUR.get(str(status), "#57606a")
    return f'<span style="color:white;background:{colour};padding:0 6px">{_e(status)}</span>'


def claim_html(claim) -> str:
    """One claim of the ledger as HTML: status, statement, computed value, evidence, rules.

    Examples
    --------
    >>> from cascade_theory.claims import Claim, Status, Verdict
    >>> c = Claim("x", "V", "s < 2", None, "1.5", Verdict(Status.AGREES, "", ("r",)), "m", "e")
    >>> "agrees" in claim_html(c)
    True
    """
    rows = [
        ["status", _badge(claim.status)],
        ["paper", _e(claim.statement)],
        ["printed", _e(claim.seed_value if claim.seed_value is not None else "-")],
        ["computed", _e(claim.computed)],
        ["method", _e(claim.method)],
        ["evidence", _e(claim.explanation)],
        ["decided by", _e(", ".join(claim.verdict.rules))],
    ]
    title = f"<b>{_e(claim.id)}</b> (Sec. {_e(claim.section)})"
    return f"<div>{title}{_html_table(['', ''], rows)}</div>"


def ledger_html(claims: Sequence) -> str:
    """The ledger as HTML: the counts per status, then one row per claim, in ledger order.

    Examples
    --------
    >>> ledger_html([]).count("0 claims")
    1
    """
    counts: dict[str, int] = {}
    for c in claims:
        counts[str(c.status)] = counts.get(str(c.status), 0) + 1
    summary = ", ".join(f"{n} {_e(s)}" for s, n in counts.items())
    rows = [
        [_e(c.id), _e(c.section), _badge(c.status), _e(c.statement), _e(c.computed)] for c in claims
    ]
    table = _html_table(["id", "section", "status", "paper", "computed"], rows)
    head = f"<p>{len(claims)} claims{': ' + summary if summary else ''}</p>"
    return f"<div>{head}{table}</div>"


def ledger_to_pandas(claims: Sequence):
    """The ledger as a DataFrame: the fields of ``Claim.as_dict()`` and the deciding ``rules``.

    ``rules`` joins the rule names with ``", "``; every column holds strings
    (``seed_value`` is None where the paper prints no value).

    Examples
    --------
    >>> list(ledger_to_pandas([]).columns)[:3]
    ['id', 'section', 'statement']
    """
    pd = require("pandas")
    columns = [
        "id",
        "section",
        "statement",
        "seed_value",
        "computed",
        "status",
        "method",
        "explanation",
        "rules",
    ]
    records = [{**c.as_dict(), "rules": ", ".join(c.verdict.rules)} for c in claims]
    return pd.DataFrame(records, columns=columns, dtype=object)


# ------------------------------------------------------------------ scenes ----
def scene_html(scene) -> str:
    """A scene as HTML: every table of ``scene.as_dict()`` (defaults filled in).

    Examples
    --------
    >>> from cascade_theory.sim.scene import load_scene
    >>> "cascade-3d-hard-spheres-quick" in scene_html(load_scene("cascade-3d-hard-spheres-quick"))
    True
    """
    data = scene.as_dict()
    parts = []
    for section, table in data.items():
        if isinstance(table, Mapping):
            rows = [[_e(k), _e(v)] for k, v in table.items()]
        else:
            rows = [["", _e(table)]]
        if rows:
            parts.append(_html_table([f"[{section}]", ""], rows))
    return "<div>" + "".join(parts) + "</div>"


# ------------------------------------------------------------- simulations ----
def _get(result, key: str, default=None):
    if isinstance(result, Mapping):
        return result.get(key, default)
    return getattr(result, key, default)


def _scene_table(result) -> Mapping:
    scene = _get(result, "scene", {})
    scene = scene.as_dict() if hasattr(scene, "as_dict") else scene
    return scene.get("scene", {}) if isinstance(scene, Mapping) else {}


_SUMMARY = (
    "events",
    "collisions",
    "lines",
    "batches",
    "sigma_estimate",
    "sigma_sem",
    "sigma_window_systematic",
    "sigma_theory",
    "v0",
    "V",
    "energy_ledger_error",
    "wall_seconds",
)


def _summary_rows(result) -> list[tuple[str, float]]:
    rows = []
    for key in _SUMMARY:
        value = _get(result, key)
        if isinstance(value, int | float) and not isinstance(value, bool):
            rows.append((key, float(value)))
        ci = _get(result, "sigma_ci")
        if key == "sigma_estimate" and ci is not None:
            rows += [("sigma_ci_low", float(ci[0])), ("sigma_ci_high", float(ci[1]))]
    return rows


def sim_figure_png(result) -> bytes | None:
    """The result's f(v) in log-log with the theory slope, as PNG bytes (None without a histogram).

    Drawn on an off-screen Agg canvas (no display needed).

    Examples
    --------
    >>> sim_figure_png({"scene": {}}) is None
    True
    """
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ..sim.observe import density

    hist = _get(result, "histogram")
    if not hist:
        return None
    edges, counts = np.asarray(hist["edges"], float), np.asarray(hist["counts"], float)
    v, f = density(counts, edges, float(_scene_table(result).get("d", 1)))
    keep = counts > 0
    fig = Figure(figsize=(5, 3.6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.loglog(v[keep], f[keep], "o", ms=3, color="k", label="simulation")
    theory, window = _get(result, "sigma_theory"), _get(result, "fit_window")
    if theory is not None and window is not None and np.any(keep):
        lo, hi = window
        k = int(np.argmin(np.abs(np.log(v[keep] / math.sqrt(lo * hi)))))
        xs = np.array([lo, hi])
        ys = f[keep][k] * (xs / v[keep][k]) ** (-theory)
        ax.loglog(xs, ys, "-", color="C3", label=f"theory slope -{theory:.4f}")
    ax.set_xlabel("v")
    ax.set_ylabel("f(v)")
    ax.legend(frameon=False, fontsize=8)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=80)
    return buffer.getvalue()


def sim_result_html(result, *, figure: bool = True) -> str:
    """A simulation result as HTML: scene, counts, sigma and its interval, and f(v) as an image.

    Examples
    --------
    >>> res = {"scene": {"scene": {"name": "s"}}, "engine": "cascade", "sigma_estimate": 5.2,
    ...        "sigma_ci": [5.1, 5.3], "sigma_theory": 5.23}
    >>> "theory inside the interval: yes" in sim_result_html(res)
    True
    """
    name = _scene_table(result).get("name", "")
    rows = [[_e(k), _e(f"{v:.6g}")] for k, v in _summary_rows(result)]
    head = f"<b>{_e(name)}</b> ({_e(_get(result, 'engine', ''))})"
    if _get(result, "partial"):
        head += " <b>partial: interrupted</b>"
    ci, theory = _get(result, "sigma_ci"), _get(result, "sigma_theory")
    verdict = ""
    if ci is not None and theory is not None:
        inside = "yes" if ci[0] <= theory <= ci[1] else "no"
        verdict = f"<p>theory inside the interval: {inside}</p>"
    image = sim_figure_png(result) if figure else None
    img = ""
    if image is not None:
        data = base64.b64encode(image).decode("ascii")
        img = f'<img alt="f(v)" src="data:image/png;base64,{data}"/>'
    return f"<div>{head}{_html_table(['quantity', 'value'], rows)}{verdict}{img}</div>"


def sim_result_to_pandas(result, what: str = "summary"):
    """Observables of a simulation result as a DataFrame.

    Parameters
    ----------
    result : dict or dict-like
        A result of :func:`~cascade_theory.sim.run.simulate`.
    what : str
        ``"summary"``: one float64 ``value`` per scalar observable (index: its name,
        ``sigma_ci`` as ``sigma_ci_low`` and ``sigma_ci_high``); ``"histogram"``:
        ``v_low``, ``v_high`` (float64) and ``count`` per speed bin (int64 for
        integer counts, float64 for the cascade's summed line weights);
        ``"per_batch"``: the batch estimates of sigma.

    Examples
    --------
    >>> res = {"histogram": {"edges": [1.0, 2.0, 4.0], "counts": [3, 1]}}
    >>> sim_result_to_pandas(res, "histogram")["count"].tolist()
    [3, 1]
    """
    pd = require("pandas")
    if what == "summary":
        rows = _summary_rows(result)
        index = pd.Index([k for k, _ in rows], name="quantity", dtype=object)
        return pd.DataFrame({"value": [v for _, v in rows]}, index=index, dtype="float64")
    if what == "histogram":
        hist = _get(result, "histogram") or {"edges": [0.0], "counts": []}
        edges, counts = list(hist["edges"]), list(hist["counts"])
        integral = all(isinstance(c, int) for c in counts)
        return pd.DataFrame(
            {
                "v_low": pd.Series(edges[:-1], dtype="float64"),
                "v_high": pd.Series(edges[1:], dtype="float64"),
                "count": pd.Series(counts, dtype="int64" if integral else "float64"),
            }
        )
    if what == "per_batch":
        values = list(_get(result, "per_batch") or [])
        return pd.DataFrame({"sigma": pd.Series(values, dtype="float64")})
    raise ParameterError("what", what, "one of summary, histogram, per_batch")
