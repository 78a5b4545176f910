"""The interactive bounds explorer: sigma inside its band, and the M_s that puts it there.

``cascade-theory explore`` opens a window with sliders for ``d`` (1 to 10),
``lam`` (0 to 1) and ``r`` (0 to 0.999).  The left panel shows sigma(r) for the
current ``d`` and ``lam`` inside the band ``d + 1 + lam <= sigma <= d + 2 + lam``,
the quasi-elastic asymptote ``d + 2 + lam - kappa (1 - r)`` and the current
point; the right panel shows ``M_s(mu)`` for ``s = sigma - d - lam``: its
angular average weighted by ``mu^(lam/2)`` vanishes (Eq. (root)), which is
why sigma sits where it does.  The readout prints sigma to 12 digits from
:func:`~cascade_theory.driven.exponent.sigma`.

The curve is recomputed in double precision (vectorised bisection on
Eq. (main) with scipy's ``hyp2f1``), which keeps an update to a few
milliseconds; ``Explorer.last_update_seconds`` records it.
"""

from __future__ import annotations

import time
from fractions import Fraction
from pathlib import Path

import mpmath
import numpy as np

from ..core.params import ParameterError, Params

__all__ = [
    "D_RANGE",
    "LAM_RANGE",
    "LOG_MASS_RANGE",
    "R_RANGE",
    "X1_RANGE",
    "Explorer",
    "MixtureExplorer",
    "MixturePanels",
    "Panels",
    "check_value",
    "mixture_model",
    "sigma_fast",
]

D_RANGE = (1.0, 10.0)
LAM_RANGE = (0.0, 1.0)
R_RANGE = (0.0, 0.999)
LOG_MASS_RANGE = (-2.0, 2.0)  # log10 of the mass ratio m2/m1
X1_RANGE = (0.01, 0.99)  # number fraction of species 1


def sigma_fast(d: float, lam: float, r) -> np.ndarray:
    """sigma(d, lam, r) in double precision for an array of r (bisection on Eq. (main)).

    Accurate to about 1e-12 away from the hard corners (``d -> 1`` with ``r -> 1``);
    for display only: published numbers come from :func:`~cascade_theory.driven.exponent.sigma`.

    Examples
    --------
    >>> print(f"{sigma_fast(3.0, 1.0, [0.0])[0]:.10f}")  # angular quadrature: 5.23365261443688
    5.2336526144
    """
    from scipy.special import gammaln, hyp2f1

    r = np.asarray(r, dtype=float)
    if d == 1.0:
        return np.full_like(r, 2.0 + lam)  # Eq. (sigma-1d)
    p = (1 - r) / 2
    q = 1 - p
    b, c = (lam + 1) / 2, (d + lam) / 2
    z = 1 - p * p

    def G(s):  # Eq. (main) as q^s R(s) + 2F1 - 1 (see exponent.py)
        logR = gammaln((lam + s + 1) / 2) + gammaln(c) - gammaln((lam + s + d) / 2) - gammaln(b)
        return q**s * np.exp(logR) + hyp2f1(-s / 2, b, c, z) - 1

    lo, hi = np.ones_like(r), np.full_like(r, 2.0)
    for _ in range(52):  # G > 0 at s = 1, < 0 at s = 2, one root between (Sec. V)
        mid = (lo + hi) / 2
        positive = G(mid) > 0
        lo, hi = np.where(positive, mid, lo), np.where(positive, hi, mid)
    return d + lam + (lo + hi) / 2


