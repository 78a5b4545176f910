"""The ``[collision]`` scene table: the cascade runs the model it names; bad input refused."""

from __future__ import annotations

import pytest

from cascade_theory import sigma
from cascade_theory.collision import AngleModel, PaperModel, RandomRestitutionModel
from cascade_theory.core.params import ParameterError
from cascade_theory.sim.cascade import run_cascade
from cascade_theory.sim.scene import scene_from_dict


def cascade_scene(collision: dict, **scene) -> dict:
    base = {"engine": "cascade", "d": 3, "lam": 1, "lines": 50000, "batches": 10, "v_min": 1e-4}
    return {"scene": {**base, **scene}, "observe": {"tail_exponent": True}, "collision": collision}


def test_restitution_law_runs_in_the_cascade():
    """A uniform law of r from the scene: the cascade's sigma against the root of Eq. (root)."""
    scene = scene_from_dict(cascade_scene({"restitution": "uniform:0:0.8"}))
    assert isinstance(scene.collision, RandomRestitutionModel)
    exact = float(sigma(scene.collision, digits=20))
    res = run_cascade(scene)
    lo, hi = res["sigma_ci"]
    assert lo <= exact <= hi and abs(res["sigma_estimate"] - exact) < 0.003 * exact


def test_angle_law_and_fixed_r():
    scene = scene_from_dict(cascade_scene({"angle_law": "power:2"}, r="0.5"))
    assert isinstance(scene.collision, AngleModel)
    assert scene.collision.r == PaperModel(3, 1, "0.5").r


def test_no_table_is_the_paper_model_and_round_trips():
    assert scene_from_dict(cascade_scene({})).collision == PaperModel(3, 1, 0)
    scene = scene_from_dict(cascade_scene({"restitution": "beta:2:3"}))
    assert scene.replace(seed=5).collision.law == scene.collision.law
    assert scene.as_dict()["collision"] == {"restitution": "beta:2:3"}


@pytest.mark.parametrize(
    ("table", "key"),
    [
        ({"restitutoin": "0.5"}, "collision.restitutoin"),
        ({"restitution": "uniform:0.6:0.4"}, r"collision.restitution \(lo\)"),
        ({"restitution": "gauss:0:1"}, r"collision.restitution \(r\)"),
        ({"angle_law": "cone:2"}, "collision.angle_law"),
        ({"angle_law": "power:-2"}, r"collision.angle_law \(k\)"),
        ({"angle_law": "power:1", "restitution": "uniform:0:0.5"}, "collision.angle_law"),
    ],
)
def test_bad_tables_name_the_key(table, key):
    with pytest.raises(ParameterError, match=rf"^{key} = "):
        scene_from_dict(cascade_scene(table))


def test_bins_scene_refuses_the_table():
    """The gas reads [collision] now (tests/sim/test_gas_models.py); the bins still refuse it."""
    data = cascade_scene({"restitution": "uniform:0:0.5"}, engine="bins", d=1)
    with pytest.raises(ParameterError, match=r"^collision = "):
        scene_from_dict(data)
