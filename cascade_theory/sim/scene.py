"""Scene files: TOML descriptions of a simulation, validated before anything runs.

A scene switches on only the effects and observables it lists.  Every key
has a documented default (``DEFAULTS``), echoed in each result; unknown keys
(with a did-you-mean suggestion) and out-of-range values raise
:class:`~cascade_theory.core.params.ParameterError` naming the key
(``scene.particles``, ``effects.injection.rate``, ...).  Integer keys accept
a float with an integer value (``lines = 2e5``); ``r`` may be a TOML string,
read as an exact decimal (``r = "0.3"``) for the collision model and Eq. (main).

Shape (keys in brackets are optional)::

    [scene]          name, model ("gas" | "cascade" | "bins" | "hcs" |
                     "crossover"), d, lam, r, [particles],
                     [seed], [duration], [lines], [batches], [v_min], [source],
                     [method], [eta], [description], [typical_seconds], [validate]
    [effects.NAME]   one table per effect of :mod:`~cascade_theory.sim.effects`
                     (injection: kind, rate, [temperature]; switch_off: at)
    [observe]        [tail_exponent], [distribution], [energy], [cutoff], [lorentzian],
                     [snapshots]
    [scan]           rates (a list of injection rates: one run each, then V and v0
                     against gamma)
    [collision]      cascade and gas scenes: [restitution] (a law of r for every
                     collision, "uniform:LO:HI" | "beta:A:B" | a number | a finite law
                     {values = [...], weights = [...]}; replaces scene.r);
                     cascade only: [angle_law] ("power:K": impacts weighted by mu^K on
                     Eq. (g)), which needs a fixed r;
                     gas only: a species mixture [masses], [fractions] (exact, summing
                     to 1), [radii] (default equal), with a fixed r

``description`` (one line) and ``typical_seconds`` (the wall time of a run on
the reference machine) are for listings; ``validate = true`` puts the scene in
``cascade-theory validate``, ``validate = "quick"`` also in ``validate --quick``.
"""

from __future__ import annotations

import copy
import tomllib
from dataclasses import dataclass, field
from fractions import Fraction
from importlib import resources
from pathlib import Path

from ..core.params import ParameterError, exact
from .effects import Effect, build_effects, check_keys, check_number

__all__ = [
    "COLLISION_KEYS",
    "DEFAULTS",
    "ENGINE_NAMES",
    "Scene",
    "builtin_scenes",
    "load_scene",
    "scene_from_dict",
]

