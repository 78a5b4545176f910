"""The status rules of the ledger: computed quantities in, a :class:`Verdict` out.

Every claim's status comes from one or more of these functions (combined with
:func:`~cascade_theory.claims.base.weakest`), never from a literal.  Each rule
declares the statuses it can return; ``tests/claims/test_rules.py`` reaches
every one of them on synthetic inputs.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from decimal import Decimal
from itertools import pairwise

import mpmath

from .base import Status, Verdict, rule, weakest

__all__ = [
    "below_critical_status",
    "cited_status",
    "combine",
    "contradiction_status",
    "convergence_status",
    "coverage_status",
    "derivation_status",
    "ensembles_status",
    "estimator_status",
    "evidence_status",
    "extrapolations_status",
    "fit_form_status",
    "holds_status",
    "independent_check_status",
    "interval_status",
    "log_asymptote_status",
    "printed_coefficient_status",
    "printed_value_status",
    "provenance_status",
    "qualified_if_status",
    "scaling_regime_status",
    "tail_convergence_status",
]

A, Q, D, U = Status.AGREES, Status.QUALIFIED, Status.DISAGREES, Status.UNVERIFIABLE


def _unknown(x: object) -> bool:
    return x is None or (isinstance(x, float) and math.isnan(x))


def combine(verdicts: Iterable[Verdict]) -> Verdict:
    """The weakest of several verdicts (all deciding rules recorded once, in order).

    Examples
    --------
    >>> combine([holds_status(True), holds_status(False, "x")]).status
    <Status.DISAGREES: 'disagrees'>
    """
    verdicts = list(verdicts)
    if not verdicts:
        raise ValueError("combine needs at least one verdict")
    out = verdicts[0]
    for v in verdicts[1:]:
        out = weakest(out, v)
    return Verdict(out.status, out.reason, tuple(dict.fromkeys(out.rules)))


@rule(A, D)
def printed_value_status(printed: str, computed: mpmath.mpf) -> tuple[Status, str]:
    """Compare a printed decimal with a computed value, allowing rounding only.

    The verdict's ``reason`` is the computed value rounded to the printed digits.

    Examples
    --------
    >>> import mpmath
    >>> printed_value_status("4.15", mpmath.mpf("4.149219"))[:2]
    (<Status.AGREES: 'agrees'>, '4.15')
    >>> printed_value_status("4.1922", mpmath.mpf("4.149219"))[:2]
    (<Status.DISAGREES: 'disagrees'>, '4.1492')
    """
    places = -Decimal(printed).as_tuple().exponent
    with mpmath.workdps(places + 30):
        rounded = mpmath.nstr(computed, places + len(str(int(abs(computed)))), strip_zeros=False)
    rounded_dec = Decimal(rounded).quantize(Decimal(1).scaleb(-places))
    return (A if rounded_dec == Decimal(printed) else D), str(rounded_dec)


@rule(A, D)
def holds_status(holds: bool, failure: str = "") -> tuple[Status, str]:
    """A statement checked by a computed condition: agrees iff it holds.

    Examples
    --------
    >>> holds_status(1 + 1 == 2).status
    <Status.AGREES: 'agrees'>
    """
    return (A, "") if holds else (D, failure)


@rule(A, U)
def independent_check_status(passed: bool, what: str = "") -> tuple[Status, str]:
    """A cap: a value whose independent cross-check failed cannot be verified.

    Examples
    --------
    >>> independent_check_status(False, "qp differs").status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    return (A, "") if passed else (U, f"independent check failed: {what}")


