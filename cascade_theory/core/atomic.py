"""Atomic output files, the one writer every command uses, and strict JSON.

A file is written to a temporary name in its target folder and renamed over
the target only when complete, so an interrupted or failed write leaves
nothing half-written.  A symlink is written through: the file it points to is
replaced (in that file's folder) and the link stays a link.  Anything that is
not a regular file or a new path (a folder, a FIFO, a device, a socket, a
symlink loop) is refused before anything is written (:func:`output_target`).
The final file has the mode an ordinary ``open()`` would give it (``0666``
masked by the umask), not the ``0600`` of the temporary file.

:func:`strict_json` writes JSON that every parser accepts (RFC 8259 has no
NaN or Infinity): a non-finite number becomes ``null`` and the object says why
under ``"null_reasons"``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path

from .params import ParameterError

__all__ = ["atomic_path", "output_target", "strict_json", "write_atomic"]

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def output_target(path: str | Path) -> Path:
    """The file a write to ``path`` replaces: ``path``, or the end of its symlink chain.

    Refuses (:class:`~cascade_theory.core.params.ParameterError`, before anything is
    written) a path that exists and is not a regular file, through any symlinks.

    Examples
    --------
    >>> import os, tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> (folder / "real.tex").write_text("old") and None
    >>> os.symlink(folder / "real.tex", folder / "link.tex")
    >>> output_target(folder / "link.tex") == (folder / "real.tex").resolve()
    True
    >>> try:
    ...     output_target(folder)
    ... except ValueError as err:
    ...     print(str(err).replace(str(folder), "FOLDER"))
    path = FOLDER is not a regular file: allowed a regular file or a new path (a folder)
    """
    path = Path(path)
    target = Path(os.path.realpath(path)) if path.is_symlink() else path
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        return target  # a new path (or a symlink to one): created in its folder
    except OSError as err:  # a symlink loop, a component that is not a folder
        raise _refusal(path, target, err.strerror.lower()) from None
    if not stat.S_ISREG(mode):
        kind = next((what for test, what in _KINDS if test(mode)), "not a regular file")
        raise _refusal(path, target, kind)
    return target


def _refusal(path: Path, target: Path, kind: str) -> ParameterError:
    via = f"{path} -> {target}, " if target != path else ""
    return ParameterError(
        "path", str(path), "a regular file or a new path", f"{via}{kind}", kind="path"
    )


def _umask_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it over ``path`` when the block succeeds.

    Missing parent folders are created.  A symlink is written through (its target
    is replaced; :func:`output_target` refuses what is not a regular file or a new
    path).  On an exception the temporary file is removed and ``path`` is left as it
    was.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "sub" / "x.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("done")
    >>> target.read_text()
    'done'
    """
    path = output_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, _umask_mode())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_atomic(path: str | Path, data: str | bytes) -> Path:
    """Write ``data`` (text as UTF-8 with newline line ends, or bytes) to ``path`` atomically.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = write_atomic(pathlib.Path(tempfile.mkdtemp()) / "t.csv", "a,b")
    >>> p.read_text()
    'a,b'
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(data)
    return path


def strict_json(obj: object, *, indent: int | None = None) -> str:
    """``obj`` as strict JSON: NaN and infinities become ``null``, with the reason recorded.

    Each replaced value's path (``"v0"``, ``"rows[2].error"``) is listed in the
    top-level object under ``"null_reasons"``.  Dataclasses, numpy scalars and
    arrays, and other numbers (``Fraction``, ``mpf``: as decimal strings) are
    converted.

    Examples
    --------
    >>> print(strict_json({"v0": float("nan"), "n": 3}))
    {"v0": null, "n": 3, "null_reasons": {"v0": "not a finite number (nan)"}}
    """
    reasons: dict[str, str] = {}
    clean = _plain(obj, "", reasons)
    if reasons and isinstance(clean, dict):
        clean["null_reasons"] = {**clean.get("null_reasons", {}), **reasons}
    return json.dumps(clean, indent=indent, allow_nan=False)


def _plain(x: object, path: str, reasons: dict[str, str]) -> object:
    """``x`` built from JSON types only; non-finite floats -> None, noted in ``reasons``."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        x = dataclasses.asdict(x)
    if isinstance(x, dict):
        return {str(k): _plain(v, f"{path}.{k}" if path else str(k), reasons) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v, f"{path}[{i}]", reasons) for i, v in enumerate(x)]
    if type(x).__module__ == "numpy":
        return _plain(x.tolist(), path, reasons)  # arrays and numpy scalars
    if isinstance(x, bool) or x is None or isinstance(x, (int, str)):
        return x
    if isinstance(x, float):
        if math.isfinite(x):
            return x
        reasons[path] = f"not a finite number ({x!r})"
        return None
    return str(x)
