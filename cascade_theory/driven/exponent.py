"""The tail exponent sigma(d, lam, r): root equation, solver, enclosure, limits.

A power law ``f(v) ~ v^-sigma`` solves the linear tail equation (Eq. (lbe))
when ``s = sigma - d - lam`` is a root of the angular average (Eq. (root))

    G(s) = <(alpha^s + beta^s - 1) mu^(lam/2)> / <mu^(lam/2)> = 0.

With Euler's integral for 2F1 the average is, exactly (Eq. (main)),

    G(s) = q^s R(s) + 2F1(-s/2, (lam+1)/2; (d+lam)/2; 1 - p^2) - 1,
    R(s) = Gamma((s+lam+1)/2) Gamma((d+lam)/2)
           / [Gamma((s+lam+d)/2) Gamma((lam+1)/2)],

which is Eq. (main) multiplied through by ``q^s``.  ``G`` is strictly
decreasing in ``s`` (``0 <= alpha, beta <= 1``), positive for ``s <= 1`` and
negative for ``s >= 2`` (Sec. IV B), so the root is unique and lies in
``[1, 2]``: the bounds ``d + 1 + lam <= sigma <= d + 2 + lam``.

Numerics
--------
* :func:`sigma` solves ``G(s) = 0`` by the secant method with the working
  precision grown as the iterates converge (each step about multiplies the
  correct digits by the golden ratio, so each evaluation runs at the
  precision the next iterate can use), then verifies the root with a residual
  evaluated at a second, higher precision.
* Near ``r = 1`` the argument ``z = 1 - p^2`` is within ``p^2`` of 1; near
  ``d = 1`` the parameters ``c`` and ``b`` of 2F1 differ by ``(d-1)/2``.
  Both differences must survive rounding, so the working precision is raised
  on purpose by ``log10(1/p^2)`` and ``log10(1/(d-1))`` digits (mpmath's
  hyp2f1 otherwise silently returns the elastic value when ``z`` rounds
  to 1).  Large ``d`` cancels about ``log10(d)`` digits in ``2F1 - 1``.
* Eq. (main) itself (mpmath, Arb, the double-precision start) has one home,
  :mod:`cascade_theory.collision.main_equation`; :class:`Equation` is its class.  Every
  model whose root function it is (:meth:`~cascade_theory.collision.CollisionModel.closed_form`)
  takes this solver and this proof.
* :func:`sigma_enclosure` proves, in Arb ball arithmetic, that ``G`` changes
  sign between two explicit binary numbers; Arb loses accuracy when
  ``c - a - b = (d - 1 + s)/2`` is close to an integer (``r -> 1`` with odd
  ``d``), so the Arb precision is doubled until the signs are decided.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction

import flint
import mpmath
import numpy as np

from ..collision import CollisionModel, PaperModel, is_law_text, is_model, model_from_options
from ..collision.main_equation import (
    ARB_FROM,
    ARB_GUARD,
    FLOAT_D,
    RISING_MAX,
    SERIES_D,
    MainEquation,
    MainParams,
    arb_to_mpf,
    hyp2f1_minus_one_arb,
    log10_ceil,
)
from ..core.float_start import bracket_root
from ..core.params import ParameterError, Params, check_digits, exact, parse_exact, warn_inexact
from ..core.precision import (
    VerificationError,
    arb_workdps,
    at_two_precisions,
    decimal_nearest,
    fraction_digits,
    to_arb,
    to_mpf,
)

__all__ = [
    "ARB_FROM",
    "ARB_GUARD",
    "FLOAT_D",
    "RISING_MAX",
    "SERIES_D",
    "ClosedForm",
    "Enclosure",
    "Equation",
    "ModelEquation",
    "hyp2f1_minus_one_arb",
    "quasi_elastic_kappa",
    "root_function",
    "root_function_quad",
    "sigma",
    "sigma_bounds",
    "sigma_certified_digits",
    "sigma_enclosure",
    "sigma_excess",
    "sigma_quasi_elastic",
    "sigma_species_certified",
]

GUARD = 10
"""Guard digits carried by the solver beyond the requested ``digits``."""

ClosedForm = Params | MainParams
"""A point of Eq. (main): the paper's ``Params`` or, for any ``lam > -1``, ``MainParams``."""

Equation = MainEquation
"""The root function of Eq. (main) for one point: :class:`.main_equation.MainEquation`.

Its one home is :mod:`cascade_theory.collision.main_equation`; the name stays for the solver's
callers (``Equation(Params(d, lam, r))``)."""


class ModelEquation:
    """The root function of any :class:`~cascade_theory.collision.CollisionModel` for the solver.

    The general path: ``G(s)`` of Eq. (root) by the model's fastest path
    (:meth:`~cascade_theory.collision.CollisionModel.root_function_mp`: the
    quadrature unless the model has a closed form or a reduced integral),
    with the interface of :class:`Equation` that the secant solver uses.  The
    final residual is evaluated at two precisions, since a quadrature can
    be wrong without knowing it.

    Examples
    --------
    >>> import mpmath
    >>> eq = ModelEquation(PaperModel(3, 1, 0))
    >>> abs(eq.mp(mpmath.mpf(1), 15) - Equation(Params(3, 1, 0)).mp(mpmath.mpf(1), 15)) < 1e-14
    True
    """

    def __init__(self, model: CollisionModel) -> None:
        self.model = model
        self.P = model
        self.one_d = False
        d = Fraction(model.d)
        extra = 2 + log10_ceil(d)
        if 1 < d < 2:
            extra += fraction_digits(d - 1)
        self.extra = extra + model.extra_digits
        """Digits lost to cancellation near d = 1 and in large d."""

    def mp(self, s: mpmath.mpf, dps: int) -> mpmath.mpf:
        """G(s) by quadrature with about ``dps`` correct digits."""
        with mpmath.workdps(dps + self.extra):
            return self.model.root_function_mp(s, dps + self.extra)

    def residual(self, s: mpmath.mpf, dps: int) -> mpmath.mpf:
        """G(s) at ``dps`` digits, checked against a second, higher precision."""
        return at_two_precisions(
            lambda n: self.mp(s, n), dps - GUARD, repr(self.model), guard=GUARD
        )

    def float_root(self) -> tuple[float, float] | None:
        """Root and slope from 15-digit quadrature (a starting point only), or None.

        It stops at ``|G| <= 1e-13``: the quadrature's noise is near 1e-15, Eq. (root)'s
        root is simple (``G`` decreases, with slopes of order 0.1-1), and the Newton step
        and the secant that follow add the digits.
        """
        G = lambda s: float(self.mp(mpmath.mpf(s), 15))  # noqa: E731
        try:
            root = bracket_root(G, 1.0, 2.0, g_tol=1e-13)
        except (ValueError, ArithmeticError, RuntimeError):
            return None
        h = 1e-5
        slope = (G(root + h) - G(root - h)) / (2 * h)
        return (root, slope) if math.isfinite(slope) and slope < 0 else None


