"""Figures for docs/ and for papers (matplotlib, non-interactive backend).

Every function takes the output path, draws with the Agg backend (no display
needed) and returns the path.  The numbers come from the toolkit's verified
routines; the drawing is the only thing done in double precision.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["plot_ms_sign_map"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_ms_sign_map(path: str | Path, ps=(0.05, 0.25, 0.5), n_s: int = 60) -> Path:
    """Map of the sign of ``M_s(mu, p)`` for ``1 < s < 2`` (Sec. IV B).

    Draws, for each ``p``, the impact ``mu*(s)`` where ``M_s`` changes sign
    (:func:`~cascade_theory.symbolic.ms_sign_change_mu`): ``M_s > 0`` below the
    curve (grazing impacts), ``M_s < 0`` above (head-on).  The ``mu`` axis is
    logarithmic because the positive region shrinks like ``c^(2/(2-s))``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = plot_ms_sign_map(pathlib.Path(tempfile.mkdtemp()) / "m.png", ps=(0.5,), n_s=5)
    >>> out.stat().st_size > 0
    True
    """
    from .symbolic import ms_sign_change_mu

    plt = _pyplot()
    path = Path(path)
    s_grid = np.linspace(1.02, 1.95, n_s)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for p in ps:
        mu_star = [ms_sign_change_mu(float(s), float(p)) for s in s_grid]
        ax.semilogy(s_grid, mu_star, label=f"p = {p:g} (r = {1 - 2 * p:g})")
    ax.set_xlabel("s")
    ax.set_ylabel(r"$\mu^*$: sign change of $M_s$")
    ax.set_title(r"$M_s = \alpha^s + \beta^s - 1$: $> 0$ below each curve, $< 0$ above")
    ax.legend(frameon=False)
    fig.tight_layout()
    tmp = path.with_suffix(".tmp" + path.suffix)
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)
    return path
