"""Ledger entries for Sec. VII (time-dependent states).

The scaling function phi, its coefficients and asymptotics, and the freely
cooling simulations.

Each check is independent of the routine it checks where possible (direct
products against the modular form, residues against the closed form of a_n,
quadrature against the Laplace transform).
"""

from __future__ import annotations

import dataclasses
from fractions import Fraction
from pathlib import Path

import mpmath

from ..cooling.asymptotics import g_asymptotic, g_constants, small_x_fit, tail_ratio, x_at_level
from ..cooling.cutoff import a_n, dphi, g, h, one_minus_phi, phi
from ..core.precision import to_mpf
from .base import Claim, claim
from .derivations import register_derivations, symbolic_claim
from .evidence import VALIDATION, evidence_claim
from .rules import (
    combine,
    contradiction_status,
    coverage_status,
    holds_status,
    independent_check_status,
    log_asymptote_status,
    printed_coefficient_status,
    printed_value_status,
    qualified_if_status,
    tail_convergence_status,
)

__all__ = ["cooling_collapse_claim"]


def _n(x, k=6):
    return mpmath.nstr(x, k)


register_derivations("VII", ("haff-law",))


def _normalisation_ratio(lam: Fraction) -> mpmath.mpf:
    """The ratio c / [(1 - 2^-lam) int phi dy], c = 2^-lam/lam, int phi dy = h(0) (Eq. (hs))."""
    with mpmath.workdps(30):
        lm = to_mpf(lam)
        c = mpmath.mpf(2) ** -lm / lm
        return c / ((1 - mpmath.mpf(2) ** -lm) * h(0, lam, digits=25))


@claim("sym-cutoff-normalisation", "VII")
def _cutoff_normalisation() -> Claim:
    from ..driven.symbolic import prove

    proved = prove("cutoff-normalisation").status != "failed"
    at_half, at_one = _normalisation_ratio(Fraction(1, 2)), _normalisation_ratio(Fraction(1))
    base = symbolic_claim("cutoff-normalisation", contradiction_status(proved, at_half, 1e-12))
    return dataclasses.replace(
        base,
        computed=f"{base.computed} Numerically, with int phi dy = h(0) from the product of "
        f"Eq. (hs): c / [(1 - 2^-lam) int phi dy] = {_n(at_half, 12)} at lam = 1/2, "
        f"{_n(at_one, 12)} at lam = 1.",
    )


register_derivations("VII", ("cutoff-tail-form", "lam0-tail"))


@claim("cutoff-a1", "VII")
def _a1() -> Claim:
    value = a_n(1, 1, digits=30)
    printed = printed_value_status("3.46275", value)
    with mpmath.workdps(35):
        direct = 1 / mpmath.qp(mpmath.mpf(1) / 2)  # a_1 = prod_{k>=2} 1/(1 - 2^(1-k))
    ok = bool(abs(value - direct) < mpmath.mpf(10) ** -28)
    return Claim(
        "cutoff-a1",
        "VII, Eq. (an)",
        "phi(x) ~ a_1 exp(-2x) with a_1 = 3.46275 (lam = 1).",
        "3.46275",
        f"{_n(value, 20)} (= 1/(1/2; 1/2)_oo, mpmath.qp agrees to 28 digits: {ok})",
        combine([printed, independent_check_status(ok, "a_n against mpmath.qp")]),
        "closed form of a_n (modular eta) at 30 digits against mpmath.qp",
        f"a_1 rounds to {printed.reason}.",
    )


@claim("cutoff-phi0", "VII")
def _phi0() -> Claim:
    rows, ok = [], True
    for lam in (Fraction(1), Fraction(1, 2)):
        with mpmath.workdps(55):
            total = sum(a_n(n, lam, digits=50) for n in range(1, 120))
            gap = abs(total - 1)
        ok = ok and gap < mpmath.mpf(10) ** -48
        rows.append(f"lam = {lam}: |sum a_n - 1| = {_n(gap, 2)}")
    return Claim(
        "cutoff-phi0",
        "VII, Eqs. (phix), (phix-g)",
        "phi(0) = 1: the series of exponentials starts at 1.",
        None,
        "; ".join(rows) + " (119 terms, 50 digits)",
        holds_status(bool(ok), "sum a_n != 1"),
        "sum of the a_n at 50 digits",
        "sum a_n = 1 follows from g(0) = 1 (no pole at s = 0 in s h(s) - 1).",
    )