@functools.lru_cache(maxsize=4096)  # the look-ahead revisits states: pure, so cached
def _plan(a0: float, d0: int, a1: float, full: int, accept: int, depth: int = 5):
    """Choose the precision of the next evaluation of the secant iteration.

    ``x0`` is correct to ``a0`` digits with ``G(x0)`` known to ``d0`` digits,
    and the new iterate ``x1`` to ``a1`` digits.  Evaluating ``G(x1)`` to
    ``D`` digits gives an iterate correct to about
    ``min(a1 + min(a0, min(d0, D) - a0), D)`` digits: the secant slope is only
    as good as ``a0`` and as the digits of ``G`` that survive division by
    ``|x1 - x0| ~ 10^-a0``.  A short look-ahead picks the ``D`` that reaches
    ``accept`` digits at the least cost (cost ~ D^1.8 per evaluation).

    Returns
    -------
    (cost, D)
    """
    best = (math.inf, full)
    candidates = {full, min(full, int(a1 + a0) + 5), min(full, int(2 * a1) + 5)}
    for D in sorted(candidates):
        a2 = min(a1 + min(a0, min(d0, D) - a0), D) - 1
        cost = float(D) ** 1.8
        if a2 < accept:
            if a2 <= a1:
                continue
            if depth == 0:  # beyond the look-ahead: the secant's golden-ratio growth
                cost += 2 * (float(full) ** 1.8) * math.log(accept / a2) / math.log(1.6)
            else:
                cost += _plan(a1, D, a2, full, accept, depth - 1)[0]
        if cost < best[0]:
            best = (cost, D)
    return best


@dataclass
class _Secant:
    """State of the secant iteration: two iterates, their G values and accuracies."""

    x_prev: mpmath.mpf
    g_prev: mpmath.mpf
    acc_prev: float
    dps_prev: int
    x: mpmath.mpf
    acc_new: float
    dps: int
    g: mpmath.mpf | None = None
    slope: mpmath.mpf | None = None


def _start(eq, full: int) -> tuple[tuple[float, float], int]:
    """Double-precision root and slope (or a 25-digit bracketing) and the first precision."""
    start = eq.float_root()
    if start is None:  # robust but slower start: bracketing at 20 digits
        with mpmath.workdps(25):
            root = mpmath.findroot(lambda s: eq.mp(s, 25), (1, 2), solver="anderson")
            dg = mpmath.diff(lambda s: eq.mp(s, 25), root)
        # the slope stays an mpf: at d > 1e300 it is below the double range
        start = (float(root), dg if abs(dg) < 1e-300 else float(dg))
    return start, (full if full <= 45 else 37)


def _newton(eq, start: tuple[float, float], dps: int) -> _Secant:
    """One Newton step from the start with its approximate slope, at ``dps`` digits.

    The slope is a central difference, good to about 9 digits, so the step
    adds about 8 correct digits to those of its length.  A step below the
    working precision (the root within ``10^-dps`` of the double-precision
    start, as for ``1 - r < 1e-40``) leaves the iterate where it is: it is
    then correct to ``dps`` digits.
    """
    x_prev = mpmath.mpf(start[0])
    g_prev = eq.mp(x_prev, dps)
    with mpmath.workdps(dps + 5):
        x = x_prev - g_prev / start[1]
        delta = abs(x - x_prev)
    acc_prev = float(-mpmath.log10(delta)) if delta else float(dps)
    acc_new = min(acc_prev + 8, dps) - 1
    return _Secant(x_prev, g_prev, acc_prev, dps, x, acc_new, dps)


def _first_steps(eq, digits: int) -> _Secant:
    """The Newton step from the start, repeated at full precision if it did not move."""
    full, accept = digits + GUARD + 5, digits + 6
    start, dps = _start(eq, full)
    st = _newton(eq, start, dps)
    if st.x == st.x_prev and dps < full:
        # The step is below 10^-dps: the secant needs two distinct iterates
        # (their difference is its denominator), so step again at full precision.
        st = _newton(eq, start, full)
    if st.dps >= full and st.acc_new >= accept:
        st.slope = mpmath.mpf(start[1])
    else:
        st.dps = _plan(st.acc_prev, st.dps_prev, st.acc_new, full, accept)[1]
        st.g = eq.mp(st.x, st.dps)
    return st


def _secant(eq, st: _Secant, digits: int) -> _Secant:
    """Secant steps with the precision grown as planned, until ``digits + 6`` are correct."""
    full, accept = digits + GUARD + 5, digits + 6
    for _ in range(200 if st.slope is None else 0):
        with mpmath.workdps(st.dps + 5):
            st.slope = (st.g - st.g_prev) / (st.x - st.x_prev)
            if not st.slope < 0:
                break
            x_new = st.x - st.g / st.slope
            delta = abs(x_new - st.x)
        # |x_new - x| estimates the error of x.  The secant slope is accurate
        # to about acc_prev digits (its distance from G'(x)) and to the digits
        # of g and g_prev that survive division by |x - x_prev| ~ 10^-acc_prev.
        acc_x = float(-mpmath.log10(delta)) if delta else float(st.dps)
        slope_acc = min(st.acc_prev, min(st.dps, st.dps_prev) - st.acc_prev)
        acc_new = min(acc_x + slope_acc, st.dps) - 1
        if acc_new >= accept:
            st.x = x_new
            break
        if not delta:  # exact at this precision: only more precision helps
            st.dps = st.dps_prev = full
            st.g = eq.mp(st.x, st.dps)
            continue
        st.x_prev, st.g_prev, st.acc_prev, st.dps_prev = st.x, st.g, acc_x, st.dps
        st.x = x_new
        if not 0.5 < st.x < 2.5:
            break
        st.dps = _plan(acc_x, st.dps_prev, acc_new, full, accept)[1]
        st.g = eq.mp(st.x, st.dps)
    return st


