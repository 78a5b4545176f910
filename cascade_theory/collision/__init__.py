"""The collision rule and the collision models: the one home of Eq. (rule), (sp) and (g).

* :mod:`.rule`: ``alpha``, ``beta`` derived with sympy from Eq. (rule) and their
  mpmath and numpy forms, ``M_s``, the rate weight and the angular measure of Eq. (g);
* :mod:`.averages`: closed-form averages over Eq. (g) (``<mu^a>``, the mean rate weight);
* :mod:`.model`: the :class:`CollisionModel` interface (event average, sampling, rate);
* :mod:`.paper`: the paper's model, :class:`PaperModel`;
* :mod:`.mixture`: a finite law of restitution coefficients, :class:`RestitutionMixture`;
* :mod:`.restitution`: ``r`` uniform or Beta distributed (:class:`RandomRestitutionModel`);
* :mod:`.angles`: impact-angle laws ``w(mu)`` (:class:`AngleModel`);
* :mod:`.soft`: soft potentials ``-1 < lam < 0`` (:class:`SoftPotentialModel`);
* :mod:`.impact`: quadrature over Eq. (g) for any integrand in ``mu``.

A new collision model is a new module here with a subclass of
:class:`CollisionModel`.
"""

from .angles import AngleModel, FunctionAngleLaw, PowerAngleLaw
from .averages import mean_mu_power, mean_mu_power_mp, mean_rate_weight
from .impact import impact_average_mp
from .mixture import RestitutionMixture
from .model import CollisionModel, CostHint
from .paper import PaperModel
from .restitution import (
    BetaLaw,
    PointLaw,
    RandomRestitutionModel,
    UniformLaw,
    parse_restitution,
    restitution_model,
)
from .rule import (
    alpha,
    alpha_np,
    angular_weight,
    beta,
    beta_np,
    collision_symbols,
    m_s,
    m_s_arb,
    post_collision,
    rate_weight,
    stretching_expressions,
)
from .soft import SoftPotentialModel, main_root_arb, main_root_mp

__all__ = [
    "AngleModel",
    "BetaLaw",
    "CollisionModel",
    "CostHint",
    "FunctionAngleLaw",
    "PaperModel",
    "PointLaw",
    "PowerAngleLaw",
    "RandomRestitutionModel",
    "RestitutionMixture",
    "SoftPotentialModel",
    "UniformLaw",
    "alpha",
    "alpha_np",
    "angular_weight",
    "beta",
    "beta_np",
    "collision_symbols",
    "impact_average_mp",
    "m_s",
    "m_s_arb",
    "main_root_arb",
    "main_root_mp",
    "mean_mu_power",
    "mean_mu_power_mp",
    "mean_rate_weight",
    "parse_restitution",
    "post_collision",
    "rate_weight",
    "restitution_model",
    "stretching_expressions",
]