@claim("cutoff-functional-equation", "VII")
def _functional() -> Claim:
    worst = mpmath.mpf(0)
    points = [(Fraction(1, 2**60), 1), (Fraction(1, 2**8), 1), (1, 1), (8, 1)]
    points += [(Fraction(1, 2**40), Fraction(1, 2)), (3, Fraction(1, 2))]
    for x, lam in points:
        with mpmath.workdps(40):
            lamm = to_mpf(Fraction(lam))
            lhs = dphi(x, lam, digits=25) * to_mpf(Fraction(x)) ** (1 - lamm) / lamm
            b = mpmath.mpf(2) ** lamm
            rhs = b * (one_minus_phi(x, lam, digits=25) - one_minus_phi(2 * x, lam, digits=25))
            worst = max(worst, abs(lhs - rhs) / abs(rhs))
    return Claim(
        "cutoff-functional-equation",
        "VII, Eq. (phix-eq)",
        "phi'(x) = 2[phi(2x) - phi(x)] (lam = 1); phi'(y) = 2^lam [phi(2^lam y) - phi(y)].",
        None,
        f"largest relative residual {_n(worst, 3)} at {len(points)} points, x from 2^-60 to 8",
        holds_status(bool(worst < mpmath.mpf(10) ** -22), "the residual exceeds 1e-22"),
        "dphi and 1 - phi from independent series at 25 digits",
        "At x = 2^-60 both sides are of order 1e-550; the series cancel to that depth.",
    )


def _worst_residue() -> mpmath.mpf:
    """Largest |residue of h at s = -b^n / a_n - 1| from the direct product of Eq. (hs)."""
    worst = mpmath.mpf(0)
    for lam in (Fraction(1), Fraction(1, 2)):
        for n in (1, 2, 3):
            with mpmath.workdps(70):
                b = mpmath.mpf(2) ** to_mpf(lam)
                eps = mpmath.mpf(10) ** -35
                s = -(b**n) + eps
                prod, k = mpmath.mpf(1), 1
                while True:  # g(s)^-1 as the direct product of Eq. (hs)
                    term = s / b**k
                    prod *= 1 + term
                    if abs(term) < mpmath.mpf(10) ** -75:
                        break
                    k += 1
                residue = eps * (1 - 1 / prod) / s
                worst = max(worst, abs(residue / a_n(n, lam, digits=40) - 1))
    return worst


@claim("cutoff-laplace", "VII")
def _laplace() -> Claim:
    worst = _worst_residue()
    h0 = h(0, 1, digits=30)
    with mpmath.workdps(20):
        quad = mpmath.quad(lambda y: mpmath.exp(-y) * phi(y, 1, digits=15), [0, 1, 4, 20, 80])
        gap = abs(quad - h(1, 1, digits=15))
    ok = worst < mpmath.mpf(10) ** -30 and h0 == 1 and gap < 1e-12
    return Claim(
        "cutoff-laplace",
        "VII, Eqs. (hs), (an)",
        "h(s) = (1/s)(1 - prod 1/(1 + s/2^n)); phi is the sum of the residues a_n e^(-2^n x).",
        None,
        f"residues (s + b^n) h(s) at s = -b^n + 1e-35 equal a_n to {_n(worst, 2)} (n = 1..3, "
        f"lam = 1, 1/2); h(0) = {_n(h0)}; int e^-x phi dx - h(1) = {_n(gap, 2)}",
        holds_status(bool(ok), "a residue, h(0) or the quadrature differs"),
        "direct product at 70 digits; quadrature of phi at 15 digits",
        "The residues are a_n of Eq. (an-g) with 2^n replaced by 2^(lam n).",
    )


_TAIL_POINTS = ((5, 1), (20, 1), (100, 1), (100, Fraction(1, 2)), (10**4, Fraction(1, 2)))


