"""cascade_theory: power-law velocity distributions in granular gases.

Exact, verified and certified numbers for the theory of Ben-Naim, Machta
and Machta, *Power-law velocity distributions in granular gases*.

Examples
--------
>>> import mpmath, cascade_theory as ct
>>> print(mpmath.nstr(ct.sigma(2, 1, 0, digits=12), 12))  # 2D hard spheres: 4.15 in Sec. VI
4.14921916662
>>> mix = ct.SpeciesMixture(2, 1, 0, masses=[1, 1], fractions=["0.5", "0.5"])
>>> print(mpmath.nstr(ct.sigma(mix, digits=12), 12))  # equal masses: Eq. (main) again
4.14921916662
"""

__version__ = "0.1.0"  # first: the tables (imported below) print it

from .collision import (
    AngleModel,
    BetaLaw,
    CollisionModel,
    PaperModel,
    PowerAngleLaw,
    RandomRestitutionModel,
    RestitutionMixture,
    SoftPotentialModel,
    UniformLaw,
    parse_model,
    parse_restitution,
    register_law,
    restitution_model,
)
from .collision.species import SpeciesMixture
from .cutoff import a_n, dphi, g, h, one_minus_phi, phi
from .exponent import (
    Enclosure,
    quasi_elastic_kappa,
    root_function,
    sigma,
    sigma_bounds,
    sigma_certified_digits,
    sigma_enclosure,
    sigma_quasi_elastic,
    sigma_species_certified,
)
from .params import InexactInputWarning, ParameterError, Params
from .precision import VerificationError
from .tables import model_table, sigma_table

__all__ = [
    "AngleModel",
    "BetaLaw",
    "CollisionModel",
    "Enclosure",
    "InexactInputWarning",
    "PaperModel",
    "ParameterError",
    "Params",
    "PowerAngleLaw",
    "RandomRestitutionModel",
    "RestitutionMixture",
    "SoftPotentialModel",
    "SpeciesMixture",
    "UniformLaw",
    "VerificationError",
    "a_n",
    "dphi",
    "g",
    "h",
    "model_table",
    "one_minus_phi",
    "parse_model",
    "parse_restitution",
    "phi",
    "quasi_elastic_kappa",
    "register_law",
    "restitution_model",
    "root_function",
    "sigma",
    "sigma_bounds",
    "sigma_certified_digits",
    "sigma_enclosure",
    "sigma_quasi_elastic",
    "sigma_species_certified",
    "sigma_table",
]
