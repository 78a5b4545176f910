"""Certified enclosures for every law of r (issue 14): finite, Beta, uniform reaching r = 1.

Reference values are independent of the package: the root function of Eq. (root)
averaged over r is written out here with mpmath (Eq. (main) at fixed r, then
tanh-sinh over the law's density), and the paper's own sigma(d, lam, r) for point
masses.  "Certified contains the mpmath sigma" is the property of the issue.
"""

from __future__ import annotations

import json
from fractions import Fraction

import flint
import mpmath
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory import sigma
from cascade_theory.collision import (
    BetaLaw,
    RandomRestitutionModel,
    RestitutionMixture,
    UniformLaw,
    parse_restitution,
    restitution_model,
)
from cascade_theory.collision.restitution import FiniteLaw
from cascade_theory.core.params import ParameterError
from cascade_theory.core.precision import arb_workdps
from cascade_theory.driven.exponent import sigma_enclosure


def g_at_r(s, d, lam, r):
    """Eq. (main) at fixed r, typed out: q^s R(s) + 2F1(-s/2, (lam+1)/2; (d+lam)/2; 1-p^2) - 1."""
    p, q = (1 - r) / 2, (1 + r) / 2
    b, c = (lam + 1) / 2, (d + lam) / 2
    R = mpmath.gamma((s + lam + 1) / 2) * mpmath.gamma(c)
    R /= mpmath.gamma((s + lam + d) / 2) * mpmath.gamma(b)
    return q**s * R + mpmath.hyp2f1(-s / 2, b, c, 1 - p * p) - 1


def reference_g(s, d, lam, density, lo, hi):
    """E_r[G_r(s)] = int density(r) G_r(s) dr by tanh-sinh (endpoint singularities are mild)."""
    return mpmath.quad(lambda r: density(r) * g_at_r(s, d, lam, r), [lo, (lo + hi) / 2, hi])


def beta_reference(s, a, b):
    """E_r[G_r(s)], r ~ Beta(a, b): tanh-sinh after r = t^(1/a) (r < 1/2), 1 - r = u^(1/b).

    The substitutions make the density's endpoint powers r^(a-1), (1-r)^(b-1) constants.
    """
    low = lambda t: (1 - t ** (1 / a)) ** (b - 1) * g_at_r(s, 3, 1, t ** (1 / a)) / a  # noqa: E731
    high = lambda u: (1 - u ** (1 / b)) ** (a - 1) * g_at_r(s, 3, 1, 1 - u ** (1 / b)) / b  # noqa: E731
    half = mpmath.mpf(1) / 2
    return (mpmath.quad(low, [0, half**a]) + mpmath.quad(high, [0, half**b])) / mpmath.beta(a, b)


def mpf(x) -> mpmath.mpf:
    """An exact rational (int, str or Fraction) at the current mpmath precision."""
    x = Fraction(x)
    return mpmath.mpf(x.numerator) / x.denominator


def arb_value(model, s: str, dps: int = 30) -> flint.arb:
    with arb_workdps(dps):
        return model.root_function_arb(flint.arb(s))


def contains(ball: flint.arb, x: mpmath.mpf, tol: str) -> bool:
    """``x`` (an mpmath reference, correct to ``tol``) is within ``tol`` of the ball."""
    mid, rad = mpmath.mpf(ball.mid().str(40, radius=False)), mpmath.mpf(float(ball.rad())) * 2
    return abs(mid - x) <= rad + mpmath.mpf(tol)


# ------------------------------------------------ root functions at one s ----
@pytest.mark.parametrize(("d", "lam"), [(3, 1), (2, 0), ("1.5", "0.5")])
def test_uniform_to_one_root_function_against_independent_quadrature(d, lam):
    """Uniform on [lo, 1]: the closed 3F2 form against tanh-sinh of Eq. (main) over r."""
    for lo in (Fraction(0), Fraction(1, 2)):
        m = RandomRestitutionModel(d, lam, UniformLaw(lo, 1))
        ball = arb_value(m, "1.25")
        assert ball.rad() < flint.arb(10) ** -25  # the proof is narrow, not merely true
        with mpmath.workdps(35):
            dd, ll = mpf(d), mpf(lam)
            lo_ = mpf(lo)
            density = lambda r, lo_=lo_: 1 / (1 - lo_)  # noqa: E731
            ref = reference_g(mpmath.mpf("1.25"), dd, ll, density, lo_, 1)
            assert contains(ball, ref, "1e-25")