@rule(A, D, U)
def cited_status(check: bool | None, reason: str = "") -> tuple[Status, str]:
    """A cited result: unverifiable without an independent check, else as the check says.

    Examples
    --------
    >>> cited_status(None, "a result of the literature").status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    if check is None:
        return U, reason
    return (A, "") if check else (D, reason)


@rule(A, Q)
def ensembles_status(p_value: float | None, alpha: float = 0.01) -> tuple[Status, str]:
    """Two independent ensembles of a scan against each other: their errors confirmed or not.

    The chi-square p-value of the ensembles' differences in their combined errors
    (:func:`~cascade_theory.sim.convergence.ensemble_agreement`); below ``alpha`` the
    errors are not confirmed, and a comparison made with them is at most qualified.

    Examples
    --------
    >>> ensembles_status(0.3).status, ensembles_status(0.002).status
    (<Status.AGREES: 'agrees'>, <Status.QUALIFIED: 'qualified'>)
    """
    if _unknown(p_value):
        return Q, "no second ensemble: the errors are not confirmed"
    if p_value < alpha:
        return Q, f"the two ensembles differ (chi-square p = {p_value:.2g}): errors not confirmed"
    return A, ""


@rule(A, Q)
def extrapolations_status(z: float | None, alpha: float = 0.01) -> tuple[Status, str]:
    """Two independent ensembles' own extrapolations: the extrapolation's error confirmed.

    ``z`` is their difference in the combined errors
    (:func:`~cascade_theory.sim.convergence.ensemble_extrapolations`); a two-sided
    normal probability below ``alpha`` leaves the extrapolation at most qualified.
    No second ensemble is no test (the points' own test, :func:`ensembles_status`,
    caps that case).

    Examples
    --------
    >>> extrapolations_status(1.2).status, extrapolations_status(3.1).status
    (<Status.AGREES: 'agrees'>, <Status.QUALIFIED: 'qualified'>)
    """
    from scipy.stats import norm

    if _unknown(z):
        return A, ""
    p = float(2 * norm.sf(abs(z)))
    if p < alpha:
        return Q, (
            f"the two ensembles' extrapolations differ by {z:+.1f} errors (p = {p:.2g}): "
            "the extrapolation's error is not confirmed"
        )
    return A, ""


@rule(A, Q)
def fit_form_status(chi2: float | None, dof: int | None, alpha: float = 0.01) -> tuple[Status, str]:
    """A fitted form against its own chi-square: kept, or rejected (then no extrapolation).

    Examples
    --------
    >>> fit_form_status(6.4, 3).status, fit_form_status(21.3, 4).status
    (<Status.AGREES: 'agrees'>, <Status.QUALIFIED: 'qualified'>)
    """
    from scipy.stats import chi2 as chi2_dist

    if _unknown(chi2) or not dof or dof < 1:
        return A, ""
    p = float(chi2_dist.sf(chi2, dof))
    if p < alpha:
        return Q, (
            f"the derived form is rejected by its chi2 ({chi2:.1f}/{dof}, p = {p:.1g}): the "
            "extrapolation is not a measurement"
        )
    return A, ""


@rule(A, Q)
def estimator_status(deviation: float | None, err: float | None, at: float) -> tuple[Status, str]:
    """The estimator on the linear theory (whose limit is Eq. (main)): within 3 errors or not.

    ``deviation`` is the thermal cascade's local exponent minus Eq. (main) at the
    largest range ``at`` (where the derived corrections are below 1e-3); failing it,
    the same estimator applied to the gas does not measure sigma.

    Examples
    --------
    >>> estimator_status(-0.0024, 0.006, 1e5).status, estimator_status(-0.021, 0.0009, 1e5).status
    (<Status.AGREES: 'agrees'>, <Status.QUALIFIED: 'qualified'>)
    """
    if _unknown(deviation) or _unknown(err):
        return A, ""
    if abs(deviation) > 3 * err:
        return Q, (
            f"the estimator misses Eq. (main) on the linear theory itself at V/v0 = {at:.0e} "
            f"({deviation:+.4f}, {deviation / err:+.1f} err): not a measurement of sigma"
        )
    return A, ""


@rule(A, Q, D)
def qualified_if_status(holds: bool, qualification_applies: bool) -> tuple[Status, str]:
    """Holds, holds only with the (computed) qualification, or fails.

    Examples
    --------
    >>> qualified_if_status(True, True).status
    <Status.QUALIFIED: 'qualified'>
    """
    if not holds:
        return D, "the statement fails"
    return (Q, "the qualification applies") if qualification_applies else (A, "")


@rule(A, Q, D, U)
def derivation_status(
    proof_status: str, contradicts: bool, qualification: str
) -> tuple[Status, str]:
    """The status of a symbolic derivation from the proof's outcome and flags.

    Examples
    --------
    >>> derivation_status("proved", False, "").status
    <Status.AGREES: 'agrees'>
    """
    if proof_status == "failed":
        return U, "the derivation failed"
    if contradicts:
        return D, "what was shown contradicts the printed statement"
    return (Q, qualification) if qualification else (A, "")


@rule(A, D, U)
def contradiction_status(proved: bool, ratio: object, tol: float) -> tuple[Status, str]:
    """A printed relation against the derived one: disagrees iff their ratio differs from 1.

    Examples
    --------
    >>> contradiction_status(True, 2.0, 1e-12).status
    <Status.DISAGREES: 'disagrees'>
    """
    if not proved:
        return U, "the derivation failed"
    gap = abs(float(ratio) - 1)
    if gap > tol:
        return D, f"the printed and derived relations differ by the factor {float(ratio):.6g}"
    return A, ""


@rule(A, D)
def tail_convergence_status(series: Sequence[Sequence[float]], tol: float) -> tuple[Status, str]:
    """Convergence judged at every point, not the last one only.

    Each series of ``|ratio - 1|`` (ordered in x) must not grow (by more than
    ``tol``) and must end below ``tol``.

    Examples
    --------
    >>> tail_convergence_status([[1e-3, 1e-9, 0.0], [0.3, 1e-20]], 1e-18).status
    <Status.AGREES: 'agrees'>
    """
    for k, gaps in enumerate(series):
        gaps = [abs(g) for g in gaps]
        if any(b > a + tol for a, b in pairwise(gaps)):
            return D, f"series {k}: the gap grows with x"
        if not gaps[-1] <= tol:
            return D, f"series {k}: the last gap {gaps[-1]:.3g} exceeds {tol:g}"
    return A, ""


@rule(A, Q, D)
def log_asymptote_status(
    leading_ratios: Sequence[float], full_rel_errors: Sequence[float], floor: float
) -> tuple[Status, str]:
    """``g(s) -> exp(-C L^2)`` (L = ln s) judged at every point of an increasing s grid.

    Disagrees unless the derived asymptote built on the same C converges: each
    ``|g/asymptote - 1|`` no larger than the one before (or below ``floor``, the
    size of the known oscillation) and the last below ``floor``.  Then agrees if
    ``g / exp(-C L^2)`` settles to a constant (last step below 0.1%), and is
    qualified if it keeps changing: the leading form alone is not the limit.

    Examples
    --------
    >>> log_asymptote_status([2.0, 20.0, 2e3], [1e-3, 1e-6, 1e-12], 1e-11).status
    <Status.QUALIFIED: 'qualified'>
    """
    full = [abs(e) for e in full_rel_errors]
    grows = any(b > max(a, floor) for a, b in pairwise(full))
    if grows or not full[-1] <= floor:
        return D, "the asymptote with this C does not converge to g"
    if abs(leading_ratios[-1] / leading_ratios[-2] - 1) < 1e-3:
        return A, ""
    return Q, "g exp(C ln^2 s) does not tend to a constant; the corrected asymptote converges"


@rule(A, D, U)
def printed_coefficient_status(
    measured: float, printed: float, derived: float, rel_tol: float
) -> tuple[Status, str]:
    """A printed coefficient against a measured one (and the derived alternative).

    Agrees if the measurement is within ``rel_tol`` of the printed value;
    disagrees if it is not but matches the derived value; unverifiable if it
    matches neither (the measurement is inconclusive).

    Examples
    --------
    >>> printed_coefficient_status(0.7215, 0.1803, 0.7213, 0.01).status
    <Status.DISAGREES: 'disagrees'>
    """
    if abs(measured / printed - 1) <= rel_tol:
        return A, ""
    if abs(measured / derived - 1) <= rel_tol:
        return D, f"measured {measured:.5g} is the derived {derived:.5g}, not {printed:.5g}"
    return U, f"measured {measured:.5g} matches neither {printed:.5g} nor {derived:.5g}"


@rule(A, Q, D, U)
def interval_status(
    estimate: float, stat_lo: float, stat_hi: float, systematic: float | None, theory: float
) -> tuple[Status, str]:
    """A simulated value against the theory, statistical interval first.

    Agrees if the statistical interval covers the theory; qualified if the
    window systematic is unknown (``None``/NaN: never taken as 0), or if only
    the systematic makes ``[stat_lo - sys, stat_hi + sys]`` cover it (stated in
    the reason); disagrees if even that misses; unverifiable without an estimate.

    Examples
    --------
    >>> interval_status(4.138, 4.135, 4.142, 0.022, 4.149).reason
    'the statistical interval misses the theory by 0.17%; only the window systematic covers it'
    """
    if _unknown(estimate) or _unknown(stat_lo) or _unknown(stat_hi):
        return U, "no estimate"
    if stat_lo <= theory <= stat_hi:
        if _unknown(systematic):
            return Q, "the window systematic is unknown"
        return A, ""
    gap = (stat_lo - theory if theory < stat_lo else theory - stat_hi) / theory
    misses = f"the statistical interval misses the theory by {100 * gap:.2f}%"
    if _unknown(systematic):
        return Q, misses + "; the window systematic is unknown"
    if stat_lo - systematic <= theory <= stat_hi + systematic:
        return Q, misses + "; only the window systematic covers it"
    return D, misses + ", beyond the window systematic"


@rule(A, Q, U)
def coverage_status(present: Sequence[str], expected: Sequence[str]) -> tuple[Status, str]:
    """Which of the expected evidence entries are present: all, some, or none.

    Examples
    --------
    >>> coverage_status(["a"], ["a", "b"]).reason
    'missing from the evidence: b'
    """
    missing = [e for e in expected if e not in present]
    if not missing:
        return A, ""
    if len(missing) == len(expected):
        return U, "no evidence: " + ", ".join(missing)
    return Q, "missing from the evidence: " + ", ".join(missing)


@rule(A, U)
def evidence_status(found: bool, what: str) -> tuple[Status, str]:
    """A cap: without its evidence a statistical claim is unverifiable.

    Examples
    --------
    >>> evidence_status(False, "validation.json not found").status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    return (A, "") if found else (U, what)