class Panels:
    """The two panels both explorers draw: sigma(r) in its band, and M_s(mu).

    The matplotlib window (:class:`Explorer`) and the notebook explorer
    (:mod:`cascade_theory.outputs.explore_widgets`) share this drawing code; only the
    sliders differ.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure to draw on (the panels and a readout line are added).
    bottom : float
        Figure fraction below the panels (room for matplotlib sliders).
    n_r : int
        Points of the sigma(r) curve.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> panels = Panels(Figure())
    >>> print(mpmath.nstr(panels.draw(3.0, 1.0, 0.0), 11))  # angular quadrature: 5.23365261443688
    5.2336526144
    """

    def __init__(self, figure, *, bottom: float = 0.32, n_r: int = 80):
        fig = self.figure = figure
        height = 0.92 - bottom
        self.ax_sigma = fig.add_axes((0.06, bottom, 0.42, height))
        self.ax_ms = fig.add_axes((0.56, bottom, 0.40, height))
        self.rs = np.linspace(0.0, R_RANGE[1], n_r)
        (self.curve,) = self.ax_sigma.plot([], [], color="C0", label="sigma(r)")
        (self.asymptote,) = self.ax_sigma.plot(
            [], [], "--", color="C1", label="d + 2 + lam - kappa (1 - r)"
        )
        (self.point,) = self.ax_sigma.plot([], [], "o", color="k")
        self.band = None
        self.ax_sigma.set_xlabel("r")
        self.ax_sigma.set_ylabel("sigma")
        self.ax_sigma.set_xlim(0, 1)
        self.ax_sigma.legend(loc="upper left", frameon=False, fontsize=8)
        (self.ms_line,) = self.ax_ms.plot([], [], color="C3")
        self.ax_ms.axhline(0, color="0.5", lw=0.8)
        self.ax_ms.set_xlabel("mu = cos^2(theta)")
        self.ax_ms.set_xlim(0, 1)
        self.readout = fig.text(0.06, 0.01, "", family="monospace", fontsize=10)
        self.current_sigma = None

    def draw(self, d: float, lam: float, r: float) -> mpmath.mpf:
        """Recompute every artist for ``(d, lam, r)``; returns sigma to 12 digits."""
        from ..driven.exponent import quasi_elastic_kappa, sigma

        curve = sigma_fast(d, lam, self.rs)
        self.curve.set_data(self.rs, curve)
        if self.band is not None:
            self.band.remove()
        self.band = self.ax_sigma.axhspan(d + 1 + lam, d + 2 + lam, color="C0", alpha=0.1)
        if d > 1:
            kappa = float(quasi_elastic_kappa(Fraction(d), Fraction(lam), digits=15))
            self.asymptote.set_data(self.rs, d + 2 + lam - kappa * (1 - self.rs))
        else:
            self.asymptote.set_data([], [])
        P = Params(Fraction(d), Fraction(lam), Fraction(r))
        self.current_sigma = sigma(P, None, None, digits=12)
        value = float(self.current_sigma)
        self.point.set_data([r], [value])
        self.ax_sigma.set_ylim(d + lam + 0.9, d + lam + 2.1)
        self._draw_ms(value - d - lam, r)
        self.readout.set_text(
            f"sigma(d={d:.4g}, lam={lam:.4g}, r={r:.4g}) = "
            f"{mpmath.nstr(self.current_sigma, 12, strip_zeros=False)}    "
            f"bounds {d + 1 + lam:.4g} <= sigma <= {d + 2 + lam:.4g}"
        )
        return self.current_sigma

    def _draw_ms(self, s: float, r: float) -> None:
        from ..collision import alpha_np, beta_np

        mu = np.linspace(0, 1, 401)
        p = (1 - r) / 2
        ms = alpha_np(mu, p) ** s + beta_np(mu, p) ** s - 1  # M_s of Eq. (root)
        self.ms_line.set_data(mu, ms)
        span = max(float(np.max(np.abs(ms))), 1e-6)
        self.ax_ms.set_ylim(-1.1 * span, 1.1 * span)
        self.ax_ms.set_title(f"M_s(mu), s = sigma - d - lam = {s:.6f}", fontsize=10)


def check_value(value, name: str, allowed: tuple[float, float]) -> float:
    """A slider value as a float inside ``allowed``, or :class:`ParameterError`.

    Examples
    --------
    >>> check_value("1/2", "lam", LAM_RANGE)
    0.5
    """
    from ..core.params import exact

    x = float(exact(value, name))
    if not allowed[0] <= x <= allowed[1]:
        raise ParameterError(name, value, f"{allowed[0]:g} <= {name} <= {allowed[1]:g}")
    return x


