import pytest

from cascade_theory.params import ParameterError
from cascade_theory.sim.scene import DEFAULTS, builtin_scenes, load_scene, scene_from_dict


def test_defaults_are_filled_and_echoed():
    s = scene_from_dict({"scene": {"name": "x", "model": "cascade", "d": 3}})
    echoed = s.as_dict()
    assert echoed["scene"]["lines"] == DEFAULTS["scene"]["lines"]
    assert echoed["effects"] == {} and echoed["observe"]["tail_exponent"] is False


@pytest.mark.parametrize(
    ("data", "needle"),
    [
        ({"scene": {"colour": 1}}, "scene.colour"),
        ({"scene": {"model": "fluid"}}, "scene.model"),
        ({"scene": {"model": "gas", "d": 4}}, "scene.d"),
        ({"scene": {"r": 1.0}}, "scene.r"),
        ({"scene": {"lam": 1.5}}, "scene.lam"),
        ({"scene": {"particles": 1}}, "scene.particles"),
        ({"scene": {"particles": 10.5}}, "scene.particles"),
        ({"effects": {"injection": {"kind": "hose"}}}, "effects.injection.kind"),
        ({"effects": {"injection": {"rate": -1}}}, "effects.injection.rate"),
        ({"effects": {"injection": {"speed": 3}}}, "effects.injection.speed"),
        ({"effects": {"switch_off": {"at": 3}}}, "effects.switch_off"),
        ({"effects": {"injection": {}, "switch_off": {"at": 99}}}, "effects.switch_off.at"),
        ({"observe": {"tail": True}}, "observe.tail"),
        ({"observe": {"energy": 1}}, "observe.energy"),
        ({"observe": {"snapshots": [1e9]}}, "observe.snapshots"),
        ({"observe": {"lorentzian": True}}, "observe.lorentzian"),
        ({"extra": {}}, "extra"),
    ],
)
def test_refusals_name_the_key(data, needle):
    with pytest.raises(ParameterError, match=needle.replace(".", r"\.")):
        scene_from_dict(data)


def test_builtins_load():
    names = builtin_scenes()
    for d in (2, 3):
        for kind in ("maxwell", "hard-spheres"):
            assert f"cascade-{d}d-{kind}" in names and f"cascade-{d}d-{kind}-r05" in names
    for name in (
        "driven-1d-maxwell",
        "driven-1d-hard-spheres",
        "driven-2d-maxwell",
        "driven-2d-hard-spheres",
        "driven-3d-hard-spheres",
        "scaling-gamma-1d-maxwell",
        "scaling-gamma-2d-hard-spheres",
    ):
        assert name in names
    for name in names:
        load_scene(name)


def test_unknown_scene_file():
    with pytest.raises(ParameterError, match="scene = nope"):
        load_scene("nope")


def test_bad_toml(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[scene\nname=")
    with pytest.raises(ParameterError, match="valid TOML"):
        load_scene(path)
