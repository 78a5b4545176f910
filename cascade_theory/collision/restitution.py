"""Random restitution: each collision draws ``r`` afresh from a law on ``[0, 1)``.

The rate ``|g . n|^lam`` does not depend on ``r``, so an event is an impact
``mu`` from Eq. (g) (weighted by ``mu^(lam/2)``) and an independent ``r`` from
the law.  Eq. (root) averages over both; the ``mu``-average at fixed ``r`` is
the closed form of Eq. (main) (Euler's integral), hence

    G(s) = E_r[q^s] R(s) + E_r[2F1(-s/2, (lam+1)/2; (d+lam)/2; 1 - p^2)] - 1,

``q = (1 + r)/2``, ``p = (1 - r)/2``.  The first expectation is closed:

* uniform on ``[lo, hi]``: ``E[q^s] = 2 (q_hi^(s+1) - q_lo^(s+1)) / ((s + 1)(hi - lo))``;
* ``Beta(a, b)``: ``E[q^s] = 2^-s 2F1(-s, a; a + b; -1)`` (Euler's integral again);

the second is a one-dimensional integral over ``r`` (mpmath tanh-sinh for the
value, ``flint.acb.integral`` for the proof).  From ``d = LAW_SERIES_D`` on the 2F1's
series is averaged term by term instead: ``E_r[2F1] - 1 = sum_k t_k E[z^k]``,
``z = 1 - p^2``, with a proved tail bound valid for every law on ``[0, 1]``
(:func:`~cascade_theory.collision.main_equation.hyp2f1_mean_minus_one_mp`); the moments are exact
for a law with ``r_moment(j) = E[r^j]`` (uniform, Beta: :func:`mean_z_power`) and the
law's ``expect_mp``/``expect_arb`` of the polynomial otherwise, so huge ``d``
(``1e17``, ``1e400``) takes milliseconds.  Laws: :class:`UniformLaw`,
:class:`BetaLaw`, :class:`PointLaw`; the finite law :class:`FiniteLaw` is the model
:class:`~cascade_theory.collision.RestitutionMixture`.
:func:`~cascade_theory.collision.parse_restitution` reads ``"uniform:LO:HI"``,
``"beta:A:B"``, ``"values:R1,R2:weights:W1,W2"``, ``"viscoelastic:C1:C2"`` or a number.

Velocity-dependent restitution ``r(g_n)`` (:class:`ViscoelasticLaw` or any
object with ``r_np``/``r_mp``) has no exact power law: :class:`AdiabaticModel`
freezes the law at one speed (the adiabatic guess of the local slope) and
:class:`ViscoelasticModel` is the law itself, for the cascade engine
(:meth:`~cascade_theory.collision.CollisionModel.sample_stretches_at`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import flint
import mpmath
import numpy as np

from ..core.params import ParameterError, check_dimension, check_restitution, exact
from ..core.precision import to_arb, to_mpf
from .averages import mean_rate_weight
from .impact import impact_average_mp
from .main_equation import (
    hyp2f1_mean_minus_one_arb,
    hyp2f1_mean_minus_one_mp,
    main_equation,
)
from .mixture import RestitutionMixture
from .model import CollisionModel, CostHint, gas_runs, gas_view
from .paper import PaperModel
from .rule import alpha, alpha_np, beta, beta_np
from .soft import (
    SoftPotentialModel,
    check_soft_lam,
    closed_form_extra_digits,
)

__all__ = [
    "LAW_SERIES_D",
    "AdiabaticModel",
    "BetaLaw",
    "FiniteLaw",
    "PointLaw",
    "RandomRestitutionModel",
    "RestitutionMixture",
    "UniformLaw",
    "ViscoelasticLaw",
    "ViscoelasticModel",
    "mean_z_power",
    "restitution_model",
]

_NAN = flint.acb(flint.arb("nan"))

LAW_SERIES_D = 10**4
"""From this d on ``E_r[2F1] - 1`` is summed over the moments ``E[z^k]`` of the law
(:func:`~cascade_theory.collision.main_equation.hyp2f1_mean_minus_one_mp`, a proved tail) instead of
integrated over ``r``: mpmath's 2F1 at ``c = (d + lam)/2`` inside the quadrature takes 4 to
12 s at d = 1e4 (15 digits) and stops converging by d = 1e6, while the series gains about
``log10(c)`` digits a term."""
_LAW_NEEDS = ("expect_mp", "mean_q_power_mp", "sample", "as_dict")


@dataclass(frozen=True)
class PointLaw:
    """Every collision has the same ``r`` (the paper's model).

    Examples
    --------
    >>> PointLaw("0.5").r
    Fraction(1, 2)
    """

    r: Fraction

    def __init__(self, r: object) -> None:
        object.__setattr__(self, "r", check_restitution(r))

    def as_dict(self) -> dict:
        """``{"law": "point", "r": ...}``."""
        return {"law": "point", "r": str(self.r)}

    def text(self) -> str:
        """``r`` exactly (``"1/2"``), as :func:`~cascade_theory.collision.parse_law` reads it."""
        return str(self.r)

    def model(self, d: object, lam: object) -> CollisionModel:
        """The paper's model (a soft potential for ``-1 < lam < 0``)."""
        if 0 <= exact(lam, "lam") <= 1:
            return PaperModel(d, lam, self.r)
        return SoftPotentialModel(d, lam, self.r)


@dataclass(frozen=True)
class FiniteLaw:
    """``r = values[k]`` with probability ``weights[k]`` (exact; normalised to sum 1).

    The law of ``"values:R1,R2,...:weights:W1,W2,..."`` and of a scene's
    ``[collision] restitution = {values = [...], weights = [...]}``;
    :func:`restitution_model` makes it a
    :class:`~cascade_theory.collision.RestitutionMixture`.

    Examples
    --------
    >>> FiniteLaw(["0.2", "0.8"], [1, 3]).weights
    (Fraction(1, 4), Fraction(3, 4))
    """

    values: tuple
    weights: tuple

    def __init__(self, values: object, weights: object) -> None:
        vs, ws = list(values), list(weights)
        if not vs or len(vs) != len(ws):
            raise ParameterError(
                "weights", ws, f"one positive weight per restitution value ({len(vs)})"
            )
        rs = tuple(check_restitution(v, "values") for v in vs)
        ws_ = [exact(w, "weights") for w in ws]
        if any(w <= 0 for w in ws_):
            raise ParameterError("weights", ws, "positive numbers")
        total = sum(ws_)
        object.__setattr__(self, "values", rs)
        object.__setattr__(self, "weights", tuple(w / total for w in ws_))

    def as_dict(self) -> dict:
        """``{"law": "finite", "values": [...], "weights": [...]}`` (exact strings)."""
        return {
            "law": "finite",
            "values": [str(v) for v in self.values],
            "weights": [str(w) for w in self.weights],
        }

    def text(self) -> str:
        """``values:R1,R2,...:weights:W1,W2,...`` (exact, weights normalised)."""
        values = ",".join(str(v) for v in self.values)
        return f"values:{values}:weights:" + ",".join(str(w) for w in self.weights)

    def model(self, d: object, lam: object) -> CollisionModel:
        """:class:`~cascade_theory.collision.RestitutionMixture` of the values."""
        return RestitutionMixture(d, lam, self.values, self.weights)


@dataclass(frozen=True)
class UniformLaw:
    """``r`` uniform on ``[lo, hi]``, ``0 <= lo <= hi <= 1`` (``lo = hi < 1`` is a point mass).

    ``hi = 1`` is allowed when ``lo < hi``: the law is continuous, so elastic collisions
    have probability zero and the law lives on ``[0, 1)`` as the model requires.

    Examples
    --------
    >>> UniformLaw(0, "0.5").as_dict()
    {'law': 'uniform', 'lo': '0', 'hi': '1/2'}
    """

    lo: Fraction
    hi: Fraction
    cost_path = "uniform"
    """The cost model's law of a model with this law of ``r`` (:class:`CostHint`)."""

    def __init__(self, lo: object, hi: object) -> None:
        lo_ = check_restitution(lo, "lo")
        hi_ = Fraction(1) if exact(hi, "hi") == 1 and lo_ < 1 else check_restitution(hi, "hi")
        if lo_ > hi_:
            raise ParameterError("lo", lo, f"lo <= hi = {hi}")
        object.__setattr__(self, "lo", lo_)
        object.__setattr__(self, "hi", hi_)

    def as_dict(self) -> dict:
        """``{"law": "uniform", "lo": ..., "hi": ...}``."""
        return {"law": "uniform", "lo": str(self.lo), "hi": str(self.hi)}

    def text(self) -> str:
        """``uniform:LO:HI`` (exact)."""
        return f"uniform:{self.lo}:{self.hi}"

    def model(self, d: object, lam: object) -> CollisionModel:
        """:class:`RandomRestitutionModel` of the law."""
        return RandomRestitutionModel(d, lam, self)

    def gas_law(self) -> tuple[str, tuple]:
        """The gas kernel's law: ``("uniform", (lo, hi))``; ``("point", (r,))`` if equal."""
        return ("point", (self.lo,)) if self.lo == self.hi else ("uniform", (self.lo, self.hi))

    def mean_hyp_arb(self, s: flint.arb, b: flint.arb, c: flint.arb) -> flint.arb:
        """``E_r[2F1(-s/2, b; c; 1 - p^2)]`` proved (closed form when ``hi = 1``)."""
        if self.hi == 1 and self.lo < 1:  # the branch point z = 1 at the endpoint
            return _mean_hyp_to_one(s, b, c, to_arb((1 - self.lo) / 2))
        return self.expect_arb(_hyp_integrand(s, b, c))

    def mean_p_power_arb(self, s: flint.arb) -> flint.arb | None:
        """``E[p^s]`` in closed form when ``hi = 1`` (else None: the general quadrature)."""
        if not (self.hi == 1 and self.lo < 1):
            return None
        p_lo = to_arb((1 - self.lo) / 2)  # E[p^s] = 2 p_lo^(s+1) / ((s + 1)(1 - lo))
        return 2 * (p_lo.log() * (s + 1)).exp() / ((s + 1) * to_arb(1 - self.lo))

    @property
    def p_min(self) -> Fraction:
        """Smallest ``p = (1 - r)/2`` of the support."""
        return (1 - self.hi) / 2

    def mean_q_power_mp(self, s) -> mpmath.mpf:
        """``E[q^s]``, closed form."""
        q_lo, q_hi = to_mpf((1 + self.lo) / 2), to_mpf((1 + self.hi) / 2)
        if self.lo == self.hi:
            return q_lo**s
        return 2 * (q_hi ** (s + 1) - q_lo ** (s + 1)) / ((s + 1) * to_mpf(self.hi - self.lo))

    def r_moment(self, j: int) -> Fraction:
        """``E[r^j]`` exactly: ``(hi^(j+1) - lo^(j+1)) / ((j + 1)(hi - lo))``.

        Examples
        --------
        >>> UniformLaw(0, "0.5").r_moment(2)  # (1/2)^2 / 3
        Fraction(1, 12)
        """
        if self.lo == self.hi:
            return self.lo**j
        return (self.hi ** (j + 1) - self.lo ** (j + 1)) / ((j + 1) * (self.hi - self.lo))

    def expect_mp(self, g: Callable) -> mpmath.mpf:
        """``E[g(r)]`` by tanh-sinh quadrature."""
        if self.lo == self.hi:
            return g(to_mpf(self.lo))
        lo, hi = to_mpf(self.lo), to_mpf(self.hi)
        return mpmath.quad(g, [lo, hi]) / (hi - lo)

    def mean_q_power_arb(self, s: flint.arb) -> flint.arb:
        """``E[q^s]`` in Arb."""
        q_lo, q_hi = to_arb((1 + self.lo) / 2), to_arb((1 + self.hi) / 2)
        if self.lo == self.hi:
            return (q_lo.log() * s).exp()
        up = (q_hi.log() * (s + 1)).exp() - (q_lo.log() * (s + 1)).exp()
        return 2 * up / ((s + 1) * to_arb(self.hi - self.lo))

    def expect_arb(self, g: Callable) -> flint.arb:
        """``E[g(r)]`` proved by ``flint.acb.integral`` (``g(r, analytic)`` on acb balls)."""
        if self.lo == self.hi:
            return g(flint.acb(to_arb(self.lo)), False).real
        lo, hi = to_arb(self.lo), to_arb(self.hi)
        return flint.acb.integral(g, lo, hi).real / (hi - lo)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws of ``r``."""
        return rng.uniform(float(self.lo), float(self.hi), n)


@dataclass(frozen=True)
class BetaLaw:
    """``r ~ Beta(a, b)`` on ``(0, 1)``, ``a, b > 0``.

    Examples
    --------
    >>> BetaLaw(2, 3).as_dict()
    {'law': 'beta', 'a': '2', 'b': '3'}
    """

    a: Fraction
    b: Fraction

    def __init__(self, a: object, b: object) -> None:
        for name, value in (("a", a), ("b", b)):
            if exact(value, name) <= 0:
                raise ParameterError(name, value, f"{name} > 0 (a Beta law on [0, 1))")
        object.__setattr__(self, "a", exact(a, "a"))
        object.__setattr__(self, "b", exact(b, "b"))

    p_min = Fraction(0)
    cost_path = "beta"
    """The cost model's law of a model with this law of ``r`` (:class:`CostHint`)."""

    def as_dict(self) -> dict:
        """``{"law": "beta", "a": ..., "b": ...}``."""
        return {"law": "beta", "a": str(self.a), "b": str(self.b)}

    def text(self) -> str:
        """``beta:A:B`` (exact)."""
        return f"beta:{self.a}:{self.b}"

    def model(self, d: object, lam: object) -> CollisionModel:
        """:class:`RandomRestitutionModel` of the law."""
        return RandomRestitutionModel(d, lam, self)

    def gas_law(self) -> tuple[str, tuple]:
        """The gas kernel's law: ``("beta", (a, b))``."""
        return ("beta", (self.a, self.b))

    def mean_hyp_arb(self, s: flint.arb, b: flint.arb, c: flint.arb) -> flint.arb:
        """``E_r[2F1(-s/2, b; c; 1 - p^2)]`` proved (:func:`_beta_mean_hyp`)."""
        return _beta_mean_hyp(s, b, c, self)

    def mean_p_power_arb(self, s: flint.arb) -> flint.arb:
        """``E[p^s]``: ``2p = 1 - r ~ Beta(b, a)``, so ``E[p^s] = 2^-s B(b+s, a)/B(b, a)``."""
        a, b = to_arb(self.a), to_arb(self.b)
        log_mean = (b + s).lgamma() + (a + b).lgamma() - b.lgamma() - (a + b + s).lgamma()
        return (log_mean - s * flint.arb(2).log()).exp()

    def r_moment(self, j: int) -> Fraction:
        """``E[r^j] = prod_(i < j) (a + i) / (a + b + i)`` exactly.

        Examples
        --------
        >>> BetaLaw(2, 3).r_moment(2)  # (2/5)(3/6)
        Fraction(1, 5)
        """
        value = Fraction(1)
        for i in range(j):
            value *= (self.a + i) / (self.a + self.b + i)
        return value

    def mean_q_power_mp(self, s) -> mpmath.mpf:
        """``E[q^s] = 2^-s 2F1(-s, a; a + b; -1)``."""
        a, b = to_mpf(self.a), to_mpf(self.b)
        return mpmath.hyp2f1(-s, a, a + b, -1) / mpmath.mpf(2) ** s

    def expect_mp(self, g: Callable) -> mpmath.mpf:
        """``E[g(r)]`` by tanh-sinh quadrature, the endpoint powers removed by substitution.

        ``r = t^(1/a)`` on ``[0, 1/2]`` and ``1 - r = u^(1/b)`` on ``[1/2, 1]``
        turn ``r^(a-1) dr`` and ``(1-r)^(b-1) dr`` into ``dt/a`` and ``du/b``.
        """
        a, b = to_mpf(self.a), to_mpf(self.b)

        def low(t):
            r = t ** (1 / a)
            return g(r) * (1 - r) ** (b - 1) / a

        def high(u):
            x = u ** (1 / b)
            return g(1 - x) * (1 - x) ** (a - 1) / b

        two = mpmath.mpf(2)
        total = mpmath.quad(low, [0, two**-a]) + mpmath.quad(high, [0, two**-b])
        return total / mpmath.beta(a, b)

    def mean_q_power_arb(self, s: flint.arb) -> flint.arb:
        """``E[q^s] = 2^-s 2F1(-s, a; a + b; -1)`` in Arb."""
        a, b = to_arb(self.a), to_arb(self.b)
        return flint.arb(-1).hypgeom_2f1(-s, a, a + b) * (-s * flint.arb(2).log()).exp()

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws of ``r``."""
        return rng.beta(float(self.a), float(self.b), n)


class RandomRestitutionModel(CollisionModel):
    """The paper's collision rule with ``r`` drawn from a law at each collision.

    Parameters
    ----------
    d, lam : number
        Dimension ``d >= 1`` and rate index ``-1 < lam <= 1``.
    law : UniformLaw, BetaLaw or PointLaw
        The law of ``r``.

    Examples
    --------
    >>> import mpmath
    >>> m = RandomRestitutionModel(3, 1, UniformLaw(0, "0.5"))
    >>> m.as_dict()["r"]
    {'law': 'uniform', 'lo': '0', 'hi': '1/2'}
    >>> print(mpmath.nstr(m.root_function_mp(1, 15), 10) > "0")  # G(1) >= 0: sigma >= d+1+lam
    True
    """

    name = "random-restitution"
    title = "a random restitution coefficient"

    def __init__(self, d: object, lam: object, law: object) -> None:
        self.d = check_dimension(d)
        self.lam = check_soft_lam(lam)
        if isinstance(law, PointLaw):
            law = UniformLaw(law.r, law.r)
        missing = [a for a in _LAW_NEEDS if not callable(getattr(law, a, None))]
        if missing or not hasattr(law, "p_min"):
            raise ParameterError(
                "law", law, "a UniformLaw, BetaLaw, PointLaw or a law with " + ", ".join(_LAW_NEEDS)
            )
        self.law = law
        self._z_moments: dict[tuple[int, int], mpmath.mpf] = {}

    def __repr__(self) -> str:
        return f"RandomRestitutionModel(d={self.d}, lam={self.lam}, law={self.law.as_dict()})"

    @property
    def series(self) -> bool:
        """Whether ``E_r[2F1] - 1`` is summed over the law's moments (``d >= LAW_SERIES_D``)."""
        return self.d >= LAW_SERIES_D

    @property
    def extra_digits(self) -> int:
        """Digits lost near ``z = 1`` (``r`` near 1), ``d = 1`` and in large ``d``."""
        p_min = self.law.p_min if self.law.p_min else Fraction(1, 2)
        return closed_form_extra_digits(self.d, p_min) + 2

    def root_function_mp(self, s, dps: int = 30) -> mpmath.mpf:
        """``G(s)``: ``E[q^s]`` closed, ``E[2F1]`` by quadrature over ``r`` (Eq. (main)).

        From ``d = LAW_SERIES_D`` on, ``E[2F1] - 1`` over the law's moments of ``z`` with
        a proved tail and ``R(s)`` by :class:`~cascade_theory.collision.main_equation.MainEquation`.

        Examples
        --------
        >>> import mpmath
        >>> m = RandomRestitutionModel(10**17, 1, UniformLaw("0.6", "0.95"))
        >>> m.series, float(m.root_function_mp(1, 15)) > 0 > float(m.root_function_mp(2, 15))
        (True, True)
        """
        d, lam = self.d, self.lam
        with mpmath.workdps(dps + self.extra_digits):
            s = mpmath.mpf(s)
            if d == 1:  # mu = 1: alpha = q, beta = p
                return +self.law.expect_mp(lambda r: ((1 + r) / 2) ** s + ((1 - r) / 2) ** s - 1)
            b, c = to_mpf((lam + 1) / 2), to_mpf((d + lam) / 2)
            if self.series:  # huge d: R by Arb's gammas, E_r[2F1] - 1 over the moments E[z^k]
                R = main_equation(d, lam, Fraction(1, 2)).gamma_ratio_mp(s)  # R has no r in it
                F1 = hyp2f1_mean_minus_one_mp(-s / 2, b, c, self._z_moment_mp)
                return +(self.law.mean_q_power_mp(s) * R + F1)  # Eq. (main), averaged over r
            R = mpmath.gammaprod([(s + to_mpf(lam + 1)) / 2, c], [(s + to_mpf(lam + d)) / 2, b])
            F = self.law.expect_mp(lambda r: mpmath.hyp2f1(-s / 2, b, c, 1 - ((1 - r) / 2) ** 2))
            return +(self.law.mean_q_power_mp(s) * R + F - 1)  # Eq. (main), averaged over r

    def _z_moment_mp(self, k: int) -> mpmath.mpf:
        """``E[z^k]``, ``z = 1 - p^2 = (1 + r)(3 - r)/4``, at the current mpmath precision.

        Exact for a law with ``r_moment`` (uniform, Beta: :func:`mean_z_power`), else
        the law's ``expect_mp`` of the polynomial (cached per precision).
        """
        if callable(getattr(self.law, "r_moment", None)):
            return to_mpf(mean_z_power(self.law, k))
        key = (mpmath.mp.prec, k)
        value = self._z_moments.get(key)
        if value is None:
            value = self.law.expect_mp(lambda r: ((1 + r) * (3 - r) / 4) ** k)
            self._z_moments[key] = value
        return value

    def _z_moment_arb(self, k: int) -> flint.arb:
        """``E[z^k]`` as an Arb ball: exact, or ``expect_arb`` of the polynomial (entire)."""
        if callable(getattr(self.law, "r_moment", None)):
            return to_arb(mean_z_power(self.law, k))
        return self.law.expect_arb(lambda r, analytic: ((1 + r) * (3 - r) / 4) ** k)

    def root_function_arb(self, s: flint.arb) -> flint.arb:
        """``G(s)`` in Arb: closed ``E[q^s]``, ``E[2F1]`` proved (Eq. (main) averaged over ``r``).

        Uniform laws with ``hi < 1``: ``flint.acb.integral`` over ``r``.  A uniform
        law reaching ``r = 1``: the integrand's branch point ``z = 1`` sits at the
        endpoint, so the integral is the closed form of :func:`_mean_hyp_to_one`.
        Beta laws: :func:`_beta_mean_hyp` (endpoint pieces by the mean-value
        theorem, the rest by ``acb.integral``).  A ball that Arb cannot make finite
        (``(d - 1 + s)/2`` an integer, where the connection formula has poles) is
        returned as it is; the sign-change proof then fails rather than lies.  From
        ``d = LAW_SERIES_D`` on: the moment series with its proved tail
        (:func:`~cascade_theory.collision.main_equation.hyp2f1_mean_minus_one_arb`).
        """
        d, lam, law = self.d, self.lam, self.law
        if d == 1:
            return self._root_arb_1d(s)
        b, c = to_arb((lam + 1) / 2), to_arb((d + lam) / 2)
        if self.series:  # huge d: the moment series with its proved tail (acb.integral is slow)
            R = main_equation(d, lam, Fraction(1, 2)).gamma_ratio_arb(s)
            F1 = hyp2f1_mean_minus_one_arb(-s / 2, b, c, self._z_moment_arb)
            return law.mean_q_power_arb(s) * R + F1  # Eq. (main), averaged over r
        lam_a, d_a = to_arb(lam), to_arb(d)
        R = (
            ((s + lam_a + 1) / 2).gamma()
            * c.gamma()
            * ((s + lam_a + d_a) / 2).rgamma()
            * b.rgamma()
        )
        mean_hyp = getattr(law, "mean_hyp_arb", None)
        mean = mean_hyp(s, b, c) if mean_hyp else law.expect_arb(_hyp_integrand(s, b, c))
        return law.mean_q_power_arb(s) * R + mean - 1  # Eq. (main), averaged over r

    def _root_arb_1d(self, s: flint.arb) -> flint.arb:
        """``E_r[q^s + p^s] - 1`` (``mu = 1``): closed for a uniform law reaching 1."""
        law = self.law
        closed = getattr(law, "mean_p_power_arb", None)
        mean_p = closed(s) if closed else None
        if mean_p is not None:
            return law.mean_q_power_arb(s) + mean_p - 1
        return law.expect_arb(
            lambda r, an: ((1 + r) / 2).pow(s, analytic=an) + ((1 - r) / 2).pow(s, analytic=an) - 1
        )

    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``E_r <mu^(lam/2) fn(alpha, beta)>``: nested quadrature (the general path)."""
        lam = to_mpf(self.lam)

        def at_r(r):
            p = (1 - r) / 2
            return impact_average_mp(lambda mu: fn(alpha(mu, p), beta(mu, p)), self.d, lam / 2)

        return self.law.expect_mp(at_r)

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events: ``mu ~ Beta((lam+1)/2, (d-1)/2)`` and ``r`` from the law, Eq. (sp)."""
        d, lam = float(self.d), float(self.lam)
        mu = np.ones(n) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, n)
        p = (1 - self.law.sample(rng, n)) / 2
        return alpha_np(mu, p), beta_np(mu, p)  # Eq. (sp), per event

    def mean_rate(self) -> float:
        """``<mu^(lam/2)>``: the rate does not depend on ``r``."""
        return mean_rate_weight(float(self.lam), float(self.d))

    @property
    def engines(self) -> frozenset[str]:  # type: ignore[override]
        """The cascade; the gas for a law it draws (uniform, beta), integer ``d``, ``lam >= 0``."""
        gas = gas_runs(self.d, self.lam) and callable(getattr(self.law, "gas_law", None))
        return frozenset({"cascade", "gas"} if gas else {"cascade"})

    def options(self) -> dict[str, str]:
        """``d``, ``lam`` and the law's text as ``r``."""
        text = getattr(self.law, "text", None)
        if text is None:
            raise NotImplementedError(f"the law {self.law!r} has no text form")
        return {"d": str(self.d), "lam": str(self.lam), "r": text()}

    def paper_reduction(self) -> CollisionModel | None:
        """The paper's model for a uniform law with ``lo = hi`` and ``0 <= lam <= 1``."""
        lo, hi = getattr(self.law, "lo", None), getattr(self.law, "hi", None)
        if lo is not None and lo == hi and 0 <= self.lam <= 1:
            return PaperModel(self.d, self.lam, lo)
        return None

    def gas_view(self) -> dict:
        """The law's kind and parameters (:meth:`UniformLaw.gas_law`, :meth:`BetaLaw.gas_law`)."""
        law, par = self.law.gas_law()
        if law == "point":
            return gas_view(p=float((1 - par[0]) / 2))
        return gas_view(law=law, law_par=tuple(float(x) for x in par))

    def as_dict(self) -> dict:
        """Model name, ``d``, ``lam`` and the law of ``r``."""
        return {"model": self.name, "d": str(self.d), "lam": str(self.lam), "r": self.law.as_dict()}

    def cost_hint(self) -> CostHint:
        """A quadrature over ``r`` of Eq. (main)'s 2F1: the law's own path (uniform or beta).

        A registered law without a ``cost_path`` is predicted as the uniform law's
        quadrature (the same work: one tanh-sinh quadrature over ``r``).

        Examples
        --------
        >>> RandomRestitutionModel(3, 1, BetaLaw(2, 3)).cost_hint()
        CostHint(path='beta', size=1)
        """
        return CostHint(getattr(self.law, "cost_path", "uniform"))


