"""phi and a_n as result objects: value, error bound, method, cost, JSON record and display.

:func:`phi_result` is the Python call of ``cascade-theory phi --json``: the
same choice of method (``method="auto"``, :mod:`~cascade_theory.cooling.method`),
the same digits and the same record (:meth:`PhiResult.as_record`).  The exact
series prints every requested digit; the asymptotic form prints only the
digits its error bound supports (:func:`bounded_text`), with that bound.

Examples
--------
>>> res = phi_result("300", 1, digits=12)  # the series of Eq. (phix-g)
>>> res.method, res.phi  # Sec. VII: phi ~ a_1 e^(-2x), a_1 = 3.46275, here to 1e-260
('exact', '9.17765170413e-261')
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import mpmath

from ..core.params import ParameterError

__all__ = [
    "AnResult",
    "PhiResult",
    "a_n_point",
    "bounded_text",
    "phi_d_point",
    "phi_point",
    "phi_result",
    "printed_relative_bound",
    "two_digits_up",
]


def bounded_text(value, bound, digits: int) -> tuple[str, str]:
    """``value`` to the digits ``bound`` supports, and the bound on the printed text (rounded up).

    The printed bound adds the rounding of the printed value, so it bounds the text's error.

    Examples
    --------
    >>> bounded_text(mpmath.mpf("0.123456789"), mpmath.mpf("1e-5"), 10)
    ('0.1235', '5.4e-5')
    """
    with mpmath.workdps(digits + 20):
        rel = bound / abs(value) if value != 0 else mpmath.mpf(0)
        shown = digits if rel == 0 else min(digits, max(1, int(mpmath.floor(-mpmath.log10(rel)))))
        text = mpmath.nstr(value, shown, strip_zeros=False)
        total = bound + abs(mpmath.mpf(text) - value)
    return text, two_digits_up(total)


def printed_relative_bound(text: str, bound: str) -> float:
    """The relative bound of a printed value: ``bound / |text|``, rounded up to a float.

    ``bound`` is the absolute bound on the printed decimal ``text`` (as
    :func:`bounded_text` gives it, the rounding of ``text`` included), so the
    result bounds ``|exact - text| / |text|``.

    Examples
    --------
    >>> printed_relative_bound("7.0033809e-6375", "3.8e-6383")  # phi --x 2^-200 --lam 1
    5.5e-09
    """
    import math

    with mpmath.workdps(30):
        value = mpmath.mpf(text)
        if value == 0:
            return math.inf
        # up by 1e-15 before the two-digit rounding up: the float of the text stays above it
        rel = mpmath.mpf(bound) / abs(value) * (1 + mpmath.mpf(10) ** -15)
    return float(two_digits_up(rel))


def two_digits_up(x) -> str:
    """``x > 0`` to two significant digits, rounded up (fast at any exponent, e.g. 1e-1354000).

    Examples
    --------
    >>> two_digits_up(mpmath.mpf("0.000123001"))
    '1.3e-4'
    """
    if x == 0:
        return "0"
    with mpmath.workdps(30):
        x = mpmath.mpf(x) * (1 + mpmath.mpf(10) ** -25)  # past the 30-digit rounding
        e = int(mpmath.floor(mpmath.log10(x)))
        lead = int(mpmath.ceil(x / mpmath.mpf(10) ** (e - 1)))
        if lead >= 100:
            lead, e = 10, e + 1
    return f"{lead // 10}.{lead % 10}e{e}"


@dataclass(frozen=True)
class PhiResult:
    """``phi(x)`` and ``1 - phi`` at one point, with the method, its bound and its cost.

    Attributes
    ----------
    x, lam : str
        The point as given (``x`` may be a power such as ``2^-100``).
    digits : int
        Requested significant digits.
    phi, one_minus_phi : str
        The printed values (d > 1 or r > 0 below the solution's ``x_min``: refused).
    method : str
        ``"exact"`` (the series of Eq. (phix-g)), ``"asymptotic"`` (the saddle point
        of docs/asymptotic.md, with an error bound) or ``"cutoff_d"`` (d > 1 or r > 0).
    predicted_seconds, seconds : float
        The cost model's prediction and the measured time.
    value : mpmath.mpf
        ``phi`` before printing.
    d, r : str or None
        The dimension and restitution (method ``"cutoff_d"`` only).
    working_dps : tuple of int, optional
        Working precisions of ``phi`` and ``1 - phi`` (exact series).
    depth : float, optional
        Cancellation depth of ``1 - phi`` in digits (exact series).
    method_detail : str, optional
        How the asymptotic value was obtained, with its bound's origin.
    error_bound : tuple of str, optional
        Bounds on the printed ``phi`` and ``1 - phi`` (asymptotic).
    relative_error_bound : float, optional
        The relative bound on the printed ``1 - phi`` (asymptotic): the bound of the
        asymptotic form plus the rounding of the printed decimal, over the printed value.
    """

    x: str
    lam: str
    digits: int
    phi: str
    one_minus_phi: str | None
    method: str
    predicted_seconds: float | None
    seconds: float
    value: object = field(repr=False, default=None)
    d: str | None = None
    r: str | None = None
    working_dps: tuple[int, int] | None = None
    depth: float | None = None
    method_detail: str | None = None
    error_bound: tuple[str, str] | None = None
    relative_error_bound: float | None = None

    @property
    def bounds(self) -> tuple[str, str] | None:
        """``(phi, 1 - phi)`` error bounds of the printed values (asymptotic only)."""
        return self.error_bound

    def as_record(self) -> dict:
        """The JSON record of ``cascade-theory phi --json`` (one line per point)."""
        timing = {"predicted_seconds": self.predicted_seconds, "seconds": self.seconds}
        if self.method == "cutoff_d":
            out = {"x": self.x, "lam": self.lam, "d": self.d, "r": self.r, "digits": self.digits}
            out |= {"phi": self.phi, "one_minus_phi": self.one_minus_phi, "method": "cutoff_d"}
            return out | timing
        out = {"x": self.x, "lam": self.lam, "digits": self.digits, "phi": self.phi}
        out["one_minus_phi"] = self.one_minus_phi
        if self.method == "exact":
            dps = dict(zip(("phi", "one_minus_phi"), self.working_dps, strict=True))
            return out | {"working_dps": dps, "method": "exact"} | timing
        out |= {"method": "asymptotic", "method_detail": self.method_detail}
        out |= {"error_bound": dict(zip(("phi", "one_minus_phi"), self.error_bound, strict=True))}
        out |= {"relative_error_bound_one_minus_phi": self.relative_error_bound}
        return out | timing

    def lines(self, *, single: bool = True) -> list[str]:
        """The text the command line prints (``single``: the long form of one point)."""
        if self.method == "cutoff_d":
            out = [f"phi(x={self.x}, lam={self.lam}, d={self.d}, r={self.r}) = {self.phi}"]
            if self.one_minus_phi is not None:
                out.append(f"1 - phi = {self.one_minus_phi}")
            method = "Chebyshev collocation of the d-dimensional cut-off equation"
            return [*out, f"method: {method} (docs/cooling.md)"]
        head = f"phi(x={self.x}, lam={self.lam}) = {self.phi}"
        if self.method == "exact":
            if not single:
                return [f"{head}  1 - phi = {self.one_minus_phi}"]
            return [
                head,
                f"1 - phi = {self.one_minus_phi}",
                f"working precision: {self.working_dps[0]} and {self.working_dps[1]} digits "
                f"(cancellation depth {self.depth:.0f} digits for 1 - phi)",
                "method: exact (the series of Eq. (phix-g), confirmed at a second precision)",
            ]
        phi_bound, omp_bound = self.error_bound
        if not single:
            return [
                f"{head}  1 - phi = {self.one_minus_phi}  "
                f"(asymptotic, |error| <= {phi_bound} and {omp_bound})"
            ]
        return [
            f"{head}  (|error| <= {phi_bound})",
            f"1 - phi = {self.one_minus_phi}  (|error| <= {omp_bound})",
            f"method: asymptotic, {self.method_detail} (docs/asymptotic.md)",
            f"error bound: relative {self.relative_error_bound:.2g} in 1 - phi as printed "
            "(the asymptotic bound plus the rounding of the printed digits)",
        ]

    def _repr_html_(self) -> str:
        from ..outputs.notebook import record_html

        return record_html(f"phi, {self.method}", self.as_record())


def phi_point(x: str, lam: str, digits: int, method: str, predicted: float | None) -> PhiResult:
    """Phi at one point of d = 1, r = 0 by ``method`` (``"exact"`` or ``"asymptotic"``)."""
    from .cutoff import cutoff_series, parse_x

    if method == "asymptotic":
        return _phi_asymptotic(x, lam, digits, predicted)
    xv = parse_x(x)
    start = time.perf_counter()
    value = cutoff_series(xv, lam, kind="phi", digits=digits)
    tail = cutoff_series(xv, lam, kind="one_minus_phi", digits=digits)
    seconds = time.perf_counter() - start
    return PhiResult(
        str(x),
        str(lam),
        digits,
        mpmath.nstr(value.value, digits, strip_zeros=False),
        mpmath.nstr(tail.value, digits, strip_zeros=False),
        "exact",
        predicted,
        seconds,
        value=value.value,
        working_dps=(value.working_dps, tail.working_dps),
        depth=tail.depth,
    )


def _phi_asymptotic(x: str, lam: str, digits: int, predicted: float | None) -> PhiResult:
    from .asymptotics import one_minus_phi_asymptotic

    start = time.perf_counter()
    tail = one_minus_phi_asymptotic(x, lam, digits=digits)
    seconds = time.perf_counter() - start
    with mpmath.workdps(digits + 10):
        value = 1 - tail.value  # phi, with the same absolute error bound
    phi_text, _ = bounded_text(value, tail.bound, digits)
    with mpmath.workdps(digits + 20):  # the text vs 1 - tail itself, not vs 1 - tail
        # rounded at digits + 10 (which is 1 when the tail is below 10^-(digits + 10))
        phi_bound = two_digits_up(tail.bound + abs((mpmath.mpf(phi_text) - 1) + tail.value))
    omp_text, omp_bound = bounded_text(tail.value, tail.bound, digits)
    relative = printed_relative_bound(omp_text, omp_bound)
    return PhiResult(
        str(x),
        str(lam),
        digits,
        phi_text,
        omp_text,
        "asymptotic",
        predicted,
        seconds,
        value=value,
        method_detail=tail.method,
        error_bound=(phi_bound, omp_bound),
        relative_error_bound=relative,
    )


def phi_d_point(x: str, lam: str, P, digits: int, predicted: float | None) -> PhiResult:
    """Phi in d > 1 or r > 0 (``P``: the point's Params), by the solver of cutoff_d.

    Raises :class:`ParameterError` for ``0 < x < x_min`` of the solution, as
    :func:`~cascade_theory.cooling.cutoff_d.one_minus_phi_d` does: there
    ``1 - phi`` is below the collocation's range.
    """
    from .cutoff import parse_x
    from .cutoff_d import one_minus_phi_d, phi_d

    xv = parse_x(x)
    start = time.perf_counter()
    # below the solution's x_min (0 < x < x_min) 1 - phi is known only as the power law
    # of docs/cooling.md, whose constant has no error bound: refused (ParameterError),
    # as one_minus_phi_d refuses it, rather than printing phi = 1 without 1 - phi
    try:
        tail = one_minus_phi_d(xv, lam, P.d, P.r, digits=digits)
    except ParameterError as exc:  # name x as typed (2^-30, 1e-12), as Python's call does
        if exc.name != "x":
            raise
        raise ParameterError("x", x, exc.allowed, exc.reason, kind=exc.kind) from None
    value = phi_d(xv, lam, P.d, P.r, digits=digits)
    phi_text = mpmath.nstr(value, digits, strip_zeros=False)
    omp_text = mpmath.nstr(tail, digits)
    seconds = time.perf_counter() - start
    return PhiResult(
        str(x),
        str(lam),
        digits,
        phi_text,
        omp_text,
        "cutoff_d",
        predicted,
        seconds,
        value=value,
        d=str(P.d),
        r=str(P.r),
    )


def phi_result(
    x: object,
    lam: object,
    d: object = 1,
    r: object = 0,
    *,
    digits: int | None = None,
    method: str = "auto",
    max_seconds: float | None = None,
) -> PhiResult:
    """phi(x) and 1 - phi at one point, as ``cascade-theory phi --json`` computes them.

    Parameters
    ----------
    x : str or number
        ``x >= 0``; a string may be a power such as ``"2^-100"``.
    lam : str or number
        Homogeneity index of the collision rate, ``0 < lam <= 1``.
    d, r : str or number
        Dimension and restitution (default 1 and 0: the paper's exact series;
        otherwise the double-precision solver of cutoff_d).
    digits : int, optional
        Significant digits (default 30; 10 for d > 1 or r > 0).
    method : str
        ``"exact"``, ``"asymptotic"`` or ``"auto"`` (the exact series when predicted
        within ``max_seconds``, else 60 s; the asymptotic form otherwise).
    max_seconds : float, optional
        The budget of ``method="auto"``.

    Returns
    -------
    PhiResult
        The values, the method, the bounds and the cost; ``as_record()`` is the
        JSON line of ``phi --json``.

    Examples
    --------
    >>> rec = phi_result("300", 1, digits=12).as_record()  # auto: the exact series
    >>> rec["method"], rec["phi"], rec["working_dps"]
    ('exact', '9.17765170413e-261', {'phi': 25, 'one_minus_phi': 26})
    >>> rec = phi_result("2^-1000", 1, digits=10).as_record()  # exact: 153,000 working digits
    >>> rec["method"], rec["one_minus_phi"], rec["error_bound"]["one_minus_phi"]
    ('asymptotic', '2.437569973e-152947', '5.1e-152957')
    """
    from ..core.params import Params, check_digits
    from ..cost.prediction import predict_seconds
    from ..driven.sweep import parse_exact
    from .cutoff import check_lam, parse_x
    from .cutoff_d import MAX_DIGITS_D, check_cutoff_d
    from .method import check_method, phi_method

    P = Params(d, 1, parse_exact(str(r), "r") if isinstance(r, str) else r)
    exact_1d = P.d == 1 and P.r == 0
    digits = check_digits(digits if digits is not None else (30 if exact_1d else 10))
    parse_x(x)
    check_lam(lam)
    if not exact_1d:
        if check_method(method) == "asymptotic":
            raise ParameterError("method", "asymptotic", "exact or auto for d > 1 or r > 0")
        if digits > MAX_DIGITS_D:
            raise ParameterError(
                "digits", digits, f"1 <= digits <= {MAX_DIGITS_D} (double precision)"
            )
        check_cutoff_d(lam, d, P.r)
        return phi_d_point(str(x), str(lam), P, digits, predict_seconds("phi_d", d=P.d))
    choice = phi_method(x, lam, digits, method, max_seconds=max_seconds)
    return phi_point(str(x), str(lam), digits, choice.method, choice.predicted)


@dataclass(frozen=True)
class AnResult:
    """The coefficient ``a_n`` of phi (Eq. (an-g)) with its method, bound and cost.

    For the asymptotic method, ``error_bound`` bounds ``|exact - a_n|`` and
    ``relative_error_bound`` bounds ``|exact - a_n| / |a_n|``, both for ``a_n`` as
    printed (its rounding to the digits shown included).
    """

    n: int
    lam: str
    digits: int
    a_n: str
    method: str
    predicted_seconds: float | None
    seconds: float
    error_bound: str | None = None
    relative_error_bound: float | None = None
    method_detail: str | None = None

    def as_record(self) -> dict:
        """The JSON record of ``cascade-theory an --json``."""
        out = {"n": self.n, "lam": self.lam, "digits": self.digits, "a_n": self.a_n}
        out["method"] = self.method
        if self.method == "asymptotic":
            out |= {"error_bound": self.error_bound}
            out |= {"relative_error_bound": self.relative_error_bound}
            out |= {"method_detail": self.method_detail}
        return out | {"predicted_seconds": self.predicted_seconds, "seconds": self.seconds}

    def lines(self) -> list[str]:
        """The text the command line prints."""
        head = f"a_{self.n}(lam={self.lam}) = {self.a_n}"
        if self.method == "exact":
            return [head]
        return [
            f"{head}  (asymptotic, {self.method_detail}; |error| <= {self.error_bound}, "
            f"relative {self.relative_error_bound:.2g} in a_n as printed)"
        ]

    def _repr_html_(self) -> str:
        from ..outputs.notebook import record_html

        return record_html(f"a_n, {self.method}", self.as_record())


def a_n_point(n: int, lam: str, digits: int, method: str, predicted: float | None) -> AnResult:
    """``a_n`` by ``method`` (``"exact"`` or ``"asymptotic"``), timed.

    Examples
    --------
    >>> a_n_point(1, "1", 6, "exact", None).a_n  # a_1 = prod_(k>1) 1/(1 - 2^(1-k)), Eq. (an)
    '3.46275'
    """
    from .asymptotics import a_n_asymptotic
    from .cutoff import a_n

    start = time.perf_counter()
    if method == "exact":
        text = mpmath.nstr(a_n(n, lam, digits=digits), digits, strip_zeros=False)
        seconds = time.perf_counter() - start
        return AnResult(n, str(lam), digits, text, "exact", predicted, seconds)
    res = a_n_asymptotic(n, lam, digits=digits)
    text, bound = bounded_text(res.value, res.bound, digits)
    seconds = time.perf_counter() - start
    return AnResult(
        n, str(lam), digits, text, "asymptotic", predicted, seconds, bound,
        printed_relative_bound(text, bound), res.method,
    )  # fmt: skip
