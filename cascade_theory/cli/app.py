"""Command-line interface: ``cascade-theory COMMAND [options]`` (``--help`` on each).

Numbers
    ``sigma``     the tail exponent sigma(d, lam, r): value, bounds, certified enclosure
    ``phi``       the scaling function phi(x) of the freely cooling states, and 1 - phi
    ``an``        the coefficients a_n of phi (Eq. (an-g))
    ``table``     a table of sigma over a grid of (d, lam, r): LaTeX, CSV or Markdown
    ``tables``    check (or ``--write``) the committed publication tables of tables/
Checks
    ``verify``    the claims ledger: every claim of the paper, recomputed independently
    ``prove``     the symbolic suite: sympy proofs and Arb-certified signs
    ``docs``      check (or ``--write``) the generated docs/api.md and docs/verification.md
Figures
    ``plot``      the figures (``--list``), PNG, PDF or SVG
    ``explore``   the interactive bounds explorer (``--save FILE`` without a display)
Simulations
    ``simulate``  run a scene (a TOML file or a built-in name)
    ``scenes``    list the built-in scenes
    ``validate``  run the validation scenes, write docs/validation.md
Cost
    ``bench``     what accuracy costs: timing benchmarks (topics sigma, phi, sweep, sim, models)

``lam`` is the homogeneity index of the collision rate: lam = 1 is hard
spheres, lam = 0 Maxwell molecules.  Numbers are read exactly (``0.7`` is
7/10) and ``r`` may be written as a sum such as ``1-1e-50``; ``sigma``, ``phi``
and ``an`` take comma-separated lists and print one row (or one JSON line) per
point.  Every ``--out`` path follows one rule: missing folders are created,
and a path that cannot be written is refused before any work starts.

Bad input exits with status 2 and one line on stderr; an unverifiable result
exits with status 1 and one line on stderr; Ctrl-C exits with status 130 and
one line; nothing prints a traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import mpmath

from .. import __version__
from ..core.atomic import strict_json
from ..core.params import ParameterError
from ..core.precision import VerificationError, decimal_outward

__all__ = ["COMMANDS", "Command", "main"]

LAM_HELP = (
    "homogeneity index of the collision rate: lam = 1 hard spheres, lam = 0 Maxwell molecules"
)
STATUSES = ("agrees", "qualified", "disagrees", "unverifiable")


class _UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, no usage dump
        raise _UsageError(f"{self.prog}: {message}")


@dataclass(frozen=True)
class Command:
    """One sub-command: its name, one-line help, description, arguments and handler."""

    name: str
    help: str
    arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]
    description: str = ""


# ------------------------------------------------------------------ inputs ----
def _int_arg(name: str, text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise ParameterError(name, text, "an integer") from None


def _digits(text: str) -> int:
    from ..core.params import check_digits

    return check_digits(_int_arg("digits", text))


def _items(text: str) -> list[str]:
    """The comma-separated items of a list argument (a single value is a list of one)."""
    return [part.strip() for part in str(text).split(",")]


def _axis(text: str, name: str) -> list[tuple[str, object]]:
    """``(shown, exact value)`` for each point of a list/range argument."""
    from ..driven.sweep import parse_axis, parse_exact
    from ..outputs.tables import exact_decimal

    if "," in text or ":" in text:
        return [(exact_decimal(v), v) for v in parse_axis(text, name)]
    return [(text, parse_exact(text, name))]


def _params(shown: dict[str, str], d, lam, r):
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


def _out_path(text: str | None, name: str, *, folder: bool = False) -> Path | None:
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
        raise _UsageError(
            f"cascade-theory: error: cannot write --{name} {text}: {reason}"
        ) from None
    if not folder and path.is_dir():
        raise _UsageError(f"cascade-theory: error: --{name} {text} is a folder, not a file")
    return path


def _figure_path(text: str, name: str) -> Path:
    from ..outputs.plots import FORMATS

    if not text.endswith(FORMATS):
        raise ParameterError(name, text, "a file ending in " + ", ".join(FORMATS))
    return _out_path(text, name)


def _console(stderr: bool = False):
    from rich.console import Console

    return Console(stderr=stderr)  # the terminal's width (COLUMNS or 80 when piped)


def _progress_bar(total_hint: str):
    """A rich progress bar as a ``progress(done, total)`` callback, and its context."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    bar = Progress(
        total_hint,
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=_console(stderr=True),
        transient=True,
    )
    task = bar.add_task(total_hint, total=None)

    def update(done: int, total: int) -> None:
        bar.update(task, completed=done, total=total)

    return bar, update


def _workers(text: str | None) -> int | None:
    if text is None:
        return None
    value = _int_arg("workers", text)
    if value < 1:
        raise ParameterError("workers", text, "an integer >= 1")
    return value


# ----------------------------------------------- cost: --max-seconds, bar ----
PROGRESS_SECONDS = 3.0
"""On a terminal, a prediction over this many seconds is printed and a bar shown."""
AUTO_SECONDS = 60.0
"""``--method auto`` without ``--max-seconds``: exact when predicted within this."""


def _add_max_seconds(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--max-seconds",
        default=None,
        help="refuse (exit 2, before any work) if the predicted time exceeds this",
    )


def _max_seconds(args: argparse.Namespace) -> float | None:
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


def _budget(args: argparse.Namespace, predicted: float, what: str, cheaper: list[str]) -> None:
    """Refuse a prediction over ``--max-seconds`` (one line); announce a long one on a terminal."""
    from ..cost.prediction import format_seconds

    limit = _max_seconds(args)
    if limit is not None and predicted > limit:
        options = "; ".join(c for c in cheaper if c) or "none predicted within the limit"
        raise _UsageError(
            f"cascade-theory: error: {what} is predicted to take {format_seconds(predicted)}, "
            f"over --max-seconds {limit:g}; cheaper: {options}"
        )
    if sys.stderr.isatty() and predicted > PROGRESS_SECONDS:
        print(f"cascade-theory: predicted {format_seconds(predicted)}", file=sys.stderr)


def _fewer_digits(predict: Callable[[int], float], digits: int, limit: float | None) -> str:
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


@contextmanager
def _predicted_bar(predicted: float, label: str):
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
        console=_console(stderr=True),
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


# ------------------------------------------------------------------- sigma ----
def _args_sigma(p: argparse.ArgumentParser) -> None:
    p.add_argument("--d", required=True, help="spatial dimension, real d >= 1 (list: 2,3)")
    p.add_argument(
        "--lam",
        required=True,
        help=LAM_HELP + "; -1 < lam <= 1, lam < 0 a soft potential (list: 0,1)",
    )
    p.add_argument(
        "--r",
        required=True,
        help="restitution coefficient 0 <= r < 1, exact: 0.9, 9/10, 1-1e-50 (list: 0,0.5,0.9); "
        "or a random r: uniform:LO:HI, beta:A:B",
    )
    p.add_argument("--digits", default="30", help="significant digits (default 30)")
    p.add_argument("--certified", action="store_true", help="also prove an enclosure with Arb")
    p.add_argument("--json", action="store_true", help="print JSON (one line per point)")
    _add_max_seconds(p)
    _args_model(p)


def _sigma_seconds(points: int, certified: bool) -> Callable[[int], float]:
    """Predicted seconds of ``points`` sigmas (and enclosures) at a number of digits."""
    from ..cost.prediction import predict_seconds

    def predict(digits: int) -> float:
        one = predict_seconds("sigma", digits=digits)
        if certified:
            one += predict_seconds("enclosure", digits=digits)
        return points * one

    return predict


def _sigma_budget(args: argparse.Namespace, points: int, digits: int) -> float:
    predict = _sigma_seconds(points, args.certified)
    predicted = predict(digits)
    cheaper = [_fewer_digits(predict, digits, _max_seconds(args))]
    _budget(args, predicted, f"sigma at {digits} digits ({points} points)", cheaper)
    return predicted / points


