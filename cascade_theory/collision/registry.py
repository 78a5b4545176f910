"""The one reader of collision models: text, options and scene tables, and the law registry.

Every door (``ct.sigma``, the CLI's ``--r``/``--angle``/``--masses``, a scene's
``[collision]`` table) builds its model here, so that a model spelled one way
at one door is spelled the same way at every other, and prints back to the
text it was read from (:meth:`CollisionModel.text`, a round trip).

The text form of a model is a list of ``key=value`` words:

* ``d=3 lam=1 r=1/2``: the paper's model (``-1 < lam < 0``: a soft potential);
* ``r=uniform:LO:HI``, ``r=beta:A:B``, ``r=values:R1,R2:weights:W1,W2``,
  ``r=viscoelastic:C1:C2``: a law of ``r``;
* ``angle=power:K``: an impact-angle law ``w(mu) = mu^K``;
* ``masses=M1,M2 fractions=X1,X2 [radii=R1,R2]``: a species mixture.

A new law of ``r`` is one call, :func:`register_law`, which every door then
reads (``--r NAME:ARGS`` on the command line, ``restitution = "NAME:ARGS"`` in
a scene).

Examples
--------
>>> m = parse_model("d=3 lam=1 r=uniform:3/5:19/20")
>>> m.name, m.text()
('random-restitution', 'd=3 lam=1 r=uniform:3/5:19/20')
>>> model_from_options(2, "-0.5", "0.5").name
'soft'
>>> model_from_options(3, 1, "1-1e-3").r
Fraction(999, 1000)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ..core.params import ParameterError, parse_exact
from .angles import AngleModel, PowerAngleLaw
from .mixture import RestitutionMixture
from .model import CollisionModel
from .restitution import BetaLaw, FiniteLaw, PointLaw, UniformLaw, ViscoelasticLaw
from .species import SpeciesMixture

__all__ = [
    "MODEL_KEYS",
    "is_law_text",
    "law_names",
    "model_from_options",
    "model_from_table",
    "parse_angle",
    "parse_law",
    "parse_model",
    "parse_restitution",
    "register_law",
    "unregister_law",
]

MODEL_KEYS = ("d", "lam", "r", "angle", "masses", "fractions", "radii")
"""The words of a model's text form (:func:`parse_model`)."""

_TABLE_KEYS = ("restitution", "angle_law", "masses", "fractions", "radii")

_BUILTIN: dict[str, Callable] = {
    "uniform": UniformLaw,
    "beta": BetaLaw,
    "viscoelastic": ViscoelasticLaw,
}
_LAWS: dict[str, Callable] = dict(_BUILTIN)


def law_names() -> tuple[str, ...]:
    """The names a law of ``r`` may have: ``values`` and the registered ones.

    Examples
    --------
    >>> law_names()[:4]
    ('values', 'uniform', 'beta', 'viscoelastic')
    """
    return ("values", *_LAWS)


def register_law(name: str, factory: Callable) -> None:
    """Make ``r = "NAME:ARG1:ARG2..."`` mean ``factory("ARG1", "ARG2", ...)`` at every door.

    ``factory`` returns a law object: ``model(d, lam)`` (the collision model of
    the law: usually ``RandomRestitutionModel(d, lam, law)``), ``text()`` (the
    spelling it was read from), ``as_dict()``, and what that model asks of its
    law (for :class:`~cascade_theory.collision.RandomRestitutionModel`:
    ``expect_mp``, ``mean_q_power_mp``, ``sample``, ``p_min``, and
    ``expect_arb``/``mean_q_power_arb`` for a certificate; optionally ``r_moment(j)``,
    the exact ``E[r^j]``, for exact moments at huge d, and ``cost_path``, the cost
    model's law, ``"uniform"`` by default).

    Raises
    ------
    ParameterError
        ``name`` is not a word of letters, or is taken.

    Examples
    --------
    >>> from cascade_theory.collision import PointLaw, model_from_options, unregister_law
    >>> register_law("point", PointLaw)
    >>> model_from_options(3, 1, "point:0.5").text()
    'd=3 lam=1 r=1/2'
    >>> unregister_law("point")
    """
    key = str(name).strip().lower()
    if not key.isalpha():
        raise ParameterError("name", name, "a word of letters (the text before the first ':')")
    if key == "values" or key in _LAWS:
        raise ParameterError("name", name, "a name not yet taken: not " + ", ".join(law_names()))
    _LAWS[key] = factory


