"""The choice of method for phi and a_n: the exact series, the asymptotic form, or ``"auto"``.

``"auto"`` takes the exact series when the cost model predicts it within a
budget (``max_seconds``, else :data:`AUTO_SECONDS`) and the asymptotic form
otherwise.  The asymptotic form of ``1 - phi`` exists only in its regime
(:func:`asymptotic_regime`): the saddle point of docs/asymptotic.md.

Examples
--------
>>> choice = phi_method("2^-1000", 1, 10)  # the exact series: 153,000 working digits
>>> choice.method
'asymptotic'
>>> phi_method("0.5", 1, 10).method  # outside the saddle point's regime: exact only
'exact'
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath

from ..core.params import ParameterError

__all__ = [
    "AUTO_SECONDS",
    "METHODS",
    "MethodChoice",
    "a_n_method",
    "asymptotic_regime",
    "check_method",
    "choose_method",
    "phi_method",
]

METHODS = ("exact", "asymptotic", "auto")
AUTO_SECONDS = 60.0
"""``method="auto"`` without ``max_seconds``: exact when predicted within this."""


@dataclass(frozen=True)
class MethodChoice:
    """One point's method and its predicted seconds (exact and asymptotic, if available).

    Attributes
    ----------
    method : str
        ``"exact"`` or ``"asymptotic"``: the method that runs.
    predicted : float
        Predicted seconds of the chosen method.
    exact : float
        Predicted seconds of the exact series (``inf`` when not predicted).
    asymptotic : float or None
        Predicted seconds of the asymptotic form, None outside its regime.
    """

    method: str
    predicted: float
    exact: float
    asymptotic: float | None


def check_method(method: object) -> str:
    """``method`` if it is one of :data:`METHODS`; else a :class:`ParameterError`.

    Examples
    --------
    >>> check_method("auto")
    'auto'
    """
    if method not in METHODS:
        raise ParameterError("method", method, "one of " + ", ".join(METHODS))
    return method


def choose_method(
    method: str, exact: float, asymptotic: float | None, *, max_seconds: float | None = None
) -> MethodChoice:
    """The method that runs: ``"auto"`` is exact when its prediction fits the budget.

    Examples
    --------
    >>> choose_method("auto", 120.0, 0.01).method  # over AUTO_SECONDS
    'asymptotic'
    >>> choose_method("auto", 120.0, 0.01, max_seconds=200).method
    'exact'
    """
    method = check_method(method)
    if method == "asymptotic" and asymptotic is None:
        raise ParameterError("method", "asymptotic", "exact or auto here (no asymptotic form)")
    if method == "auto":
        limit = max_seconds or AUTO_SECONDS
        method = "exact" if asymptotic is None or exact <= limit else "asymptotic"
    return MethodChoice(method, exact if method == "exact" else asymptotic, exact, asymptotic)


def asymptotic_regime(x: object, lam: object) -> bool:
    """Whether the saddle point of ``1 - phi`` applies: ``x^lam < 1 / (2^lam - 1)``.

    Examples
    --------
    >>> asymptotic_regime("2^-30", 1), asymptotic_regime("2", 1)
    (True, False)
    """
    from .cutoff import check_lam, parse_x

    lam_v, xv = float(check_lam(lam)), parse_x(x)
    with mpmath.workdps(20):
        return bool(xv == 0 or lam_v * mpmath.log(xv) < -mpmath.log(2**lam_v - 1))


def phi_method(
    x: object, lam: object, digits: int, method: str = "auto", *, max_seconds: float | None = None
) -> MethodChoice:
    """The method of ``phi(x)`` and ``1 - phi`` (d = 1, r = 0) at ``digits``, with its cost.

    Parameters
    ----------
    x, lam : str or number
        The point (``x`` may be a power such as ``"2^-100"``).
    digits : int
        Significant digits.
    method : str
        ``"exact"``, ``"asymptotic"`` or ``"auto"``.
    max_seconds : float, optional
        The budget of ``"auto"`` (default :data:`AUTO_SECONDS`).
    """
    from ..cost.prediction import predict_seconds

    where = {"x": x, "lam": lam, "digits": digits}
    if check_method(method) == "asymptotic":
        exact = float("inf")  # not needed: skip the plan
    else:
        exact = predict_seconds("phi", **where) + predict_seconds("one_minus_phi", **where)
    small = asymptotic_regime(x, lam)
    asym = predict_seconds("one_minus_phi_asymptotic", **where) if small else None
    return choose_method(method, exact, asym, max_seconds=max_seconds)


def a_n_method(
    n: int, lam: object, digits: int, method: str = "auto", *, max_seconds: float | None = None
) -> MethodChoice:
    """The method of ``a_n`` (Eq. (an-g)) at ``digits``, with its cost (as :func:`phi_method`).

    Examples
    --------
    >>> a_n_method(3, 1, 10).method
    'exact'
    """
    from ..cost.prediction import predict_seconds

    where = {"n": n, "lam": lam, "digits": digits}
    exact = predict_seconds("a_n", **where)
    asym = predict_seconds("a_n_asymptotic", **where)
    return choose_method(method, exact, asym, max_seconds=max_seconds)
