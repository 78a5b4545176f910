import itertools
import json
from fractions import Fraction

import mpmath
import pytest
import sympy
from hypothesis import example, find, given, settings
from hypothesis import strategies as st

from cascade_theory.collision import m_s
from cascade_theory.core.params import ParameterError
from cascade_theory.driven.symbolic import (
    PROOF_STATUSES,
    certified_ms_sign,
    derivation_ids,
    ms_sign_change_mu,
    nonnegative_on_box,
    prove,
    prove_all,
)

t, p = sympy.symbols("t p", nonnegative=True)
unit = st.floats(0, 1, allow_nan=False)


# -- the box prover ------------------------------------------------------------
def test_box_prover_proves_and_refutes():
    assert nonnegative_on_box(t * (1 - t) * (1 - p), (t, p))[0]
    assert nonnegative_on_box((t - p) ** 2, (t, p))[0]
    assert nonnegative_on_box(1 - t**2 + p**2 * t**2, (t, p))[0]  # beta^2, via T = t^2
    assert not nonnegative_on_box(t - p, (t, p))[0]
    assert not nonnegative_on_box(t - sympy.Rational(1, 2), (t, p))[0]
    assert not nonnegative_on_box(t**2 - 3 * t + 1, (t, p))[0]  # not multi-affine: no proof


def test_equality_sets_of_the_inequalities():
    # beta^2 - (1 - alpha)^2 and 1 - alpha^2 - beta^2 (Eq. (ineq)), hand-factored:
    # 2(1-p) t (1-t) and 2 p (1-p) t^2.
    ok, _, zeros = nonnegative_on_box(2 * (1 - p) * t * (1 - t), (t, p))
    assert ok and set(zeros) == {"t = 0", "t = 1", "p = 1"}
    ok, _, zeros = nonnegative_on_box(2 * p * (1 - p) * t**2, (t, p))
    assert ok and set(zeros) == {"t = 0", "p = 0", "p = 1"}


@pytest.mark.slow
# -- the suite -------------------------------------------------------------------
def test_every_derivation_is_established():
    results = prove_all()
    assert [r.id for r in results] == derivation_ids()
    for r in results:
        assert r.status in PROOF_STATUSES
        assert r.status != "failed", r.id
        assert r.paper and r.shown and r.method


def test_qualifications_the_paper_omits():
    assert "mu = 0" in prove("ineq-sum").shown and "mu = 0" in prove("ineq-sum").qualification
    assert "mu = 0" in prove("ineq-squares").shown
    assert "non-strict" in prove("ms-signs").qualification
    assert "p > 0" in prove("ms-mixed-sign").qualification


@pytest.mark.slow
def test_derived_exponents_and_limits():
    assert "sigma = lambda + 2" in prove("sigma-1d-derivation").shown
    assert "V_0*exp(-c*t)" in prove("haff-law").shown
    shown = prove("energy-balance").shown
    assert "V ~ gamma^(1/(lambda - 2))" in shown
    assert "V ~ gamma^(1/(d + lambda - sigma))" in shown


def test_unknown_derivation():
    with pytest.raises(KeyError, match="no derivation"):
        prove("nope")


def test_ledger_carries_the_suite(ledger):
    claims = {c.id: c for c in ledger}
    for did in derivation_ids():
        assert f"sym-{did}" in claims
    assert claims["sym-ms-signs"].status == "qualified"
    assert claims["sym-sigma-1d-derivation"].status == "agrees"