@claim("cutoff-tail", "VII")
def _tail() -> Claim:
    rows, series = [], {}
    for x, lam in _TAIL_POINTS:
        gap = tail_ratio(x, lam) - 1
        series.setdefault(lam, []).append(float(gap))
        text = _n(gap, 3) if gap != 0 else "0 to 20 digits"
        rows.append(f"x = {x}, lam = {lam}: ratio - 1 = {text}")
    return Claim(
        "cutoff-tail",
        "VII",
        "phi(x) ~ a_1 exp(-2x) as x -> oo; generally phi ~ exp(-C x^lam), C = (lam c)^-1.",
        None,
        "phi / [a_1 exp(-(2x)^lam)]: " + "; ".join(rows),
        # every point: for each lam the gap must not grow with x and must end below 1e-18
        tail_convergence_status(list(series.values()), 1e-18),
        "phi from the series at 25 digits, measured to x = 1e4",
        "The approach is exp(-(b^2 - b) x^lam) from the second pole: fast for lam = 1, slow "
        "for small lam. The form exp(-C x^lam) is derived in sym-cutoff-tail-form.",
    )


@claim("g-large-s", "VII")
def _g_large() -> Claim:
    C, K = g_constants(1, digits=20)
    rows, leading_ratios, full_errors = [], [], []
    for s in (10**3, 10**6, 10**12, 10**20):
        with mpmath.workdps(30):
            gs = g(s, 1, digits=25)
            L = mpmath.log(s)
            ratio = gs / mpmath.exp(-C * L**2)
            full = gs / g_asymptotic(s, 1, digits=25) - 1
        leading_ratios.append(float(ratio))
        full_errors.append(float(full))
        rows.append(
            f"s = 1e{len(str(s)) - 1}: g/exp(-C ln^2 s) = {_n(ratio, 4)}, "
            f"g/asymptote - 1 = {_n(full, 2)}"
        )
    with mpmath.workdps(25):
        c_ok = bool(abs(C - 1 / (2 * mpmath.log(2))) < mpmath.mpf(10) ** -18)
    # floor 1e-11: the remainder's oscillation has amplitude 2 exp(-2 pi^2/ln 2) ~ 9e-13
    verdict = combine(
        [
            log_asymptote_status(leading_ratios, full_errors, 1e-11),
            holds_status(c_ok, "C is not (2 ln 2)^-1"),
        ]
    )
    return Claim(
        "g-large-s",
        "VII",
        "g(s) -> exp[-C (ln s)^2] as s -> oo with C = (2 ln 2)^-1 (finite-product estimate).",
        None,
        "; ".join(rows),
        verdict,
        "g as a product at 25 digits against the derived asymptote exp(-C L^2 + L/2 + K)",
        f"C = (2 ln 2)^-1 is right, but it fixes only the leading log-square: the next "
        f"correction is a factor e^K s^(1/2) (K = {_n(K, 8)}), so g(s) exp(C ln^2 s) grows like "
        f"s^(1/2) rather than tending to a constant. Derived by Jacobi's triple product and "
        f"Poisson summation; the remainder is O(1/s) plus an oscillation of amplitude "
        f"2 exp(-2 pi^2/ln 2) ~ 9e-13."
        if verdict.status == "qualified"
        else f"{verdict.reason or 'g exp(C ln^2 s) tends to a constant'}.",
    )


# The printed A = C/4 and the derived A = C differ by a factor 4; 1% separates them and
# allows the truncation of the five-term fit.
_A_REL_TOL = 0.01


@claim("one-minus-phi-small-x", "VII")
def _small_x() -> Claim:
    fit = small_x_fit(1, ks=(20, 30, 40, 60, 80, 100, 140, 200), digits=10)
    pts = fit["points"]
    local = ", ".join(f"2^-{p['k']}: {p['local_A']:.4f}" for p in [*pts[::2], pts[-1]])
    saddle = pts[-1]["saddle_ratio"]
    verdict = printed_coefficient_status(fit["A_fit"], fit["A_paper"], fit["A_derived"], _A_REL_TOL)
    return Claim(
        "one-minus-phi-small-x",
        "VII",
        "1 - phi(x) ~ exp[-A (ln 1/x)^2] as x -> 0 with A = C/4 = (8 ln 2)^-1 = 0.1803 (lam = 1).",
        "(8 ln 2)^-1",
        f"least-squares fit of -ln(1 - phi) = A w^2 + B w ln w + D w + E ln w + F (w = ln 1/x, "
        f"x = 2^-20 .. 2^-200): A = {fit['A_fit']:.5f}; local -ln(1 - phi)/w^2: {local}; "
        f"(1 - phi)/saddle-point form at 2^-200 = {saddle:.5f}",
        verdict,
        "1 - phi at 10 digits (working precision up to 6500 digits) and a fit",
        _small_x_explanation(fit) if verdict.status == "disagrees" else f"{verdict.reason}.",
    )


