"""The collision-model interface that the solver, the symbolic layer and the engines take.

A collision model says, for an energetic particle of speed ``v`` meeting a
slow one (the limit behind Eq. (be-a)), at which rate cascade events happen
and which two speeds ``alpha v`` and ``beta v`` come out (Eq. (cp)).  An
event is a random draw ``e`` (the impact ``mu`` and whatever else the model
randomises) with a weight ``w(e)`` proportional to its rate at unit speed;
the tail equation (Eq. (lbe)) then has the power-law solution
``f ~ v^-(d + lam + s)`` when ``s`` is a root of the event average
(Eq. (root))

    G(s) = E_w[alpha^s + beta^s - 1] / E_w[1] = 0.

Every model gets that root function by quadrature
(:meth:`CollisionModel.root_function_quad`); a model with a closed form
(the paper's, through Eq. (main)) may give a faster path to the solver.  The
cascade engine samples events (:meth:`CollisionModel.sample_stretches_at`,
given the projectile speeds; for a model whose events do not depend on the
speed it is :meth:`CollisionModel.sample_stretches`) and uses the total rate
(:meth:`CollisionModel.mean_rate`).
"""

from __future__ import annotations

import abc
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

import mpmath
import numpy as np

from ..core.params import Params

if TYPE_CHECKING:
    from .main_equation import MainParams

__all__ = ["CollisionModel", "CostHint", "ParamsModel", "gas_runs", "gas_view", "is_model"]


@dataclass(frozen=True)
class CostHint:
    """What the cost model needs to predict a model's sigma (and enclosure) time.

    The cost model (:func:`cascade_theory.cost.prediction.predict_seconds`) asks a model
    for its hint and never checks the model's class: ``path`` names the law
    calibrated for that way of computing the exponent (``data/cost_models.json``,
    docs/cost.md), ``size`` the units of work it repeats (the components of a
    finite law of ``r``, the ``K^2`` entries of a species mixture's matrix).

    Attributes
    ----------
    path : str
        ``"paper"`` (Eq. (main) on the paper's solver), ``"soft"`` (Eq. (main)
        through the general solver), ``"angle-power"`` (Eq. (main) at the
        effective index), ``"mixture"`` (the components' quadratures; in Arb a
        finite sum of closed forms), ``"uniform"`` and ``"beta"`` (a quadrature
        over ``r`` of a 2F1), ``"species"`` (the Perron root of a ``K x K``
        matrix), ``"quadrature"`` (the general quadrature of Eq. (root)) or
        ``"none"`` (the model refuses before any evaluation).
    size : int
        Units of work of the path (1 unless the path repeats a unit).

    Examples
    --------
    >>> CostHint("mixture", 3)
    CostHint(path='mixture', size=3)
    """

    path: str
    size: int = 1