_Z_POWERS: list[tuple[int, ...]] = [(1,)]
"""Integer coefficients of ``(3 + 2r - r^2)^k`` (``4^k z^k``), ``k = 0, 1, ...``, as computed."""


def _z_power_coefficients(k: int) -> tuple[int, ...]:
    """The coefficients of ``(3 + 2 r - r^2)^k`` in ``r``, lowest first (``4 z = 3 + 2r - r^2``)."""
    while len(_Z_POWERS) <= k:
        last = _Z_POWERS[-1]
        new = [0] * (len(last) + 2)
        for i, x in enumerate(last):
            new[i] += 3 * x
            new[i + 1] += 2 * x
            new[i + 2] -= x
        _Z_POWERS.append(tuple(new))
    return _Z_POWERS[k]


def mean_z_power(law: object, k: int) -> Fraction:
    """``E[z^k]``, ``z = 1 - p^2 = (1 + r)(3 - r)/4``, exactly from the law's ``r_moment(j)``.

    The moments of Eq. (main)'s argument over a law of ``r``
    (:func:`~cascade_theory.collision.main_equation.hyp2f1_mean_minus_one_mp` sums ``E_r[2F1]``
    from them at huge d): ``z^k`` is a polynomial of degree ``2k`` in ``r``.

    Examples
    --------
    >>> mean_z_power(UniformLaw("0.5", "0.5"), 1)  # a point mass: z = 1 - (1/4)^2
    Fraction(15, 16)
    >>> mean_z_power(UniformLaw(0, 1), 1)  # E[(3 + 2r - r^2)/4] = (3 + 1 - 1/3)/4
    Fraction(11, 12)
    """
    if type(law).__hash__ is None:  # an unhashable law: not cached
        return _mean_z_power(law, k)
    return _mean_z_power_cached(law, k)