def _verify(eq, x: mpmath.mpf, slope: mpmath.mpf, digits: int) -> None:
    """Residual at a second, higher precision, over the slope: raise unless ``digits + 4``."""
    check, dps = digits + 4, digits + GUARD + 7
    with mpmath.workdps(dps):
        if not (slope < 0 and 0.5 < x < 2.5):
            raise VerificationError(
                f"sigma: the secant iteration did not converge for {eq.P} (slope {slope})"
            )
        residual = eq.residual(x, dps)
        error = abs(residual / slope)
        if error > mpmath.mpf(10) ** (-check):
            raise VerificationError(
                f"sigma: root not verified to {digits} digits for {eq.P}: "
                f"residual/slope = {mpmath.nstr(error, 5)} at {dps} digits"
            )


def _solve(eq, digits: int) -> tuple[mpmath.mpf, mpmath.mpf]:
    """Root s of G and the slope G'(s), verified; at ``digits + GUARD`` digits.

    ``eq`` is an :class:`Equation` (the paper's closed form) or a
    :class:`ModelEquation` (any collision model, by quadrature).
    """
    st = _secant(eq, _first_steps(eq, digits), digits)
    try:
        _verify(eq, st.x, st.slope, digits)
    except VerificationError:
        # G is known to absolute accuracy, so a small slope |G'| (d -> 1 together with
        # r -> 1, where G flattens towards the 1D elastic G = 0) costs log10(1/|G'|)
        # digits of the root.  Solve once more with those digits added, and verify.
        loss = _slope_loss(st.slope)
        if loss == 0:
            raise
        st = _secant(eq, _first_steps(eq, digits + loss), digits + loss)
        _verify(eq, st.x, st.slope, digits + loss)
    return st.x, st.slope


def _slope_loss(slope: mpmath.mpf | None) -> int:
    """Digits of the root lost to a slope ``|G'| < 1/10`` (0 if none or no usable slope)."""
    if slope is None or not slope < 0:
        return 0
    with mpmath.workdps(15):
        loss = math.ceil(float(-mpmath.log10(-slope)))
    return loss + 2 if loss > 1 else 0


def _params(d: object, lam: object, r: object) -> Params:
    if isinstance(d, Params):
        return d
    d, lam, r = (_sum_or_text(x, n) for x, n in _named(d, lam, r))
    return Params(d, lam, r)


def _sum_or_text(x: object, name: str) -> object:
    """A sum such as ``"1-1e-3"`` read exactly (as the CLI reads it); anything else as given."""
    if not isinstance(x, str):
        return x
    try:
        exact(x, name)
    except ParameterError:
        return parse_exact(x, name)  # a sum, or the error that names the text
    return x


def _named(d: object, lam: object, r: object) -> tuple:
    return ((d, "d"), (lam, "lam"), (r, "r"))


def _names_model(lam: object, r: object) -> bool:
    """Whether ``(lam, r)`` spell a model other than the paper's: a law of ``r``, ``lam < 0``."""
    if is_law_text(r):
        return True
    try:
        return parse_exact(lam, "lam") < 0
    except ParameterError:
        return False  # Params names the bad value


def _resolve(d: object, lam: object, r: object) -> tuple[CollisionModel, ClosedForm | None]:
    """The collision model of the arguments and, if its root function is Eq. (main), its point.

    ``(d, lam, r)`` and ``Params`` mean the paper's model, or the model they
    spell (a law of ``r`` such as ``"uniform:0.6:0.95"``, ``lam < 0``: read by
    :func:`~cascade_theory.collision.model_from_options`, as the CLI reads
    them); a :class:`~cascade_theory.collision.CollisionModel` in place of ``d``
    (with ``lam`` and ``r`` left out) means that model.  The second value is the
    model's :meth:`~cascade_theory.collision.CollisionModel.closed_form` (the
    paper's ``Params``, or a :class:`~cascade_theory.collision.main_equation.MainParams` for
    soft potentials and power angle laws): those take the paper's path, the
    solver and enclosure of Eq. (main); None means the general path (the model's
    own root function, quadrature unless it has a faster one).
    """
    if is_model(d):
        for name, value in (("lam", lam), ("r", r)):
            if value is not None:
                raise ParameterError(
                    name, value, "None when a collision model is given", "the model holds it"
                )
        return d, d.closed_form()
    if not isinstance(d, Params) and _names_model(lam, r):
        model = model_from_options(d, lam, r)
        return model, model.closed_form()
    P = _params(d, lam, r)
    return PaperModel(P), P


def _shift(model: CollisionModel) -> Fraction:
    """``d + lam`` of the model: sigma = d + lam + s (the rate index, not an angle law's)."""
    return Fraction(model.d) + Fraction(model.lam)


