"""Validated model parameters ``(d, lam, r)`` and the collision parameters ``p, q``.

Every number that enters a computation is first converted to an exact
:class:`fractions.Fraction`, so that a decimal string means exactly what it
says: ``"0.7"`` is 7/10, not the nearest binary double, and
``r = "0.9999999999999999999999999"`` keeps all of its nines.  A Python
``float`` is converted exactly too (it *is* a dyadic rational), and so are an
``mpmath.mpf`` and a :class:`decimal.Decimal`.

Floats are binary
-----------------
``0.8`` typed as a float is the double nearest to 4/5,
``0.8000000000000000444089209850062616169452667236328125``: it agrees with
``"0.8"`` to 16 significant digits only.  The toolkit keeps that exact binary
meaning, and routines that are asked for more digits than a float input
carries (``sigma(3, 1, 0.8, digits=25)``; ``sigma_bounds(3, 0.1)``, whose result
is exact) warn with :class:`InexactInputWarning`.  Pass the decimal as a
string (``"0.8"``) for its exact value, or silence the warning with
``warnings.simplefilter("ignore", InexactInputWarning)`` to keep the binary one.

The domain follows Sec. II of the paper: spatial dimension ``1 <= d <= 1e4000`` (real),
homogeneity index ``0 <= lam <= 1`` and restitution coefficient ``0 <= r < 1``,
with ``p = (1 - r)/2`` and ``q = 1 - p`` (Eq. (rule-1d)).
"""

from __future__ import annotations

import decimal
import math
import numbers
import re
import warnings
from dataclasses import dataclass
from fractions import Fraction

import mpmath

__all__ = [
    "MAX_D",
    "MAX_DIGITS",
    "MAX_EXPONENT",
    "InexactInputWarning",
    "ParameterError",
    "Params",
    "check_digits",
    "check_dimension",
    "check_restitution",
    "exact",
    "float_digits",
    "parse_exact",
    "warn_inexact",
]

MAX_DIGITS = 100000
"""Largest number of significant digits any routine accepts."""

MAX_D = 10**4000
"""Largest spatial dimension: the exponent's root function cancels ``log10(d)`` digits.

``2F1 - 1`` and ``q^s R(s)`` are both of order ``1/d``, so every evaluation
carries ``log10(d)`` extra digits: d = 1e4000 costs 6.5 s for 15 digits
(measured), d = 1e10000 more than a minute.  Beyond, ``d + 1 + lam <= sigma
<= d + 2 + lam`` (Sec. V) already gives sigma to ``log10(d)`` digits.
"""

MAX_EXPONENT = 100000
"""Largest decimal exponent of a string input (``"1e-100000"``): beyond, the exact
value is a number of more than ``MAX_DIGITS`` digits, slow to form and to use."""

_DECIMAL = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")
_RATIONAL = re.compile(r"^[+-]?\d+/\d+$")


class ParameterError(ValueError):
    """A parameter lies outside its allowed range or is not a number.

    Parameters
    ----------
    name : str
        The parameter's name, as in the paper (``d``, ``lam``, ``r``, ...).
    value : object
        The offending value, as the caller gave it.
    allowed : str
        The allowed range, in words.
    reason : str, optional
        Extra explanation (for example why the range is what it is).
    kind : str, optional
        ``"range"`` (the default: out of range), ``"type"`` (not a number),
        ``"path"`` (an output path that is not a regular file) or ``"missing"`` (a
        file or name that does not exist).

    Examples
    --------
    >>> err = ParameterError("r", 1, "0 <= r < 1")
    >>> str(err)
    'r = 1 is out of range: allowed 0 <= r < 1'
    """

    def __init__(
        self, name: str, value: object, allowed: str, reason: str = "", *, kind: str = "range"
    ) -> None:
        self.name = name
        self.value = value
        self.allowed = allowed
        self.reason = reason
        self.kind = kind
        shown = value if isinstance(value, str) else _shown(value)
        what = {
            "range": "is out of range",
            "path": "is not a regular file",
            "missing": "does not exist",
        }.get(kind, "is not a number")
        message = f"{name} = {shown} {what}: allowed {allowed}"
        if reason:
            message += f" ({reason})"
        super().__init__(message)

    def __reduce__(self):
        """Pickled with its fields (it crosses from a worker process as itself)."""
        return (_rebuild_error, (type(self), self.name, self.value, self.allowed, self.reason,
                                 self.kind))  # fmt: skip