@pytest.mark.parametrize(
    ("a", "b"), [(1, 1), (2, 3), ("0.5", "1.5"), ("0.1", 7), (3, "0.2"), ("2.5", "2.5")]
)
def test_beta_root_function_against_independent_quadrature(a, b):
    """Beta(a, b): end pieces + acb.integral against tanh-sinh of the density times Eq. (main)."""
    m = RandomRestitutionModel(3, 1, BetaLaw(a, b))
    ball = arb_value(m, "1.25")
    assert ball.rad() < flint.arb(10) ** -20
    with mpmath.workdps(35):
        ref = beta_reference(mpmath.mpf("1.25"), mpf(a), mpf(b))
        assert contains(ball, ref, "1e-20")


def test_finite_root_function_is_the_weighted_sum():
    """sum_k w_k G_{r_k}(s) with G from Eq. (main) typed out here; weights 1:3 exact."""
    m = RestitutionMixture(2, 1, ["0.2", "0.8"], [1, 3])
    ball = arb_value(m, "1.4")
    with mpmath.workdps(40):
        s = mpmath.mpf("1.4")
        ref = (g_at_r(s, 2, 1, mpmath.mpf("0.2")) + 3 * g_at_r(s, 2, 1, mpmath.mpf("0.8"))) / 4
        assert contains(ball, ref, "1e-35")
        assert ball.rad() < flint.arb(10) ** -27


def test_one_dimension_closed_forms_vanish_at_s_one():
    """d = 1: G(1) = E[q + p] - 1 = 0 exactly (Eq. (sigma-1d)) for Beta and uniform-to-1 laws."""
    for law in (BetaLaw(2, 3), BetaLaw("0.5", "0.5"), UniformLaw(0, 1), UniformLaw("0.3", 1)):
        m = RandomRestitutionModel(1, "0.5", law)
        assert arb_value(m, "1").contains(0)
        assert not arb_value(m, "1.1").contains(0)


# ------------------------------------------ certified enclosures contain sigma ----
def _check(model, digits: int = 10) -> None:
    enc = sigma_enclosure(model, digits=digits)
    assert enc.rel_width <= 10.0**-digits
    assert enc.contains(sigma(model, digits=digits + 6))
    assert "Arb sign change" in enc.method


@pytest.mark.slow
@settings(max_examples=2, deadline=None)
@given(
    d=st.sampled_from([2, 3, "2.5"]),
    lam=st.sampled_from([0, 1, "0.5", "-0.5"]),
    lo=st.fractions(min_value=0, max_value=Fraction(9, 10), max_denominator=10),
)
@example(d=3, lam=1, lo=Fraction(0))  # uniform:0:1, the widest law
@example(d=2, lam=0, lo=Fraction(9, 10))
def test_uniform_to_one_enclosure_contains_sigma(d, lam, lo):
    _check(RandomRestitutionModel(d, lam, UniformLaw(lo, 1)))


@pytest.mark.slow
@settings(max_examples=1, deadline=None)
@given(
    d=st.sampled_from([2, 3]),
    lam=st.sampled_from([0, 1, "-0.5"]),
    a=st.fractions(min_value=Fraction(1, 5), max_value=4, max_denominator=5),
    b=st.fractions(min_value=Fraction(1, 5), max_value=4, max_denominator=5),
)
@example(d=2, lam=1, a=Fraction(2), b=Fraction(3))
@example(d="1.5", lam="0.5", a=Fraction(1, 10), b=Fraction(7))
def test_beta_enclosure_contains_sigma(d, lam, a, b):
    _check(RandomRestitutionModel(d, lam, BetaLaw(a, b)))


@pytest.mark.slow
def test_beta_one_one_is_uniform_zero_one():
    """Beta(1, 1) = uniform:0:1; the two proofs (end pieces vs the closed 3F2) share no code."""
    beta = sigma_enclosure(RandomRestitutionModel(3, 1, BetaLaw(1, 1)), digits=12)
    uniform = sigma_enclosure(RandomRestitutionModel(3, 1, UniformLaw(0, 1)), digits=12)
    assert beta.lower <= uniform.upper and uniform.lower <= beta.upper


