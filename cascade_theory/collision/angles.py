"""Non-uniform impact angles: a weight ``w(mu)`` on the angular measure of Eq. (g).

With impacts weighted by ``w(mu)`` (``mu = cos^2 theta``) the linear
Boltzmann equation (Eq. (lbe)) keeps its form, every average over Eq. (g)
carrying the extra factor ``w``; the power law ``f ~ v^-(d + lam + s)`` solves
it when (Eq. (root) with the weight)

    G_w(s) = <w(mu) mu^(lam/2) (alpha^s + beta^s - 1)> / <w(mu) mu^(lam/2)> = 0.

The one-parameter family :class:`PowerAngleLaw`, ``w = mu^k``, biases impacts
towards head-on (``k > 0``) or grazing (``k < 0``) collisions.  Its weight
merges with the rate weight, ``mu^(lam/2 + k) = mu^(lam'/2)`` with
``lam' = lam + 2k``, so ``G_w`` is Eq. (main) at the effective index ``lam'``
(closed form, certified in Arb for ``lam' > -1``) while the exponent is
``sigma = d + lam + s(d, lam', r)``: the angular bias shifts the root, the rate
index stays in ``d + lam``.  :class:`FunctionAngleLaw` takes any user
function (mpmath for the exponent, numpy for the simulation).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import flint
import mpmath
import numpy as np

from ..core.params import ParameterError, check_dimension, check_restitution, exact
from ..core.precision import to_mpf
from .averages import mean_mu_power
from .impact import impact_average_mp
from .main_equation import MainParams, closed_form_extra_digits, main_root_arb, main_root_mp
from .model import CollisionModel, CostHint
from .rule import alpha, alpha_np, beta, beta_np
from .soft import check_soft_lam

__all__ = ["AngleModel", "FunctionAngleLaw", "PowerAngleLaw"]


@dataclass(frozen=True)
class PowerAngleLaw:
    """``w(mu) = mu^k``: head-on biased for ``k > 0``, grazing biased for ``k < 0``.

    Examples
    --------
    >>> PowerAngleLaw("1/2").k
    Fraction(1, 2)
    """

    k: Fraction

    def __init__(self, k: object) -> None:
        object.__setattr__(self, "k", exact(k, "k"))

    def as_dict(self) -> dict:
        """``{"law": "power", "k": ...}``."""
        return {"law": "power", "k": str(self.k)}


@dataclass(frozen=True)
class FunctionAngleLaw:
    """Any weight ``w(mu) >= 0`` given in mpmath (``w_mp``) and numpy (``w_np``).

    ``w_max`` bounds ``w`` on ``[0, 1]`` (the simulation samples impacts by
    rejection from Eq. (g)); ``name`` is echoed in :meth:`as_dict`.

    Examples
    --------
    >>> law = FunctionAngleLaw(lambda mu: 1 + mu, lambda mu: 1 + mu, 2, "1 + mu")
    >>> law.as_dict()
    {'law': 'function', 'w': '1 + mu'}
    """

    w_mp: Callable
    w_np: Callable
    w_max: float
    name: str = "user function"

    def as_dict(self) -> dict:
        """``{"law": "function", "w": name}``."""
        return {"law": "function", "w": self.name}


class AngleModel(CollisionModel):
    """The paper's collision rule with impacts weighted by an angle law ``w(mu)``.

    Parameters
    ----------
    d, lam, r : number
        As for the paper (``-1 < lam <= 1`` allowed, see :mod:`.soft`).
    law : PowerAngleLaw or FunctionAngleLaw
        The weight on Eq. (g).  A power law needs ``lam + 2k > -1`` (else the
        grazing impacts carry an infinite rate).

    Examples
    --------
    >>> m = AngleModel(3, 1, 0, PowerAngleLaw(1))
    >>> m.lam_eff
    Fraction(3, 1)
    >>> m.as_dict()["angle_law"]
    {'law': 'power', 'k': '1'}
    """

    name = "angle-law"
    title = "an impact-angle law"

    def __init__(self, d: object, lam: object, r: object, law: object) -> None:
        self.d = check_dimension(d)
        self.lam = check_soft_lam(lam)
        self.r = check_restitution(r)
        self.p = (1 - self.r) / 2
        if not isinstance(law, (PowerAngleLaw, FunctionAngleLaw)):
            raise ParameterError("law", law, "a PowerAngleLaw or a FunctionAngleLaw")
        if isinstance(law, PowerAngleLaw) and self.lam + 2 * law.k <= -1:
            raise ParameterError(
                "k",
                str(law.k),
                f"k > -(1 + lam)/2 = {-(1 + self.lam) / 2}",
                "the weighted rate mu^(lam/2 + k) is not integrable at grazing impacts",
            )
        self.law = law

    def __repr__(self) -> str:
        return f"AngleModel(d={self.d}, lam={self.lam}, r={self.r}, law={self.law.as_dict()})"

    @property
    def lam_eff(self) -> Fraction | None:
        """``lam + 2k`` for a power law (the index of Eq. (main)), else None."""
        return self.lam + 2 * self.law.k if isinstance(self.law, PowerAngleLaw) else None

    @property
    def extra_digits(self) -> int:
        """Digits lost near ``z = 1``, ``d = 1`` and in large ``d``."""
        return closed_form_extra_digits(self.d, self.p)

    @property
    def certifiable(self) -> bool:
        """A power law certifies (Eq. (main) in Arb); a user function does not (a quadrature).

        Examples
        --------
        >>> AngleModel(3, 1, 0, PowerAngleLaw(1)).certifiable
        True
        >>> w = FunctionAngleLaw(lambda mu: 1 + mu, lambda mu: 1 + mu, 2)
        >>> AngleModel(3, 1, 0, w).certifiable
        False
        """
        return self.lam_eff is not None

    def closed_form(self) -> MainParams | None:
        """``(d, lam + 2k, r)`` for a power law (Eq. (main) at the effective index), else None.

        Examples
        --------
        >>> AngleModel(3, 1, 0, PowerAngleLaw("-1/2")).closed_form().lam
        Fraction(0, 1)
        """
        lam_eff = self.lam_eff
        return None if lam_eff is None else MainParams(self.d, lam_eff, self.r)

    def root_function_mp(self, s, dps: int = 30) -> mpmath.mpf:
        """Eq. (main) at ``lam + 2k`` for a power law; quadrature for a function law."""
        if self.lam_eff is None:
            return self.root_function_quad(s, dps)
        with mpmath.workdps(dps + self.extra_digits):
            return +main_root_mp(mpmath.mpf(s), self.d, self.lam_eff, self.p)

    def root_function_arb(self, s: flint.arb) -> flint.arb:
        """Eq. (main) at ``lam + 2k`` in Arb (power laws only)."""
        if self.lam_eff is None:
            raise NotImplementedError("no Arb root function for a user angle law")
        return main_root_arb(s, self.d, self.lam_eff, self.p)

    def options(self) -> dict[str, str]:
        """``d``, ``lam``, ``r`` and ``angle=power:K`` (a user function has no text)."""
        if not isinstance(self.law, PowerAngleLaw):
            raise NotImplementedError("a user angle function has no text form")
        out = {"d": str(self.d), "lam": str(self.lam), "r": str(self.r)}
        return out | {"angle": f"power:{self.law.k}"}

    def paper_reduction(self) -> CollisionModel | None:
        """The paper's model for ``w = mu^0 = 1`` and ``0 <= lam <= 1``."""
        from .paper import PaperModel

        if isinstance(self.law, PowerAngleLaw) and self.law.k == 0 and 0 <= self.lam <= 1:
            return PaperModel(self.d, self.lam, self.r)
        return None

    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``<w(mu) mu^(lam/2) fn(alpha, beta)>`` over Eq. (g) by quadrature."""
        p, lam = to_mpf(self.p), to_mpf(self.lam)
        if isinstance(self.law, PowerAngleLaw):  # mu^k joins the rate weight mu^(lam/2)
            power = lam / 2 + to_mpf(self.law.k)
            return impact_average_mp(lambda mu: fn(alpha(mu, p), beta(mu, p)), self.d, power)
        return impact_average_mp(
            lambda mu: self.law.w_mp(mu) * fn(alpha(mu, p), beta(mu, p)), self.d, lam / 2
        )

    def sample_mu(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` impacts of events: density ``w(mu) mu^(lam/2)`` times Eq. (g).

        A power law is ``Beta((lam' + 1)/2, (d - 1)/2)``; a function law is
        sampled by rejection from ``Beta((lam + 1)/2, (d - 1)/2)`` with
        acceptance ``w(mu)/w_max``.
        """
        d, lam = float(self.d), float(self.lam)
        if d == 1:
            return np.ones(n)
        if self.lam_eff is not None:
            return rng.beta((float(self.lam_eff) + 1) / 2, (d - 1) / 2, n)
        out = np.empty(0)
        while out.size < n:
            mu = rng.beta((lam + 1) / 2, (d - 1) / 2, 2 * (n - out.size) + 16)
            keep = rng.random(mu.size) * self.law.w_max < self.law.w_np(mu)
            out = np.concatenate([out, mu[keep]])
        return out[:n]

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events drawn in proportion to their rate, then Eq. (sp)."""
        mu = self.sample_mu(rng, n)
        p = float(self.p)
        return alpha_np(mu, p), beta_np(mu, p)  # Eq. (sp)

    def mean_rate(self) -> float:
        """``<w(mu) mu^(lam/2)>`` over Eq. (g): closed form for a power law."""
        if self.lam_eff is not None:
            return mean_mu_power(float(self.lam_eff) / 2, float(self.d))
        with mpmath.workdps(20):
            lam = to_mpf(self.lam)
            return float(
                impact_average_mp(lambda mu: mpmath.mpf(self.law.w_mp(mu)), self.d, lam / 2)
            )

    def as_dict(self) -> dict:
        """Model name, ``d``, ``lam``, ``r`` and the angle law."""
        return {
            "model": self.name,
            "d": str(self.d),
            "lam": str(self.lam),
            "r": str(self.r),
            "angle_law": self.law.as_dict(),
        }

    def cost_hint(self) -> CostHint:
        """Eq. (main) at ``lam + 2k`` for a power law; the general quadrature for a function law.

        Examples
        --------
        >>> AngleModel(3, 1, 0, PowerAngleLaw(1)).cost_hint()
        CostHint(path='paper', size=1)
        """
        return CostHint("quadrature" if self.lam_eff is None else "paper")  # Eq. (main) at lam_eff
