"""Eq. (main), the one home of its closed form: mpmath, Arb, the double-precision start.

With Euler's integral for 2F1 the normalised angular average of Eq. (root) is, exactly,

    G(s) = q^s R(s) + 2F1(-s/2, (lam+1)/2; (d+lam)/2; 1 - p^2) - 1,
    R(s) = Gamma((s+lam+1)/2) Gamma((d+lam)/2)
           / [Gamma((s+lam+d)/2) Gamma((lam+1)/2)],

which is Eq. (main) multiplied through by ``q^s``.  Euler's integral needs only
``<mu^(lam/2)>`` to be finite, that is ``lam > -1``: the same closed form serves the
paper's model (``0 <= lam <= 1``), soft potentials (``-1 < lam < 0``,
:class:`~cascade_theory.collision.SoftPotentialModel`) and power angle laws at their
effective index ``lam + 2k`` (:class:`~cascade_theory.collision.AngleModel`, which may
exceed 1).  :class:`MainEquation` evaluates it for one :class:`MainParams` point; the
solver (:mod:`cascade_theory.driven.exponent`) and every model with this root function use it.

Numerics (see :mod:`cascade_theory.driven.exponent` for the solver)
-----------------------------------------------------------
* mpmath below ``ARB_FROM`` digits, Arb's 2F1 (its radius checked) above;
* from ``d = SERIES_D`` on the 2F1 - 1 is summed with a proved geometric tail
  (:func:`hyp2f1_minus_one_arb`): Arb's 2F1 is NaN or very slow there;
* where Arb's 2F1 cannot give a ball (``c - a - b = (d - 1 + s)/2`` an integer, or
  within a rounding of one: its connection formula has poles there) the power series
  in ``z`` with a proved tail bound (:func:`hyp2f1_series_arb`) takes over while
  ``z = 1 - p^2`` is not too close to 1; otherwise the non-finite ball is returned
  as it is (callers raise their precision and finally raise), never a wrong one.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

import flint
import mpmath

from ..core.float_start import bracket_root, hyp2f1_near_one
from ..core.params import ParameterError, check_dimension, check_restitution, exact
from ..core.precision import VerificationError, arb_workdps, fraction_digits, to_arb, to_mpf

__all__ = [
    "ARB_FROM",
    "ARB_GUARD",
    "FLOAT_D",
    "MEAN_SERIES_MAX_TERMS",
    "RISING_MAX",
    "SERIES_D",
    "SERIES_MAX_TERMS",
    "MainEquation",
    "MainParams",
    "closed_form_extra_digits",
    "hyp2f1_arb",
    "hyp2f1_mean_minus_one_arb",
    "hyp2f1_mean_minus_one_mp",
    "hyp2f1_minus_one_arb",
    "hyp2f1_series_arb",
    "log10_ceil",
    "main_equation",
    "main_root_arb",
    "main_root_mp",
]

FLOAT_D = 10**15
"""Largest d for the double-precision start: beyond, ``s + lam + d`` rounds s away in a double."""

ARB_FROM = 300
"""Digits from which :class:`MainEquation` evaluates 2F1 with Arb (faster than mpmath above)."""

RISING_MAX = 256
"""Odd ``d`` up to ``2 RISING_MAX + 1``: Eq. (main)'s gamma ratio in Arb as a rising factorial."""

ARB_GUARD = 20
"""Extra digits for Arb, plus ``dps // 60``: its bound on 2F1 costs about 12 + dps/100 digits."""

SERIES_D = 10**16
"""From this d on the enclosure sums the 2F1 of Eq. (main) itself (:func:`hyp2f1_minus_one_arb`):
Arb's 2F1 at ``c = (d + lam)/2`` this large is NaN (d >= 1e20) or very slow (43 s at 30 digits,
d = 1e16), while the series gains ``log10(c)`` digits a term."""

SERIES_MAX_TERMS = 200000
"""Most terms :func:`hyp2f1_series_arb` sums (about ``prec / log2(1/z)`` are needed)."""


