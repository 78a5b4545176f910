"""The public API keeps its names across the move into folders (issue 26, item 7).

Reference: the names are those of ``cascade_theory.__all__`` and the modules that
``import cascade_theory`` loaded at the top level before the move (commit 1239a54's
``cascade_theory/__init__.py``), typed here by hand, not read from the code under test.
"""

import importlib
import warnings

import pytest

import cascade_theory as ct

BEFORE = [
    "AngleModel", "BetaLaw", "CollisionModel", "Enclosure", "InexactInputWarning", "PaperModel",
    "ParameterError", "Params", "PowerAngleLaw", "RandomRestitutionModel", "RestitutionMixture",
    "SoftPotentialModel", "SpeciesMixture", "UniformLaw", "VerificationError", "a_n", "dphi", "g",
    "h", "model_table", "one_minus_phi", "parse_model", "parse_restitution", "phi",
    "quasi_elastic_kappa", "register_law", "restitution_model", "root_function", "sigma",
    "sigma_bounds", "sigma_certified_digits", "sigma_enclosure", "sigma_quasi_elastic",
    "sigma_species_certified", "sigma_table",
]  # fmt: skip
MOVED = {  # the top-level modules ct offered before, and their homes now
    "atomic": "cascade_theory.core.atomic",
    "float_start": "cascade_theory.core.float_start",
    "params": "cascade_theory.core.params",
    "precision": "cascade_theory.core.precision",
    "main_equation": "cascade_theory.collision.main_equation",
    "exponent": "cascade_theory.driven.exponent",
    "sweep": "cascade_theory.driven.sweep",
    "cutoff": "cascade_theory.cooling.cutoff",
    "tables": "cascade_theory.outputs.tables",
}


def test_every_public_name_is_still_there():
    assert set(BEFORE) <= set(ct.__all__)
    assert all(hasattr(ct, name) for name in ct.__all__)


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_module_name_warns_and_gives_the_new_module(old):
    with pytest.warns(DeprecationWarning, match=MOVED[old]):
        module = getattr(ct, old)
    assert module is importlib.import_module(MOVED[old])


def test_from_import_of_an_old_module_name_still_works():
    with pytest.warns(DeprecationWarning):
        from cascade_theory import exponent
    assert exponent.sigma is ct.sigma


def test_an_unknown_name_is_an_attribute_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(AttributeError, match="no_such_name"):
            ct.no_such_name  # noqa: B018


@pytest.mark.parametrize(("old", "new"), [("CostModel", "CostLaws"), ("load_model", "load_laws")])
def test_the_cost_laws_old_names_warn(old, new):
    from cascade_theory.cost import prediction

    with pytest.warns(DeprecationWarning, match=new):
        assert getattr(prediction, old) is getattr(prediction, new)


def test_a_scene_names_its_engine_and_the_old_key_still_reads():
    from cascade_theory.core.params import ParameterError
    from cascade_theory.sim.scene import load_scene, scene_from_dict

    new = scene_from_dict({"scene": {"engine": "cascade", "d": 3, "lam": 1}})
    with pytest.warns(DeprecationWarning, match=r"scene\.engine"):
        old = scene_from_dict({"scene": {"model": "cascade", "d": 3, "lam": 1}})
    assert old == new and new.engine == "cascade"
    with pytest.warns(DeprecationWarning, match=r"Scene\.engine"):
        assert new.model == "cascade"
    with pytest.raises(ParameterError, match=r"^scene\.model = "):
        scene_from_dict({"scene": {"engine": "gas", "model": "gas"}})
    # the built-in scenes use the new key: none of them warns
    from cascade_theory.sim.scene import builtin_scenes

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert {load_scene(name).engine for name in builtin_scenes()} == {
            "gas", "cascade", "bins", "hcs", "crossover"
        }  # fmt: skip
