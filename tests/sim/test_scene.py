import pytest

from cascade_theory.core.params import ParameterError
from cascade_theory.sim.scene import DEFAULTS, builtin_scenes, load_scene, scene_from_dict


def test_defaults_are_filled_and_echoed():
    s = scene_from_dict({"scene": {"name": "x", "engine": "cascade", "d": 3}})
    echoed = s.as_dict()
    assert echoed["scene"]["lines"] == DEFAULTS["scene"]["lines"]
    assert echoed["effects"] == {} and echoed["observe"]["tail_exponent"] is False


@pytest.mark.parametrize(
    ("data", "needle"),
    [
        ({"scene": {"colour": 1}}, "scene.colour"),
        ({"scene": {"engine": "fluid"}}, "scene.engine"),
        ({"scene": {"engine": "gas", "d": 4}}, "scene.d"),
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


def test_misspelt_key_gets_a_suggestion():
    with pytest.raises(ParameterError, match="did you mean particles"):
        scene_from_dict({"scene": {"partciles": 10}})
    with pytest.raises(ParameterError, match="did you mean tail_exponent"):
        scene_from_dict({"observe": {"tail_exponents": True}})


def test_integer_valued_floats_are_integers():
    s = scene_from_dict({"scene": {"engine": "cascade", "d": 3, "lines": 2e5, "batches": 20.0}})
    assert s.lines == 200000 and isinstance(s.lines, int) and s.batches == 20
    with pytest.raises(ParameterError, match="an integer"):
        scene_from_dict({"scene": {"lines": 2.5e0}})


def test_r_as_an_exact_decimal_string():
    from fractions import Fraction

    s = scene_from_dict({"scene": {"engine": "cascade", "d": 3, "r": "0.3"}})
    assert s.r == 0.3 and s.r_exact == "0.3" and s.collision.r == Fraction(3, 10)
    assert s.as_dict()["scene"]["r"] == "0.3"
    with pytest.raises(ParameterError, match=r"scene\.r = zero"):
        scene_from_dict({"scene": {"r": "zero"}})


@pytest.mark.parametrize("r", [1.0, 1.3, "1", -0.1])
def test_r_range_reads_the_same(r):
    with pytest.raises(ParameterError, match=r"allowed 0 <= r < 1$"):
        scene_from_dict({"scene": {"r": r}})


def test_every_builtin_has_a_description_and_a_typical_time():
    for name in builtin_scenes():
        s = load_scene(name)
        assert s.description and len(s.description.splitlines()) == 1, name
        assert s.typical_seconds is not None and s.typical_seconds > 0, name
        assert s.validate in (True, False, "quick"), name


def test_validation_scenes_come_from_the_scene_files():
    from cascade_theory.sim.report import validation_scenes

    full, quick = validation_scenes(), validation_scenes(quick=True)
    names = {n for sec in full.values() for n in sec}
    quick_names = {n for sec in quick.values() for n in sec}
    assert quick_names <= names
    assert quick_names == {n for n in builtin_scenes() if load_scene(n).validate == "quick"}
    assert names == {n for n in builtin_scenes() if load_scene(n).validate}