def _mean_z_power(law: object, k: int) -> Fraction:
    coefficients = _z_power_coefficients(k)
    total = sum(x * law.r_moment(j) for j, x in enumerate(coefficients) if x)
    return Fraction(total) / 4**k


_mean_z_power_cached = functools.lru_cache(maxsize=4096)(_mean_z_power)


def _hyp_integrand(s: flint.arb, b: flint.arb, c: flint.arb) -> Callable:
    """``r -> 2F1(-s/2, b; c; 1 - p^2)`` for ``acb.integral``: analytic off the cut ``z >= 1``."""

    def hyp(r, analytic):
        z = 1 - ((1 - r) / 2) ** 2
        if analytic and not z.real < 1:
            return _NAN
        return z.hypgeom_2f1(-s / 2, b, c)

    return hyp


def _connection(s: flint.arb, b: flint.arb, c: flint.arb) -> tuple:
    """``2F1(-s/2, b; c; 1 - x) = A f1(x) + B x^(g/2) f2(x)`` (DLMF 15.8.4), ``x = p^2``.

    Returns ``(A, B, g, (params of f1), (params of f2))``: ``f1 = 2F1(a, b; a + b - c + 1)``,
    ``f2 = 2F1(c - a, c - b; c - a - b + 1)``, ``a = -s/2``, ``g = 2(c - a - b) = d - 1 + s``.
    """
    a = -s / 2
    e = c - a - b  # (d - 1 + s)/2 > 0
    A = c.gamma() * e.gamma() * (c - a).rgamma() * (c - b).rgamma()
    B = c.gamma() * (-e).gamma() * a.rgamma() * b.rgamma()
    return A, B, 2 * e, (a, b, 1 - e), (c - a, c - b, 1 + e)


