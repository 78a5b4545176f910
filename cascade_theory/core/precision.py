"""Precision discipline shared by every numerical routine.

Each routine takes ``digits``, works with guard digits inside
:func:`mpmath.workdps` (or :func:`arb_workdps` for python-flint), restores the
global state on the way out, and verifies its result before returning.  A
result that cannot be verified raises :class:`VerificationError`.
"""

from __future__ import annotations

import decimal
import math
from collections.abc import Iterator
from contextlib import contextmanager
from fractions import Fraction

import flint
import mpmath

__all__ = [
    "VerificationError",
    "arb_workdps",
    "at_two_precisions",
    "decimal_nearest",
    "decimal_outward",
    "fraction_digits",
    "mpf_fraction",
    "to_arb",
    "to_mpf",
]


class VerificationError(ArithmeticError):
    """A computed value could not be verified to the requested accuracy."""


@contextmanager
def arb_workdps(dps: int) -> Iterator[None]:
    """Set python-flint's working precision to ``dps`` digits, then restore it.

    Examples
    --------
    >>> import flint
    >>> before = flint.ctx.prec
    >>> with arb_workdps(100):
    ...     flint.ctx.dps >= 100
    True
    >>> flint.ctx.prec == before
    True
    """
    saved = flint.ctx.prec
    try:
        flint.ctx.dps = int(dps)
        yield
    finally:
        flint.ctx.prec = saved


def to_mpf(x: Fraction) -> mpmath.mpf:
    """Round an exact rational to the current mpmath precision.

    Examples
    --------
    >>> import mpmath
    >>> with mpmath.workdps(20):
    ...     print(to_mpf(Fraction(1, 3)))
    0.33333333333333333333
    """
    if x.denominator == 1:
        return +mpmath.mpf(x.numerator)
    return mpmath.mpf(x.numerator) / x.denominator


def to_arb(x: Fraction | mpmath.mpf) -> flint.arb:
    """Convert an exact rational or an mpf to an Arb ball containing it.

    A dyadic value (every mpf, and rationals such as 3/2) becomes an exact
    ball of radius zero; any other rational is rounded at the current
    python-flint precision with a radius that covers the rounding.

    Examples
    --------
    >>> to_arb(Fraction(3, 2)).is_exact()
    True
    >>> to_arb(Fraction(1, 10)).contains(flint.fmpq(1, 10))
    True
    """
    if isinstance(x, mpmath.mpf):
        man, exp = x.man_exp
        return flint.arb((int(man), int(exp)))
    return flint.arb(flint.fmpq(x.numerator, x.denominator))


def fraction_digits(x: Fraction) -> int:
    """Decimal digits needed to resolve ``x`` next to 1: ``ceil(log10(1/|x|))``.

    Used to raise the working precision when a quantity such as ``1 - z`` or
    ``d - 1`` is tiny and must survive the rounding of ``z`` or ``d``.

    Examples
    --------
    >>> fraction_digits(Fraction(1, 10**30))
    30
    >>> fraction_digits(Fraction(1, 2))
    1
    """
    if x == 0:
        raise ValueError("fraction_digits needs a non-zero value")
    x = abs(x)
    # log10 of a Fraction without overflow: difference of integer logs.
    value = math.log10(x.denominator) - math.log10(x.numerator)
    return max(0, math.ceil(value))


def decimal_outward(x: mpmath.mpf, digits: int, direction: str) -> str:
    """Decimal string of ``x`` with ``digits`` significant digits, rounded outward.

    ``direction`` is ``"down"`` (the string is <= x) or ``"up"`` (>= x), so
    that printed endpoints of an enclosure still enclose.

    Examples
    --------
    >>> import mpmath
    >>> x = mpmath.mpf(2) / 3
    >>> decimal_outward(x, 5, "down"), decimal_outward(x, 5, "up")
    ('0.66666', '0.66667')
    """
    man, exp = x.man_exp
    value = Fraction(int(man)) * Fraction(2) ** int(exp)
    rounding = {"down": decimal.ROUND_FLOOR, "up": decimal.ROUND_CEILING}[direction]
    ctx = decimal.Context(prec=digits, rounding=rounding, Emax=10**9, Emin=-(10**9))
    result = ctx.divide(decimal.Decimal(value.numerator), decimal.Decimal(value.denominator))
    return format(result, "f") if abs(result.adjusted()) < 30 else str(result)


