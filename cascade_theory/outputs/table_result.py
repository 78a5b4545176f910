"""A table of sigma as a result object: the table, its digits, cost, JSON record and display.

:func:`table_result` is the Python call of ``cascade-theory table --json``:
the same grid (or collision models), the same rows and the same record
(:meth:`TableResult.as_record`).  :func:`~cascade_theory.outputs.tables.sigma_table`
and :func:`~cascade_theory.outputs.tables.model_table` still return the plain
:class:`~cascade_theory.outputs.tables.Table`.

Examples
--------
>>> res = table_result([2], [1], [0], digits=6, workers=1)
>>> res.as_record()["rows"]  # 2D hard spheres: sigma = 4.15 in Sec. VI of the paper
[{'d': '2', 'lam': '1', 'r': '0', 'sigma': '4.14922'}]
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial

from ..core.atomic import strict_json
from ..core.params import ParameterError
from .tables import Table, model_table, render, sigma_table, table_records

__all__ = ["TableResult", "grid_table_result", "model_table_result", "table_result"]


@dataclass(frozen=True)
class TableResult:
    """A computed table with its digits, certification, method and cost.

    Attributes
    ----------
    table : Table
        The rows (exact parameters, printed sigma) and, certified, their enclosures.
    digits : int
        Significant digits.
    certified : bool
        Whether only proved digits are printed.
    predicted_seconds : float or None
        The cost model's prediction (None when it was not asked for).
    seconds : float
        The measured time.
    """

    table: Table
    digits: int
    certified: bool
    predicted_seconds: float | None
    seconds: float

    @property
    def method(self) -> str:
        """How the table's sigmas were obtained (and proved)."""
        return self.table.method

    @property
    def bounds(self) -> tuple[tuple[str, str], ...] | None:
        """Each row's certified enclosure ``(lower, upper)``, None unless certified."""
        return self.table.bounds

    def as_record(self) -> dict:
        """The JSON record of ``cascade-theory table --json``."""
        record = {"table": self.table.name, "method": self.method, "certified": self.certified}
        record |= {"rows": table_records(self.table), "digits": self.digits}
        return record | {"predicted_seconds": self.predicted_seconds, "seconds": self.seconds}

    def text(self, fmt: str | None = None) -> str:
        """The file the command writes: ``fmt`` (latex, csv, markdown), or JSON when None."""
        if fmt is None:
            return strict_json(self.as_record()) + "\n"
        return render(self.table, fmt)

    def _repr_html_(self) -> str:
        return self.table._repr_html_()

    def _repr_latex_(self) -> str:
        return self.table._repr_latex_()


def grid_table_result(
    axes: Sequence,
    *,
    digits: int = 15,
    certified: bool = False,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    predicted_seconds: float | None = None,
) -> TableResult:
    """The sigma table of a grid ``axes = (ds, lams, rs)``, timed."""
    run = partial(sigma_table, *axes)
    return _timed(run, digits, certified, workers, progress, predicted_seconds)


def model_table_result(
    models: Sequence,
    *,
    digits: int = 15,
    certified: bool = False,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    predicted_seconds: float | None = None,
) -> TableResult:
    """The sigma table of collision models (one row each), timed."""
    run = partial(model_table, models)
    return _timed(run, digits, certified, workers, progress, predicted_seconds)


def _timed(run, digits, certified, workers, progress, predicted_seconds) -> TableResult:
    """``run(digits=..., certified=..., workers=..., progress=...)`` as a timed TableResult."""
    start = time.perf_counter()
    table = run(digits=digits, certified=certified, workers=workers, progress=progress)
    return TableResult(table, digits, certified, predicted_seconds, time.perf_counter() - start)


def _axis(values, name: str) -> list:
    from ..driven.sweep import parse_axis

    if isinstance(values, str):
        return parse_axis(values, name)
    return list(values)


def table_result(
    d=None,
    lam=None,
    r=None,
    *,
    models: Sequence | None = None,
    digits: int = 15,
    certified: bool = False,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> TableResult:
    """A table of sigma over a grid of (d, lam, r), or of collision models, as ``table --json``.

    Parameters
    ----------
    d, lam, r : sequence or str
        The grid's axes: lists of values, or the command's text (``"2,3"``,
        ``"0:0.9:0.1"``).  Not with ``models``.
    models : sequence of CollisionModel or str, optional
        One row per collision model instead of a grid.
    digits : int
        Significant digits (default 15).
    certified : bool
        Print only the digits an Arb enclosure proves (records add ``lower``, ``upper``).
    workers : int, optional
        Processes (default: one per core).
    progress : callable, optional
        ``progress(done, total)`` after each point.

    Returns
    -------
    TableResult
        ``as_record()`` is the JSON of ``table --json``; ``text(fmt)`` the file of ``--format``.

    Examples
    --------
    >>> rec = table_result("2", "1", "0,0.5", digits=8, workers=1).as_record()
    >>> [row["sigma"] for row in rec["rows"]]  # 2D hard spheres, r = 0 (4.15, Sec. VI) and 1/2
    ['4.1492192', '4.3112134']
    >>> rec["table"], rec["certified"], rec["digits"]
    ('sigma', False, 8)
    """
    from ..cost.prediction import check_digits_ceiling, predict_seconds
    from ..driven.sweep import grid_points

    digits = check_digits_ceiling(digits)
    options = {"digits": digits, "certified": certified, "workers": workers, "progress": progress}
    if models is not None:
        if d is not None or lam is not None or r is not None:
            raise ParameterError("models", models, "either models or a grid (d, lam, r)")
        from ..collision import is_model, parse_model

        models = [m if is_model(m) else parse_model(m) for m in models]
        predicted = 0.0
        for m in models:
            if not certified:  # certified rows compute the enclosure only (its sigma included)
                predicted += predict_seconds("sigma", digits=digits, model=m)
            else:
                predicted += predict_seconds("enclosure", digits=digits, model=m)
        return model_table_result(models, **options, predicted_seconds=predicted)
    axes = [_axis(v, n) for v, n in ((d, "d"), (lam, "lam"), (r, "r"))]
    points = grid_points(*axes)  # refuse out-of-domain points before any work
    cores = workers if workers is not None else (os.cpu_count() or 1)
    where = {"points": len(points), "digits": digits, "certified": certified}
    predicted = predict_seconds("table", **where, workers=cores)
    return grid_table_result(axes, **options, predicted_seconds=predicted)
