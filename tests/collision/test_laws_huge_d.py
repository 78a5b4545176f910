"""Laws of r at huge d (issue 25): a finite law, uniform, Beta and a user's law answer there.

Before: ``RestitutionMixture`` at d = 1e17 raised ``VerificationError`` (its root function
was the quadrature over the impacts, which cannot resolve G = O(1/d)); uniform and Beta laws
ran for minutes and raised ``NoConvergence`` (mpmath's 2F1 at c = (d + lam)/2 inside the
quadrature over r); their enclosures at d = 1e17, 15 digits, raised (the candidate's interval
reached s < 0, outside Euler's integral).

References, none of them the package's moment series or its laws' closed forms:

* the leading asymptotics in 1/c, c = (d + lam)/2 (derived in :func:`asymptotic_s`):
  ``E[q^s] Gamma(b + s/2)/Gamma(b) c^(1 - s/2) e^(-s(s-2)/(8c)) = (s/2) b E[z] - c t_2 E[z^2]``,
  with ``E[q^s]``, ``E[z]``, ``E[z^2]`` by mpmath's tanh-sinh over the law's density (or the
  finite sum); its error is O(1/c^2) in G, O(1e-35) in s at d = 1e17;
* for a uniform law, a 24-node Gauss-Legendre average over r of the paper's G (Eq. (main) is
  linear in the law, so the model's G is exactly the average of the paper's).
"""

from fractions import Fraction

import mpmath
import pytest

import cascade_theory as ct
from cascade_theory.collision import RandomRestitutionModel
from cascade_theory.collision.main_equation import main_equation
from tests.collision.quadrature import gauss_legendre_nodes
from tests.collision.test_user_law import RampLaw

D17, D400 = 10**17, 10**400


def _mp(x: Fraction) -> mpmath.mpf:
    return mpmath.mpf(x.numerator) / x.denominator


def _density_law(lo, hi, density):
    """``E[f(r)]`` over ``[lo, hi]`` with an (unnormalised) density, by tanh-sinh."""

    def expect(f):
        mass = mpmath.quad(density, [lo, hi])
        return mpmath.quad(lambda r: f(r) * density(r), [lo, hi]) / mass

    return expect


def law_expectation(spec: str):
    """``E[f(r)]`` for the law ``spec``, typed in here from its definition (no package code)."""
    kind, *args = spec.split(":")
    if kind == "values":  # values:R1,R2:weights:W1,W2
        rs = [Fraction(x) for x in args[0].split(",")]
        ws = [Fraction(x) for x in args[2].split(",")]
        total = sum(ws)
        return lambda f: sum(_mp(w / total) * f(_mp(r)) for r, w in zip(rs, ws, strict=True))
    lo, hi = (_mp(Fraction(x)) for x in args) if kind in ("uniform", "ramp") else (0, 1)
    if kind == "uniform":
        return _density_law(lo, hi, lambda r: 1)
    if kind == "ramp":
        return _density_law(lo, hi, lambda r: r - lo)
    a, b = (_mp(Fraction(x)) for x in args)  # beta:A:B
    return _density_law(0, 1, lambda r: r ** (a - 1) * (1 - r) ** (b - 1))


def asymptotic_s(d: int, lam: int, spec: str, dps: int = 60) -> mpmath.mpf:
    """The root s of Eq. (main) averaged over the law, from its expansion in 1/c.

    ``G = E[q^s] R(s) + sum_k t_k E[z^k]``, ``t_k = (a)_k (b)_k / ((c)_k k!)``, ``a = -s/2``,
    ``b = (lam + 1)/2``, ``z = 1 - p^2``; ``R = Gamma(b + s/2)/Gamma(b) Gamma(c)/Gamma(c + s/2)``
    and Stirling's ``log Gamma(c + x) - log Gamma(c) = x log c + x (x - 1)/(2c) + O(c^-2)``.
    Keeping ``t_1`` and ``t_2`` and multiplying by ``c``, ``G = 0`` reads, with ``x = s/2``,

        log E[q^s] + log Gamma(b + x) - log Gamma(b) + (1 - x) log c - x (x - 1)/(2c)
            = log(x b E[z] - x (x - 1) b (b + 1) E[z^2] / (2 (c + 1))),

    exact up to a relative O(c^-2) (the next terms), solved here by mpmath.
    """
    with mpmath.workdps(dps):
        expect = law_expectation(spec)  # the law's ends at this precision
        c, b = mpmath.mpf(d + lam) / 2, mpmath.mpf(lam + 1) / 2
        z = lambda r: 1 - ((1 - r) / 2) ** 2  # noqa: E731
        m1, m2 = expect(z), expect(lambda r: z(r) ** 2)
        log_c = mpmath.log(c)

        def H(s):
            x = s / 2
            Q = expect(lambda r: ((1 + r) / 2) ** s)
            left = mpmath.log(Q) + mpmath.loggamma(b + x) - mpmath.loggamma(b)
            left += (1 - x) * log_c - x * (x - 1) / (2 * c)
            return left - mpmath.log(x * b * m1 - x * (x - 1) * b * (b + 1) * m2 / (2 * (c + 1)))

        return mpmath.findroot(H, mpmath.mpf("1.9"))


