"""``table`` and ``tables``: a table of sigma over a grid, and the committed publication tables.

A table is a :class:`~cascade_theory.outputs.table_result.TableResult`; the
command writes its ``text(fmt)`` (``--json``: its ``as_record()``).
"""

from __future__ import annotations

import argparse
import os
import sys
from contextlib import nullcontext
from pathlib import Path

from ..core.params import ParameterError
from .common import (
    LAM_HELP,
    UsageError,
    add_max_seconds,
    budget,
    digits_arg,
    fewer_digits,
    int_arg,
    law_spellings,
    max_seconds,
    out_path,
    progress_bar,
    workers_arg,
    write_text,
)
from .sigma import args_model, models_budget, option_models

__all__ = ["args_table", "args_tables", "cmd_table", "cmd_tables"]


def args_table(p: argparse.ArgumentParser) -> None:
    """The options of ``table``."""
    p.add_argument("--d", default=None, help="list and/or ranges, e.g. 2,3 or 1:5:1")
    p.add_argument("--lam", default=None, help="list and/or ranges, e.g. 0,0.5,1; " + LAM_HELP)
    p.add_argument(
        "--r",
        default=None,
        help="list and/or ranges, e.g. 0:0.9:0.1 or 1-1e-50; or a random r: " + law_spellings(),
    )
    p.add_argument(
        "--digits", default=None, help="significant digits (default 15; 20 with --binary-mixtures)"
    )
    p.add_argument(
        "--format",
        default="latex",
        help="latex (needs booktabs and siunitx), csv (# provenance line) or markdown",
    )
    p.add_argument(
        "--certified", action="store_true", help="print only proved digits (CSV: lower, upper)"
    )
    p.add_argument("--workers", default=None, help="processes (default: one per core)")
    p.add_argument("--out", default=None, help="write here (atomically) instead of stdout")
    p.add_argument(
        "--json",
        action="store_true",
        help="print JSON instead of --format: the rows (exact d, lam, r; sigma; certified: "
        "lower, upper), predicted_seconds and seconds",
    )
    add_max_seconds(p)
    p.add_argument(
        "--binary-mixtures",
        action="store_true",
        help="the certified table of binary mixtures (tables/sigma-binary-mixtures.*: "
        "d = 2, 3; lam = 0, 1; r = 0, 0.5; m2/m1 = 1, 2, 5, 10, 100; x1 = 0.1, 0.5, 0.9)",
    )
    args_model(p)


def cmd_table(args: argparse.Namespace) -> int:
    """``table``: a grid of (d, lam, r), collision models, or the binary mixtures."""
    from ..driven.sweep import grid_points, parse_axis
    from ..outputs.table_result import grid_table_result
    from ..outputs.tables import FORMATS

    if args.format not in FORMATS:
        raise ParameterError("format", args.format, "one of " + ", ".join(FORMATS))
    if args.json and args.binary_mixtures:
        raise UsageError(
            "cascade-theory: error: --json is not available with --binary-mixtures; "
            "use --format csv (it carries lower and upper)"
        )
    if args.binary_mixtures:
        return _binary_table(args)
    missing = [f"--{n}" for n in ("d", "lam", "r") if getattr(args, n) is None]
    if missing:
        raise UsageError(
            "cascade-theory table: the following arguments are required: " + ", ".join(missing)
        )
    digits = _table_digits(args)
    if option_models(args) is not None:
        return _model_table(args, digits)
    axes = [parse_axis(t, n) for t, n in ((args.d, "d"), (args.lam, "lam"), (args.r, "r"))]
    points = grid_points(*axes)  # refuse out-of-domain points before any work
    workers = workers_arg(args.workers)
    predicted = _table_budget(args, len(points), digits, workers)
    return _write_table(args, "sigma grid", grid_table_result, axes, digits, workers, predicted)


def _write_table(args, label: str, build, rows, digits: int, workers, predicted) -> int:
    """Build a table of ``rows`` (``build``: a ``*_table_result``) with a bar; write it."""
    out = out_path(args.out, "out")
    # Only a terminal shows the bar: elsewhere rich's import (about 30 ms) is serial start-up.
    bar, update = progress_bar(label) if sys.stderr.isatty() else (nullcontext(), None)
    with bar:
        res = build(
            rows,
            digits=digits,
            certified=args.certified,
            workers=workers,
            progress=update,
            predicted_seconds=predicted,
        )
    write_text(out, res.text(None if args.json else args.format))
    return 0