def sigma(d: object, lam: object = None, r: object = None, *, digits: int = 30) -> mpmath.mpf:
    """The tail exponent sigma(d, lam, r), the root of Eq. (main).

    Parameters
    ----------
    d : number or CollisionModel
        Spatial dimension, real ``d >= 1``.  Or a collision model
        (:mod:`cascade_theory.collision`), with ``lam`` and ``r`` left out:
        a model whose root function is Eq. (main)
        (:meth:`~cascade_theory.collision.CollisionModel.closed_form`: the
        paper's :class:`~cascade_theory.collision.PaperModel`, soft potentials,
        power angle laws) takes the paper's path, huge ``d`` included; any
        other model the general path, the same solver on its own root function
        (quadrature of Eq. (root) unless it has a faster one).
    lam : number
        Homogeneity index, ``0 <= lam <= 1``.
    r : number
        Restitution coefficient, ``0 <= r < 1``; decimal strings are exact,
        down to ``1 - r = 1e-300`` and below (the precision grows with the
        digits of ``1 - r``).
    digits : int, optional
        Significant digits wanted (1 to 100000).  The result has relative
        error below ``10**-digits``, verified by a residual evaluated at a
        second precision; it carries a few guard digits, so
        ``mpmath.nstr(sigma(...), digits)`` prints correctly rounded digits.

    Returns
    -------
    mpmath.mpf or numpy.ndarray
        sigma.  For ``d = 1`` exactly ``2 + lam`` (Eq. (sigma-1d)).  If any of
        ``d``, ``lam``, ``r`` is a list, tuple or array, an object array of
        mpf over their broadcast shape, each point solved and verified on its
        own (all points are validated before any is solved).

    Raises
    ------
    ParameterError
        A parameter is out of range.
    VerificationError
        The root could not be verified (never seen in the tested domain).

    Warns
    -----
    InexactInputWarning
        A float parameter agrees with the decimal it prints as to fewer than
        ``digits`` digits (floats are taken as their exact binary value).

    Examples
    --------
    >>> import mpmath
    >>> print(mpmath.nstr(sigma(3, 1, 0, digits=20), 20))  # Sec. V: 5.23365 (3D hard spheres)
    5.2336526144368812942
    >>> print(sigma(1, "0.5", "0.3", digits=10))  # Eq. (sigma-1d): 2 + lam
    2.5
    >>> from cascade_theory.collision import PaperModel
    >>> sigma(PaperModel(3, 1, 0), digits=20) == sigma(3, 1, 0, digits=20)
    True
    >>> [mpmath.nstr(x, 8) for x in sigma(3, 1, ["0", "0.5"], digits=10)]  # one per point
    ['5.2336526', '5.4376951']

    (the first is Sec. V's 5.23365; the tests check d = 3, lam = 1 against the
    elementary closed form of Eq. (main) to 2000 digits.)
    """
    digits = check_digits(digits)
    if any(isinstance(x, (list, tuple, np.ndarray)) for x in (d, lam, r)):
        return _sigma_array(d, lam, r, digits)
    model, P = _resolve(d, lam, r)
    warn_inexact({"d": d, "lam": lam, "r": r}, digits)
    return _sigma_point(model, P, digits)


def _sigma_array(d: object, lam: object, r: object, digits: int) -> np.ndarray:
    """The exponent at each point of the broadcast ``(d, lam, r)``, all validated first."""
    # numpy arrays keep their dtype (a float32 carries 7 digits), the rest become objects
    arrays = np.broadcast_arrays(
        *(x if isinstance(x, np.ndarray) else np.asarray(x, dtype=object) for x in (d, lam, r))
    )
    points = {idx: [a[idx] for a in arrays] for idx in np.ndindex(arrays[0].shape)}
    points = {idx: (_resolve(*values), values) for idx, values in points.items()}
    for _, values in points.values():
        warn_inexact(dict(zip(("d", "lam", "r"), values, strict=True)), digits, stacklevel=4)
    out = np.empty(arrays[0].shape, dtype=object)
    for idx, ((model, P), _) in points.items():
        out[idx] = _sigma_point(model, P, digits)
    return out


def _sigma_point(model: CollisionModel, P: ClosedForm | None, digits: int) -> mpmath.mpf:
    """The exponent of one model: Eq. (main) if that is its root function, else the general path.

    ``sigma = d + lam + s`` with the model's own ``d + lam`` (a power angle law
    solves Eq. (main) at its effective index but keeps its rate index).
    """
    out = digits + 3
    if P is None:
        return _sigma_general(model, digits)
    eq = Equation(P)
    if eq.one_d:
        # Eq. (sigma-1d): p^(sigma-1-lam) + q^(sigma-1-lam) = 1 at sigma = 2 + lam,
        # verified exactly because p + q = 1.
        if P.p + P.q != 1:  # pragma: no cover - Params guarantees it
            raise VerificationError("p + q != 1")
        with mpmath.workdps(out):
            return to_mpf(_shift(model) + 1)
    s, _ = _solve(eq, digits)
    with mpmath.workdps(out + eq.extra):
        value = to_mpf(_shift(model)) + s
    with mpmath.workdps(out):
        return +value


def _sigma_general(model: CollisionModel, digits: int) -> mpmath.mpf:
    """The exponent of any collision model: the secant solver on its quadrature (Eq. (root))."""
    eq = ModelEquation(model)
    s, _ = _solve(eq, digits)
    with mpmath.workdps(digits + 3 + eq.extra):
        value = to_mpf(Fraction(model.d) + Fraction(model.lam)) + s
    with mpmath.workdps(digits + 3):
        return +value


def sigma_excess(
    d: object, lam: object = None, r: object = None, *, digits: int = 30
) -> mpmath.mpf:
    """``s = sigma - d - lam`` to ``digits`` significant digits (the root of Eq. (main) in s).

    The same verified root as :func:`sigma` (arguments as there), kept apart
    from ``d + lam``: at huge ``d`` the printed sigma is ``d + lam`` to its
    digits, and ``s`` (between 1 and 2, Sec. V) is the informative part.

    Examples
    --------
    >>> import mpmath
    >>> print(mpmath.nstr(sigma_excess(3, 1, 0, digits=15), 15))  # 5.23365... - 4
    1.23365261443688
    >>> print(mpmath.nstr(sigma_excess("1e400", 1, 0, digits=12), 12))  # sigma = 1e400 + 2.99...
    1.99761768214
    """
    digits = check_digits(digits)
    model, P = _resolve(d, lam, r)
    warn_inexact({"d": d, "lam": lam, "r": r}, digits)
    eq = ModelEquation(model) if P is None else Equation(P)
    if eq.one_d:  # Eq. (sigma-1d): sigma = 2 + lam, s = 1 exactly
        with mpmath.workdps(digits + 3):
            return mpmath.mpf(1)
    s, _ = _solve(eq, digits)
    with mpmath.workdps(digits + 3):
        return +s


