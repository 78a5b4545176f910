"""What every command shares: the parser, argument readers, ``--out``, budgets and bars.

A usage error is a :class:`UsageError` (exit 2, one line); the entry point
(:func:`cascade_theory.cli.main`) turns every error into its exit status.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..core.params import ParameterError

__all__ = [
    "LAM_HELP",
    "LAW_SHAPES",
    "PROGRESS_SECONDS",
    "Command",
    "Parser",
    "UsageError",
    "add_max_seconds",
    "axis",
    "budget",
    "console",
    "digits_arg",
    "fewer_digits",
    "figure_path",
    "int_arg",
    "items",
    "law_spellings",
    "max_seconds",
    "out_path",
    "params",
    "predicted_bar",
    "progress_bar",
    "workers_arg",
    "write_text",
]

LAM_HELP = (
    "homogeneity index of the collision rate: lam = 1 hard spheres, lam = 0 Maxwell molecules"
)
PROGRESS_SECONDS = 3.0
"""On a terminal, a prediction over this many seconds is printed and a bar shown."""


class UsageError(Exception):
    """Bad usage: the entry point prints the message (one line) and exits with status 2."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, without the usage dump."""

    def error(self, message: str) -> None:
        """Raise :class:`UsageError` instead of printing the usage and exiting."""
        raise UsageError(f"{self.prog}: {message}")


@dataclass(frozen=True)
class Command:
    """One sub-command: its name, one-line help, description, arguments and handler."""

    name: str
    help: str
    arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]
    description: str = ""


# ------------------------------------------------------------------ inputs ----
def int_arg(name: str, text: str) -> int:
    """``text`` as an integer, or a :class:`ParameterError` naming ``--name``."""
    try:
        return int(text)
    except ValueError:
        raise ParameterError(name, text, "an integer") from None


def digits_arg(text: str) -> int:
    """``--digits``: an integer within the toolkit's range."""
    from ..core.params import check_digits

    return check_digits(int_arg("digits", text))


def items(text: str) -> list[str]:
    """The comma-separated items of a list argument (a single value is a list of one)."""
    return [part.strip() for part in str(text).split(",")]


def axis(text: str, name: str) -> list[tuple[str, object]]:
    """``(shown, exact value)`` for each point of a list/range argument."""
    from ..driven.sweep import parse_axis, parse_exact
    from ..outputs.tables import exact_decimal

    if "," in text or ":" in text:
        return [(exact_decimal(v), v) for v in parse_axis(text, name)]
    return [(text, parse_exact(text, name))]


def params(shown: dict[str, str], d, lam, r):
    """Validated ``Params``; an error names the value as the user typed it."""
    from ..core.params import Params

    try:
        return Params(d, lam, r)
    except ParameterError as exc:
        if exc.name not in shown:
            raise
        raise ParameterError(
            exc.name, shown[exc.name], exc.allowed, exc.reason, kind=exc.kind
        ) from None


def workers_arg(text: str | None) -> int | None:
    """``--workers``: None (one per core) or an integer >= 1."""
    if text is None:
        return None
    value = int_arg("workers", text)
    if value < 1:
        raise ParameterError("workers", text, "an integer >= 1")
    return value


def out_path(text: str | None, name: str, *, folder: bool = False) -> Path | None:
    """Apply the ``--out`` rule: create missing folders, refuse what cannot be written."""
    import tempfile

    if text is None:
        return None
    path = Path(text)
    where = path if folder else path.parent
    try:
        where.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=where, prefix=".cascade-theory-probe.")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise UsageError(f"cascade-theory: error: cannot write --{name} {text}: {reason}") from None
    if not folder and path.is_dir():
        raise UsageError(f"cascade-theory: error: --{name} {text} is a folder, not a file")
    return path


def figure_path(text: str, name: str) -> Path:
    """An ``--out``/``--save`` path that ends in a figure format."""
    from ..outputs.plots import FORMATS

    if not text.endswith(FORMATS):
        raise ParameterError(name, text, "a file ending in " + ", ".join(FORMATS))
    return out_path(text, name)


def write_text(out: Path | None, text: str) -> None:
    """``text`` to ``out`` (atomically) or to stdout."""
    if out is not None:
        from ..core.atomic import write_atomic

        write_atomic(out, text)
    else:
        sys.stdout.write(text)


