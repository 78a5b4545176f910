"""Ledger entries for Sec. V (stationary states): the exponent sigma of Eq. (main)."""

from __future__ import annotations

from fractions import Fraction
from itertools import pairwise

import mpmath

from ..core.precision import to_mpf
from ..driven.exponent import quasi_elastic_kappa, sigma, sigma_bounds, sigma_enclosure
from .base import Claim, claim
from .derivations import register_derivations
from .rules import combine, holds_status, printed_value_status

__all__: list[str] = []


def _n(x: mpmath.mpf, digits: int) -> str:
    return mpmath.nstr(x, digits, strip_zeros=False)


def _root_1d(r: Fraction) -> mpmath.mpf:
    """The root s of p^s + q^s = 1 (Eq. (sigma-1d)), p = (1 - r)/2, solved and verified.

    Independent of the exponent module: mpmath's Anderson-Bjoerck iteration on the bracket
    [1/2, 3] (the left side decreases from above 1 to below 1), at 40 digits.
    """
    with mpmath.workdps(40):
        p = to_mpf((1 - r) / 2)
        q = 1 - p
        s = mpmath.findroot(lambda s: p**s + q**s - 1, (mpmath.mpf(1) / 2, 3), solver="anderson")
        residual = abs(p**s + q**s - 1)
        if residual > mpmath.mpf(10) ** -35:
            raise ArithmeticError(f"p^s + q^s = 1 not solved at r = {r}: residual {residual}")
        return +s


@claim("sigma-1d", "V")
def _sigma_1d() -> Claim:
    lams = [Fraction(0), Fraction(1, 2), Fraction(1)]
    rs = [Fraction(0), Fraction(1, 2), Fraction(99, 100)]
    roots = [_root_1d(r) for r in rs]
    with mpmath.workdps(40):
        root_gap = max(abs(s - 1) for s in roots)
    # The toolkit's sigma(1, lam, r) against the solved root, s + 1 + lam.
    code_ok = all(
        abs(sigma(1, lam, r, digits=30) - (s + 1 + to_mpf(lam))) < mpmath.mpf(10) ** -28
        for lam in lams
        for r, s in zip(rs, roots, strict=True)
    )
    # Independent: the d -> 1+ limit of the d-dimensional equation.
    near = sigma("1.000000000001", 1, "0.5", digits=20)
    gap = abs(near - 3)
    return Claim(
        "sigma-1d",
        "V, Eq. (sigma-1d)",
        "In one dimension p^(sigma-1-lam) + q^(sigma-1-lam) = 1, so sigma = 2 + lam for all r.",
        "2 + lam",
        f"roots of p^s + q^s = 1 for r in {{0, 1/2, 0.99}}: largest |s - 1| = "
        f"{mpmath.nstr(root_gap, 3)}; sigma(1, lam, r) = s + 1 + lam to 28 digits for lam in "
        f"{{0, 1/2, 1}}: {code_ok}; "
        f"sigma(d = 1 + 1e-12, lam = 1, r = 1/2) - 3 = {mpmath.nstr(near - 3, 5)}",
        combine(
            [
                holds_status(bool(root_gap < mpmath.mpf(10) ** -30), "the 1D root is not s = 1"),
                holds_status(code_ok, "sigma(1, lam, r) differs from the solved root"),
                holds_status(bool(gap < 1e-10), "the d -> 1+ limit is not 2 + lam"),
            ]
        ),
        "findroot on p^s + q^s = 1 at 40 digits (residual verified), against sigma(1, lam, r) "
        "and the d -> 1+ limit of Eq. (main) at 20 digits",
        "s = sigma - 1 - lam = 1 solves p^s + q^s = 1 exactly; it is the only root since the "
        "left side decreases in s. The general-d equation tends to it as d -> 1 at fixed r < 1.",
    )


@claim("sigma-bounds", "V")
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
        holds_status(bool(ok), "an enclosure leaves the bounds"),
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

