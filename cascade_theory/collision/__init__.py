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
* :mod:`.impact`: quadrature over Eq. (g) for any integrand in ``mu``;
* :mod:`.species`: species mixtures (:class:`SpeciesMixture`);
* :mod:`.registry`: the one reader of model text (:func:`parse_model`,
  :func:`model_from_options`, a scene's table) and the law registry
  (:func:`register_law`).

Consumers ask a model what it can do (``engines``, ``kernel(engine)``,
``certifiable``, ``paper_reduction()``, ``text()``); none checks its class.

A new collision model is a new module here with a subclass of
:class:`CollisionModel`; a new law of ``r`` is one :func:`register_law` call.
"""

from .angles import AngleModel, FunctionAngleLaw, PowerAngleLaw
from .averages import mean_mu_power, mean_mu_power_mp, mean_rate_weight
from .impact import impact_average_mp
from .mixture import RestitutionMixture
from .model import CollisionModel, CostHint, is_model
from .paper import PaperModel
from .registry import (
    is_law_text,
    law_names,
    model_from_options,
    model_from_table,
    parse_angle,
    parse_law,
    parse_model,
    parse_restitution,
    register_law,
    unregister_law,
)
from .restitution import (
    BetaLaw,
    PointLaw,
    RandomRestitutionModel,
    UniformLaw,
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
from .species import SpeciesMixture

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
    "SpeciesMixture",
    "UniformLaw",
    "alpha",
    "alpha_np",
    "angular_weight",
    "beta",
    "beta_np",
    "collision_symbols",
    "impact_average_mp",
    "is_law_text",
    "is_model",
    "law_names",
    "m_s",
    "m_s_arb",
    "main_root_arb",
    "main_root_mp",
    "mean_mu_power",
    "mean_mu_power_mp",
    "mean_rate_weight",
    "model_from_options",
    "model_from_table",
    "parse_angle",
    "parse_law",
    "parse_model",
    "parse_restitution",
    "post_collision",
    "rate_weight",
    "register_law",
    "restitution_model",
    "stretching_expressions",
    "unregister_law",
]