def _mean_hyp_to_one(s: flint.arb, b: flint.arb, c: flint.arb, P: flint.arb) -> flint.arb:
    """``(1/P) int_0^P 2F1(-s/2, b; c; 1 - p^2) dp`` in closed form (``P <= 1/2``).

    The connection formula integrated term by term: ``int_0^P p^(2n) dp`` and
    ``int_0^P p^(g + 2n) dp`` turn the two 2F1 series into 3F2 series in ``P^2 <= 1/4``,

        A 3F2(a, b, 1/2; a+b-c+1, 3/2; P^2)
        + B P^g/(g + 1) 3F2(c-a, c-b, (g+1)/2; c-a-b+1, (g+3)/2; P^2).

    Examples
    --------
    >>> import mpmath
    >>> s, b, c = flint.arb(1.5), flint.arb(1), flint.arb(2)  # d = 3, lam = 1
    >>> got = _mean_hyp_to_one(s, b, c, flint.arb(0.5))
    >>> ref = 2 * mpmath.quad(lambda p: mpmath.hyp2f1(-0.75, 1, 2, 1 - p * p), [0, 0.5])
    >>> bool(got.contains(flint.arb(str(ref))) or abs(float(got) - float(ref)) < 1e-14)
    True
    """
    A, B, g, (a1, b1, c1), (a2, b2, c2) = _connection(s, b, c)
    x, half = P * P, flint.arb(1) / 2
    f1 = x.hypgeom([a1, b1, half], [c1, 3 * half])
    f2 = x.hypgeom([a2, b2, (g + 1) / 2], [c2, (g + 3) / 2])
    return A * f1 + B * (P.log() * g).exp() / (g + 1) * f2