# Why a printed value disagrees, where the ledger can say how the misprint arose.
_MISPRINTS = {
    "sigma-hs-2d": "; the printed digits are those of 4.14922 (the value to five decimals) with "
    "the second '4' dropped, and Sec. VI quotes sigma = 4.15 for the same case, consistent "
    "with 4.1492. Corrected statement: sigma = 4.14922 for d = 2 hard spheres at r = 0.",
}


def _inelastic_claim(cid: str, d: int, lam: int, printed: str, what: str) -> Claim:
    enc = sigma_enclosure(d, lam, 0, digits=30)
    value = sigma(d, lam, 0, digits=30)
    verdict = printed_value_status(printed, value)
    rounded = verdict.reason
    if verdict.status == "agrees":
        explanation = f"The certified value rounds to {rounded}, the printed value is {printed}."
    else:
        explanation = f"The certified value rounds to {rounded}, not to the printed {printed}"
        explanation += _MISPRINTS.get(cid, ".")
    return Claim(
        cid,
        "V",
        f"Completely inelastic (r = 0) {what}: sigma = {printed}.",
        printed,
        f"{_n(value, 12)} (certified in [{_n(enc.lower, 31)}, {_n(enc.upper, 31)}])",
        verdict,
        "root of Eq. (main) at 30 digits, Arb enclosure of width 1e-30",
        explanation,
    )


for _cid, _d, _lam, _printed, _what in _INELASTIC:
    claim(_cid, "V")(
        lambda _cid=_cid, _d=_d, _lam=_lam, _p=_printed, _w=_what: _inelastic_claim(
            _cid, _d, _lam, _p, _w
        )
    )


@claim("quasi-elastic-limit", "V")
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
        holds_status(bool(ok), "the gap to d + 2 + lam is not kappa (1 - r)"),
        "Eq. (main) at 60 digits with z = 1 - p^2 resolved, against the closed-form kappa",
        "sigma = d + 2 + lam - kappa(d, lam)(1 - r) + O((1 - r)^2), with kappa from the "
        "expansion of Eq. (main) about s = 2 (Gauss's sum and digamma functions).",
    )


@claim("non-commuting-limits", "V")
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
        holds_status(bool(ok), "the two orders give the same limit"),
        "Eq. (main) at 30 digits in the two orders of the limit",
        "kappa(d, lam) diverges like 1/(d - 1): the quasi-elastic expansion holds only for "
        "1 - r << d - 1, so the order of the limits decides between 3 + lam and 2 + lam.",
    )


def _increasing_pairs(rows: list[list[mpmath.mpf]]) -> tuple[bool, int]:
    ok = all(a < b for row in rows for a, b in pairwise(row))
    return ok, sum(len(row) - 1 for row in rows)


@claim("monotonicity", "V")
def _monotone() -> Claim:
    ds = ["1.25", 2, 3, 6, 20]
    lams = [0, "0.25", "0.5", "0.75", 1]
    rs = [0, "0.3", "0.6", "0.9", "0.99"]
    in_r = [[sigma(d, lam, r, digits=20) for r in rs] for d in ds for lam in lams]
    in_d = [[sigma(d, lam, "0.5", digits=20) for d in ds] for lam in lams]
    in_lam = [[sigma(d, lam, "0.5", digits=20) for lam in lams] for d in ds]
    results = [_increasing_pairs(rows) for rows in (in_r, in_d, in_lam)]
    ok = all(r[0] for r in results)
    count = sum(r[1] for r in results)
    return Claim(
        "monotonicity",
        "V",
        "sigma increases monotonically with d, lam and r; r = 0 gives the lower bound in r.",
        None,
        f"{count} neighbouring pairs on a grid, all strictly increasing",
        holds_status(ok, "a neighbouring pair does not increase"),
        "Eq. (main) at 20 digits on a 5 x 5 x 5 grid (evidence, not a proof)",
        "Checked on a grid only; hypothesis tests probe random points.",
    )


register_derivations(
    "V", ("sigma-1d-derivation", "main-reduction", "bounds-derivation", "kappa-closed-form")
)
