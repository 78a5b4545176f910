"""``verify``, ``prove`` and ``docs``: the claims ledger, the symbolic suite, the generated docs."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..core.atomic import strict_json
from .common import UsageError, console, out_path

__all__ = [
    "STATUSES",
    "args_docs",
    "args_prove",
    "args_verify",
    "cmd_docs",
    "cmd_prove",
    "cmd_verify",
    "plain_claims",
]

STATUSES = ("agrees", "qualified", "disagrees", "unverifiable")


def args_verify(p: argparse.ArgumentParser) -> None:
    """The options of ``verify``."""
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--markdown", action="store_true", help="print the Markdown report")
    p.add_argument(
        "--id",
        action="append",
        default=None,
        metavar="ID",
        help="compute only this claim (repeatable); --list shows the identifiers",
    )
    p.add_argument(
        "--status",
        action="append",
        choices=STATUSES,
        default=None,
        help="show only claims with this status (repeatable), e.g. --status disagrees; "
        "a status is known only once its claim is computed, so this computes every "
        "claim (or those of --id)",
    )
    p.add_argument(
        "--format",
        choices=("table", "plain"),
        default=None,
        help="table (the default) or plain: one line per claim, id, status and the start "
        "of the evidence (for pipes and scripts; --json gives everything)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="processes to spread the claims over (default: one per usable core)",
    )
    p.add_argument("--list", action="store_true", help="list the claim identifiers and stop")


def _default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _checked_claims(args: argparse.Namespace) -> list:
    from ..claims import check_all

    workers = _default_workers() if args.workers is None else args.workers
    if args.json or args.markdown or not sys.stderr.isatty():
        return check_all(ids=args.id, workers=workers)
    from rich.progress import Progress

    with Progress(transient=True, console=console(stderr=True)) as bar:
        task = bar.add_task("checking claims", total=None)
        return check_all(
            progress=lambda cid: bar.update(task, description=cid), ids=args.id, workers=workers
        )


def cmd_verify(args: argparse.Namespace) -> int:
    """``verify``: every claim of the paper (or those of ``--id``), recomputed independently."""
    from ..claims import UnknownClaimError, select_ids

    if args.workers is not None and args.workers < 1:
        raise UsageError(f"cascade-theory verify: error: --workers {args.workers}: at least 1")
    try:
        selected = select_ids(args.id)  # before anything is computed
    except UnknownClaimError as exc:
        raise UsageError(f"cascade-theory verify: error: {exc}") from None
    if args.list:
        print("\n".join(selected))
        return 0
    claims = _checked_claims(args)
    summary = {s: sum(c.status == s for c in claims) for s in STATUSES}
    summary["total"] = len(claims)
    if args.status:
        claims = [c for c in claims if c.status in args.status]
    if args.markdown:
        from ..claims import ledger_markdown

        sys.stdout.write(ledger_markdown(claims))
    elif args.json:
        out = {"claims": [c.as_dict() for c in claims], "summary": summary}
        if args.status:
            out["status_filter"] = list(args.status)
        print(strict_json(out, indent=1))
    elif args.format == "plain":
        sys.stdout.write(plain_claims(claims, summary))
    else:
        _print_claims(claims, summary)
        if args.format is None and not sys.stdout.isatty():
            print(_PLAIN_HINT, file=sys.stderr)
    return 0


_PLAIN_HINT = "cascade-theory: piped: `verify --format plain` prints one line per claim"


def _summary_line(summary: dict) -> str:
    return (
        f"{summary['agrees']} agree, {summary['qualified']} hold with a qualification, "
        f"{summary['disagrees']} disagree, "
        f"{summary['unverifiable']} unverifiable, of {summary['total']} claims"
    )


def plain_claims(claims: list, summary: dict, width: int = 100) -> str:
    """One line per claim (id, status, the start of the evidence), then the summary line.

    Examples
    --------
    >>> from cascade_theory.claims import Claim, Status, Verdict
    >>> v = Verdict(Status.AGREES, "", ("r",))
    >>> c = Claim("x", "II", "s", None, "computed " * 20, v, "", "")
    >>> print(plain_claims([c], {"agrees": 1, "qualified": 0, "disagrees": 0,
    ...                          "unverifiable": 0, "total": 1}, width=30))
    x                          agrees        computed computed com...
    1 agree, 0 hold with a qualification, 0 disagree, 0 unverifiable, of 1 claims
    """
    lines = []
    for c in claims:
        text = " ".join(c.computed.split())
        short = text if len(text) <= width else text[: width - 3].rstrip() + "..."
        lines.append(f"{c.id:<26} {c.status:<13} {short}")
    return "\n".join([*lines, _summary_line(summary)]) + "\n"


def _print_claims(claims: list, summary: dict) -> None:
    from rich.markup import escape
    from rich.table import Table

    style = {"agrees": "green", "qualified": "cyan", "disagrees": "bold red"}
    style["unverifiable"] = "yellow"
    table = Table(title="Claims of the paper, checked independently", show_lines=True)
    for col in ("id", "section", "status", "paper", "computed"):
        table.add_column(col, overflow="fold")
    for c in sorted(claims, key=lambda c: c.status != "disagrees"):
        cells = (c.id, c.section, c.seed_value or "", c.computed)
        id_, section, paper, computed = (escape(str(x)) for x in cells)
        table.add_row(id_, section, f"[{style[c.status]}]{c.status}[/]", paper, computed)
    out = console()
    out.print(table)
    for status, tag in (("disagrees", "bold red"), ("qualified", "cyan")):
        for c in claims:
            if c.status == status:
                note = " (qualified)" if status == "qualified" else ""
                out.print(f"[{tag}]{escape(c.id)}[/]{note}: {escape(c.explanation)}")
    out.print(_summary_line(summary))


def args_prove(p: argparse.ArgumentParser) -> None:
    """The options of ``prove``."""
    p.add_argument("--json", action="store_true", help="print JSON")


def cmd_prove(args: argparse.Namespace) -> int:
    """``prove``: the sympy proofs and Arb-certified signs."""
    from ..driven.symbolic import prove_all

    if args.json:
        results = prove_all()
    else:
        from rich.progress import Progress

        with Progress(transient=True, console=console(stderr=True)) as bar:
            task = bar.add_task("proving", total=None)
            results = prove_all(progress=lambda did: bar.update(task, description=did))
    failed = sum(r.status == "failed" for r in results)
    total = sum(r.seconds for r in results)
    if args.json:
        summary = {s: sum(r.status == s for r in results) for s in ("proved", "certified")}
        summary |= {"failed": failed, "seconds": total}
        out = {"results": [r.as_dict() for r in results], "summary": summary}
        print(strict_json(out, indent=1))
    else:
        _print_proofs(results, failed, total)
    return 1 if failed else 0


def _print_proofs(results: list, failed: int, total: float) -> None:
    from rich.markup import escape
    from rich.table import Table

    from ..outputs.terminal import proof_cells, proofs_line

    table = Table(title="Symbolic suite (sympy proofs, Arb-certified signs)", show_lines=True)
    for col in ("id", "section", "status", "time (s)", "shown"):
        table.add_column(col, overflow="fold")
    style = {"proved": "green", "certified": "green", "checked": "cyan", "failed": "bold red"}
    for r in results:
        id_, section, status, seconds, shown = proof_cells(r)
        status = f"[{style.get(r.status, 'yellow')}]{escape(status)}[/]"
        table.add_row(escape(id_), escape(section), status, seconds, escape(shown))
    out = console()
    out.print(table)
    for r in results:
        if r.qualification:
            out.print(f"[cyan]{escape(r.id)}[/]: {escape(r.qualification)}")
    out.print(proofs_line(results, failed, total))


def args_docs(p: argparse.ArgumentParser) -> None:
    """The options of ``docs``."""
    p.add_argument(
        "--write", action="store_true", help="write docs/api.md and docs/verification.md"
    )
    p.add_argument("--check", action="store_true", help="check that they are current (the default)")


def cmd_docs(args: argparse.Namespace) -> int:
    """``docs``: check (or ``--write``) docs/api.md and docs/verification.md.

    The check also reads README.md and docs/*.md for module paths that do not exist.
    """
    from ..claims import check_all, ledger_markdown
    from ..core.atomic import write_atomic
    from ..outputs.apidoc import api_markdown
    from ..outputs.doc_paths import missing_paths

    files = {
        Path("docs/api.md"): api_markdown(),
        Path("docs/verification.md"): ledger_markdown(check_all(workers=_default_workers())),
    }
    if args.write:
        for path, text in files.items():
            print(write_atomic(out_path(str(path), "write"), text))
        return 0
    stale = [str(p) for p, text in files.items() if not p.exists() or p.read_text("utf-8") != text]
    if stale:
        print(f"cascade-theory: out of date: {', '.join(stale)}", file=sys.stderr)
        return 1
    missing = missing_paths(Path("."))
    if missing:
        print(f"cascade-theory: the docs name code that does not exist: {'; '.join(missing)}",
              file=sys.stderr)  # fmt: skip
        return 1
    print("docs/api.md and docs/verification.md are current; every path the docs name exists")
    return 0