def _hyp_near_one(s: flint.arb, b: flint.arb, c: flint.arb, eps: flint.arb) -> flint.arb:
    """An enclosure of ``2F1(-s/2, b; c; 1 - p^2)`` for every ``p`` in ``[0, eps]``, ``eps < 1``.

    Arb's 2F1 is NaN on a ball touching ``z = 1``; the connection formula is
    not: ``f1`` and ``f2`` are analytic on ``[0, eps^2]`` and ``p^g``
    (``g > 0``, increasing) lies in ``[0, eps^g]``.
    """
    A, B, g, (a1, b1, c1), (a2, b2, c2) = _connection(s, b, c)
    x = flint.arb(0).union(eps * eps)
    power = flint.arb(0).union((eps.log() * g).exp())
    return A * x.hypgeom_2f1(a1, b1, c1) + B * power * x.hypgeom_2f1(a2, b2, c2)


def _hyp_of_p(s: flint.arb, b: flint.arb, c: flint.arb) -> Callable:
    """``p -> 2F1(-s/2, b; c; 1 - p^2)`` on acb balls, by the connection formula.

    Accurate for small ``p`` (``z = 1 - p^2`` would round to 1) and analytic in
    ``p`` for ``Re p > 0``, ``|p| < 1``: the ``acb.integral`` integrand near ``r = 1``.
    """
    A, B, g, (a1, b1, c1), (a2, b2, c2) = _connection(s, b, c)

    def hyp(p, analytic):
        if analytic and not (p.real > 0 and abs(p).upper() < 1):
            return _NAN
        x = p * p
        f1, f2 = x.hypgeom_2f1(a1, b1, c1), x.hypgeom_2f1(a2, b2, c2)
        return A * f1 + B * p.pow(g, analytic=analytic) * f2

    return hyp