class _SliderWindow:
    """What both explorers share: sliders driving ``panels.draw``, saving, showing."""

    figure: object
    panels: object
    sliders: dict

    def _connect(self) -> None:
        self.last_update_seconds = 0.0
        for slider in self.sliders.values():
            slider.on_changed(self.update)
        self.update()

    def __getattr__(self, name: str):
        if name == "panels":  # not yet set: during construction
            raise AttributeError(name)
        return getattr(self.panels, name)

    def update(self, _=None) -> None:
        """Recompute every artist from the sliders."""
        start = time.perf_counter()
        self.panels.draw(*self.values)
        self.last_update_seconds = time.perf_counter() - start
        self.figure.canvas.draw_idle()

    def save(self, path: str | Path) -> Path:
        """Render the figure to a file (PNG, PDF or SVG by extension), atomically."""
        from ..core.atomic import atomic_path

        path = Path(path)
        with atomic_path(path) as tmp:
            self.figure.savefig(tmp, dpi=110, format=path.suffix.lstrip(".") or None)
        return path

    def show(self) -> None:  # pragma: no cover - needs a display
        """Open the window (blocks until it is closed)."""
        import matplotlib.pyplot as plt

        plt.show()


class Explorer(_SliderWindow):
    """The explorer's figure, sliders and state (see the module docstring).

    The panels' artists (``curve``, ``asymptote``, ``point``, ``band``,
    ``ms_line``, ``readout``, ``current_sigma`` ...) are those of its
    :class:`Panels`, reachable as attributes of the explorer.

    Parameters
    ----------
    d, lam, r : number or str
        Initial values (within the slider ranges).
    interactive : bool
        ``True`` draws with pyplot (a window); ``False`` on an off-screen Agg canvas.

    Examples
    --------
    >>> ex = Explorer(3, 1, 0.5)
    >>> ex.set(r=0.0)
    >>> ex.readout.get_text().split(" = ")[1][:12]  # angular quadrature: 5.23365261443688
    '5.2336526144'
    """

    def __init__(self, d=3, lam=1, r=0.5, *, interactive: bool = False, n_r: int = 80):
        d0, lam0, r0 = (
            check_value(d, "d", D_RANGE),
            check_value(lam, "lam", LAM_RANGE),
            check_value(r, "r", R_RANGE),
        )
        self.figure = _figure(interactive, (11, 5.5))
        from matplotlib.widgets import Slider

        fig = self.figure
        self.panels = Panels(fig, n_r=n_r)
        self.sliders = {
            "d": Slider(fig.add_axes((0.12, 0.17, 0.76, 0.03)), "d", *D_RANGE, valinit=d0),
            "lam": Slider(fig.add_axes((0.12, 0.12, 0.76, 0.03)), "lam", *LAM_RANGE, valinit=lam0),
            "r": Slider(fig.add_axes((0.12, 0.07, 0.76, 0.03)), "r", *R_RANGE, valinit=r0),
        }
        self._connect()

    @property
    def values(self) -> tuple[float, float, float]:
        """The current ``(d, lam, r)``."""
        return tuple(float(self.sliders[k].val) for k in ("d", "lam", "r"))

    def set(self, d=None, lam=None, r=None) -> None:
        """Move sliders programmatically (each move triggers an update, as a drag would)."""
        for name, value in (("d", d), ("lam", lam), ("r", r)):
            if value is not None:
                allowed = {"d": D_RANGE, "lam": LAM_RANGE, "r": R_RANGE}[name]
                self.sliders[name].set_val(check_value(value, name, allowed))


# -- the model view: a binary mixture (issue 14) ----------------------------------------------
def mixture_model(d: float, lam: float, r: float, mass_ratio: float, x1: float):
    """The binary :class:`~cascade_theory.collision.species.SpeciesMixture` of slider values.

    Species 1 has mass 1 and number fraction ``x1``, species 2 mass ``mass_ratio``;
    the floats are made exact (``x1`` to 1/10000, so that the fractions sum to 1).

    Examples
    --------
    >>> mixture_model(3.0, 1.0, 0.5, 10.0, 0.3).as_dict()["fractions"]
    ['3/10', '7/10']
    """
    from ..collision.species import SpeciesMixture

    def exact(x: float, den: int) -> Fraction:
        return Fraction(x).limit_denominator(den)

    x = exact(x1, 10000)
    return SpeciesMixture(
        exact(d, 10**6),
        exact(lam, 10**6),
        exact(r, 10**6),
        [1, exact(mass_ratio, 10**6)],
        [x, 1 - x],
    )


