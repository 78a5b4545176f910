"""Effects: self-validating dataclasses built from the scene's [effects] tables by a registry."""

from dataclasses import dataclass

import pytest

from cascade_theory.core.params import ParameterError
from cascade_theory.sim import effects
from cascade_theory.sim.effects import EFFECTS, Effect, Injection, SwitchOff, build_effects
from cascade_theory.sim.scene import scene_from_dict


def test_registry_holds_the_effects():
    assert EFFECTS == {"injection": Injection, "switch_off": SwitchOff}


def test_defaults_and_echo():
    fx = build_effects({"injection": {"kind": "maxwellian"}, "switch_off": {"at": 3}})
    assert fx["injection"].as_dict() == {"kind": "maxwellian", "rate": 0.01, "temperature": 1e4}
    assert fx["switch_off"].at == 3
    assert fx["injection"]["kind"] == "maxwellian"  # dict-style reads, as the CLI does


@pytest.mark.parametrize(
    ("raw", "needle"),
    [
        ({"injection": {"kind": "hose"}}, "effects.injection.kind"),
        ({"injection": {"rate": 0}}, "effects.injection.rate"),
        ({"injection": {"kind": "maxwellian", "temperature": -1}}, "effects.injection.temperature"),
        ({"injection": {"rat": 0.1}}, "did you mean rate"),
        ({"injecton": {}}, "did you mean injection"),
        ({"switch_off": {"at": 1}}, "only with effects.injection"),
        ({"injection": {}, "switch_off": {"at": -1}}, "effects.switch_off.at"),
        ({"injection": 3}, "a table of keys"),
    ],
)
def test_effects_validate_themselves(raw, needle):
    with pytest.raises(ParameterError, match=needle):
        build_effects(raw)


def test_a_new_effect_is_a_dataclass_and_a_registration_line(monkeypatch):
    monkeypatch.setattr(effects, "EFFECTS", dict(EFFECTS))

    @effects.register("wall")
    @dataclass(frozen=True)
    class Wall(Effect):
        temperature: float = 1.0

        def __post_init__(self):
            effects.check_number(self.temperature, "effects.wall.temperature", 0, 10)

    scene = scene_from_dict({"effects": {"wall": {"temperature": 2.0}}})
    assert scene.effects["wall"] == Wall(2.0)
    assert scene.as_dict()["effects"] == {"wall": {"temperature": 2.0}}
    assert scene.replace(seed=3).effects["wall"].temperature == 2.0
    with pytest.raises(ParameterError, match=r"effects\.wall\.temperature"):
        scene_from_dict({"effects": {"wall": {"temperature": 20.0}}})
