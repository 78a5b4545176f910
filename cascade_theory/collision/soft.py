"""Soft potentials: the paper's model with a rate index ``-1 < lam < 0``.

A pair potential ``U ~ r^-nu`` gives a collision rate ``|g|^lam`` with
``lam = 1 - 2(d - 1)/nu``: hard spheres are ``nu -> oo`` (``lam = 1``),
Maxwell molecules ``nu = 2(d - 1)`` (``lam = 0``), softer potentials
``nu < 2(d - 1)`` give ``lam < 0``.  The derivation of Eqs. (lbe), (root) and
Euler's integral behind Eq. (main) need only the angular integral

    <mu^(lam/2)> = C int_0^1 mu^((lam - 1)/2) (1 - mu)^((d - 3)/2) dmu

to be finite, that is ``lam > -1``: the closed form (the root function of
:mod:`cascade_theory.driven.exponent`)

    G(s) = q^s R(s) + 2F1(-s/2, (lam + 1)/2; (d + lam)/2; 1 - p^2) - 1,
    R(s) = Gamma((s + lam + 1)/2) Gamma((d + lam)/2)
           / [Gamma((s + lam + d)/2) Gamma((lam + 1)/2)]

holds on ``-1 < lam <= 1``.  At ``lam = -1`` the rate of grazing impacts
(``mu -> 0``) diverges: the total collision rate is infinite and the linear
Boltzmann equation has no finite loss term, so ``lam <= -1`` is refused.

:func:`main_root_mp` and :func:`main_root_arb` evaluate that closed form for
any ``lam > -1`` (the angle laws of :mod:`.angles` use it with an effective
index); they are the one implementation in :mod:`cascade_theory.collision.main_equation`,
re-exported here.  :class:`SoftPotentialModel` is the collision model: its
:meth:`~SoftPotentialModel.closed_form` sends the solver and the enclosure down the
paper's path (huge ``d`` included), so for ``0 <= lam <= 1`` it gives the paper's
exponent to every digit.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import flint
import mpmath
import numpy as np

from ..core.params import ParameterError, check_digits, check_dimension, check_restitution, exact
from ..core.precision import at_two_precisions, to_mpf
from .averages import mean_rate_weight
from .impact import impact_average_mp
from .main_equation import MainParams, closed_form_extra_digits, main_root_arb, main_root_mp
from .model import CollisionModel, CostHint
from .rule import alpha, alpha_np, beta, beta_np

__all__ = [
    "SoftPotentialModel",
    "check_soft_lam",
    "closed_form_extra_digits",
    "grazing_limit_sigma",
    "grazing_root_function",
    "main_root_arb",
    "main_root_mp",
]

GRAZING = (
    "the angular integral <mu^(lam/2)> over Eq. (g) diverges at grazing impacts mu -> 0 "
    "for lam <= -1: the total collision rate is infinite"
)


def check_soft_lam(lam: object, name: str = "lam") -> Fraction:
    """``lam`` as an exact Fraction, refused unless ``-1 < lam <= 1``.

    Examples
    --------
    >>> check_soft_lam("-0.5")
    Fraction(-1, 2)
    >>> check_soft_lam(-1)
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: lam = -1 is out of range: allowed -1 < lam <= 1 (...)
    """
    value = exact(lam, name)
    if value <= -1:
        raise ParameterError(name, lam, "-1 < lam <= 1", GRAZING)
    if value > 1:
        raise ParameterError(name, lam, "-1 < lam <= 1")
    return value


class SoftPotentialModel(CollisionModel):
    """The paper's collision rule with a rate ``|g . n|^lam``, ``-1 < lam <= 1``.

    For ``0 <= lam <= 1`` this is the paper's model (:class:`PaperModel`,
    same exponent to every digit); ``-1 < lam < 0`` are soft potentials.

    Parameters
    ----------
    d, lam, r : number
        Dimension ``d >= 1``, rate index ``-1 < lam <= 1``, ``0 <= r < 1``.

    Examples
    --------
    >>> m = SoftPotentialModel(3, "-0.5", 0)
    >>> m.as_dict()
    {'model': 'soft', 'd': '3', 'lam': '-1/2', 'r': '0'}
    >>> round(m.mean_rate(), 6)  # <|cos|^(-1/2)> in 3D = 1/(1 - 1/2) = 2
    2.0
    """

    name = "soft"
    title = "a soft potential"

    def __init__(self, d: object, lam: object, r: object = 0) -> None:
        self.d = check_dimension(d)
        self.lam = check_soft_lam(lam)
        self.r = check_restitution(r)
        self.p = (1 - self.r) / 2

    def __repr__(self) -> str:
        return f"SoftPotentialModel(d={self.d}, lam={self.lam}, r={self.r})"

    @property
    def extra_digits(self) -> int:
        """Digits lost near ``z = 1``, ``d = 1`` and in large ``d``."""
        return closed_form_extra_digits(self.d, self.p)

    def closed_form(self) -> MainParams:
        """``(d, lam, r)``: the root function is Eq. (main) at the model's own ``lam``.

        Examples
        --------
        >>> SoftPotentialModel(3, "-0.5", 0).closed_form().lam
        Fraction(-1, 2)
        """
        return MainParams(self.d, self.lam, self.r)

    def root_function_mp(self, s, dps: int = 30) -> mpmath.mpf:
        """``G(s)`` by Eq. (main) with ``lam > -1`` (tested against the quadrature)."""
        with mpmath.workdps(dps + self.extra_digits):
            return +main_root_mp(mpmath.mpf(s), self.d, self.lam, self.p)

    def root_function_arb(self, s: flint.arb) -> flint.arb:
        """``G(s)`` by Eq. (main) in Arb."""
        return main_root_arb(s, self.d, self.lam, self.p)

    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``<mu^(lam/2) fn(alpha, beta)>`` over Eq. (g) by quadrature (head-on in 1D)."""
        p, lam = to_mpf(self.p), to_mpf(self.lam)
        return impact_average_mp(lambda mu: fn(alpha(mu, p), beta(mu, p)), self.d, lam / 2)

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events: ``mu ~ Beta((lam + 1)/2, (d - 1)/2)`` (``mu = 1`` in 1D), Eq. (sp)."""
        d, lam, p = float(self.d), float(self.lam), float(self.p)
        mu = np.ones(n) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, n)
        return alpha_np(mu, p), beta_np(mu, p)  # Eq. (sp)

    def mean_rate(self) -> float:
        """``<mu^(lam/2)>`` over Eq. (g), closed form (finite for ``lam > -1``)."""
        return mean_rate_weight(float(self.lam), float(self.d))

    def options(self) -> dict[str, str]:
        """``d``, ``lam``, ``r`` exactly."""
        return {"d": str(self.d), "lam": str(self.lam), "r": str(self.r)}

    def paper_reduction(self) -> CollisionModel | None:
        """The paper's model for ``0 <= lam <= 1``."""
        from .paper import PaperModel  # lazy: the paper's model imports this module's checks

        return PaperModel(self.d, self.lam, self.r) if self.lam >= 0 else None

    def as_dict(self) -> dict:
        """Model name, ``d``, ``lam``, ``r`` (exact, as strings)."""
        return {"model": self.name, "d": str(self.d), "lam": str(self.lam), "r": str(self.r)}

    def cost_hint(self) -> CostHint:
        """Eq. (main) on the paper's solver (:meth:`closed_form`): the paper's cost law.

        Examples
        --------
        >>> SoftPotentialModel(3, "-0.5", 0).cost_hint()
        CostHint(path='paper', size=1)
        """
        return CostHint("paper")


