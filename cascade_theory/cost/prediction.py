"""Predicted run time of every computing command, before the work starts (issue 16, item 1).

Laws fitted to calibration data kept with the package (``data/cost.json``,
measured on one machine by :func:`calibrate`), scaled by a machine factor: the
time of one reference evaluation (mpmath's 2F1 at 500 digits) here over its
time on the calibration machine.

* ``sigma``, ``enclosure``: seconds against digits, interpolated in log-log
  through the measured points and extrapolated with the slope of the top ones.
* ``phi``, ``one_minus_phi``, ``a_n``: ``c0 + terms (c1 + a dps^k)``, where
  the terms and working precision come from the evaluation's own plan
  (:func:`cascade_theory.cooling.cutoff.series_plan`, a 30-digit estimate of the
  cancellation depth) or, for ``a_n``, are ``n`` and ``digits + 10``.
* ``*_asymptotic``: the same form in the saddle's product length.
* ``table``: the points' sigma (and enclosure) over the workers, plus the
  pool's start-up.
* ``simulate`` and ``validate``: a plain linear cascade (no effects, the
  paper's collision rule) by :class:`AffineLaw`, ``c0 + rate * lines ln(1/v_min)``,
  measured on the quick cascade scene; other scenes by their ``typical_seconds``
  scaled by the work (particles x duration, or lines) relative to the built-in
  scene file, or a rate per unit of work over the built-in scenes.

Examples
--------
>>> laws = load_laws()
>>> laws.predict("sigma", 2000, factor=1.0) > laws.predict("sigma", 1000, factor=1.0)
True
"""

from __future__ import annotations

import itertools
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache, partial
from importlib import resources

import mpmath
import numpy as np

from ..core.params import MAX_DIGITS, ParameterError, check_digits

__all__ = [
    "CALIBRATION_MODELS",
    "CALIBRATION_PHI_D",
    "KINDS",
    "MODELS_COMMAND",
    "NEGLIGIBLE_SHARE",
    "SLOW_SECONDS",
    "AffineLaw",
    "CostLaws",
    "LogLogTable",
    "PowerLaw",
    "TermLaw",
    "best_time",
    "calibrate",
    "calibrate_models",
    "calibration_model",
    "cascade_work",
    "check_digits_ceiling",
    "digits_ceiling_text",
    "fit_affine",
    "fit_all",
    "fit_families",
    "fit_power_law",
    "fit_term_law",
    "format_seconds",
    "load_laws",
    "machine_factor",
    "measure",
    "model_runs",
    "phi_d_run",
    "predict_seconds",
    "reference_time",
    "relative_time",
]

KINDS = (
    "sigma",
    "enclosure",
    "phi",
    "one_minus_phi",
    "phi_d",
    "a_n",
    "one_minus_phi_asymptotic",
    "a_n_asymptotic",
    "table",
    "simulate",
    "validate",
)
"""What :func:`predict_seconds` predicts."""


@dataclass(frozen=True)
class PowerLaw:
    """``seconds = a * digits**k`` on the calibration machine."""

    a: float
    k: float

    def __call__(self, digits: int) -> float:
        """Seconds at ``digits`` on the calibration machine."""
        return self.a * float(digits) ** self.k


def fit_power_law(digits: list[int], seconds: list[float]) -> PowerLaw:
    """Least-squares fit of ``log t = log a + k log digits``.

    Examples
    --------
    >>> law = fit_power_law([100, 1000], [1e-3, 1e-1])
    >>> round(law.k, 12), round(law(10000), 12)
    (2.0, 10.0)
    """
    if len(digits) != len(seconds) or len(digits) < 2:
        raise ValueError("fit_power_law needs two or more (digits, seconds) pairs")
    xs = [math.log(d) for d in digits]
    ys = [math.log(t) for t in seconds]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    k = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sum(
        (x - mx) ** 2 for x in xs
    )
    return PowerLaw(math.exp(my - k * mx), k)


@dataclass(frozen=True)
class LogLogTable:
    """Seconds against digits: log-log interpolation through measured points.

    Below the first point the time is the first point's (fixed costs dominate);
    above the last it follows :attr:`top`, the power law of the top three points.

    Examples
    --------
    >>> law = LogLogTable((10, 100, 1000), (1e-3, 1e-2, 1.0))
    >>> round(law(31.6227766), 6)  # slope 1 between 10 and 100
    0.003162
    >>> round(law(10000) / law(1000), 3)  # the top three points' slope, 1.5
    31.623
    """

    digits: tuple[int, ...]
    seconds: tuple[float, ...]

    @property
    def top(self) -> PowerLaw:
        """The power law through the top three points (the extrapolation)."""
        return fit_power_law(list(self.digits[-3:]), list(self.seconds[-3:]))

    @property
    def k(self) -> float:
        """The exponent of the time in digits at the top of the calibrated range."""
        return self.top.k

    def __call__(self, digits: int) -> float:
        """Seconds at ``digits`` on the calibration machine."""
        if digits >= self.digits[-1]:
            return self.seconds[-1] * (digits / self.digits[-1]) ** self.k
        logs = np.interp(math.log(digits), np.log(self.digits), np.log(self.seconds))
        return float(math.exp(logs))


@dataclass(frozen=True)
class TermLaw:
    """``seconds = c0 + terms (c1 + a dps^k) + e a dps^k`` (``terms`` terms at ``dps`` digits)."""

    c0: float
    c1: float
    a: float
    k: float
    e: float = 0.0

    def __call__(self, terms: int, dps: int) -> float:
        """Seconds on the calibration machine."""
        power = self.a * np.asarray(dps, dtype=float) ** self.k
        seconds = self.c0 + terms * (self.c1 + power) + self.e * power
        return float(seconds) if np.ndim(seconds) == 0 else seconds


NEGLIGIBLE_SHARE = 1e-6
"""A :class:`TermLaw` term below this share of every fitted time is dropped (set to 0)."""

_K_BOUNDS = (0.5, 3.0)