class MixturePanels:
    """sigma of a binary mixture against the mass ratio and against the composition.

    Left: sigma against ``m2/m1`` (log scale) at the current composition; right:
    sigma against ``x1`` at the current mass ratio; both inside the band
    ``d + 1 + lam <= sigma <= d + 2 + lam`` with the paper's value (equal masses,
    Eq. (main)) dashed; each panel has a legend naming its curve, point, band and
    line.  Values come from :func:`~cascade_theory.driven.exponent.sigma` at 10
    digits (a few milliseconds each).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> panels = MixturePanels(Figure(), n=5)
    >>> print(mpmath.nstr(panels.draw(3.0, 1.0, 0.5, 1.0, 0.5), 10))  # equal masses: Eq. (main)
    5.437695108
    """

    def __init__(self, figure, *, bottom: float = 0.36, n: int = 25):
        fig = self.figure = figure
        height = 0.90 - bottom
        self.ax_mass = fig.add_axes((0.07, bottom, 0.40, height))
        self.ax_x1 = fig.add_axes((0.57, bottom, 0.39, height))
        self.log_masses = np.linspace(*LOG_MASS_RANGE, n)
        self.x1s = np.linspace(*X1_RANGE, n)
        (self.mass_curve,) = self.ax_mass.plot([], [], color="C0", label="mixture")
        (self.x1_curve,) = self.ax_x1.plot([], [], color="C2", label="mixture")
        (self.mass_point,) = self.ax_mass.plot([], [], "o", color="k", label="current point")
        (self.x1_point,) = self.ax_x1.plot([], [], "o", color="k", label="current point")
        self.paper_lines: list = []
        self.bands: list = []
        self.ax_mass.set_xscale("log")
        self.ax_mass.set_xlabel("mass ratio m2/m1")
        self.ax_mass.set_ylabel("sigma")
        self.ax_x1.set_xlabel("number fraction x1 of species 1 (mass 1)")
        self.readout = fig.text(0.07, 0.01, "", family="monospace", fontsize=10)
        self.current_sigma = None

    def _sigma(self, *values: float) -> float:
        from ..driven.exponent import sigma

        return float(sigma(mixture_model(*values), digits=10))

    def draw(self, d: float, lam: float, r: float, mass_ratio: float, x1: float) -> mpmath.mpf:
        """Recompute both curves for the slider values; returns sigma (12 digits)."""
        from ..driven.exponent import sigma

        masses = 10.0**self.log_masses
        self.mass_curve.set_data(masses, [self._sigma(d, lam, r, m, x1) for m in masses])
        self.x1_curve.set_data(self.x1s, [self._sigma(d, lam, r, mass_ratio, x) for x in self.x1s])
        for artist in self.bands + self.paper_lines:
            artist.remove()
        paper = float(sigma(Params(*(Fraction(v).limit_denominator(10**6) for v in (d, lam, r)))))
        band = "band d + 1 + lam <= sigma <= d + 2 + lam"
        self.bands = [
            ax.axhspan(d + 1 + lam, d + 2 + lam, color="C0", alpha=0.1, label=band)
            for ax in self.axes
        ]
        self.paper_lines = [
            ax.axhline(paper, ls="--", color="C1", lw=1, label="equal masses: Eq. (main)")
            for ax in self.axes
        ]
        self.mass_curve.set_label(f"mixture at x1 = {x1:.3g}")
        self.x1_curve.set_label(f"mixture at m2/m1 = {mass_ratio:.3g}")
        for ax in self.axes:  # redrawn with the new band, line and labels
            ax.legend(loc="best", fontsize=7, frameon=False)
        self.current_sigma = sigma(mixture_model(d, lam, r, mass_ratio, x1), digits=12)
        value = float(self.current_sigma)
        self.mass_point.set_data([mass_ratio], [value])
        self.x1_point.set_data([x1], [value])
        self.ax_mass.set_xlim(masses[0], masses[-1])
        self.ax_x1.set_xlim(0, 1)
        ys = np.concatenate([self.mass_curve.get_data()[1], self.x1_curve.get_data()[1]])
        lo, hi = min(float(ys.min()), paper), max(float(ys.max()), paper)
        margin = max(0.2 * (hi - lo), 0.01)  # zoomed on the curves: the band is 1 wide
        for ax in self.axes:
            ax.set_ylim(lo - margin, hi + margin)
        self.readout.set_text(
            f"binary mixture d={d:.4g}, lam={lam:.4g}, r={r:.4g}, m2/m1={mass_ratio:.4g}, "
            f"x1={x1:.4g}: sigma = {mpmath.nstr(self.current_sigma, 12, strip_zeros=False)}"
            f"   (equal masses: {paper:.10g})"
        )
        return self.current_sigma

    @property
    def axes(self) -> tuple:
        """The two panels."""
        return (self.ax_mass, self.ax_x1)