def _small_x_explanation(fit: dict) -> str:
    return (
        f"The coefficient is A = C = (2 ln 2)^-1 = {fit['A_derived']:.5f}, not C/4 = "
        f"{fit['A_paper']:.5f}: the Laplace variable s and 1/x are related by logarithmic "
        "factors only, so inverting exp[-C (ln s)^2] keeps C. The saddle point of the inverse "
        "transform gives 1 - phi ~ exp(F*)/(2 pi F'')^(1/2) with s y = 2 C ln s - 1/2 "
        "(asymptotics.one_minus_phi_saddle), whose ratio to the exact values tends to 1. "
        "Corrected: 1 - phi(x) ~ exp[-(ln 1/x)^2/(2 ln 2) + O(ln(1/x) ln ln(1/x))] for lam = 1, "
        "and exp[-lam (ln 1/x)^2/(2 ln 2) + ...] for general lam."
    )


@claim("cutoff-flat-origin", "VII")
def _flat() -> Claim:
    x = Fraction(1, 2**100)
    value = one_minus_phi(x, 1, digits=15)
    with mpmath.workdps(30):
        ratio = value / to_mpf(x) ** 50
    return Claim(
        "cutoff-flat-origin",
        "VII",
        "phi is non-analytic at x = 0: all its derivatives vanish there.",
        None,
        f"1 - phi(2^-100) = {_n(value, 6)}; (1 - phi(x))/x^50 = {_n(ratio, 3)} at x = 2^-100",
        holds_status(bool(ratio < mpmath.mpf(10) ** -100), "1 - phi is not flat at 0"),
        "1 - phi at 15 digits (cancellation depth about 1626 digits)",
        "1 - phi vanishes faster than any power, as the log-normal form requires.",
    )


def _trend_levels() -> tuple[list[str], list[float], list[float], list[float]]:
    rows, widths, flats, starts = [], [], [], []
    for lam in (Fraction(1), Fraction(1, 2), Fraction(1, 4)):
        x9, x5, x1 = (x_at_level(v, lam, digits=8) for v in (0.9, 0.5, 0.1))
        x999 = x_at_level(0.999, lam, digits=8)
        with mpmath.workdps(15):
            widths.append(float(mpmath.log(x1 / x9)))
            flats.append(float(mpmath.log(x5 / x999)))
            starts.append(float(x999))
        rows.append(
            f"lam = {lam}: ln(x_0.1/x_0.9) = {widths[-1]:.3f}, ln(x_0.5/x_0.999) = "
            f"{flats[-1]:.3f}, x_0.999 = {starts[-1]:.3g}"
        )
    return rows, widths, flats, starts


@claim("cutoff-lambda-trend", "VII")
def _trend() -> Claim:
    rows, widths, flats, starts = _trend_levels()
    sharper = widths[0] < widths[1] < widths[2]
    flatter_relative = flats[0] < flats[1] < flats[2]
    # In absolute x the flat region x < x_0.999 grows as lam decreases: the statement then
    # holds only relative to the cut-off scale.
    absolute_reversed = starts[0] < starts[1] < starts[2]
    return Claim(
        "cutoff-lambda-trend",
        "VII, Fig. (phix)",
        "As lam decreases the cut-off becomes less sharp and the flat region near x = 0 less "
        "broad.",
        None,
        "; ".join(rows),
        qualified_if_status(sharper and flatter_relative, absolute_reversed),
        "phi at 8 digits, levels found by bisection in ln x",
        "In ln x, relative to the cut-off scale x_0.5, both hold: the drop from 0.9 to 0.1 "
        "widens and phi leaves 1 (at 0.999) a larger factor below x_0.5. In absolute x, with "
        "V normalised as in the paper (int phi dy = 1/(2^lam - 1)), the cut-off moves out as "
        "lam decreases and the flat region x < x_0.999 grows.",
    )


