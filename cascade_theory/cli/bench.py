"""``bench``: what accuracy costs, as timing benchmarks (terminal tables, JSON, a report)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ..core.atomic import strict_json
from ..core.params import ParameterError
from .common import console, int_arg, out_path

__all__ = ["args_bench", "cmd_bench", "print_bench"]


def args_bench(p: argparse.ArgumentParser) -> None:
    """The options of ``bench``."""
    from ..cost.bench import TOPICS

    p.add_argument(
        "topics", nargs="*", default=[], help=f"topics: {', '.join(TOPICS)} (default all)"
    )
    p.add_argument("--digits", default=None, help="comma-separated list of digits")
    p.add_argument("--quick", action="store_true", help="small sizes only")
    p.add_argument("--max", action="store_true", help="include 5000 digits")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--report",
        default=None,
        help="write the Markdown report (with figures) here, e.g. docs/accuracy-cost.md",
    )


def cmd_bench(args: argparse.Namespace) -> int:
    """``bench``: run the topics, print the tables (or JSON), write the report."""
    from ..cost.bench import TOPICS, run_bench, write_report

    topics = args.topics or list(TOPICS)
    unknown = [t for t in topics if t not in TOPICS]
    if unknown:
        raise ParameterError("topic", unknown[0], "one of: " + ", ".join(TOPICS))
    digits = [int_arg("digits", x) for x in args.digits.split(",")] if args.digits else None
    report_path = out_path(args.report, "report")
    rep = run_bench(topics, digits=digits, quick=args.quick, include_max=args.max)
    if report_path is not None:
        print(write_report(rep, report_path), file=sys.stderr)
    if args.json:
        print(strict_json(rep.as_dict(), indent=1))
    else:
        print_bench(rep)
    return 0


def print_bench(rep) -> None:
    """The bench report as terminal tables (cells from :mod:`cascade_theory.outputs.terminal`)."""
    from rich.table import Table

    from ..cost.bench import (
        CostCheck,
        GasRate,
        MixtureTiming,
        PhiTiming,
        PhiVsX,
        SigmaTiming,
        SimError,
        SweepTiming,
        sweep_cells,
        worst_cost_check,
    )
    from ..outputs import terminal as t

    out = console()

    def show(title: str, header: Sequence[str], rows: list[tuple]) -> None:
        if rows:
            table = Table(title=title)
            for col in header:
                table.add_column(col, justify="right")
            for row in rows:
                table.add_row(*(str(c) for c in row))
            out.print(table)

    show(
        "sigma(3, 1, 0): time against digits",
        t.BENCH_SIGMA_HEADER,
        [t.bench_sigma_cells(r) for r in rep.of(SigmaTiming)],
    )
    show(
        "48-point sigma grid at 60 digits: time against workers",
        ("mode", "workers", "seconds", "speedup"),
        [sweep_cells(r) for r in rep.of(SweepTiming)],
    )
    for r in rep.of(GasRate, SimError):
        out.print(t.bench_sim_line(r))
    show(
        "phi, 1 - phi and a_n: time against digits and x",
        ("quantity", "x / n", "lam", "digits", "seconds", "working dps", "depth"),
        [t.bench_phi_cells(r) for r in rep.of(PhiTiming, PhiVsX)],
    )
    show(
        "two-species sigma against the paper's model (issue 14 budget: ratio <= 10)",
        ("model", "digits", "two-species (s)", "paper (s)", "ratio"),
        [t.bench_mixture_cells(r) for r in rep.of(MixtureTiming)],
    )
    checks = rep.of(CostCheck)
    show(
        "the cost model: predicted against measured (issue 16: within a factor of 2)",
        ("kind", "where", "digits", "predicted (s)", "measured (s)", "ratio"),
        [t.bench_cost_cells(r) for r in checks],
    )
    if checks:
        out.print(t.bench_worst_cost_line(checks, worst_cost_check(checks)))