def unregister_law(name: str) -> None:
    """Undo :func:`register_law` (the built-in laws cannot be removed)."""
    key = str(name).strip().lower()
    if key in _BUILTIN or key not in _LAWS:
        raise ParameterError("name", name, "a registered law: " + ", ".join(_registered()))
    del _LAWS[key]


def _registered() -> list[str]:
    return [k for k in _LAWS if k not in _BUILTIN] or ["(none)"]


def _spellings() -> str:
    extra = [f"{k}:..." for k in _LAWS if k not in _BUILTIN]
    return ", ".join(
        [
            "a number in [0, 1)",
            "uniform:LO:HI",
            "beta:A:B",
            "values:R1,R2,...:weights:W1,W2,...",
            "viscoelastic:C1:C2",
            *extra,
        ]
    )


def is_law_text(text: object) -> bool:
    """Whether ``r`` is written as a law (``NAME:...``), not as a number.

    Examples
    --------
    >>> is_law_text("uniform:0:1"), is_law_text("1-1e-9"), is_law_text(0.5)
    (True, False, False)
    """
    return isinstance(text, str) and text.strip()[:1].isalpha()


def parse_law(text: object):
    """The law of ``r`` that ``text`` spells (a number is the point law).

    Raises
    ------
    ParameterError
        An unknown law, a wrong number of arguments, or a value out of range.

    Examples
    --------
    >>> parse_law("beta:2:3")
    BetaLaw(a=Fraction(2, 1), b=Fraction(3, 1))
    >>> parse_law("0.25")
    PointLaw(r=Fraction(1, 4))
    >>> parse_law("gauss:0:1")
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: r = gauss:0:1 is out of range: allowed ...
    """
    if not is_law_text(text):
        return PointLaw(parse_exact(text, "r"))
    text = str(text).strip()
    name, *args = (a.strip() for a in text.split(":"))
    name = name.lower()
    if name == "values":
        if len(args) != 3 or args[1].lower() != "weights":
            raise ParameterError("r", text, _spellings(), "a finite law is values:...:weights:...")
        values, weights = ([x.strip() for x in a.split(",")] for a in (args[0], args[2]))
        return FiniteLaw(values, weights)
    factory = _LAWS.get(name)
    if factory is None and not args:  # "abc": neither a number nor a law's name
        raise ParameterError("r", text, _spellings(), kind="type")
    if factory is None:
        raise ParameterError("r", text, _spellings(), "unknown restitution law")
    try:
        return factory(*args)
    except TypeError:
        raise ParameterError(
            "r", text, _spellings(), f"wrong number of arguments for {name}"
        ) from None


def parse_restitution(text: str):
    """Read a restitution law: ``"0.5"``, ``"uniform:LO:HI"``, ``"beta:A:B"`` (exact decimals).

    ``"values:R1,R2,...:weights:W1,W2,..."`` is the finite law (``r = R_k`` with
    probability ``W_k / sum W``, the weights exact and positive), the spelling of
    a scene's ``{values = [...], weights = [...]}``.  ``"viscoelastic:C1:C2"``
    is the velocity-dependent law ``r(g_n)``; it has no exponent of its own
    (:func:`restitution_model` gives a model that only the cascade engine can use).

    Raises
    ------
    ParameterError
        ``r`` names an unknown law or a value out of range (the error names it).

    Examples
    --------
    >>> parse_restitution("uniform:0:0.5")
    UniformLaw(lo=Fraction(0, 1), hi=Fraction(1, 2))
    >>> parse_restitution("0.25")
    PointLaw(r=Fraction(1, 4))
    >>> parse_restitution("values:0.2,0.8:weights:1,3").as_dict()
    {'law': 'finite', 'values': ['1/5', '4/5'], 'weights': ['1/4', '3/4']}
    >>> parse_restitution("viscoelastic:0.9:0")
    ViscoelasticLaw(C1=Fraction(9, 10), C2=Fraction(0, 1))
    >>> parse_restitution("gauss:0:1")
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: r = gauss:0:1 is out of range: allowed ...
    """
    return parse_law(text)