@dataclass(frozen=True)
class MainParams:
    """One point ``(d, lam, r)`` of Eq. (main): ``d >= 1``, ``lam > -1``, ``0 <= r < 1``, exact.

    The paper's :class:`~cascade_theory.core.params.Params` restricted to ``0 <= lam <= 1``
    has the same attributes; this one takes every index Euler's integral allows
    (soft potentials, the effective index of a power angle law).

    Examples
    --------
    >>> P = MainParams(3, "-0.5", "0.5")
    >>> P.lam, P.p, P.q
    (Fraction(-1, 2), Fraction(1, 4), Fraction(3, 4))
    >>> MainParams(3, -1, 0)
    Traceback (most recent call last):
    ...
    cascade_theory.core.params.ParameterError: lam = -1 is out of range: allowed lam > -1 (...)
    """

    d: Fraction
    lam: Fraction
    r: Fraction

    def __init__(self, d: object, lam: object, r: object) -> None:
        d_, lam_, r_ = check_dimension(d), exact(lam, "lam"), check_restitution(r)
        if lam_ <= -1:
            raise ParameterError(
                "lam", lam, "lam > -1", "<mu^(lam/2)> diverges at grazing impacts for lam <= -1"
            )
        object.__setattr__(self, "d", d_)
        object.__setattr__(self, "lam", lam_)
        object.__setattr__(self, "r", r_)

    @property
    def p(self) -> Fraction:
        """Collision parameter ``p = (1 - r)/2`` (Eq. (rule-1d))."""
        return (1 - self.r) / 2

    @property
    def q(self) -> Fraction:
        """Collision parameter ``q = 1 - p`` (Eq. (rule-1d))."""
        return 1 - self.p


def log10_ceil(x: Fraction) -> int:
    """``ceil(log10(x))`` for ``x >= 1``, also beyond the float range (``d = 1e400``).

    Examples
    --------
    >>> log10_ceil(Fraction(10**400)), log10_ceil(Fraction(3))
    (400, 1)
    """
    if x < FLOAT_D:
        return math.ceil(math.log10(x))
    return math.ceil(math.log10(x.numerator) - math.log10(x.denominator))  # exact ints


def closed_form_extra_digits(d: Fraction, p: Fraction) -> int:
    """Digits lost in Eq. (main): ``z = 1 - p^2`` near 1, ``d`` near 1, ``log10(d)`` for large d.

    Examples
    --------
    >>> closed_form_extra_digits(Fraction(3), Fraction(1, 2))
    4
    >>> closed_form_extra_digits(Fraction(10**400), Fraction(1, 4))  # no float overflow
    404
    """
    extra = fraction_digits(p * p) + 2 if p else 2
    if d != 1:
        extra += fraction_digits(d - 1) if d < 2 else 0
        extra += log10_ceil(d)
    return extra