def _rebuild_error(cls, name, value, allowed, reason, kind):
    """A :class:`ParameterError` (or subclass) from its pickled fields."""
    return cls(name, value, allowed, reason, kind=kind)


class InexactInputWarning(UserWarning):
    """A binary float was given where more digits are asked than it carries.

    The float is used with its exact binary value; the warning says from which
    significant digit that value differs from the decimal it prints as.  Silence
    it with ``warnings.simplefilter("ignore", InexactInputWarning)``.

    Examples
    --------
    >>> import warnings
    >>> from cascade_theory.core.params import InexactInputWarning, warn_inexact
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", InexactInputWarning)
    ...     warn_inexact({"r": 0.8}, 25)
    """


def _is_binary_float(value: object) -> bool:
    """A finite Python or numpy float (any width): a binary number shown as a short decimal."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    if isinstance(value, (numbers.Rational, decimal.Decimal, mpmath.mpf)):
        return False
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError, OverflowError):
        return False


def float_digits(value: float) -> int | None:
    """Significant digits to which a float equals the decimal it prints as, or None if exactly.

    ``str`` gives the shortest decimal that reads back as the same float (of
    the float's own width: numpy's ``float32`` prints ``0.8`` too); the float's
    exact binary value differs from that decimal from the next digit on.

    Examples
    --------
    >>> float_digits(0.8), float_digits(0.1), float_digits(0.5)  # 0.8 = 3602879701896397/2^52
    (16, 16, None)
    """
    shown = Fraction(str(value))
    binary = Fraction(float(value))
    if shown == binary:
        return None
    rel = abs(binary - shown) / abs(shown)
    return max(0, math.floor(math.log10(rel.denominator) - math.log10(rel.numerator)))


def warn_inexact(values: dict[str, object], digits: int | None, stacklevel: int = 3) -> None:
    """Warn (:class:`InexactInputWarning`) for each float that carries fewer than ``digits``.

    ``digits = None`` stands for an exact result: then every float that is not
    exactly the decimal it prints as warns.

    Examples
    --------
    >>> warn_inexact({"r": 0.8, "d": 3}, 15)  # 16 digits of 0.8 are enough: silent
    """
    for name, value in values.items():
        if not _is_binary_float(value):
            continue
        carried = float_digits(value)
        if carried is None or (digits is not None and digits <= carried):
            continue
        wanted = "an exact result was" if digits is None else f"{digits} digits were"
        warnings.warn(
            f"{name} = {value!r} is a binary float, exactly {Fraction(float(value))}, which "
            f"agrees with {value!s} to {carried} significant digits only, while {wanted} "
            f"asked for; the binary value is used: pass the string {str(value)!r} for the decimal",
            InexactInputWarning,
            stacklevel=stacklevel,
        )


def _shown(value: object) -> str:
    """``repr(value)``, or six significant digits when it is too long to read (or to make).

    A fraction prints as a number (``4``, ``1/3``), not as ``Fraction(4, 1)``.

    Examples
    --------
    >>> _shown(Fraction(4)), _shown(Fraction(1, 3)), _shown(0.5), _shown("abc")
    ('4', '1/3', '0.5', "'abc'")
    """
    try:
        text = str(value) if isinstance(value, Fraction) else repr(value)
    except ValueError:  # an integer beyond Python's str conversion limit
        text = None
    if text is not None and len(text) <= 60:
        return text
    if isinstance(value, numbers.Rational):
        num, den = int(value.numerator), int(value.denominator)
        exponent = num.bit_length() - den.bit_length()
        with mpmath.workprec(64):
            approx = mpmath.mpf(num >> max(exponent - 64, 0)) / mpmath.mpf(den)
            approx = mpmath.ldexp(approx, max(exponent - 64, 0))
            return "about " + mpmath.nstr(approx, 6)
    return (text or object.__repr__(value))[:60] + "..."


def exact(value: object, name: str) -> Fraction:
    """Convert a number to an exact :class:`~fractions.Fraction`.

    Parameters
    ----------
    value : int, float, Fraction, mpmath.mpf, Decimal or str
        The number.  Strings may be decimals (``"0.7"``, ``"1e-30"``) or
        ratios (``"7/10"``); they are read exactly.
    name : str
        The parameter's name, used in the error message.

    Returns
    -------
    Fraction
        The exact value.

    Raises
    ------
    ParameterError
        For NaN, infinities, booleans, and anything that is not a number.

    Examples
    --------
    >>> exact("0.7", "r")
    Fraction(7, 10)
    >>> exact(0.5, "r")
    Fraction(1, 2)
    >>> exact("1/3", "lam")
    Fraction(1, 3)
    """
    allowed = "a finite real number (int, float, Fraction, mpf, Decimal or decimal string)"

    def refuse() -> ParameterError:
        return ParameterError(name, value, allowed, kind="type")

    if isinstance(value, bool):
        raise refuse()
    if isinstance(value, Fraction):
        return value
    if isinstance(value, numbers.Integral):
        return Fraction(int(value))
    if isinstance(value, float):
        if not math.isfinite(value):
            raise refuse()
        return Fraction(value)
    if isinstance(value, mpmath.mpf):
        if not mpmath.isfinite(value):
            raise refuse()
        man, exp = value.man_exp
        return Fraction(int(man)) * Fraction(2) ** int(exp)
    if isinstance(value, numbers.Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, decimal.Decimal):
        if not value.is_finite():
            raise refuse()
        return Fraction(value)
    if isinstance(value, str):
        text = value.strip()
        match = _DECIMAL.match(text)
        if match and match.group(3) and abs(int(match.group(3)[1:])) > MAX_EXPONENT:
            raise ParameterError(
                name,
                value,
                f"a decimal exponent from -{MAX_EXPONENT} to {MAX_EXPONENT}",
                f"its exact value would have more than {MAX_DIGITS} digits",
            )
        if match or _RATIONAL.match(text):
            try:
                return Fraction(text)
            except (ValueError, ZeroDivisionError):
                pass
        raise refuse()
    if isinstance(value, numbers.Real):
        try:
            as_float = float(value)
        except (TypeError, ValueError):
            raise refuse() from None
        if not math.isfinite(as_float):
            raise refuse()
        return Fraction(as_float)
    raise refuse()


def check_digits(digits: object) -> int:
    """Validate a requested number of significant digits.

    Parameters
    ----------
    digits : int
        Requested significant digits, from 1 to ``MAX_DIGITS``.

    Returns
    -------
    int
        The same number.

    Examples
    --------
    >>> check_digits(30)
    30
    """
    allowed = f"an integer from 1 to {MAX_DIGITS}"
    if isinstance(digits, bool) or not isinstance(digits, numbers.Integral):
        raise ParameterError("digits", digits, allowed, kind="type")
    if not 1 <= int(digits) <= MAX_DIGITS:
        raise ParameterError("digits", digits, allowed)
    return int(digits)


def check_dimension(d: object, name: str = "d") -> Fraction:
    """``d`` as an exact Fraction, refused unless ``1 <= d <= MAX_D`` (real, not only integer).

    The one home of the dimension's range: :class:`Params`, Eq. (main)'s
    ``MainParams`` and every collision model check ``d`` here.

    Examples
    --------
    >>> check_dimension(2), check_dimension("2.5")
    (Fraction(2, 1), Fraction(5, 2))
    >>> check_dimension(0)
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: d = 0 is out of range: allowed real d >= 1
    """
    value = exact(d, name)
    if value < 1:
        raise ParameterError(name, d, "real d >= 1")
    if value > MAX_D:
        raise ParameterError(
            name,
            d,
            "real 1 <= d <= 1e4000",
            "sigma's root function cancels log10(d) digits, so d = 1e4000 already costs "
            "6.5 s; beyond, d + 1 + lam <= sigma <= d + 2 + lam gives log10(d) digits",
        )
    return value


def check_restitution(r: object, name: str = "r") -> Fraction:
    """``r`` as an exact Fraction, refused unless ``0 <= r < 1``.

    The one home of the restitution coefficient's range (``name`` is the
    parameter as the caller calls it: ``r``, ``lo``, ``values``).

    Examples
    --------
    >>> check_restitution("0.5")
    Fraction(1, 2)
    >>> check_restitution("1.5")
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: r = 1.5 is out of range: allowed 0 <= r < 1
    """
    value = exact(r, name)
    if value == 1:
        raise ParameterError(
            name,
            r,
            "0 <= r < 1",
            "r = 1 is elastic: the stationary state is Maxwellian, there is no "
            "power-law tail, and the limit r -> 1 is singular; use r close to 1 "
            "as an exact decimal string instead",
        )
    if not 0 <= value < 1:
        raise ParameterError(name, r, "0 <= r < 1")
    return value


@dataclass(frozen=True)
class Params:
    """The model parameters of the paper, validated and exact.

    Parameters
    ----------
    d : number
        Spatial dimension, real, ``d >= 1``.
    lam : number
        Homogeneity index of the collision rate, ``0 <= lam <= 1``
        (``lam = 0`` Maxwell molecules, ``lam = 1`` hard spheres).
    r : number
        Restitution coefficient, ``0 <= r < 1``.

    Attributes
    ----------
    d, lam, r : Fraction
        The exact values.
    p, q : Fraction
        Collision parameters ``p = (1 - r)/2`` and ``q = 1 - p``.

    Examples
    --------
    >>> P = Params(2, 1, "0.9")
    >>> P.p, P.q
    (Fraction(1, 20), Fraction(19, 20))
    >>> Params(2, 1, 1)
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: r = 1 is out of range: allowed 0 <= r < 1 (...)
    """

    d: Fraction
    lam: Fraction
    r: Fraction

    def __init__(self, d: object, lam: object, r: object) -> None:
        d_ = check_dimension(d)
        lam_ = exact(lam, "lam")
        if not 0 <= lam_ <= 1:
            raise ParameterError("lam", lam, "0 <= lam <= 1")
        r_ = check_restitution(r)
        object.__setattr__(self, "d", d_)
        object.__setattr__(self, "lam", lam_)
        object.__setattr__(self, "r", r_)

    @property
    def p(self) -> Fraction:
        """Collision parameter ``p = (1 - r)/2`` (Eq. (rule-1d))."""
        return (1 - self.r) / 2

    @property
    def q(self) -> Fraction:
        """Collision parameter ``q = 1 - p`` (Eq. (rule-1d))."""
        return 1 - self.p


_SUM = re.compile(r"(?<=[0-9.])\s*([+-])\s*(?=[0-9.])")


def parse_exact(text: object, name: str) -> Fraction:
    """Read a number exactly: a decimal, a ratio ``a/b``, or a sum such as ``1-1e-50``.

    ``"1-1e-50"`` is ``Fraction(1) - Fraction("1e-50")`` exactly, which writes
    ``r`` near 1 without counting nines; a sign after an exponent's ``e``
    belongs to the exponent.

    Examples
    --------
    >>> parse_exact("1-1e-50", "r") == 1 - Fraction(1, 10**50)
    True
    >>> parse_exact("1/2+1e-3", "r")
    Fraction(501, 1000)
    >>> parse_exact("0.7", "r")
    Fraction(7, 10)
    """
    if not isinstance(text, str):
        return exact(text, name)
    parts = _SUM.split(text.strip())
    if len(parts) == 1:
        return exact(parts[0], name)
    try:
        value = exact(parts[0], name)
        for sign, term in zip(parts[1::2], parts[2::2], strict=True):
            value += exact(term, name) if sign == "+" else -exact(term, name)
    except ParameterError:
        raise ParameterError(
            name,
            text,
            "an exact number: a decimal, a ratio a/b or a sum such as 1-1e-50",
            kind="type",
        ) from None
    return value