@pytest.mark.slow
@settings(max_examples=2, deadline=None)
@given(
    d=st.sampled_from([2, 3, "1.5"]),
    lam=st.sampled_from([0, 1, "0.5"]),
    rs=st.lists(
        st.fractions(min_value=0, max_value=Fraction(19, 20), max_denominator=20),
        min_size=1,
        max_size=3,
    ),
    data=st.data(),
)
@example(d=2, lam=1, rs=[Fraction(1, 5), Fraction(4, 5)], data=None)
def test_finite_enclosure_contains_sigma(d, lam, rs, data):
    if data is None:
        ws = [1, 3]
    else:
        ws = data.draw(st.lists(st.integers(1, 9), min_size=len(rs), max_size=len(rs)))
    _check(RestitutionMixture(d, lam, rs, ws))


@pytest.mark.slow
@pytest.mark.parametrize(("d", "lam", "r"), [(3, 1, 0), (2, 0, "0.5"), ("2.5", "0.5", "0.9")])
def test_point_masses_equal_eq_main(d, lam, r):
    """One value (or one value twice) in the finite law: the paper's sigma, Eq. (main)."""
    paper = sigma(d, lam, r, digits=20)
    for model in (RestitutionMixture(d, lam, [r], [1]), RestitutionMixture(d, lam, [r, r], [1, 2])):
        enc = sigma_enclosure(model, digits=12)
        assert enc.contains(paper)


@pytest.mark.slow
def test_beta_law_certified_monotone_in_the_mean():
    """Beta(2, 3) has mean 2/5 < 3/5 = mean of Beta(3, 2): the certified sigmas are ordered."""
    low = sigma_enclosure(RandomRestitutionModel(2, 1, BetaLaw(2, 3)), digits=8)
    high = sigma_enclosure(RandomRestitutionModel(2, 1, BetaLaw(3, 2)), digits=8)
    assert low.upper < high.lower


# ------------------------------------------------------------------ parsing ----
def test_parse_finite_law():
    law = parse_restitution(" values: 0.2, 0.8 :weights: 1, 3 ")
    assert law == FiniteLaw(["0.2", "0.8"], [1, 3])
    assert law.weights == (Fraction(1, 4), Fraction(3, 4))
    assert law.values == (Fraction(1, 5), Fraction(4, 5))
    model = restitution_model(2, 1, law)
    assert isinstance(model, RestitutionMixture)
    assert model.weights == (Fraction(1, 4), Fraction(3, 4))
    assert parse_restitution("values:0.1:weights:1/3").weights == (Fraction(1),)  # exact


@pytest.mark.parametrize(
    ("text", "name"),
    [
        ("values:0.2,0.8:weights:1", "weights"),
        ("values:0.2,1:weights:1,1", "values"),
        ("values:0.2,0.8:weights:1,0", "weights"),
        ("values:0.2,0.8:weights:1,-2", "weights"),
        ("values:0.2,0.8:wts:1,2", "r"),
        ("values:0.2,0.8", "r"),
        ("values:0.2,x:weights:1,2", "values"),
    ],
)
def test_bad_finite_law_names_the_part(text, name):
    with pytest.raises(ParameterError) as info:
        parse_restitution(text)
    assert info.value.name == name


# ---------------------------------------------------------------------- CLI ----
def test_cli_finite_law_certified(cli):
    out = cli.run(
        "sigma", "--d", "2", "--lam", "1", "--r", "values:0.2,0.8:weights:1,3", "--digits", "12",
        "--certified", "--json",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["model"]["weights"] == ["1/4", "3/4"]
    with mpmath.workdps(30):
        lower, upper = mpmath.mpf(data["lower"]), mpmath.mpf(data["upper"])
        # 0.25 G(0.2) + 0.75 G(0.8) = 0 solved here with Eq. (main) typed out (g_at_r)
        r1, r2 = mpmath.mpf("0.2"), mpmath.mpf("0.8")
        root = mpmath.findroot(
            lambda x: (g_at_r(x - 3, 2, 1, r1) + 3 * g_at_r(x - 3, 2, 1, r2)) / 4,
            float(data["sigma"]),
        )
        assert lower <= root <= upper


@pytest.mark.slow
def test_cli_beta_law_certified(cli):
    out = cli.run(
        "sigma", "--d", "2", "--lam", "1", "--r", "beta:2:3", "--digits", "8", "--certified"
    )
    assert out.returncode == 0, out.stderr
    assert "certified:" in out.stdout


@pytest.mark.parametrize(
    "r", ["values:0.2,0.8:weights:1", "values:0.2,1.5:weights:1,1", "values:0.2:wts:1"]
)
def test_cli_bad_finite_law_one_line(cli, r):
    out = cli.run("sigma", "--d", "2", "--lam", "1", "--r", r)
    assert out.returncode == 2 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1 and "Traceback" not in out.stderr
