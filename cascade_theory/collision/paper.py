"""The paper's collision model: one restitution coefficient, uniform impact directions.

Eq. (rule) with ``p = (1 - r)/2``, the rate ``|(u1 - u2) . n|^lam`` and ``n``
uniform on the sphere: events are impacts ``mu`` with the density of Eq. (g)
weighted by ``mu^(lam/2)`` (Eq. (lbe)), that is ``mu ~ Beta((lam+1)/2, (d-1)/2)``
given an event, and the outgoing speeds are those of Eq. (sp).
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import mpmath
import numpy as np

from ..core.params import Params
from ..core.precision import to_mpf
from .averages import mean_rate_weight
from .impact import impact_average_mp
from .model import ParamsModel, gas_runs
from .model import gas_view as _gas_view
from .rule import alpha, alpha_np, beta, beta_np, m_s, m_s_arb

__all__ = ["PaperModel"]


class PaperModel(ParamsModel):
    """The model of the paper: ``(d, lam, r)`` with Eq. (rule), Eq. (g) and Eq. (sp).

    Parameters
    ----------
    d, lam, r : number
        As for :class:`~cascade_theory.core.params.Params` (exact; strings are decimals).

    Examples
    --------
    >>> m = PaperModel(3, 1, 0)
    >>> m.as_dict()
    {'model': 'paper', 'd': '3', 'lam': '1', 'r': '0'}
    >>> round(m.mean_rate(), 12)  # <|cos theta|> over the 3D sphere = 1/2
    0.5
    """

    name = "paper"
    title = "the paper's model"
    m_s_mp = staticmethod(m_s)
    """``M_s(mu, p)`` in mpmath (:func:`~cascade_theory.collision.m_s`), for the proofs."""
    m_s_arb = staticmethod(m_s_arb)
    """``M_s(mu, p)`` in Arb (:func:`~cascade_theory.collision.m_s_arb`), for the proofs."""

    def __init__(self, d: object, lam: object = 1, r: object = 0) -> None:
        self.params = d if isinstance(d, Params) else Params(d, lam, r)

    @property
    def p(self) -> Fraction:
        """Collision parameter ``p = (1 - r)/2`` (exact)."""
        return self.params.p

    def __repr__(self) -> str:
        return f"PaperModel(d={self.d}, lam={self.lam}, r={self.r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, PaperModel) and self.params == other.params

    def __hash__(self) -> int:
        return hash(("paper", self.params))

    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``<mu^(lam/2) fn(alpha, beta)>`` over Eq. (g) by tanh-sinh quadrature.

        :func:`~cascade_theory.collision.impact.impact_average_mp` with the rate
        weight as its power: the endpoint singularities are substituted away and
        each quadrature is verified by its error estimate (a
        :class:`~cascade_theory.core.precision.VerificationError` otherwise).

        Examples
        --------
        >>> import mpmath
        >>> print(mpmath.nstr(PaperModel(3, 1, 0).event_average_mp(lambda a, b: 1), 12))
        0.5

        (``<|cos theta|>`` over the 3D sphere is 1/2.)
        """
        p, lam = to_mpf(self.p), to_mpf(self.lam)
        if self.d == 1:  # head-on only: mu = 1
            return mpmath.mpf(fn(alpha(mpmath.mpf(1), p), beta(mpmath.mpf(1), p)))
        # Eqs. (lbe), (sp): the rate weight mu^(lam/2) goes into the substitution
        return impact_average_mp(lambda mu: fn(alpha(mu, p), beta(mu, p)), self.d, lam / 2)

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events: ``mu ~ Beta((lam+1)/2, (d-1)/2)`` (``mu = 1`` in 1D), then Eq. (sp).

        Examples
        --------
        >>> a, b = PaperModel(1, 1, 0).sample_stretches(np.random.default_rng(0), 2)
        >>> a.tolist(), b.tolist()  # 1D, r = 0: alpha = q = 1/2, beta = p = 1/2 (Eq. (cp-1d))
        ([0.5, 0.5], [0.5, 0.5])
        """
        p = float(self.p)
        mu = self.sample_mu(rng, n)
        return alpha_np(mu, p), beta_np(mu, p)  # Eq. (sp)

    def sample_mu(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` impacts of events: ``mu ~ Beta((lam+1)/2, (d-1)/2)``, ``mu = 1`` in 1D.

        Eq. (g) weighted by the rate ``mu^(lam/2)`` (Eq. (lbe)).

        Examples
        --------
        >>> PaperModel(1, 0, 0).sample_mu(np.random.default_rng(0), 2).tolist()
        [1.0, 1.0]
        """
        d, lam = float(self.d), float(self.lam)
        return np.ones(n) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, n)

    def mean_rate(self) -> float:
        """``<mu^(lam/2)>`` over Eq. (g), closed form."""
        return mean_rate_weight(float(self.lam), float(self.d))

    @property
    def engines(self) -> frozenset[str]:  # type: ignore[override]
        """Cascade and bins always; the gas for integer ``d``."""
        base = {"cascade", "bins"}
        return frozenset(base | {"gas"} if gas_runs(self.d, self.lam) else base)

    @property
    def certifiable(self) -> bool:  # type: ignore[override]
        """Eq. (main) in Arb (:func:`cascade_theory.driven.exponent.sigma_enclosure`)."""
        return True

    def options(self) -> dict[str, str]:
        """``d``, ``lam``, ``r`` exactly."""
        return {"d": str(self.d), "lam": str(self.lam), "r": str(self.r)}

    def paper_reduction(self) -> PaperModel:
        """The model itself."""
        return self

    def gas_view(self) -> dict:
        """A fixed ``r``: ``p`` only."""
        return _gas_view(p=float(self.p))

    def as_dict(self) -> dict:
        """``{"model": "paper", "d": ..., "lam": ..., "r": ...}`` with exact values as strings."""
        return {"model": self.name, "d": str(self.d), "lam": str(self.lam), "r": str(self.r)}