def fit_term_law(
    rows: list[tuple[int, int, float]], fixed: dict[str, float] | None = None
) -> TermLaw:
    """Fit :class:`TermLaw` to ``(terms, dps, seconds)``: least squares in log seconds.

    The parameters are positive (fitted as logarithms, ``0.5 <= k <= 3``), so
    the fit minimises the squared factors by which the law misses the
    measurements.  A fit reports only what the data determine: a first fit of
    all five parameters is followed by a second in which a term (``c0``,
    ``terms c1`` or ``e a dps^k``) that is below :data:`NEGLIGIBLE_SHARE` of
    every measured time is dropped (set to exactly 0) and a ``k`` that sits at
    a bound is fixed there.  Such a parameter lies on a direction the data do
    not determine (its value would be whatever the last rounding of the linear
    algebra leaves, and it differs between BLAS kernels); the law's predictions
    do not depend on it.  ``fixed`` holds parameters set before the fit (a
    model family's law has no ``e``, and no ``c1`` when its size never varies).

    Examples
    --------
    >>> rows = [(n, d, 0.01 + n * 1e-8 * d**1.5) for n in (10, 100) for d in (30, 300, 3000)]
    >>> law = fit_term_law(rows)
    >>> round(law.k, 3), round(law.c0, 6), law.e  # no per-call precision term in the data
    (1.5, 0.01, 0.0)
    """
    from scipy.optimize import least_squares

    terms, dps, seconds = (np.array([r[i] for r in rows], dtype=float) for i in range(3))
    names = ("c0", "c1", "a", "k", "e")
    lower = {"c0": -60.0, "c1": -60.0, "a": -60.0, "k": _K_BOUNDS[0], "e": -60.0}
    upper = {"c0": 5.0, "c1": 5.0, "a": 5.0, "k": _K_BOUNDS[1], "e": 30.0}

    def fit(fixed: dict[str, float]) -> TermLaw:
        free = [n for n in names if n not in fixed]

        def law(p: np.ndarray) -> TermLaw:
            values = dict(fixed)
            for name, x in zip(free, p, strict=True):
                values[name] = float(x) if name == "k" else float(np.exp(x))
            return TermLaw(**values)

        def residual(p: np.ndarray) -> np.ndarray:
            return np.log(law(p)(terms, dps) / seconds)

        guess = {
            "c0": math.log(min(seconds)) - 2,
            "c1": math.log(min(seconds / terms)) - 2,
            "a": -20.0,
            "k": 2.0,
            "e": 0.0,
        }
        start = [guess[n] for n in free]
        bounds = ([lower[n] for n in free], [upper[n] for n in free])
        out = least_squares(residual, start, bounds=bounds, xtol=1e-12, ftol=1e-12, max_nfev=20000)
        return law(out.x)

    given = dict(fixed or {})
    first = fit(given)
    power = first.a * dps**first.k
    total = first(terms, dps)
    shares = {"c0": first.c0 / total, "c1": terms * first.c1 / total, "e": first.e * power / total}
    dropped = {
        name: 0.0
        for name, share in shares.items()
        if name not in given and np.max(share) < NEGLIGIBLE_SHARE
    }
    for bound in _K_BOUNDS:
        if "k" not in given and abs(first.k - bound) < 1e-6:
            dropped["k"] = bound
    return fit(given | dropped) if dropped else first


@dataclass(frozen=True)
class AffineLaw:
    """``seconds = c0 + rate * work`` on the calibration machine (a fixed cost per run).

    Examples
    --------
    >>> round(AffineLaw(0.04, 1e-6)(1e5), 12)
    0.14
    """

    c0: float
    rate: float

    def __call__(self, work: float) -> float:
        """Seconds of ``work`` units on the calibration machine."""
        return self.c0 + self.rate * work


def fit_affine(work: list[float], seconds: list[float]) -> AffineLaw:
    """Least squares in the relative error: ``sum ((c0 + rate w) / t - 1)^2``.

    Each measurement counts by its relative miss, so the small runs (which set
    ``c0``) weigh as much as the large ones (which set ``rate``).

    Examples
    --------
    >>> law = fit_affine([1e4, 4e4, 1.6e5], [0.05, 0.08, 0.2])
    >>> round(law.c0, 6), round(law.rate, 9)
    (0.04, 1e-06)
    """
    if len(work) != len(seconds) or len(work) < 2:
        raise ValueError("fit_affine needs two or more (work, seconds) pairs")
    t = np.asarray(seconds, dtype=float)
    rows = np.stack([1.0 / t, np.asarray(work, dtype=float) / t], axis=1)
    (c0, rate), *_ = np.linalg.lstsq(rows, np.ones_like(t), rcond=None)
    return AffineLaw(float(c0), float(rate))


