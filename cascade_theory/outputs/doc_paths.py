"""The code that the docs name: every module path in docs/*.md and the README must exist.

A move of a module leaves prose behind; ``cascade-theory docs --check`` (and
``tests/test_doc_paths.py``) read the docs for the two forms a path takes there:

* a file, ``cascade_theory/sim/gas/kernels.py``, ``sim/scene.py`` (from the
  package) or ``tests/...``, ``tables/...`` (from the repository root);
* a dotted name, ``cascade_theory.driven.exponent.sigma``: each part must be a
  module, or a name its module defines (a module's ``__getattr__`` of the old
  names does not count).

docs/changelog.md is history and keeps the paths of its day.
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

__all__ = ["HISTORY", "missing_paths"]

HISTORY = ("changelog.md",)
"""Docs that record the past: their paths are those of their day."""

_FILE = re.compile(
    r"(?<![\w./-])((?:cascade_theory/|tests/|tables/|docs/)?[\w.-]+(?:/[\w.-]+)*\.py)\b"
)
_DOTTED = re.compile(r"(?<![\w.])(cascade_theory(?:\.\w+)+)")
_PACKAGE = Path(__file__).resolve().parents[1]


def _file_exists(token: str, root: Path) -> bool:
    if "/" not in token or re.search(r"\b[A-Z]{2,}\b", token):  # gas.py, tests/FILE.py
        return True
    if token.startswith(("cascade_theory/", "tests/", "tables/", "docs/")):
        return (root / token).exists()
    return (_PACKAGE / token).exists() or (root / token).exists()


def _dotted_exists(name: str) -> bool:
    parts = name.split(".")
    module = importlib.import_module(parts[0])
    obj: object = module
    for i, part in enumerate(parts[1:], start=1):
        prefix = ".".join(parts[: i + 1])
        if isinstance(obj, type(module)) and part not in vars(obj):
            try:
                obj = importlib.import_module(prefix)
                continue
            except ModuleNotFoundError:
                return False
        obj = vars(obj).get(part) if hasattr(obj, "__dict__") else None
        if obj is None:
            return False
        if not isinstance(obj, type(module)):
            return True  # a class or a function: its members are its own business
    return True


def missing_paths(root: str | Path) -> list[str]:
    """``"doc: path"`` for every module path or dotted name in the docs that does not exist.

    ``root`` is the repository (with ``README.md`` and ``docs/``).

    Examples
    --------
    >>> from pathlib import Path
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> (root / "docs").mkdir()
    >>> _ = (root / "README.md").write_text("See `cascade_theory.driven.exponent.sigma`.")
    >>> _ = (root / "docs" / "a.md").write_text("`sim/gas.py` and `cascade_theory.exponent`")
    >>> missing_paths(root)
    ['docs/a.md: sim/gas.py', 'docs/a.md: cascade_theory.exponent']
    """
    root = Path(root)
    docs = [root / "README.md", *sorted((root / "docs").glob("*.md"))]
    out = []
    for doc in docs:
        if doc.name in HISTORY or not doc.exists():
            continue
        text = doc.read_text(encoding="utf-8")
        where = doc.relative_to(root).as_posix()
        seen: set[str] = set()
        for token in _FILE.findall(text):
            if token not in seen and not _file_exists(token, root):
                out.append(f"{where}: {token}")
            seen.add(token)
        for name in _DOTTED.findall(text):
            name = name.rstrip(".")
            if name not in seen and not _dotted_exists(name):
                out.append(f"{where}: {name}")
            seen.add(name)
    return out