def _model_seconds(models: list, certified: bool, *, sigma: bool = True):
    """Each model's predicted seconds at a number of digits, from its ``cost_hint()``."""
    from ..cost.prediction import predict_seconds

    def predict(digits: int) -> list[float]:
        out = []
        for model in models:
            seconds = predict_seconds("sigma", digits=digits, model=model) if sigma else 0.0
            if certified:
                seconds += predict_seconds("enclosure", digits=digits, model=model)
            out.append(seconds)
        return out

    return predict


def _models_budget(
    args: argparse.Namespace, models: list, digits: int, what: str, *, sigma: bool = True
) -> list[float]:
    """Refuse collision models predicted over ``--max-seconds``; each model's prediction."""
    from ..cost.prediction import format_seconds

    per_model = _model_seconds([m for _, m in models], args.certified, sigma=sigma)
    limit = _max_seconds(args)
    predicted = per_model(digits)
    cheaper = [_fewer_digits(lambda d: sum(per_model(d)), digits, limit)]
    if args.certified and limit is not None:
        plain = sum(_model_seconds([m for _, m in models], False)(digits))
        if plain <= limit:
            cheaper.append(f"without --certified (~{format_seconds(plain)})")
    where = f"{models[0][1].name} at {digits} digits ({len(models)} points)"
    _budget(args, sum(predicted), f"{what} of {where}", cheaper)
    return predicted


def _args_model(p: argparse.ArgumentParser) -> None:
    """The collision-model options shared by ``sigma`` and ``table``."""
    p.add_argument(
        "--angle",
        default=None,
        help="impact-angle law w(mu) = mu^K on Eq. (g): power:K (K > 0 head-on, K < 0 grazing)",
    )
    p.add_argument("--masses", default=None, help="species masses m_k > 0, e.g. 1,10 (a mixture)")
    p.add_argument(
        "--fractions", default=None, help="number fractions, exact decimals summing to 1: 0.5,0.5"
    )
    p.add_argument("--radii", default=None, help="species radii R_k > 0 (default equal)")


def _cmd_sigma(args: argparse.Namespace) -> int:
    digits = _digits(args.digits)
    models = _models(args)
    if models is not None:  # each model's own law (CollisionModel.cost_hint)
        predicted = _models_budget(args, models, digits, "sigma")
        for (shown, model), seconds in zip(models, predicted, strict=True):
            args.predicted_seconds = seconds
            with _predicted_bar(seconds, "sigma"):
                _sigma_model_point(shown, model, digits, args, single=len(models) == 1)
        return 0
    axes = [_axis(t, n) for t, n in ((args.d, "d"), (args.lam, "lam"), (args.r, "r"))]
    points = [(d, lam, r) for d in axes[0] for lam in axes[1] for r in axes[2]]
    checked = [
        _params({"d": d[0], "lam": lam[0], "r": r[0]}, d[1], lam[1], r[1]) for d, lam, r in points
    ]  # every point validated before any work
    args.predicted_seconds = _sigma_budget(args, len(points), digits)
    for (d, lam, r), P in zip(points, checked, strict=True):
        with _predicted_bar(args.predicted_seconds, "sigma"):
            _sigma_point((d[0], lam[0], r[0]), P, digits, args, single=len(points) == 1)
    return 0


def _sigma_point(shown: tuple[str, str, str], P, digits: int, args, *, single: bool) -> None:
    import time

    from ..driven.exponent import sigma, sigma_bounds, sigma_enclosure

    start = time.perf_counter()
    text = mpmath.nstr(sigma(P, None, None, digits=digits), digits, strip_zeros=False)
    enc = sigma_enclosure(P, None, None, digits=digits) if args.certified else None
    seconds = time.perf_counter() - start
    lower = upper = None
    if enc is not None:
        lower = decimal_outward(enc.lower, digits + 5, "down")
        upper = decimal_outward(enc.upper, digits + 5, "up")
    d, lam, r = shown
    if args.json:
        out = {"d": d, "lam": lam, "r": r, "digits": digits, "sigma": text}
        if enc is not None:
            out |= {"lower": lower, "upper": upper}
        out |= {"predicted_seconds": args.predicted_seconds, "seconds": seconds}
        print(strict_json(out))
        return
    head = f"sigma(d={d}, lam={lam}, r={r}) = {text}"
    if not single:
        print(head + (f"  certified [{lower}, {upper}]" if enc is not None else ""))
        return
    lo, hi = sigma_bounds(P.d, P.lam)
    print(head)
    print(f"bounds: {_frac(lo)} <= sigma <= {_frac(hi)}")
    if enc is not None:
        print(f"certified: {lower} <= sigma <= {upper}  ({enc.method})")


# ------------------------------------------------------ collision models ----


CERTIFIED_MODELS = (
    "certified models: every model with an exponent (the paper's, soft potentials, power "
    "angle laws, laws of r, species mixtures); a velocity-dependent r has none"
)


def _model_wanted(args: argparse.Namespace) -> bool:
    """Whether the options spell a model other than the paper's ``0 <= lam <= 1``."""
    from ..collision import is_law_text

    if args.angle or args.masses or args.fractions or args.radii or is_law_text(args.r):
        return True
    return any(str(v).strip().startswith("-") for v in _items(args.lam))


def _models(args: argparse.Namespace) -> list[tuple[tuple[str, str, str], object]] | None:
    """The collision models of the options (every point built before any work), or None.

    None is the paper's model with ``0 <= lam <= 1``: its path and output stay
    exactly as they were.  Each point is read by the registry
    (:func:`~cascade_theory.collision.model_from_options`), as ``ct.sigma`` reads it.
    """
    from ..collision import is_law_text, model_from_options

    if not _model_wanted(args):
        return None
    if args.masses and (args.angle or is_law_text(args.r)):
        raise _UsageError(
            "cascade-theory: error: --masses combines with neither --angle nor a random --r "
            "(one model at a time)"
        )
    if args.angle and is_law_text(args.r):
        raise _UsageError(
            "cascade-theory: error: --angle combines with a number --r only (one model at a time)"
        )
    if (args.fractions or args.radii) and not args.masses:
        raise _UsageError("cascade-theory: error: --fractions and --radii need --masses")
    if args.masses and not args.fractions:
        raise _UsageError("cascade-theory: error: --masses needs --fractions (summing to 1)")
    rs = [(args.r.strip(), args.r.strip())] if is_law_text(args.r) else _axis(args.r, "r")
    axes = [_axis(args.d, "d"), _axis(args.lam, "lam"), rs]
    extra = {"angle": args.angle, "masses": args.masses}
    extra |= {"fractions": args.fractions, "radii": args.radii}
    out = []
    for d, lam, r in ((d, lam, r) for d in axes[0] for lam in axes[1] for r in axes[2]):
        shown = (d[0], lam[0], r[0])
        try:
            model = model_from_options(d[1], lam[1], r[1], **extra)
        except ParameterError as exc:  # name the value as the user typed it
            typed = dict(zip(("d", "lam", "r"), shown, strict=True))
            if exc.name not in typed:
                raise
            raise ParameterError(
                exc.name, typed[exc.name], exc.allowed, exc.reason, kind=exc.kind
            ) from None
        if args.certified and not model.certifiable:
            raise _UsageError(
                f"cascade-theory: error: --certified: the {model.name} model has no Arb root "
                f"function; {CERTIFIED_MODELS}"
            )
        out.append((shown, model))
    return out


def _model_enclosure(model, digits: int) -> tuple[str, str, str]:
    """``(lower, upper, method)`` of the model's certified enclosure, rounded outward."""
    from ..driven.exponent import sigma_enclosure

    enc = sigma_enclosure(model, digits=digits)
    lower = decimal_outward(enc.lower, digits + 5, "down")
    return lower, decimal_outward(enc.upper, digits + 5, "up"), enc.method