def _beta_mean_hyp(s: flint.arb, b: flint.arb, c: flint.arb, law: BetaLaw) -> flint.arb:
    """``E[2F1(-s/2, b; c; 1 - p^2)]`` over ``r ~ Beta(a, b)``, proved.

    Split at ``r = 1/2``; the half at ``r = 1`` in ``u = 1 - r = 2p``, where the
    2F1 is the connection formula (:func:`_hyp_of_p`: ``z = 1 - p^2`` would
    round to 1).  The end pieces ``[0, e]`` (``e = e0`` at ``r = 0``, ``e1`` at
    ``u = 0``): the mean-value theorem for integrals (density power ``>= 0``,
    the rest continuous), ``int_0^e t^(k-1) h(t) dt = (e^k / k) h(xi)`` with
    ``h(xi)`` in ``h([0, e])``; ``e = 2^-(prec+10)/(k+1)`` makes that ball as
    narrow as the working precision.  ``[e, 1/2]``: ``flint.acb.integral``.
    """
    prec = flint.ctx.prec
    a_, b_ = to_arb(law.a), to_arb(law.b)
    half = flint.arb(1) / 2
    hyp_r, hyp_p = _hyp_integrand(s, b, c), _hyp_of_p(s, b, c)

    def piece(k: Fraction, k_a: flint.arb, other: flint.arb, h: Callable, h_end) -> flint.arb:
        """``int_0^(1/2) t^(k-1) (1-t)^(other-1) h(t) dt``; ``h_end``: ``h`` on ``[0, e]``."""
        e = flint.arb(2) ** -math.ceil((prec + 10) / (k + 1))

        def body(t, analytic):
            if analytic and not t.real > 0:
                return _NAN
            dens = t.pow(k_a - 1, analytic=analytic) * (1 - t).pow(other - 1, analytic=analytic)
            return dens * h(t, analytic)

        t_end = flint.arb(0).union(e)
        end = (e.log() * k_a).exp() / k_a * (1 - t_end) ** (other - 1) * h_end(t_end, e)
        return end + flint.acb.integral(body, e, half).real

    low = piece(law.a, a_, b_, hyp_r, lambda t, e: hyp_r(flint.acb(t), False).real)
    high = piece(
        law.b, b_, a_, lambda u, an: hyp_p(u / 2, an), lambda t, e: _hyp_near_one(s, b, c, e / 2)
    )
    log_beta = a_.lgamma() + b_.lgamma() - (a_ + b_).lgamma()
    return (low + high) * (-log_beta).exp()


