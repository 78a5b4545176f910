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

__all__ = ["bench_phi", "bench_sigma", "best_time"]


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


def bench_phi(
    digits_list=(15, 50, 200, 1000, 2000),
    ks=(10, 25, 50, 100, 150, 200),
    *,
    quick: bool = False,
) -> list[dict]:
    """Time phi, 1 - phi and a_n against digits, and 1 - phi against x.

    Rows against digits: ``phi(1)``, ``1 - phi(2^-10)`` and ``a_n`` (n = 1, 100,
    500 at lam = 1 and lam = 0.01).  Rows against x: ``1 - phi(2^-k)`` at 15
    digits with the working precision chosen (``working_dps``), the measured
    cancellation depth and the need ``depth + digits``; the target is
    ``working_dps <= 1.1 need + 30``.

    Examples
    --------
    >>> rows = bench_phi((15,), (10,), quick=True)
    >>> sorted({r["quantity"] for r in rows})
    ['a_n', 'one_minus_phi', 'one_minus_phi_vs_x', 'phi']
    """
    from .cutoff import a_n, cutoff_series

    repeat, min_time = (1, 0.0) if quick else (3, 0.05)
    rows = []
    for digits in digits_list:
        check_digits(digits)
        for quantity, x, kind in (("phi", 1, "phi"), ("one_minus_phi", "2^-10", "one_minus_phi")):
            res = cutoff_series(x, 1, kind=kind, digits=digits)
            seconds = best_time(
                partial(cutoff_series, x, 1, kind=kind, digits=digits),
                repeat=repeat,
                min_time=min_time,
            )
            rows.append(
                {
                    "quantity": quantity,
                    "x": str(x),
                    "lam": "1",
                    "digits": digits,
                    "seconds": seconds,
                    "working_dps": res.working_dps,
                    "depth": res.depth,
                }
            )
        for lam in ("1", "0.01"):
            for n in (1, 100, 500):
                seconds = best_time(
                    partial(a_n, n, lam, digits=digits), repeat=repeat, min_time=min_time
                )
                rows.append(
                    {"quantity": "a_n", "n": n, "lam": lam, "digits": digits, "seconds": seconds}
                )
    for k in ks:
        x = f"2^-{k}"
        res = cutoff_series(x, 1, kind="one_minus_phi", digits=15)
        seconds = best_time(
            partial(cutoff_series, x, 1, kind="one_minus_phi", digits=15),
            repeat=1 if quick or k > 100 else repeat,
            min_time=0.0 if quick or k > 100 else min_time,
        )
        need = res.depth + 15
        rows.append(
            {
                "quantity": "one_minus_phi_vs_x",
                "x": x,
                "lam": "1",
                "digits": 15,
                "seconds": seconds,
                "working_dps": res.working_dps,
                "depth": res.depth,
                "need": need,
                "chosen_over_need": res.working_dps / need,
                "within_target": res.working_dps <= 1.1 * need + 30,
            }
        )
    return rows