@dataclass(frozen=True)
class CostLaws:
    """The laws of each routine, the reference time and the simulation rates.

    ``laws`` map digits to seconds (``sigma``, ``enclosure``); ``terms`` are the
    :class:`TermLaw` of the series (``series``, ``a_n``, ``saddle``); ``rates``
    hold ``pool_seconds`` (one worker's start-up), ``grid_over_sigma`` (a table
    point over sigma(3, 1, 0)) and seconds per unit of work of each simulation
    model; ``sims`` the measured :class:`AffineLaw` of an engine (``cascade``).
    ``families`` map a model's cost path (:class:`~cascade_theory.collision.CostHint`)
    to its ``sigma`` (and ``enclosure``) :class:`TermLaw` in ``(size, digits)``
    and ``phi_d`` holds the seconds of one solve of ``cutoff_d`` (``"1"``: d = 1,
    ``"d"``: d > 1), both fitted to ``data/cost_models.json`` and already in the
    units of :attr:`reference_seconds`.
    """

    laws: dict
    reference_seconds: float
    terms: dict = field(default_factory=dict)
    rates: dict = field(default_factory=dict)
    sims: dict = field(default_factory=dict)
    families: dict = field(default_factory=dict)
    phi_d: dict = field(default_factory=dict)

    def predict(self, kind: str, digits: int, *, factor: float | None = None) -> float:
        """Predicted seconds of ``kind`` (one of :attr:`laws`) at ``digits`` here."""
        if kind not in self.laws:
            raise ParameterError("kind", kind, "one of " + ", ".join(sorted(self.laws)))
        digits = check_digits(digits)
        if factor is None:
            factor = machine_factor(self.reference_seconds)
        return self.laws[kind](digits) * factor

    def predict_model(self, kind: str, hint, digits: int, *, factor: float | None = None) -> float:
        """Predicted seconds of ``kind`` (``sigma`` or ``enclosure``) of a model with ``hint``.

        ``hint`` is the model's :class:`~cascade_theory.collision.CostHint`: path
        ``"paper"`` is the law of :meth:`predict`, ``"none"`` costs nothing (the
        model refuses before any work), any other path its family's law at
        ``(hint.size, digits)``.

        Examples
        --------
        >>> from cascade_theory.collision import CostHint
        >>> m = load_laws()
        >>> m.predict_model("sigma", CostHint("paper"), 30, factor=1.0) == m.predict(
        ...     "sigma", 30, factor=1.0
        ... )
        True
        >>> m.predict_model("sigma", CostHint("uniform"), 30, factor=1.0) > 0.1
        True
        """
        digits = check_digits(digits)
        if hint.path == "none":
            return 0.0
        if hint.path == "paper":
            return self.predict(kind, digits, factor=factor)
        laws = self.families.get(hint.path, {})
        if kind not in laws:
            allowed = [p for p, fam in self.families.items() if kind in fam] + ["paper", "none"]
            raise ParameterError(
                "cost path", hint.path, "one of " + ", ".join(sorted(allowed)), f"for {kind}"
            )
        if factor is None:
            factor = machine_factor(self.reference_seconds)
        return laws[kind](hint.size, digits) * factor


def _data(name: str) -> dict:
    text = resources.files("cascade_theory").joinpath("data", name).read_text("utf-8")
    return json.loads(text)


def _families(data: dict, reference: float) -> tuple[dict, dict]:
    """The model families' laws and the ``cutoff_d`` seconds, in units of ``reference``."""
    scale = reference / float(data["reference"]["seconds"])
    families = {
        path: {
            kind: TermLaw(**{n: v * scale if n in ("c0", "c1", "a") else v for n, v in fit.items()})
            for kind, fit in fits.items()
        }
        for path, fits in data["fits"].items()
    }
    phi_d = {key: seconds * scale for key, seconds in data["phi_d"]["seconds"].items()}
    return families, phi_d


@lru_cache(maxsize=1)
def load_laws() -> CostLaws:
    """The cost laws fitted to ``data/cost.json`` and ``data/cost_models.json``."""
    data = _data("cost.json")
    laws = {
        kind: LogLogTable(tuple(entry["digits"]), tuple(entry["seconds"]))
        for kind, entry in data["kinds"].items()
    }
    terms = {kind: TermLaw(**fit) for kind, fit in data["fits"].items()}  # fitted by calibrate
    sims = {kind: AffineLaw(**entry["fit"]) for kind, entry in data.get("sim", {}).items()}
    reference = float(data["reference"]["seconds"])
    families, phi_d = _families(_data("cost_models.json"), reference)
    return CostLaws(laws, reference, terms, dict(data["rates"]), sims, families, phi_d)


@lru_cache(maxsize=4)
def machine_factor(reference_seconds: float) -> float:
    """The time of the reference evaluation here over its time on the calibration machine.

    About 0.15 s of work (:func:`reference_time`), measured once per process.
    """
    return reference_time() / reference_seconds


def reference_time() -> float:
    """Seconds of one ``hyp2f1(-sqrt(2)/2, 3/2, 5/2, 3/4)`` at 500 digits, best of 3 rounds.

    A round's mean, not one evaluation's best: on a loaded machine a single short
    evaluation slips between the other jobs' time slices and shows the idle speed,
    while a round shares the processor as the predicted work will.
    """
    with mpmath.workdps(500):
        a, b, c, z = -mpmath.sqrt(2) / 2, mpmath.mpf(3) / 2, mpmath.mpf(5) / 2, mpmath.mpf(3) / 4
        mpmath.hyp2f1(a, b, c, z)  # the constants at this precision
        return best_time(lambda: mpmath.hyp2f1(a, b, c, z), 3, 0.05)


def format_seconds(seconds: float) -> str:
    """A duration a person reads at a glance.

    Examples
    --------
    >>> format_seconds(0.0123), format_seconds(75), format_seconds(7200), format_seconds(9e7)
    ('0.012 s', '1.2 min', '2 h', '2.9 years')
    """
    for unit, size in (("years", 3.156e7), ("days", 86400), ("h", 3600), ("min", 60)):
        if seconds >= 1.5 * size if unit != "min" else seconds >= 60:
            return f"{seconds / size:.2g} {unit}"
    return f"{seconds:.2g} s"


# ------------------------------------------------------- the digits ceiling ----
def _sigma_log_seconds(laws: CostLaws, digits: int) -> float:
    """Natural log of the calibration machine's sigma seconds (any size of ``digits``)."""
    law = laws.laws["sigma"]
    if digits <= law.digits[-1]:
        return math.log(law(digits))
    return math.log(law.seconds[-1]) + law.k * (math.log(digits) - math.log(law.digits[-1]))


def digits_ceiling_text(digits: int, *, factor: float | None = None) -> str:
    """The allowed range of ``digits`` with the cost model's reason for the ceiling.

    ``MAX_DIGITS`` sits where one sigma is predicted to take about an hour
    (docs/cost.md); the text gives the prediction at ``digits`` and at the
    ceiling, on this machine.

    Examples
    --------
    >>> print(digits_ceiling_text(10**6, factor=1.0))  # doctest: +ELLIPSIS
    an integer from 1 to 100000: one sigma is predicted to take ... at 1000000 digits, ...
    """
    laws = load_laws()
    if factor is None:
        factor = machine_factor(laws.reference_seconds)

    def at(d: int) -> str:
        log_seconds = _sigma_log_seconds(laws, d) + math.log(factor)
        return format_seconds(math.exp(min(log_seconds, 700.0)))

    return (
        f"an integer from 1 to {MAX_DIGITS}: one sigma is predicted to take {at(digits)} "
        f"at {digits if digits < 10**12 else f'~10^{math.floor(math.log10(digits))}'} digits, "
        f"{at(MAX_DIGITS)} at {MAX_DIGITS} "
        f"(time ~ digits^{laws.laws['sigma'].k:.1f})"
    )