def _sigma_model_point(shown, model, digits: int, args, *, single: bool) -> None:
    import time

    from ..driven.exponent import sigma

    start = time.perf_counter()
    text = mpmath.nstr(sigma(model, digits=digits), digits, strip_zeros=False)
    enc = _model_enclosure(model, digits) if args.certified else None
    seconds = time.perf_counter() - start
    d, lam, r = shown
    if args.json:
        out = {"d": d, "lam": lam, "r": r, "digits": digits, "sigma": text}
        out["model"] = model.as_dict()
        if enc is not None:
            out |= {"lower": enc[0], "upper": enc[1]}
        out |= {"predicted_seconds": args.predicted_seconds, "seconds": seconds}
        print(strict_json(out))
        return
    head = f"sigma({model.name}: d={d}, lam={lam}, r={r}) = {text}"
    if not single:
        print(head + (f"  certified [{enc[0]}, {enc[1]}]" if enc is not None else ""))
        return
    print(head)
    print(f"model: {strict_json(model.as_dict())}")
    if enc is not None:
        print(f"certified: {enc[0]} <= sigma <= {enc[1]}  ({enc[2]})")


def _frac(x) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x} = {float(x):g}"


# -------------------------------------------------------------- phi and an ----
def _args_phi(p: argparse.ArgumentParser) -> None:
    p.add_argument("--x", required=True, help="x >= 0: a decimal or a power such as 2^-100 (list)")
    p.add_argument("--lam", required=True, help=LAM_HELP + "; here 0 < lam <= 1 (list)")
    p.add_argument(
        "--d",
        default="1",
        help="dimension (default 1: the paper's exact series; d > 1 or r > 0: the "
        "double-precision solver of cutoff_d, at most 10 digits)",
    )
    p.add_argument("--r", default="0", help="restitution coefficient, 0 <= r < 1 (default 0)")
    p.add_argument("--digits", default=None, help="significant digits (default 30; 10 for d > 1)")
    p.add_argument("--json", action="store_true", help="print JSON (one line per point)")
    _add_method(p, "the saddle point of 1 - phi with an error bound, for tiny x and small lam")
    _add_max_seconds(p)


METHODS = ("exact", "asymptotic", "auto")


def _add_method(p: argparse.ArgumentParser, asymptotic: str) -> None:
    p.add_argument(
        "--method",
        default="auto",
        help=f"exact, asymptotic ({asymptotic}) or auto (default: exact when predicted "
        f"within --max-seconds, else {AUTO_SECONDS:g} s; asymptotic otherwise)",
    )


def _method(args: argparse.Namespace) -> str:
    if args.method not in METHODS:
        raise ParameterError("method", args.method, "one of " + ", ".join(METHODS))
    return args.method


@dataclass(frozen=True)
class _Choice:
    """One point's method and its predicted seconds (exact and asymptotic, if available)."""

    method: str
    predicted: float
    exact: float
    asymptotic: float | None


def _choose(args: argparse.Namespace, exact: float, asymptotic: float | None) -> _Choice:
    """``--method``: auto is exact when its prediction fits the budget."""
    method = _method(args)
    if method == "asymptotic" and asymptotic is None:
        raise ParameterError("method", "asymptotic", "exact or auto here (no asymptotic form)")
    if method == "auto":
        limit = _max_seconds(args) or AUTO_SECONDS
        method = "exact" if asymptotic is None or exact <= limit else "asymptotic"
    return _Choice(method, exact if method == "exact" else asymptotic, exact, asymptotic)


def _method_cheaper(choices: list[_Choice], predict_exact, digits: int, args) -> list[str]:
    from ..cost.prediction import format_seconds

    cheaper = []
    if all(c.method == "exact" for c in choices):
        cheaper.append(_fewer_digits(predict_exact, digits, _max_seconds(args)))
        if all(c.asymptotic is not None for c in choices):
            asym = sum(c.asymptotic for c in choices)
            cheaper.append(f"--method asymptotic (~{format_seconds(asym)}, with an error bound)")
    return cheaper


def _phi_choice(x: str, lam: str, digits: int, args) -> _Choice:
    from ..cooling.cutoff import check_lam, parse_x
    from ..cost.prediction import predict_seconds

    where = {"x": x, "lam": lam, "digits": digits}
    if _method(args) == "asymptotic":
        exact = float("inf")  # not needed: skip the plan
    else:
        exact = predict_seconds("phi", **where) + predict_seconds("one_minus_phi", **where)
    lam_v, xv = float(check_lam(lam)), parse_x(x)
    with mpmath.workdps(20):
        small = xv == 0 or lam_v * mpmath.log(xv) < -mpmath.log(2**lam_v - 1)
    asym = predict_seconds("one_minus_phi_asymptotic", **where) if small else None
    return _choose(args, exact, asym)


def _cmd_phi(args: argparse.Namespace) -> int:
    from ..cooling.cutoff import check_lam, parse_x
    from ..core.params import Params
    from ..cost.prediction import predict_seconds

    P = Params(args.d, 1, _exact_r(args.r))
    exact_1d = P.d == 1 and P.r == 0
    digits = _digits(args.digits if args.digits is not None else ("30" if exact_1d else "10"))
    xs, lams = _items(args.x), _items(args.lam)
    for x in xs:
        parse_x(x)
    for lam in lams:
        check_lam(lam)
    if not exact_1d:  # double precision: one solve of cutoff_d per lam, seconds each
        if _method(args) == "asymptotic":
            raise ParameterError("method", "asymptotic", "exact or auto for d > 1 or r > 0")
        for x, lam, predicted in _phi_d_budget(args, xs, lams, P, digits):
            _phi_d_point(x, lam, P, digits, args.json, predicted)
        return 0
    points = [(x, lam) for x in xs for lam in lams]
    choices = [_phi_choice(x, lam, digits, args) for x, lam in points]

    def predict_exact(d: int) -> float:
        return sum(
            predict_seconds(kind, x=x, lam=lam, digits=d)
            for x, lam in points
            for kind in ("phi", "one_minus_phi")
        )

    cheaper = _method_cheaper(choices, predict_exact, digits, args)
    _budget(args, sum(c.predicted for c in choices), f"phi at {digits} digits", cheaper)
    for (x, lam), choice in zip(points, choices, strict=True):
        with _predicted_bar(choice.predicted, f"phi ({choice.method})"):
            _phi_point(x, lam, digits, args.json, single=len(points) == 1, choice=choice)
    return 0


def _exact_r(text: str):
    """``--r`` read exactly (decimals, ratios and sums such as ``1-1e-50``)."""
    from ..driven.sweep import parse_exact

    return parse_exact(text, "r")


def _phi_d_budget(args: argparse.Namespace, xs: list, lams: list, P, digits: int) -> list:
    """Refuse ``phi`` in d > 1 over ``--max-seconds``: ``(x, lam, predicted)`` of each point.

    ``cutoff_d`` solves once per ``lam`` (cached): a point's prediction is one
    solve for the first ``x`` of its ``lam``, nothing for the others.
    """
    from ..cooling.cutoff import check_lam
    from ..cooling.cutoff_d import MAX_DIGITS_D, check_cutoff_d
    from ..cost.prediction import format_seconds, predict_seconds

    if digits > MAX_DIGITS_D:  # the solver's own checks, before the prediction
        raise ParameterError("digits", digits, f"1 <= digits <= {MAX_DIGITS_D} (double precision)")
    for lam in lams:
        check_cutoff_d(lam, args.d, P.r)  # d as typed, in the error
    one = predict_seconds("phi_d", d=P.d)
    seen: set = set()
    points = []
    for x in xs:  # the order of the output
        for lam in lams:
            new = check_lam(lam) not in seen
            seen.add(check_lam(lam))
            points.append((x, lam, one if new else 0.0))
    limit = _max_seconds(args)
    cheaper = []
    if len(seen) > 1 and limit is not None and one <= limit:
        cheaper.append(f"one --lam at a time (~{format_seconds(one)} each)")
    where = f"d = {P.d}, r = {P.r}, {len(seen)} solve{'s' if len(seen) > 1 else ''} of cutoff_d"
    _budget(args, one * len(seen), f"phi ({where})", cheaper)
    return points


