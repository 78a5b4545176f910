"""What the gas kernel needs of a collision model: :class:`GasCollision` and its reader.

The model gives its view (:meth:`~cascade_theory.collision.CollisionModel.kernel`)
and refuses if the gas cannot run it; the bins, the cooling state and the crossover
run the paper's model only (:func:`paper_model`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...collision import CollisionModel, PaperModel
from ...core.params import ParameterError
from .kernels import (
    LAW_BETA,
    LAW_FINITE,
    LAW_POINT,
    LAW_UNIFORM,
)

__all__ = [
    "GasCollision",
    "gas_collision",
    "paper_model",
]


def paper_model(model: CollisionModel) -> PaperModel:
    """``model`` if it is the paper's model; other collision models are refused.

    The bins, the cooling state and the crossover implement Eq. (rule) with one
    restitution coefficient and a uniform impact direction, nothing else (the
    gas takes more: :func:`gas_collision`).  The model says whether it is the
    paper's (:meth:`~cascade_theory.collision.CollisionModel.paper_reduction`).
    """
    if model.paper_reduction() is not model:
        raise ParameterError(
            "collision model",
            repr(model),
            "PaperModel (the bins, the cooling state and the crossover run the paper's rule only)",
        )
    return model


@dataclass(frozen=True)
class GasCollision:
    """What the gas kernel needs of a collision model (double precision).

    ``law_kind``/``law_par``: the law of ``r`` (``LAW_*``; a point law uses ``p``);
    ``masses``, ``fractions``: per species (one species of mass 1 unless the model
    is a :class:`~cascade_theory.collision.species.SpeciesMixture`); ``rate_f``:
    the pair-rate factor ``((R_a + R_b)/2)^(d-1)`` over its largest value.
    """

    d: int
    lam: float
    p: float
    c_lam: float
    law_kind: int = LAW_POINT
    law_par: np.ndarray = field(default_factory=lambda: np.zeros(1))
    masses: np.ndarray = field(default_factory=lambda: np.ones(1))
    fractions: tuple = (1.0,)
    rate_f: np.ndarray = field(default_factory=lambda: np.ones((1, 1)))

    @property
    def species(self) -> int:
        """Number of species."""
        return len(self.fractions)


_LAW_KINDS = {"point": LAW_POINT, "uniform": LAW_UNIFORM, "beta": LAW_BETA, "finite": LAW_FINITE}


def gas_collision(model: CollisionModel) -> GasCollision:
    """The gas kernel's view of a collision model; models it cannot run are refused.

    The model gives its view (:meth:`~cascade_theory.collision.CollisionModel.kernel`
    with ``"gas"``) and refuses if the gas cannot run it.

    Examples
    --------
    >>> from cascade_theory.collision import PaperModel
    >>> from cascade_theory.collision.species import SpeciesMixture
    >>> gas_collision(PaperModel(2, 1, "0.5")).p
    0.25
    >>> m = SpeciesMixture(2, 0, 0, masses=[1, 4], fractions=["0.5", "0.5"], radii=[1, 3])
    >>> gas_collision(m).rate_f.tolist()  # ((R_a + R_b)/2)^(d-1) / 3
    [[0.3333333333333333, 0.6666666666666666], [0.6666666666666666, 1.0]]
    """
    from ...collision import mean_rate_weight

    view = model.kernel("gas")
    d = int(model.d)
    lam = float(model.lam)
    c_lam = mean_rate_weight(lam, d)  # <|n_1|^lam> = <mu^(lam/2)>, Eq. (g)
    radii = np.array(view["radii"], dtype=float)
    factor = ((radii[:, None] + radii[None, :]) / 2) ** (d - 1)
    par = np.array(view["law_par"], dtype=float) if view["law_par"] else np.zeros(1)
    return GasCollision(
        d,
        lam,
        float(view["p"]),
        c_lam,
        law_kind=_LAW_KINDS[view["law"]],
        law_par=par,
        masses=np.array(view["masses"], dtype=float),
        fractions=tuple(float(x) for x in view["fractions"]),
        rate_f=factor / factor.max(),
    )