# ----------------------------------------------------------------- display ----
LAW_SHAPES = {
    "values": "values:R1,R2,...:weights:W1,W2,...",
    "uniform": "uniform:LO:HI",
    "beta": "beta:A:B",
    "viscoelastic": "viscoelastic:C1:C2",
}
"""How each built-in law of r is spelled (a registered law: ``NAME:...``)."""


def law_spellings() -> str:
    """Every spelling of a random ``r`` the registry accepts, in its order (for ``--r`` help).

    Examples
    --------
    >>> law_spellings().split(", ")[:2]
    ['values:R1,R2,...:weights:W1,W2,...', 'uniform:LO:HI']
    """
    from ..collision import law_names

    return ", ".join(LAW_SHAPES.get(name, f"{name}:...") for name in law_names())


def console(stderr: bool = False):
    """A rich console of the terminal's width (COLUMNS or 80 when piped).

    On stderr (the progress bars) it is quiet when stderr is not a terminal: a
    transient bar draws nothing there, and rich would still end it with an empty
    line (issue 27: an empty line before "interrupted").
    """
    from rich.console import Console

    out = Console(stderr=stderr)
    if stderr and not out.is_terminal:
        out.quiet = True
    return out


def progress_bar(total_hint: str):
    """A rich progress bar as a ``progress(done, total)`` callback, and its context."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    bar = Progress(
        total_hint,
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=console(stderr=True),
        transient=True,
    )
    task = bar.add_task(total_hint, total=None)

    def update(done: int, total: int) -> None:
        bar.update(task, completed=done, total=total)

    return bar, update


@contextmanager
def predicted_bar(predicted: float, label: str):
    """A rich bar of elapsed over predicted time, on a terminal for predictions over 3 s."""
    if not (sys.stderr.isatty() and predicted > PROGRESS_SECONDS):
        yield
        return
    import threading
    import time

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(
        TextColumn(label),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}% of the predicted time"),
        TimeElapsedColumn(),
        console=console(stderr=True),
        transient=True,
    )
    task = bar.add_task(label, total=predicted)
    stop = threading.Event()

    def tick() -> None:
        start = time.monotonic()
        while not stop.wait(0.2):
            bar.update(task, completed=min(time.monotonic() - start, 0.99 * predicted))

    with bar:
        ticker = threading.Thread(target=tick, daemon=True)
        ticker.start()
        try:
            yield
        finally:
            stop.set()
            ticker.join()


# ------------------------------------------------------------ the budget ----
def add_max_seconds(p: argparse.ArgumentParser) -> None:
    """The ``--max-seconds`` option."""
    p.add_argument(
        "--max-seconds",
        default=None,
        help="refuse (exit 2, before any work) if the predicted time exceeds this",
    )


def max_seconds(args: argparse.Namespace) -> float | None:
    """``--max-seconds`` as a number of seconds > 0, or None."""
    text = getattr(args, "max_seconds", None)
    if text is None:
        return None
    try:
        value = float(text)
    except ValueError:
        raise ParameterError("max-seconds", text, "a number of seconds > 0") from None
    if not value > 0 or value == float("inf"):
        raise ParameterError("max-seconds", text, "a number of seconds > 0")
    return value


def budget(args: argparse.Namespace, predicted: float, what: str, cheaper: list[str]) -> None:
    """Refuse a prediction over ``--max-seconds`` (one line); announce a long one on a terminal."""
    from ..outputs.terminal import over_budget, predicted_line

    limit = max_seconds(args)
    if limit is not None and predicted > limit:
        raise UsageError("cascade-theory: error: " + over_budget(what, predicted, limit, cheaper))
    if sys.stderr.isatty() and predicted > PROGRESS_SECONDS:
        print(predicted_line(predicted), file=sys.stderr)


def fewer_digits(predict: Callable[[int], float], digits: int, limit: float | None) -> str:
    """``--digits N (~T)``: the most digits (halving from ``digits``) predicted within ``limit``."""
    from ..cost.prediction import format_seconds

    if limit is None:
        return ""
    d = digits // 2
    while d >= 1:
        seconds = predict(d)
        if seconds <= limit:
            return f"--digits {d} (~{format_seconds(seconds)})"
        d //= 2
    return ""
