"""Provenance of stored simulation evidence: package version, code hash, scene hashes, date.

Evidence files (``cascade_theory/data/validation.json`` and the like) carry a
``"_provenance"`` entry made by :func:`current_provenance` when they are
written.  :func:`stale_reasons` compares a recorded entry with the code as it
is now: the ledger marks evidence stale when the simulation code, the
collision rule or a scene file changed since the evidence was produced.

The code hash is the SHA-256 of the source files the engines execute: every
module of :mod:`cascade_theory.sim` (subfolders included) and, of
:mod:`cascade_theory.collision`, the rule, its averages and the paper's model
(sorted by path, each prefixed by its path); the engines call only the paper
model's own methods, not those of the abstract base.  A new collision model in its
own file does not make the paper's evidence stale; a change to anything the engines
run does.  A scene hash is the SHA-256 of the scene file's bytes.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
from importlib import resources

__all__ = ["code_hash", "current_provenance", "scene_hash", "stale_reasons"]

_CODE_FILES = {  # package -> the files that count (None: every module)
    "cascade_theory.sim": None,
    "cascade_theory.collision": ("averages.py", "paper.py", "rule.py"),
}


def _sources(folder, prefix: str = ""):
    """``(relative name, file)`` of every ``.py`` file under ``folder``, subfolders included."""
    for f in folder.iterdir():
        if f.is_dir() and f.name != "__pycache__":
            yield from _sources(f, f"{prefix}{f.name}/")
        elif f.name.endswith(".py"):
            yield f"{prefix}{f.name}", f


def code_hash() -> str:
    """SHA-256 over the sources of the simulation and collision packages.

    Every module of :mod:`cascade_theory.sim`, its subpackages (the gas engine's
    folder) included, and the named files of :mod:`cascade_theory.collision`;
    sorted by their path in the package, each prefixed by it.

    Examples
    --------
    >>> len(code_hash())
    64
    """
    digest = hashlib.sha256()
    for package, names in _CODE_FILES.items():
        files = sorted(
            (name, f)
            for name, f in _sources(resources.files(package))
            if names is None or name in names
        )
        for name, f in files:
            digest.update(f"{package}/{name}\n".encode())
            digest.update(f.read_bytes())
    return digest.hexdigest()


def scene_hash(name: str) -> str | None:
    """SHA-256 of the built-in scene file ``name`` (``None`` if there is no such file).

    Examples
    --------
    >>> len(scene_hash("cascade-2d-hard-spheres"))
    64
    >>> scene_hash("no-such-scene") is None
    True
    """
    path = resources.files("cascade_theory.scenes") / f"{name}.toml"
    if not path.is_file():
        return None
    return hashlib.sha256(path.read_bytes()).hexdigest()


def current_provenance(scenes=(), *, created: str | None = None) -> dict:
    """The ``"_provenance"`` entry for evidence produced now from ``scenes``.

    Examples
    --------
    >>> entry = current_provenance(["cascade-2d-hard-spheres"], created="2026-01-01")
    >>> sorted(entry)
    ['code_hash', 'created', 'scene_hashes', 'version']
    """
    from .. import __version__

    if created is None:
        created = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    return {
        "version": __version__,
        "code_hash": code_hash(),
        "scene_hashes": {name: scene_hash(name) for name in scenes},
        "created": created,
    }


def stale_reasons(recorded: dict | None, scenes=None) -> list[str]:
    """Why evidence with provenance ``recorded`` no longer matches the code (empty: current).

    ``scenes`` restricts the scene check to those names (default: all recorded).

    Examples
    --------
    >>> stale_reasons(None)
    ['no provenance recorded']
    >>> stale_reasons(current_provenance(["cascade-2d-hard-spheres"]))
    []
    """
    if not recorded:
        return ["no provenance recorded"]
    reasons = []
    if recorded.get("code_hash") != code_hash():
        reasons.append("simulation or collision code changed since the evidence was made")
    names = recorded.get("scene_hashes", {}) if scenes is None else scenes
    for name in names:
        if recorded.get("scene_hashes", {}).get(name) != scene_hash(name):
            reasons.append(f"scene {name} changed or was not recorded")
    return reasons
