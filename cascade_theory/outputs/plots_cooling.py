"""Figures of the cooling cut-off ``phi_d`` in d = 1, 2, 3 (docs/cooling.md, Sec. 4).

Each function draws one figure of ``docs/figures/phi-d-*.png`` from the verified
solutions of :func:`~cascade_theory.cooling.cutoff_d.solve_cutoff_d` and returns the
path (registered in :data:`cascade_theory.outputs.plots.FIGURES`, so
``cascade-theory plot phi-d-small-x --out F.png`` draws it).  The drawing is
done in double precision; the solutions are verified before use.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..cooling import cutoff_d as cd
from ..core.figure_io import pyplot, save
from ..core.params import exact

__all__ = [
    "plot_phi_d_large_x",
    "plot_phi_d_prefactor",
    "plot_phi_d_small_x",
    "plot_phi_d_vs_phi1",
]

_COLOUR = {1: "k", 2: "C0", 3: "C3"}


def _figure(figsize: tuple[float, float], ncols: int = 1):
    fig, axes = pyplot().subplots(1, ncols, figsize=figsize, squeeze=False)
    return fig, list(axes[0])


def plot_phi_d_vs_phi1(path: str | Path, lams=("1", "1/2"), ds=(1, 2, 3), n_x: int = 121) -> Path:
    """``phi_d(x)`` for ``d = 1, 2, 3`` at ``r = 0``, one panel per ``lam``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = plot_phi_d_vs_phi1(pathlib.Path(tempfile.mkdtemp()) / "f.png", lams=("1",), n_x=4)
    >>> out.stat().st_size > 0
    True
    """
    fig, axes = _figure((4.5 * len(lams), 3.6), len(lams))
    for ax, lam in zip(axes, lams, strict=True):
        xs = np.linspace(0.0, 6.0 / float(exact(lam, "lam")), n_x)
        for d in ds:
            sol = cd.solve_cutoff_d(lam, d, 0)
            ax.plot(
                xs, [1.0 if x == 0 else float(sol.phi(x)) for x in xs], _COLOUR[d], label=f"d = {d}"
            )
        ax.set_xlabel("x = v / V")
        ax.set_ylabel("phi_d(x)")
        ax.set_title(f"lam = {lam}, r = 0")
        ax.legend()
    return save(fig, path)


def _small_x_curve(lam, d, n_y: int):
    """(x, local power of 1 - phi_d in x) over the omega panels (2D, 3D) or x < 1/2 (1D)."""
    sol = cd.solve_cutoff_d(lam, d, 0)
    S = sol.grid.S
    lf = float(sol.lam)
    if d == 1:  # log-normal deficit: where omega is resolved relative to itself
        xs = np.exp(np.linspace(math.log(1e-4), math.log(0.5), n_y))
        xs = xs[xs**lf > 1.5 * S.y_min]
    else:
        xs = np.exp(np.linspace(math.log(1.2 * S.y_min), math.log(S.y_cut), n_y)) ** (1 / lf)
    return xs, [cd.log_slope(sol.omega, x**lf) * lf for x in xs]  # d/d ln x = lam d/d ln y


def plot_phi_d_small_x(path: str | Path, lams=("1", "1/2"), ds=(2, 3), n_y: int = 60) -> Path:
    """The local power ``d ln(1 - phi_d) / d ln x`` at small ``x``, dotted: ``s + 1 + 2 lam``.

    In 2D and 3D it is flat at :func:`~cascade_theory.cooling.cutoff_d.small_x_power`;
    in 1D (black) it grows without bound (the log-normal deficit).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "f.png"
    >>> plot_phi_d_small_x(p, lams=("1",), ds=(3,), n_y=4).stat().st_size > 0
    True
    """
    fig, axes = _figure((4.5 * len(lams), 3.6), len(lams))
    for ax, lam in zip(axes, lams, strict=True):
        for d in ds:
            ax.semilogx(*_small_x_curve(lam, d, n_y), _COLOUR[d], label=f"d = {d}")
            ax.axhline(cd.small_x_power(lam, d, 0), color=_COLOUR[d], ls=":", lw=1)
        ax.semilogx(*_small_x_curve(lam, 1, n_y), "k", label="d = 1 (log-normal)")
        ax.set_ylim(0, 3 * max(cd.small_x_power(lam, d, 0) for d in ds))
        ax.set_xlabel("x")
        ax.set_ylabel("d ln(1 - phi) / d ln x")
        ax.set_title(f"lam = {lam}, r = 0; dotted: s + 1 + 2 lam")
        ax.legend(fontsize=8)
    return save(fig, path)


def plot_phi_d_large_x(
    path: str | Path, lams=("1", "1/2", "1/4"), ds=(2, 3), n_y: int = 50
) -> Path:
    """``L(y) y^nu`` against ``y^-nu`` (:func:`~cascade_theory.cooling.cutoff_d.tail_rate_profile`).

    ``L = (ln psi e^(K y))'``, ``y = x^lam``; the dots at ``y^-nu = 0`` are the
    derived ``a`` (:func:`~cascade_theory.cooling.cutoff_d.tail_power`), ``r = 0``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "f.png"
    >>> plot_phi_d_large_x(p, lams=("1",), ds=(3,), n_y=4).stat().st_size > 0
    True
    """
    fig, axes = _figure((4.5 * len(ds), 3.6), len(ds))
    for ax, d in zip(axes, ds, strict=True):
        for k, lam in enumerate(lams):
            sol = cd.solve_cutoff_d(lam, d, 0)
            S = sol.grid.S
            ys = np.exp(np.linspace(math.log(S.y_max / 200), math.log(S.y_max / 1.5), n_y))
            ax.plot(ys**-S.nu, cd.tail_rate_profile(sol, ys), f"C{k}", label=f"lam = {lam}")
            ax.plot([0], [cd.tail_power(lam, d, 0)], "o", color=f"C{k}")
        ax.set_xlim(left=0)
        ax.set_xlabel("y^-nu,  y = x^lam")
        ax.set_ylabel("y^nu d/dy ln[phi e^((2x)^lam)]")
        ax.set_title(f"d = {d}, r = 0; dots: derived a")
        ax.legend(fontsize=8)
    return save(fig, path)


def plot_phi_d_prefactor(path: str | Path, ds=(1, 2, 3), n_x: int = 80) -> Path:
    """``phi_d(x) e^(2x)`` on log-log axes, ``lam = 1``, ``r = 0``: flat in 1D, ``x^a`` in 2D, 3D.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "f.png"
    >>> plot_phi_d_prefactor(p, ds=(3,), n_x=4).stat().st_size > 0
    True
    """
    fig, (ax,) = _figure((5, 3.6))
    for d in ds:
        sol = cd.solve_cutoff_d(1, d, 0)
        xs = np.exp(np.linspace(math.log(0.5), math.log(sol.x_max / 1.3), n_x))
        a = cd.tail_power(1, d, 0)
        values = [float(sol.psi(x) * np.exp(2 * x)) for x in xs]
        ax.loglog(xs, values, _COLOUR[d], label=f"d = {d} (a = {a:.4g})")
    ax.set_xlabel("x")
    ax.set_ylabel("phi_d(x) e^(2x)")
    ax.set_title("lam = 1, r = 0: x^a prefactor in d > 1")
    ax.legend(fontsize=8)
    return save(fig, path)