def check_digits_ceiling(digits: object) -> int:
    """:func:`cascade_theory.core.params.check_digits`, refusing past the ceiling by predicted time.

    Examples
    --------
    >>> check_digits_ceiling(30)
    30
    >>> try:
    ...     check_digits_ceiling(10**6)
    ... except ParameterError as exc:
    ...     print(str(exc)[:63])
    digits = 1000000 is out of range: allowed an integer from 1 to
    """
    try:
        return check_digits(digits)
    except ParameterError:
        over = not isinstance(digits, bool) and isinstance(digits, int) and digits > MAX_DIGITS
        if not over:
            raise
    raise ParameterError("digits", digits, digits_ceiling_text(digits))


# ------------------------------------------------------------ the kinds ----
def _series_work(kind: str, params: dict) -> tuple[int, int]:
    from ..cooling.cutoff import series_plan

    plan = series_plan(params["x"], params["lam"], kind=kind, digits=params["digits"])
    return plan.terms, plan.working_dps


def _saddle_work(params: dict) -> tuple[int, int]:
    """The product length and precision of :func:`asymptotics.one_minus_phi_asymptotic`."""
    from ..cooling.cutoff import check_lam, parse_x

    digits = check_digits(params["digits"])
    lam = float(check_lam(params["lam"]))
    x = parse_x(params["x"])
    t = lam * math.log(2)
    with mpmath.workdps(20):
        lny = lam * float(mpmath.log(mpmath.mpf(x.numerator) / x.denominator)) if x else 0.0
    u = max(-lny, 0.0) + math.log1p((abs(lny) + 1) / t)
    dps = digits + 10 + int(math.log10(u**2 / t + 1))
    terms = int((u + (dps + 5) * math.log(10) + math.log(1 / (1 - 2.0**-lam))) / t) + 2
    return terms, dps