def restitution_model(d: object, lam: object, law: object) -> CollisionModel:
    """The collision model of a restitution law: the paper's (or soft) for a point law.

    Examples
    --------
    >>> from cascade_theory.collision.restitution import BetaLaw, FiniteLaw, ViscoelasticLaw
    >>> restitution_model(3, 1, PointLaw("0.5"))
    PaperModel(d=3, lam=1, r=1/2)
    >>> restitution_model(3, 1, BetaLaw(2, 3)).name
    'random-restitution'
    >>> restitution_model(3, 1, ViscoelasticLaw("0.9", 0)).name
    'viscoelastic'
    >>> restitution_model(3, 1, FiniteLaw(["0.2", "0.8"], [1, 3])).weights
    (Fraction(1, 4), Fraction(3, 4))
    """
    if not callable(getattr(law, "model", None)):
        raise ParameterError("law", law, "a law of r (parse_restitution reads one)")
    return law.model(d, lam)


@dataclass(frozen=True)
class ViscoelasticLaw:
    """``r(g_n) = 1 - C1 g_n^(1/5) + C2 g_n^(2/5)`` (Brilliantov and Poeschel, two terms).

    Examples
    --------
    >>> law = ViscoelasticLaw("0.1", "0.005")
    >>> round(float(law.r_np(1.0)), 12)
    0.905
    """

    C1: Fraction
    C2: Fraction

    def __init__(self, C1: object, C2: object = 0) -> None:
        object.__setattr__(self, "C1", exact(C1, "C1"))
        object.__setattr__(self, "C2", exact(C2, "C2"))

    def r_mp(self, g):
        """``r(g_n)`` in mpmath."""
        x = g ** (mpmath.mpf(1) / 5)
        return 1 - to_mpf(self.C1) * x + to_mpf(self.C2) * x * x

    def r_np(self, g):
        """``r(g_n)`` in numpy."""
        x = np.asarray(g, dtype=float) ** 0.2
        return 1 - float(self.C1) * x + float(self.C2) * x * x

    def as_dict(self) -> dict:
        """``{"law": "viscoelastic", "C1": ..., "C2": ...}``."""
        return {"law": "viscoelastic", "C1": str(self.C1), "C2": str(self.C2)}

    def text(self) -> str:
        """``viscoelastic:C1:C2`` (exact)."""
        return f"viscoelastic:{self.C1}:{self.C2}"

    def model(self, d: object, lam: object) -> CollisionModel:
        """:class:`ViscoelasticModel` of the law (no exponent: the cascade measures slopes)."""
        return ViscoelasticModel(d, lam, self)


def _check_law_range(law: object, g_max: float, *, points: int = 201) -> None:
    """Refuse a law ``r(g_n)`` leaving ``[0, 1]`` for ``0 <= g_n <= g_max`` (checked on a grid).

    Raises
    ------
    ParameterError
        Naming ``r(g_n)``, the value and the speed where it leaves the range.

    """
    g = np.linspace(0.0, g_max, points)
    r = law.r_np(g)
    if not (np.all(r >= 0) and np.all(r <= 1)):
        bad = float(g[np.argmax((r < 0) | (r > 1))])
        raise ParameterError(
            "r(g_n)", f"{float(law.r_np(bad)):.6g} at g_n = {bad:.6g}", "0 <= r <= 1 on [0, v]"
        )


class AdiabaticModel(CollisionModel):
    """Velocity-dependent restitution frozen at one speed ``v``: the adiabatic guess.

    An energetic particle of speed ``v`` meeting one at rest has normal
    relative speed ``g_n = v mu^(1/2)``, so at fixed ``v`` the restitution
    coefficient ``r(v mu^(1/2))`` is a function of the impact; Eq. (root) with
    ``p(mu) = (1 - r(v mu^(1/2)))/2`` in Eq. (sp) gives a local exponent
    ``sigma(v)``: the adiabatic prediction of the local slope of the tail at
    ``v`` (no exact power law exists when ``r`` depends on ``g_n``).

    Parameters
    ----------
    d, lam : number
        Dimension and rate index (``-1 < lam <= 1``).
    law : object
        ``r_mp(g)`` and ``r_np(g)`` (e.g. :class:`ViscoelasticLaw`); ``r`` must
        stay in ``[0, 1]`` for ``0 <= g_n <= v``.
    v : number
        The speed.

    Examples
    --------
    >>> m = AdiabaticModel(3, 1, ViscoelasticLaw("0.1"), 1)
    >>> m.as_dict()["r"]
    {'law': 'viscoelastic', 'C1': '1/10', 'C2': '0'}
    """

    name = "adiabatic-velocity-dependent"
    title = "a velocity-dependent restitution frozen at one speed"

    def __init__(self, d: object, lam: object, law: object, v: object) -> None:
        self.d = check_dimension(d)
        self.lam = check_soft_lam(lam)
        self.v = exact(v, "v")
        if self.v <= 0:
            raise ParameterError("v", v, "v > 0")
        self.law = law
        _check_law_range(law, float(self.v))

    def __repr__(self) -> str:
        return f"AdiabaticModel(d={self.d}, lam={self.lam}, v={self.v}, law={self.law!r})"

    def _p(self, mu):
        return (1 - self.law.r_mp(to_mpf(self.v) * mpmath.sqrt(mu))) / 2

    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``<mu^(lam/2) fn(alpha, beta)>`` with ``p`` a function of ``mu`` (quadrature)."""

        def at(mu):
            p = self._p(mu)
            return fn(alpha(mu, p), beta(mu, p))

        return impact_average_mp(at, self.d, to_mpf(self.lam) / 2)

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events: ``mu ~ Beta((lam+1)/2, (d-1)/2)``, ``r = r(v mu^(1/2))``, Eq. (sp)."""
        d, lam = float(self.d), float(self.lam)
        mu = np.ones(n) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, n)
        p = (1 - self.law.r_np(float(self.v) * np.sqrt(mu))) / 2
        return alpha_np(mu, p), beta_np(mu, p)  # Eq. (sp)

    def mean_rate(self) -> float:
        """``<mu^(lam/2)>``: the rate does not depend on ``r``."""
        return mean_rate_weight(float(self.lam), float(self.d))

    def as_dict(self) -> dict:
        """Model name, ``d``, ``lam``, ``v`` and the law."""
        r = self.law.as_dict() if hasattr(self.law, "as_dict") else repr(self.law)
        return {
            "model": self.name,
            "d": str(self.d),
            "lam": str(self.lam),
            "v": str(self.v),
            "r": r,
        }


