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

__all__ = ["SigmaResult", "model_wanted", "sigma_point", "sigma_result"]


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
        if self.certified:
            out |= {"lower": self.lower, "upper": self.upper}
        return out | {"predicted_seconds": self.predicted_seconds, "seconds": self.seconds}

    def lines(self, *, single: bool = True) -> list[str]:
        """The text the command line prints (``single``: the long form of one point)."""
        where = f"d={self.d}, lam={self.lam}, r={self.r}"
        head = f"sigma({self.model.name}: {where})" if self.model is not None else f"sigma({where})"
        head += f" = {self.sigma}"
        if not single:
            return [head + (f"  certified [{self.lower}, {self.upper}]" if self.certified else "")]
        out = [head]
        if self.model is not None:
            out.append(f"model: {strict_json(self.model.as_dict())}")
        else:
            lo, hi = self.bounds
            out.append(f"bounds: {_frac(lo)} <= sigma <= {_frac(hi)}")
        if self.certified:
            out.append(f"certified: {self.lower} <= sigma <= {self.upper}  ({self.method})")
        return out

    def _repr_html_(self) -> str:
        from ..outputs.notebook import record_html

        return record_html(f"sigma, {self.method}", self.as_record())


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
    from .exponent import sigma, sigma_bounds, sigma_enclosure

    is_model = model_given(point)
    args = (point,) if is_model else (point, None, None)
    start = time.perf_counter()
    text = mpmath.nstr(sigma(*args, digits=digits), digits, strip_zeros=False)
    enc = sigma_enclosure(*args, digits=digits) if certified else None
    seconds = time.perf_counter() - start
    lower = upper = None
    if enc is not None:
        lower = decimal_outward(enc.lower, digits + 5, "down")
        upper = decimal_outward(enc.upper, digits + 5, "up")
    method = enc.method if enc is not None else "root verified at a second precision"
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
