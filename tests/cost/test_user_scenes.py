"""A user's scene without ``typical_seconds`` is predicted from its engine's measured rate.

An hcs or crossover scene (the gas kernel without injection) raised KeyError 'sim_hcs':
the cost laws hold one rate per kernel, and these engines run the gas's.  Reference: the
gas's rate per particle x duration (data/cost.json), read here from the file, not the code.
"""

import json
from pathlib import Path

import pytest

from cascade_theory.cost.prediction import predict_seconds
from cascade_theory.sim.scene import scene_from_dict

DATA = Path(__file__).resolve().parents[2] / "cascade_theory" / "data" / "cost.json"


@pytest.mark.parametrize("engine", ["hcs", "crossover", "gas"])
def test_a_scene_of_the_gas_kernel_takes_the_gas_rate(engine):
    rate = json.loads(DATA.read_text())["rates"]["sim_gas"]
    extra = {"effects": {"injection": {"kind": "lottery", "rate": 0.01}}} if engine != "hcs" else {}
    if engine == "crossover":
        extra["effects"]["switch_off"] = {"at": 2.0}
    table = {"scene": {"name": "mine", "engine": engine, "d": 2, "particles": 3000,
                       "duration": 4.0}, **extra}  # fmt: skip
    seconds = predict_seconds("simulate", scene=scene_from_dict(table), factor=1.0)
    assert seconds == pytest.approx(rate * 3000 * 4.0, rel=1e-12)