@claim("cutoff-hs-equation", "VII")
def _hs_equation() -> Claim:
    worst = mpmath.mpf(0)
    for s in (Fraction(1, 10), Fraction(1), Fraction(7), Fraction(100)):
        with mpmath.workdps(40):
            lhs = (2 + to_mpf(s)) * h(s, 1, digits=30)
            rhs = 1 + h(s / 2, 1, digits=30)
            worst = max(worst, abs(lhs - rhs) / abs(rhs))
    with mpmath.workdps(40):
        eps = mpmath.mpf(10) ** -15
        g0 = g(0, 1, digits=30)
        slope = (g(Fraction(1, 10**15), 1, digits=35) - g0) / eps  # g'(0) = -sum 2^-n = -1
    ok = worst < mpmath.mpf(10) ** -28 and g0 == 1 and abs(slope + 1) < 1e-12
    return Claim(
        "cutoff-hs-equation",
        "VII, Eq. (hs-eq)",
        "(2 + s) h(s) = 1 + h(s/2) with h(0) = 1; g(s) = (1 + s/2)^-1 g(s/2) with g(0) = 1 "
        "and g'(0) = -1.",
        None,
        f"largest relative residual of Eq. (hs-eq) at s = 0.1, 1, 7, 100: {_n(worst, 3)}; "
        f"g(0) = {_n(g0)}, g'(0) = {_n(slope, 12)} (difference quotient, step 1e-15)",
        holds_status(bool(ok), "a residual, g(0) or g'(0) is off"),
        "h and g from the product of Eq. (hs) at 30 digits",
        "Eq. (hs-eq) is the Laplace transform of Eq. (phix-eq) with phi(0) = 1.",
    )


_COOLING = (
    "cooling-1d-hard-spheres",
    "cooling-1d-hard-spheres-deterministic",
    "cooling-cascade-hard-spheres",
    "cooling-cascade-lam-half",
)


def _cooling_claim(ev, statement: str) -> Claim:
    rows, verdicts, present = [], [], []
    for name in _COOLING:
        res = ev.scenes.get(name)
        if not res:
            continue
        present.append(name)
        lam = res["scene"]["scene"]["lam"]
        collapse_ok = res["collapse_max_deviation"] <= 0.05
        haff_ok = abs(res["cutoff_decay_exponent"] * lam + 1) < 0.1
        verdicts.append(
            holds_status(
                collapse_ok and haff_ok,
                f"{name} does not collapse (deviation above 0.05) or V(t) misses Haff's law",
            )
        )
        rows.append(
            f"{name}: collapse deviation {res['collapse_max_deviation']:.4f}, "
            f"V ~ t^{res['cutoff_decay_exponent']:.3f} (theory {-1 / lam:g}), "
            f"tail rate {res.get('tail_rate', float('nan')):.3f} "
            f"(theory {2**lam:.3f})"
        )
    coverage = coverage_status(present, _COOLING)
    verdict = combine([*verdicts, coverage])
    failed = [v.reason for v in verdicts if v.reason] + (
        [coverage.reason] if coverage.reason else []
    )
    return Claim(
        "sim-cooling-collapse",
        "VII, Figs. (scaling), (vt)",
        statement,
        None,
        "; ".join(rows),
        verdict,
        "the nonlinear 1D velocity-bin integrator and the freely cooling linear cascade "
        "(cascade_theory/data/validation.json)",
        "The nonlinear 1D Boltzmann equation (the paper's Monte Carlo over velocity bins and "
        "a deterministic integrator on the same grid, lam = 1) and the linear tail process "
        "(lam = 1 and 1/2) all collapse onto the exact phi."
        if not failed
        else "Not confirmed: " + "; ".join(failed) + ".",
    )


def cooling_collapse_claim(path: Path = VALIDATION) -> Claim:
    """The claim ``sim-cooling-collapse`` from the validation evidence at ``path``.

    Examples
    --------
    >>> cooling_collapse_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    statement = (
        "Free cooling: f(v, t)/f_s(v) collapses onto phi(v/V(t)) with V(t) decaying by "
        "Haff's law, V ~ t^(-1/lam); the tail of the cooling distribution is exponential."
    )
    return evidence_claim(
        "sim-cooling-collapse",
        "VII",
        statement,
        _COOLING,
        lambda ev: _cooling_claim(ev, statement),
        path,
    )


claim("sim-cooling-collapse", "VII")(cooling_collapse_claim)
