"""The exponent at the Newton limit (issue 16, items 3 and 5): Arb's 2F1, same digits, clean d."""

import hashlib
import itertools
from fractions import Fraction

import flint
import mpmath
import pytest

from cascade_theory import ParameterError, Params, sigma, sigma_enclosure
from cascade_theory.collision import main_equation
from cascade_theory.core.precision import VerificationError
from cascade_theory.driven import exponent as ex
from cascade_theory.driven.exponent import root_function, root_function_quad

GRID = list(itertools.product(("1.5", "2", "3", "10"), ("0", "0.5", "1"), ("0", "0.5", "0.999")))

# sha256 of the 36 strings mpmath.nstr(sigma(d, lam, r, digits=D), D), joined by newlines in
# GRID order, printed by the code BEFORE the Arb path (commit 99a19c0, mpmath's 2F1 only).
# The points are also checked against the quadrature of Eq. (root) below (independent method).
OLD_DIGITS_SHA256 = {
    15: "58217977887ac39d59d11d46cc657d6db686f03e4d3b2017bda82db1bc674f19",
    50: "8cd046c68ccf79aba7b1fa00bfad1905fb95204524fb679a5ce6770e42604fcc",
    200: "1e17c43aeaba406e139377721ffedbe6882af7cb42be85f3860c58c9ace97325",
    1000: "b80632a2eb3bd04a89c340511e0c8d947a4f87d3d19c3ee6b4837bcfce2af156",
}


def _printed(digits: int) -> list[str]:
    return [mpmath.nstr(sigma(d, lam, r, digits=digits), digits) for d, lam, r in GRID]


@pytest.mark.parametrize(
    "digits",
    [pytest.param(n, marks=[pytest.mark.slow] * (n >= 1000)) for n in sorted(OLD_DIGITS_SHA256)],
)
def test_printed_digits_unchanged_by_arb_path(digits):
    text = "\n".join(_printed(digits))
    assert hashlib.sha256(text.encode()).hexdigest() == OLD_DIGITS_SHA256[digits]


@pytest.mark.parametrize("point", [(2, "0.5", "0.5"), (10, 0, "0.999"), ("1.5", 1, 0), (3, 1, 0)])
def test_root_is_a_root_of_the_quadrature(point):
    # independent method: Eq. (root) by quadrature, no 2F1 and no Gamma function
    value = sigma(*point, digits=30)
    assert abs(root_function_quad(value, *point, digits=30)) < 1e-32


def test_shifted_root_fails_the_quadrature():
    # power of the check above: sigma off by 1e-25 leaves a residual far above 1e-32
    value = sigma(3, 1, 0, digits=30) + mpmath.mpf("1e-25")
    assert abs(root_function_quad(value, 3, 1, 0, digits=30)) > 1e-28


def test_wide_arb_ball_falls_back_to_mpmath(monkeypatch):
    expected = mpmath.nstr(sigma(3, 1, 0, digits=400), 400)
    monkeypatch.setattr(main_equation, "ARB_GUARD", -40)  # Arb's radius then exceeds 10^-dps
    seen = []
    original = ex.Equation._ball

    def spy(self, s, dps):
        ball = original(self, s, dps)
        seen.append(ball)
        return ball

    monkeypatch.setattr(ex.Equation, "_ball", spy)
    assert mpmath.nstr(sigma(3, 1, 0, digits=400), 400) == expected
    assert seen and all(ball is None for ball in seen)


def test_full_precision_evaluations_at_1000_digits(monkeypatch):
    # the cost budget in evaluations: one step and one verification at full precision, both
    # by Arb; every mpmath 2F1 below ARB_FROM digits
    arb_dps, mp_dps = [], []
    arb, hyp = ex.Equation.arb, mpmath.hyp2f1

    def count_arb(self, s):
        arb_dps.append(flint.ctx.dps)
        return arb(self, s)

    def count_mp(*args, **kwargs):
        mp_dps.append(mpmath.mp.dps)
        return hyp(*args, **kwargs)

    monkeypatch.setattr(ex.Equation, "arb", count_arb)
    monkeypatch.setattr(mpmath, "hyp2f1", count_mp)
    sigma(3, 1, 0, digits=1000)
    assert sum(dps >= 1000 for dps in arb_dps) == 2
    assert len(arb_dps) <= 5 and all(dps < ex.ARB_FROM + 30 for dps in mp_dps)


def test_precision_restored_after_arb_path():
    mp_prec, arb_prec = mpmath.mp.prec, flint.ctx.prec
    sigma(2, "0.5", "0.5", digits=500)
    assert (mpmath.mp.prec, flint.ctx.prec) == (mp_prec, arb_prec)


def test_unverifiable_root_raises(monkeypatch):
    monkeypatch.setattr(ex.Equation, "residual", lambda self, s, dps: mpmath.mpf(1))
    with pytest.raises(VerificationError):
        sigma(3, 1, 0, digits=500)


@pytest.mark.parametrize("d", ["1e400", "1e1000"])
def test_huge_d_is_solved(d):
    # the root s = sigma - d - lam of Eq. (main): G changes sign around it, within [1, 2]
    s, _ = ex._solve(ex.Equation(Params(d, 1, 0)), 15)
    assert 1 < s < 2
    eps = mpmath.mpf("1e-12")
    with mpmath.workdps(1100):
        shift = mpmath.mpf(d) + 1
        assert root_function(shift + s - eps, d, 1, 0, digits=15) > 0
        assert root_function(shift + s + eps, d, 1, 0, digits=15) < 0


def test_huge_d_root_approaches_two():
    # large d: 2F1 - 1 ~ -s b z / c and q^s R(s) ~ (d/2)^(-s/2) balance at s -> 2 (from below)
    s400 = ex._solve(ex.Equation(Params("1e400", 1, 0)), 15)[0]
    s1000 = ex._solve(ex.Equation(Params("1e1000", 1, 0)), 15)[0]
    assert s400 < s1000 < 2


def test_huge_d_enclosure_is_the_bounds():
    enc = sigma_enclosure("1e400", 1, 0, digits=30)
    bounds = (Fraction(10**400) + 2, Fraction(10**400) + 3)  # d + 1 + lam, d + 2 + lam
    assert enc.contains(bounds[0]) and enc.contains(bounds[1])
    assert not enc.contains(bounds[0] - 1) and not enc.contains(bounds[1] + 1)
    assert enc.rel_width <= 1e-30 and "bounds" in enc.method


@pytest.mark.parametrize("d", ["1e4001", "1e1000000000"])
def test_too_large_d_is_refused_with_the_range(d):
    with pytest.raises(ParameterError, match=r"d = 1e\d+ is out of range"):
        sigma(d, 1, 0, digits=15)
