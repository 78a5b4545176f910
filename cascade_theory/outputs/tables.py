"""Publication tables: LaTeX (booktabs + siunitx), CSV and Markdown, byte-for-byte reproducible.

Nothing in a table depends on the run: no dates, no timings, no machine; the
comment line names the toolkit version and the method (LaTeX: ``%`` lines, which
also say that the table needs the ``booktabs`` and ``siunitx`` packages; CSV: a
first line starting with ``#``; Markdown: an HTML comment).  A certified CSV
adds the columns ``lower`` and ``upper``: the proved enclosure, rounded outward.  With certified
values only the digits the Arb enclosure proves are printed: the value
rounded to ``k`` significant digits is printed when both ends of the
enclosure round to it (rounding is monotone, so the true value does too).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from decimal import ROUND_HALF_EVEN, Decimal, localcontext
from fractions import Fraction
from pathlib import Path

import mpmath

from .. import __version__
from ..core.atomic import write_atomic
from ..core.params import ParameterError, check_digits
from ..driven.sweep import grid_points, model_task, run_tasks, sweep_sigma

__all__ = [
    "FORMATS",
    "Table",
    "a_n_table",
    "changed_tables",
    "exact_decimal",
    "kappa_table",
    "model_table",
    "proven_digits",
    "publication_tables",
    "render",
    "sigma_table",
    "table_records",
    "write_tables",
]

FORMATS = ("latex", "csv", "markdown")
_EXT = {"latex": "tex", "csv": "csv", "markdown": "md"}


@dataclass(frozen=True)
class Table:
    """A table: column headers (LaTeX and plain), rows of strings, caption and method.

    ``bounds`` holds, for a certified table, each row's proved enclosure as
    decimal strings ``(lower, upper)`` (rounded outward); the CSV carries them
    as two extra columns.
    """

    name: str
    caption: str
    method: str
    latex_headers: tuple[str, ...]
    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    bounds: tuple[tuple[str, str], ...] | None = None

    def _repr_html_(self) -> str:
        from .notebook import table_html

        return table_html(self)

    def _repr_latex_(self) -> str:
        """The publication LaTeX (booktabs + siunitx), as :func:`render` writes it."""
        return render(self, "latex")

    def to_pandas(self, *, exact: bool = False):
        """The table as a pandas DataFrame (:func:`~.notebook.table_to_pandas`).

        Examples
        --------
        >>> t = Table("t", "A caption.", "a method", ("$n$",), ("n",), (("1",), ("2",)))
        >>> t.to_pandas()["n"].tolist()
        [1.0, 2.0]
        """
        from .notebook import table_to_pandas

        return table_to_pandas(self, exact=exact)


def exact_decimal(x: Fraction) -> str:
    """A parameter as an exact decimal (``1/4 -> 0.25``), or ``a/b`` if it does not terminate.

    Examples
    --------
    >>> exact_decimal(Fraction(99, 100)), exact_decimal(Fraction(1, 3))
    ('0.99', '1/3')
    >>> exact_decimal(1 - Fraction(1, 10**120)).count("9")
    120
    """
    den = x.denominator
    for prime in (2, 5):
        while den % prime == 0:
            den //= prime
    if den != 1:
        return f"{x.numerator}/{x.denominator}"
    with localcontext() as ctx:  # enough digits for the terminating expansion to be exact
        ctx.prec = len(str(abs(x.numerator))) + 4 * len(str(x.denominator)) + 5
        text = format(Decimal(x.numerator) / Decimal(x.denominator), "f")
    return text.rstrip("0").rstrip(".") if "." in text else text


def proven_digits(lower: str, upper: str, digits: int) -> str:
    """The value to the most significant digits (at most ``digits``) that both bounds round to.

    Examples
    --------
    >>> proven_digits("4.14921916661", "4.14921916663", 15)
    '4.1492191666'
    >>> proven_digits("2", "2", 5)
    '2.0000'
    """
    lo, hi = Decimal(lower), Decimal(upper)
    with localcontext() as ctx:
        ctx.prec = max(len(lower), len(upper), digits) + 20
        for k in range(digits, 0, -1):
            a, b = _round_sig(lo, k), _round_sig(hi, k)
            if a == b:
                return _fixed(a, k)
    raise ParameterError("enclosure", f"[{lower}, {upper}]", "a width that proves one digit")


def _round_sig(x: Decimal, k: int) -> Decimal:
    if x == 0:
        return Decimal(0)
    exponent = x.adjusted() - k + 1
    return x.quantize(Decimal(1).scaleb(exponent), rounding=ROUND_HALF_EVEN)


def _fixed(x: Decimal, k: int) -> str:
    places = max(0, k - 1 - x.adjusted())
    return format(x.quantize(Decimal(1).scaleb(-places)), "f")


def _table_format(cells: Sequence[str]) -> str:
    """Siunitx ``table-format`` wide enough for every numeric cell."""
    ints, decs, exps, sign = 1, 0, 0, False
    for cell in cells:
        if cell.startswith("{"):
            continue
        mant, _, exp = cell.lower().partition("e")
        if mant.startswith("-"):
            sign, mant = True, mant[1:]
        whole, _, frac = mant.partition(".")
        ints, decs = max(ints, len(whole)), max(decs, len(frac))
        if exp:
            exps = max(exps, len(exp.lstrip("+-")))
    fmt = ("-" if sign else "") + f"{ints}.{decs}"
    return fmt + (f"e-{exps}" if exps else "")


def render(table: Table, fmt: str) -> str:
    """The table as ``latex``, ``csv`` or ``markdown`` text (ends with a newline).

    Examples
    --------
    >>> t = Table("t", "A caption.", "a method", ("$n$",), ("n",), (("1",), ("2",)))
    >>> print(render(t, "csv"), end="")
    # cascade_theory 0.1.0: a method
    n
    1
    2
    """
    if fmt not in FORMATS:
        raise ParameterError("format", fmt, "one of " + ", ".join(FORMATS))
    if fmt == "csv":
        return _csv(table)
    if fmt == "markdown":
        lines = [
            f"<!-- cascade_theory {__version__}: {table.method} -->",
            "",
            f"**{table.caption}**",
            "",
            "| " + " | ".join(table.headers) + " |",
            "|" + "|".join("---:" for _ in table.headers) + "|",
        ]
        lines += ["| " + " | ".join(c.strip("{}") for c in row) + " |" for row in table.rows]
        return "\n".join(lines) + "\n"
    columns = list(zip(*table.rows, strict=True)) if table.rows else [()] * len(table.headers)
    spec = " ".join(f"S[table-format={_table_format(col)}]" for col in columns)
    lines = [
        f"% cascade_theory {__version__}: {table.method}",
        "% needs \\usepackage{booktabs} and \\usepackage{siunitx} in the preamble",
        "\\begin{table}",
        "\\centering",
        f"\\caption{{{table.caption}}}",
        f"\\label{{tab:{table.name}}}",
        f"\\begin{{tabular}}{{{spec}}}",
        "\\toprule",
        " & ".join(f"{{{h}}}" for h in table.latex_headers) + " \\\\",
        "\\midrule",
    ]
    lines += [" & ".join(row) + " \\\\" for row in table.rows]
    lines += ["\\bottomrule", "\\end{tabular}", "\\end{table}"]
    return "\n".join(lines) + "\n"


def _csv(table: Table) -> str:
    """CSV with a ``#`` provenance line first (read with ``comment="#"``), bounds if certified."""
    headers = table.headers + (("lower", "upper") if table.bounds else ())
    lines = [f"# cascade_theory {__version__}: {table.method}", ",".join(headers)]
    for k, row in enumerate(table.rows):
        cells = [c.strip("{}") for c in row] + (list(table.bounds[k]) if table.bounds else [])
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def table_records(table: Table) -> list[dict[str, str]]:
    """The rows as records keyed by the plain headers; a certified table adds ``lower``, ``upper``.

    Every value is the table's string (exact parameters, the printed digits), so
    the records carry exactly what the other formats print.

    Examples
    --------
    >>> t = Table("t", "A caption.", "m", ("$d$", "$s$"), ("d", "sigma"), (("2", "4.1"),),
    ...           (("4.09", "4.11"),))
    >>> table_records(t)
    [{'d': '2', 'sigma': '4.1', 'lower': '4.09', 'upper': '4.11'}]
    """
    records = []
    for k, row in enumerate(table.rows):
        record = {h: c.strip("{}") for h, c in zip(table.headers, row, strict=True)}
        if table.bounds:
            record |= dict(zip(("lower", "upper"), table.bounds[k], strict=True))
        records.append(record)
    return records


