"""The claims ledger: every checked statement of the paper, checked independently.

Each claim carries the paper's statement, the value the paper prints (if
any), what the toolkit computed, a status and the evidence.  A printed value
*agrees* only if it equals the computed value rounded to the digits printed.
The ledger reports; it never bends a computation towards a printed value.

Statuses
--------
``agrees``        the computation confirms the statement;
``qualified``     it holds, but only with a qualification the paper omits (a non-strict
                  inequality called strict, an equality case left out, a condition);
``disagrees``     the computation contradicts it (the explanation says how);
``unverifiable``  no independent check is possible here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from decimal import Decimal
from fractions import Fraction
from itertools import pairwise

import mpmath

from .exponent import quasi_elastic_kappa, sigma, sigma_bounds, sigma_enclosure
from .precision import to_mpf

__all__ = ["STATUSES", "Claim", "check_all", "claim_ids", "printed_value_status"]

STATUSES = ("agrees", "qualified", "disagrees", "unverifiable")


@dataclass(frozen=True)
class Claim:
    """One checked statement of the paper."""

    id: str
    section: str
    statement: str
    seed_value: str | None
    computed: str
    status: str
    method: str
    explanation: str

    def as_dict(self) -> dict:
        """The claim as a JSON-ready dictionary."""
        return asdict(self)


def printed_value_status(printed: str, computed: mpmath.mpf) -> tuple[str, str]:
    """Compare a printed decimal with a computed value, allowing rounding only.

    Returns the status and the computed value rounded to the printed digits.

    Examples
    --------
    >>> import mpmath
    >>> printed_value_status("4.15", mpmath.mpf("4.149219"))
    ('agrees', '4.15')
    >>> printed_value_status("4.1922", mpmath.mpf("4.149219"))
    ('disagrees', '4.1492')
    """
    places = -Decimal(printed).as_tuple().exponent
    with mpmath.workdps(places + 30):
        rounded = mpmath.nstr(computed, places + len(str(int(abs(computed)))), strip_zeros=False)
    rounded_dec = Decimal(rounded).quantize(Decimal(1).scaleb(-places))
    status = "agrees" if rounded_dec == Decimal(printed) else "disagrees"
    return status, str(rounded_dec)


_REGISTRY: list[tuple[str, Callable[[], Claim]]] = []


def _claim(claim_id: str):
    def register(fn: Callable[[], Claim]) -> Callable[[], Claim]:
        _REGISTRY.append((claim_id, fn))
        return fn

    return register


def claim_ids() -> list[str]:
    """Identifiers of all registered claims, in ledger order.

    Examples
    --------
    >>> "sigma-1d" in claim_ids()
    True
    """
    return [cid for cid, _ in _REGISTRY]


def check_all(progress: Callable[[str], None] | None = None) -> list[Claim]:
    """Run every check of the ledger and return the claims in order."""
    out = []
    for cid, fn in _REGISTRY:
        if progress is not None:
            progress(cid)
        claim = fn()
        assert claim.id == cid and claim.status in STATUSES
        out.append(claim)
    return out


def _n(x: mpmath.mpf, digits: int) -> str:
    return mpmath.nstr(x, digits, strip_zeros=False)


# ---------------------------------------------------------------- Sec. V ----
@_claim("sigma-1d")
def _sigma_1d() -> Claim:
    lams = [Fraction(0), Fraction(1, 2), Fraction(1)]
    rs = [Fraction(0), Fraction(1, 2), Fraction(99, 100)]
    exact_ok = all(sigma(1, lam, r, digits=30) == to_mpf(2 + lam) for lam in lams for r in rs)
    # Independent: the d -> 1+ limit of the d-dimensional equation.
    near = sigma("1.000000000001", 1, "0.5", digits=20)
    gap = abs(near - 3)
    ok = exact_ok and gap < 1e-10
    return Claim(
        "sigma-1d",
        "V, Eq. (sigma-1d)",
        "In one dimension p^(sigma-1-lam) + q^(sigma-1-lam) = 1, so sigma = 2 + lam for all r.",
        "2 + lam",
        f"2 + lam exactly for lam in {{0, 1/2, 1}}, r in {{0, 1/2, 0.99}}; "
        f"sigma(d = 1 + 1e-12, lam = 1, r = 1/2) - 3 = {mpmath.nstr(near - 3, 5)}",
        "agrees" if ok else "disagrees",
        "exact arithmetic (p + q = 1) and the d -> 1+ limit of Eq. (main) at 20 digits",
        "s = sigma - 1 - lam = 1 solves p^s + q^s = 1 exactly; it is the only root since the "
        "left side decreases in s. The general-d equation tends to it as d -> 1 at fixed r < 1.",
    )


@_claim("sigma-bounds")
def _bounds() -> Claim:
    points = [
        (d, lam, r)
        for d in ("1.5", 2, 3, 5, 10, 100)
        for lam in (0, "0.5", 1)
        for r in (0, "0.5", "0.9", "0.999")
    ]
    worst_low, worst_high = mpmath.inf, mpmath.inf
    ok = True
    for d, lam, r in points:
        enc = sigma_enclosure(d, lam, r, digits=15)
        lo, hi = sigma_bounds(d, lam)
        with mpmath.workdps(30):
            worst_low = min(worst_low, enc.lower - to_mpf(lo))
            worst_high = min(worst_high, to_mpf(hi) - enc.upper)
        ok = ok and enc.lower >= to_mpf(lo) and enc.upper <= to_mpf(hi)
    return Claim(
        "sigma-bounds",
        "V",
        "d + 1 + lam <= sigma <= d + 2 + lam.",
        None,
        f"{len(points)} certified enclosures inside the bounds; smallest margin to the lower "
        f"bound {mpmath.nstr(worst_low, 4)}, to the upper {mpmath.nstr(worst_high, 4)}",
        "agrees" if ok else "disagrees",
        "Arb-certified enclosures (15 digits) on a grid of d, lam, r",
        "A grid cannot prove a bound; the proof is the ledger entry sym-bounds-derivation "
        "(from the proved signs of M_s). The upper margin shrinks like kappa (1 - r).",
    )


_INELASTIC = [
    ("sigma-hs-2d", 2, 1, "4.1922", "hard spheres, d = 2"),
    ("sigma-hs-3d", 3, 1, "5.23365", "hard spheres, d = 3"),
    ("sigma-mm-2d", 2, 0, "3.19520", "Maxwell molecules, d = 2"),
    ("sigma-mm-3d", 3, 0, "4.28807", "Maxwell molecules, d = 3"),
]


def _inelastic_claim(cid: str, d: int, lam: int, printed: str, what: str) -> Claim:
    enc = sigma_enclosure(d, lam, 0, digits=30)
    value = sigma(d, lam, 0, digits=30)
    status, rounded = printed_value_status(printed, value)
    explanation = (
        f"The certified value rounds to {rounded}, the printed value is {printed}."
        if status == "agrees"
        else f"The certified value rounds to {rounded}, not to the printed {printed}"
    )
    if cid == "sigma-hs-2d" and status == "disagrees":
        explanation += (
            "; the printed digits are those of 4.14922 (the value to five decimals) with the "
            "second '4' dropped, and Sec. VI quotes sigma = 4.15 for the same case, consistent "
            "with 4.1492. Corrected statement: sigma = 4.14922 for d = 2 hard spheres at r = 0."
        )
    else:
        explanation += "."
    return Claim(
        cid,
        "V",
        f"Completely inelastic (r = 0) {what}: sigma = {printed}.",
        printed,
        f"{_n(value, 12)} (certified in [{_n(enc.lower, 31)}, {_n(enc.upper, 31)}])",
        status,
        "root of Eq. (main) at 30 digits, Arb enclosure of width 1e-30",
        explanation,
    )


for _cid, _d, _lam, _printed, _what in _INELASTIC:
    _claim(_cid)(
        lambda _cid=_cid, _d=_d, _lam=_lam, _p=_printed, _w=_what: _inelastic_claim(
            _cid, _d, _lam, _p, _w
        )
    )


@_claim("sigma-4.15-sec6")
def _sec6() -> Claim:
    value = sigma(2, 1, 0, digits=30)
    status, rounded = printed_value_status("4.15", value)
    return Claim(
        "sigma-4.15-sec6",
        "VI",
        "Simulations with d = 2, lam = 1 (completely inelastic): sigma = 4.15.",
        "4.15",
        _n(value, 12),
        status,
        "root of Eq. (main) at 30 digits (r = 0: the simulations of Sec. VI are "
        "completely inelastic)",
        f"sigma(2, 1, 0) rounds to {rounded} at the printed precision.",
    )


@_claim("quasi-elastic-limit")
def _quasi_elastic() -> Claim:
    rows = []
    ok = True
    for d, lam in ((2, 1), (3, 0), (3, 1)):
        kappa = quasi_elastic_kappa(d, lam, digits=20)
        r = Fraction(1) - Fraction(1, 10**30)
        value = sigma(d, lam, r, digits=60)
        with mpmath.workdps(70):
            gap = to_mpf(Fraction(d + 2 + lam)) - value
            ratio = gap / to_mpf(1 - r)
        ok = ok and abs(ratio - kappa) < 1e-15 and gap > 0
        rows.append(
            f"d={d}, lam={lam}: (d+2+lam - sigma)/(1-r) = {_n(ratio, 10)}, kappa = {_n(kappa, 10)}"
        )
    return Claim(
        "quasi-elastic-limit",
        "V",
        "The upper bound is approached, sigma -> d + 2 + lam, in the quasi-elastic limit r -> 1.",
        None,
        "; ".join(rows) + " (1 - r = 1e-30)",
        "agrees" if ok else "disagrees",
        "Eq. (main) at 60 digits with z = 1 - p^2 resolved, against the closed-form kappa",
        "sigma = d + 2 + lam - kappa(d, lam)(1 - r) + O((1 - r)^2), with kappa from the "
        "expansion of Eq. (main) about s = 2 (Gauss's sum and digamma functions).",
    )


@_claim("non-commuting-limits")
def _non_commuting() -> Claim:
    lam = 1
    a = sigma("1.000001", lam, Fraction(1) - Fraction(1, 10**20), digits=30)  # r -> 1 first
    b = sigma(Fraction(1) + Fraction(1, 10**20), lam, "0.999999", digits=30)  # d -> 1 first
    ok = abs(a - (3 + lam)) < 1e-5 and abs(b - (2 + lam)) < 1e-5
    return Claim(
        "non-commuting-limits",
        "V",
        "The limits of one dimension (d -> 1) and of elastic collisions (r -> 1) do not commute.",
        None,
        f"sigma(1 + 1e-6, 1, 1 - 1e-20) = {_n(a, 10)} (-> d + 2 + lam = 4); "
        f"sigma(1 + 1e-20, 1, 1 - 1e-6) = {_n(b, 10)} (-> 2 + lam = 3)",
        "agrees" if ok else "disagrees",
        "Eq. (main) at 30 digits in the two orders of the limit",
        "kappa(d, lam) diverges like 1/(d - 1): the quasi-elastic expansion holds only for "
        "1 - r << d - 1, so the order of the limits decides between 3 + lam and 2 + lam.",
    )


@_claim("monotonicity")
def _monotone() -> Claim:
    ds = ["1.25", 2, 3, 6, 20]
    lams = [0, "0.25", "0.5", "0.75", 1]
    rs = [0, "0.3", "0.6", "0.9", "0.99"]
    ok = True
    count = 0
    for d in ds:
        for lam in lams:
            row = [sigma(d, lam, r, digits=20) for r in rs]
            ok = ok and all(a < b for a, b in pairwise(row))
            count += len(rs) - 1
    for lam in lams:
        col = [sigma(d, lam, "0.5", digits=20) for d in ds]
        ok = ok and all(a < b for a, b in pairwise(col))
        count += len(ds) - 1
    for d in ds:
        col = [sigma(d, lam, "0.5", digits=20) for lam in lams]
        ok = ok and all(a < b for a, b in pairwise(col))
        count += len(lams) - 1
    return Claim(
        "monotonicity",
        "V",
        "sigma increases monotonically with d, lam and r; r = 0 gives the lower bound in r.",
        None,
        f"{count} neighbouring pairs on a grid, all strictly increasing",
        "agrees" if ok else "disagrees",
        "Eq. (main) at 20 digits on a 5 x 5 x 5 grid (evidence, not a proof)",
        "Checked on a grid only; hypothesis tests probe random points.",
    )


# ------------------------------------------------- the symbolic suite -------
def _symbolic_claim(did: str) -> Claim:
    from .symbolic import prove

    result = prove(did)
    if result.status == "failed":
        status = "unverifiable"
    elif result.contradicts:
        status = "disagrees"
    else:
        status = "qualified" if result.qualification else "agrees"
    return Claim(
        f"sym-{did}",
        result.section,
        result.paper,
        None,
        result.shown,
        status,
        f"{result.method} ({result.status}, {result.seconds:.2f} s)",
        result.qualification or result.note or "Holds as stated.",
    )


def _register_symbolic() -> None:
    from .symbolic import derivation_ids

    for did in derivation_ids():
        _claim(f"sym-{did}")(lambda did=did: _symbolic_claim(did))


_register_symbolic()

from . import claims_cooling  # noqa: E402, F401  (registers the Sec. VII entries)
