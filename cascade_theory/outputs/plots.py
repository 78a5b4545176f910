"""Figures for docs/ and for papers (matplotlib, non-interactive backend).

Every function takes the output path, draws with the Agg backend (no display
needed) and returns the path.  The numbers come from the toolkit's verified
routines; the drawing is the only thing done in double precision.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..core.figure_io import FORMATS, figure, pyplot, save
from .plots_cooling import (
    plot_phi_d_large_x,
    plot_phi_d_prefactor,
    plot_phi_d_small_x,
    plot_phi_d_vs_phi1,
)

__all__ = [
    "FIGURES",
    "FORMATS",
    "figure",
    "plot_hcs",
    "plot_lognormal",
    "plot_ms_sign_map",
    "plot_phi",
    "plot_sigma_vs_r",
    "pyplot",
    "save",
]


def plot_ms_sign_map(path: str | Path, ps=(0.05, 0.25, 0.5), n_s: int = 60) -> Path:
    """Map of the sign of ``M_s(mu, p)`` for ``1 < s < 2`` (Sec. IV B).

    Draws, for each ``p``, the impact ``mu*(s)`` where ``M_s`` changes sign
    (:func:`~cascade_theory.driven.symbolic.ms_sign_change_mu`): ``M_s > 0`` below the
    curve (grazing impacts), ``M_s < 0`` above (head-on).  The ``mu`` axis is
    logarithmic because the positive region shrinks like ``c^(2/(2-s))``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = plot_ms_sign_map(pathlib.Path(tempfile.mkdtemp()) / "m.png", ps=(0.5,), n_s=5)
    >>> out.stat().st_size > 0
    True
    """
    from ..driven.symbolic import ms_sign_change_mu

    path = Path(path)
    s_grid = np.linspace(1.02, 1.95, n_s)
    fig, ax = figure((5.5, 4))
    for p in ps:
        mu_star = [ms_sign_change_mu(float(s), float(p)) for s in s_grid]
        ax.semilogy(s_grid, mu_star, label=f"p = {p:g} (r = {1 - 2 * p:g})")
    ax.set_xlabel("s")
    ax.set_ylabel(r"$\mu^*$: sign change of $M_s$")
    ax.set_title(r"$M_s = \alpha^s + \beta^s - 1$: $> 0$ below each curve, $< 0$ above")
    ax.legend(frameon=False)
    return save(fig, path)


def plot_phi(path: str | Path, lams=("1/2", "1"), n_x: int = 120) -> Path:
    """The scaling function ``phi(x)`` for ``lam = 1/2`` (dashed) and ``lam = 1`` (solid).

    The paper's Fig. (phix); values from :func:`~cascade_theory.cooling.cutoff.phi` at 10 digits.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = plot_phi(pathlib.Path(tempfile.mkdtemp()) / "phi.png", n_x=8)
    >>> out.stat().st_size > 0
    True
    """
    from ..cooling.cutoff import phi

    path = Path(path)
    xs = np.linspace(0, 8, n_x)
    fig, ax = figure((5.5, 4))
    for lam, style in zip(lams, ("--", "-"), strict=False):
        ys = [float(phi(float(x), lam, digits=10)) for x in xs]
        ax.plot(xs, ys, style, color="k", label=f"lam = {lam}")
    ax.set_xlabel("x")
    ax.set_ylabel(r"$\phi(x)$")
    ax.legend(frameon=False)
    return save(fig, path)


def plot_lognormal(path: str | Path, ks=(5, 10, 20, 30, 40, 60, 80, 100, 140, 200)) -> Path:
    """``-ln(1 - phi)`` against ``(ln 1/x)^2`` for ``lam = 1``, with the two asymptotes.

    Exact values (:func:`~cascade_theory.cooling.cutoff.one_minus_phi`, 8 digits) down to
    ``x = 2^-200``; the lines are ``C w^2`` (``C = (2 ln 2)^-1``, derived) and the
    paper's ``(C/4) w^2``; the saddle-point form is dotted.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = plot_lognormal(pathlib.Path(tempfile.mkdtemp()) / "ln.png", ks=(5, 10))
    >>> out.stat().st_size > 0
    True
    """
    import mpmath

    from ..cooling.asymptotics import one_minus_phi_saddle
    from ..cooling.cutoff import one_minus_phi

    path = Path(path)
    C = 1 / (2 * np.log(2))
    w = np.array([k * np.log(2) for k in ks])
    exact = [float(-mpmath.log(one_minus_phi(f"2^-{k}", 1, digits=8))) for k in ks]
    saddle = [float(-mpmath.log(one_minus_phi_saddle(f"2^-{k}", 1))) for k in ks]
    fig, ax = figure((5.5, 4))
    ax.loglog(w**2, exact, "o", color="k", label=r"$-\ln(1-\phi)$, exact")
    ax.loglog(w**2, saddle, ":", color="C2", label="saddle point")
    ax.loglog(w**2, C * w**2, "-", color="C0", label=r"$C w^2$, $C = (2\ln 2)^{-1}$")
    ax.loglog(w**2, C / 4 * w**2, "--", color="C3", label=r"$(C/4) w^2$ (paper)")
    ax.set_xlabel(r"$w^2 = (\ln 1/x)^2$")
    ax.set_ylabel(r"$-\ln(1 - \phi(x))$")
    ax.legend(frameon=False)
    return save(fig, path)


def plot_sigma_vs_r(path: str | Path, n_r: int = 60, ds=(3, 2), lams=(1, 0)) -> Path:
    """Sigma against r for each ``(d, lam)`` (default the paper's Fig. sigma: d = 2, 3; lam = 0, 1).

    Each curve sits in its band ``d + 1 + lam <= sigma <= d + 2 + lam`` (shaded);
    values from :func:`~cascade_theory.driven.exponent.sigma` at 15 digits.  ``ds`` and
    ``lams`` are lists of exact numbers (strings are decimals).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = plot_sigma_vs_r(pathlib.Path(tempfile.mkdtemp()) / "s.pdf", n_r=4)
    >>> out.stat().st_size > 0
    True
    >>> out = plot_sigma_vs_r(pathlib.Path(tempfile.mkdtemp()) / "s.svg", 3, ["1.5"], ["0.5"])
    >>> out.suffix
    '.svg'
    """
    from fractions import Fraction

    from ..core.params import Params
    from ..driven.exponent import sigma

    path = Path(path)
    rs = [Fraction(k, n_r) * Fraction(99, 100) for k in range(n_r + 1)]
    points = [Params(d, lam, 0) for d in ds for lam in lams]  # validated before any work
    fig, ax = figure((5.5, 4.2))
    for k, P in enumerate(points):
        color = f"C{k % 10}"
        values = [float(sigma(P.d, P.lam, r, digits=15)) for r in rs]
        x = [float(r) for r in rs]
        ax.axhspan(float(P.d + 1 + P.lam), float(P.d + 2 + P.lam), color=color, alpha=0.08, lw=0)
        name = {1: "hard spheres", 0: "Maxwell molecules"}.get(P.lam, f"lam = {P.lam}")
        ax.plot(x, values, color=color, label=f"d = {P.d}, {name} (lam = {P.lam})")
    ax.set_xlabel("restitution coefficient r")
    ax.set_ylabel(r"$\sigma$")
    ax.set_xlim(0, 1)
    ax.set_title(r"bands: $d + 1 + \lambda \leq \sigma \leq d + 2 + \lambda$", fontsize=10)
    ax.legend(frameon=False, fontsize=8, loc="upper left")
    return save(fig, path)


def plot_hcs(result: dict, path: str | Path) -> Path:
    """The figure of a homogeneous-cooling (``hcs``) result, drawn from its result dict.

    Left: the scaled density ``F(c)`` of the pooled tail (log scale) with each
    window's fit ``exp(-A c^b)`` (the constant from the data at ``c_from``).
    Right: ``a2`` with its 95% interval against the result's theory values
    (exact for Maxwell molecules, first Sonine otherwise).  The Haff law's
    fitted rate or exponent is in the title.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> res = {"engine": "hcs", "scene": {"scene": {"name": "demo"}}, "a2": 0.2,
    ...        "a2_ci": [0.19, 0.21], "a2_exact": 0.207,
    ...        "tail": {"c": [0.5, 1.5, 2.5], "F": [0.2, 0.05, 0.004], "counts": [9, 9, 9],
    ...                 "windows": [{"c_from": 1.0, "A": 1.4, "b": 1.2, "c_to": 2.5}]}}
    >>> plot_hcs(res, pathlib.Path(tempfile.mkdtemp()) / "hcs.svg").suffix
    '.svg'
    """
    path = Path(path)
    fig, (ax, bx) = figure((9.5, 4), ncols=2)
    tail = result.get("tail") or {}
    c, F = np.array(tail.get("c", []), float), np.array(tail.get("F", []), float)
    keep = (np.array(tail.get("counts", []), float) > 0) & (F > 0) if len(F) else []
    if len(F):
        ax.semilogy(c[keep], F[keep], ".", ms=3, color="k", label="simulation F(c)")
    for k, w in enumerate(tail.get("windows", [])):
        if "b" not in w or not len(F):
            continue
        xs = np.linspace(w["c_from"], w["c_to"], 60)
        i = int(np.argmin(np.abs(c - w["c_from"])))  # through the data at c_from
        fit = F[i] * np.exp(-w["A"] * (xs ** w["b"] - c[i] ** w["b"]))
        ax.semilogy(xs, fit, "-", color=f"C{k}",
                    label=f"exp(-A c^b), c >= {w['c_from']:g}: b = {w['b']:.3g}")  # fmt: skip
    ax.set_xlabel("scaled speed c")
    ax.set_ylabel("F(c)")
    ax.legend(frameon=False, fontsize=8)
    refs = [(key, label) for key, label in (
        ("a2_exact", "exact (Maxwell, Santos 2003)"),
        ("a2_sonine_vne", "first Sonine (van Noije-Ernst)"),
        ("a2_sonine_b", "Sonine method B"),
    ) if key in result]  # fmt: skip
    if "a2" in result:
        lo, hi = result["a2_ci"]
        bx.errorbar([0], [result["a2"]], yerr=[[result["a2"] - lo], [hi - result["a2"]]],
                    fmt="o", color="k", capsize=4, label="simulation, 95% CI")  # fmt: skip
        for k, (key, label) in enumerate(refs):
            bx.axhline(result[key], color=f"C{k + 2}", ls="--", label=label)
        bx.legend(frameon=False, fontsize=8, loc="lower right")
    bx.set_xticks([])
    bx.set_ylabel("a2 (fourth-cumulant coefficient)")
    haff = result.get("haff") or {}
    title = result["scene"]["scene"]["name"]
    if "m" in haff:
        title += f": Haff exponent m = {haff['m']:.4g} (theory {haff['m_theory']:.4g})"
    elif "zeta" in haff:
        title += f": Haff rate zeta = {haff['zeta']:.4g}"
    fig.suptitle(title, fontsize=10)
    return save(fig, path)


FIGURES = {
    "sigma-vs-r": (plot_sigma_vs_r, "sigma against r, d = 2, 3, lam = 0, 1 (Fig. sigma)"),
    "ms-sign-map": (plot_ms_sign_map, "where M_s changes sign for 1 < s < 2 (Sec. IV B)"),
    "phi": (plot_phi, "the scaling function phi(x), lam = 1/2 and 1 (Fig. phix)"),
    "lognormal": (plot_lognormal, "-ln(1 - phi) against (ln 1/x)^2 with the asymptotes"),
    "phi-d-vs-phi1": (plot_phi_d_vs_phi1, "phi_d(x) in d = 1, 2, 3, lam = 1 and 1/2 (cooling.md)"),
    "phi-d-small-x": (plot_phi_d_small_x, "local power of 1 - phi_d at small x (cooling.md)"),
    "phi-d-large-x": (plot_phi_d_large_x, "the large-x rate L(y) y^nu against y^-nu (cooling.md)"),
    "phi-d-prefactor": (plot_phi_d_prefactor, "phi_d e^(2x), lam = 1: the x^a prefactor"),
}
