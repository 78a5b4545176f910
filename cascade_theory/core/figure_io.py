"""Where figures are drawn and how they are written: the Agg backend, one atomic save.

The figure modules (:mod:`~cascade_theory.outputs.plots`,
:mod:`~cascade_theory.outputs.plots_cooling`, the simulation reports of
:mod:`cascade_theory.sim`) draw through :func:`pyplot` or :func:`figure` and write
through :func:`save`; :mod:`cascade_theory.outputs.plots` re-exports all three.  It
lives in the core because the simulation reports draw too, and the simulations
stand below the outputs.
"""

from __future__ import annotations

from pathlib import Path

from .atomic import atomic_path

__all__ = ["FORMATS", "figure", "pyplot", "save"]


def pyplot():
    """``matplotlib.pyplot`` on the non-interactive Agg backend (no display needed).

    Examples
    --------
    >>> pyplot().get_backend().lower()
    'agg'
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


FORMATS = (".png", ".pdf", ".svg")
"""The file types a figure is written as (chosen by the path's suffix)."""


def figure(figsize: tuple[float, float], *, nrows: int = 1, ncols: int = 1):
    """A new figure and its axes on the Agg backend: ``fig, ax = figure((5.5, 4))``.

    Examples
    --------
    >>> fig, (a, b) = figure((6, 3), ncols=2)
    >>> save(fig, __import__("tempfile").mkdtemp() + "/f.svg").suffix
    '.svg'
    """
    return pyplot().subplots(nrows, ncols, figsize=figsize)


def save(fig, path: str | Path) -> Path:
    """Lay out ``fig``, write it to ``path`` atomically (temporary file, then rename), close it.

    The format follows the suffix (``.png``, ``.pdf``, ``.svg``); missing folders are created.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> fig, ax = pyplot().subplots()
    >>> save(fig, pathlib.Path(tempfile.mkdtemp()) / "f.png").suffix
    '.png'
    """
    plt = pyplot()
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120, format=Path(path).suffix.lstrip(".") or None)
    finally:
        plt.close(fig)
    return Path(path)