class MixtureExplorer(_SliderWindow):
    """The model view: sliders for d, lam, r, the mass ratio and the composition.

    Parameters
    ----------
    d, lam, r : number or str
        As for :class:`Explorer`.
    mass_ratio : number
        ``m2/m1`` between 0.01 and 100 (the slider is logarithmic).
    x1 : number
        Number fraction of species 1, 0.01 to 0.99.
    interactive : bool
        ``True`` draws with pyplot (a window); ``False`` on an off-screen Agg canvas.

    Examples
    --------
    >>> ex = MixtureExplorer(3, 1, 0.5, mass_ratio=1, x1=0.5, n=3)
    >>> ex.readout.get_text().split("sigma = ")[1][:11]  # equal masses: Eq. (main), 5.43769510816
    '5.437695108'
    """

    def __init__(self, d=3, lam=1, r=0.5, *, mass_ratio=10, x1=0.5, interactive=False, n=25):
        import math

        start = {
            "d": check_value(d, "d", D_RANGE),
            "lam": check_value(lam, "lam", LAM_RANGE),
            "r": check_value(r, "r", R_RANGE),
            "log10 m2/m1": math.log10(check_value(mass_ratio, "mass_ratio", (0.01, 100.0))),
            "x1": check_value(x1, "x1", X1_RANGE),
        }
        self.figure = _figure(interactive, (11, 6))
        from matplotlib.widgets import Slider

        fig = self.figure
        self.panels = MixturePanels(fig, n=n)
        ranges = {"d": D_RANGE, "lam": LAM_RANGE, "r": R_RANGE}
        ranges |= {"log10 m2/m1": LOG_MASS_RANGE, "x1": X1_RANGE}
        self.sliders = {
            name: Slider(fig.add_axes((0.15, 0.25 - 0.045 * i, 0.72, 0.03)), name, *ranges[name],
                         valinit=start[name])
            for i, name in enumerate(ranges)
        }  # fmt: skip
        self._connect()

    @property
    def values(self) -> tuple[float, float, float, float, float]:
        """The current ``(d, lam, r, mass_ratio, x1)``."""
        v = {k: float(s.val) for k, s in self.sliders.items()}
        return (v["d"], v["lam"], v["r"], 10.0 ** v["log10 m2/m1"], v["x1"])

    def set(self, **values) -> None:
        """Move sliders (``d``, ``lam``, ``r``, ``mass_ratio``, ``x1``); each move updates."""
        import math

        allowed = {"d": D_RANGE, "lam": LAM_RANGE, "r": R_RANGE, "x1": X1_RANGE}
        for name, value in values.items():
            if name == "mass_ratio":
                x = check_value(value, "mass_ratio", (0.01, 100.0))
                self.sliders["log10 m2/m1"].set_val(math.log10(x))
            elif name in allowed:
                self.sliders[name].set_val(check_value(value, name, allowed[name]))
            else:
                raise ParameterError(name, value, "one of d, lam, r, mass_ratio, x1")


def _figure(interactive: bool, size: tuple[float, float]):
    """A pyplot figure (a window) or an off-screen Agg figure."""
    if interactive:
        import matplotlib.pyplot as plt

        return plt.figure(figsize=size)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=size)
    FigureCanvasAgg(figure)
    return figure