def _shifted(sigma: object, model: CollisionModel, extra: int, digits: int) -> mpmath.mpf:
    """``s = sigma - d - lam`` at the precision the evaluations need."""
    with mpmath.workdps(digits + GUARD + extra):
        return mpmath.mpf(sigma) - to_mpf(Fraction(model.d) + Fraction(model.lam))


def root_function(
    sigma: object, d: object, lam: object = None, r: object = None, *, digits: int = 30
) -> mpmath.mpf:
    """The normalised angular average G(s), s = sigma - d - lam (Eqs. (root), (main)).

    ``G = <(alpha^s + beta^s - 1) mu^(lam/2)> / <mu^(lam/2)>``, evaluated in
    closed form with 2F1 and Gamma functions, to ``digits`` correct digits
    (absolute; ``|G| <= 1``), verified at a second precision.  With a collision
    model without the closed form in place of ``d``, its quadrature of Eq. (root)
    (:func:`root_function_quad`).

    Examples
    --------
    >>> import mpmath
    >>> print(mpmath.nstr(root_function(3, 1, 1, "0.5", digits=15), 15))  # 1D, s = 1: q + p - 1
    0.0
    >>> root_function(4, 2, 0, 0, digits=15) < 0  # s = 2: M_2 <= 0 (Sec. IV B)
    True
    """
    digits = check_digits(digits)
    model, P = _resolve(d, lam, r)
    warn_inexact({"sigma": sigma, "d": d, "lam": lam, "r": r}, digits)
    if P is None:
        return root_function_quad(sigma, model, digits=digits)
    eq = Equation(P)
    s = _shifted(sigma, model, eq.extra, digits)
    return _two_precisions(lambda dps: eq.mp(s, dps), digits, "root_function")


def root_function_quad(
    sigma: object, d: object, lam: object = None, r: object = None, *, digits: int = 20
) -> mpmath.mpf:
    """G(s) by quadrature of the event average, Eq. (root), verified at two precisions.

    An independent cross-check of :func:`root_function`: no 2F1 and no Gamma
    function, only ``alpha``, ``beta`` (Eq. (sp)) and the angular weight of
    Eq. (g), through the model's
    :meth:`~cascade_theory.collision.CollisionModel.root_function_quad`
    (the paper's model removes the endpoint singularities by substitution, see
    :meth:`~cascade_theory.collision.PaperModel.event_average_mp`).  ``d`` may
    be a collision model (then ``lam`` and ``r`` are left out).  Slow; meant
    for tests and for models without a closed form, at moderate ``digits``.

    Examples
    --------
    >>> import mpmath
    >>> g1 = root_function_quad(4, 2, 1, 0, digits=15)
    >>> g2 = root_function(4, 2, 1, 0, digits=15)  # Eq. (main), the closed form
    >>> abs(g1 - g2) < 1e-14
    True
    """
    digits = check_digits(digits)
    model, P = _resolve(d, lam, r)
    warn_inexact({"sigma": sigma, "d": d, "lam": lam, "r": r}, digits)
    extra = Equation(P).extra if P is not None else ModelEquation(model).extra
    s = _shifted(sigma, model, extra, digits)

    def average(dps: int) -> mpmath.mpf:
        with mpmath.workdps(dps + GUARD):
            return model.root_function_quad(s, dps)

    return _two_precisions(average, digits, "root_function_quad")


def _two_precisions(fn, digits: int, name: str) -> mpmath.mpf:
    """Evaluate ``fn(dps)`` at two precisions; return it if they agree to ``digits``."""
    return at_two_precisions(fn, digits, name, guard=GUARD)


def sigma_bounds(d: object, lam: object) -> tuple[Fraction, Fraction]:
    """The paper's bounds ``(d + 1 + lam, d + 2 + lam)`` on sigma (Sec. V), exactly.

    Examples
    --------
    >>> sigma_bounds(2, "0.5")
    (Fraction(7, 2), Fraction(9, 2))
    """
    P = Params(d, lam, 0)
    warn_inexact({"d": d, "lam": lam}, None)  # the bounds are exact
    return P.d + 1 + P.lam, P.d + 2 + P.lam