def _phi_d_point(x_text: str, lam: str, P, digits: int, as_json: bool, predicted: float) -> None:
    import time

    from ..cooling.cutoff import parse_x
    from ..cooling.cutoff_d import one_minus_phi_d, phi_d

    x = parse_x(x_text)
    start = time.perf_counter()
    with _predicted_bar(predicted, "phi (cutoff_d)"):
        value = phi_d(x, lam, P.d, P.r, digits=digits)
    phi_text = mpmath.nstr(value, digits, strip_zeros=False)
    try:
        omp_text = mpmath.nstr(one_minus_phi_d(x, lam, P.d, P.r, digits=digits), digits)
    except ParameterError:  # below the solution's x_min: 1 - phi only as a power law
        omp_text = None
    seconds = time.perf_counter() - start
    if as_json:
        out = {"x": x_text, "lam": lam, "d": str(P.d), "r": str(P.r), "digits": digits}
        out.update({"phi": phi_text, "one_minus_phi": omp_text, "method": "cutoff_d"})
        out |= {"predicted_seconds": predicted, "seconds": seconds}
        print(strict_json(out))
        return
    print(f"phi(x={x_text}, lam={lam}, d={P.d}, r={P.r}) = {phi_text}")
    if omp_text is not None:
        print(f"1 - phi = {omp_text}")
    print("method: Chebyshev collocation of the d-dimensional cut-off equation (docs/cooling.md)")


def _phi_point(x_text: str, lam: str, digits: int, as_json: bool, *, single: bool, choice) -> None:
    import time

    from ..cooling.cutoff import cutoff_series, parse_x

    if choice.method == "asymptotic":
        _phi_asymptotic_point(x_text, lam, digits, as_json, single=single, choice=choice)
        return
    x = parse_x(x_text)
    start = time.perf_counter()
    value = cutoff_series(x, lam, kind="phi", digits=digits)
    tail = cutoff_series(x, lam, kind="one_minus_phi", digits=digits)
    seconds = time.perf_counter() - start
    phi_text = mpmath.nstr(value.value, digits, strip_zeros=False)
    omp_text = mpmath.nstr(tail.value, digits, strip_zeros=False)
    if as_json:
        out = {
            "x": x_text,
            "lam": lam,
            "digits": digits,
            "phi": phi_text,
            "one_minus_phi": omp_text,
            "working_dps": {"phi": value.working_dps, "one_minus_phi": tail.working_dps},
            "method": "exact",
            "predicted_seconds": choice.predicted,
            "seconds": seconds,
        }
        print(strict_json(out))
    elif not single:
        print(f"phi(x={x_text}, lam={lam}) = {phi_text}  1 - phi = {omp_text}")
    else:
        print(f"phi(x={x_text}, lam={lam}) = {phi_text}")
        print(f"1 - phi = {omp_text}")
        print(
            f"working precision: {value.working_dps} and {tail.working_dps} digits "
            f"(cancellation depth {tail.depth:.0f} digits for 1 - phi)"
        )
        print("method: exact (the series of Eq. (phix-g), confirmed at a second precision)")


def _shown(value, bound, digits: int) -> tuple[str, str]:
    """``value`` to the digits ``bound`` supports, and the bound on the printed text (rounded up).

    The printed bound adds the rounding of the printed value, so it bounds the text's error.
    """
    with mpmath.workdps(digits + 20):
        rel = bound / abs(value) if value != 0 else mpmath.mpf(0)
        shown = digits if rel == 0 else min(digits, max(1, int(mpmath.floor(-mpmath.log10(rel)))))
        text = mpmath.nstr(value, shown, strip_zeros=False)
        total = bound + abs(mpmath.mpf(text) - value)
    return text, _two_digits_up(total)


def _two_digits_up(x) -> str:
    """``x > 0`` to two significant digits, rounded up (fast at any exponent, e.g. 1e-1354000)."""
    if x == 0:
        return "0"
    with mpmath.workdps(30):
        x = mpmath.mpf(x) * (1 + mpmath.mpf(10) ** -25)  # past the 30-digit rounding
        e = int(mpmath.floor(mpmath.log10(x)))
        lead = int(mpmath.ceil(x / mpmath.mpf(10) ** (e - 1)))
        if lead >= 100:
            lead, e = 10, e + 1
    return f"{lead // 10}.{lead % 10}e{e}"


def _phi_asymptotic_point(x_text: str, lam: str, digits: int, as_json: bool, *, single, choice):
    import time

    from ..cooling.asymptotics import one_minus_phi_asymptotic

    start = time.perf_counter()
    tail = one_minus_phi_asymptotic(x_text, lam, digits=digits)
    seconds = time.perf_counter() - start
    with mpmath.workdps(digits + 10):
        value = 1 - tail.value  # phi, with the same absolute error bound
    phi_text, phi_bound = _shown(value, tail.bound, digits)
    omp_text, omp_bound = _shown(tail.value, tail.bound, digits)
    rel = tail.relative_bound
    if as_json:
        out = {"x": x_text, "lam": lam, "digits": digits, "phi": phi_text}
        out |= {"one_minus_phi": omp_text, "method": "asymptotic", "method_detail": tail.method}
        out |= {"error_bound": {"phi": phi_bound, "one_minus_phi": omp_bound}}
        out |= {"relative_error_bound_one_minus_phi": rel}
        out |= {"predicted_seconds": choice.predicted, "seconds": seconds}
        print(strict_json(out))
        return
    if not single:
        print(
            f"phi(x={x_text}, lam={lam}) = {phi_text}  1 - phi = {omp_text}  "
            f"(asymptotic, |error| <= {phi_bound} and {omp_bound})"
        )
        return
    print(f"phi(x={x_text}, lam={lam}) = {phi_text}  (|error| <= {phi_bound})")
    print(f"1 - phi = {omp_text}  (|error| <= {omp_bound})")
    print(f"method: asymptotic, {tail.method} (docs/asymptotic.md)")
    print(
        f"error bound: relative {rel:.2g} in 1 - phi before rounding; printed digits are all "
        "supported by it"
    )


def _args_an(p: argparse.ArgumentParser) -> None:
    p.add_argument("--n", required=True, help="index n >= 1 (list: 1,2,3)")
    p.add_argument("--lam", required=True, help=LAM_HELP + "; here 0 < lam <= 1 (list)")
    p.add_argument("--digits", default="30", help="significant digits (default 30)")
    p.add_argument("--json", action="store_true", help="print JSON (one line per point)")
    _add_method(p, "large n: (q; q)_(n-1) -> (q; q)_oo, with a rigorous bound")
    _add_max_seconds(p)


def _cmd_an(args: argparse.Namespace) -> int:
    from ..cooling.cutoff import check_lam
    from ..cost.prediction import predict_seconds

    digits = _digits(args.digits)
    ns = [_int_arg("n", n) for n in _items(args.n)]
    lams = _items(args.lam)
    for lam in lams:
        check_lam(lam)
    points = [(n, lam) for n in ns for lam in lams]
    choices = []
    for n, lam in points:
        where = {"n": n, "lam": lam, "digits": digits}
        exact = predict_seconds("a_n", **where)
        choices.append(_choose(args, exact, predict_seconds("a_n_asymptotic", **where)))

    def predict_exact(d: int) -> float:
        return sum(predict_seconds("a_n", n=n, lam=lam, digits=d) for n, lam in points)

    cheaper = _method_cheaper(choices, predict_exact, digits, args)
    _budget(args, sum(c.predicted for c in choices), f"a_n at {digits} digits", cheaper)
    for (n, lam), choice in zip(points, choices, strict=True):
        with _predicted_bar(choice.predicted, f"a_{n} ({choice.method})"):
            _an_point(n, lam, digits, args.json, choice)
    return 0


def _an_point(n: int, lam: str, digits: int, as_json: bool, choice: _Choice) -> None:
    import time

    from ..cooling.asymptotics import a_n_asymptotic
    from ..cooling.cutoff import a_n

    start = time.perf_counter()
    res = None
    if choice.method == "exact":
        text = mpmath.nstr(a_n(n, lam, digits=digits), digits, strip_zeros=False)
    else:
        res = a_n_asymptotic(n, lam, digits=digits)
        text, bound = _shown(res.value, res.bound, digits)
    seconds = time.perf_counter() - start
    if as_json:
        out = {"n": n, "lam": lam, "digits": digits, "a_n": text, "method": choice.method}
        if res is not None:
            out |= {"error_bound": bound, "relative_error_bound": res.relative_bound}
            out |= {"method_detail": res.method}
        out |= {"predicted_seconds": choice.predicted, "seconds": seconds}
        print(strict_json(out))
    elif res is None:
        print(f"a_{n}(lam={lam}) = {text}")
    else:
        print(
            f"a_{n}(lam={lam}) = {text}  (asymptotic, {res.method}; "
            f"|error| <= {bound}, relative {res.relative_bound:.2g} before rounding)"
        )


