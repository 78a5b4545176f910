"""Double-precision pieces for the exponent solver's starting guess, without scipy.

The solver (:mod:`cascade_theory.driven.exponent`) starts from a double-precision root
of Eq. (main) and measures how good that start was; these are its tools:

* :func:`hyp2f1_near_one`: Gauss's ``2F1(a, b; c; 1 - w)`` for ``0 <= w <= 1/4``
  (Eq. (main) has ``z = 1 - p^2`` with ``0 < p <= 1/2``; the caller passes
  ``w = p^2`` itself, which ``1 - z`` in floating point would lose for small
  ``p``) by the connection formula (DLMF 15.8.4), whose two series converge
  like ``w^k <= 4^-k``;
* :func:`bracket_root`: the root of a decreasing function on a bracket
  (Illinois false position with a bisection safeguard).

They exist because importing scipy for them cost a cold command about 0.3 s
before any work could start (and before any worker could be forked).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable

__all__ = ["DEGENERATE_GAP", "bracket_root", "hyp2f1_near_one"]

DEGENERATE_GAP = 1e-3
"""Within this of an integer ``c - a - b`` the two terms of the connection formula cancel
(about ``-log10(gap)`` digits lost); there ``F`` is extrapolated from ``c`` shifted off
the integer (:func:`hyp2f1_near_one`)."""

_SHIFT = 4 * DEGENERATE_GAP
_CONSISTENT = 1e-4
"""The two shifted averages must agree to this (relative) for the extrapolation to be used:
their difference is ``3 h^2`` times the second ``c``-derivative term, so the neglected
``h^4`` term is then of order ``(1e-4)^2`` = 1e-8 at worst for a function analytic on
the scale of ``h`` (1e-10 seen on Eq. (main)'s arguments)."""

_TERMS = 200
_TRUSTED = 1e-10
"""Refuse (NaN) a value whose estimated rounding error exceeds this, relative: for
Eq. (main) ``F - 1 ~ ab/c`` is what matters, so ``c`` up to about 1e3 keeps ``F - 1``
to about 1e-7 (a start, not a result); beyond that the caller's multiple-precision
fallback takes over."""


def _series(a: float, b: float, c: float, x: float) -> float:
    """``2F1(a, b; c; x)`` by its power series, ``0 <= x <= 1/4`` (NaN if it does not settle)."""
    term, total = 1.0, 1.0
    for k in range(_TERMS):
        term *= (a + k) * (b + k) / ((c + k) * (k + 1)) * x
        total += term
        if term == 0.0 or abs(term) <= 1e-17 * abs(total):
            return total
    return math.nan


def _log_gamma(x: float) -> tuple[float, float]:
    """``(ln |Gamma(x)|, sign Gamma(x))``; the sign is 0 at the poles ``x = 0, -1, ...``."""
    if x <= 0 and x == math.floor(x):
        return -math.inf, 0.0
    sign = 1.0 if x > 0 or math.ceil(-x) % 2 == 0 else -1.0
    return math.lgamma(x), sign


def _gamma_ratio(
    top: tuple[float, ...], bottom: tuple[float, ...], log_w: float = 0.0
) -> tuple[float, float]:
    """``exp(log_w) prod Gamma(top) / prod Gamma(bottom)`` in logarithms (no overflow).

    Returns the value and the size of the logarithm's rounding scale,
    ``|log_w| + sum |ln |Gamma||``: the value's relative rounding error is about
    eps times that.  A pole on top gives ``inf`` (the caller refuses it); one
    below gives 0 (``1/Gamma`` vanishes there).
    """
    log, sign, size = log_w, 1.0, abs(log_w)
    for x in top:
        lg, sg = _log_gamma(x)
        if sg == 0:
            return math.inf, math.inf
        log, sign, size = log + lg, sign * sg, size + abs(lg)
    for x in bottom:
        lg, sg = _log_gamma(x)
        if sg == 0:
            return 0.0, size
        log, sign, size = log - lg, sign * sg, size + abs(lg)
    return sign * math.exp(log), size


def hyp2f1_near_one(a: float, b: float, c: float, w: float) -> float:
    """Gauss's ``2F1(a, b; c; z)`` at ``z = 1 - w``, ``0 <= w <= 1/4``, in double precision, or NaN.

    DLMF 15.8.4 with ``m = c - a - b`` not an integer (``G`` is Gamma)::

        F(a, b; c; 1-w) = G(c) G(m) / (G(c-a) G(c-b)) F(a, b; 1-m; w)
                        + w^m G(c) G(-m) / (G(a) G(b)) F(c-a, c-b; 1+m; w)

    Within :data:`DEGENERATE_GAP` of an integer ``m`` (where the two terms
    cancel) ``F`` is analytic in ``c``: it is Richardson-extrapolated from
    the averages over ``c +- h`` and ``c +- 2h``, ``h = 4 DEGENERATE_GAP``
    (error of order ``h^4``; about 1e-10 relative on Eq. (main)'s arguments),
    and NaN unless the two averages agree to 1e-4 (``F`` varies too fast in
    ``c``: small ``c``, or ``w`` so small that ``w^m`` does).  At ``w = 0``
    this is Gauss's sum (the first term) when ``m > 0``.  NaN at ``w = 0``
    with ``m`` near an integer or ``m <= 0``, where a gamma overflows or a
    series does not settle: the caller then falls back to a multiple-precision
    evaluation.  A starting value, not a result.

    Raises
    ------
    ValueError
        If ``w`` is outside ``[0, 1/4]``.

    Examples
    --------
    >>> round(hyp2f1_near_one(-0.5, 1.0, 2.0, 0.25), 14)  # (2/3)(1 - w^(3/2))/(1 - w), closed form
    0.77777777777778
    >>> round(hyp2f1_near_one(-1.0, 1.0, 2.0, 0.25), 9)  # m = 2: 1 - z/2, a polynomial
    0.625
    """
    if not 0 <= w <= 0.25:
        raise ValueError(f"w = 1 - z = {w} outside [0, 1/4]")
    m = c - a - b
    if abs(m - round(m)) >= DEGENERATE_GAP:
        return _connection(a, b, c, w)
    if w == 0:
        return math.nan
    h1, h2 = (
        (_connection(a, b, c + t, w) + _connection(a, b, c - t, w)) / 2
        for t in (_SHIFT, 2 * _SHIFT)
    )
    if not abs(h2 - h1) <= _CONSISTENT * abs(h1):  # NaN fails this too
        return math.nan  # the shift is not small on the scale F varies in c
    return (4 * h1 - h2) / 3  # Richardson on the even error series in the shift


def _connection(a: float, b: float, c: float, w: float) -> float:
    """DLMF 15.8.4 itself (``m = c - a - b`` away from the integers), or NaN."""
    m = c - a - b
    if w == 0 and m <= 0:
        return math.nan
    try:
        first, size_1 = _gamma_ratio((c, m), (c - a, c - b))
        if w == 0:
            return first if math.isfinite(first) else math.nan
        second, size_2 = _gamma_ratio((c, -m), (a, b), m * math.log(w))
    except OverflowError:
        return math.nan
    value = first * _series(a, b, 1 - m, w) + second * _series(c - a, c - b, 1 + m, w)
    # Each term's logarithm is a sum of lgamma values of size up to c ln c, each
    # rounded: the terms carry a relative error of about eps times that sum.
    error = 4 * sys.float_info.epsilon * (size_1 + size_2 + 1) * (abs(first) + abs(second))
    if not math.isfinite(value) or error > _TRUSTED * abs(value):
        return math.nan  # large c: the gamma ratios' rounding swamps F (and F - 1 ~ ab/c)
    return value


def bracket_root(
    G: Callable[[float], float], lo: float, hi: float, *, g_tol: float = 0.0
) -> float | None:
    """Root of a decreasing ``G`` on ``[lo, hi]`` to about an ulp, or None.

    Illinois false position (superlinear, a dozen evaluations for a smooth
    ``G``), with a bisection whenever the bracket has not halved in the last
    two steps (so it halves at least every third step, whatever ``G`` is).
    None if ``G`` is not finite somewhere it is evaluated.  If ``G`` does not
    change sign the endpoint nearer to zero is returned (a root within
    rounding of an endpoint).  With ``g_tol > 0`` it also stops at the first
    ``|G(s)| <= g_tol``: for a ``G`` known to fewer digits than a double (a
    quadrature at 15 digits) whose root is simple, where false position converges from
    one side and the bisections that bring in the other end buy nothing (for a flat,
    multiple root a small ``|G|`` says little: keep ``g_tol = 0`` there).

    Examples
    --------
    >>> round(bracket_root(lambda s: 1.5 - s, 1.0, 2.0), 15)
    1.5
    >>> root = bracket_root(lambda s: math.cos(s) - s, 0.0, 1.0)  # Dottie's number
    >>> abs(math.cos(root) - root) < 1e-15
    True
    """
    g_lo, g_hi = G(lo), G(hi)
    if not (math.isfinite(g_lo) and math.isfinite(g_hi)):
        return None
    if g_lo <= 0 or g_hi >= 0:
        return lo if abs(g_lo) < abs(g_hi) else hi
    side, widths = 0, [math.inf, math.inf]  # the bracket's width one and two steps ago
    for _ in range(200):
        s = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
        if hi - lo > widths[0] / 2 or not lo < s < hi:  # not halved in two steps: bisect
            s = 0.5 * (lo + hi)
        widths = [widths[1], hi - lo]
        g = G(s)
        if not math.isfinite(g):
            return None
        if abs(g) <= g_tol:  # g == 0 by default
            return s
        if g > 0:  # decreasing: the root is to the right
            lo, g_lo = s, g
            if side > 0:
                g_hi /= 2  # Illinois: the same end twice, halve the other's weight
            side = 1
        else:
            hi, g_hi = s, g
            if side < 0:
                g_lo /= 2
            side = -1
        if hi - lo <= 4e-16 * max(1.0, abs(s)):
            break
    return lo if abs(g_lo) < abs(g_hi) else hi