class CollisionModel(abc.ABC):
    """One collision model: its event law, its stretch factors and its rate weights.

    Subclasses implement :meth:`event_average_mp`, :meth:`sample_stretches`,
    :meth:`mean_rate` and :meth:`as_dict`; the root function by quadrature and
    the bounds on ``s`` follow from these.

    Attributes
    ----------
    d : Fraction
        Spatial dimension.
    lam : Fraction
        Homogeneity index of the rate ``v^lam``.
    name : str
        Short name of the model family (``"paper"``, ...).
    title : str
        The family in words, for captions and headings.
    """

    d: Fraction
    lam: Fraction
    name: str = "abstract"
    title: str = "a collision model"
    """The model in words, for captions (``"a random restitution coefficient"``)."""

    @abc.abstractmethod
    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``E[w(e) fn(alpha(e), beta(e))]`` at the current mpmath precision (unnormalised)."""

    @abc.abstractmethod
    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events drawn in proportion to their rate: arrays ``(alpha, beta)``."""

    def sample_stretches_at(
        self, rng: np.random.Generator, speeds: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """One event per projectile speed in ``speeds`` (the target at rest).

        The default ignores the speeds and calls :meth:`sample_stretches` with
        ``len(speeds)``, drawing the same random numbers, so a model whose
        events do not depend on the speed samples exactly as before; a
        velocity-dependent restitution law overrides it (``r`` depends on the
        normal relative speed ``g_n = v mu^(1/2)``).

        Examples
        --------
        >>> from cascade_theory.collision import PaperModel
        >>> m = PaperModel(3, 1, 0)
        >>> a1, _ = m.sample_stretches_at(np.random.default_rng(5), np.array([1.0, 0.1]))
        >>> a2, _ = m.sample_stretches(np.random.default_rng(5), 2)
        >>> bool(np.array_equal(a1, a2))
        True
        """
        return self.sample_stretches(rng, int(np.size(speeds)))

    @abc.abstractmethod
    def mean_rate(self) -> float:
        """``E[w]``: the total event rate of a particle of unit speed (double precision)."""

    @abc.abstractmethod
    def as_dict(self) -> dict:
        """The model's parameters as JSON-ready values (exact numbers as strings)."""

    #: The engines of :data:`cascade_theory.sim.run.ENGINES` that can run this model
    #: (``"cascade"``, ``"gas"``, ``"bins"``); an engine asks, it never checks the class.
    engines: frozenset[str] = frozenset({"cascade"})

    #: Whether the tail is a power law with one exponent (a velocity-dependent ``r`` has none:
    #: its cascade measures local slopes).
    has_exponent: bool = True

    @property
    def certifiable(self) -> bool:
        """Whether the model has an Arb root function, so that its exponent can be certified.

        Decided without evaluating anything: a model certifies when it overrides
        :meth:`root_function_arb` or its root function is Eq. (main)
        (:meth:`closed_form`), or says otherwise by overriding this property.

        Examples
        --------
        >>> from cascade_theory.collision import PaperModel
        >>> PaperModel(3, 1, 0).certifiable
        True
        """
        overrides = type(self).root_function_arb is not CollisionModel.root_function_arb
        return overrides or self.closed_form() is not None  # Eq. (main): the paper's proof

    def paper_reduction(self) -> CollisionModel | None:
        """The paper's model this one equals exactly (degenerate parameters), or None.

        A restitution law concentrated at one ``r``, an angle law ``w = 1``, one
        species: each is the paper's model and must give its exponent to every
        digit (the conformance battery checks it).
        """
        return None

    def closed_form(self) -> Params | MainParams | None:
        """The point ``(d, lam', r)`` whose Eq. (main) is this model's root function, or None.

        A model whose ``G(s)`` is Eq. (main) at some index ``lam' > -1`` (the
        paper's, a soft potential, a power angle law at ``lam + 2k``) returns it:
        the solver and the enclosure then take the paper's path
        (:class:`~cascade_theory.collision.main_equation.MainEquation`, huge ``d`` included),
        with ``sigma = d + lam + s`` at the model's own ``lam``.

        Examples
        --------
        >>> from cascade_theory.collision import PaperModel, SoftPotentialModel
        >>> PaperModel(3, 1, 0).closed_form()
        Params(d=Fraction(3, 1), lam=Fraction(1, 1), r=Fraction(0, 1))
        >>> SoftPotentialModel(3, "-0.5", 0).closed_form().lam
        Fraction(-1, 2)
        """
        return None

    def cost_hint(self) -> CostHint:
        """What the cost model needs to predict this model's sigma time (:class:`CostHint`).

        The general path: the solver on the quadrature of Eq. (root).  A model
        with a faster path (a closed form, a reduced integral) says which.

        Examples
        --------
        >>> from cascade_theory.collision import FunctionAngleLaw, AngleModel
        >>> law = FunctionAngleLaw(lambda mu: 1 + mu, lambda mu: 1 + mu, 2, "1 + mu")
        >>> AngleModel(3, 1, 0, law).cost_hint()
        CostHint(path='quadrature', size=1)
        """
        return CostHint("quadrature")

    def options(self) -> dict[str, str]:
        """The model's text-form words (``d``, ``lam``, ``r``, ...) as exact strings.

        Raises
        ------
        NotImplementedError
            The model has no text form (a user-defined function, say).
        """
        raise NotImplementedError(f"{type(self).__name__} has no text form")

    def text(self) -> str:
        """The model in its text form, read back by :func:`cascade_theory.collision.parse_model`.

        Examples
        --------
        >>> from cascade_theory.collision import PaperModel
        >>> PaperModel(3, 1, "0.5").text()
        'd=3 lam=1 r=1/2'
        """
        return " ".join(f"{k}={v}" for k, v in self.options().items())

    #: Number of particle species the model's tail carries (a species mixture: K).
    species_count: int = 1

    def kernel(self, engine: str) -> object:
        """The view of the model an engine runs (refused unless ``engine in self.engines``).

        ``"cascade"``: the model itself (events by :meth:`sample_stretches_at`,
        the rate :meth:`mean_rate`; a model with ``species_count > 1`` also gives
        ``cascade_tables``).  ``"gas"``: :meth:`gas_view`.  ``"bins"``: the model.

        Raises
        ------
        ParameterError
            The engine cannot run this model; the message names the engines that can.
        """
        if engine not in self.engines:
            from ..core.params import ParameterError

            runs = ", ".join(sorted(self.engines)) or "none"
            raise ParameterError(
                "collision model",
                self.name,
                f"an engine that runs it: {runs}",
                f"the {engine} engine cannot run the {self.name} model",
            )
        return self.gas_view() if engine == "gas" else self

    def gas_view(self) -> dict:
        """What the gas DSMC needs, in double precision (models with ``"gas"`` in engines).

        Keys: ``p`` (of a fixed ``r``), ``law`` (``"point"``, ``"uniform"``,
        ``"beta"``, ``"finite"``) and ``law_par`` (its parameters), ``masses``,
        ``fractions`` and ``radii`` (one species of mass 1 unless a mixture).
        """
        raise NotImplementedError(f"{type(self).__name__} has no gas view")

    @property
    def extra_digits(self) -> int:
        """Digits the model's root function loses to cancellation (added by the solver)."""
        return 0

    def root_function_mp(self, s, dps: int = 30) -> mpmath.mpf:
        """``G(s)`` of Eq. (root) at ``dps`` digits: the fastest path the model has.

        The quadrature (:meth:`root_function_quad`) unless the model has a
        closed form or a reduced integral, which it then tests against the
        quadrature.
        """
        return self.root_function_quad(s, dps)

    def root_function_arb(self, s):
        """``G(s)`` as a python-flint Arb ball at the current flint precision.

        Models whose root function is a closed form (or an integral that
        ``flint.acb.integral`` proves) implement it; the certified enclosure
        (:func:`cascade_theory.driven.exponent.sigma_enclosure`) needs it.

        Raises
        ------
        NotImplementedError
            The model has no Arb root function.
        """
        raise NotImplementedError(f"{type(self).__name__} has no Arb root function")

    def root_function_quad(self, s, dps: int = 30) -> mpmath.mpf:
        """``G(s)`` of Eq. (root) by quadrature over the events, at ``dps`` digits.

        The general path every model has; the paper's model also has the
        closed form of Eq. (main), which is tested against this one.
        """
        with mpmath.workdps(dps + 10):
            s = mpmath.mpf(s)
            num = self.event_average_mp(lambda a, b: a**s + b**s - 1)  # Eq. (root)
            den = self.event_average_mp(lambda a, b: mpmath.mpf(1))
            result = num / den
        return +result


class ParamsModel(CollisionModel):
    """A collision model built on one exact :class:`~cascade_theory.core.params.Params`, ``params``.

    Supplies ``d``, ``lam`` and ``r`` from it, so that each model does not repeat them.

    Examples
    --------
    >>> from cascade_theory.collision import PaperModel
    >>> m = PaperModel(3, 1, "1/2")
    >>> m.d, m.lam, m.r
    (Fraction(3, 1), Fraction(1, 1), Fraction(1, 2))
    """

    params: Params

    @property
    def d(self) -> Fraction:  # type: ignore[override]
        """Spatial dimension (exact)."""
        return self.params.d

    @property
    def lam(self) -> Fraction:  # type: ignore[override]
        """Homogeneity index (exact)."""
        return self.params.lam

    @property
    def r(self) -> Fraction:
        """Restitution coefficient (exact)."""
        return self.params.r

    def cost_hint(self) -> CostHint:
        """Eq. (main) on the paper's solver: the ``sigma`` and ``enclosure`` laws of the cost model.

        Examples
        --------
        >>> from cascade_theory.collision import PaperModel
        >>> PaperModel(3, 1, 0).cost_hint()
        CostHint(path='paper', size=1)
        """
        return CostHint("paper")

    def closed_form(self) -> Params | None:
        """``params``: a model on one point of the paper is the paper's (Eq. (main)).

        A subclass whose root function is something else (a species mixture's
        Perron root) returns None.
        """
        return self.params


def gas_runs(d: Fraction, lam: Fraction) -> bool:
    """Whether the gas DSMC can run ``(d, lam)``: integer ``d``, ``0 <= lam <= 1``.

    Examples
    --------
    >>> gas_runs(Fraction(2), Fraction(1)), gas_runs(Fraction(5, 2), Fraction(1))
    (True, False)
    """
    return d == int(d) and 0 <= lam <= 1


def gas_view(
    *,
    p: float = 0.0,
    law: str = "point",
    law_par: tuple = (),
    masses: tuple = (1.0,),
    fractions: tuple = (1.0,),
    radii: tuple = (1.0,),
) -> dict:
    """The gas DSMC's view of a model (:meth:`CollisionModel.gas_view`), with its defaults.

    Examples
    --------
    >>> gas_view(p=0.25)["law"], gas_view(p=0.25)["masses"]
    ('point', (1.0,))
    """
    return {
        "p": p,
        "law": law,
        "law_par": tuple(law_par),
        "masses": tuple(masses),
        "fractions": tuple(fractions),
        "radii": tuple(radii),
    }


def is_model(value: object) -> bool:
    """Whether ``value`` is a collision model (the consumers' one question about a type).

    Examples
    --------
    >>> from cascade_theory.collision import PaperModel
    >>> is_model(PaperModel(2, 0, 0)), is_model(2)
    (True, False)
    """
    return isinstance(value, CollisionModel)
