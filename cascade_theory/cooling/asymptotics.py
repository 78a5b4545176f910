"""Asymptotics of the scaling function phi and of g(s) (Sec. VII), derived and measured.

With ``q = 2^-lam = e^-t`` and ``L = ln s``:

Large s.  Jacobi's triple product ``sum_n q^(n(n-1)/2) z^n = (q;q)_oo (-z;q)_oo (-q/z;q)_oo``
and Poisson summation of its left side give, for ``g(s) = 1/(-sq; q)_oo``,

    g(s) = exp(-C L^2 + L/2 + K) [1 + O(1/s) + O(e^(-2 pi^2/t))],
    C = 1/(2t),   K = ln (q;q)_oo - t/8 - (1/2) ln(2 pi/t).

For ``lam = 1``, ``C = (2 ln 2)^-1`` as the paper states; the next correction
is the factor ``e^K s^(1/2)``, which the paper's finite-product estimate omits.

Small x.  ``1 - phi(y)`` has Laplace transform ``g(s)/s``.  With ``s = e^u`` the
inverse transform has a saddle at ``s y = 2 C u - 1/2``, so

    1 - phi(y) ~ exp(F*) / (2 pi F'')^(1/2),   F = s y - C u^2 + u/2 + K,  F'' = s y - 2 C,

whose leading term is ``exp[-C (ln 1/y)^2]``: the coefficient of
``(ln 1/y)^2`` is ``C``, not the paper's ``C/4``.  In ``x`` (``y = x^lam``) the
coefficient of ``(ln 1/x)^2`` is ``lam^2 C = lam/(2 ln 2)``.

Large x.  The pole of ``h`` nearest the origin, ``s = -b``, gives
``phi(x) ~ a_1 exp(-(2x)^lam)``; the next pole adds a relative
``(a_2/a_1) exp(-(b^2 - b) y)``.

Methods with error bounds (docs/asymptotic.md has the derivations).
:func:`one_minus_phi_asymptotic` is Laplace's method on the exact ``g``:
``1 - phi(y) = e^F0 (2 pi F2)^(-1/2) (1 + c1 + c2 + R)`` with ``|R| <= 2|c2|/F2``;
:func:`phi_asymptotic` is one minus it; :func:`a_n_asymptotic` replaces
``(q; q)_(n-1)`` by ``(q; q)_oo`` with a rigorous one-sided bound (``|a_n|`` is smaller).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import mpmath
import numpy as np

from ..core.params import ParameterError, check_digits, exact
from ..core.precision import VerificationError, to_mpf
from .cutoff import (
    a_n,
    check_lam,
    lam_ln2,
    log_qq_inf,
    one_minus_phi,
    parse_x,
    phi,
    qq_infinity,
)

__all__ = [
    "AsymptoticValue",
    "a_n_asymptotic",
    "g_asymptotic",
    "g_constants",
    "lam0_tail_exponent",
    "one_minus_phi_asymptotic",
    "one_minus_phi_saddle",
    "phi_asymptotic",
    "small_x_fit",
    "tail_ratio",
    "x_at_level",
]


def g_constants(lam: object, *, digits: int = 30) -> tuple[mpmath.mpf, mpmath.mpf]:
    """The constants ``(C, K)`` of ``g(s) ~ exp(-C (ln s)^2 + (ln s)/2 + K)``.

    Examples
    --------
    >>> C, K = g_constants(1, digits=15)
    >>> print(mpmath.nstr(C, 15), mpmath.nstr(1 / (2 * mpmath.log(2)), 15))
    0.721347520444482 0.721347520444482
    """
    digits = check_digits(digits)
    lam = check_lam(lam)
    with mpmath.workdps(digits + 10):
        t = lam_ln2(lam)
        C = 1 / (2 * t)
        K = log_qq_inf(t) - t / 8 - mpmath.log(2 * mpmath.pi / t) / 2
    with mpmath.workdps(digits + 3):
        return +C, +K


def g_asymptotic(s: object, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """The large-s form ``exp(-C (ln s)^2 + (ln s)/2 + K)`` of ``g(s)`` (see module docstring).

    Examples
    --------
    >>> from cascade_theory.cooling.cutoff import g
    >>> print(mpmath.nstr(g(10**6, 1, digits=20) / g_asymptotic(10**6, 1, digits=20) - 1, 3))
    2.0e-6
    """
    digits = check_digits(digits)
    C, K = g_constants(lam, digits=digits + 5)
    with mpmath.workdps(digits + 10):
        sv = to_mpf(exact(s, "s"))
        if sv <= 0:
            raise ParameterError("s", s, "s > 0")
        L = mpmath.log(sv)
        value = mpmath.exp(-C * L**2 + L / 2 + K)
    with mpmath.workdps(digits + 3):
        return +value


def one_minus_phi_saddle(x: object, lam: object, *, digits: int = 20) -> mpmath.mpf:
    """Saddle-point approximation of ``1 - phi(x)`` for small ``x`` (module docstring).

    Its relative error is ``O(1 / ln(1/x))``.

    Examples
    --------
    >>> from cascade_theory.cooling.cutoff import one_minus_phi
    >>> r = one_minus_phi("2^-100", 1, digits=10) / one_minus_phi_saddle("2^-100", 1)
    >>> 0.9 < r < 1.1
    True
    """
    digits = check_digits(digits)
    C, K = g_constants(lam, digits=digits + 5)
    xv = parse_x(x)
    if xv == 0:
        return mpmath.mpf(0)
    with mpmath.workdps(digits + 10):
        y = to_mpf(xv) ** to_mpf(check_lam(lam))
        u0 = -mpmath.log(y)
        u = mpmath.findroot(lambda u: mpmath.exp(u) * y - 2 * C * u + mpmath.mpf(1) / 2, u0 + 3)
        s = mpmath.exp(u)
        F = s * y - C * u**2 + u / 2 + K
        F2 = s * y - 2 * C
        if F2 <= 0:
            raise ParameterError("x", x, "small x (no saddle: x too large for the asymptote)")
        value = mpmath.exp(F) / mpmath.sqrt(2 * mpmath.pi * F2)
    with mpmath.workdps(digits + 3):
        return +value


def tail_ratio(x: object, lam: object, *, digits: int = 20) -> mpmath.mpf:
    """``phi(x) / [a_1 exp(-(2x)^lam)]``, which tends to 1 as ``x -> oo`` (Sec. VII).

    Examples
    --------
    >>> print(mpmath.nstr(tail_ratio(20, 1) - 1, 5))  # ~ (a_2/a_1) e^(-2 x (2 - 1)) = -e^-40
    -4.2484e-18
    """
    digits = check_digits(digits)
    lam_v = check_lam(lam)
    xv = parse_x(x)
    value = phi(xv, lam_v, digits=digits + 5)
    a1 = a_n(1, lam_v, digits=digits + 5)
    with mpmath.workdps(digits + 10):
        asym = a1 * mpmath.exp(-((2 * to_mpf(xv)) ** to_mpf(lam_v)))
        ratio = value / asym
    with mpmath.workdps(digits + 3):
        return +ratio


def small_x_fit(lam: object = 1, ks=(20, 30, 40, 60, 80, 100, 140, 200), *, digits: int = 12):
    """Measure the coefficient A of ``1 - phi(x) ~ exp[-A (ln 1/x)^2]`` from exact values.

    Evaluates ``1 - phi(2^-k)`` for the given ``k`` and fits
    ``-ln(1 - phi) = A w^2 + B w ln w + D w + E ln w + F`` (``w = ln 1/x``) by
    least squares.  Returns a dictionary with the points, the local ratio
    ``-ln(1 - phi)/w^2``, the fit, the saddle-point ratio at each point and
    the two candidate values ``lam C`` (derived here) and ``lam C/4`` (the
    paper's ``A = C/4``).

    Examples
    --------
    >>> fit = small_x_fit(1, ks=(20, 30, 40, 60, 80, 100), digits=10)
    >>> abs(fit["A_fit"] - fit["A_derived"]) < abs(fit["A_fit"] - fit["A_paper"])
    True
    """
    lam_v = check_lam(lam)
    C, _ = g_constants(lam_v, digits=20)
    rows = []
    with mpmath.workdps(30):
        for k in ks:
            x = Fraction(1, 2**k)
            value = one_minus_phi(x, lam_v, digits=digits)
            saddle = one_minus_phi_saddle(x, lam_v, digits=15)
            w = k * mpmath.ln2
            minus_log = -mpmath.log(value)
            rows.append(
                {
                    "k": k,
                    "w": float(w),
                    "minus_log": float(minus_log),
                    "local_A": float(minus_log / w**2),
                    "saddle_ratio": float(value / saddle),
                }
            )
        basis = [
            lambda w: w**2,
            lambda w: w * mpmath.log(w),
            lambda w: w,
            lambda w: mpmath.log(w),
            lambda w: mpmath.mpf(1),
        ]
        n_basis = min(len(basis), len(rows))
        A_mat = mpmath.matrix([[f(mpmath.mpf(r["w"])) for f in basis[:n_basis]] for r in rows])
        rhs = mpmath.matrix([mpmath.mpf(r["minus_log"]) for r in rows])
        coef = mpmath.lu_solve(A_mat.T * A_mat, A_mat.T * rhs)
        resid = max(abs((A_mat * coef)[i] - rhs[i]) for i in range(len(rows)))
    lam_f = float(lam_v)
    return {
        "lam": str(lam_v),
        "points": rows,
        "A_fit": float(coef[0]),
        "fit": [float(c) for c in coef],
        "fit_max_residual": float(resid),
        "A_derived": float(C) * lam_f**2,
        "A_paper": float(C) * lam_f**2 / 4,
    }


def lam0_tail_exponent(c: object, p: object = "1/2", *, digits: int = 30) -> mpmath.mpf:
    """The ``lam = 0`` tail ``phi ~ x^-sigma``: ``c sigma = 1 - p^(sigma+1) - q^(sigma+1)``.

    The right side over ``sigma`` decreases from the entropy
    ``-(p ln p + q ln q)`` at ``sigma -> 0`` to 0, so there is one root for
    ``0 < c < -(p ln p + q ln q)``.

    Examples
    --------
    >>> print(mpmath.nstr(lam0_tail_exponent("0.5"), 15))  # (1 - 2^-sigma)/sigma = 1/2
    1.0
    """
    digits = check_digits(digits)
    cv, pv = exact(c, "c"), exact(p, "p")
    if not 0 < pv < 1:
        raise ParameterError("p", p, "0 < p < 1")
    qv = 1 - pv
    with mpmath.workdps(30):
        pm, qm = to_mpf(pv), to_mpf(qv)
        entropy = -(pm * mpmath.log(pm) + qm * mpmath.log(qm))
    if not 0 < to_mpf(cv) < entropy:
        raise ParameterError("c", c, f"0 < c < -(p ln p + q ln q) = {mpmath.nstr(entropy, 8)}")

    def at(dps):
        with mpmath.workdps(dps):
            pm, qm, cm = to_mpf(pv), to_mpf(qv), to_mpf(cv)

            def f(s):
                return cm * s - 1 + pm ** (s + 1) + qm ** (s + 1)

            lo, hi = mpmath.mpf(10) ** -30, mpmath.mpf(1)
            while f(hi) < 0:
                hi *= 2
            root = mpmath.findroot(f, (lo, hi), solver="anderson")
            if abs(f(root)) > mpmath.mpf(10) ** (-dps + 5):
                raise VerificationError("lam = 0 tail exponent: residual too large")
            return root

    a, b = at(digits + 10), at(digits + 20)
    with mpmath.workdps(digits + 20):
        if abs(a - b) > abs(b) * mpmath.mpf(10) ** (-digits - 1):
            raise VerificationError("lam = 0 tail exponent: precisions disagree")
    with mpmath.workdps(digits + 3):
        return +b


def x_at_level(level: float, lam: object, *, digits: int = 10) -> mpmath.mpf:
    """The ``x`` where ``phi(x) = level`` (``0 < level < 1``; phi decreases), to ``digits``.

    Illinois false position in ``t = ln x`` (superlinear, and the root stays bracketed),
    from ``[-40, 40]``; ``phi`` is evaluated with 10 guard digits, so that its sign
    near the root is right however flat phi is there.  Verified before returning:
    ``phi - level`` changes sign across a final bracket at most ``10^-(digits+1)`` wide
    in ``ln x``, so ``x`` is known to a relative ``10^-(digits+1)``.

    Examples
    --------
    >>> print(mpmath.nstr(x_at_level(0.5, 1), 4))  # findroot on the direct sum: 0.872762
    0.8728
    """
    if not 0 < level < 1:
        raise ParameterError("level", level, "0 < level < 1")
    lam_v = check_lam(lam)
    digits = check_digits(digits)
    with mpmath.workdps(digits + 10):
        target = mpmath.mpf(level)

        def f(t):
            return phi(mpmath.exp(t), lam_v, digits=digits + 10) - target

        lo, hi = mpmath.mpf(-40), mpmath.mpf(40)
        f_lo, f_hi = f(lo), f(hi)
        while f_hi > 0:  # pragma: no cover - phi(e^40) is below any level here
            hi *= 2
            f_hi = f(hi)
        tol = mpmath.mpf(10) ** -(digits + 1)
        side = 0  # the end that moved last (-1: lo, +1: hi); Illinois halves the other's f
        for _ in range(200 + 10 * digits):
            if hi - lo <= tol:
                break
            t = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
            t = min(max(t, lo + tol / 2), hi - tol / 2)  # a step of at least tol / 2
            f_t = f(t)
            if f_t > 0:
                lo, f_lo = t, f_t
                if side == -1:
                    f_hi /= 2
                side = -1
            else:
                hi, f_hi = t, f_t
                if side == 1:
                    f_lo /= 2
                side = 1
        else:  # pragma: no cover - false position with halving converges
            raise VerificationError(f"x_at_level: no bracket of width {tol} for level {level}")
        value = mpmath.exp((lo + hi) / 2)
    with mpmath.workdps(digits):
        return +value


# ------------------------------------------- asymptotic methods with bounds ----
SADDLE_MIN_CURVATURE = 20.0
"""Smallest saddle curvature ``F2`` at which the saddle-point method is offered."""
FLOAT_TERM = 1e-13
"""Relative bound on the float parts (``F2`` by ``fsum``, ``c1``, ``c2``; docs/asymptotic.md)."""


@dataclass(frozen=True)
class AsymptoticValue:
    """An asymptotic value with its error bound (docs/asymptotic.md).

    Attributes
    ----------
    value : mpmath.mpf
        The asymptotic value.
    bound : mpmath.mpf
        Bound on the absolute error ``|exact - value|``.
    relative_bound : float
        ``bound / |value|``.
    method : str
        How the value was obtained, with the bound's origin.
    kind : str
        ``"phi"``, ``"one_minus_phi"`` or ``"a_n"``.
    """

    value: mpmath.mpf
    bound: mpmath.mpf
    relative_bound: float
    method: str
    kind: str

    @property
    def significant_digits(self) -> int:
        """Digits the bound supports (at least 1)."""
        if self.relative_bound <= 0:
            return 10**6
        return max(1, math.floor(-math.log10(self.relative_bound)))


def _logistic_sums(u: float, lny: float, t: float) -> np.ndarray:
    """``F_k = d^k F/du^k`` for ``k = 1..6`` at ``u``, ``F(u) = e^u y + ln g(e^u)``.

    ``ln g(e^u) = -sum_n ln(1 + e^(u - n t))``; the ``k``-th derivative of
    ``ln(1 + e^z)`` is the ``(k-1)``-th of the logistic ``w = 1/(1 + e^-z)``.
    """
    n = np.arange(1, int((u + 45.0) / t) + 3, dtype=float)
    z = u - n * t
    w = 1.0 / (1.0 + np.exp(-z))
    v = w * (1 - w)
    derivs = (
        w,
        v,
        v * (1 - 2 * w),
        v * (1 - 6 * w + 6 * w**2),
        v * (1 - 2 * w) * (1 - 12 * w + 12 * w**2),
        v * (1 - 30 * w + 150 * w**2 - 240 * w**3 + 120 * w**4),
    )
    sy = math.exp(u + lny)
    return np.array([sy - math.fsum(d) for d in derivs])


def _saddle_u(lny: float, t: float) -> float:
    """The real saddle ``F1(u) = 0``: bracketed Newton in floats."""
    lo = min(0.0, -lny) - 1.0
    hi = max(0.0, -lny) + math.log1p((abs(lny) + 1) / t)  # e^u y ~ u/t just past the saddle
    while _logistic_sums(lo, lny, t)[0] >= 0:
        lo -= 10.0
    while _logistic_sums(hi, lny, t)[0] <= 0:
        hi += 1.0
    u = 0.5 * (lo + hi)
    for _ in range(200):
        F = _logistic_sums(u, lny, t)
        lo, hi = (u, hi) if F[0] < 0 else (lo, u)
        step = u - F[0] / F[1] if F[1] > 0 else 0.5 * (lo + hi)
        u_new = step if lo < step < hi else 0.5 * (lo + hi)
        if abs(u_new - u) <= 1e-15 * max(1.0, abs(u)):
            return u_new
        u = u_new
    raise VerificationError("saddle point of 1 - phi: Newton did not settle")  # pragma: no cover


def _saddle_exponent(u: float, lny: float, lam: Fraction, dps: int) -> mpmath.mpf:
    """``F0 = e^u y - sum_n ln(1 + e^(u - n t))`` at ``dps`` digits (the product of g exact)."""
    with mpmath.workdps(dps):
        t = lam_ln2(lam)
        um = mpmath.mpf(u)
        cut = (dps + 5) * math.log(10) + math.log(1 / (1 - 2.0 ** -float(lam)))
        n_max = int((u + cut) / float(t)) + 2  # rest: sum e^(u - n t) < 10^-(dps+5)
        terms = (mpmath.log1p(mpmath.exp(um - n * t)) for n in range(1, n_max + 1))
        return mpmath.exp(um + mpmath.mpf(lny)) - mpmath.fsum(terms)


def _laplace_corrections(F: np.ndarray) -> tuple[float, float]:
    """The terms ``c1 ~ 1/F2`` and ``c2 ~ 1/F2^2`` of Laplace's method (docs/asymptotic.md)."""
    F2, F3, F4, F5, F6 = (float(v) for v in F[1:6])
    c1 = F4 / (8 * F2**2) - 5 * F3**2 / (24 * F2**3)
    c2 = (
        -F6 / (48 * F2**3)
        + 35 * F4**2 / (384 * F2**4)
        + 7 * F3 * F5 / (48 * F2**4)
        - 35 * F3**2 * F4 / (64 * F2**5)
        + 385 * F3**4 / (1152 * F2**6)
    )
    return c1, c2


def one_minus_phi_asymptotic(x: object, lam: object, *, digits: int = 15) -> AsymptoticValue:
    """``1 - phi(x)`` by Laplace's method at the saddle of its inverse Laplace transform.

    ``1 - phi(y) = (2 pi i)^-1 int e^(s y) g(s) ds/s``; with ``s = e^u`` the
    exponent ``F(u) = e^u y + ln g(e^u)`` (``g`` exact, as its product) has a
    real saddle for ``y < 1/(2^lam - 1)``.  The value is
    ``e^F0 (2 pi F2)^(-1/2) (1 + c1 + c2)``; the bound ``2 |c2| / F2`` on the
    remainder (plus float and truncation terms) is derived in docs/asymptotic.md
    and tested against the exact series from ``x = 2^-20`` to ``2^-200``.

    Examples
    --------
    >>> res = one_minus_phi_asymptotic("2^-100", 1)
    >>> exact = one_minus_phi("2^-100", 1, digits=15)  # the exact series, 1750 digits
    >>> bool(abs(res.value - exact) <= res.bound), res.relative_bound < 1e-8
    (True, True)
    """
    digits = check_digits(digits)
    lam_v = check_lam(lam)
    xv = parse_x(x)
    t = float(lam_v) * math.log(2)
    if xv == 0:
        return AsymptoticValue(
            mpmath.mpf(0), mpmath.mpf(0), 0.0, "exact: 1 - phi(0) = 0", "one_minus_phi"
        )
    with mpmath.workdps(30):
        lny = float(to_mpf(lam_v) * mpmath.log(to_mpf(xv)))
    mean = 1 / math.expm1(t)  # int phi dy: no real saddle beyond it
    if lny >= math.log(mean):
        raise ParameterError(
            "x", x, f"x^lam < 1/(2^lam - 1) = {mean:.6g} for the asymptotic method"
        )
    u = _saddle_u(lny, t)
    F = _logistic_sums(u, lny, t)
    if F[1] < SADDLE_MIN_CURVATURE:
        raise ParameterError(
            "x",
            x,
            f"x small enough that the saddle curvature F2 >= {SADDLE_MIN_CURVATURE:g} "
            f"(here {F[1]:.3g}): use the exact method",
        )
    c1, c2 = _laplace_corrections(F)
    relative = 2 * abs(c2) / F[1] + FLOAT_TERM + 10.0 ** -(digits + 3)
    dps = digits + 10 + int(math.log10(abs(u) ** 2 / t + 1))
    F0 = _saddle_exponent(u, lny, lam_v, dps)
    with mpmath.workdps(dps):
        value = mpmath.exp(F0) / mpmath.sqrt(2 * mpmath.pi * mpmath.mpf(F[1])) * (1 + c1 + c2)
        bound = value * relative * (1 + relative)
    method = f"saddle point (Laplace's method to second order, F2 = {F[1]:.4g})"
    with mpmath.workdps(digits + 3):
        return AsymptoticValue(+value, +bound, float(relative), method, "one_minus_phi")


def phi_asymptotic(x: object, lam: object, *, digits: int = 15) -> AsymptoticValue:
    """``phi(x) = 1 - (1 - phi(x))`` with the saddle-point value and bound of ``1 - phi``.

    Covers tiny ``x`` and small ``lam`` (the saddle's curvature grows like
    ``1/lam``), where the exact series cancels through thousands of digits.

    Examples
    --------
    >>> res = phi_asymptotic("2^-30", "0.01", digits=10)  # 1 - phi ~ 4e-1256
    >>> print(mpmath.nstr(res.value, 10), res.relative_bound < 1e-10)
    1.0 True
    """
    tail = one_minus_phi_asymptotic(x, lam, digits=digits)
    with mpmath.workdps(max(digits + 10, 30)):
        value = 1 - tail.value
        bound = tail.bound + abs(value) * mpmath.mpf(10) ** -(digits + 5)
        relative = float(bound / abs(value)) if value != 0 else math.inf
    with mpmath.workdps(digits + 3):
        return AsymptoticValue(+value, +bound, relative, tail.method, "phi")


def a_n_asymptotic(n: int, lam: object, *, digits: int = 15) -> AsymptoticValue:
    """``a_n ~ (-1)^(n-1) q^(n(n-1)/2) / (q; q)_oo^2`` at large ``n``, with a rigorous bound.

    The exact ``a_n`` has ``(q; q)_(n-1)`` where this has ``(q; q)_oo``; their
    ratio is ``exact / value = prod_(k>=n) (1 - q^k)``, so ``1 - exact / value``
    lies in ``[0, -expm1(-q^n / ((1 - q)(1 - q^n)))]`` (docs/asymptotic.md).

    Examples
    --------
    >>> res = a_n_asymptotic(200, 1, digits=15)
    >>> exact = a_n(200, 1, digits=20)  # the product form, Eq. (an-g)
    >>> bool(abs(exact - res.value) <= res.bound), res.relative_bound < 1e-17
    (True, True)
    """
    digits = check_digits(digits)
    lam_v = check_lam(lam)
    if isinstance(n, bool) or not isinstance(n, int):
        raise ParameterError("n", n, "an integer n >= 1", kind="type")
    if n < 1:
        raise ParameterError("n", n, "an integer n >= 1")
    qq = qq_infinity(lam_v, digits=digits + 5)
    dps = digits + 10 + len(str(n)) * 2
    with mpmath.workdps(dps):
        t = lam_ln2(lam_v)
        qn = mpmath.exp(-n * t)
        magnitude = mpmath.exp(-t * n * (n - 1) / 2) / qq**2  # Eq. (an-g), (q;q)_(n-1) -> (q;q)_oo
        value = magnitude if n % 2 else -magnitude
        rel = -mpmath.expm1(-qn / ((1 - mpmath.exp(-t)) * (1 - qn)))
        rel += mpmath.mpf(10) ** -(digits + 3)  # the arithmetic of (q; q)_oo and the power
        bound = magnitude * rel
    method = "large n: (q; q)_(n-1) replaced by (q; q)_oo (one-sided, rigorous bound)"
    with mpmath.workdps(digits + 3):
        return AsymptoticValue(+value, +bound, float(rel), method, "a_n")