def grazing_root_function(s, d: Fraction, p: Fraction) -> mpmath.mpf:
    """``H(s) = lim_{lam -> -1} G(s)/b``, ``b = (lam + 1)/2``, at the current precision (d > 1).

    With ``1/Gamma(b) ~ b`` and ``B(b, c - b) ~ 1/b`` in Eq. (main) (Euler's
    integral for the 2F1), ``c0 = (d - 1)/2``, ``z = 1 - p^2``:

        H(s) = q^s B(s/2, c0) + int_0^1 t^-1 (1 - t)^(c0 - 1) [(1 - z t)^(s/2) - 1] dt.

    Examples
    --------
    >>> import mpmath
    >>> H = grazing_root_function(mpmath.mpf(2), Fraction(3), Fraction(1, 2))
    >>> print(mpmath.nstr(H, 10))  # s = 2: (q^2 - z)/c0 = (1/4 - 3/4)/1
    -0.5
    """
    s = mpmath.mpf(s)
    c0 = to_mpf((d - 1) / 2)
    z = to_mpf(1 - p * p)
    head = to_mpf(1 - p) ** s * mpmath.beta(s / 2, c0)
    pp = to_mpf(p * p)

    def bracket(t):  # [(1 - z t)^(s/2) - 1] / t, with 1 - z t = p^2 + z (1 - t)
        return mpmath.expm1(s / 2 * mpmath.log1p(-z * t)) / t

    def near_one(u):  # 1 - t = u^(1/c0): (1 - t)^(c0 - 1) dt = du / c0
        w = u ** (1 / c0)
        return (mpmath.expm1(s / 2 * mpmath.log(pp + z * w)) / (1 - w)) / c0

    u_half = mpmath.mpf(2) ** (-c0)
    scale = pp**c0  # where 1 - z t turns over from z (1 - t) to p^2
    cuts = sorted({x for x in (scale, 10 * scale, 100 * scale) if x < u_half})
    low = mpmath.quad(lambda t: (1 - t) ** (c0 - 1) * bracket(t), [0, mpmath.mpf(1) / 2])
    tail = low + mpmath.quad(near_one, [0, *cuts, u_half])
    return head + tail


def grazing_limit_sigma(d: object, r: object, *, digits: int = 30) -> mpmath.mpf:
    """``lim_{lam -> -1+} sigma(d, lam, r) = d - 1 + s*`` with ``H(s*) = 0`` (d > 1).

    The total rate diverges as ``lam -> -1`` but the normalised root function
    ``G/b`` has the finite limit :func:`grazing_root_function`, so the
    exponent has a limit; the theory itself stops there (``lam <= -1`` refused).

    Examples
    --------
    >>> import mpmath
    >>> print(mpmath.nstr(grazing_limit_sigma(3, 0, digits=12), 12))
    3.37904378293
    """
    digits = check_digits(digits)
    d_, r_ = check_dimension(d), check_restitution(r)
    if d_ == 1:
        raise ParameterError("d", d, "d > 1", "in 1D sigma = 2 + lam for every lam")
    p = (1 - r_) / 2

    def solve(dps: int) -> mpmath.mpf:
        with mpmath.workdps(dps + closed_form_extra_digits(d_, p)):
            s = mpmath.findroot(lambda x: grazing_root_function(x, d_, p), mpmath.mpf("1.5"))
            return to_mpf(d_ - 1) + s

    return at_two_precisions(solve, digits, "grazing_limit_sigma", relative=True)