LAWS = ["values:1/5,4/5:weights:1/4,3/4", "uniform:3/5:19/20", "beta:2:3"]


def model_of(d: int, spec: str):
    # a user's law without exact moments (tests/collision/test_user_law.py)
    if spec.startswith("ramp"):
        return RandomRestitutionModel(d, 1, RampLaw(*spec.split(":")[1:]))
    return ct.parse_model(f"d={d} lam=1 r={spec}")


def s_of(sigma: mpmath.mpf, d: int, digits: int) -> mpmath.mpf:
    with mpmath.workdps(digits + 20):
        return sigma - mpmath.mpf(d) - 1


@pytest.mark.parametrize("spec", [*LAWS, "ramp:1/5:3/5"])
def test_sigma_at_1e17_against_the_asymptotics(spec):
    model = model_of(D17, spec)
    quick = ct.sigma(model, digits=15)  # a few ms: the bounds already hold 15 digits
    assert D17 + 2 <= quick <= D17 + 3
    sigma = ct.sigma(model, digits=45)  # s to about 1e-28
    assert abs(s_of(sigma, D17, 45) - asymptotic_s(D17, 1, spec)) < 1e-26


@pytest.mark.parametrize("spec", LAWS)
def test_sigma_at_1e400_against_the_asymptotics(spec):
    model = model_of(D400, spec)
    assert ct.sigma(model, digits=15) == ct.sigma(D400, 1, "0.5", digits=15)  # both round d
    sigma = ct.sigma(model, digits=420)  # s to about 1e-20
    assert abs(s_of(sigma, D400, 420) - asymptotic_s(D400, 1, spec)) < 1e-18


@pytest.mark.parametrize("d", [D17, D400], ids=["1e17", "1e400"])
def test_uniform_law_is_the_average_of_the_papers_root_function(d):
    model = model_of(d, "uniform:3/5:19/20")
    nodes = gauss_legendre_nodes("0.6", "0.95")
    for s in ("1.5", "1.97"):
        with mpmath.workdps(30 + len(str(d))):
            paper = sum(
                w * main_equation(Fraction(d), Fraction(1), (1 - Fraction(str(r))) / 2).mp(s, 40)
                for r, w in nodes
            )
        # Gauss-Legendre's nodes are 30-digit decimals: weights and r rounded there
        assert abs(model.root_function_mp(s, 40) - paper) < 1e-28 * abs(paper)


@pytest.mark.parametrize("d", [D17, D400], ids=["1e17", "1e400"])
@pytest.mark.parametrize("spec", LAWS)
def test_enclosure_is_the_bounds_where_they_give_the_digits(d, spec):
    enc = ct.sigma_enclosure(model_of(d, spec), digits=15)
    paper = ct.sigma_enclosure(d, 1, "0.5", digits=15)  # the paper's path: the bounds
    assert (enc.lower, enc.upper) == (paper.lower, paper.upper)
    assert "s = 1 and s = 2" in enc.method  # proved in Arb for the model itself


@pytest.mark.parametrize("spec", [*LAWS, "ramp:1/5:3/5"])
def test_enclosure_at_1e17_contains_the_asymptotic_sigma(spec):
    enc = ct.sigma_enclosure(model_of(D17, spec), digits=25)  # width 1e-8 in s: a sign change
    assert "sign change" in enc.method and enc.rel_width <= 1e-25
    with mpmath.workdps(60):
        assert enc.contains(mpmath.mpf(D17) + 1 + asymptotic_s(D17, 1, spec))
