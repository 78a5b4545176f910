"""Scene files: TOML descriptions of a simulation, validated before anything runs.

A scene switches on only the effects and observables it lists.  Every key
has a documented default (``DEFAULTS``), echoed in each result; unknown keys
and out-of-range values raise :class:`~cascade_theory.params.ParameterError`
naming the key (``scene.particles``, ``effects.injection.rate``, ...).

Shape (keys in brackets are optional)::

    [scene]          name, model ("gas" | "cascade" | "bins"), d, lam, r, [particles],
                     [seed], [duration], [lines], [batches], [v_min], [source]
    [effects.injection]   kind ("lottery" | "maxwellian"), rate, [temperature]
    [effects.switch_off]  at
    [observe]        [tail_exponent], [distribution], [energy], [cutoff], [lorentzian],
                     [snapshots]
    [scan]           rates (a list of injection rates: one run each, then V and v0
                     against gamma)
"""

from __future__ import annotations

import copy
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from ..params import ParameterError

__all__ = ["DEFAULTS", "Scene", "builtin_scenes", "load_scene", "scene_from_dict"]

DEFAULTS: dict = {
    "scene": {
        "name": "unnamed",
        "model": "gas",
        "d": 2,
        "lam": 1.0,
        "r": 0.0,
        "particles": 100000,  # gas only
        "seed": 1,
        "duration": 50.0,  # gas: initial mean free times; cascade: unused
        "warmup": 0.4,  # gas: fraction of the duration before measuring
        "lines": 200000,  # cascade only: weighted lines from the source
        "batches": 20,  # independent batches (cascade) or time blocks (gas)
        "v_min": 1e-8,  # cascade: lines stop below v_min * source
        "source": 1.0,  # cascade: source speed V
        "method": "deterministic",  # bins: "deterministic" or "monte-carlo"
        "eta": 5e-4,  # bins, monte-carlo: share of the smaller bin moved per event
    },
    "effects": {},
    "observe": {
        "tail_exponent": False,
        "distribution": False,
        "energy": False,
        "cutoff": False,
        "lorentzian": False,
        "snapshots": [],
    },
}

_INJECTION = {"kind": "lottery", "rate": 0.01, "temperature": 1.0e4}
_SWITCH_OFF = {"at": 0.0}
MODELS = ("gas", "cascade", "bins")


@dataclass(frozen=True)
class Scene:
    """A validated scene: the ``scene`` table, the effects present and the observables."""

    name: str
    model: str
    d: int | float
    lam: float
    r: float
    particles: int
    seed: int
    duration: float
    warmup: float
    lines: int
    batches: int
    v_min: float
    source: float
    method: str = "deterministic"
    eta: float = 5e-4
    injection: dict | None = None
    switch_off: dict | None = None
    observe: dict = field(default_factory=dict)
    scan: dict | None = None

    def as_dict(self) -> dict:
        """The scene with every default filled in (echoed in results)."""
        out = {
            "scene": {
                k: getattr(self, k)
                for k in (
                    "name",
                    "model",
                    "d",
                    "lam",
                    "r",
                    "particles",
                    "seed",
                    "duration",
                    "warmup",
                    "lines",
                    "batches",
                    "v_min",
                    "source",
                    "method",
                    "eta",
                )
            },
            "effects": {},
            "observe": dict(self.observe),
        }
        if self.injection is not None:
            out["effects"]["injection"] = dict(self.injection)
        if self.switch_off is not None:
            out["effects"]["switch_off"] = dict(self.switch_off)
        if self.scan is not None:
            out["scan"] = {"rates": list(self.scan["rates"])}
        return out

    def replace(self, **changes) -> Scene:
        """A copy with some ``scene`` keys changed (validated again)."""
        data = self.as_dict()
        data["scene"].update(changes)
        return scene_from_dict(data)


def _unknown(table: dict, allowed, where: str) -> None:
    for key in table:
        if key not in allowed:
            raise ParameterError(
                f"{where}.{key}" if where else key,
                table[key],
                f"a known key ({', '.join(sorted(allowed))})",
            )