def quasi_elastic_kappa(d: object, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """Slope kappa(d, lam) of sigma = d + 2 + lam - kappa (1 - r) + O((1 - r)^2).

    Expanding G(s; p) about the elastic root s = 2, p = 0: ``dG/dp = -2 R(2)``
    with ``R(2) = (lam+1)/(d+lam)`` (from ``q^s``; the 2F1 depends on ``p``
    only through ``p^2`` and ``p^(d-1+s)``), and ``dG/ds`` follows from Gauss's
    sum 2F1(a, b; c; 1) = Gamma(c) Gamma(c-a-b) / [Gamma(c-a) Gamma(c-b)] and
    the digamma function psi.  With ``c = (d + lam)/2``,

        kappa = 2 (lam + 1) / [ (lam + 1) (psi(c + 1) - psi((lam + 3)/2))
                                + (d - 1) (psi(c + 1) - psi((d + 1)/2)) ].

    kappa diverges like 1/(d - 1) as d -> 1: the limits d -> 1 and r -> 1 do
    not commute (Sec. V).  Derived here, not printed in the paper; checked in
    the tests against the exact exponent at 1 - r down to 1e-12.

    Examples
    --------
    >>> import mpmath
    >>> print(mpmath.nstr(quasi_elastic_kappa(3, 0, digits=15), 15))  # = 1/(2 (1 - ln 2))
    1.62944567663546
    """
    digits = check_digits(digits)
    P = Params(d, lam, 0)
    warn_inexact({"d": d, "lam": lam}, digits)
    if P.d == 1:
        _refuse_kappa_at_d1(d)

    def kappa(dps: int) -> mpmath.mpf:
        extra = fraction_digits(P.d - 1) if P.d < 2 else 0
        with mpmath.workdps(dps + extra):
            d_, lam_ = to_mpf(P.d), to_mpf(P.lam)
            c1 = to_mpf((P.d + P.lam) / 2 + 1)
            den = (lam_ + 1) * (mpmath.digamma(c1) - mpmath.digamma((lam_ + 3) / 2)) + (d_ - 1) * (
                mpmath.digamma(c1) - mpmath.digamma((d_ + 1) / 2)
            )
            return 2 * (lam_ + 1) / den

    return _two_precisions(kappa, digits, "quasi_elastic_kappa")


def _refuse_kappa_at_d1(d: object) -> None:
    """Refuse d = 1 for kappa: it diverges there (non-commuting limits)."""
    raise ParameterError(
        "d",
        d,
        "d > 1",
        "kappa(d, lam) diverges as d -> 1: in one dimension sigma = 2 + lam for every r",
    )


def sigma_quasi_elastic(d: object, lam: object, r: object, *, digits: int = 30) -> mpmath.mpf:
    """Leading quasi-elastic behaviour ``d + 2 + lam - kappa(d, lam) (1 - r)``.

    Examples
    --------
    >>> import mpmath
    >>> approx = sigma_quasi_elastic(3, 0, "0.999999", digits=20)
    >>> exact = sigma(3, 0, "0.999999", digits=20)
    >>> abs(approx - exact) < 1e-10   # the remainder is O((1 - r)^2)
    True
    """
    digits = check_digits(digits)
    P = Params(d, lam, r)
    warn_inexact({"d": d, "lam": lam, "r": r}, digits)
    kappa = quasi_elastic_kappa(P.d, P.lam, digits=digits + 5)
    with mpmath.workdps(digits + 5 + fraction_digits(1 - P.r)):
        value = to_mpf(P.d + 2 + P.lam) - kappa * to_mpf(1 - P.r)
    with mpmath.workdps(digits + 3):
        return +value


@dataclass(frozen=True)
class Enclosure:
    """A certified interval ``[lower, upper]`` that contains sigma.

    Attributes
    ----------
    lower, upper : mpmath.mpf
        Exact binary endpoints.  Arb ball arithmetic proved
        ``G(lower - d - lam) > 0 > G(upper - d - lam)``; as G is continuous and
        strictly decreasing, sigma lies strictly between them (or equals both
        when ``lower == upper``, the exact 1D case).
    digits : int
        Requested relative width ``(upper - lower)/lower <= 10**-digits``.
    method : str
        How the enclosure was proved.
    """

    lower: mpmath.mpf
    upper: mpmath.mpf
    digits: int
    method: str

    @property
    def rel_width(self) -> mpmath.mpf:
        """Relative width ``(upper - lower) / lower``."""
        with mpmath.workdps(30):
            return (self.upper - self.lower) / self.lower

    @property
    def midpoint(self) -> mpmath.mpf:
        """``(lower + upper) / 2``, exactly (a binary number)."""
        return mpmath.ldexp(mpmath.fadd(self.lower, self.upper, exact=True), -1)

    @property
    def width(self) -> mpmath.mpf:
        """``upper - lower``, exactly."""
        return mpmath.fsub(self.upper, self.lower, exact=True)

    def rounded(self, digits: int) -> str | None:
        """The decimal of ``digits`` significant digits that both endpoints round to, or None.

        Rounding is to nearest, half to even, on the exact endpoints: a string
        returned here is the correctly rounded value of every number in the
        interval, sigma included.

        Examples
        --------
        >>> enc = Enclosure(mpmath.mpf("3.25"), mpmath.mpf("3.375"), 1, "example")
        >>> enc.rounded(1), enc.rounded(2)
        ('3', None)
        """
        digits = check_digits(digits)
        low = decimal_nearest(self.lower, digits)
        return low if low == decimal_nearest(self.upper, digits) else None

    @property
    def certified_digits(self) -> str:
        """The longest correctly rounded decimal the enclosure proves (see :meth:`rounded`).

        Examples
        --------
        >>> Enclosure(mpmath.mpf("3.25"), mpmath.mpf("3.375"), 1, "example").certified_digits
        '3'
        """
        for n in range(max(self.digits, 1) + 3, 0, -1):
            text = self.rounded(n)
            if text is not None:
                return text
        return ""

    def contains(self, x: object) -> bool:
        """Whether ``lower <= x <= upper`` (x compared exactly)."""
        if isinstance(x, mpmath.mpf):
            return bool(self.lower <= x <= self.upper)  # mpf comparisons are exact
        value = exact(x, "x")
        return exact(self.lower, "lower") <= value <= exact(self.upper, "upper")

    def __repr__(self) -> str:
        """The ends to enough digits to tell them apart (two past the first that differs).

        Examples
        --------
        >>> upper = mpmath.fadd(1, mpmath.ldexp(1, -80), exact=True)  # 1 + 8.3e-25
        >>> repr(Enclosure(mpmath.mpf(1), upper, 24, "ex")).split(", digits")[0]
        "Enclosure(lower=mpf('1.0'), upper=mpf('1.00000000000000000000000083')"
        """
        n = 17
        if self.lower != self.upper:
            with mpmath.workdps(30):
                top = max(abs(self.lower), abs(self.upper))
                n = max(n, int(mpmath.ceil(mpmath.log10(top / self.width))) + 2)
        with mpmath.workdps(n + 5):
            ends = [repr(mpmath.nstr(x, n)) for x in (self.lower, self.upper)]
        return (
            f"Enclosure(lower=mpf({ends[0]}), upper=mpf({ends[1]}), digits={self.digits!r}, "
            f"method={self.method!r})"
        )

    def __str__(self) -> str:
        n = self.digits + 3
        return f"[{mpmath.nstr(self.lower, n)}, {mpmath.nstr(self.upper, n)}]"

    def _repr_html_(self) -> str:
        from ..outputs.notebook import enclosure_html

        return enclosure_html(self)

    def _repr_latex_(self) -> str:
        from ..outputs.notebook import enclosure_latex

        return enclosure_latex(self)


def sigma_enclosure(
    d: object, lam: object = None, r: object = None, *, digits: int = 30
) -> Enclosure:
    """A certified enclosure of sigma with relative width at most ``10**-digits``.

    The candidate root comes from :func:`sigma`; the proof is independent of
    it: python-flint (Arb) evaluates G at the two endpoints in ball arithmetic
    and shows the signs differ.  The Arb precision starts at
    ``digits + GUARD`` plus the digits lost near ``z = 1`` and ``d = 1`` and
    is doubled (up to five times) while a sign is undecided.

    ``d`` may be a collision model.  One whose root function is Eq. (main)
    (:meth:`~cascade_theory.collision.CollisionModel.closed_form`: soft
    potentials, power angle laws) takes exactly the paper's proof, huge ``d``
    included; any other with an Arb root function
    (:meth:`~cascade_theory.collision.CollisionModel.root_function_arb`: every
    law of r, species mixtures through their Perron root ``rho(T(s)) - 1``)
    the same sign-change proof on that function; the others (a user's angle
    function) raise :class:`NotImplementedError` (their root function is a
    quadrature, and no Arb bound of the quadrature error is implemented).

    Examples
    --------
    >>> from cascade_theory.collision.species import SpeciesMixture
    >>> mix = SpeciesMixture(3, 1, "0.5", [1, 10], ["0.5", "0.5"])
    >>> sigma_enclosure(mix, digits=15).contains(sigma(mix, digits=20))
    True
    >>> enc = sigma_enclosure(2, 1, 0, digits=20)
    >>> enc.contains(sigma(2, 1, 0, digits=25))
    True
    >>> enc.rel_width <= 1e-20
    True
    """
    digits = check_digits(digits)
    model, P = _resolve(d, lam, r)
    warn_inexact({"d": d, "lam": lam, "r": r}, digits)
    if P is None:
        return _model_enclosure(model, digits)
    eq = Equation(P)
    shift = _shift(model)
    dps = digits + GUARD + eq.extra
    prec = int(3.33 * dps) + 10
    if eq.one_d:  # exact: G(1) = q + p - 1 = 0 (Eq. (sigma-1d))
        exact_value = shift + 1
        lo, hi = _outward(exact_value, exact_value, prec)
        return Enclosure(lo, hi, digits, "exact: p + q = 1 (Eq. (sigma-1d))")
    low, high = shift + 1, shift + 2
    if _bounds_suffice(shift, digits):  # huge d: the bounds suffice
        lo, hi = _outward(low, high, prec)
        return Enclosure(lo, hi, digits, "the bounds d + 1 + lam <= sigma <= d + 2 + lam (Sec. V)")
    dps += ARB_GUARD + dps // 60  # Arb's bound on 2F1 costs digits: else dps would double
    what = str(P)
    if eq.series:  # the candidate from the same series (sigma's 2F1 may not converge)
        center = _illinois_root(eq.arb, (P.d + P.lam) / 2, shift, digits + 4, dps)
        name = "Eq. (main), its 2F1 summed with a proved tail bound"
        return _sign_change(eq.arb, center, shift, digits, dps, 6, what, name)
    center = sigma(model, digits=digits + 4)
    return _sign_change(eq.arb, center, shift, digits, dps, 6, what, "Eq. (main)")


def _illinois_root(G, c: Fraction, shift: Fraction, digits: int, dps: int) -> mpmath.mpf:
    """``shift + s`` with ``G(s) = 0`` on [1, 2] (Sec. V's bounds) by the Illinois method.

    Only the candidate for the sign-change proof: ``H(s) = c^(s/2) G(s)`` (the
    same root and signs; G itself falls like ``c^(-s/2)`` through the gamma
    ratio of Eq. (main), which would make regula falsi crawl) is evaluated at
    the midpoints of its Arb balls, at ``dps`` digits.  The bracket shrinks
    superlinearly (Illinois: regula falsi with the stale end's value halved)
    until it is below ``10^-digits`` relative to sigma.
    """
    with arb_workdps(dps):
        half_log_c = to_arb(c).log() / 2
        H = lambda s: (G(s) * (s * half_log_c).exp()).mid()  # noqa: E731
        a, b = flint.arb(1), flint.arb(2)
        ga, gb = H(a), H(b)
        tol = flint.arb(10) ** (-digits) * (to_arb(shift) + 2)
        side = 0
        for _ in range(400):
            if not ga > 0 > gb:  # never seen: Sec. V puts the root inside [1, 2]
                raise VerificationError(
                    f"sigma_enclosure: no sign change of G on [1, 2] ({ga}, {gb})"
                )
            m = ((a * gb - b * ga) / (gb - ga)).mid()
            if not a < m < b:
                m = ((a + b) / 2).mid()
            gm = H(m)
            if gm > 0:
                a, ga, gb = m, gm, gb / 2 if side == 1 else gb
                side = 1
            else:
                b, gb, ga = m, gm, ga / 2 if side == -1 else ga
                side = -1
            if b - a < tol or gm == 0:
                break
        root = to_arb(shift) + m
    with mpmath.workdps(dps):
        return arb_to_mpf(root)


def _sign_change(G_arb, center, shift, digits: int, dps: int, tries: int, what: str, name: str):
    """Prove ``G(lower - shift) > 0 > G(upper - shift)`` in Arb around the solver's ``center``.

    ``lower, upper = center (1 -+ 0.45 10^-digits)`` (exact binary numbers); the
    Arb precision doubles, at most ``tries`` times, until both signs are decided.
    """
    with mpmath.workdps(digits + 8):
        half = center * mpmath.mpf(10) ** (-digits) * mpmath.mpf("0.45")
        lower, upper = center - half, center + half  # exact binary numbers
    return _signs_at(G_arb, lower, upper, shift, digits, dps, tries, what, name)


def _signs_at(G_arb, lower, upper, shift, digits: int, dps: int, tries: int, what: str, name: str):
    """Prove ``G(lower - shift) > 0 > G(upper - shift)`` in Arb at exact binary ``lower, upper``.

    The Arb precision starts at ``dps`` digits and doubles, at most ``tries`` times,
    until both signs are decided.
    """
    for _ in range(tries):
        with arb_workdps(dps):
            g_lo = G_arb(to_arb(lower) - to_arb(shift))
            g_hi = G_arb(to_arb(upper) - to_arb(shift))
            if g_lo > 0 and g_hi < 0:
                return Enclosure(
                    lower, upper, digits, f"Arb sign change of {name} at {flint.ctx.prec} bits"
                )
            if g_lo < 0 or g_hi > 0:  # decided, but wrong: the candidate is off
                raise VerificationError(
                    f"sigma_enclosure: G has the same sign at both ends for {what}"
                )
        dps *= 2
    raise VerificationError(
        f"sigma_enclosure: signs undecided at {dps // 2} digits for {what} "
        f"(G(lower) = {g_lo}, G(upper) = {g_hi})"
    )


def _bounds_suffice(shift: Fraction, digits: int) -> bool:
    """Whether ``[shift + 1, shift + 2]`` (Sec. V's bounds) is already ``digits`` digits wide.

    Examples
    --------
    >>> _bounds_suffice(Fraction(10**17 + 1), 15), _bounds_suffice(Fraction(10**17 + 1), 17)
    (True, False)
    """
    low, high = shift + 1, shift + 2
    return 10 * (high - low) <= 4 * low / Fraction(10) ** digits


def _outward(low: Fraction, high: Fraction, prec: int) -> tuple[mpmath.mpf, mpmath.mpf]:
    """``low`` rounded down and ``high`` rounded up to binary numbers of ``prec`` bits."""
    rnd = mpmath.libmp
    lo = mpmath.mp.make_mpf(rnd.from_rational(low.numerator, low.denominator, prec, "f"))
    hi = mpmath.mp.make_mpf(rnd.from_rational(high.numerator, high.denominator, prec, "c"))
    return lo, hi


def _model_enclosure(model: CollisionModel, digits: int) -> Enclosure:
    """Arb sign change of the model's root function around the solver's value.

    The path of :func:`sigma_enclosure` for collision models without the
    closed form of Eq. (main): any model with an Arb root function
    (:meth:`~cascade_theory.collision.CollisionModel.root_function_arb`: a
    closed form, an integral proved by ``flint.acb.integral``, a species
    mixture's Perron root) is certified by the same sign change;
    the others raise :class:`NotImplementedError` (their root function is a
    quadrature, and no Arb bound of the quadrature error is implemented).
    """
    try:
        model.root_function_arb(flint.arb(1))
    except NotImplementedError as exc:
        raise NotImplementedError(
            f"sigma_enclosure: no certified enclosure for {model!r}: {exc}; use sigma(model) "
            "for a verified, uncertified value"
        ) from None
    eq = ModelEquation(model)
    dps = digits + GUARD + eq.extra
    shift = _shift(model)
    if _bounds_suffice(shift, digits):
        # Huge d: Sec. V's bounds are already ``digits`` digits wide, as on the paper's
        # path; here they are proved for the model itself, by the signs of its Arb root
        # function at (the outward roundings of) s = 1 and s = 2.
        lower, upper = _outward(shift + 1, shift + 2, int(3.33 * dps) + 10)
        name = f"{model.name} at s = 1 and s = 2 (the bounds d + 1 + lam, d + 2 + lam of Sec. V)"
        return _signs_at(
            model.root_function_arb, lower, upper, shift, digits, dps, 5, repr(model), name
        )
    center = sigma(model, digits=digits + 4)
    return _sign_change(
        model.root_function_arb, center, shift, digits, dps, 5, repr(model), model.name
    )


def sigma_certified_digits(
    d: object, lam: object = None, r: object = None, *, digits: int = 30
) -> tuple[str, Enclosure]:
    """The exponent sigma correctly rounded to ``digits`` significant digits, with its proof.

    Ziv's strategy: an enclosure a little narrower than asked
    (:func:`sigma_enclosure` at ``digits + 2``) usually lies inside one
    rounding interval; when it straddles a rounding boundary it is tightened
    (``digits + 10``, then twice the extra digits each time) until both
    endpoints round to the same ``digits``-digit decimal.  The returned string
    then is the correctly rounded value of sigma (to nearest, half to even),
    proved by the returned enclosure; it always has exactly ``digits``
    significant digits, trailing zeros included.

    Returns
    -------
    (str, Enclosure)
        The decimal and the enclosure whose endpoints both round to it.

    Raises
    ------
    VerificationError
        No agreement after 2000 extra digits (sigma would have to lie within
        ``10^-(digits + 2000)`` of a rounding boundary).
    NotImplementedError
        For collision models without an Arb root function (see :func:`sigma_enclosure`).

    Examples
    --------
    >>> text, enc = sigma_certified_digits(2, 0, 0, digits=15)
    >>> text  # the 2D Maxwell value, 3.19520 in Sec. V of the paper
    '3.19520213301578'
    >>> enc.rounded(15) == text
    True
    """
    digits = check_digits(digits)
    model, _ = _resolve(d, lam, r)
    warn_inexact({"d": d, "lam": lam, "r": r}, digits)
    extra = 2
    while True:
        enc = sigma_enclosure(model, digits=digits + extra)
        text = enc.rounded(digits)
        if text is not None:
            return text, enc
        if extra >= 2000:
            raise VerificationError(
                f"sigma_certified_digits: the enclosure {enc} still straddles a rounding "
                f"boundary at {digits} digits after {extra} extra digits"
            )
        extra = 10 if extra == 2 else 2 * extra


def sigma_species_certified(model: CollisionModel, digits: int = 20) -> tuple[str, Enclosure]:
    """The exponent sigma of a mixture correctly rounded to ``digits`` digits, Arb-proved.

    The common certification path: :func:`~cascade_theory.sigma_certified_digits`
    on the mixture (its Arb root function ``rho(T(s)) - 1``,
    :meth:`~cascade_theory.collision.SpeciesMixture.root_function_arb`), Ziv's strategy included.

    Returns
    -------
    (str, Enclosure)
        The decimal and the :class:`~cascade_theory.Enclosure` that proves it.

    Examples
    --------
    >>> from cascade_theory.collision import SpeciesMixture
    >>> text, enc = sigma_species_certified(SpeciesMixture(2, 0, 0, [1], [1]), digits=15)
    >>> text  # one species: the 2D Maxwell value of Eq. (main), 3.19520 in Sec. V
    '3.19520213301578'
    """
    return sigma_certified_digits(model, digits=digits)
