"""``sigma``: the tail exponent sigma(d, lam, r), its bounds and its certified enclosure.

Each point is a :class:`~cascade_theory.driven.result.SigmaResult`; the command
prints its ``lines()`` or its ``as_record()``.  The collision-model options are
shared with ``table`` (:func:`option_models`).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from ..core.atomic import strict_json
from ..core.params import ParameterError
from .common import (
    LAM_HELP,
    UsageError,
    add_max_seconds,
    axis,
    budget,
    digits_arg,
    fewer_digits,
    law_spellings,
    max_seconds,
    params,
    predicted_bar,
)

__all__ = [
    "CERTIFIED_MODELS",
    "args_model",
    "args_sigma",
    "cmd_sigma",
    "model_seconds",
    "models_budget",
    "option_models",
]

CERTIFIED_MODELS = (
    "certified models: every model with an exponent (the paper's, soft potentials, power "
    "angle laws, laws of r, species mixtures); a velocity-dependent r has none"
)


def args_sigma(p: argparse.ArgumentParser) -> None:
    """The options of ``sigma``."""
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
        "or a random r: " + law_spellings(),
    )
    p.add_argument("--digits", default="30", help="significant digits (default 30)")
    p.add_argument("--certified", action="store_true", help="also prove an enclosure with Arb")
    p.add_argument("--json", action="store_true", help="print JSON (one line per point)")
    add_max_seconds(p)
    args_model(p)


def args_model(p: argparse.ArgumentParser) -> None:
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
    cheaper = [fewer_digits(predict, digits, max_seconds(args))]
    budget(args, predicted, f"sigma at {digits} digits ({points} points)", cheaper)
    return predicted / points


def model_seconds(models: list, certified: bool, *, sigma: bool = True):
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


def models_budget(
    args: argparse.Namespace, models: list, digits: int, what: str, *, sigma: bool = True
) -> list[float]:
    """Refuse collision models predicted over ``--max-seconds``; each model's prediction."""
    from ..cost.prediction import format_seconds

    per_model = model_seconds([m for _, m in models], args.certified, sigma=sigma)
    limit = max_seconds(args)
    predicted = per_model(digits)
    cheaper = [fewer_digits(lambda d: sum(per_model(d)), digits, limit)]
    if args.certified and limit is not None:
        plain = sum(model_seconds([m for _, m in models], False)(digits))
        if plain <= limit:
            cheaper.append(f"without --certified (~{format_seconds(plain)})")
    where = f"{models[0][1].name} at {digits} digits ({len(models)} points)"
    budget(args, sum(predicted), f"{what} of {where}", cheaper)
    return predicted


def _check_combination(args: argparse.Namespace) -> None:
    """Refuse options that spell more than one model at a time."""
    from ..collision import is_law_text

    if args.masses and (args.angle or is_law_text(args.r)):
        raise UsageError(
            "cascade-theory: error: --masses combines with neither --angle nor a random --r "
            "(one model at a time)"
        )
    if args.angle and is_law_text(args.r):
        raise UsageError(
            "cascade-theory: error: --angle combines with a number --r only (one model at a time)"
        )
    if (args.fractions or args.radii) and not args.masses:
        raise UsageError("cascade-theory: error: --fractions and --radii need --masses")
    if args.masses and not args.fractions:
        raise UsageError("cascade-theory: error: --masses needs --fractions (summing to 1)")


def option_models(args: argparse.Namespace) -> list[tuple[tuple[str, str, str], object]] | None:
    """The collision models of the options (every point built before any work), or None.

    None is the paper's model with ``0 <= lam <= 1``: its path and output stay
    as they are.  Each point is read by the registry
    (:func:`~cascade_theory.collision.model_from_options`), as ``ct.sigma`` reads it.
    """
    from ..collision import is_law_text, model_from_options
    from ..driven.result import model_wanted

    extra = {"angle": args.angle, "masses": args.masses}
    extra |= {"fractions": args.fractions, "radii": args.radii}
    if not model_wanted(args.lam, args.r, **extra):
        return None
    _check_combination(args)
    rs = [(args.r.strip(), args.r.strip())] if is_law_text(args.r) else axis(args.r, "r")
    axes = [axis(args.d, "d"), axis(args.lam, "lam"), rs]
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
            raise UsageError(
                f"cascade-theory: error: --certified: the {model.name} model has no Arb root "
                f"function; {CERTIFIED_MODELS}"
            )
        out.append((shown, model))
    return out


def _print(result, args: argparse.Namespace, *, single: bool) -> None:
    if args.json:
        print(strict_json(result.as_record()))
    else:
        print("\n".join(result.lines(single=single)))


CHILD_SECONDS = 1.0
"""A point predicted to take longer runs in a child process, so Ctrl-C acts at once (the
fork costs milliseconds; flint's 2F1 keeps Python's lock for seconds at high digits)."""


def _sigma_point(shown, model, digits: int, certified: bool, seconds: float):
    from ..driven.result import sigma_point
    from ..driven.sweep import run_in_child

    if seconds is not None and seconds >= CHILD_SECONDS:
        return run_in_child(
            sigma_point, shown, model, digits, certified=certified, predicted_seconds=seconds
        )
    return sigma_point(shown, model, digits, certified=certified, predicted_seconds=seconds)


def cmd_sigma(args: argparse.Namespace) -> int:
    """``sigma``: one result per point, in the order of the lists."""
    digits = digits_arg(args.digits)
    models = option_models(args)
    if models is not None:  # each model's own law (CollisionModel.cost_hint)
        predicted = models_budget(args, models, digits, "sigma")
        for (shown, model), seconds in zip(models, predicted, strict=True):
            with predicted_bar(seconds, "sigma"):
                res = _sigma_point(shown, model, digits, args.certified, seconds)
            _print(res, args, single=len(models) == 1)
        return 0
    axes = [axis(t, n) for t, n in ((args.d, "d"), (args.lam, "lam"), (args.r, "r"))]
    points = [(d, lam, r) for d in axes[0] for lam in axes[1] for r in axes[2]]
    checked = [
        params({"d": d[0], "lam": lam[0], "r": r[0]}, d[1], lam[1], r[1]) for d, lam, r in points
    ]  # every point validated before any work
    each = _sigma_budget(args, len(points), digits)
    for (d, lam, r), P in zip(points, checked, strict=True):
        with predicted_bar(each, "sigma"):
            res = _sigma_point((d[0], lam[0], r[0]), P, digits, args.certified, each)
        _print(res, args, single=len(points) == 1)
    return 0
