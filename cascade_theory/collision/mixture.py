"""A random restitution coefficient: each collision draws r from a finite law.

Collision ``k`` happens with restitution coefficient ``r_k`` with probability
``w_k`` (independently of the impact, whose law is the paper's Eq. (g)).  The
rate ``|(u1 - u2) . n|^lam`` does not depend on ``r``, so every component has
the same rate weight ``<mu^(lam/2)>`` and the root function of Eq. (root) is
the weighted mean of the components' root functions,

    G(s) = sum_k w_k G_k(s),

with ``G_k`` the closed form of Eq. (main) at ``r = r_k``, each evaluated by the one
implementation of Eq. (main) (:class:`~cascade_theory.collision.main_equation.MainEquation`):
:meth:`RestitutionMixture.root_function_mp` for the solver (huge ``d`` included, where
the 2F1 is summed with a proved tail), :meth:`RestitutionMixture.root_function_arb`
for the certified enclosure (the weights exact rationals).  The general quadrature over
the events stays as :meth:`~cascade_theory.collision.CollisionModel.root_function_quad`,
the independent check the conformance battery compares it with.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction

import flint
import mpmath
import numpy as np

from ..core.params import ParameterError, exact
from ..core.precision import to_arb, to_mpf
from .main_equation import main_equation, main_root_arb
from .model import CollisionModel, CostHint, gas_runs, gas_view
from .paper import PaperModel
from .rule import alpha_np, beta_np

__all__ = ["RestitutionMixture"]


class RestitutionMixture(CollisionModel):
    """Restitution coefficient ``r_k`` with probability ``w_k`` in each collision.

    Parameters
    ----------
    d, lam : number
        Spatial dimension and homogeneity index, as for the paper's model.
    rs : sequence of numbers
        The restitution coefficients, each ``0 <= r_k < 1``.
    weights : sequence of numbers
        Their probabilities (positive; normalised here).

    Examples
    --------
    >>> m = RestitutionMixture(3, 1, ["0.2", "0.8"], [1, 3])
    >>> m.weights
    (Fraction(1, 4), Fraction(3, 4))
    >>> m.as_dict()["r"]
    ['1/5', '4/5']
    """

    name = "restitution-mixture"
    title = "a finite law of restitution coefficients"

    def __init__(
        self, d: object, lam: object, rs: Sequence[object], weights: Sequence[object]
    ) -> None:
        rs, weights = list(rs), list(weights)
        if not rs or len(rs) != len(weights):
            raise ParameterError(
                "weights", weights, f"one positive weight per restitution coefficient ({len(rs)})"
            )
        self.components = tuple(PaperModel(d, lam, r) for r in rs)
        ws = [exact(w, "weights") for w in weights]
        if any(w <= 0 for w in ws):
            raise ParameterError("weights", weights, "positive numbers")
        total = sum(ws)
        self.weights = tuple(w / total for w in ws)

    @property
    def d(self) -> Fraction:  # type: ignore[override]
        """Spatial dimension (exact)."""
        return self.components[0].d

    @property
    def lam(self) -> Fraction:  # type: ignore[override]
        """Homogeneity index (exact)."""
        return self.components[0].lam

    def __repr__(self) -> str:
        rs = ", ".join(str(c.r) for c in self.components)
        ws = ", ".join(str(w) for w in self.weights)
        return f"RestitutionMixture(d={self.d}, lam={self.lam}, rs=[{rs}], weights=[{ws}])"

    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``sum_k w_k <mu^(lam/2) fn(alpha_k, beta_k)>`` by the components' quadrature.

        Examples
        --------
        >>> import mpmath
        >>> m = RestitutionMixture(3, 1, [0, "0.5"], [1, 1])
        >>> print(mpmath.nstr(m.event_average_mp(lambda a, b: 1), 12))  # <|cos|> in 3D
        0.5
        """
        total = mpmath.mpf(0)
        for w, component in zip(self.weights, self.components, strict=True):
            weight = mpmath.mpf(w.numerator) / w.denominator
            total += weight * component.event_average_mp(fn)
        return total

    def root_function_mp(self, s, dps: int = 30) -> mpmath.mpf:
        """``G(s) = sum_k w_k G_k(s)`` to ``dps`` digits, each ``G_k`` Eq. (main) at ``r_k``.

        Each term by :meth:`~cascade_theory.collision.main_equation.MainEquation.mp` (which adds
        the digits its closed form loses, and sums the 2F1 with a proved tail from
        ``d = SERIES_D`` on): the paper's path, huge ``d`` included.  The quadrature over
        the events (:meth:`root_function_quad`) is the independent check.

        Examples
        --------
        >>> import mpmath
        >>> m = RestitutionMixture(3, 1, ["0.2", "0.8"], [1, 3])
        >>> abs(m.root_function_mp(mpmath.mpf("1.5"), 20) - m.root_function_quad("1.5", 20)) < 1e-18
        True
        """
        with mpmath.workdps(dps + 5):
            s = mpmath.mpf(s)
            total = mpmath.mpf(0)
            for w, component in zip(self.weights, self.components, strict=True):
                eq = main_equation(self.d, self.lam, component.p)
                total += to_mpf(w) * eq.mp(s, dps + 2)  # Eq. (main) at r_k
        return +total

    def root_function_arb(self, s: flint.arb) -> flint.arb:
        """``G(s) = sum_k w_k G_k(s)`` in Arb, each ``G_k`` the closed form of Eq. (main).

        Exact: the weights are rationals and every ``G_k`` is an Arb ball, so the
        sum is a rigorous enclosure at the current python-flint precision.

        Examples
        --------
        >>> m = RestitutionMixture(1, 1, [0, "0.5"], [1, 3])
        >>> m.root_function_arb(flint.arb(1)).contains(0)  # 1D: p + q - 1 = 0 for every r
        True
        """
        total = flint.arb(0)
        for w, component in zip(self.weights, self.components, strict=True):
            total += to_arb(w) * main_root_arb(s, self.d, self.lam, component.p)  # Eq. (main)
        return total

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events: the component by its weight, the impact as in the paper's model.

        Examples
        --------
        >>> m = RestitutionMixture(1, 1, [0, "0.5"], [1, 1])
        >>> a, b = m.sample_stretches(np.random.default_rng(1), 4)
        >>> np.round(a + b, 12).tolist()  # 1D: alpha + beta = 1 for every r
        [1.0, 1.0, 1.0, 1.0]
        """
        ps = np.array([float(c.p) for c in self.components])
        k = rng.choice(len(ps), size=n, p=[float(w) for w in self.weights])
        mu = self.components[0].sample_mu(rng, n)
        return alpha_np(mu, ps[k]), beta_np(mu, ps[k])  # Eq. (sp), per event

    def mean_rate(self) -> float:
        """``<mu^(lam/2)>``: the rate does not depend on ``r``."""
        return self.components[0].mean_rate()

    @property
    def engines(self) -> frozenset[str]:  # type: ignore[override]
        """The cascade; the gas for integer ``d`` and ``0 <= lam <= 1``."""
        gas = {"gas"} if gas_runs(self.d, self.lam) else set()
        return frozenset({"cascade"} | gas)

    def options(self) -> dict[str, str]:
        """``d``, ``lam`` and ``r=values:...:weights:...``."""
        values = ",".join(str(c.r) for c in self.components)
        weights = ",".join(str(w) for w in self.weights)
        r = f"values:{values}:weights:{weights}"
        return {"d": str(self.d), "lam": str(self.lam), "r": r}

    def paper_reduction(self) -> CollisionModel | None:
        """The paper's model when every component has the same ``r``."""
        rs = {c.r for c in self.components}
        return self.components[0] if len(rs) == 1 else None

    def gas_view(self) -> dict:
        """The finite law: ``(K, r_1..r_K, cumulative weights)``."""
        rs = [float(c.r) for c in self.components]
        cum = np.cumsum([float(w) for w in self.weights])
        cum[-1] = 1.0
        p = 0.5 * (1 - float(np.dot(rs, cum)))  # unused by the finite law's kernel
        return gas_view(p=p, law="finite", law_par=(len(rs), *rs, *cum.tolist()))

    def as_dict(self) -> dict:
        """Model name, ``d``, ``lam``, the list of ``r`` and of weights (exact, as strings)."""
        return {
            "model": self.name,
            "d": str(self.d),
            "lam": str(self.lam),
            "r": [str(c.r) for c in self.components],
            "weights": [str(w) for w in self.weights],
        }

    def cost_hint(self) -> CostHint:
        """One unit per component: its quadrature (sigma), its closed form in Arb (enclosure).

        Examples
        --------
        >>> RestitutionMixture(3, 1, ["0.2", "0.8"], [1, 3]).cost_hint()
        CostHint(path='mixture', size=2)
        """
        return CostHint("mixture", len(self.components))