def parse_angle(text: object) -> PowerAngleLaw:
    """``power:K``: the impact-angle weight ``w(mu) = mu^K`` (K exact).

    Examples
    --------
    >>> parse_angle("power:1/2")
    PowerAngleLaw(k=Fraction(1, 2))
    """
    name, _, k = str(text).strip().partition(":")
    if name.strip().lower() != "power" or not k.strip():
        raise ParameterError("angle", text, "power:K, the weight w(mu) = mu^K", "unknown angle law")
    return PowerAngleLaw(parse_exact(k.strip(), "angle"))


def _listed(value: object) -> list | None:
    if value is None:
        return None
    if isinstance(value, str):
        return [v.strip() for v in value.split(",") if v.strip()]
    return list(value)


def model_from_options(
    d: object,
    lam: object,
    r: object = 0,
    *,
    angle: object = None,
    masses: Sequence | str | None = None,
    fractions: Sequence | str | None = None,
    radii: Sequence | str | None = None,
) -> CollisionModel:
    """The collision model of the CLI's options (one point; every value exact).

    Parameters
    ----------
    d, lam : number or str
        Dimension and rate index (``-1 < lam < 0`` is a soft potential); strings
        are exact, sums such as ``1-1e-9`` included.
    r : number or str
        A number, or a law of ``r`` (:func:`parse_law`).
    angle : str, optional
        ``power:K`` (:func:`parse_angle`), with a number ``r``.
    masses, fractions, radii : sequence or comma-separated str, optional
        A species mixture (masses with fractions; radii optional), with a number ``r``.

    Raises
    ------
    ParameterError
        A value out of range, or options that do not combine (the error says which).

    Examples
    --------
    >>> model_from_options(2, 0, "0.1", masses="1,4", fractions="0.5,0.5").text()
    'd=2 lam=0 r=1/10 masses=1,4 fractions=1/2,1/2 radii=1,1'
    """
    d = parse_exact(d, "d")
    lam = parse_exact(lam, "lam")
    masses, fractions, radii = _listed(masses), _listed(fractions), _listed(radii)
    species = masses is not None or fractions is not None or radii is not None
    law = parse_law(r)
    if species or angle is not None:
        if not isinstance(law, PointLaw):
            other = "masses" if species else "angle"
            raise ParameterError(
                "r", r, f"a number with {other} (one model at a time: no law of r)"
            )
        if species and angle is not None:
            raise ParameterError("angle", angle, "no angle law with masses (one model at a time)")
    if species:
        if masses is None or fractions is None:
            missing = "masses" if masses is None else "fractions"
            raise ParameterError(
                missing, None, f"{missing} for a species mixture (masses with fractions)"
            )
        return SpeciesMixture(d, lam, law.r, masses, fractions, radii)
    if angle is not None:
        return AngleModel(d, lam, law.r, parse_angle(angle))
    return law.model(d, lam)


