"""Simulation effects: small dataclasses that validate themselves, built from a registry.

A scene's ``[effects.NAME]`` table becomes the effect registered under
``NAME``: the class's fields are the allowed keys (with their defaults), and
its ``__post_init__`` checks the values, raising
:class:`~cascade_theory.core.params.ParameterError` with the key's full name
(``effects.injection.rate``).  A new effect is a new dataclass here plus one
``@register("name")`` line; the scene, its echo and the engines read effects
only through :func:`build_effects` and the registry.

Examples
--------
>>> fx = build_effects({"injection": {"kind": "lottery", "rate": 0.01}})
>>> fx["injection"]
Injection(kind='lottery', rate=0.01, temperature=None)
>>> fx["injection"].as_dict()
{'kind': 'lottery', 'rate': 0.01}
"""

from __future__ import annotations

import dataclasses
import difflib
from dataclasses import dataclass

from ..core.params import ParameterError

__all__ = [
    "EFFECTS",
    "Effect",
    "Injection",
    "SwitchOff",
    "build_effects",
    "check_keys",
    "check_number",
    "register",
]

EFFECTS: dict[str, type[Effect]] = {}
"""Effect classes by their table name under ``[effects]``."""


def register(name: str):
    """Class decorator: make an :class:`Effect` subclass the effect ``[effects.name]``."""

    def wrap(cls):
        cls.table = name
        EFFECTS[name] = cls
        return cls

    return wrap


def check_keys(table: dict, allowed, where: str) -> None:
    """Refuse a key not in ``allowed``, with a did-you-mean suggestion (difflib).

    Examples
    --------
    >>> check_keys({"partciles": 3}, ["particles", "seed"], "scene")
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: scene.partciles = 3 is out of range: allowed \
a known key (particles, seed) (did you mean particles?)
    """
    allowed = list(allowed)
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            raise ParameterError(
                f"{where}.{key}" if where else str(key),
                table[key],
                f"a known key ({', '.join(sorted(allowed))})",
                f"did you mean {close[0]}?" if close else "",
            )


def check_number(value, key: str, lo: float, hi: float, *, integer=False, lo_open=False):
    """A number in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``); an integer if asked.

    A float with an integer value (``2e5``) counts as an integer and is
    returned as ``int``.

    Examples
    --------
    >>> check_number(2e5, "scene.lines", 1, 10**9, integer=True)
    200000
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(key, value, "a number", kind="type")
    if integer:
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if not isinstance(value, int):
            raise ParameterError(key, value, "an integer", kind="type")
    ok = (lo < value if lo_open else lo <= value) and value <= hi
    if not ok:
        bracket = "(" if lo_open else "["
        raise ParameterError(key, value, f"{bracket}{lo:g}, {hi:g}]")
    return value


@dataclass(frozen=True)
class Effect:
    """Base of the effects: ``from_table`` checks the keys, ``__post_init__`` the values."""

    table = "effect"

    @classmethod
    def from_table(cls, raw: dict, scene: dict) -> Effect:
        """Build the effect from its TOML table; ``scene`` is the validated ``[scene]`` table."""
        where = f"effects.{cls.table}"
        check_keys(raw, [f.name for f in dataclasses.fields(cls)], where)
        effect = cls(**raw)
        effect.check_scene(scene)
        return effect

    def check_scene(self, scene: dict) -> None:
        """Checks that need the scene (override where an effect depends on it)."""

    def as_dict(self) -> dict:
        """The effect's table with its defaults filled in (``None`` fields left out)."""
        return {k: v for k, v in dataclasses.asdict(self).items() if v is not None}

    def __getitem__(self, key: str):
        """Dict-style read of a field (``injection["kind"]``), as the scene's tables read."""
        return self.as_dict()[key]

    def get(self, key: str, default=None):
        """Dict-style read with a default."""
        return self.as_dict().get(key, default)


@register("injection")
@dataclass(frozen=True)
class Injection(Effect):
    """Energy injection at ``rate`` per particle per ``tau0`` (gas) or per unit time (bins).

    ``lottery``: the energy lost so far is awarded to a random pair (the paper's
    protocol); ``maxwellian``: an energy ``T chi^2_d / 2`` (gas) or re-injection
    from a Gaussian of variance ``T`` (bins).
    """

    kind: str = "lottery"
    rate: float = 0.01
    temperature: float | None = None

    def __post_init__(self) -> None:
        where = "effects.injection"
        if self.kind not in ("lottery", "maxwellian"):
            raise ParameterError(f"{where}.kind", self.kind, "lottery or maxwellian")
        check_number(self.rate, f"{where}.rate", 0, 1e6, lo_open=True)
        temperature = self.temperature
        if self.kind == "maxwellian":
            temperature = 1.0e4 if temperature is None else temperature
            check_number(temperature, f"{where}.temperature", 0, 1e30, lo_open=True)
        elif temperature is not None:  # checked, then dropped: lottery has no temperature
            check_number(temperature, f"{where}.temperature", 0, 1e30, lo_open=True)
            temperature = None
        object.__setattr__(self, "temperature", temperature)


@register("switch_off")
@dataclass(frozen=True)
class SwitchOff(Effect):
    """Injection (or the cascade's source) switched off at time ``at``."""

    at: float = 0.0

    def __post_init__(self) -> None:
        check_number(self.at, "effects.switch_off.at", 0, 1e9, lo_open=True)

    def check_scene(self, scene: dict) -> None:
        """Needs an injection or the cascade's source; ``at`` within the duration."""
        check_number(self.at, "effects.switch_off.at", 0, scene["duration"], lo_open=True)


def build_effects(raw: dict, scene: dict | None = None) -> dict[str, Effect]:
    """The effects of a scene's ``[effects]`` table, each validated, in registry order.

    ``scene`` is the validated ``[scene]`` table (defaults: duration 1e9).
    Cross-effect rules: a switch-off needs an injection, except in the cascade,
    where it switches off the source.
    """
    scene = {"duration": 1e9, "engine": "gas", **(scene or {})}
    check_keys(raw, EFFECTS, "effects")
    for name, table in raw.items():
        if not isinstance(table, dict):
            raise ParameterError(f"effects.{name}", table, "a table of keys", kind="type")
    if "switch_off" in raw and "injection" not in raw and scene["engine"] != "cascade":
        raise ParameterError(
            "effects.switch_off",
            raw["switch_off"],
            "only with effects.injection (or the cascade's source)",
        )
    return {name: cls.from_table(raw[name], scene) for name, cls in EFFECTS.items() if name in raw}
