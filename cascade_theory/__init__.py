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
from .cooling.cutoff import a_n, dphi, g, h, one_minus_phi, phi
from .cooling.result import PhiResult, phi_result
from .core.params import InexactInputWarning, ParameterError, Params
from .core.precision import VerificationError
from .driven.exponent import (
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
from .driven.result import SigmaResult, sigma_result
from .outputs.explore_html import explore_html
from .outputs.table_result import TableResult, table_result
from .outputs.tables import model_table, sigma_table

__all__ = [
    "AngleModel",
    "BetaLaw",
    "CollisionModel",
    "Enclosure",
    "InexactInputWarning",
    "PaperModel",
    "ParameterError",
    "Params",
    "PhiResult",
    "PowerAngleLaw",
    "RandomRestitutionModel",
    "RestitutionMixture",
    "SigmaResult",
    "SoftPotentialModel",
    "SpeciesMixture",
    "TableResult",
    "UniformLaw",
    "VerificationError",
    "a_n",
    "dphi",
    "explore_html",
    "g",
    "h",
    "model_table",
    "one_minus_phi",
    "parse_model",
    "parse_restitution",
    "phi",
    "phi_result",
    "quasi_elastic_kappa",
    "register_law",
    "restitution_model",
    "root_function",
    "sigma",
    "sigma_bounds",
    "sigma_certified_digits",
    "sigma_enclosure",
    "sigma_quasi_elastic",
    "sigma_result",
    "sigma_species_certified",
    "sigma_table",
    "table_result",
]

# The modules that ``import cascade_theory`` used to load at the top level, now in folders
# by physics (core, collision, driven, cooling, outputs, cost, cli).  ``ct.exponent`` and
# ``from cascade_theory import exponent`` still work, with a DeprecationWarning.
_MOVED = {
    "atomic": "core.atomic",
    "float_start": "core.float_start",
    "params": "core.params",
    "precision": "core.precision",
    "main_equation": "collision.main_equation",
    "exponent": "driven.exponent",
    "sweep": "driven.sweep",
    "cutoff": "cooling.cutoff",
    "tables": "outputs.tables",
}


def __getattr__(name: str):
    """The old top-level module names, with a DeprecationWarning naming the new home."""
    if name in _MOVED:
        import importlib
        import warnings

        new = f"{__name__}.{_MOVED[name]}"
        warnings.warn(
            f"{__name__}.{name} moved to {new}; import it from there",
            DeprecationWarning,
            stacklevel=2,
        )
        return importlib.import_module(new)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
