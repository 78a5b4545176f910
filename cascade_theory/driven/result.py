"""sigma as a result object: value, bounds, certified enclosure, cost, JSON record and display.

:func:`sigma_result` is the Python call of ``cascade-theory sigma --json``:
the same model (the paper's Eq. (main), or a collision model from the same
options), the same digits and the same record (:meth:`SigmaResult.as_record`).

Examples
--------
>>> res = sigma_result(2, 1, 0, digits=12)
>>> res.sigma  # 2D hard spheres, sigma = 4.15 in Sec. VI of the paper
'4.14921916662'
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction

import mpmath

from ..core.atomic import strict_json
from ..core.params import ParameterError
from ..core.precision import decimal_outward

__all__ = ["HUGE_D", "SigmaResult", "model_wanted", "sigma_point", "sigma_result"]

HUGE_D = 10**6
"""From ``d + lam >= HUGE_D`` on (paper's model), a result also gives ``s = sigma - d - lam``
and prints its bounds as ``d + lam + 1 <= sigma <= d + lam + 2``: the printed sigma carries
six digits fewer of ``s`` than it has, and the bounds are long integers."""


def _frac(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x} = {float(x):g}"


@dataclass(frozen=True)
class SigmaResult:
    """sigma at one point, with its bounds, certified enclosure, method and cost.

    Attributes
    ----------
    d, lam, r : str
        The point as given (exact: ``0.7`` is 7/10; ``r`` may be a law such as
        ``uniform:0:1/2``).
    digits : int
        Requested significant digits.
    sigma : str
        The verified root to ``digits`` significant digits.
    value : mpmath.mpf
        sigma before printing.
    lower, upper : str or None
        The certified enclosure, rounded outward to ``digits + 5`` digits
        (None unless certified).
    method : str
        How the value was obtained (with ``certified``: how it was proved).
    predicted_seconds, seconds : float
        The cost model's prediction and the measured time.
    model : CollisionModel or None
        The collision model, None for the paper's model with ``0 <= lam <= 1``.
    bounds : tuple of Fraction or None
        The paper's elementary bounds on sigma (paper's model only).
    excess : str or None
        ``s = sigma - d - lam`` to ``digits`` significant digits, for huge ``d``
        (``d + lam >= HUGE_D``, paper's model; else None).
    certified_text : str or None
        The longest correctly rounded decimal the enclosure proves (certified only).
    """

    d: str
    lam: str
    r: str
    digits: int
    sigma: str
    value: object = field(repr=False)
    lower: str | None
    upper: str | None
    method: str
    predicted_seconds: float | None
    seconds: float
    model: object = field(default=None, repr=False)
    bounds: tuple[Fraction, Fraction] | None = None
    excess: str | None = None
    certified_text: str | None = None

    @property
    def certified(self) -> bool:
        """Whether an Arb enclosure proves ``[lower, upper]``."""
        return self.lower is not None

    def as_record(self) -> dict:
        """The JSON record of ``cascade-theory sigma --json`` (one line per point)."""
        out = {"d": self.d, "lam": self.lam, "r": self.r, "digits": self.digits}
        out["sigma"] = self.sigma
        if self.model is not None:
            out["model"] = self.model.as_dict()
        if self.excess is not None:
            out["s"] = self.excess
        if self.certified:
            out |= {"lower": self.lower, "upper": self.upper}
        return out | {"predicted_seconds": self.predicted_seconds, "seconds": self.seconds}

    def lines(self, *, single: bool = True) -> list[str]:
        """The text the command line prints (``single``: the long form of one point)."""
        where = f"d={self.d}, lam={self.lam}, r={self.r}"
        head = f"sigma({self.model.name}: {where})" if self.model is not None else f"sigma({where})"
        head += f" = {self.sigma}"
        if not single:
            if self.excess is not None:
                head += f"  s = sigma - d - lam = {self.excess}"
            if self.certified:
                n = significant_digits(self.certified_text) if self.certified_text else 0
                head += f"  certified [{self.lower}, {self.upper}] ({n} digits proved)"
            return [head]
        out = [head]
        if self.model is not None:
            out.append(f"model: {strict_json(self.model.as_dict())}")
        elif self.excess is not None:  # huge d: the bounds in words, s to every digit
            out.append("bounds: d + lam + 1 <= sigma <= d + lam + 2")
            out.append(f"s = sigma - d - lam = {self.excess}")
        else:
            lo, hi = self.bounds
            out.append(f"bounds: {_frac(lo)} <= sigma <= {_frac(hi)}")
        if self.certified:
            out.append(f"certified: {self.lower} <= sigma <= {self.upper}  ({self.method})")
            out.append(proved_line(self.certified_text))
        return out

    def _repr_html_(self) -> str:
        from ..outputs.notebook import record_html

        return record_html(f"sigma, {self.method}", self.as_record())


def significant_digits(text: str) -> int:
    """The number of significant digits of a decimal text (``"0.0120"``: 3).

    Examples
    --------
    >>> significant_digits("5.2336"), significant_digits("-0.00120e5"), significant_digits("3")
    (5, 3, 1)
    """
    mantissa = text.lower().lstrip("+-").split("e")[0].replace(".", "")
    return len(mantissa.lstrip("0")) or 1


def proved_line(text: str | None) -> str:
    """The line that says how many digits an enclosure proves, and which.

    Examples
    --------
    >>> proved_line("5.2336526144368812942028012284")
    'proved: 29 digits, 5.2336526144368812942028012284 (every number in the enclosure rounds to it)'
    """
    if not text:
        return "proved: no digit (the enclosure is wider than its leading digit)"
    n = significant_digits(text)
    return (
        f"proved: {n} digit{'s' if n != 1 else ''}, {text} "
        "(every number in the enclosure rounds to it)"
    )


def sigma_point(
    shown: tuple[str, str, str],
    point,
    digits: int,
    *,
    certified: bool = False,
    predicted_seconds: float | None = None,
) -> SigmaResult:
    """Sigma of ``point`` (a Params: the paper's model; or a collision model), timed.

    ``shown`` is the point as the user typed it (``d``, ``lam``, ``r``).
    """
    from ..collision import is_model as model_given
    from .exponent import sigma, sigma_bounds, sigma_enclosure, sigma_excess

    is_model = model_given(point)
    args = (point,) if is_model else (point, None, None)
    start = time.perf_counter()
    text = mpmath.nstr(sigma(*args, digits=digits), digits, strip_zeros=False)
    enc = sigma_enclosure(*args, digits=digits) if certified else None
    lower = upper = None
    if enc is not None:
        lower = decimal_outward(enc.lower, digits + 5, "down")
        upper = decimal_outward(enc.upper, digits + 5, "up")
    method = enc.method if enc is not None else "root verified at a second precision"
    excess = None
    if not is_model and point.d + point.lam >= HUGE_D:
        excess = mpmath.nstr(sigma_excess(point, digits=digits), digits, strip_zeros=False)
    seconds = time.perf_counter() - start
    return SigmaResult(
        *shown,
        digits,
        text,
        mpmath.mpf(text),
        lower,
        upper,
        method,
        predicted_seconds,
        seconds,
        model=point if is_model else None,
        bounds=None if is_model else sigma_bounds(point.d, point.lam),
        excess=excess,
        certified_text=enc.certified_digits if enc is not None else None,
    )


def model_wanted(lam, r, **options) -> bool:
    """Whether the options spell a model other than the paper's ``0 <= lam <= 1``.

    Examples
    --------
    >>> model_wanted("1", "0"), model_wanted("-1/2", "0"), model_wanted("1", "uniform:0:1")
    (False, True, True)
    """
    from ..collision import is_law_text

    if any(options.values()) or is_law_text(str(r)):
        return True
    return any(part.strip().startswith("-") for part in str(lam).split(","))


def sigma_result(
    d: object,
    lam: object,
    r: object = 0,
    *,
    digits: int = 30,
    certified: bool = False,
    angle: str | None = None,
    masses=None,
    fractions=None,
    radii=None,
) -> SigmaResult:
    """sigma(d, lam, r) at one point, as ``cascade-theory sigma --json`` computes it.

    Parameters
    ----------
    d, lam, r : str or number
        Dimension, rate index and restitution (strings are exact; ``r`` may be
        a law such as ``"uniform:0:1/2"``; ``lam < 0`` is a soft potential).
    digits : int
        Significant digits (default 30).
    certified : bool
        Also prove an enclosure with Arb (``lower``, ``upper``).
    angle, masses, fractions, radii : optional
        A collision model, as the options of ``sigma``
        (:func:`~cascade_theory.collision.model_from_options`).

    Returns
    -------
    SigmaResult
        ``as_record()`` is the JSON line of ``sigma --json``.

    Examples
    --------
    >>> rec = sigma_result(2, 1, 0, digits=12, certified=True).as_record()
    >>> rec["sigma"], rec["lower"], rec["upper"]  # 2D hard spheres: 4.15 in Sec. VI
    ('4.14921916662', '4.1492191666175528', '4.1492191666212872')
    """
    from ..collision import is_model, model_from_options
    from ..core.params import Params, check_digits
    from ..cost.prediction import predict_seconds

    digits = check_digits(digits)
    shown = (str(d), str(lam), str(r))
    options = {"angle": angle, "masses": masses, "fractions": fractions, "radii": radii}
    point = (
        model_from_options(d, lam, r, **options)
        if model_wanted(lam, r, **options)
        else Params(d, lam, r)
    )
    if certified and getattr(point, "certifiable", True) is False:
        raise ParameterError("certified", True, "a model with an Arb root function")
    hint = {"model": point} if is_model(point) else {}
    predicted = predict_seconds("sigma", digits=digits, **hint)
    if certified:
        predicted += predict_seconds("enclosure", digits=digits, **hint)
    return sigma_point(shown, point, digits, certified=certified, predicted_seconds=predicted)