def _number(value, key: str, lo: float, hi: float, *, integer=False, lo_open=False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(key, value, "a number", kind="type")
    if integer and not isinstance(value, int):
        raise ParameterError(key, value, "an integer", kind="type")
    ok = (lo < value if lo_open else lo <= value) and value <= hi
    if not ok:
        bracket = "(" if lo_open else "["
        raise ParameterError(key, value, f"{bracket}{lo:g}, {hi:g}]")
    return value


def scene_from_dict(data: dict) -> Scene:
    """Validate a scene given as a dictionary (the parsed TOML).

    Examples
    --------
    >>> s = scene_from_dict({"scene": {"name": "x", "model": "cascade", "d": 3, "lam": 1}})
    >>> s.model, s.r, s.injection
    ('cascade', 0.0, None)
    """
    _unknown(data, ("scene", "effects", "observe", "scan"), "")
    raw_scene = data.get("scene", {})
    _unknown(raw_scene, DEFAULTS["scene"], "scene")
    sc = {**DEFAULTS["scene"], **raw_scene}
    if not isinstance(sc["name"], str) or not sc["name"]:
        raise ParameterError("scene.name", sc["name"], "a non-empty string")
    if sc["model"] not in MODELS:
        raise ParameterError("scene.model", sc["model"], "one of " + ", ".join(MODELS))
    if sc["model"] == "gas":
        if sc["d"] not in (1, 2, 3) or isinstance(sc["d"], bool):
            raise ParameterError("scene.d", sc["d"], "1, 2 or 3 for the gas model")
    elif sc["model"] == "bins":
        if sc["d"] != 1:
            raise ParameterError("scene.d", sc["d"], "1 for the bins model")
    else:
        _number(sc["d"], "scene.d", 1, 1000)
    _number(sc["lam"], "scene.lam", 0, 1)
    _number(sc["r"], "scene.r", 0, 1)
    if sc["r"] >= 1:
        raise ParameterError("scene.r", sc["r"], "0 <= r < 1")
    _number(sc["particles"], "scene.particles", 2, 10**8, integer=True)
    _number(sc["seed"], "scene.seed", 0, 2**32 - 1, integer=True)
    _number(sc["duration"], "scene.duration", 0, 1e9, lo_open=True)
    _number(sc["warmup"], "scene.warmup", 0, 0.95)
    _number(sc["lines"], "scene.lines", 1, 10**9, integer=True)
    _number(sc["batches"], "scene.batches", 2, 10000, integer=True)
    _number(sc["v_min"], "scene.v_min", 0, 0.1, lo_open=True)
    _number(sc["source"], "scene.source", 0, 1e12, lo_open=True)
    if sc["method"] not in ("deterministic", "monte-carlo"):
        raise ParameterError("scene.method", sc["method"], "deterministic or monte-carlo")
    _number(sc["eta"], "scene.eta", 0, 0.5, lo_open=True)

    effects = data.get("effects", {})
    _unknown(effects, ("injection", "switch_off"), "effects")
    injection = None
    if "injection" in effects:
        _unknown(effects["injection"], _INJECTION, "effects.injection")
        injection = {**_INJECTION, **effects["injection"]}
        if injection["kind"] not in ("lottery", "maxwellian"):
            raise ParameterError(
                "effects.injection.kind", injection["kind"], "lottery or maxwellian"
            )
        _number(injection["rate"], "effects.injection.rate", 0, 1e6, lo_open=True)
        _number(injection["temperature"], "effects.injection.temperature", 0, 1e30, lo_open=True)
        if injection["kind"] == "lottery":
            injection.pop("temperature")
    switch_off = None
    if "switch_off" in effects:
        if injection is None and sc["model"] != "cascade":
            raise ParameterError(
                "effects.switch_off",
                effects["switch_off"],
                "only with effects.injection (or the cascade's source)",
            )
        _unknown(effects["switch_off"], _SWITCH_OFF, "effects.switch_off")
        switch_off = {**_SWITCH_OFF, **effects["switch_off"]}
        _number(switch_off["at"], "effects.switch_off.at", 0, sc["duration"], lo_open=True)

    raw_obs = data.get("observe", {})
    _unknown(raw_obs, DEFAULTS["observe"], "observe")
    observe = {**copy.deepcopy(DEFAULTS["observe"]), **raw_obs}
    for key in ("tail_exponent", "distribution", "energy", "cutoff", "lorentzian"):
        if not isinstance(observe[key], bool):
            raise ParameterError(f"observe.{key}", observe[key], "true or false", kind="type")
    snaps = observe["snapshots"]
    if not isinstance(snaps, list):
        raise ParameterError("observe.snapshots", snaps, "a list of times", kind="type")
    for t in snaps:
        _number(t, "observe.snapshots", 0, sc["duration"])
    if observe["lorentzian"] and not (sc["d"] == 1 and sc["lam"] == 0):
        raise ParameterError("observe.lorentzian", True, "d = 1 and lam = 0 only (Sec. III)")
    scan = None
    if "scan" in data:
        _unknown(data["scan"], ("rates",), "scan")
        rates = data["scan"].get("rates")
        if injection is None or sc["model"] != "gas":
            raise ParameterError("scan", data["scan"], "a gas scene with effects.injection")
        if not isinstance(rates, list) or len(rates) < 2:
            raise ParameterError("scan.rates", rates, "a list of at least two rates")
        for x in rates:
            _number(x, "scan.rates", 0, 1e6, lo_open=True)
        scan = {"rates": [float(x) for x in rates]}
    return Scene(
        sc["name"],
        sc["model"],
        sc["d"],
        float(sc["lam"]),
        float(sc["r"]),
        sc["particles"],
        sc["seed"],
        float(sc["duration"]),
        float(sc["warmup"]),
        sc["lines"],
        sc["batches"],
        float(sc["v_min"]),
        float(sc["source"]),
        sc["method"],
        float(sc["eta"]),
        injection,
        switch_off,
        observe,
        scan,
    )


def builtin_scenes() -> dict[str, Path]:
    """The built-in scenes by name (``cascade_theory/scenes/*.toml``).

    Examples
    --------
    >>> "cascade-2d-hard-spheres" in builtin_scenes()
    True
    """
    folder = resources.files("cascade_theory") / "scenes"
    return {Path(p.name).stem: Path(str(p)) for p in folder.iterdir() if p.name.endswith(".toml")}


def load_scene(scene: str | Path) -> Scene:
    """Read a scene from a TOML path or a built-in name; validate it.

    Examples
    --------
    >>> load_scene("cascade-3d-maxwell").d
    3
    """
    builtins = builtin_scenes()
    path = builtins.get(str(scene), Path(scene))
    if not path.exists():
        raise ParameterError(
            "scene", str(scene), "a TOML file or a built-in: " + ", ".join(sorted(builtins))
        )
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError("scene", str(scene), f"valid TOML ({exc})") from None
    return scene_from_dict(data)
