"""The scaling function phi(x) of the freely cooling cut-off (Sec. VII).

For ``0 < lam <= 1`` let ``b = 2^lam``, ``q = 1/b = e^(-t)`` with ``t = lam ln 2``
and ``y = x^lam``.  Completely inelastic collisions (``p = q = 1/2``) give

    phi'(y) = b [phi(b y) - phi(y)],                       (Eq. (phix-eq), general lam)
    h(s) = int_0^oo e^(-s y) phi(y) dy = (1 - g(s)) / s,    (Eq. (hs))
    g(s) = prod_{n>=1} (1 + s q^n)^(-1) = 1 / (-s q; q)_oo,
    phi = sum_{n>=1} a_n exp(-b^n y),                       (Eqs. (phix-g), (an-g))
    a_n = prod_{k != n} (1 - b^(n-k))^(-1)
        = (-1)^(n-1) q^(n(n-1)/2) / [(q; q)_(n-1) (q; q)_oo].

The last form of ``a_n`` (split the product at ``k = n``) has no cancellation;
``(q; q)_oo`` comes from the modular transformation of Dedekind's eta,

    (q; q)_oo = (2 pi / t)^(1/2) exp(-pi^2/(6t) + t/24) (q'; q')_oo,  q' = exp(-4 pi^2/t),

whose product converges at once (``q' <= e^-56`` for ``lam <= 1``) however
close ``q`` is to 1, so ``lam = 0.01`` (``a_n ~ 1e103``) costs no more than
``lam = 1``.

Normalisation.  Integrating the equation for phi(y) gives
``int_0^oo phi dy = 1/(b - 1) = h(0)``, and with the paper's ``c = 2^-lam / lam``
the relation is ``lam c = (1 - 2^-lam) int phi dy``: the paper's
``c = (1 - 2^-lam) int phi dy`` (Sec. VII) lacks the factor ``lam`` and holds
only for ``lam = 1``.

Cancellation.  Near ``x = 0`` the series is an alternating sum of terms of
order one (of order ``1e103`` for ``lam = 0.01``) whose sum ``1 - phi`` is as
small as ``1e-1655`` (``x = 2^-100``, ``lam = 1``).  Each evaluation measures
the largest term, estimates the result (a saddle point of the inverse Laplace
transform), sets the working precision from the cancellation depth, measures
the depth again from the result, and confirms at a second precision.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

import mpmath

from ..core.params import ParameterError, check_digits, exact
from ..core.precision import VerificationError, at_two_precisions, to_mpf

__all__ = [
    "SeriesPlan",
    "SeriesResult",
    "a_n",
    "cutoff_series",
    "dphi",
    "g",
    "h",
    "lam_ln2",
    "log_qq_inf",
    "one_minus_phi",
    "parse_x",
    "phi",
    "qq_infinity",
    "series_plan",
]

GUARD = 10
_LAM0 = (
    "the series degenerates at lam = 0 (Maxwell molecules: b = 1); the tail is algebraic, "
    "phi ~ x^-sigma with c sigma = 1 - p^(sigma+1) - q^(sigma+1), see "
    "cascade_theory.cooling.asymptotics.lam0_tail_exponent"
)


def check_lam(lam: object) -> Fraction:
    """Validate ``0 < lam <= 1`` for the scaling function (exact).

    Examples
    --------
    >>> check_lam("1/2")
    Fraction(1, 2)
    """
    value = exact(lam, "lam")
    if value == 0:
        raise ParameterError("lam", lam, "0 < lam <= 1", reason=_LAM0)
    if not 0 < value <= 1:
        raise ParameterError("lam", lam, "0 < lam <= 1")
    return value


def parse_x(x: object) -> Fraction:
    """Read ``x >= 0`` exactly: a number, a decimal string or a power such as ``"2^-100"``.

    Examples
    --------
    >>> parse_x("2^-3")
    Fraction(1, 8)
    >>> parse_x("0.25")
    Fraction(1, 4)
    """
    if isinstance(x, str):
        m = re.fullmatch(r"\s*([0-9.]+)\s*(?:\^|\*\*)\s*([+-]?[0-9]+)\s*", x)
        if m:
            base = exact(m.group(1), "x")
            power = int(m.group(2))
            if base == 0 and power < 0:
                raise ParameterError("x", x, "x >= 0")
            if abs(power) > 100000:
                raise ParameterError("x", x, "powers with |exponent| <= 100000")
            value = base**power
        else:
            value = exact(x, "x")
    else:
        value = exact(x, "x")
    if value < 0:
        raise ParameterError("x", x, "x >= 0")
    return value


def lam_ln2(lam: Fraction):
    """``t = lam ln 2`` at the current precision: ``q = 2^-lam = e^-t`` of the products.

    Examples
    --------
    >>> print(mpmath.nstr(lam_ln2(Fraction(1)), 10))
    0.6931471806
    """
    return to_mpf(lam) * mpmath.ln2  # q = e^-t, b = e^t


def log_qq_inf(t):
    """Ln (q; q)_oo for q = e^-t by the modular transformation (at the current precision).

    The transformed product ``prod (1 - E^k)``, ``E = exp(-4 pi^2/t)``, is accumulated
    as ``1 + S`` (``S <- S - E^k (1 + S)``, the powers by multiplication), so one
    ``log1p`` replaces a logarithm and an exponential per factor.
    """
    E = mpmath.exp(-4 * mpmath.pi**2 / t)
    eps = mpmath.mpf(2) ** (-mpmath.mp.prec - 10)
    S = mpmath.mpf(0)  # prod_(k >= 1) (1 - E^k) - 1
    term = E
    while term >= eps:
        S -= term * (1 + S)
        term *= E
    return mpmath.log(2 * mpmath.pi / t) / 2 - mpmath.pi**2 / (6 * t) + t / 24 + mpmath.log1p(S)


def _two_precisions(fn, digits: int, name: str, extra: int = 0) -> mpmath.mpf:
    return at_two_precisions(fn, digits, name, guard=GUARD, extra=extra, relative=True)


def qq_infinity(lam: object, *, digits: int = 30) -> mpmath.mpf:
    """The q-Pochhammer symbol ``(q; q)_oo`` with ``q = 2^-lam`` (modular transformation).

    Examples
    --------
    >>> print(mpmath.nstr(qq_infinity(1, digits=20), 20))  # (1/2; 1/2)_oo: mpmath.qp, OEIS A048651
    0.28878809508660242128
    """
    digits = check_digits(digits)
    lam = check_lam(lam)

    def at(dps):
        with mpmath.workdps(dps):
            return mpmath.exp(log_qq_inf(lam_ln2(lam)))

    return _two_precisions(at, digits, "(q; q)_oo")


def _a_coefficients(lam: Fraction, n_max: int):
    """a_1..a_n_max at the current precision, from the cancellation-free product form.

    ``|a_n| = q^(n(n-1)/2) / [(q; q)_(n-1) (q; q)_oo]`` (Eq. (an-g)) with every factor
    positive: the powers of ``q`` and the partial products are carried from ``n - 1`` to
    ``n`` by one multiplication each (a relative rounding of about ``n`` units, which the
    guard digits and the second precision of the callers cover).
    """
    q = mpmath.mpf(2) ** (-to_mpf(lam))  # q = 2^-lam (exact for lam = 1)
    inv_qq = mpmath.exp(-log_qq_inf(lam_ln2(lam)))  # 1/(q; q)_oo
    out = []
    q_k, tri, partial = mpmath.mpf(1), mpmath.mpf(1), mpmath.mpf(1)
    for n in range(1, n_max + 1):
        if n > 1:  # k = n - 1: q^k, q^(n(n-1)/2) = prod q^k, (q; q)_(n-1) = prod (1 - q^k)
            q_k *= q
            tri *= q_k
            partial *= 1 - q_k
        magnitude = tri * inv_qq / partial  # Eq. (an-g)
        out.append(magnitude if n % 2 else -magnitude)
    return out


def a_n(n: int, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """Coefficient ``a_n`` of the scaling function (Eqs. (an), (an-g)).

    ``a_n = prod_{k != n} 1/(1 - 2^(lam (n - k)))``, computed as
    ``(-1)^(n-1) q^(n(n-1)/2) / [(q; q)_(n-1) (q; q)_oo]`` with ``q = 2^-lam``,
    and confirmed at a second precision.

    Examples
    --------
    >>> print(mpmath.nstr(a_n(1, 1, digits=15), 15))  # product of Eq. (an); Sec. VII: 3.46275
    3.46274661945506
    >>> print(mpmath.nstr(a_n(2, 1, digits=15), 15))  # a_2 = -a_1: Eq. (an), factor 1/(1 - 2)
    -3.46274661945506
    """
    digits = check_digits(digits)
    lam = check_lam(lam)
    if isinstance(n, bool) or not isinstance(n, int):
        raise ParameterError("n", n, "an integer n >= 1", kind="type")
    if n < 1:
        raise ParameterError("n", n, "an integer n >= 1")

    def at(dps):
        with mpmath.workdps(dps):
            return _a_coefficients(lam, n)[-1]

    return _two_precisions(at, digits, f"a_{n}")


# ---------------------------------------------------------------- g and h ----
def _log_g(s, t, dps: int):
    """Ln g(s) = -sum ln(1 + s q^n) for s > -b (direct sum, truncated at 10^-dps)."""
    total = mpmath.mpf(0)
    n = 1
    eps = mpmath.mpf(10) ** (-dps - 5)
    while True:
        u = s * mpmath.exp(-n * t)
        if abs(u) < eps:
            break
        total -= mpmath.log1p(u)
        n += 1
    return total


def _check_s(s: object, lam: Fraction) -> mpmath.mpf:
    value = mpmath.mpf(s) if isinstance(s, mpmath.mpf) else to_mpf(exact(s, "s"))
    b = 2 ** float(lam)
    if value <= -b:
        raise ParameterError("s", s, f"s > -2^lam = {b:.6g} (the first pole of g)")
    return value


def g(s: object, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """``g(s) = prod_{n>=1} (1 + s/b^n)^(-1)`` with ``b = 2^lam`` (Sec. VII).

    Defined here for real ``s > -b`` (the first pole is at ``s = -b``).

    Examples
    --------
    >>> print(mpmath.nstr(g(1, 1, digits=15), 15))  # 1 / mpmath.nprod(1 + 2^-n), 30 digits
    0.419422441795108
    """
    digits = check_digits(digits)
    lam = check_lam(lam)

    def at(dps):
        with mpmath.workdps(dps):
            return mpmath.exp(_log_g(_check_s(s, lam), lam_ln2(lam), dps))

    return _two_precisions(at, digits, "g(s)")


def h(s: object, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """Laplace transform ``h(s) = (1 - g(s))/s`` of ``phi`` in ``y = x^lam`` (Eq. (hs)).

    ``h(0) = 1/(2^lam - 1) = int_0^oo phi dy``; small ``s`` is computed with
    the extra digits that ``1 - g(s) ~ s/(b - 1)`` cancels.

    Examples
    --------
    >>> print(mpmath.nstr(h(0, 1), 15))  # int_0^oo phi dx = 1 for lam = 1
    1.0
    """
    digits = check_digits(digits)
    lam = check_lam(lam)
    if s == 0 or (isinstance(s, str) and exact(s, "s") == 0):
        with mpmath.workdps(digits + 3):
            return 1 / (mpmath.mpf(2) ** to_mpf(lam) - 1)
    with mpmath.workdps(20):
        extra = max(0, int(-mpmath.log10(abs(_check_s(s, lam)))) + 1)

    def at(dps):
        with mpmath.workdps(dps):
            sv = _check_s(s, lam)
            return -mpmath.expm1(_log_g(sv, lam_ln2(lam), dps)) / sv

    return _two_precisions(at, digits, "h(s)", extra=extra)


# ------------------------------------------------------- the series for phi ----
@dataclass(frozen=True)
class SeriesResult:
    """A verified value of the series for ``phi`` and what it cost.

    Attributes
    ----------
    value : mpmath.mpf
        The quantity, correct to ``digits`` significant digits.
    kind : str
        ``"phi"``, ``"one_minus_phi"`` or ``"dphi"`` (derivative in ``x``).
    digits : int
        Requested significant digits.
    working_dps : int
        Decimal precision of the accepted evaluation (confirmed at ``+ GUARD``).
    depth : float
        Measured cancellation depth: log10(largest term / |sum|).
    terms : int
        Number of terms summed.
    """

    value: mpmath.mpf
    kind: str
    digits: int
    working_dps: int
    depth: float
    terms: int


_KINDS = ("phi", "one_minus_phi", "dphi")


class _Plan:
    """log10 |term_n| at low precision, extended on demand until the tail is negligible."""

    def __init__(self, lam: Fraction, logy, kind: str):
        self.kind = kind
        self.logs: list[float] = []
        with mpmath.workdps(30):
            self.t = lam_ln2(lam)
            self.logy = logy
            self.y = mpmath.exp(logy)
            self.log_qq = log_qq_inf(self.t)
            self.log_partial = mpmath.mpf(0)
        self.n_decay = int(1 / float(lam)) + 2  # q^n < 1/2 beyond: |a_n| decreases
        self._extend(self.n_decay + 2)

    def _extend(self, n_max: int) -> None:
        with mpmath.workdps(30):
            t, y = self.t, self.y
            for n in range(len(self.logs) + 1, n_max + 1):
                if n > 1:
                    self.log_partial += mpmath.log(-mpmath.expm1(-(n - 1) * t))
                log_a = -t * n * (n - 1) / 2 - self.log_partial - self.log_qq
                u = mpmath.exp(n * t) * y  # b^n y
                if self.kind == "one_minus_phi":
                    log_k = mpmath.log(-mpmath.expm1(-u))
                elif self.kind == "phi":
                    log_k = -u
                else:
                    log_k = n * t - u
                self.logs.append(float((log_a + log_k) / mpmath.ln(10)))

    @property
    def peak(self) -> float:
        return max(self.logs)

    def terms_for(self, dps: int) -> int:
        """Number of terms after which the rest is below 10^-(dps+5) of the largest term."""
        while True:
            n = len(self.logs)
            past_kernel = self.kind != "dphi" or float(n * self.t + self.logy) > 0
            cut = self.peak - dps - 5
            if n >= self.n_decay and past_kernel and self.logs[-1] < cut:
                # terms now fall faster than geometrically (ratio < 1/2): tail < 2 x last
                last = max(i for i, v in enumerate(self.logs) if v >= cut)
                return last + 1
            if n > 10**6:  # pragma: no cover
                raise VerificationError("the series for phi does not fall off")
            self._extend(n + max(16, n // 2))


def _saddle_log10(lam: Fraction, logy, kind: str) -> float:
    """Estimate log10 of 1 - phi or -dphi/dy at small y (saddle point of the inverse Laplace).

    ``1 - phi`` has Laplace transform ``g(s)/s`` and ``-phi'(y)`` has ``g(s)``.
    With ``s = e^u``, ``ln g(s) ~ Li2(-s q)/t - ln(1 + s q)/2`` (Euler-Maclaurin), the
    exponent ``F(u) = e^u y + ln g(e^u) + m u`` (``m = 0, 1``) has one real saddle.
    """
    m = 0 if kind == "one_minus_phi" else 1
    with mpmath.workdps(30):
        t = lam_ln2(lam)
        q = mpmath.exp(-t)
        y = mpmath.exp(logy)

        def F(u):
            s = mpmath.exp(u)
            return s * y + mpmath.polylog(2, -s * q) / t - mpmath.log1p(s * q) / 2 + m * u

        def dF(u):
            s = mpmath.exp(u)
            return s * y - mpmath.log1p(s * q) / t - s * q / (2 * (1 + s * q)) + m

        hi = -logy + 10 * mpmath.log(-logy + 10) + 10
        lo = mpmath.mpf(0)
        while dF(lo) >= 0:  # dF > 0 near u = 0 when m = 1; the saddle lies beyond a dip
            lo += 1
            if lo >= hi:
                return 0.0  # no small-y saddle: the result is not small
        for _ in range(200):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if dF(mid) < 0 else (lo, mid)
        u = (lo + hi) / 2
        s = mpmath.exp(u)
        d2 = s * y - s * q / ((1 + s * q) * t)
        value = F(u) - mpmath.log(2 * mpmath.pi * max(d2, mpmath.mpf(1))) / 2
        return float(value / mpmath.ln(10))


def _estimate_log10(lam: Fraction, logy, kind: str) -> float:
    """Rough log10 of a result too small for the probe to resolve."""
    with mpmath.workdps(30):
        t = lam_ln2(lam)
        b = mpmath.exp(t)
        small_y = logy < -mpmath.log(b - 1)  # below the mean 1/(b - 1) of phi's density
        if kind != "phi" and small_y:
            return _saddle_log10(lam, logy, kind)
        # phi ~ a_1 e^(-b y), -phi' ~ a_1 b e^(-b y) (the leading pole of h)
        log_a1 = -log_qq_inf(t)
        tail = log_a1 - b * mpmath.exp(logy) + (t if kind == "dphi" else 0)
        return float(tail / mpmath.ln(10))


def _sum_series(lam: Fraction, x: Fraction, kind: str, n_terms: int, dps: int):
    with mpmath.workdps(dps):
        t = lam_ln2(lam)
        y = to_mpf(x) ** to_mpf(lam) if lam != 1 else to_mpf(x)
        coeffs = _a_coefficients(lam, n_terms)
        total = mpmath.mpf(0)
        for n, a in enumerate(coeffs, start=1):
            u = mpmath.exp(n * t) * y  # (2^n x)^lam = b^n y
            if kind == "phi":
                total += a * mpmath.exp(-u)  # Eq. (phix-g)
            elif kind == "one_minus_phi":
                total -= a * mpmath.expm1(-u)  # 1 - phi = sum a_n (1 - e^-u), sum a_n = 1
            else:
                total -= a * mpmath.exp(n * t - u)  # dphi/dy
        if kind == "dphi":  # dphi/dx = lam x^(lam-1) dphi/dy
            total *= to_mpf(lam) * to_mpf(x) ** (to_mpf(lam) - 1)
        return total


@dataclass(frozen=True)
class SeriesPlan:
    """What :func:`cutoff_series` will need, estimated before it sums (for the cost model).

    Attributes
    ----------
    working_dps : int
        The working precision the estimated cancellation depth calls for.
    terms : int
        Terms summed at that precision.
    depth : float
        Estimated cancellation depth (log10 of largest term over the result).
    """

    working_dps: int
    terms: int
    depth: float


def series_plan(x: object, lam: object, *, kind: str = "phi", digits: int = 30) -> SeriesPlan:
    """Estimate the working precision and terms of :func:`cutoff_series`, at 30 digits only.

    The depth comes from the same estimates the evaluation uses when its probe
    cannot resolve the result (a saddle point at small ``y``, the leading pole
    at large ``y``); results of order one have the depth of the largest term.

    Examples
    --------
    >>> plan = series_plan("2^-100", 1, kind="one_minus_phi", digits=15)
    >>> res = cutoff_series("2^-100", 1, kind="one_minus_phi", digits=15)
    >>> abs(plan.working_dps / res.working_dps - 1) < 0.1
    True
    """
    digits = check_digits(digits)
    lam = check_lam(lam)
    xv = parse_x(x)
    if kind not in _KINDS:
        raise ParameterError("kind", kind, "one of " + ", ".join(_KINDS))
    if xv == 0:
        return SeriesPlan(digits, 0, 0.0)
    with mpmath.workdps(30):
        logy = to_mpf(lam) * mpmath.log(to_mpf(xv))
        small_y = logy < -mpmath.log(mpmath.exp(lam_ln2(lam)) - 1)
    plan = _Plan(lam, logy, kind)
    if kind == "one_minus_phi" and not small_y:
        estimate = 0.0  # 1 - phi of order one
    else:
        estimate = min(_estimate_log10(lam, logy, kind), 0.0 if kind == "phi" else math.inf)
    depth = max(plan.peak - estimate, 0.0)
    target = digits + GUARD
    dps = math.ceil(depth + target + math.log10(plan.terms_for(int(depth) + target) + 1) + 2)
    return SeriesPlan(dps, plan.terms_for(dps), depth)


def cutoff_series(x: object, lam: object, *, kind: str = "phi", digits: int = 30) -> SeriesResult:
    """Evaluate ``phi``, ``1 - phi`` or ``dphi/dx`` with measured cancellation and verification.

    Parameters
    ----------
    x : number or str
        ``x >= 0`` (exact; strings may be powers, ``"2^-100"``).
    lam : number or str
        ``0 < lam <= 1``.
    kind : {"phi", "one_minus_phi", "dphi"}
        The quantity.
    digits : int
        Significant digits of the result.

    Returns
    -------
    SeriesResult
        The value and the precision it needed.

    Examples
    --------
    >>> res = cutoff_series("2^-100", 1, kind="one_minus_phi", digits=15)
    >>> print(mpmath.nstr(res.value, 15))  # direct sum of Eq. (phix) at 1750 digits
    1.3813747742821e-1655
    >>> res.depth > 1600 and res.working_dps < 1.1 * (res.depth + 15) + 30
    True
    """
    digits = check_digits(digits)
    lam = check_lam(lam)
    xv = parse_x(x)
    if kind not in _KINDS:
        raise ParameterError("kind", kind, "one of " + ", ".join(_KINDS))
    if xv == 0:  # phi(0) = 1 and every derivative vanishes (Sec. VII)
        exact_value = {"phi": 1, "one_minus_phi": 0, "dphi": 0}[kind]
        with mpmath.workdps(digits + 3):
            return SeriesResult(mpmath.mpf(exact_value), kind, digits, digits, 0.0, 0)
    with mpmath.workdps(30):
        logy = to_mpf(lam) * mpmath.log(to_mpf(xv))  # ln y, y = x^lam
    plan = _Plan(lam, logy, kind)
    terms_for = plan.terms_for
    peak = plan.peak
    target = digits + GUARD

    # Probe: resolves any result larger than 1e-25 (absolutely: the peak may exceed 1).
    probe_dps = int(max(peak, 0)) + 40
    probe = _sum_series(lam, xv, kind, terms_for(probe_dps), probe_dps)
    with mpmath.workdps(probe_dps):
        resolved = probe != 0 and float(mpmath.log10(abs(probe))) > peak - (probe_dps - 15)
        depth = peak - float(mpmath.log10(abs(probe))) if resolved else None
    if depth is None:  # tiny result: estimate it (saddle at small y, leading pole at large y)
        depth = 1.02 * (peak - _estimate_log10(lam, logy, kind)) + 5
    dps = math.ceil(depth + target + math.log10(terms_for(int(depth) + target) + 1) + 2)
    for _ in range(12):
        n_terms = terms_for(dps)
        first = _sum_series(lam, xv, kind, n_terms, dps)
        with mpmath.workdps(dps):
            measured = peak - float(mpmath.log10(abs(first))) if first != 0 else float(dps)
        need = math.ceil(max(measured, 0) + target + math.log10(n_terms + 1) + 2)
        if need <= dps:
            break
        dps = max(need + 5, 2 * dps)
    else:  # pragma: no cover
        raise VerificationError(f"{kind}({x}, lam={lam}): precision did not settle")
    second = _sum_series(lam, xv, kind, terms_for(dps + GUARD), dps + GUARD)
    with mpmath.workdps(dps + GUARD):
        if abs(first - second) > abs(second) * mpmath.mpf(10) ** (-digits - 2):
            raise VerificationError(
                f"{kind}({x}, lam={lam}): values at {dps} and {dps + GUARD} digits differ"
            )
    with mpmath.workdps(digits + 3):
        return SeriesResult(+second, kind, digits, dps, max(measured, 0.0), n_terms)


def phi(x: object, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """The scaling function ``phi(x) = sum a_n exp(-(2^n x)^lam)`` (Eqs. (phix), (phix-g)).

    Examples
    --------
    >>> print(mpmath.nstr(phi(1, 1, digits=15), 15))  # Eq. (phix) summed directly, 50 digits
    0.405596566679463
    >>> print(mpmath.nstr(phi(300, 1, digits=10), 10))  # ~ a_1 e^-600, no underflow
    9.177651704e-261
    """
    return cutoff_series(x, lam, kind="phi", digits=digits).value


def one_minus_phi(x: object, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """``1 - phi(x)``, accurate however small (Sec. VII: log-normal as ``x -> 0``).

    Examples
    --------
    >>> print(mpmath.nstr(one_minus_phi("2^-10", 1, digits=15), 15))  # direct sum, 80 digits
    2.88683229106999e-23
    """
    return cutoff_series(x, lam, kind="one_minus_phi", digits=digits).value


def dphi(x: object, lam: object, *, digits: int = 30) -> mpmath.mpf:
    """``dphi/dx``, from the term-by-term derivative of Eq. (phix-g).

    Examples
    --------
    >>> print(mpmath.nstr(dphi(1, 1, digits=15), 15))  # = 2 [phi(2) - phi(1)], Eq. (phix-eq)
    -0.686671284442931
    """
    return cutoff_series(x, lam, kind="dphi", digits=digits).value
