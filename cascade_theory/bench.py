"""What accuracy costs: timing benchmarks (``cascade-theory bench``).

Benchmarks measure; they never assert.  Times are the best of a few warm
runs (mpmath caches constants such as Bernoulli numbers on first use at a new
precision, so a cold first call is not representative); ratios are measured
in one run, since absolute times vary between machines.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial

import mpmath

from .exponent import _Equation, sigma, sigma_enclosure
from .params import Params, check_digits
from .precision import to_mpf

__all__ = ["bench_sigma", "best_time"]


def best_time(fn: Callable[[], object], *, repeat: int = 3, min_time: float = 0.05) -> float:
    """Best wall time of ``fn`` over ``repeat`` rounds, each at least ``min_time`` long.

    Examples
    --------
    >>> best_time(lambda: sum(range(100)), repeat=2, min_time=0.001) > 0
    True
    """
    fn()  # warm-up
    best = float("inf")
    for _ in range(repeat):
        n, start = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            elapsed = time.perf_counter() - start
            if elapsed >= min_time:
                break
        best = min(best, elapsed / n)
    return best


def _plain_findroot(P: Params, digits: int) -> Callable[[], object]:
    """Plain ``mpmath.findroot`` on Eq. (main) as printed, started mid-bounds."""

    def run() -> object:
        with mpmath.workdps(digits):
            d, lam, p = to_mpf(P.d), to_mpf(P.lam), to_mpf(P.p)

            def f(sig):
                lhs = (
                    1 - mpmath.hyp2f1((d + lam - sig) / 2, (lam + 1) / 2, (d + lam) / 2, 1 - p**2)
                ) / (1 - p) ** (sig - d - lam)
                rhs = mpmath.gammaprod([(sig - d + 1) / 2, (d + lam) / 2], [sig / 2, (lam + 1) / 2])
                return lhs - rhs  # Eq. (main)

            return mpmath.findroot(f, d + lam + mpmath.mpf(3) / 2)

    return run


def bench_sigma(
    digits_list: tuple[int, ...] = (15, 50, 200, 1000),
    *,
    d: object = 3,
    lam: object = 1,
    r: object = 0,
    findroot_at: tuple[int, ...] = (1000,),
    progress: Callable[[str], None] | None = None,
) -> list[dict]:
    """Time sigma, its enclosure and one root-function evaluation against digits.

    Returns one row per precision with the seconds of each and the ratios
    ``sigma / eval`` (in evaluations of the root function at the target
    precision), ``enclosure / sigma`` and, where measured, ``findroot / sigma``.
    """
    P = Params(d, lam, r)
    eq = _Equation(P)
    rows = []
    for digits in digits_list:
        check_digits(digits)
        if progress is not None:
            progress(f"sigma at {digits} digits")
        root = sigma(P, None, None, digits=digits)
        with mpmath.workdps(digits + 20):
            s = root - to_mpf(P.d + P.lam)
        min_time = 0.05 if digits < 2000 else 0.0
        repeat = 3 if digits < 2000 else 1

        def time_it(fn, repeat=repeat, min_time=min_time):
            return best_time(fn, repeat=repeat, min_time=min_time)

        t_sigma = time_it(partial(sigma, P, None, None, digits=digits))
        t_eval = time_it(partial(eq.mp, s, digits + 10))
        t_enc = time_it(partial(sigma_enclosure, P, None, None, digits=digits))
        row = {
            "quantity": "sigma",
            "digits": digits,
            "seconds": t_sigma,
            "eval_seconds": t_eval,
            "enclosure_seconds": t_enc,
            "sigma_over_eval": t_sigma / t_eval,
            "enclosure_over_sigma": t_enc / t_sigma,
        }
        if digits in findroot_at:
            t_fr = best_time(_plain_findroot(P, digits), repeat=1, min_time=0.0)
            row["findroot_seconds"] = t_fr
            row["findroot_over_sigma"] = t_fr / t_sigma
        rows.append(row)
    return rows