class ViscoelasticModel(CollisionModel):
    """Velocity-dependent restitution ``r(g_n)`` itself: the cascade engine's model.

    An energetic particle of speed ``v`` meets one at rest; the normal
    relative speed is ``g_n = v mu^(1/2)`` (``mu = cos^2 theta`` of Eq. (sp)),
    and the collision has ``p = (1 - r(g_n))/2`` in Eq. (sp).  The rate
    ``v^lam mu^(lam/2)`` does not depend on ``r``, so the impact ``mu`` is drawn
    exactly as in the paper's model (Beta((lam+1)/2, (d-1)/2)); a law that is
    constant samples the paper's cascade to the last bit.  There is no exact
    power law and hence no exponent: the root function refuses, and the local
    slope is what the cascade measures (the adiabatic guess is
    :meth:`local_model`).

    Parameters
    ----------
    d, lam : number
        Dimension and rate index (``-1 < lam <= 1``).
    law : object
        ``r_np(g)``, ``r_mp(g)`` and ``as_dict()`` (e.g. :class:`ViscoelasticLaw`).
    g_max : number, optional
        The largest normal speed the model will meet (the cascade's source
        speed); ``r`` must stay in ``[0, 1]`` on ``[0, g_max]``.

    Examples
    --------
    >>> m = ViscoelasticModel(3, 1, ViscoelasticLaw("0.9"))
    >>> a, b = m.sample_stretches_at(np.random.default_rng(1), np.array([1.0, 1e-6]))
    >>> bool(np.all(a**2 + b**2 <= 1))
    True
    >>> import mpmath
    >>> from cascade_theory import sigma
    >>> print(mpmath.nstr(sigma(m.local_model("0.01"), digits=8), 6))  # the guess at v = 0.01
    5.55508
    """

    name = "viscoelastic"
    title = "viscoelastic (velocity-dependent) restitution"
    has_exponent = False

    def __init__(self, d: object, lam: object, law: object, g_max: object = 1) -> None:
        self.d = check_dimension(d)
        self.lam = check_soft_lam(lam)
        self.g_max = exact(g_max, "g_max")
        if self.g_max <= 0:
            raise ParameterError("g_max", g_max, "g_max > 0")
        for attr in ("r_np", "r_mp"):
            if not callable(getattr(law, attr, None)):
                raise ParameterError("law", law, "an object with r_np(g) and r_mp(g)")
        _check_law_range(law, float(self.g_max))
        self.law = law

    def __repr__(self) -> str:
        return f"ViscoelasticModel(d={self.d}, lam={self.lam}, law={self.law!r})"

    def _refuse(self) -> ParameterError:
        law = self.law
        text = f"viscoelastic:{law.C1}:{law.C2}" if isinstance(law, ViscoelasticLaw) else repr(law)
        return ParameterError(
            "r",
            text,
            "a number, uniform:LO:HI, beta:A:B or values:R1,R2,...:weights:W1,W2,...",
            "a velocity-dependent r(g_n) has no exponent; the cascade measures its local slope",
        )

    def local_model(self, v: object) -> AdiabaticModel:
        """The law frozen at speed ``v``: its ``sigma`` is the adiabatic guess of the slope."""
        return AdiabaticModel(self.d, self.lam, self.law, v)

    def root_function_mp(self, s, dps: int = 30) -> mpmath.mpf:
        """Refused: no exact power law (see :meth:`local_model`)."""
        raise self._refuse()

    def root_function_quad(self, s, dps: int = 30) -> mpmath.mpf:
        """Refused: no exact power law (see :meth:`local_model`)."""
        raise self._refuse()

    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """Refused: the event law depends on the speed (see :meth:`local_model`)."""
        raise self._refuse()

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Refused: the events depend on the speed; use :meth:`sample_stretches_at`."""
        raise TypeError("ViscoelasticModel needs the projectile speeds: sample_stretches_at")

    def sample_stretches_at(
        self, rng: np.random.Generator, speeds: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Events at ``speeds``: ``mu`` as in the paper's model, ``r = r(v mu^(1/2))``, Eq. (sp).

        Raises
        ------
        ParameterError
            A speed above ``g_max`` gave ``r`` outside ``[0, 1]``.
        """
        speeds = np.asarray(speeds, dtype=float)
        d, lam = float(self.d), float(self.lam)
        mu = np.ones(speeds.size) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, speeds.size)
        r = self.law.r_np(speeds * np.sqrt(mu))  # g_n = v mu^(1/2), the target at rest
        bad = (r < 0) | (r > 1)
        if bad.any():
            k = int(np.argmax(bad))
            g = float(speeds[k] * np.sqrt(mu[k]))
            raise ParameterError("r(g_n)", f"{float(r[k]):.6g} at g_n = {g:.6g}", "0 <= r <= 1")
        p = (1 - r) / 2
        return alpha_np(mu, p), beta_np(mu, p)  # Eq. (sp), per event

    def mean_rate(self) -> float:
        """``<mu^(lam/2)>``: the rate does not depend on ``r``."""
        return mean_rate_weight(float(self.lam), float(self.d))

    def options(self) -> dict[str, str]:
        """``d``, ``lam`` and ``r=viscoelastic:C1:C2`` (``g_max = 1`` only: it is not a word)."""
        text = getattr(self.law, "text", None)
        if text is None or self.g_max != 1:
            raise NotImplementedError("this velocity-dependent law has no text form")
        return {"d": str(self.d), "lam": str(self.lam), "r": text()}

    def as_dict(self) -> dict:
        """Model name, ``d``, ``lam`` and the law."""
        r = self.law.as_dict() if hasattr(self.law, "as_dict") else repr(self.law)
        return {"model": self.name, "d": str(self.d), "lam": str(self.lam), "r": r}

    def cost_hint(self) -> CostHint:
        """No work: the exponent is refused before any evaluation (:meth:`local_model`).

        Examples
        --------
        >>> ViscoelasticModel(3, 1, ViscoelasticLaw("0.9")).cost_hint()
        CostHint(path='none', size=1)
        """
        return CostHint("none")