DEFAULTS: dict = {
    "scene": {
        "name": "unnamed",
        "engine": "gas",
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
        "description": "",  # one line for listings
        "typical_seconds": None,  # wall time of one run on the reference machine
        "validate": False,  # true: in `validate`; "quick": also in `validate --quick`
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

ENGINE_NAMES = ("gas", "cascade", "bins", "hcs", "crossover")
"""The engines a scene can name (``engine = "gas"``; :data:`~cascade_theory.sim.run.ENGINES`)."""
COLLISION_KEYS = ("restitution", "angle_law", "masses", "fractions", "radii")
"""Keys of the ``[collision]`` table (models of :mod:`cascade_theory.collision`)."""
_SCENE_KEYS = tuple(k for k in DEFAULTS["scene"] if k not in ("description", "typical_seconds"))
_META_KEYS = ("description", "typical_seconds", "validate")
_FLAGS = ("tail_exponent", "distribution", "energy", "cutoff", "lorentzian")


@dataclass(frozen=True)
class Scene:
    """A validated scene: the ``scene`` table, the effects present and the observables.

    ``r`` is a float; ``r_exact`` keeps the value as written (a decimal string
    stays exact), and :attr:`collision` is the collision model built from it.
    """

    name: str
    engine: str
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
    effects: dict[str, Effect] = field(default_factory=dict)
    observe: dict = field(default_factory=dict)
    scan: dict | None = None
    r_exact: float | str = 0.0
    description: str = ""
    typical_seconds: float | None = None
    validate: bool | str = False
    collision_table: dict = field(default_factory=dict)

    @property
    def model(self) -> str:
        """The engine's old name (deprecated: :attr:`engine`; a model is a collision model)."""
        import warnings

        warnings.warn("Scene.model is now Scene.engine", DeprecationWarning, stacklevel=2)
        return self.engine

    @property
    def injection(self) -> Effect | None:
        """The injection effect, if the scene has one."""
        return self.effects.get("injection")

    @property
    def switch_off(self) -> Effect | None:
        """The switch-off effect, if the scene has one."""
        return self.effects.get("switch_off")

    @property
    def collision(self):
        """The collision model: :class:`~cascade_theory.collision.PaperModel` ``(d, lam, r)``.

        A ``[collision]`` table makes it the model it names (:func:`collision_model`).
        """
        from ..collision import model_from_options

        if self.collision_table:
            return collision_model(self.collision_table, self.d, self.lam, self.r_exact)
        return model_from_options(self.d, self.lam, self.r_exact)  # lam < 0: a soft potential

    def _repr_html_(self) -> str:
        from ..outputs.notebook import scene_html

        return scene_html(self)

    def as_dict(self) -> dict:
        """The scene with every default filled in (echoed in results)."""
        scene = {k: getattr(self, k) for k in DEFAULTS["scene"] if k not in _META_KEYS}
        scene["r"] = self.r_exact
        for key in _META_KEYS:
            if getattr(self, key) != DEFAULTS["scene"][key]:
                scene[key] = getattr(self, key)
        out = {
            "scene": scene,
            "effects": {name: fx.as_dict() for name, fx in self.effects.items()},
            "observe": dict(self.observe),
        }
        if self.scan is not None:
            out["scan"] = {"rates": list(self.scan["rates"])}
        if self.collision_table:
            out["collision"] = dict(self.collision_table)
        return out

    def replace(self, **changes) -> Scene:
        """A copy with some ``scene`` keys changed (validated again)."""
        data = self.as_dict()
        data["scene"].update(changes)
        return scene_from_dict(data)


def _restitution(value) -> tuple[float, float | str]:
    """``(float r, r as written)``; a string is an exact decimal. One range text: 0 <= r < 1."""
    refusal = ParameterError("scene.r", value, "a number or a decimal string", kind="type")
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise refusal
    try:
        r = exact(value, "scene.r")
    except ParameterError:
        raise refusal from None
    if not Fraction(0) <= r < 1:
        raise ParameterError("scene.r", value, "0 <= r < 1")
    return float(r), value if isinstance(value, str) else float(value)


def collision_model(table: dict, d, lam, r):
    """The collision model of a ``[collision]`` table (the registry's reader).

    :func:`cascade_theory.collision.model_from_table`; an error names the scene key.

    Examples
    --------
    >>> collision_model({"restitution": "uniform:0:0.5"}, 3, 1.0, 0).name
    'random-restitution'
    >>> collision_model({"angle_law": "power:2"}, 3, 1.0, "0.5").law
    PowerAngleLaw(k=Fraction(2, 1))
    >>> collision_model({"masses": [1, 4], "fractions": ["0.5", "0.5"]}, 2, 1.0, 0).name
    'species-mixture'
    >>> collision_model({"restitution": {"values": [0, "0.5"], "weights": [1, 1]}}, 2, 0, 0).name
    'restitution-mixture'
    """
    from ..collision import model_from_table

    return model_from_table(table, d, lam, r)


def _check_collision_engine(model, table: dict, engine: str) -> None:
    """Refuse a ``[collision]`` model the scene's engine cannot run (the model says which can)."""
    if engine not in model.engines:
        runs = ", ".join(f"model = {e}" for e in sorted(model.engines))
        keys = [
            k for k in ("angle_law", "masses", "fractions", "radii", "restitution") if k in table
        ]
        # the cascade and the gas read a table (name its key); the others run the paper's only
        key = f"collision.{keys[0]}" if keys and engine in ("cascade", "gas") else "collision"
        raise ParameterError(
            key,
            table[keys[0]] if key != "collision" else table,
            f"a scene whose engine runs the {model.name} model ({runs})",
            f"the {engine} engine cannot run it",
        )


def _check_model(sc: dict) -> None:
    if not isinstance(sc["name"], str) or not sc["name"]:
        raise ParameterError("scene.name", sc["name"], "a non-empty string")
    if sc["engine"] not in ENGINE_NAMES:
        raise ParameterError("scene.engine", sc["engine"], "one of " + ", ".join(ENGINE_NAMES))
    if sc["engine"] in ("gas", "hcs", "crossover"):
        if sc["d"] not in (1, 2, 3) or isinstance(sc["d"], bool):
            raise ParameterError("scene.d", sc["d"], "1, 2 or 3 for the gas engine")
    elif sc["engine"] == "bins":
        if sc["d"] != 1:
            raise ParameterError("scene.d", sc["d"], "1 for the bins engine")
    else:
        check_number(sc["d"], "scene.d", 1, 1000)


def _renamed_engine(raw: dict) -> dict:
    """``model = "gas"`` (the old name of the key) read as ``engine``, with a warning."""
    if "model" not in raw:
        return raw
    if "engine" in raw:
        raise ParameterError(
            "scene.model",  # the old key, next to the new one
            raw["model"],
            "left out when scene.engine is given (the key's old name)",
        )
    import warnings

    warnings.warn(
        'scene.model is now scene.engine (engine = "gas"); "model" means a collision model',
        DeprecationWarning,
        stacklevel=4,
    )
    return {("engine" if k == "model" else k): v for k, v in raw.items()}


def _check_scene(raw: dict) -> dict:
    """The ``[scene]`` table with defaults filled in, every value checked."""
    raw = _renamed_engine(raw)
    check_keys(raw, DEFAULTS["scene"], "scene")
    sc = {**DEFAULTS["scene"], **raw}
    _check_model(sc)
    if sc["engine"] == "cascade":  # soft potentials -1 < lam < 0 run on the linear cascade
        check_number(sc["lam"], "scene.lam", -1, 1, lo_open=True)
    else:
        check_number(sc["lam"], "scene.lam", 0, 1)
    sc["r"], sc["r_exact"] = _restitution(sc["r"])
    for key, hi in (("particles", 10**8), ("seed", 2**32 - 1), ("lines", 10**9)):
        lo = {"particles": 2, "seed": 0, "lines": 1}[key]
        sc[key] = check_number(sc[key], f"scene.{key}", lo, hi, integer=True)
    sc["batches"] = check_number(sc["batches"], "scene.batches", 2, 10000, integer=True)
    check_number(sc["duration"], "scene.duration", 0, 1e9, lo_open=True)
    check_number(sc["warmup"], "scene.warmup", 0, 0.95)
    check_number(sc["v_min"], "scene.v_min", 0, 0.1, lo_open=True)
    check_number(sc["source"], "scene.source", 0, 1e12, lo_open=True)
    if sc["method"] not in ("deterministic", "monte-carlo"):
        raise ParameterError("scene.method", sc["method"], "deterministic or monte-carlo")
    check_number(sc["eta"], "scene.eta", 0, 0.5, lo_open=True)
    _check_meta(sc)
    return sc


def _check_meta(sc: dict) -> None:
    if not isinstance(sc["description"], str):
        raise ParameterError("scene.description", sc["description"], "a string", kind="type")
    if sc["typical_seconds"] is not None:
        check_number(sc["typical_seconds"], "scene.typical_seconds", 0, 1e9)
    if sc["validate"] not in (True, False, "quick"):
        raise ParameterError("scene.validate", sc["validate"], 'true, false or "quick"')


def _check_observe(raw: dict, sc: dict) -> dict:
    check_keys(raw, DEFAULTS["observe"], "observe")
    observe = {**copy.deepcopy(DEFAULTS["observe"]), **raw}
    for key in _FLAGS:
        if not isinstance(observe[key], bool):
            raise ParameterError(f"observe.{key}", observe[key], "true or false", kind="type")
    snaps = observe["snapshots"]
    if not isinstance(snaps, list):
        raise ParameterError("observe.snapshots", snaps, "a list of times", kind="type")
    for t in snaps:
        check_number(t, "observe.snapshots", 0, sc["duration"])
    if observe["lorentzian"] and not (sc["d"] == 1 and sc["lam"] == 0):
        raise ParameterError("observe.lorentzian", True, "d = 1 and lam = 0 only (Sec. III)")
    return observe


def _check_scan(raw: dict, sc: dict, effects: dict) -> dict:
    check_keys(raw, ("rates",), "scan")
    rates = raw.get("rates")
    if "injection" not in effects or sc["engine"] != "gas":
        raise ParameterError("scan", raw, "a gas scene with effects.injection")
    if not isinstance(rates, list) or len(rates) < 2:
        raise ParameterError("scan.rates", rates, "a list of at least two rates")
    for x in rates:
        check_number(x, "scan.rates", 0, 1e6, lo_open=True)
    return {"rates": [float(x) for x in rates]}


def scene_from_dict(data: dict) -> Scene:
    """Validate a scene given as a dictionary (the parsed TOML).

    Examples
    --------
    >>> s = scene_from_dict({"scene": {"name": "x", "engine": "cascade", "d": 3, "lam": 1}})
    >>> s.engine, s.r, s.injection
    ('cascade', 0.0, None)
    """
    check_keys(data, ("scene", "effects", "observe", "scan", "collision"), "")
    sc = _check_scene(data.get("scene", {}))
    table = data.get("collision", {})
    if table:
        model = collision_model(table, sc["d"], sc["lam"], sc["r_exact"])  # refuse bad input now
        _check_collision_engine(model, table, sc["engine"])
    effects = build_effects(data.get("effects", {}), sc)
    observe = _check_observe(data.get("observe", {}), sc)
    scan = _check_scan(data["scan"], sc, effects) if "scan" in data else None
    floats = ("lam", "duration", "warmup", "v_min", "source", "eta")
    values = {k: sc[k] for k in _SCENE_KEYS if k != "validate"}
    values.update({k: float(sc[k]) for k in floats})
    return Scene(
        **values,
        effects=effects,
        observe=observe,
        scan=scan,
        r_exact=sc["r_exact"],
        description=sc["description"],
        typical_seconds=sc["typical_seconds"],
        validate=sc["validate"],
        collision_table=dict(table),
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
    >>> load_scene("cascade-3d-maxwel").d
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: scene = cascade-3d-maxwel does not exist: ...
    >>> load_scene("cascade-3d-maxwell").d
    3
    """
    builtins = builtin_scenes()
    path = builtins.get(str(scene), Path(scene))
    if not path.exists():
        import difflib

        close = difflib.get_close_matches(Path(str(scene)).stem, sorted(builtins), n=3)
        hint = f"did you mean {', '.join(close)}? " if close else ""
        raise ParameterError(
            "scene",
            str(scene),
            "a TOML file or a built-in scene name",
            f"{hint}cascade-theory scenes lists the {len(builtins)} built-in scenes",
            kind="missing",
        )
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError("scene", str(scene), f"valid TOML ({exc})") from None
    return scene_from_dict(data)
