"""The bounds explorer in a notebook: ipywidgets sliders driving the explorer's two panels.

The panels are those of :class:`cascade_theory.outputs.explore.Panels` (the same code
draws the matplotlib window of ``cascade-theory explore``): sigma(r) inside
its band ``d + 1 + lam <= sigma <= d + 2 + lam`` with the quasi-elastic
asymptote, and ``M_s(mu)`` for ``s = sigma - d - lam`` (Eq. (root)).  The
figure is drawn off screen (Agg) and shown as a PNG in an ``ipywidgets.Image``,
so it needs no interactive matplotlib backend and works on a remote kernel.

:meth:`WidgetExplorer.update` does all the work and needs no display; it is
what the sliders call.  ipywidgets is imported only when a
:class:`WidgetExplorer` is made (``pip install ".[notebook]"``).
"""

from __future__ import annotations

import io
import time

import mpmath

from .explore import (
    D_RANGE,
    LAM_RANGE,
    LOG_MASS_RANGE,
    R_RANGE,
    X1_RANGE,
    MixturePanels,
    Panels,
    check_value,
)
from .notebook import require

__all__ = ["MixtureWidgetExplorer", "WidgetExplorer"]


class _WidgetWindow:
    """What both widget explorers share: sliders and an image, redrawn on each change."""

    def _connect(self, widgets) -> None:
        self.image = widgets.Image(format="png")
        self.widget = widgets.VBox([*self.sliders.values(), self.image])
        self.last_update_seconds = 0.0
        self.update()
        for slider in self.sliders.values():
            slider.observe(self.update, names="value")

    def update(self, _change=None) -> bytes:
        """Redraw both panels from the sliders and refresh the image; returns the PNG bytes."""
        start = time.perf_counter()
        self.panels.draw(*self.values)
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=80)
        self.image.value = buffer.getvalue()
        self.last_update_seconds = time.perf_counter() - start
        return self.image.value

    def _ipython_display_(self) -> None:  # pragma: no cover - needs a notebook frontend
        from IPython.display import display

        display(self.widget)


class WidgetExplorer(_WidgetWindow):
    """Sliders for ``d``, ``lam`` and ``r`` above the explorer's panels.

    Parameters
    ----------
    d, lam, r : number or str
        Initial values (within the ranges of :mod:`cascade_theory.outputs.explore`).
    n_r : int
        Points of the sigma(r) curve.

    Attributes
    ----------
    sliders : dict of ipywidgets.FloatSlider
        ``"d"``, ``"lam"``, ``"r"``.
    image : ipywidgets.Image
        The panels as PNG, replaced at each update.
    panels : cascade_theory.outputs.explore.Panels
        The artists (``curve``, ``point``, ``ms_line``, ``readout`` ...).
    widget : ipywidgets.VBox
        What a notebook displays (also through ``_ipython_display_``).

    Examples
    --------
    >>> ex = WidgetExplorer(3, 1, 0.5)
    >>> ex.sliders["r"].value = 0.0  # as a drag would: the observer calls update()
    >>> print(mpmath.nstr(ex.current_sigma, 11))  # angular quadrature: 5.23365261443688
    5.2336526144
    """

    def __init__(self, d=3, lam=1, r=0.5, *, n_r: int = 80):
        start = (
            check_value(d, "d", D_RANGE),
            check_value(lam, "lam", LAM_RANGE),
            check_value(r, "r", R_RANGE),
        )
        widgets = require("ipywidgets")
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.figure = Figure(figsize=(11, 4.6))
        FigureCanvasAgg(self.figure)
        self.panels = Panels(self.figure, bottom=0.16, n_r=n_r)
        self.sliders = {
            name: widgets.FloatSlider(
                value=value,
                min=lo,
                max=hi,
                step=step,
                description=name,
                continuous_update=False,
                readout_format=".4g",
            )
            for name, value, (lo, hi), step in zip(
                ("d", "lam", "r"),
                start,
                (D_RANGE, LAM_RANGE, R_RANGE),
                (0.01, 0.01, 0.001),
                strict=True,
            )
        }
        self._connect(widgets)

    @property
    def values(self) -> tuple[float, float, float]:
        """The current ``(d, lam, r)`` of the sliders."""
        return tuple(float(self.sliders[k].value) for k in ("d", "lam", "r"))

    @property
    def current_sigma(self) -> mpmath.mpf:
        """Sigma at the sliders, 12 digits (:func:`~cascade_theory.driven.exponent.sigma`)."""
        return self.panels.current_sigma


class MixtureWidgetExplorer(_WidgetWindow):
    """The model view in a notebook: d, lam, r, log10(m2/m1) and x1 above a binary mixture's panels.

    The panels are :class:`cascade_theory.outputs.explore.MixturePanels`: sigma against the
    mass ratio and against the composition, inside the proved band.

    Examples
    --------
    >>> ex = MixtureWidgetExplorer(3, 1, 0.5, mass_ratio=1, n=3)
    >>> print(mpmath.nstr(ex.current_sigma, 10))  # equal masses: Eq. (main), 5.437695108
    5.437695108
    >>> ex.sliders["log10 m2/m1"].value = 2.0  # m2/m1 = 100: the observer calls update()
    >>> abs(float(ex.current_sigma) - 5.437695108) > 1e-4
    True
    """

    def __init__(self, d=3, lam=1, r=0.5, *, mass_ratio=10, x1=0.5, n: int = 25):
        import math

        start = (
            check_value(d, "d", D_RANGE),
            check_value(lam, "lam", LAM_RANGE),
            check_value(r, "r", R_RANGE),
            math.log10(check_value(mass_ratio, "mass_ratio", (0.01, 100.0))),
            check_value(x1, "x1", X1_RANGE),
        )
        widgets = require("ipywidgets")
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.figure = Figure(figsize=(11, 4.6))
        FigureCanvasAgg(self.figure)
        self.panels = MixturePanels(self.figure, bottom=0.16, n=n)
        names = ("d", "lam", "r", "log10 m2/m1", "x1")
        ranges = (D_RANGE, LAM_RANGE, R_RANGE, LOG_MASS_RANGE, X1_RANGE)
        steps = (0.01, 0.01, 0.001, 0.05, 0.01)
        self.sliders = {
            name: widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=name,
                                      continuous_update=False, readout_format=".4g")
            for name, value, (lo, hi), step in zip(names, start, ranges, steps, strict=True)
        }  # fmt: skip
        self._connect(widgets)

    @property
    def values(self) -> tuple[float, float, float, float, float]:
        """The current ``(d, lam, r, mass_ratio, x1)``."""
        v = {k: float(s.value) for k, s in self.sliders.items()}
        return (v["d"], v["lam"], v["r"], 10.0 ** v["log10 m2/m1"], v["x1"])

    @property
    def current_sigma(self) -> mpmath.mpf:
        """Sigma of the mixture at the sliders' point, 12 digits."""
        return self.panels.current_sigma