def _table_digits(args: argparse.Namespace) -> int:
    """``--digits`` (default 15); past ``MAX_DIGITS`` the refusal gives the predicted time."""
    from ..cost.prediction import check_digits_ceiling

    text = args.digits if args.digits is not None else "15"
    return check_digits_ceiling(int_arg("digits", text))


def _table_budget(
    args: argparse.Namespace, points: int, digits: int, workers: int | None
) -> float | None:
    """Refuse a table predicted over ``--max-seconds``; return the prediction (seconds).

    ``None`` when nothing would use the prediction (no budget, no ``--json``, no terminal):
    its machine factor costs about 50 ms of serial start-up.
    """
    if max_seconds(args) is None and not getattr(args, "json", False):
        if not sys.stderr.isatty():
            return None
    from ..cost.prediction import predict_seconds

    cores = workers if workers is not None else (os.cpu_count() or 1)

    def predict(d: int) -> float:
        where = {"points": points, "digits": d, "certified": args.certified}
        return predict_seconds("table", **where, workers=cores)

    cheaper = [fewer_digits(predict, digits, max_seconds(args))]
    if cores < (os.cpu_count() or 1):
        cheaper.append(f"--workers {os.cpu_count()}")
    predicted = predict(digits)
    budget(args, predicted, f"a table of {points} points at {digits} digits", cheaper)
    return predicted


def _binary_table(args: argparse.Namespace) -> int:
    """``table --binary-mixtures``: the committed certified table of binary mixtures."""
    from ..outputs.mixture_table import binary_mixture_table, render_binary_table

    given = [f"--{n}" for n in ("d", "lam", "r", "angle", "masses", "fractions", "radii")]
    given = [n for n in given if getattr(args, n[2:]) is not None]
    if given:
        raise UsageError(
            "cascade-theory: error: --binary-mixtures has a fixed grid; drop " + ", ".join(given)
        )
    digits = digits_arg(args.digits if args.digits is not None else "20")
    args.certified = True  # the committed table is certified: 120 two-species points
    _table_budget(args, 120, digits, 1)
    out = out_path(args.out, "out")
    fmt = {"latex": "tex", "csv": "csv", "markdown": "md"}[args.format]
    write_text(out, render_binary_table(binary_mixture_table(digits=digits), fmt, digits))
    return 0


def _model_table(args: argparse.Namespace, digits: int) -> int:
    """``table`` with collision-model options: one row per model, on ``--workers``."""
    from ..outputs.table_result import model_table_result

    pairs = option_models(args)  # every point validated before any work
    workers = workers_arg(args.workers)
    predicted = None
    if max_seconds(args) is not None or sys.stderr.isatty():  # else no one reads it
        # certified rows compute the enclosure only (its own sigma included)
        each = models_budget(args, pairs, digits, "a table", sigma=not args.certified)
        predicted = sum(each)
    models = [model for _, model in pairs]
    return _write_table(
        args, "sigma models", model_table_result, models, digits, workers, predicted
    )


def args_tables(p: argparse.ArgumentParser) -> None:
    """The options of ``tables``."""
    p.add_argument("--write", action="store_true", help="regenerate the files")
    p.add_argument("--dir", default="tables", help="the folder (default tables)")
    p.add_argument("--workers", default=None, help="processes (default: one per core)")


def cmd_tables(args: argparse.Namespace) -> int:
    """``tables``: check (or ``--write``) the committed publication tables."""
    from ..outputs.tables import changed_tables, publication_tables, write_tables

    if not args.write and not Path(args.dir).is_dir():
        raise UsageError(
            f"cascade-theory: error: no {args.dir}/ folder here: run inside the repository "
            "(or pass --dir FOLDER, or --write to create the tables)"
        )
    if args.write:
        out_path(args.dir, "dir", folder=True)
    bar, update = progress_bar("publication tables")
    with bar:
        tables = publication_tables(workers=workers_arg(args.workers), progress=update)
    if args.write:
        for path in write_tables(args.dir, tables):
            print(path)
        return 0
    changed = changed_tables(args.dir, tables)
    if changed:
        print(f"cascade-theory: tables out of date: {', '.join(changed)}", file=sys.stderr)
        return 1
    print(f"{len(tables) * 3} files in {args.dir}/ are current")
    return 0