def _a_n_work(params: dict) -> tuple[float, int]:
    """Terms of ``a_n``: ``n - 1`` factors of ``(q; q)_(n-1)``, the modular series of (q; q)_oo."""
    from ..cooling.cutoff import check_lam

    n = params["n"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ParameterError("n", n, "an integer n >= 1")
    dps = check_digits(params["digits"]) + 10
    t = float(check_lam(params["lam"])) * math.log(2)
    modular = math.ceil(dps * math.log(10) * t / (4 * math.pi**2))  # 2 functions, not 3
    return n - 1 + 2 * modular / 3, dps


def _table_seconds(laws: CostLaws, params: dict, factor: float) -> float:
    digits, points = check_digits(params["digits"]), int(params["points"])
    per_point = laws.predict("sigma", digits, factor=factor)
    if params.get("certified"):
        per_point += laws.predict("enclosure", digits, factor=factor)
    per_point *= laws.rates["grid_over_sigma"]
    workers = max(1, min(int(params.get("workers") or 1), points))
    start = laws.rates["pool_seconds"] * workers if workers > 1 else 0.0
    return points * per_point / workers + start


_GAS_KERNEL = ("gas", "hcs", "crossover")
"""Engines that run the gas DSMC kernel: their work and rate are the gas's."""


def _scene_work(scene) -> float:
    """Units of work of a scene: particles x duration (gas, hcs, crossover), lines, duration (bins).

    Examples
    --------
    >>> from cascade_theory.sim.scene import scene_from_dict
    >>> _scene_work(scene_from_dict({"scene": {"engine": "hcs", "d": 3, "particles": 1000,
    ...                                        "duration": 10.0}}))
    10000.0
    """
    if scene.engine in _GAS_KERNEL:
        return float(scene.particles) * scene.duration
    if scene.engine == "cascade":
        return float(scene.lines)
    return float(scene.duration)


def cascade_work(scene) -> float | None:
    """``lines * ln(1/v_min)`` of a plain linear cascade, else ``None``.

    A line's collisions grow with the decades it falls through, and part of
    each run does not depend on the lines: :func:`calibrate` measures both on
    the quick cascade scene (:data:`CALIBRATION_CASCADE`; docs/cost.md).
    "Plain": the paper's collision rule, no effects, no scan (a switch-off, a
    restitution law or snapshots cost more per line).

    Examples
    --------
    >>> from cascade_theory.sim.scene import load_scene
    >>> round(cascade_work(load_scene("cascade-3d-hard-spheres-quick")))
    276310
    >>> cascade_work(load_scene("cooling-cascade-3d-hard-spheres")) is None
    True
    """
    plain = not (scene.effects or scene.collision_table or scene.scan)
    if scene.engine != "cascade" or not plain:
        return None
    return float(scene.lines) * math.log(1.0 / scene.v_min)


def _scene_seconds(laws: CostLaws, scene, factor: float) -> float:
    from ..sim.scene import builtin_scenes, load_scene

    work = cascade_work(scene)
    if work is not None and "cascade" in laws.sims:
        return laws.sims["cascade"](work) * factor  # measured by calibrate
    if scene.name in builtin_scenes():
        reference = load_scene(scene.name)
        if reference.typical_seconds is not None:
            return reference.typical_seconds * _scene_work(scene) / _scene_work(reference)
    if scene.typical_seconds is not None:
        return float(scene.typical_seconds)
    rate = "sim_gas" if scene.engine in _GAS_KERNEL else f"sim_{scene.engine}"
    return laws.rates[rate] * _scene_work(scene)  # a user's scene: the engine's measured rate


def _simulate_seconds(laws: CostLaws, params: dict, factor: float) -> float:
    from ..sim.scene import load_scene

    scene = params["scene"]
    scene = load_scene(scene) if isinstance(scene, str) else scene
    replicas = int(params.get("replicas") or 1)
    workers = max(1, min(int(params.get("workers") or 1), replicas))
    return _scene_seconds(laws, scene, factor) * math.ceil(replicas / workers)


def _validate_seconds(laws: CostLaws, params: dict, factor: float) -> float:
    from ..sim.report import validation_scenes
    from ..sim.scene import load_scene

    names = validation_scenes(bool(params.get("quick")))
    scenes = [load_scene(n) for sec in names.values() for n in sec]
    return sum(_scene_seconds(laws, scene, factor) for scene in scenes)


def predict_seconds(kind: str, *, factor: float | None = None, **params) -> float:
    """Predicted seconds of ``kind`` (see :data:`KINDS`) on this machine.

    Parameters
    ----------
    kind : str
        ``sigma``, ``enclosure`` (``digits``, and ``model``: a collision model,
        predicted from its :meth:`~cascade_theory.collision.CollisionModel.cost_hint`;
        the paper's sigma(3, 1, 0) law without it); ``phi_d`` (``d``: one solve
        of :mod:`cascade_theory.cooling.cutoff_d`); ``phi``, ``one_minus_phi``,
        ``one_minus_phi_asymptotic`` (``x``, ``lam``, ``digits``); ``a_n``,
        ``a_n_asymptotic`` (``n``, ``lam``, ``digits``); ``table`` (``points``,
        ``digits``, ``certified``, ``workers``); ``simulate`` (``scene``: a
        name or a loaded scene, ``replicas``, ``workers``); ``validate`` (``quick``).
    factor : float, optional
        The machine factor (measured by :func:`machine_factor` if omitted).

    Examples
    --------
    >>> predict_seconds("sigma", digits=1000, factor=1.0) < 1.0
    True
    >>> predict_seconds("one_minus_phi", x="2^-200", lam=1, digits=10, factor=1.0) > 1.0
    True
    >>> from cascade_theory.collision import BetaLaw, RandomRestitutionModel
    >>> beta = RandomRestitutionModel(3, 1, BetaLaw(2, 3))
    >>> predict_seconds("sigma", digits=15, model=beta, factor=1.0) > 100 * predict_seconds(
    ...     "sigma", digits=15, factor=1.0
    ... )
    True
    >>> predict_seconds("phi_d", d=3, factor=1.0) > 1.0
    True
    """
    laws = load_laws()
    missing = [p for p in _NEEDS.get(kind, ()) if p not in params]
    if kind not in KINDS:
        raise ParameterError("kind", kind, "one of " + ", ".join(KINDS))
    if missing:
        raise ParameterError(missing[0], None, f"a value (needed to predict {kind})")
    if factor is None:
        factor = machine_factor(laws.reference_seconds)
    if kind in ("sigma", "enclosure"):
        if params.get("model") is not None:  # the laws says how it computes (CostHint)
            hint = params["model"].cost_hint()
            return laws.predict_model(kind, hint, params["digits"], factor=factor)
        return laws.predict(kind, params["digits"], factor=factor)
    if kind == "phi_d":
        from ..core.params import exact

        return laws.phi_d["1" if exact(params["d"], "d") == 1 else "d"] * factor
    if kind in ("phi", "one_minus_phi"):
        return laws.terms["series"](*_series_work(kind, params)) * factor
    if kind == "one_minus_phi_asymptotic":
        return laws.terms["saddle"](*_saddle_work(params)) * factor
    if kind == "a_n":
        return laws.terms["a_n"](*_a_n_work(params)) * factor
    if kind == "a_n_asymptotic":
        return laws.terms["a_n"](*_a_n_work(params | {"n": 1})) * factor
    if kind == "table":
        return _table_seconds(laws, params, factor)
    if kind == "simulate":
        return _simulate_seconds(laws, params, factor)
    return _validate_seconds(laws, params, factor)


_NEEDS = {
    "sigma": ("digits",),
    "enclosure": ("digits",),
    "phi_d": ("d",),
    "phi": ("x", "lam", "digits"),
    "one_minus_phi": ("x", "lam", "digits"),
    "one_minus_phi_asymptotic": ("x", "lam", "digits"),
    "a_n": ("n", "lam", "digits"),
    "a_n_asymptotic": ("n", "lam", "digits"),
    "table": ("points", "digits"),
    "simulate": ("scene",),
}


# ------------------------------------------------------------ calibration ----
CALIBRATION_SERIES = tuple(
    itertools.chain(
        (
            (kind, x, "1", d)
            for kind in ("phi", "one_minus_phi")
            for x in ("1", "2^-10")
            for d in (15, 200, 1000)
        ),
        (("one_minus_phi", f"2^-{k}", "1", 15) for k in (25, 50, 100, 150)),
        (
            ("phi", "1", "0.01", 15),
            ("one_minus_phi", "1", "0.1", 15),
            ("one_minus_phi", "2^-40", "0.5", 100),
        ),
    )
)
"""``(kind, x, lam, digits)`` of the series calibration."""
CALIBRATION_A_N = tuple(
    (n, lam, d) for n in (1, 100, 500, 2000) for lam in ("1", "0.01") for d in (15, 200, 1000)
)
"""``(n, lam, digits)`` of the ``a_n`` calibration."""
CALIBRATION_SADDLE = (
    ("2^-100", "1", 10),
    ("2^-1000", "1", 10),
    ("2^-10000", "1", 30),
    ("2^-30", "0.01", 10),
    ("2^-20", "0.1", 30),
)
"""``(x, lam, digits)`` of the saddle-point calibration."""
CALIBRATION_CASCADE = (
    "cascade-3d-hard-spheres-quick",
    ((5000, 1e-6), (20000, 1e-6), (80000, 1e-6), (20000, 1e-4), (20000, 1e-8)),
)
"""The scene and the ``(lines, v_min)`` of the cascade engine's calibration."""
CALIBRATION_DIGITS = (15, 50, 200, 1000, 2000, 4000)
"""Digits of the sigma and enclosure calibration."""


def best_time(fn: Callable[[], object], repeat: int = 3, min_time: float = 0.05) -> float:
    """Best over ``repeat`` rounds of the mean time of ``fn`` in a round of at least ``min_time``.

    The one timing measure of the calibration and of ``bench`` (which adds a
    warm-up call), so that bench's check of the predictions compares like with like.

    Examples
    --------
    >>> best_time(lambda: sum(range(100)), repeat=2, min_time=0.001) > 0
    True
    """
    best = math.inf
    for _ in range(repeat):
        n, start = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            elapsed = time.perf_counter() - start
            if elapsed >= min_time:
                break
        best = min(best, elapsed / n)
    return best


SLOW_SECONDS = 0.5
"""A run (after its warm-up) slower than this is timed in single runs, a faster one in rounds."""


def measure(fn: Callable[[], object], rounds: int = 3, slow_rounds: int = 1) -> float:
    """The warm time of ``fn``: the one timing rule of :func:`calibrate` and ``bench cost``.

    An untimed warm-up run (imports, mpmath's caches, numba's compiled kernels),
    then one timed run.  If that took over :data:`SLOW_SECONDS`, the result is
    the best of ``slow_rounds`` single runs (that one included); otherwise
    :func:`best_time` of ``rounds`` rounds of at least 0.05 s (a single run of a
    millisecond swings by a factor of 3 with the load).

    Examples
    --------
    >>> measure(lambda: sum(range(100)), rounds=2) > 0
    True
    """
    fn()
    start = time.perf_counter()
    fn()
    first = time.perf_counter() - start
    if first <= SLOW_SECONDS:
        return best_time(fn, rounds, 0.05)
    return min(first, best_time(fn, slow_rounds - 1, 0.0)) if slow_rounds > 1 else first


def relative_time(fn: Callable[[], object], reference: float) -> float:
    """:func:`measure` (best of 5 rounds, 2 slow runs) in the units of the calibration's start.

    The time is scaled by ``reference`` (the reference evaluation's time when
    the calibration began) over the reference evaluation's time just before
    ``fn`` runs, so that a change in the machine's load during the calibration
    (other jobs on a shared machine) cancels as it does in a prediction.

    Examples
    --------
    >>> relative_time(lambda: sum(range(100)), reference_time()) > 0
    True
    """
    now = reference_time()
    return measure(fn, 5, 2) * reference / now


def _calibrate_sigma(reference: float) -> dict:
    from ..core.params import Params
    from ..driven.exponent import sigma, sigma_enclosure

    P = Params(3, 1, 0)
    kinds: dict[str, dict[str, list]] = {
        k: {"digits": [], "seconds": []} for k in ("sigma", "enclosure")
    }
    for digits in CALIBRATION_DIGITS:
        for kind, fn in (("sigma", sigma), ("enclosure", sigma_enclosure)):
            kinds[kind]["digits"].append(digits)
            kinds[kind]["seconds"].append(
                relative_time(partial(fn, P, None, None, digits=digits), reference)
            )
    return kinds


def _calibrate_terms(reference: float) -> dict:
    from ..cooling.asymptotics import one_minus_phi_asymptotic
    from ..cooling.cutoff import a_n, cutoff_series

    series = []
    for kind, x, lam, digits in CALIBRATION_SERIES:
        terms, dps = _series_work(kind, {"x": x, "lam": lam, "digits": digits})
        run = partial(cutoff_series, x, lam, kind=kind, digits=digits)
        seconds = relative_time(run, reference)
        series.append([terms, dps, seconds])
    an = [
        [
            *_a_n_work({"n": n, "lam": lam, "digits": d}),
            relative_time(partial(a_n, n, lam, digits=d), reference),
        ]
        for n, lam, d in CALIBRATION_A_N
    ]
    saddle = [
        [
            *_saddle_work({"x": x, "lam": lam, "digits": d}),
            relative_time(partial(one_minus_phi_asymptotic, x, lam, digits=d), reference),
        ]
        for x, lam, d in CALIBRATION_SADDLE
    ]
    return {"series": series, "a_n": an, "saddle": saddle}


def _calibrate_rates(sigma_60: float, reference: float) -> dict:
    from ..driven.sweep import grid_points, sweep_sigma
    from ..sim.scene import builtin_scenes, load_scene

    points = grid_points([2, 3, 4, 5], [0, "0.5", 1], [0, "0.3", "0.6", "0.9"])  # bench's grid
    one = relative_time(partial(sweep_sigma, points, digits=60, workers=1), reference)
    two = relative_time(partial(sweep_sigma, points, digits=60, workers=2), reference)
    rates = {
        "grid_over_sigma": one / (len(points) * sigma_60),
        "pool_seconds": max(two - one / 2, 0.0) / 2,
    }
    scenes = [load_scene(n) for n in builtin_scenes()]
    for kind in ("gas", "cascade", "bins"):
        per_work = sorted(
            s.typical_seconds / _scene_work(s)
            for s in scenes
            if s.engine == kind and s.typical_seconds
        )
        rates[f"sim_{kind}"] = per_work[len(per_work) // 2]
    return rates


def _calibrate_cascade(reference: float) -> dict:
    """The quick cascade scene at several sizes: ``[lines, v_min, seconds]`` and the fit."""
    import dataclasses

    from ..sim.run import simulate
    from ..sim.scene import load_scene

    name, sizes = CALIBRATION_CASCADE
    scene = load_scene(name)
    simulate(dataclasses.replace(scene, lines=1000))  # numba's compiled kernels
    rows = []
    for lines, v_min in sizes:
        run = partial(simulate, dataclasses.replace(scene, lines=lines, v_min=v_min))
        rows.append([lines, v_min, relative_time(run, reference)])
    work = [lines * math.log(1 / v_min) for lines, v_min, _ in rows]
    fit = fit_affine(work, [t for *_, t in rows])
    return {
        "what": f"simulate({name}) with lines and v_min replaced (cost.measure)",
        "rows": rows,
        "fit": dataclasses.asdict(fit),
    }


CALIBRATION_PASSES = 2
"""Passes over the sigma and series grids; each point keeps its least time of the passes.

A load spike from another job on a shared machine slows one pass of a point (by
up to 2 times on the 2-core machine), seldom both, and the fits are least squares
in log time, which one slow point pulls far.
"""


def _calibrate_grids(reference: float) -> tuple[dict, dict]:
    """The sigma and series grids, each point the least of :data:`CALIBRATION_PASSES` passes."""
    passes = [
        (_calibrate_sigma(reference), _calibrate_terms(reference))
        for _ in range(CALIBRATION_PASSES)
    ]
    kinds = {
        kind: {
            "digits": entry["digits"],
            "seconds": [
                min(p[0][kind]["seconds"][i] for p in passes) for i in range(len(entry["digits"]))
            ],
        }
        for kind, entry in passes[0][0].items()
    }
    terms = {
        kind: [[*row[:2], min(p[1][kind][i][2] for p in passes)] for i, row in enumerate(rows)]
        for kind, rows in passes[0][1].items()
    }
    return kinds, terms


def fit_all(terms: dict) -> dict:
    """The :class:`TermLaw` fitted to each list of ``(terms, dps, seconds)`` rows, as dicts."""
    import dataclasses

    return {
        kind: dataclasses.asdict(fit_term_law([tuple(r) for r in rows]))
        for kind, rows in terms.items()
    }


def calibrate(path=None) -> dict:
    """Measure the calibration data on this machine (about 3 minutes); write it to ``path``.

    ``calibrate("cascade_theory/data/cost.json")`` (from the repository's root)
    re-calibrates the package's data (docs/cost.md).
    """
    from ..core.atomic import write_atomic
    from ..core.params import Params
    from ..driven.exponent import sigma

    reference = reference_time()
    kinds, terms = _calibrate_grids(reference)
    sigma_60 = relative_time(partial(sigma, Params(3, 1, 0), None, None, digits=60), reference)
    data = {
        "source": f"cost.calibrate, {time.strftime('%Y-%m-%d')}, cost.relative_time, "
        f"least of {CALIBRATION_PASSES} passes",
        "reference": {
            "what": "mpmath.hyp2f1(-sqrt(2)/2, 3/2, 5/2, 3/4) at 500 digits, best of 3 rounds",
            "seconds": reference,
        },
        "kinds": kinds,
        "terms": terms,
        "rates": _calibrate_rates(sigma_60, reference),
        "sim": {"cascade": _calibrate_cascade(reference)},
    }
    data["fits"] = fit_all(data["terms"])
    if path is not None:
        write_atomic(path, json.dumps(data, indent=1) + "\n")
        load_laws.cache_clear()
    return data


# ------------------------------------------------- the collision models ----
MODELS_COMMAND = (
    'python -c "from cascade_theory.cost.prediction import calibrate_models; '
    "calibrate_models('cascade_theory/data/cost_models.json')\""
)
"""The command that measures ``data/cost_models.json`` (from the repository's root)."""

_CLOSED = (15, 30, 60, 120, 400)
_QUAD = (15, 30, 60, 120)
CALIBRATION_MODELS = {
    "species": {
        "sigma": [*((2, d) for d in _CLOSED), (3, 15), (3, 60), (3, 120)],
        "enclosure": [(2, 15), (2, 60), (2, 400), (3, 15), (3, 60)],
    },
    "mixture": {
        "sigma": [(1, 15), (1, 60), (2, 15), (2, 30), (2, 120), (2, 400), (3, 15), (3, 60)],
        "enclosure": [(1, 15), (2, 15), (2, 60), (2, 120), (2, 400), (3, 15)],
    },
    "uniform": {"sigma": [(1, d) for d in _QUAD], "enclosure": [(1, d) for d in _QUAD]},
    "beta": {"sigma": [(1, d) for d in _QUAD], "enclosure": [(1, d) for d in _QUAD]},
    "quadrature": {"sigma": [(1, d) for d in _QUAD]},
}
"""Each cost path's ``(count, digits)`` grid: ``count`` components or species of the model
of :func:`calibration_model` (its hint's size is what the law is fitted in)."""
CALIBRATION_PHI_D = ((3, "1/2", "1/2"), (2, 1, 0), (3, 1, "9/10"), (1, 1, "1/2"))
"""``(d, lam, r)`` of the ``cutoff_d`` calibration (one solve each, the cache cleared)."""


def calibration_model(path: str, count: int = 1):
    """The model measured for the cost path ``path`` with ``count`` components or species.

    One model per path (docs/cost.md, "Model cost hints"): the 3D hard-sphere
    cases of each family, which is what the family's law is fitted to.

    Examples
    --------
    >>> calibration_model("mixture", 2).cost_hint()
    CostHint(path='mixture', size=2)
    >>> calibration_model("species", 3).cost_hint()
    CostHint(path='species', size=9)
    """
    from .. import collision as c
    from ..collision.species import SpeciesMixture

    if path == "mixture":
        rs = ("0.2", "0.8", "0.5", "0.35", "0.65")[:count]
        return c.RestitutionMixture(3, 1, rs, [1] * count)
    if path == "species":
        masses = {1: [1], 2: [1, 10], 3: [1, 3, 10]}[count]
        fractions = {1: ["1"], 2: ["0.5", "0.5"], 3: ["0.3", "0.3", "0.4"]}[count]
        return SpeciesMixture(3, 1, 0, masses, fractions)
    one_plus_mu = c.FunctionAngleLaw(lambda mu: 1 + mu, lambda mu: 1 + mu, 2, "1 + mu")
    factories = {
        "paper": lambda: c.PaperModel(3, 1, 0),
        "uniform": lambda: c.RandomRestitutionModel(3, 1, c.UniformLaw(0, "0.5")),
        "beta": lambda: c.RandomRestitutionModel(3, 1, c.BetaLaw(2, 3)),
        "quadrature": lambda: c.AngleModel(3, 1, 0, one_plus_mu),
    }
    if path not in factories:
        raise ParameterError(
            "path", path, "one of " + ", ".join([*factories, "mixture", "species"])
        )
    return factories[path]()


def model_runs(path: str, count: int, digits: int) -> dict[str, Callable[[], object]]:
    """The CLI's runs of the calibration model: ``sigma``, and ``enclosure`` if certifiable.

    The species mixture's enclosure is
    :func:`~cascade_theory.sigma_species_certified` (as
    ``sigma --certified`` runs it), every other model's
    :func:`~cascade_theory.sigma_enclosure`.

    Examples
    --------
    >>> sorted(model_runs("uniform", 1, 15))
    ['enclosure', 'sigma']
    """
    from ..driven.exponent import sigma, sigma_enclosure, sigma_species_certified

    model = calibration_model(path, count)
    runs: dict[str, Callable[[], object]] = {"sigma": partial(sigma, model, digits=digits)}
    if path == "species":
        runs["enclosure"] = partial(sigma_species_certified, model, digits)
    elif model.certifiable:
        runs["enclosure"] = partial(sigma_enclosure, model, digits=digits)
    return runs


def phi_d_run(d: object, lam: object, r: object) -> Callable[[], object]:
    """One cold ``phi --d D`` point: ``phi_d`` and ``1 - phi_d`` with the solver's cache cleared."""
    from ..cooling import cutoff_d

    def run() -> None:
        cutoff_d.clear_solutions()  # a solve, not a cache hit
        cutoff_d.phi_d("1/2", lam, d, r, digits=10)
        try:
            cutoff_d.one_minus_phi_d("1/2", lam, d, r, digits=10)
        except ParameterError:
            pass

    return run


def fit_families(rows: dict) -> dict:
    """The :class:`TermLaw` in ``(size, digits)`` of each path and kind, as dicts.

    No per-call precision term (``e = 0``), and no ``c1`` when the path's sizes
    never vary (it would lie on the direction of ``c0``).

    Examples
    --------
    >>> rows = {"x": {"sigma": [[1, d, 0.5 + 1e-5 * d**2] for d in (15, 60, 120, 400)]}}
    >>> law = fit_families(rows)["x"]["sigma"]
    >>> round(law["k"], 3), round(law["c0"], 3), law["c1"]
    (2.0, 0.5, 0.0)
    """
    import dataclasses

    out: dict = {}
    for path, kinds in rows.items():
        out[path] = {}
        for kind, table in kinds.items():
            fixed = {"e": 0.0}
            if len({r[0] for r in table}) == 1:
                fixed["c1"] = 0.0
            law = fit_term_law([tuple(r) for r in table], fixed)
            out[path][kind] = dataclasses.asdict(law)
    return out


def _family_time(run: Callable[[], object], reference: float) -> float:
    """:func:`measure` in units of ``reference``, by the reference timed before and after.

    The mean of the two reference times: one of 0.15 s can fall in another job's
    time slice, a run of seconds shares the processor over its whole length.  A
    run under :data:`SLOW_SECONDS` keeps the least of :data:`CALIBRATION_PASSES`.
    """
    times = []
    for _ in range(CALIBRATION_PASSES):
        before = reference_time()
        seconds = measure(run, 5, 1)  # a slow run: its warm-up, then one timed run
        after = reference_time()
        times.append(seconds * 2 * reference / (before + after))
        if seconds >= SLOW_SECONDS:
            break
    return min(times)


def calibrate_models(path=None) -> dict:
    """Measure each model family's sigma and enclosure and ``cutoff_d`` (about 9 minutes).

    ``calibrate_models("cascade_theory/data/cost_models.json")`` (from the
    repository's root, :data:`MODELS_COMMAND`) re-calibrates the package's data.
    Each time is :func:`measure` in units of the reference (:func:`_family_time`;
    ``cutoff_d`` cold, its cache cleared before each run, in the same way).
    """
    from ..core.atomic import write_atomic

    reference = reference_time()
    rows: dict = {}
    for fam, grids in CALIBRATION_MODELS.items():
        rows[fam] = {}
        for kind, grid in grids.items():
            table = []
            for count, digits in grid:
                size = calibration_model(fam, count).cost_hint().size
                run = model_runs(fam, count, digits)[kind]
                table.append([size, digits, _family_time(run, reference)])
            rows[fam][kind] = table
    phi_rows = []
    for d, lam, r in CALIBRATION_PHI_D:
        phi_rows.append([str(d), str(lam), str(r), _family_time(phi_d_run(d, lam, r), reference)])
    high = [t for d, _, _, t in phi_rows if d != "1"]
    data = {
        "source": f"cost.calibrate_models, {time.strftime('%Y-%m-%d')}, cost._family_time",
        "command": MODELS_COMMAND,
        "reference": {
            "what": "mpmath.hyp2f1(-sqrt(2)/2, 3/2, 5/2, 3/4) at 500 digits, best of 3 rounds",
            "seconds": reference,
        },
        "models": {
            fam: [
                repr(calibration_model(fam, n))
                for n in sorted({c for g in grids.values() for c, _ in g})
            ]
            for fam, grids in CALIBRATION_MODELS.items()
        },
        "rows": rows,
        "fits": fit_families(rows),
        "phi_d": {
            "what": "phi_d, 1 - phi_d at x = 1/2, 10 digits, one cold solve: [d, lam, r, seconds]",
            "rows": phi_rows,
            "seconds": {
                "1": min(t for d, _, _, t in phi_rows if d == "1"),
                "d": math.sqrt(min(high) * max(high)),  # the least worst ratio over the rows
            },
        },
    }
    if path is not None:
        write_atomic(path, json.dumps(data, indent=1) + "\n")
        load_laws.cache_clear()
    return data


_RENAMED = {"CostModel": "CostLaws", "load_model": "load_laws"}  # "model" is a collision model


def __getattr__(name: str):
    """The old names of :class:`CostLaws` and :func:`load_laws`, with a DeprecationWarning."""
    if name in _RENAMED:
        import warnings

        warnings.warn(
            f"{name} is now {_RENAMED[name]} (a model is a collision model)",
            DeprecationWarning,
            stacklevel=2,
        )
        return globals()[_RENAMED[name]]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