# ------------------------------------------------------------ JSON timing ----
def _timed(fn: Callable, *args, **kwargs) -> tuple[object, float]:
    """``fn(*args, **kwargs)`` and its wall time in seconds."""
    import time

    start = time.perf_counter()
    value = fn(*args, **kwargs)
    return value, time.perf_counter() - start


def _with_timing(record: dict, predicted: float, seconds: float) -> dict:
    """A JSON record with the cost model's prediction and the measured time (issue 16)."""
    return record | {"predicted_seconds": predicted, "seconds": seconds}


# ----------------------------------------------------------------- tables ----
def _args_table(p: argparse.ArgumentParser) -> None:
    p.add_argument("--d", default=None, help="list and/or ranges, e.g. 2,3 or 1:5:1")
    p.add_argument("--lam", default=None, help="list and/or ranges, e.g. 0,0.5,1; " + LAM_HELP)
    p.add_argument(
        "--r",
        default=None,
        help="list and/or ranges, e.g. 0:0.9:0.1 or 1-1e-50; or uniform:LO:HI, beta:A:B",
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
    _add_max_seconds(p)
    p.add_argument(
        "--binary-mixtures",
        action="store_true",
        help="the certified table of binary mixtures (tables/sigma-binary-mixtures.*: "
        "d = 2, 3; lam = 0, 1; r = 0, 0.5; m2/m1 = 1, 2, 5, 10, 100; x1 = 0.1, 0.5, 0.9)",
    )
    _args_model(p)


def _cmd_table(args: argparse.Namespace) -> int:
    from contextlib import nullcontext

    from ..driven.sweep import grid_points, parse_axis
    from ..outputs.tables import FORMATS, sigma_table

    if args.format not in FORMATS:
        raise ParameterError("format", args.format, "one of " + ", ".join(FORMATS))
    _table_json_supported(args)
    if args.binary_mixtures:
        return _binary_table(args)
    missing = [f"--{n}" for n in ("d", "lam", "r") if getattr(args, n) is None]
    if missing:
        raise _UsageError(
            "cascade-theory table: the following arguments are required: " + ", ".join(missing)
        )
    digits = _table_digits(args)
    if _models(args) is not None:
        return _model_table(args, digits)
    axes = [parse_axis(t, n) for t, n in ((args.d, "d"), (args.lam, "lam"), (args.r, "r"))]
    points = grid_points(*axes)  # refuse out-of-domain points before any work
    workers = _workers(args.workers)
    predicted = _table_budget(args, len(points), digits, workers)
    out = _out_path(args.out, "out")
    # Only a terminal shows the bar: elsewhere rich's import (about 30 ms) is serial start-up.
    bar, update = _progress_bar("sigma grid") if sys.stderr.isatty() else (nullcontext(), None)
    with bar:
        table, seconds = _timed(
            sigma_table,
            *axes,
            digits=digits,
            certified=args.certified,
            workers=workers,
            progress=update,
        )
    _write_table(args, table, out, _with_timing({"digits": digits}, predicted, seconds))
    return 0


def _table_digits(args: argparse.Namespace) -> int:
    """``--digits`` (default 15); past ``MAX_DIGITS`` the refusal gives the predicted time."""
    from ..cost.prediction import check_digits_ceiling

    text = args.digits if args.digits is not None else "15"
    return check_digits_ceiling(_int_arg("digits", text))


def _table_json_supported(args: argparse.Namespace) -> None:
    """``--json`` covers every table but the fixed binary-mixture grid (refused before work)."""
    if not args.json:
        return
    if args.binary_mixtures:
        raise _UsageError(
            "cascade-theory: error: --json is not available with --binary-mixtures; "
            "use --format csv (it carries lower and upper)"
        )


def _write_table(args: argparse.Namespace, table, out: Path | None, timing: dict) -> None:
    """The table as ``--json`` (with ``timing``) or in ``--format``, to ``out`` or stdout."""
    from ..core.atomic import write_atomic
    from ..outputs.tables import render, table_records

    if args.json:
        record = {"table": table.name, "method": table.method, "certified": args.certified}
        record |= {"rows": table_records(table)} | timing
        text = strict_json(record) + "\n"
    else:
        text = render(table, args.format)
    if out is not None:
        write_atomic(out, text)
    else:
        sys.stdout.write(text)


def _table_budget(
    args: argparse.Namespace, points: int, digits: int, workers: int | None
) -> float | None:
    """Refuse a table predicted over ``--max-seconds``; return the prediction (seconds).

    ``None`` when nothing would use the prediction (no budget, no ``--json``, no terminal):
    its machine factor costs about 50 ms of serial start-up.
    """
    if _max_seconds(args) is None and not getattr(args, "json", False):
        if not sys.stderr.isatty():
            return None
    from ..cost.prediction import predict_seconds

    cores = workers if workers is not None else (os.cpu_count() or 1)

    def predict(d: int) -> float:
        where = {"points": points, "digits": d, "certified": args.certified}
        return predict_seconds("table", **where, workers=cores)

    cheaper = [_fewer_digits(predict, digits, _max_seconds(args))]
    if cores < (os.cpu_count() or 1):
        cheaper.append(f"--workers {os.cpu_count()}")
    predicted = predict(digits)
    _budget(args, predicted, f"a table of {points} points at {digits} digits", cheaper)
    return predicted


def _binary_table(args: argparse.Namespace) -> int:
    """``table --binary-mixtures``: the committed certified table of binary mixtures."""
    from ..core.atomic import write_atomic
    from ..outputs.mixture_table import binary_mixture_table, render_binary_table

    given = [f"--{n}" for n in ("d", "lam", "r", "angle", "masses", "fractions", "radii")]
    given = [n for n in given if getattr(args, n[2:]) is not None]
    if given:
        raise _UsageError(
            "cascade-theory: error: --binary-mixtures has a fixed grid; drop " + ", ".join(given)
        )
    digits = _digits(args.digits if args.digits is not None else "20")
    args.certified = True  # the committed table is certified: 120 two-species points
    _table_budget(args, 120, digits, 1)
    out = _out_path(args.out, "out")
    fmt = {"latex": "tex", "csv": "csv", "markdown": "md"}[args.format]
    text = render_binary_table(binary_mixture_table(digits=digits), fmt, digits)
    if out is not None:
        write_atomic(out, text)
    else:
        sys.stdout.write(text)
    return 0


def _model_table(args: argparse.Namespace, digits: int) -> int:
    """``table`` with collision-model options: one row per model, on ``--workers``."""
    from contextlib import nullcontext

    from ..outputs.tables import model_table

    pairs = _models(args)  # every point validated before any work
    workers = _workers(args.workers)
    predicted = None
    if _max_seconds(args) is not None or sys.stderr.isatty():  # else no one reads it
        # certified rows compute the enclosure only (its own sigma included)
        each = _models_budget(args, pairs, digits, "a table", sigma=not args.certified)
        predicted = sum(each)
    models = [model for _, model in pairs]
    out = _out_path(args.out, "out")
    bar, update = _progress_bar("sigma models") if sys.stderr.isatty() else (nullcontext(), None)
    with bar:
        table, seconds = _timed(
            model_table,
            models,
            digits=digits,
            certified=args.certified,
            workers=workers,
            progress=update,
        )
    _write_table(args, table, out, _with_timing({"digits": digits}, predicted, seconds))
    return 0


def _args_tables(p: argparse.ArgumentParser) -> None:
    p.add_argument("--write", action="store_true", help="regenerate the files")
    p.add_argument("--dir", default="tables", help="the folder (default tables)")
    p.add_argument("--workers", default=None, help="processes (default: one per core)")


def _cmd_tables(args: argparse.Namespace) -> int:
    from ..outputs.tables import changed_tables, publication_tables, write_tables

    if not args.write and not Path(args.dir).is_dir():
        raise _UsageError(
            f"cascade-theory: error: no {args.dir}/ folder here: run inside the repository "
            "(or pass --dir FOLDER, or --write to create the tables)"
        )
    if args.write:
        _out_path(args.dir, "dir", folder=True)
    bar, update = _progress_bar("publication tables")
    with bar:
        tables = publication_tables(workers=_workers(args.workers), progress=update)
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


# ------------------------------------------------------------------ checks ----
def _args_verify(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--markdown", action="store_true", help="print the Markdown report")
    p.add_argument(
        "--status",
        action="append",
        choices=STATUSES,
        default=None,
        help="show only claims with this status (repeatable), e.g. --status disagrees",
    )


def _checked_claims(quiet: bool) -> list:
    from ..claims import check_all

    if quiet:
        return check_all()
    from rich.progress import Progress

    with Progress(transient=True, console=_console(stderr=True)) as bar:
        task = bar.add_task("checking claims", total=None)
        return check_all(progress=lambda cid: bar.update(task, description=cid))


def _cmd_verify(args: argparse.Namespace) -> int:
    claims = _checked_claims(args.json or args.markdown)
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
    else:
        _print_claims(claims, summary)
    return 0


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
    console = _console()
    console.print(table)
    for status, tag in (("disagrees", "bold red"), ("qualified", "cyan")):
        for c in claims:
            if c.status == status:
                note = " (qualified)" if status == "qualified" else ""
                console.print(f"[{tag}]{escape(c.id)}[/]{note}: {escape(c.explanation)}")
    console.print(
        f"{summary['agrees']} agree, {summary['qualified']} hold with a qualification, "
        f"{summary['disagrees']} disagree, "
        f"{summary['unverifiable']} unverifiable, of {summary['total']} claims"
    )


def _args_prove(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")


def _cmd_prove(args: argparse.Namespace) -> int:
    from ..driven.symbolic import prove_all

    if args.json:
        results = prove_all()
    else:
        from rich.progress import Progress

        with Progress(transient=True, console=_console(stderr=True)) as bar:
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

    table = Table(title="Symbolic suite (sympy proofs, Arb-certified signs)", show_lines=True)
    for col in ("id", "section", "status", "time (s)", "shown"):
        table.add_column(col, overflow="fold")
    style = {"proved": "green", "certified": "green", "checked": "cyan", "failed": "bold red"}
    for r in results:
        status = f"[{style.get(r.status, 'yellow')}]{escape(r.status)}[/]"
        table.add_row(escape(r.id), escape(r.section), status, f"{r.seconds:.2f}", escape(r.shown))
    console = _console()
    console.print(table)
    for r in results:
        if r.qualification:
            console.print(f"[cyan]{escape(r.id)}[/]: {escape(r.qualification)}")
    console.print(f"{len(results) - failed} of {len(results)} established in {total:.1f} s")


def _args_docs(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--write", action="store_true", help="write docs/api.md and docs/verification.md"
    )
    p.add_argument("--check", action="store_true", help="check that they are current (the default)")


def _cmd_docs(args: argparse.Namespace) -> int:
    from ..claims import check_all, ledger_markdown
    from ..core.atomic import write_atomic
    from ..outputs.apidoc import api_markdown

    files = {
        Path("docs/api.md"): api_markdown(),
        Path("docs/verification.md"): ledger_markdown(check_all()),
    }
    if args.write:
        for path, text in files.items():
            print(write_atomic(_out_path(str(path), "write"), text))
        return 0
    stale = [str(p) for p, text in files.items() if not p.exists() or p.read_text("utf-8") != text]
    if stale:
        print(f"cascade-theory: out of date: {', '.join(stale)}", file=sys.stderr)
        return 1
    print("docs/api.md and docs/verification.md are current")
    return 0


# ----------------------------------------------------------------- figures ----
def _args_plot(p: argparse.ArgumentParser) -> None:
    p.add_argument("name", nargs="?", help="the figure (see --list)")
    p.add_argument("--out", default=None, help="file (.png, .pdf or .svg); default NAME.png")
    p.add_argument("--list", action="store_true", help="list the figures")
    p.add_argument("--d", default=None, help="sigma-vs-r: comma-separated dimensions (default 3,2)")
    p.add_argument(
        "--lam", default=None, help="sigma-vs-r: comma-separated lam (default 1,0); " + LAM_HELP
    )
    p.add_argument(
        "--result",
        default=None,
        help="simulation: the result.json written by simulate --out",
    )


_SIMULATION_FIGURE = "the figure of a simulation result (--result DIR/result.json)"


def _cmd_plot(args: argparse.Namespace) -> int:
    from ..outputs.plots import FIGURES

    if not args.name and not args.list and (args.out or args.d or args.lam or args.result):
        raise _UsageError(
            "cascade-theory: error: plot needs a figure name before its options "
            "(cascade-theory plot --list shows them)"
        )
    if args.list or not args.name:
        for name, (_, what) in FIGURES.items():
            print(f"{name:14s} {what}")
        print(f"{'simulation':14s} {_SIMULATION_FIGURE}")
        return 0
    if args.name != "simulation" and args.name not in FIGURES:
        raise ParameterError("figure", args.name, "one of " + ", ".join([*FIGURES, "simulation"]))
    _plot_options_apply(args)
    out = _figure_path(args.out or f"{args.name}.png", "out")
    if args.name == "simulation":
        for path in _plot_simulation(args.result, out):
            print(path)
        return 0
    kwargs = {}
    if args.d is not None:
        kwargs["ds"] = _items(args.d)
    if args.lam is not None:
        kwargs["lams"] = _items(args.lam)
    print(FIGURES[args.name][0](out, **kwargs))
    return 0


def _plot_options_apply(args: argparse.Namespace) -> None:
    """Refuse options that the chosen figure does not take (before any work)."""
    if args.name != "sigma-vs-r" and (args.d is not None or args.lam is not None):
        raise _UsageError(
            f"cascade-theory: error: --d and --lam apply to sigma-vs-r, not {args.name}"
        )
    if args.name == "simulation" and args.result is None:
        raise _UsageError("cascade-theory: error: plot simulation needs --result DIR/result.json")
    if args.name != "simulation" and args.result is not None:
        raise _UsageError(f"cascade-theory: error: --result applies to simulation, not {args.name}")
    for d in _items(args.d) if args.d is not None else ["3"]:
        for lam in _items(args.lam) if args.lam is not None else ["1"]:
            _params({"d": d, "lam": lam}, d, lam, 0)  # every curve checked before drawing


def _plot_simulation(result_path: str, out: Path) -> list[Path]:
    """Redraw a saved simulation result in the format of ``out``."""
    import json

    from ..sim.report import plot_result

    try:
        data = json.loads(Path(result_path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise _UsageError(
            f"cascade-theory: error: cannot read --result {result_path}: {reason}"
        ) from None
    if not isinstance(data, dict) or "scene" not in data:
        raise ParameterError("result", result_path, "a result.json written by simulate --out")
    return plot_result(data, out)


def _args_explore(p: argparse.ArgumentParser) -> None:
    p.add_argument("--d", default="3", help="initial d (1 to 10)")
    p.add_argument("--lam", default="1", help="initial lam (0 to 1); " + LAM_HELP)
    p.add_argument("--r", default="0.5", help="initial r (0 to 0.999)")
    p.add_argument("--save", default=None, help="render headless to this file (png, pdf, svg)")
    p.add_argument(
        "--mixture",
        action="store_true",
        help="the model view: sigma of a binary mixture against mass ratio and composition",
    )
    p.add_argument("--mass-ratio", default="10", help="with --mixture: initial m2/m1 (0.01 to 100)")
    p.add_argument("--x1", default="0.5", help="with --mixture: initial fraction x1 (0.01 to 0.99)")


def _has_display() -> bool:
    """Whether a window can open: a display server (on Linux) and an interactive backend."""
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        return False
    import matplotlib
    from matplotlib import rcsetup

    backend = matplotlib.get_backend().lower()
    return backend not in {b.lower() for b in rcsetup.non_interactive_bk}


def _cmd_explore(args: argparse.Namespace) -> int:
    from ..outputs.explore import Explorer, MixtureExplorer

    save = _figure_path(args.save, "save") if args.save else None
    if save is None and not _has_display():
        raise _UsageError(
            "cascade-theory: error: no display to open the explorer window; "
            "render it to a file with --save FILE (.png, .pdf or .svg)"
        )
    if args.mixture:
        explorer = MixtureExplorer(
            args.d, args.lam, args.r, mass_ratio=args.mass_ratio, x1=args.x1,
            interactive=save is None,
        )  # fmt: skip
    else:
        explorer = Explorer(args.d, args.lam, args.r, interactive=save is None)
    if save is not None:
        print(explorer.save(save))
    else:  # pragma: no cover - needs a display
        explorer.show()
    return 0


# ------------------------------------------------------------- simulations ----
def _args_simulate(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="path or built-in name (see: cascade-theory scenes)")
    p.add_argument("--json", action="store_true", help="print JSON (strict: no NaN)")
    p.add_argument(
        "--out", default=None, help="folder for result.json, histogram.csv and the figure"
    )
    p.add_argument(
        "--figure",
        default="distribution.png",
        help="file name of the figure in --out; its type follows the suffix (.png, .pdf, .svg)",
    )
    p.add_argument(
        "--replicas",
        default=None,
        help="run N independent replicas (seeds derived from the scene's seed) and combine "
        "them into one interval (--out: ensemble.json)",
    )
    p.add_argument(
        "--workers", default=None, help="processes for --replicas (default: one per core)"
    )
    _add_max_seconds(p)


def _as_mapping(result) -> dict:
    import dataclasses

    if dataclasses.is_dataclass(result) and not isinstance(result, type):
        return dataclasses.asdict(result)
    return dict(result)


def _cmd_simulate(args: argparse.Namespace) -> int:
    from ..sim.run import simulate
    from ..sim.scene import load_scene

    scene = load_scene(args.scene)  # validated before anything runs
    _check_figure_name(args.figure)
    if args.replicas is None and args.workers is not None:
        raise _UsageError("cascade-theory simulate: --workers needs --replicas")
    if args.replicas is not None:
        args.replicas = _int_arg("replicas", args.replicas)  # checked before the budget reads it
        if args.workers is not None:
            args.workers = _workers(args.workers)
    _simulate_budget(args, scene)
    if args.replicas is not None:
        return _simulate_replicas(args, scene)
    out = _out_path(args.out, "out", folder=True)
    bar, update = _progress_bar(f"simulating {scene.name}")
    with bar:
        result = simulate(scene, progress=update)
    if out is not None:
        from ..sim.report import write_result

        write_result(result, out, figure=args.figure)
    data = _as_mapping(result)
    if data.get("partial"):
        data.setdefault(  # the engine's own reason, when it gives one, says more
            "partial_reason",
            "interrupted (SIGINT): every value describes the run up to the interruption; "
            "values that could not be measured are null",
        )
    print(strict_json(data) if args.json else _summary(data))
    if data.get("partial"):
        print("cascade-theory: interrupted; the results above are partial", file=sys.stderr)
        return 130
    return 0


def _check_figure_name(name: str) -> None:
    """``--figure``: a bare file name whose suffix is a figure format (checked before the run)."""
    from pathlib import Path

    from ..outputs.plots import FORMATS

    if Path(name).name != name or Path(name).suffix.lower() not in FORMATS:
        raise ParameterError("figure", name, "a file name ending in " + ", ".join(FORMATS))


def _simulate_replicas(args: argparse.Namespace, scene) -> int:
    """``simulate --replicas N``: independent replicas in parallel, one combined interval."""
    from ..sim.run import MAX_REPLICAS, simulate_ensemble

    replicas = _int_arg("replicas", args.replicas)
    if not 2 <= replicas <= MAX_REPLICAS:
        raise ParameterError("replicas", args.replicas, f"an integer from 2 to {MAX_REPLICAS}")
    workers = _workers(args.workers)
    out = _out_path(args.out, "out", folder=True)
    data = simulate_ensemble(scene, replicas, workers=workers).combined
    if out is not None:
        from ..core.atomic import write_atomic

        write_atomic(out / "ensemble.json", strict_json(data) + "\n")
    print(strict_json(data) if args.json else _ensemble_summary(data))
    return 0


def _ensemble_summary(data: dict) -> str:
    name = data["scene"]["scene"]["name"]
    lines = [f"scene {name} ({data['engine']}), {data['replicas']} replicas"]
    for row in data["per_replica"]:
        est = row["sigma_estimate"]
        lines.append(f"  seed {row['seed']}: sigma = {est:.5f}" if est is not None else
                     f"  seed {row['seed']}: no exponent")  # fmt: skip
    if "sigma_estimate" in data:
        lo, hi = data["sigma_ci"]
        lines.append(
            f"  combined sigma = {data['sigma_estimate']:.5f}  95% CI [{lo:.5f}, {hi:.5f}]  "
            f"theory {data['sigma_theory']:.5f}  (heterogeneity p = {data['heterogeneity_p']:.3g})"
        )
    for key, why in (data.get("reasons") or {}).items():
        lines.append(f"  {key}: {why}")
    return "\n".join(lines)


def _simulate_budget(args: argparse.Namespace, scene) -> None:
    from ..cost.prediction import predict_seconds

    where = {"replicas": getattr(args, "replicas", None), "workers": getattr(args, "workers", None)}
    cheaper = ["a scene with fewer particles or lines, or a shorter duration"]
    if scene.name + "-quick" in _builtin_names():
        cheaper.insert(0, f"the scene {scene.name}-quick")
    _budget(args, predict_seconds("simulate", scene=scene, **where), f"scene {scene.name}", cheaper)


def _builtin_names() -> set[str]:
    from ..sim.scene import builtin_scenes

    return set(builtin_scenes())


_SUMMARY_KEYS = (
    "collisions",
    "events",
    "lines",
    "acceptance",
    "collisions_per_second",
    "wall_seconds",
    "v0",
    "V",
    "energy_ledger_error",
)


def _summary(result: dict) -> str:
    lines = [f"scene {result['scene']['scene']['name']} ({result['engine']})"]
    for key in _SUMMARY_KEYS:
        if key in result:
            value = result[key]
            lines.append(
                f"  {key}: {value:.6g}" if isinstance(value, float) else f"  {key}: {value}"
            )
    if "sigma_estimate" in result:
        lo, hi = result["sigma_ci"]
        theory = result.get("sigma_theory")  # absent for a model without one exponent
        lines.append(
            f"  sigma = {result['sigma_estimate']:.5f}  95% CI [{lo:.5f}, {hi:.5f}]  theory "
            f"{'none' if theory is None else f'{theory:.5f}'}  (fit window "
            f"{result['fit_window'][0]:.3g} .. {result['fit_window'][1]:.3g}, "
            f"{result['batches']} batches)"
        )
    asks_tail = result.get("scene", {}).get("observe", {}).get("tail_exponent")
    if "fit_error" in result:
        lines.append(f"  tail exponent: {result['fit_error']}")
    elif result.get("partial") and asks_tail and "sigma_estimate" not in result:
        lines.append("  tail exponent: none (interrupted before the tail could be fitted)")
    if "lorentzian" in result:
        lz = result["lorentzian"]
        lines.append(
            f"  Lorentzian: v0 = {lz['v0']:.4g}, KS = {lz['ks']:.4g} "
            f"(5% critical {lz['ks_critical_5pct']:.4g})"
        )
    return "\n".join(lines)


def _cmd_scenes(args: argparse.Namespace) -> int:
    from ..sim.scene import builtin_scenes, load_scene

    for name, _ in sorted(builtin_scenes().items()):
        s = load_scene(name)
        inj = s.injection["kind"] if s.injection else "no injection"
        took = f"~{s.typical_seconds:.0f} s" if s.typical_seconds is not None else "time unknown"
        print(f"{name:34s} {s.engine:8s} d={s.d} lam={s.lam:g} r={s.r:g}  {inj:12s} {took:>8s}")
        if s.description:
            print(f"{'':34s} {s.description}")
    return 0


def _args_validate(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true", help="the reduced scenes only")
    p.add_argument("--out", default="docs", help="folder for validation.md (default docs)")
    _add_max_seconds(p)


def _cmd_validate(args: argparse.Namespace) -> int:
    from ..cost.prediction import predict_seconds
    from ..sim.report import validate

    cheaper = [] if args.quick else ["--quick"]
    if not args.quick and _max_seconds(args) is not None:
        quick = predict_seconds("validate", quick=True)
        cheaper = [f"--quick (~{quick:.0f} s)"] if quick <= _max_seconds(args) else []
    _budget(args, predict_seconds("validate", quick=args.quick), "validation", cheaper)
    out = _out_path(args.out, "out", folder=True)
    bar, update = _progress_bar("validation scenes")
    with bar:
        path = validate(out, quick=args.quick, progress=update)
    print(path)
    return 0


# -------------------------------------------------------------------- bench ----
def _args_bench(p: argparse.ArgumentParser) -> None:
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


def _cmd_bench(args: argparse.Namespace) -> int:
    from ..cost.bench import TOPICS, run_bench, write_report

    topics = args.topics or list(TOPICS)
    unknown = [t for t in topics if t not in TOPICS]
    if unknown:
        raise ParameterError("topic", unknown[0], "one of: " + ", ".join(TOPICS))
    digits = [_int_arg("digits", x) for x in args.digits.split(",")] if args.digits else None
    report_path = _out_path(args.report, "report")
    rep = run_bench(topics, digits=digits, quick=args.quick, include_max=args.max)
    if report_path is not None:
        print(write_report(rep, report_path), file=sys.stderr)
    if args.json:
        print(strict_json(rep.as_dict(), indent=1))
    else:
        _print_bench(rep)
    return 0


def _print_bench(rep) -> None:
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
    )

    def show(title: str, header: Sequence[str], rows: list[tuple]) -> None:
        if rows:
            table = Table(title=title)
            for col in header:
                table.add_column(col, justify="right")
            for row in rows:
                table.add_row(*(str(c) for c in row))
            console.print(table)

    console = _console()
    show(
        "sigma(3, 1, 0): time against digits",
        _SIGMA_HEADER,
        [_sigma_cells(r) for r in rep.of(SigmaTiming)],
    )
    show(
        "48-point sigma grid at 60 digits: time against workers",
        ("mode", "workers", "seconds", "speedup"),
        [sweep_cells(r) for r in rep.of(SweepTiming)],
    )
    for r in rep.of(GasRate, SimError):
        console.print(_sim_line(r))
    show(
        "phi, 1 - phi and a_n: time against digits and x",
        ("quantity", "x / n", "lam", "digits", "seconds", "working dps", "depth"),
        [_phi_cells(r) for r in rep.of(PhiTiming, PhiVsX)],
    )
    show(
        "two-species sigma against the paper's model (issue 14 budget: ratio <= 10)",
        ("model", "digits", "two-species (s)", "paper (s)", "ratio"),
        [
            (r.model, r.digits, f"{r.seconds:.3g}", f"{r.paper_seconds:.3g}", f"{r.ratio:.2f}")
            for r in rep.of(MixtureTiming)
        ],
    )
    show(
        "the cost model: predicted against measured (issue 16: within a factor of 2)",
        ("kind", "where", "digits", "predicted (s)", "measured (s)", "ratio"),
        [
            (r.kind, r.where, r.digits or "", f"{r.predicted:.3g}", f"{r.seconds:.3g}",
             f"{r.ratio:.2f}")
            for r in rep.of(CostCheck)
        ],
    )  # fmt: skip
    _print_worst_cost(console, rep.of(CostCheck))


def _print_worst_cost(console, checks: list) -> None:
    """The count within a factor of 2 and the worst ratio predicted/measured of bench cost."""
    from ..cost.bench import worst_cost_check

    if checks:
        w = worst_cost_check(checks)
        inside = sum(r.within_factor_2 for r in checks)
        console.print(
            f"cost model: {inside} of {len(checks)} rows within a factor of 2; worst "
            f"predicted/measured {w.ratio:.2f} ({w.kind}, {w.where}, {w.digits or '-'} digits)"
        )


_SIGMA_HEADER = (
    "digits",
    "sigma (s)",
    "eval (s)",
    "sigma/eval",
    "enclosure (s)",
    "enc/sigma",
    "findroot/sigma",
)


def _sigma_cells(r) -> tuple:
    fr = "" if r.findroot_over_sigma is None else f"{r.findroot_over_sigma:.1f}"
    return (
        r.digits,
        f"{r.seconds:.3g}",
        f"{r.eval_seconds:.3g}",
        f"{r.sigma_over_eval:.2f}",
        f"{r.enclosure_seconds:.3g}",
        f"{r.enclosure_over_sigma:.2f}",
        fr,
    )


def _sim_line(r) -> str:
    from ..cost.bench import GasRate

    if isinstance(r, GasRate):
        return (
            f"{r.system}: {r.collisions_per_second:.3g} collisions/s "
            f"(acceptance {r.acceptance:.2f}); plain acceptance-rejection "
            f"{r.plain_collisions_per_second:.3g}/s (acceptance "
            f"{r.plain_acceptance:.3g}); ratio {r.ratio_to_plain:.1f}"
        )
    return (
        f"sigma error, {r.engine}: work {r.work:g}, {r.seconds:.2f} s, "
        f"95% half-width {r.half_width:.3g}, |error| {r.error:.3g}"
    )


def _phi_cells(r) -> tuple:
    where = r.x if r.x is not None else getattr(r, "n", "")
    dps = "" if r.working_dps is None else r.working_dps
    depth = "" if r.depth is None else f"{r.depth:.0f}"
    return (r.quantity, where, r.lam, r.digits, f"{r.seconds:.3g}", dps, depth)


# ---------------------------------------------------------------- commands ----
COMMANDS: tuple[Command, ...] = (
    Command("sigma", "the tail exponent sigma(d, lam, r)", _args_sigma, _cmd_sigma),
    Command("verify", "check the paper's claims (the claims ledger)", _args_verify, _cmd_verify),
    Command("phi", "the scaling function phi(x) of the cooling cut-off", _args_phi, _cmd_phi),
    Command("an", "the coefficient a_n of phi (Eq. (an-g))", _args_an, _cmd_an),
    Command("table", "a table of sigma over a grid of (d, lam, r)", _args_table, _cmd_table),
    Command("tables", "the committed publication tables of tables/", _args_tables, _cmd_tables),
    Command("plot", "figures: sigma-vs-r and the others (--list)", _args_plot, _cmd_plot),
    Command("explore", "the interactive bounds explorer", _args_explore, _cmd_explore),
    Command(
        "simulate", "run a scene (a TOML file or a built-in name)", _args_simulate, _cmd_simulate
    ),
    Command("scenes", "list the built-in scenes", lambda p: None, _cmd_scenes),
    Command(
        "validate",
        "run the validation scenes, write docs/validation.md",
        _args_validate,
        _cmd_validate,
    ),
    Command("docs", "regenerate or check the generated docs", _args_docs, _cmd_docs),
    Command("prove", "the symbolic suite: proofs and certified signs", _args_prove, _cmd_prove),
    Command("bench", "what accuracy costs: timing benchmarks", _args_bench, _cmd_bench),
)
"""Every sub-command, defined once: the parser and the dispatch both come from here."""


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="cascade-theory",
        description="Power-law velocity distributions in granular gases: exact, verified numbers.",
        epilog="lam = 1 is hard spheres, lam = 0 Maxwell molecules. "
        "Run cascade-theory COMMAND --help for a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"cascade-theory {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in COMMANDS:
        p = sub.add_parser(
            command.name, help=command.help, description=command.description or command.help
        )
        command.arguments(p)
        p.set_defaults(func=command.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    try:
        args = _build_parser().parse_args(argv)
        return args.func(args)
    except _UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except ParameterError as exc:
        print(f"cascade-theory: error: {exc}", file=sys.stderr)
        return 2
    except VerificationError as exc:
        print(f"cascade-theory: not verified: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("cascade-theory: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # a file that could not be written after all
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"cascade-theory: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