@pytest.mark.slow
def test_cli_prove_json(cli):
    out = cli.run("prove", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["summary"]["failed"] == 0
    assert len(data["results"]) == len(derivation_ids())


# -- M_s signs (property tests at 50 digits) -----------------------------------
def _ms(s, mu, q):
    with mpmath.workdps(50):
        return m_s(mpmath.mpf(s), mpmath.mpf(mu), mpmath.mpf(q))


@given(st.floats(0.01, 1), unit, unit)
@example(1.0, 0.0, 0.5)
@example(1.0, 1.0, 0.5)
@example(0.5, 0.3, 0.0)
@example(0.5, 0.3, 1.0)
@example(1.0, 0.3, 0.5)
@example(1.0, 1.0, 1.175494351e-38)  # head-on, tiny p: beta = p out of 1 - (1 - p^2) mu
def test_ms_nonnegative_for_s_at_most_one(s, mu, q):
    value = _ms(s, mu, q)
    # beta = sqrt((1 - mu) + p^2 mu) keeps its relative accuracy (inputs are exact doubles),
    # so no rounding allowance beyond a few ulp is needed even head-on with tiny p
    assert value >= -(mpmath.mpf(10) ** -45)
    if 1e-6 < mu < 1 - 1e-6 and 1e-6 < q < 1 - 1e-6:  # away from the equality set
        assert value > 0


@given(st.floats(2, 20), unit, unit)
@example(2.0, 0.0, 0.5)
@example(2.0, 1.0, 0.5)
@example(2.0, 0.3, 0.0)
@example(2.0, 0.3, 1.0)
@example(3.0, 1.0, 0.0)
def test_ms_nonpositive_for_s_at_least_two(s, mu, q):
    value = _ms(s, mu, q)
    assert value <= mpmath.mpf(10) ** -45
    if 1e-6 < mu < 1 - 1e-6 and 1e-6 < q < 1 - 1e-6:
        assert value < 0


def test_hypothesis_finds_both_signs_between_one_and_two():
    points = st.tuples(st.floats(1.01, 1.9), st.floats(-30, 0).map(lambda e: 10.0**e), unit)
    quiet = settings(database=None, max_examples=2000)
    pos = find(points, lambda x: _ms(*x) > 0, settings=quiet)
    neg = find(points, lambda x: _ms(*x) < 0, settings=quiet)
    assert _ms(*pos) > 0 > _ms(*neg)


@given(st.floats(0.1, 5), st.floats(0.01, 0.99), st.floats(0.01, 0.99))
def test_ms_convex_in_s(s, mu, q):
    h = mpmath.mpf(1) / 100
    with mpmath.workdps(50):
        second = _ms(s + h, mu, q) - 2 * _ms(s, mu, q) + _ms(s - h, mu, q)
        assert second >= -(mpmath.mpf(10) ** -40)


@given(unit, st.floats(0, 0.99), st.floats(0.001, 0.01))
@example(1.0, 0.0, 0.01)
@example(0.0, 0.2, 0.01)
@example(1.0, 1.1754943508222875e-38, 0.0078125)  # head-on, tiny p: beta's cancellation
def test_sums_monotone_in_p(mu, q, dq):
    # d(alpha + beta)/dp = -t + p t^2 / beta <= 0 since p t <= beta; d(alpha^2 + beta^2)/dp
    # = -2(1 - 2p) mu: decreasing for p < 1/2, increasing for p > 1/2.
    from cascade_theory.collision import alpha, beta

    with mpmath.workdps(50):
        m, a, b = mpmath.mpf(mu), mpmath.mpf(q), mpmath.mpf(q) + dq
        slack = mpmath.mpf(10) ** -45  # beta without cancellation: a few ulp
        assert alpha(m, b) + beta(m, b) <= alpha(m, a) + beta(m, a) + slack
        sq = lambda x: alpha(m, x) ** 2 + beta(m, x) ** 2  # noqa: E731
        if b <= 0.5:
            assert sq(b) <= sq(a) + mpmath.mpf(10) ** -45
        if a >= 0.5:
            assert sq(b) >= sq(a) - mpmath.mpf(10) ** -45


# -- certified signs and the sign-change curve -------------------------------------
def test_certified_signs():
    F = Fraction
    assert certified_ms_sign(F(3, 2), F(1), F(1, 2)) == -1  # 2^(-1/2) - 1
    assert certified_ms_sign(F(199, 100), F(1, 2**400), F(1, 2)) == 1
    assert certified_ms_sign(F(3, 2), F(0), F(1, 2)) == 0
    assert certified_ms_sign(F(3, 2), F(1), F(0)) == 0
    assert certified_ms_sign(F(1, 2), F(1, 3), F(1, 4)) == 1  # s <= 1: proved non-negative


@pytest.mark.parametrize(("s", "q"), [(1.1, 0.5), (1.5, 0.25), (1.9, 0.5), (1.5, 0.05)])
def test_sign_change_curve_is_a_single_crossing(s, q):
    mu_star = ms_sign_change_mu(s, q)
    assert _ms(s, mu_star * (1 - 1e-6), q) > 0 > _ms(s, mu_star * (1 + 1e-6), q)
    grid = [mpmath.mpf(10) ** (-k / 4) for k in range(0, 200)]
    signs = [_ms(s, mu, q) > 0 for mu in grid]
    assert sum(a != b for a, b in itertools.pairwise(signs)) == 1


def test_sign_change_refuses_outside_the_mixed_range():
    with pytest.raises(ParameterError, match=r"s = 2\.5"):
        ms_sign_change_mu(2.5, 0.5)
    with pytest.raises(ParameterError, match="p = 0"):
        ms_sign_change_mu(1.5, 0)


def test_ms_sign_takes_the_model_rule():
    # The proofs' M_s is the collision model's (issue 13 item 2); the paper's by default.
    from cascade_theory.collision import PaperModel
    from cascade_theory.driven.symbolic import certified_ms_sign, ms_sign_change_mu

    assert (
        certified_ms_sign(Fraction(3, 2), Fraction(1), Fraction(1, 2), model=PaperModel) == -1
    )  # 1D: 2^-1/2 - 1
    assert (
        certified_ms_sign(Fraction(3, 2), Fraction(1, 10**4), Fraction(1, 2), model=PaperModel) == 1
    )
    mu0 = ms_sign_change_mu(1.5, 0.5, model=PaperModel)
    assert mu0 == ms_sign_change_mu(1.5, 0.5)
    with mpmath.workdps(30):  # M_s vanishes there (Sec. IV B, Eq. (sp) typed from the paper)
        mu, p = mpmath.mpf(mu0), mpmath.mpf("0.5")
        value = ((1 - p) * mpmath.sqrt(mu)) ** 1.5 + (1 - (1 - p**2) * mu) ** 0.75 - 1
        assert abs(value) < 1e-15