def parse_model(text: str) -> CollisionModel:
    """The collision model of its text form (``key=value`` words; :data:`MODEL_KEYS`).

    The inverse of :meth:`CollisionModel.text`: ``parse_model(m.text())`` is ``m``.

    Examples
    --------
    >>> parse_model("d=3 lam=1 r=1/2 angle=power:2").name
    'angle-law'
    >>> parse_model("d=3 lam=1 colour=red")
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: model = colour=red is out of range: allowed ...
    """
    words: dict[str, str] = {}
    for word in str(text).split():
        key, sep, value = word.partition("=")
        if not sep or key not in MODEL_KEYS or key in words:
            raise ParameterError(
                "model", word, "key=value words, once each, keys " + ", ".join(MODEL_KEYS)
            )
        words[key] = value
    for key in ("d", "lam"):
        if key not in words:
            raise ParameterError("model", text, f"a {key}=... word")
    d, lam, r = words.pop("d"), words.pop("lam"), words.pop("r", "0")
    return model_from_options(d, lam, r, **words)


def model_from_table(table: dict, d: object, lam: object, r: object) -> CollisionModel:
    """The collision model of a scene's ``[collision]`` table, with the scene's ``d, lam, r``.

    Keys: ``restitution`` (a law's text, or ``{values = [...], weights = [...]}``),
    ``angle_law`` (``"power:K"``), ``masses``, ``fractions``, ``radii`` (lists).
    An error names the scene key.

    Examples
    --------
    >>> model_from_table({"restitution": "uniform:0:0.5"}, 3, 1, 0).name
    'random-restitution'
    >>> model_from_table({"masses": [1, 4], "fractions": ["0.5", "0.5"]}, 2, 1, 0).name
    'species-mixture'
    >>> model_from_table({"restitution": {"values": [0, "0.5"], "weights": [1, 1]}}, 2, 0, 0).name
    'restitution-mixture'
    """
    unknown = [k for k in table if k not in _TABLE_KEYS]
    if unknown:
        raise ParameterError(
            f"collision.{unknown[0]}", table[unknown[0]], "keys " + ", ".join(_TABLE_KEYS)
        )
    options: dict = {}
    value = table.get("restitution")
    if isinstance(value, dict):  # a finite law: r_k with probability w_k
        bad = [k for k in value if k not in ("values", "weights")]
        if bad:
            raise ParameterError(
                f"collision.restitution.{bad[0]}", value[bad[0]], "values, weights"
            )

        def finite(v: dict):  # each value is an r of the paper's model: errors name r
            return RestitutionMixture(d, lam, v.get("values", []), v.get("weights", []))

        return _scene_value(finite, value, "collision.restitution")
    species = [k for k in ("masses", "fractions", "radii") if k in table]
    if "angle_law" in table:
        angle = table["angle_law"]
        name, _, k = str(angle).partition(":")
        if name != "power" or not k:
            raise ParameterError("collision.angle_law", angle, '"power:K" (w = mu^K)')
        if is_law_text(value) or species:
            raise ParameterError(
                "collision.angle_law", angle, "a fixed r (no restitution law, no masses) with it"
            )
    if species and is_law_text(value):
        raise ParameterError("collision.restitution", value, "a fixed r with a species mixture")
    for key in species:
        if key in table:
            if not isinstance(table[key], list):
                raise ParameterError(f"collision.{key}", table[key], "a list", kind="type")
            options[key] = table[key]
    if "angle_law" in table:
        options["angle"] = table["angle_law"]
    where = "collision.angle_law" if "angle_law" in table else "collision"
    if value is not None:
        where = "collision.restitution"
        r = value
    if (
        options
        and not all(k in options for k in ("masses", "fractions"))
        and "angle" not in options
    ):
        raise ParameterError("collision", table, "masses and fractions for a species mixture")
    return _scene_value(lambda _: model_from_options(d, lam, r, **options), table, where)


def _scene_value(build: Callable, value: object, key: str) -> CollisionModel:
    """``build(value)``, a ParameterError renamed to the scene key."""
    try:
        return build(value)
    except ParameterError as exc:
        raise ParameterError(
            f"{key} ({exc.name})", exc.value, exc.allowed, exc.reason, kind=exc.kind
        ) from None