def mpf_fraction(x: mpmath.mpf) -> Fraction:
    """The exact value of a finite mpf as a Fraction (an mpf is a dyadic rational).

    Examples
    --------
    >>> mpf_fraction(mpmath.mpf("0.75"))
    Fraction(3, 4)
    """
    man, exp = x.man_exp
    return Fraction(int(man)) * Fraction(2) ** int(exp)


def decimal_nearest(x: mpmath.mpf | Fraction, digits: int) -> str:
    """``x`` rounded to ``digits`` significant digits, half to even, trailing zeros kept.

    Exact: the rounding is done on the rational value of ``x``, never on a
    binary approximation of the decimal.  Positional notation for
    ``1e-5 <= |x| < 1e30``, otherwise ``d.ddd...e+N``.

    Examples
    --------
    >>> decimal_nearest(mpmath.mpf(2) / 3, 5)
    '0.66667'
    >>> decimal_nearest(Fraction(6), 4), decimal_nearest(Fraction(99996, 10000), 4)
    ('6.000', '10.00')
    >>> decimal_nearest(Fraction(5, 2), 1), decimal_nearest(Fraction(-1, 10**40), 2)
    ('2', '-1.0e-40')
    """
    value = x if isinstance(x, Fraction) else mpf_fraction(x)
    sign, value = ("-" if value < 0 else ""), abs(value)
    if value == 0:
        return "0" if digits == 1 else "0." + "0" * (digits - 1)
    e = len(str(value.numerator)) - len(str(value.denominator))  # 10^e <= value < 10^(e+2)
    if value < Fraction(10) ** e:
        e -= 1
    elif value >= Fraction(10) ** (e + 1):
        e += 1
    m = round(value * Fraction(10) ** (digits - 1 - e))  # Fraction rounds half to even
    if m == 10**digits:  # 9.99.. rounded up to the next decade
        m, e = m // 10, e + 1
    text = str(m)
    if not -5 <= e < 30:
        mantissa = text[0] + ("." + text[1:] if digits > 1 else "")
        return f"{sign}{mantissa}e{e:+d}"
    if e >= digits - 1:
        return sign + text + "0" * (e - digits + 1)
    if e >= 0:
        return f"{sign}{text[: e + 1]}.{text[e + 1 :]}"
    return f"{sign}0.{'0' * (-e - 1)}{text}"


def at_two_precisions(
    fn, digits: int, name: str, *, guard: int = 10, extra: int = 0, relative: bool = False
) -> mpmath.mpf:
    """Evaluate ``fn(dps)`` at two precisions; return the second if they agree, else raise.

    The precisions are ``digits + guard + extra`` and ``guard`` digits more; a
    disagreement raises :class:`VerificationError`.

    The test is absolute below 1 and relative above (``|a - b| <= max(|b|, 1)
    10^-(digits+1)``), or, with ``relative``, relative everywhere
    (``|a - b| <= |b| 10^-(digits+2)``) for values that may be arbitrarily small.

    Examples
    --------
    >>> def third(dps):
    ...     with mpmath.workdps(dps):
    ...         return mpmath.mpf(1) / 3
    >>> print(mpmath.nstr(at_two_precisions(third, 10, "third"), 10))
    0.3333333333
    """
    lo, hi = digits + guard + extra, digits + 2 * guard + extra
    a, b = fn(lo), fn(hi)
    with mpmath.workdps(hi):
        if relative:
            bad = a != b and abs(a - b) > abs(b) * mpmath.mpf(10) ** (-digits - 2)
        else:
            bad = abs(a - b) > max(abs(b), mpmath.mpf(1)) * mpmath.mpf(10) ** (-digits - 1)
        if bad:
            raise VerificationError(
                f"{name}: the values at {lo} and {hi} digits differ by {mpmath.nstr(abs(a - b), 5)}"
            )
    with mpmath.workdps(digits + 3):
        return +b