class MainEquation:
    """The root function G(s) of Eq. (main) for one parameter point, in three arithmetics.

    ``P`` is a :class:`MainParams` or the paper's :class:`~cascade_theory.core.params.Params`
    (anything with exact ``d``, ``lam``, ``p``, ``q``).

    Examples
    --------
    >>> eq = MainEquation(MainParams(3, 1, 0))  # 3D hard spheres, r = 0: q = 1/2, z = 3/4
    >>> import mpmath
    >>> print(mpmath.nstr(eq.mp(mpmath.mpf(2), 20), 15))  # s = 2: q^2 R(2) - b z / c = 1/8 - 3/8
    -0.25
    """

    def __init__(self, P) -> None:
        self.P = P
        self.one_d = P.d == 1
        self.series = not self.one_d and P.d >= SERIES_D
        """From ``SERIES_D`` on the 2F1 is summed with a proved tail (mpmath's may not converge)."""
        self.w = P.p * P.p  # 1 - z, exact
        small_b = fraction_digits((P.lam + 1) / 2) if P.lam < 0 else 0  # G = O(b) as lam -> -1
        self.extra = closed_form_extra_digits(P.d, P.p) + small_b
        """Digits lost to representing z, d - 1, to cancellation in 2F1 - 1 and to a small b."""
        self._cache: dict[int, tuple] = {}

    # -- mpmath ---------------------------------------------------------------
    def _constants(self, prec: int) -> tuple:
        """The s-independent mpf constants at binary precision ``prec``, cached."""
        cached = self._cache.get(prec)
        if cached is None:
            P = self.P
            p, q = to_mpf(P.p), to_mpf(P.q)
            if self.one_d:
                cached = (p, q)
            else:
                b = to_mpf((P.lam + 1) / 2)
                c = to_mpf((P.d + P.lam) / 2)
                cached = (
                    q,
                    to_mpf(P.lam + 1),
                    to_mpf(P.lam + P.d),
                    b,
                    c,
                    to_mpf(1 - self.w),  # z, rounded once from the exact value
                )
            self._cache[prec] = cached
        return cached

    def mp(self, s: mpmath.mpf, dps: int) -> mpmath.mpf:
        """G(s) with about ``dps`` correct digits (absolute, since |G| <= 1).

        From ``ARB_FROM`` digits on, Arb's 2F1 (faster than mpmath's there) with
        its ball radius checked against ``10^-dps``; mpmath's otherwise, or when
        the ball is too wide (``c - a - b`` near an integer); Arb's again where
        mpmath's series does not converge (``c = (d + lam)/2`` beyond about 1e6).
        """
        if (dps >= ARB_FROM or self.series) and not self.one_d:
            ball = self._ball(s, dps)
            if ball is not None:
                with mpmath.workdps(dps + self.extra):
                    return arb_to_mpf(ball.mid())
        with mpmath.workdps(dps + self.extra):
            try:
                return self.value_mp(mpmath.mpf(s))
            except mpmath.libmp.NoConvergence:  # mpmath's 2F1 at large c (1e6 < d < 1e16)
                ball = None if self.one_d else self._ball(s, dps)
                if ball is None:
                    raise VerificationError(
                        f"G({mpmath.nstr(s, 8)}) of {self.P!r}: neither mpmath's 2F1 "
                        f"nor Arb's reaches {dps} digits"
                    ) from None
                return arb_to_mpf(ball.mid())

    def value_mp(self, s: mpmath.mpf) -> mpmath.mpf:
        """G(s) by mpmath at the current mpmath precision (no guard digits added)."""
        if self.one_d:
            p, q = self._constants(mpmath.mp.prec)
            return q**s + p**s - 1  # Eq. (root) with mu = 1: alpha = q, beta = p
        q, _lam1, _lamd, b, c, z = self._constants(mpmath.mp.prec)
        R = self._gamma_ratio(s)
        return q**s * R + mpmath.hyp2f1(-s / 2, b, c, z) - 1  # Eq. (main)

    def gamma_ratio_mp(self, s: mpmath.mpf) -> mpmath.mpf:
        """``R(s)`` of Eq. (main) at the current mpmath precision (see :meth:`_gamma_ratio`).

        It depends on ``(d, lam)`` only: a law of ``r`` averages ``q^s`` and the 2F1 of
        Eq. (main), not ``R`` (:class:`~cascade_theory.collision.RandomRestitutionModel`).

        Examples
        --------
        >>> import mpmath
        >>> eq = MainEquation(MainParams(3, 1, 0))  # R(s) = Gamma(2) / ((s + 2)/2) in 3D, lam = 1
        >>> print(eq.gamma_ratio_mp(mpmath.mpf(2)))
        0.5
        """
        return self._gamma_ratio(mpmath.mpf(s))

    def gamma_ratio_arb(self, s: flint.arb) -> flint.arb:
        """``R(s)`` of Eq. (main) as an Arb ball (see :meth:`_arb_gamma_ratio`)."""
        return self._arb_gamma_ratio(s)

    def _gamma_ratio(self, s: mpmath.mpf) -> mpmath.mpf:
        """``Gamma((s+lam+1)/2) Gamma(c) / [Gamma((s+lam+d)/2) Gamma(b)]`` of Eq. (main).

        Arb's gamma at the current mpmath precision plus guard bits, its ball
        radius checked: mpmath's gamma rebuilds its Taylor coefficients for each
        new precision (2 s for the first 1000-digit point with ``lam`` not an
        integer), Arb's does not.  mpmath's ``gammaprod`` if the ball is too wide.
        """
        prec = mpmath.mp.prec
        with arb_workdps(mpmath.mp.dps + ARB_GUARD):
            ball = self._arb_gamma_ratio(to_arb(s))
            if ball.is_finite() and ball.rad() <= abs(ball.mid()) * flint.arb(2) ** (-prec - 4):
                return arb_to_mpf(ball)
        _q, lam1, lamd, b, c, _z = self._constants(prec)
        gcb = mpmath.gammaprod([c], [b])
        return mpmath.gammaprod([(s + lam1) / 2], [(s + lamd) / 2]) * gcb

    def _ball(self, s: mpmath.mpf, dps: int) -> flint.arb | None:
        """G(s) as an Arb ball of radius at most ``10^-dps``, or None if Arb is wider."""
        with mpmath.workdps(dps + self.extra):
            s = mpmath.mpf(s)  # rounded as the mpmath path rounds it
        with arb_workdps(dps + self.extra + ARB_GUARD + dps // 60):
            ball = self.arb(to_arb(s))
            if ball.is_finite() and ball.rad() <= flint.arb(10) ** (-dps):
                return ball
        return None

    # -- Arb ------------------------------------------------------------------
    def arb(self, s: flint.arb) -> flint.arb:
        """G(s) as an Arb ball at the current python-flint precision.

        Examples
        --------
        >>> eq = MainEquation(MainParams(Fraction(23, 10), 0, Fraction(1, 20)))
        >>> ball = eq.arb(flint.arb(flint.fmpq(7, 10)))  # (d - 1 + s)/2 = 1: the series
        >>> bool(ball.is_finite() and ball.rad() < 1e-14)
        True
        """
        P = self.P
        p, q = to_arb(P.p), to_arb(P.q)
        if self.one_d:
            return (q.log() * s).exp() + (p.log() * s).exp() - 1
        b = to_arb((P.lam + 1) / 2)
        c = to_arb((P.d + P.lam) / 2)
        if self.series:  # the gamma ratio by gammas (d >= 1e16 is beyond the rising factorial)
            lam, d = to_arb(P.lam), to_arb(P.d)
            R = ((s + lam + 1) / 2).gamma() * c.gamma() * ((s + lam + d) / 2).rgamma() * b.rgamma()
            F, one = hyp2f1_minus_one_arb(-s / 2, b, c, 1 - to_arb(self.w)), 0  # F is 2F1 - 1
        else:
            R = self._arb_gamma_ratio(s)
            F, one = hyp2f1_arb(-s / 2, b, c, to_arb(1 - self.w)), 1
        return (q.log() * s).exp() * R + F - one  # Eq. (main)

    def _arb_gamma_ratio(self, s: flint.arb) -> flint.arb:
        """``Gamma((s+lam+1)/2) Gamma(c) / [Gamma((s+lam+d)/2) Gamma(b)]`` as an Arb ball.

        For odd ``d`` (``n = (d - 1)/2`` a whole number up to ``RISING_MAX``) the
        ``s``-dependent part is ``1 / ((s+lam+1)/2)_n`` by ``Gamma(x + n) =
        Gamma(x) (x)_n``: a rising factorial instead of two gammas at non-integer
        arguments (those took about 1.6 ms of each 10 ms evaluation of G at 1000
        digits).  Both forms are ball arithmetic: the enclosure stays rigorous.

        Examples
        --------
        >>> eq = MainEquation(MainParams(3, Fraction(1, 2), 0))
        >>> x = flint.arb("1.25")  # closed form: Gamma(c)/Gamma(b) / ((s + lam + 1)/2)
        >>> want = flint.arb("1.75").gamma() / flint.arb("0.75").gamma() / flint.arb("1.375")
        >>> bool(abs(eq._arb_gamma_ratio(x) - want) < 1e-14)
        True
        """
        P = self.P
        b, c = to_arb((P.lam + 1) / 2), to_arb((P.d + P.lam) / 2)
        x = (s + to_arb(P.lam) + 1) / 2
        n = (P.d - 1) / 2
        if n.denominator == 1 and 0 <= n <= RISING_MAX:
            part = 1 / x.rising(int(n))  # Gamma(x) / Gamma(x + n), d odd
        else:
            part = x.gamma() * ((s + to_arb(P.lam) + to_arb(P.d)) / 2).rgamma()
        return part * c.gamma() * b.rgamma()

    # -- double precision, for the starting guess only ------------------------
    def float_root(self) -> tuple[float, float] | None:
        """Root of G and the slope G' there in double precision, or None.

        Only a starting point (the solver measures how good the start really
        was): the 2F1 by the connection formula at ``1 - z = p^2``
        (:func:`~cascade_theory.core.float_start.hyp2f1_near_one`), and mpmath at 15
        digits where that formula degenerates (``c - a - b`` near an integer).
        """
        P = self.P
        if P.d > FLOAT_D:
            return None
        p, q, lam, d = float(P.p), float(P.q), float(P.lam), float(P.d)
        if self.one_d:
            return 1.0, math.log(q) * q + math.log(p) * p
        b, c, w = (lam + 1) / 2, (d + lam) / 2, float(self.w)
        lg = math.lgamma(c) - math.lgamma(b)

        def G(s: float) -> float:
            F = hyp2f1_near_one(-s / 2, b, c, w)  # 2F1 at z = 1 - w
            if not math.isfinite(F):
                return float(self.mp(mpmath.mpf(s), 15))
            lr = math.lgamma((s + lam + 1) / 2) - math.lgamma((s + lam + d) / 2) + lg
            return math.exp(s * math.log(q) + lr) + F - 1  # Eq. (main) in double precision

        try:
            root = _float_bracket(G)
            if root is None:
                root = _float_bracket(lambda s: float(self.mp(mpmath.mpf(s), 15)))
        except mpmath.libmp.NoConvergence:  # mpmath's 2F1 series at large c (d ~ 1e7): no start
            return None
        if root is None:
            return None
        h = 1e-5
        slope = (G(root + h) - G(root - h)) / (2 * h)
        if not (math.isfinite(slope) and slope < 0):
            slope = float(mpmath.diff(lambda s: self.mp(s, 20), root))
        return (root, slope) if math.isfinite(slope) and slope < 0 else None

    def residual(self, s: mpmath.mpf, dps: int) -> mpmath.mpf:
        """A bound on ``|G(s)|`` for the solver's final verification.

        From ``ARB_FROM`` digits on an Arb ball proves ``|G(s)| <= |mid| + rad``
        (the enclosure is the second, independent check); below, or if the ball
        is too wide, the mpmath value (the closed form needs no second check).
        """
        if (dps >= ARB_FROM or self.series) and not self.one_d:
            ball = self._ball(s, dps)
            if ball is not None:
                with mpmath.workdps(dps + self.extra):
                    return arb_to_mpf(ball.abs_upper())
        return self.mp(s, dps)


@functools.lru_cache(maxsize=256)
def main_equation(d: Fraction, lam: Fraction, p: Fraction) -> MainEquation:
    """The (cached) :class:`MainEquation` of ``(d, lam)`` and collision parameter ``p``.

    Examples
    --------
    >>> main_equation(Fraction(3), Fraction(1), Fraction(1, 2)).P.r
    Fraction(0, 1)
    """
    return MainEquation(MainParams(d, lam, 1 - 2 * p))


def main_root_mp(s, d: Fraction, lam: Fraction, p: Fraction) -> mpmath.mpf:
    """``G(s)`` of Eq. (main) at the current mpmath precision, for any ``lam > -1``.

    Examples
    --------
    >>> import mpmath
    >>> from fractions import Fraction as F
    >>> print(mpmath.nstr(main_root_mp(mpmath.mpf(2), F(1), F(0), F(1, 4)), 12))  # 1D: q^2+p^2-1
    -0.375
    """
    return main_equation(Fraction(d), Fraction(lam), Fraction(p)).value_mp(mpmath.mpf(s))


def main_root_arb(s: flint.arb, d: Fraction, lam: Fraction, p: Fraction) -> flint.arb:
    """``G(s)`` of Eq. (main) as an Arb ball at the current python-flint precision.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> main_root_arb(flint.arb(1), F(1), F(0), F(1, 4)).contains(0)  # 1D: p + q - 1 = 0
    True
    """
    return main_equation(Fraction(d), Fraction(lam), Fraction(p)).arb(s)


def arb_to_mpf(x: flint.arb) -> mpmath.mpf:
    """The midpoint of an Arb ball as an mpf, rounded to the current mpmath precision.

    Examples
    --------
    >>> print(arb_to_mpf(flint.arb("0.5")))
    0.5
    """
    man, exp = x.mid().man_exp()
    return mpmath.mpf((int(man), int(exp)))


def _float_bracket(G) -> float | None:
    """Root of a decreasing float function on [1, 2], or None if it fails."""
    try:
        return bracket_root(G, 1.0, 2.0)
    except (ValueError, ArithmeticError, RuntimeError):
        return None


def hyp2f1_arb(a: flint.arb, b: flint.arb, c: flint.arb, z: flint.arb) -> flint.arb:
    """``2F1(a, b; c; z)`` as an Arb ball: Arb's, or the proved series where Arb fails.

    Arb's connection formula at ``1 - z`` has poles where ``c - a - b`` is an
    integer; a ball containing one (an inexact ``s`` or ``d`` there) comes back
    NaN at every precision, and one within a few roundings of it loses most of
    its bits.  Then, if ``z`` allows it (fewer than ``SERIES_MAX_TERMS`` terms),
    the power series in ``z`` with its proved tail (:func:`hyp2f1_series_arb`);
    otherwise Arb's ball as it is (possibly NaN: wide, never wrong).

    Examples
    --------
    >>> with arb_workdps(30):  # c - a - b = 1 exactly: Arb's own 2F1 is NaN here
    ...     s, z = flint.arb(flint.fmpq(7, 10)), 1 - flint.arb(flint.fmpq(19, 40)) ** 2
    ...     x = hyp2f1_arb(-s / 2, flint.arb("0.5"), flint.arb(flint.fmpq(23, 20)), z)
    ...     bool(x.rad() < 1e-25 and abs(x - flint.arb("0.84795997574145523765")) < 1e-19)
    True
    """
    value = z.hypgeom_2f1(a, b, c)
    prec = flint.ctx.prec
    if value.is_finite() and value.rad() <= flint.arb(2) ** (-(prec // 2)) * (1 + abs(value.mid())):
        return value
    if not (z >= 0 and z < 1):
        return value
    terms = (prec + 20) / max(-math.log2(float(z.upper())), 1e-300)
    if terms > SERIES_MAX_TERMS:
        return value
    return 1 + hyp2f1_series_arb(a, b, c, z)


def hyp2f1_series_arb(a: flint.arb, b: flint.arb, c: flint.arb, z: flint.arb) -> flint.arb:
    """``2F1(a, b; c; z) - 1`` as an Arb ball by its power series, any real ``a, b``, ``c > 0``.

    For ``0 <= z < 1`` the ratio of consecutive terms is
    ``t_(k+1)/t_k = (a + k)(b + k) z / ((c + k)(k + 1))``, and for ``k >= K``
    ``|a + k| <= k + |a|``, so the ratio is at most
    ``rho_K = z max(1, (K + |a|)/(K + 1)) max(1, (K + |b|)/(K + c))`` (each
    quotient ``(k + x)/(k + y)`` moves monotonically to 1).  Once ``rho_K < 1``
    the terms from ``t_K`` on sum to at most ``|t_K| / (1 - rho_K)``; the sum stops
    when that is below ``2^-(prec + 10)`` and the bound is added to the ball.
    Valid for every ``c - a - b``, where Arb's connection formula is singular.

    Raises
    ------
    VerificationError
        ``c > 0`` or ``0 <= z < 1`` not proved, or more than ``SERIES_MAX_TERMS`` terms.

    Examples
    --------
    >>> with arb_workdps(30):  # 2F1(-1, b; c; z) = 1 - b z / c
    ...     x = hyp2f1_series_arb(flint.arb(-1), flint.arb(3), flint.arb("0.5"), flint.arb("0.5"))
    ...     abs(x + 3) < flint.arb(10) ** -28
    True
    """
    if not (c > 0 and z >= 0 and z < 1):
        raise VerificationError(f"hyp2f1_series_arb: needs c > 0 and 0 <= z < 1 (c = {c}, z = {z})")
    eps = flint.arb(2) ** (-flint.ctx.prec - 10)
    abs_a, abs_b = abs(a).upper(), abs(b).upper()
    term, total = a * b * z / c, flint.arb(0)
    for k in range(1, SERIES_MAX_TERMS + 1):
        rho = (
            z.upper()
            * _at_least_one((k + abs_a) / (k + 1))
            * _at_least_one((k + abs_b) / (k + c.lower()))
        )
        if rho < 1:
            bound = term.abs_upper() / (1 - rho).lower()
            if bound < eps:
                return total + flint.arb(0, bound.abs_upper())
        total += term
        term = term * (a + k) * (b + k) * z / ((c + k) * (k + 1))
    raise VerificationError(f"hyp2f1_series_arb: more than {SERIES_MAX_TERMS} terms")


def _at_least_one(x: flint.arb) -> flint.arb:
    """``max(1, x)`` for an upper bound: ``x``'s upper end, or 1."""
    up = x.upper()
    return up if up > 1 else flint.arb(1)


def hyp2f1_minus_one_arb(a: flint.arb, b: flint.arb, c: flint.arb, z: flint.arb) -> flint.arb:
    """``2F1(a, b; c; z) - 1`` as an Arb ball: its series, with a proved bound on the tail.

    For ``-2 <= a <= 0``, ``0 < b <= 1``, ``c >= 2`` and ``0 <= z < 1`` the ratio
    of consecutive terms ``t_(k+1) / t_k = (a + k)(b + k) z / ((c + k)(k + 1))``
    is at most ``z`` in size: ``|a b| z / c <= 2 z / c <= z`` at ``k = 0`` and,
    for ``k >= 1``, ``|a + k| <= k`` (as ``-2k <= a <= 0``) and
    ``b + k <= k + 1`` give at most ``k z / (c + k) <= z``.  (Eq. (main) has
    ``a = -s/2`` with ``s`` in [1, 2] by Sec. V's bounds; the upper end of an
    enclosure may pass 2 by its width.)  So the terms from ``t_K`` on sum to at most
    ``|t_K| / (1 - z)``; the series stops when that is below ``2^-(prec + 10)``
    and the bound is added to the ball.  At Eq. (main)'s ``c = (d + lam)/2``
    the terms fall by about ``k / c`` each: a few terms for d >= 1e16.  Other
    arguments (``b > 1``: a power angle law's effective index above 1) go to the
    general bound of :func:`hyp2f1_series_arb`.

    Raises
    ------
    VerificationError
        The arguments are not proved to satisfy the conditions above (nor those of
        :func:`hyp2f1_series_arb` when ``b > 1``), or the series needs more than
        100000 terms.

    Examples
    --------
    >>> with arb_workdps(30):
    ...     x = hyp2f1_minus_one_arb(flint.arb(-1), flint.arb(1), flint.arb(10), flint.arb(0.5))
    ...     abs(x + flint.arb(1) / 20) < flint.arb(10) ** -28  # 2F1(-1, b; c; z) = 1 - b z / c
    True
    """
    if a >= -2 and a <= 0 and b > 1 and c >= 2 and z >= 0 and z < 1:
        return hyp2f1_series_arb(a, b, c, z)
    if not (a >= -2 and a <= 0 and b > 0 and b <= 1 and c >= 2 and z >= 0 and z < 1):
        raise VerificationError(
            f"hyp2f1_minus_one_arb: needs -2 <= a <= 0, 0 < b <= 1, c >= 2, 0 <= z < 1 "
            f"(a = {a}, b = {b}, c = {c}, z = {z})"
        )
    eps = flint.arb(2) ** (-flint.ctx.prec - 10)
    term, total = a * b * z / c, flint.arb(0)
    for k in range(1, 100001):
        bound = term.abs_upper() / (1 - z).lower()  # every later term <= z times the one before
        if bound < eps:
            return total + flint.arb(0, bound.abs_upper())
        total += term
        term = term * (a + k) * (b + k) * z / ((c + k) * (k + 1))
    raise VerificationError("hyp2f1_minus_one_arb: the series needs more than 100000 terms")


MEAN_SERIES_MAX_TERMS = 100000
"""Most terms :func:`hyp2f1_mean_minus_one_mp` and :func:`hyp2f1_mean_minus_one_arb` sum."""


def hyp2f1_mean_minus_one_mp(a, b, c, moment: Callable[[int], mpmath.mpf]) -> mpmath.mpf:
    """``E[2F1(a, b; c; z)] - 1`` over a law of ``z`` on ``[0, 1]``, from its moments ``E[z^k]``.

    The series ``sum_(k >= 1) t_k E[z^k]``, ``t_k = (a)_k (b)_k / ((c)_k k!)``, averaged
    term by term: ``moment(k)`` is ``E[z^k]`` (in ``[0, 1]``).  For ``0 < b <= 1`` and
    ``c > 1 + |a|`` the ratio ``|t_(k+1) / t_k| = |a + k| (b + k) / ((c + k)(k + 1))`` is
    at most ``(k + |a|)/(c + k)``, so (``E[z^j] <= 1``)

        sum_(j >= k) |t_j| E[z^j] <= |t_k| sum_(i >= 0) (k + |a|)_i / (c + k)_i
                                   = |t_k| (c + k - 1) / (c - 1 - |a|),

    Gauss's sum ``2F1(k + |a|, 1; c + k; 1)``: a bound for every law on ``[0, 1]``,
    ``z = 1`` included (no ``1/(1 - z)`` as in :func:`hyp2f1_minus_one_arb`).  The sum
    stops when it is below ``2^-(prec + 10)`` at the current mpmath precision.  At
    Eq. (main)'s ``c = (d + lam)/2`` the terms fall by about ``k / c`` each: a few terms
    at huge d, where mpmath's 2F1 no longer converges (a law of r averages Eq. (main)
    over ``z = 1 - p^2``: :class:`~cascade_theory.collision.RandomRestitutionModel`).

    Raises
    ------
    VerificationError
        ``0 < b <= 1`` or ``c > 1 + |a|`` fails, or more than ``MEAN_SERIES_MAX_TERMS`` terms.

    Examples
    --------
    >>> import mpmath
    >>> x = hyp2f1_mean_minus_one_mp(mpmath.mpf(-1), 1, 10, lambda k: mpmath.mpf(1) / 2)
    >>> print(x)  # 2F1(-1, b; c; z) - 1 = -b z / c, averaged: -E[z]/10
    -0.05
    """
    a, b, c = mpmath.mpf(a), mpmath.mpf(b), mpmath.mpf(c)
    den = c - 1 - abs(a)
    if not (0 < b <= 1 and den > 0):
        raise VerificationError(
            f"hyp2f1_mean_minus_one_mp: needs 0 < b <= 1 and c > 1 + |a| (a = {a}, b = {b}, "
            f"c = {c})"
        )
    eps = mpmath.mpf(2) ** (-mpmath.mp.prec - 10)
    term, total = a * b / c, mpmath.mpf(0)
    for k in range(1, MEAN_SERIES_MAX_TERMS + 1):
        if abs(term) * (c + k - 1) / den < eps:  # the whole tail from t_k on
            return total
        total += term * moment(k)
        term = term * (a + k) * (b + k) / ((c + k) * (k + 1))
    raise VerificationError(f"hyp2f1_mean_minus_one_mp: more than {MEAN_SERIES_MAX_TERMS} terms")


def hyp2f1_mean_minus_one_arb(
    a: flint.arb, b: flint.arb, c: flint.arb, moment: Callable[[int], flint.arb]
) -> flint.arb:
    """:func:`hyp2f1_mean_minus_one_mp` as an Arb ball, the tail bound added to its radius.

    ``moment(k)`` is an Arb ball of ``E[z^k]`` for a law of ``z`` on ``[0, 1]`` (an
    exact rational moment, or ``flint.acb.integral`` of ``z^k`` over the law); the
    conditions ``0 < b <= 1``, ``c > 1 + |a|`` must be proved by the balls.

    Raises
    ------
    VerificationError
        The conditions are not proved, or more than ``MEAN_SERIES_MAX_TERMS`` terms.

    Examples
    --------
    >>> with arb_workdps(30):  # 2F1(-1, b; c; z) - 1 = -b z / c, averaged over E[z] = 1/2
    ...     x = hyp2f1_mean_minus_one_arb(
    ...         flint.arb(-1), flint.arb(1), flint.arb(10), lambda k: flint.arb(1) / 2
    ...     )
    ...     abs(x + flint.arb(1) / 20) < flint.arb(10) ** -28
    True
    """
    abs_a = abs(a).upper()
    den = (c - 1 - abs_a).lower()
    if not (b > 0 and b <= 1 and den > 0):
        raise VerificationError(
            f"hyp2f1_mean_minus_one_arb: needs 0 < b <= 1 and c > 1 + |a| (a = {a}, b = {b}, "
            f"c = {c})"
        )
    eps = flint.arb(2) ** (-flint.ctx.prec - 10)
    term, total = a * b / c, flint.arb(0)
    for k in range(1, MEAN_SERIES_MAX_TERMS + 1):
        bound = term.abs_upper() * (c + k - 1).upper() / den  # the whole tail from t_k on
        if bound < eps:
            return total + flint.arb(0, bound.abs_upper())
        total += term * moment(k)
        term = term * (a + k) * (b + k) / ((c + k) * (k + 1))
    raise VerificationError(f"hyp2f1_mean_minus_one_arb: more than {MEAN_SERIES_MAX_TERMS} terms")