# ---------------------------------------------------------------- builders ----
def sigma_table(
    ds,
    lams,
    rs,
    *,
    digits: int = 15,
    certified: bool = False,
    name: str = "sigma",
    executor: Executor | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Table:
    """sigma(d, lam, r) over a grid, one row per point (validated before any work).

    Examples
    --------
    >>> t = sigma_table([2], [1], [0], digits=6, workers=1)
    >>> t.rows  # angular quadrature of Eq. (root): 4.1492191666194
    (('2', '1', '0', '4.14922'),)
    """
    digits = check_digits(digits)
    points = grid_points(ds, lams, rs)
    rows = sweep_sigma(
        points,
        digits=digits,
        certified=certified,
        executor=executor,
        workers=workers,
        progress=progress,
    )
    out = []
    for P, row in zip(points, rows, strict=True):
        value = row["certified"] if certified else row["sigma"]
        out.append((exact_decimal(P.d), exact_decimal(P.lam), exact_decimal(P.r), value))
    how = (
        "digits proved by an Arb enclosure of the root of Eq. (main)"
        if certified
        else "root of Eq. (main), verified by its residual at a second precision"
    )
    return Table(
        name,
        f"Tail exponent $\\sigma(d, \\lambda, r)$ of $f(v) \\sim v^{{-\\sigma}}$, "
        f"{'certified, ' if certified else ''}{digits} significant digits.",
        f"sigma(d, lam, r), {how}, {digits} significant digits",
        ("$d$", "$\\lambda$", "$r$", "$\\sigma$"),
        ("d", "lam", "r", "sigma"),
        tuple(out),
        tuple((row["lower"], row["upper"]) for row in rows) if certified else None,
    )


def _model_cells(model) -> list[tuple[str, str, str]]:
    """``(header, LaTeX header, exact value)`` of each scalar parameter of a model.

    Read from :meth:`~cascade_theory.collision.CollisionModel.as_dict`: ``d``,
    ``lam``, a fixed ``r`` or the parameters of its law (``lo``, ``hi``; ``a``,
    ``b``; ``r_k`` and ``w_k`` of a finite law), an angle law's ``k``, and a
    mixture's ``m_k``, ``x_k``, ``R_k``: one numeric column each.
    """
    data = model.as_dict()
    cells = [("d", "$d$", data["d"]), ("lam", "$\\lambda$", data["lam"])]
    law = data.get("r")
    if isinstance(law, str):
        cells.append(("r", "$r$", law))
    elif isinstance(law, list):  # a finite law given as lists (values and weights)
        for k, (v, w) in enumerate(zip(law, data.get("weights", []), strict=True), 1):
            cells += [(f"r_{k}", f"$r_{k}$", v), (f"w_{k}", f"$w_{k}$", w)]
    elif isinstance(law, dict):
        for key, value in law.items():
            if key == "law":
                continue
            if isinstance(value, list):
                for k, v in enumerate(value, 1):
                    cells.append((f"{key}_{k}", f"${key[0]}_{k}$", v))
            else:
                cells.append(
                    (key, f"$r_\\mathrm{{{key}}}$" if key in ("lo", "hi") else f"${key}$", value)
                )
    angle = data.get("angle_law")
    if isinstance(angle, dict) and "k" in angle:
        cells.append(("k", "$k$", angle["k"]))
    for key, symbol in (("masses", "m"), ("fractions", "x"), ("radii", "R")):
        for k, v in enumerate(data.get(key, []), 1):
            cells.append((f"{symbol}_{k}", f"${symbol}_{k}$", v))
    return cells


def _number_cell(value: str) -> str:
    """An exact parameter as a table cell: a decimal, or ``{a/b}`` (text in an ``S`` column)."""
    text = exact_decimal(Fraction(value))
    return f"{{{text}}}" if "/" in text else text


def model_table(
    models: Sequence,
    *,
    digits: int = 15,
    certified: bool = False,
    name: str = "sigma-model",
    executor: Executor | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Table:
    """Sigma of collision models, one row per model, a numeric column per parameter.

    Every door's model works here (any mix of families: the columns are the
    union of their parameters, blank where a model has none).  Certified, the
    printed digits are exactly ``digits``, correctly rounded and proved by the
    enclosure in ``bounds``; otherwise the verified root to ``digits`` digits.

    Parameters
    ----------
    models : sequence of CollisionModel or str
        The models, or their text forms (:func:`~cascade_theory.collision.parse_model`).
    digits, certified, name, executor, workers, progress
        As for :func:`sigma_table`.

    Examples
    --------
    >>> from cascade_theory.collision import parse_model
    >>> t = model_table([parse_model("d=3 lam=1 r=uniform:1/2:1/2")], digits=6, workers=1)
    >>> t.headers, t.rows  # a point law is the paper's sigma(3, 1, 1/2) = 5.4376951
    (('d', 'lam', 'lo', 'hi', 'sigma'), (('3', '1', '0.5', '0.5', '5.43770'),))
    """
    from ..collision import is_model, parse_model

    digits = check_digits(digits)
    models = [m if is_model(m) else parse_model(m) for m in models]  # all read before any work
    if not models:
        raise ParameterError("models", [], "at least one collision model")
    tasks = [(m.text(), digits, certified) for m in models]
    results = run_tasks(model_task, tasks, executor=executor, workers=workers, progress=progress)
    columns: dict[str, str] = {}
    per_model = []
    for m in models:
        cells = _model_cells(m)
        per_model.append({h: v for h, _, v in cells})
        for h, latex, _ in cells:
            columns.setdefault(h, latex)
    rows = []
    for values, result in zip(per_model, results, strict=True):
        cells = [_number_cell(values[h]) if h in values else "{}" for h in columns]
        rows.append((*cells, result["certified"] if certified else result["sigma"]))
    titles = list(dict.fromkeys(m.title for m in models))
    how = (
        "digits proved by an Arb enclosure" if certified else "root verified at a second precision"
    )
    words = " and ".join(titles)
    return Table(
        name,
        f"Tail exponent $\\sigma$ of {words}, "
        f"{'certified, ' if certified else ''}{digits} significant digits.",
        f"sigma of {', '.join(dict.fromkeys(m.name for m in models))} models, {how}, "
        f"{digits} significant digits",
        (*columns.values(), "$\\sigma$"),
        (*columns, "sigma"),
        tuple(rows),
        tuple((r["lower"], r["upper"]) for r in results) if certified else None,
    )


def kappa_table(ds, lams, *, digits: int = 30, name: str = "kappa") -> Table:
    """The quasi-elastic coefficient ``kappa(d, lam)`` (``sigma ~ d + 2 + lam - kappa (1 - r)``).

    ``kappa`` diverges like ``1/(d - 1)`` at ``d = 1``; those rows say so.

    Examples
    --------
    >>> kappa_table([3], [1], digits=5).rows  # (6 - sigma)/(1 - r) at 1 - r = 1e-12: 2.000000000
    (('3', '1', '2.0000'),)
    """
    from ..driven.exponent import quasi_elastic_kappa

    digits = check_digits(digits)
    rows = []
    for d in ds:
        for lam in lams:
            dd, ll = Fraction(d), Fraction(lam)
            if dd == 1:
                value = "{diverges}"
            else:
                value = mpmath.nstr(
                    quasi_elastic_kappa(dd, ll, digits=digits), digits, strip_zeros=False
                )
            rows.append((exact_decimal(dd), exact_decimal(ll), value))
    return Table(
        name,
        "Quasi-elastic coefficient $\\kappa(d, \\lambda)$ of "
        f"$\\sigma = d + 2 + \\lambda - \\kappa (1 - r) + O((1 - r)^2)$, {digits} significant "
        "digits; $\\kappa \\sim 1/(d - 1)$ diverges at $d = 1$.",
        f"kappa(d, lam), closed form in digamma functions (sympy-derived), {digits} digits, "
        "confirmed at a second precision",
        ("$d$", "$\\lambda$", "$\\kappa$"),
        ("d", "lam", "kappa"),
        tuple(rows),
    )


def a_n_table(lams=(Fraction(1), Fraction(1, 2)), n_max: int = 12, *, digits: int = 25) -> Table:
    """The coefficients ``a_n`` of the scaling function (Eq. (an-g)) for several lam.

    Examples
    --------
    >>> a_n_table([Fraction(1)], 1, digits=6).rows  # product of Eq. (an): 3.4627466194551
    (('1', '3.46275'),)
    """
    from ..cooling.cutoff import a_n

    digits = check_digits(digits)
    rows = []
    for n in range(1, n_max + 1):
        cells = [str(n)]
        for lam in lams:
            value = a_n(n, lam, digits=digits)
            cells.append(mpmath.nstr(value, digits, strip_zeros=False, min_fixed=-2, max_fixed=3))
        rows.append(tuple(cells))
    return Table(
        "a_n",
        "Coefficients $a_n$ of the scaling function "
        "$\\phi(x) = \\sum_n a_n \\exp[-(2^n x)^\\lambda]$, "
        f"{digits} significant digits.",
        f"a_n = (-1)^(n-1) q^(n(n-1)/2) / [(q;q)_(n-1) (q;q)_oo], q = 2^-lam, modular form "
        f"of (q;q)_oo, {digits} digits, confirmed at a second precision",
        ("$n$", *(f"$a_n(\\lambda = {exact_decimal(Fraction(lam))})$" for lam in lams)),
        ("n", *(f"a_n(lam={exact_decimal(Fraction(lam))})" for lam in lams)),
        tuple(rows),
    )


def publication_tables(
    *, executor: Executor | None = None, workers: int | None = None, progress=None
) -> list[Table]:
    """The four committed tables of ``tables/`` (see the README there)."""
    F = Fraction
    lams5 = [F(0), F(1, 4), F(1, 2), F(3, 4), F(1)]
    rs = [F(k, 10) for k in range(10)] + [F(99, 100)]
    lams3 = [F(0), F(1, 2), F(1)]
    return [
        sigma_table(
            range(1, 6),
            lams5,
            rs,
            digits=15,
            name="sigma-grid",
            executor=executor,
            workers=workers,
            progress=progress,
        ),
        sigma_table(
            range(1, 11),
            lams3,
            [F(0)],
            digits=30,
            certified=True,
            name="sigma-inelastic-certified",
            executor=executor,
            workers=workers,
        ),
        kappa_table(range(1, 11), lams3, digits=30, name="kappa"),
        a_n_table(digits=25),
    ]


def write_tables(directory: str | Path, tables: Sequence[Table]) -> list[Path]:
    """Write every table in every format (atomically); returns the paths."""
    out = []
    for table in tables:
        for fmt in FORMATS:
            path = Path(directory) / f"{table.name}.{_EXT[fmt]}"
            out.append(write_atomic(path, render(table, fmt)))
    return out


def changed_tables(directory: str | Path, tables: Sequence[Table]) -> list[str]:
    """Files in ``directory`` that differ from what the code produces (empty: all current)."""
    changed = []
    for table in tables:
        for fmt in FORMATS:
            path = Path(directory) / f"{table.name}.{_EXT[fmt]}"
            if not path.exists() or path.read_text(encoding="utf-8") != render(table, fmt):
                changed.append(path.name)
    return changed