@rule(A, Q)
def provenance_status(stale: Sequence[str]) -> tuple[Status, str]:
    """A cap: evidence that is stale or without provenance supports at most ``qualified``.

    Examples
    --------
    >>> provenance_status(["no provenance recorded"]).reason
    'the simulation evidence is stale (no provenance recorded)'
    """
    if not stale:
        return A, ""
    return Q, f"the simulation evidence is stale ({'; '.join(stale)})"


@rule(A, D)
def below_critical_status(statistic: float, critical: float) -> tuple[Status, str]:
    """A goodness-of-fit statistic against its critical value.

    Examples
    --------
    >>> below_critical_status(0.003, 0.0043).status
    <Status.AGREES: 'agrees'>
    """
    if statistic < critical:
        return A, ""
    return D, f"the statistic {statistic:.4g} reaches the critical value {critical:.4g}"


@rule(A, Q, D)
def scaling_regime_status(
    balance_ok: bool, exponents_ok: bool, regime_reached: bool
) -> tuple[Status, str]:
    """Scaling exponents of a scan against the theory.

    The balance must hold; exponents off the theory are excused (qualified)
    only while the asymptotic regime is computed not to be reached.

    Examples
    --------
    >>> scaling_regime_status(True, False, False).status
    <Status.QUALIFIED: 'qualified'>
    """
    if not balance_ok:
        return D, "the energy balance fails"
    if exponents_ok:
        return A, ""
    if not regime_reached:
        return Q, "the exponents differ, and the asymptotic regime is not reached in the scan"
    return D, "the exponents differ although the asymptotic regime is reached"


@rule(A, Q, D)
def convergence_status(
    extrapolated: float, err: float | None, theory: float, subject: str = "the extrapolation"
) -> tuple[Status, str]:
    """An estimate against the theory: agrees within 2 err, disagrees beyond 3 err.

    An unknown or non-positive error leaves the claim qualified.  ``subject`` names
    the estimate in the reason (an extrapolation, or a local exponent at one range).

    Examples
    --------
    >>> convergence_status(4.17, 0.01, 4.1492).status
    <Status.QUALIFIED: 'qualified'>
    >>> convergence_status(4.2, 0.01, 4.1492, "it").reason
    'it misses the theory by 5.1 errors'
    """
    if _unknown(err) or not err > 0:
        return Q, f"the error of {subject} is unknown"
    dev = abs(extrapolated - theory) / err
    if dev <= 2:
        return A, ""
    if dev > 3:
        return D, f"{subject} misses the theory by {dev:.1f} errors"
    return Q, f"{subject} is {dev:.1f} errors from the theory"
