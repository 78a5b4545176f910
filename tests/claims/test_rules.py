"""Every status rule of the ledger, driven to each outcome it declares on synthetic inputs.

The inputs are built by hand so that the expected status follows from the
rule's documented definition (no value is taken from the code under test);
boundary cases sit just inside and just outside each threshold.
"""

import math

import mpmath
import pytest

from cascade_theory.claims import RULES, Status
from cascade_theory.claims import rules as sr
from cascade_theory.claims.base import LedgerError, Verdict, rule, weakest

A, Q, D, U = Status.AGREES, Status.QUALIFIED, Status.DISAGREES, Status.UNVERIFIABLE
NAN = float("nan")

# rule name -> [(args, expected status)]
CASES = {
    "printed_value_status": [
        (("5.23365", mpmath.mpf("5.2336526")), A),
        (("5.23366", mpmath.mpf("5.2336526")), D),
        (("4.1492", mpmath.mpf("4.14926")), D),  # truncation is not rounding
        (("4.1493", mpmath.mpf("4.14926")), A),
    ],
    "holds_status": [((True,), A), ((False, "why"), D)],
    "independent_check_status": [((True,), A), ((False, "x"), U)],
    "cited_status": [((None, "cited"), U), ((True,), A), ((False, "no"), D)],
    "qualified_if_status": [((True, False), A), ((True, True), Q), ((False, True), D)],
    "derivation_status": [
        (("proved", False, ""), A),
        (("proved", False, "equality at p = 0"), Q),
        (("proved", True, ""), D),
        (("failed", False, ""), U),
    ],
    "contradiction_status": [
        ((True, 2.0, 1e-12), D),
        ((True, 1.0 + 1e-13, 1e-12), A),
        ((True, 1.0 + 1e-11, 1e-12), D),
        ((False, 2.0, 1e-12), U),
    ],
    "tail_convergence_status": [
        (([[1e-3, 1e-9, 0.0], [0.35, 7e-3, 2e-8, 0.0]], 1e-18), A),
        (([[1e-3, 1e-9, 2e-18]], 1e-18), D),  # the last gap above the tolerance
        (([[1e-3, 1e-2, 0.0]], 1e-18), D),  # grows in between: the last point alone passes
        (([[0.0], [5e-4, 1e-3]], 1e-18), D),  # the second series grows
    ],
    "log_asymptote_status": [
        # leading ratio growing like s^(1/2), full form converging: qualified
        (([2.8, 88.0, 8.8e4, 8.8e8], [2e-3, 2e-6, 2.6e-12, -7.9e-13], 1e-11), Q),
        # leading ratio settled (last step 1e-4 relative): agrees
        (([1.5, 1.41, 1.4141, 1.41424], [2e-3, 2e-6, 2.6e-12, 1e-13], 1e-11), A),
        # the full form stops converging (a wrong C): disagrees
        (([2.8, 88.0, 8.8e4, 8.8e8], [2e-3, 2e-6, 1e-4, 1e-2], 1e-11), D),
        # converging but not down to the floor: disagrees
        (([2.8, 88.0, 8.8e4, 8.8e8], [2e-3, 1e-4, 1e-6, 1e-8], 1e-11), D),
    ],
    "printed_coefficient_status": [
        ((0.72148, 0.18034, 0.72135, 0.01), D),  # the fit is C, the paper prints C/4
        ((0.18040, 0.18034, 0.72135, 0.01), A),
        ((0.40000, 0.18034, 0.72135, 0.01), U),
    ],
    "interval_status": [
        ((4.1490, 4.1450, 4.1530, 0.02, 4.1492), A),
        ((4.1490, 4.1450, 4.1530, None, 4.1492), Q),  # systematic unknown, never 0
        ((4.1490, 4.1450, 4.1530, NAN, 4.1492), Q),
        ((4.1384, 4.1350, 4.1417, 0.0224, 4.1492), Q),  # issue 18: only the systematic covers
        ((4.1384, 4.1350, 4.1417, 0.0050, 4.1492), D),  # misses even with the systematic
        ((5.2450, 5.2391, 5.2509, 0.0, 5.2337), D),  # a systematic of 0 adds nothing
        ((4.1384, 4.1350, 4.1417, None, 4.1492), Q),
        ((NAN, NAN, NAN, 0.01, 3.0), U),
    ],
    "coverage_status": [
        ((["a", "b"], ["a", "b"]), A),
        ((["a"], ["a", "b"]), Q),
        (([], ["a", "b"]), U),
    ],
    "evidence_status": [((True, "x"), A), ((False, "missing"), U)],
    "provenance_status": [(([],), A), ((["no provenance recorded"],), Q)],
    "below_critical_status": [((0.0030, 0.0043), A), ((0.0043, 0.0043), D), ((0.01, 0.0043), D)],
    "scaling_regime_status": [
        ((True, True, True), A),
        ((True, False, False), Q),
        ((True, False, True), D),
        ((False, True, True), D),
    ],
    "ensembles_status": [  # issue 28: the chi-square p of two ensembles' differences
        ((0.37,), A),
        ((0.0101,), A),  # just above alpha = 0.01
        ((0.0099,), Q),
        ((None,), Q),  # one ensemble only: the errors are not confirmed
    ],
    "extrapolations_status": [  # two-sided normal p of z against alpha = 0.01
        ((1.2,), A),
        ((-2.57,), A),  # p = 0.0102: just kept
        ((2.59,), Q),  # p = 0.0096: just not confirmed
        ((None,), A),  # no second ensemble: no test here (ensembles_status caps it)
    ],
    "fit_form_status": [  # chi-square survival (scipy.stats.chi2.sf) against alpha = 0.01
        ((6.4, 3), A),  # p = 0.094
        ((13.2, 4), A),  # p = 0.01034: just kept
        ((13.3, 4), Q),  # p = 0.00990: just rejected
        ((21.3, 4), Q),  # p = 2.8e-4 (2D hard spheres, first ensembles)
        ((None, None), A),  # no fit: nothing to reject
    ],
    "estimator_status": [  # the linear theory's local exponent minus Eq. (main) at 1e5
        ((-0.0024, 0.006, 1e5), A),  # 0.4 err
        ((0.0179, 0.006, 1e5), A),  # 2.98 err
        ((0.0181, 0.006, 1e5), Q),  # 3.02 err
        ((-0.021, 0.0009, 1e5), Q),  # 1D hard spheres: 23 err
    ],
    "convergence_status": [
        ((4.1500, 0.001, 4.1492), A),  # 0.8 err
        ((4.15119, 0.001, 4.1492), A),  # 1.99 err: just inside "agrees"
        ((4.15122, 0.001, 4.1492), Q),  # 2.02 err: just outside
        ((4.1517, 0.001, 4.1492), Q),  # 2.5 err
        ((4.1523, 0.001, 4.1492), D),  # 3.1 err
        ((4.1492, None, 4.1492), Q),  # error unknown
        ((4.1492, NAN, 4.1492), Q),
        ((4.1492, 0.0, 4.1492), Q),
    ],
}


