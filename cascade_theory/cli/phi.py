"""``phi`` and ``an``: the scaling function of the cooling states and its coefficients a_n.

The method of each point (``--method exact|asymptotic|auto``) is chosen by the
library (:mod:`cascade_theory.cooling.method`); each point is a
:class:`~cascade_theory.cooling.result.PhiResult` or
:class:`~cascade_theory.cooling.result.AnResult`, printed as its ``lines()``
or its ``as_record()``.
"""

from __future__ import annotations

import argparse

from ..core.atomic import strict_json
from ..core.params import ParameterError
from .common import (
    LAM_HELP,
    add_max_seconds,
    budget,
    digits_arg,
    fewer_digits,
    int_arg,
    items,
    max_seconds,
    predicted_bar,
)

__all__ = ["add_method", "args_an", "args_phi", "cmd_an", "cmd_phi"]


def args_phi(p: argparse.ArgumentParser) -> None:
    """The options of ``phi``."""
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
    add_method(p, "the saddle point of 1 - phi with an error bound, for tiny x and small lam")
    add_max_seconds(p)


def add_method(p: argparse.ArgumentParser, asymptotic: str) -> None:
    """The ``--method`` option."""
    from ..cooling.method import AUTO_SECONDS

    p.add_argument(
        "--method",
        default="auto",
        help=f"exact, asymptotic ({asymptotic}) or auto (default: exact when predicted "
        f"within --max-seconds, else {AUTO_SECONDS:g} s; asymptotic otherwise)",
    )


def _method_cheaper(choices: list, predict_exact, digits: int, args) -> list[str]:
    from ..cost.prediction import format_seconds

    cheaper = []
    if all(c.method == "exact" for c in choices):
        cheaper.append(fewer_digits(predict_exact, digits, max_seconds(args)))
        if all(c.asymptotic is not None for c in choices):
            asym = sum(c.asymptotic for c in choices)
            cheaper.append(f"--method asymptotic (~{format_seconds(asym)}, with an error bound)")
    return cheaper


def _print(result, args: argparse.Namespace, *, single: bool) -> None:
    if args.json:
        print(strict_json(result.as_record()))
    else:
        print("\n".join(result.lines(single=single)))


def cmd_phi(args: argparse.Namespace) -> int:
    """``phi``: one result per point (x, lam), in the order of the lists."""
    from ..cooling.cutoff import check_lam, parse_x
    from ..cooling.method import check_method, phi_method
    from ..cooling.result import phi_point
    from ..core.params import Params
    from ..cost.prediction import predict_seconds
    from ..driven.sweep import parse_exact

    P = Params(args.d, 1, parse_exact(args.r, "r"))
    exact_1d = P.d == 1 and P.r == 0
    digits = digits_arg(args.digits if args.digits is not None else ("30" if exact_1d else "10"))
    xs, lams = items(args.x), items(args.lam)
    for x in xs:
        parse_x(x)
    for lam in lams:
        check_lam(lam)
    if not exact_1d:  # double precision: one solve of cutoff_d per lam, seconds each
        return _phi_d(args, xs, lams, P, digits)
    points = [(x, lam) for x in xs for lam in lams]
    check_method(args.method)
    limit = max_seconds(args)
    choices = [phi_method(x, lam, digits, args.method, max_seconds=limit) for x, lam in points]

    def predict_exact(d: int) -> float:
        return sum(
            predict_seconds(kind, x=x, lam=lam, digits=d)
            for x, lam in points
            for kind in ("phi", "one_minus_phi")
        )

    cheaper = _method_cheaper(choices, predict_exact, digits, args)
    budget(args, sum(c.predicted for c in choices), f"phi at {digits} digits", cheaper)
    for (x, lam), choice in zip(points, choices, strict=True):
        with predicted_bar(choice.predicted, f"phi ({choice.method})"):
            res = phi_point(x, lam, digits, choice.method, choice.predicted)
        _print(res, args, single=len(points) == 1)
    return 0


def _phi_d(args: argparse.Namespace, xs: list, lams: list, P, digits: int) -> int:
    from ..cooling.method import check_method
    from ..cooling.result import phi_d_point

    if check_method(args.method) == "asymptotic":
        raise ParameterError("method", "asymptotic", "exact or auto for d > 1 or r > 0")
    for x, lam, predicted in _phi_d_budget(args, xs, lams, P, digits):
        with predicted_bar(predicted, "phi (cutoff_d)"):
            res = phi_d_point(x, lam, P, digits, predicted)
        _print(res, args, single=True)
    return 0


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
    limit = max_seconds(args)
    cheaper = []
    if len(seen) > 1 and limit is not None and one <= limit:
        cheaper.append(f"one --lam at a time (~{format_seconds(one)} each)")
    where = f"d = {P.d}, r = {P.r}, {len(seen)} solve{'s' if len(seen) > 1 else ''} of cutoff_d"
    budget(args, one * len(seen), f"phi ({where})", cheaper)
    return points


def args_an(p: argparse.ArgumentParser) -> None:
    """The options of ``an``."""
    p.add_argument("--n", required=True, help="index n >= 1 (list: 1,2,3)")
    p.add_argument("--lam", required=True, help=LAM_HELP + "; here 0 < lam <= 1 (list)")
    p.add_argument("--digits", default="30", help="significant digits (default 30)")
    p.add_argument("--json", action="store_true", help="print JSON (one line per point)")
    add_method(p, "large n: (q; q)_(n-1) -> (q; q)_oo, with a rigorous bound")
    add_max_seconds(p)


def cmd_an(args: argparse.Namespace) -> int:
    """``an``: one result per point (n, lam)."""
    from ..cooling.cutoff import check_lam
    from ..cooling.method import a_n_method, check_method
    from ..cooling.result import a_n_point
    from ..cost.prediction import predict_seconds

    digits = digits_arg(args.digits)
    ns = [int_arg("n", n) for n in items(args.n)]
    lams = items(args.lam)
    for lam in lams:
        check_lam(lam)
    points = [(n, lam) for n in ns for lam in lams]
    check_method(args.method)
    limit = max_seconds(args)
    choices = [a_n_method(n, lam, digits, args.method, max_seconds=limit) for n, lam in points]

    def predict_exact(d: int) -> float:
        return sum(predict_seconds("a_n", n=n, lam=lam, digits=d) for n, lam in points)

    cheaper = _method_cheaper(choices, predict_exact, digits, args)
    budget(args, sum(c.predicted for c in choices), f"a_n at {digits} digits", cheaper)
    for (n, lam), choice in zip(points, choices, strict=True):
        with predicted_bar(choice.predicted, f"a_{n} ({choice.method})"):
            res = a_n_point(n, lam, digits, choice.method, choice.predicted)
        print(strict_json(res.as_record()) if args.json else "\n".join(res.lines()))
    return 0