def _cases():
    for name, cases in CASES.items():
        for k, (args, expected) in enumerate(cases):
            yield pytest.param(name, args, expected, id=f"{name}-{k}")


@pytest.mark.parametrize(("name", "args", "expected"), list(_cases()))
def test_rule_on_synthetic_input(name, args, expected):
    verdict = getattr(sr, name)(*args)
    assert isinstance(verdict, Verdict)
    assert verdict.status == expected
    assert verdict.rules == (name,)


def test_every_rule_reaches_every_declared_outcome():
    assert set(CASES) == set(RULES), "a rule without synthetic cases, or a case without a rule"
    for name, outcomes in RULES.items():
        assert len(outcomes) >= 2, f"{name} can return only {outcomes}"
        assert {expected for _, expected in CASES[name]} == set(outcomes), name


def test_ledger_statuses_come_from_exercised_rules(ledger):
    for c in ledger:
        assert c.verdict.rules, c.id
        for name in c.verdict.rules:
            assert name in CASES, f"{c.id} decided by untested rule {name}"
        assert any(c.status in RULES[n] for n in c.verdict.rules), c.id


def test_printed_value_reason_is_the_rounded_value():
    # 4.149219 rounded to the 4 decimals of "4.1922" is 4.1492 (Sec. V misprint)
    assert sr.printed_value_status("4.1922", mpmath.mpf("4.149219")).reason == "4.1492"


def test_interval_reason_states_the_systematic():
    v = sr.interval_status(2.9276, 2.9251, 2.9301, 0.4497, 3.0)  # issue 18: 1D hard spheres
    assert v.status == Q and "only the window systematic" in v.reason


def test_combine_takes_the_weakest_and_records_each_rule_once():
    v = sr.combine([sr.holds_status(True), sr.provenance_status(["stale"]), sr.holds_status(True)])
    assert v.status == Q and v.rules == ("holds_status", "provenance_status")
    assert sr.combine([sr.holds_status(False), sr.evidence_status(False, "none")]).status == U
    with pytest.raises(ValueError, match="at least one"):
        sr.combine([])


def test_weakest_keeps_the_stronger_verdict_when_the_cap_passes():
    v = weakest(sr.holds_status(False, "x"), sr.provenance_status([]))
    assert v.status == D and v.reason == "x"


def test_a_rule_returning_an_undeclared_status_raises():
    @rule(A, D)
    def bad_status():
        return Q, ""

    try:
        with pytest.raises(LedgerError, match="bad_status"):
            bad_status()
    finally:
        RULES.pop("bad_status")


def test_unknown_is_not_zero():
    # the same statistical miss: a systematic of 0 disagrees, an unknown one is qualified
    assert sr.interval_status(1.0, 0.9, 0.95, 0.0, 1.0).status == D
    assert sr.interval_status(1.0, 0.9, 0.95, math.nan, 1.0).status == Q
