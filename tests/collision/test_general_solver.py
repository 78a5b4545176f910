"""The general solver path (issue 13 item 2): collision models other than the paper's."""

from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cascade_theory import ParameterError, root_function, sigma, sigma_enclosure
from cascade_theory.collision import CollisionModel, PaperModel, RestitutionMixture
from cascade_theory.core.params import Params
from cascade_theory.core.precision import to_mpf
from cascade_theory.driven.exponent import Equation, root_function_quad


class QuadratureOnlyPaper(CollisionModel):
    """The paper's model seen only through the general interface (no closed form)."""

    name = "paper-by-quadrature"

    def __init__(self, d, lam, r):
        self.inner = PaperModel(d, lam, r)
        self.d, self.lam = self.inner.d, self.inner.lam

    def event_average_mp(self, fn):
        return self.inner.event_average_mp(fn)

    def sample_stretches(self, rng, n):
        return self.inner.sample_stretches(rng, n)

    def mean_rate(self):
        return self.inner.mean_rate()

    def as_dict(self):
        return {**self.inner.as_dict(), "model": self.name}


def mixture_root(d, lam, rs, weights, dps):
    """Root of sum_k w_k G_k(s) with each G_k the closed form Eq. (main), mpmath.findroot.

    Independent of the general path: no quadrature, the weighted mean of the paper's
    closed-form root functions (the rate does not depend on r, so the weights are w_k).
    """
    eqs = [Equation(Params(d, lam, r)) for r in rs]
    total = sum(Fraction(w) for w in weights)
    with mpmath.workdps(dps):
        ws = [to_mpf(Fraction(w) / total) for w in weights]

        def G(s):
            return sum(w * eq.mp(s, dps) for w, eq in zip(ws, eqs, strict=True))

        s = mpmath.findroot(G, mpmath.mpf("1.5"), tol=mpmath.mpf(10) ** (-dps + 5))
        return to_mpf(Fraction(d) + Fraction(lam)) + s


@pytest.mark.parametrize(
    ("d", "lam", "r"), [(3, 1, "0.5"), (2, 0, 0), ("2.5", "0.3", "0.9"), (1, "0.5", "0.3")]
)
def test_general_path_reproduces_the_closed_form(d, lam, r):
    # The paper's model through quadrature only must give sigma of Eq. (main).
    general = sigma(QuadratureOnlyPaper(d, lam, r), digits=30)
    closed = sigma(d, lam, r, digits=35)
    with mpmath.workdps(40):
        assert abs(general - closed) <= mpmath.mpf(10) ** -30 * closed


def test_paper_model_takes_the_fast_path_bit_for_bit():
    for d, lam, r, digits in [(3, 1, 0, 30), (2, 1, "0.9", 1000), ("1.0001", 1, "0.5", 40)]:
        assert sigma(PaperModel(d, lam, r), digits=digits) == sigma(d, lam, r, digits=digits)
        assert sigma(Params(d, lam, r), digits=digits) == sigma(d, lam, r, digits=digits)


@pytest.mark.parametrize(
    ("d", "lam", "rs", "weights"),
    [
        (3, 1, ["0.2", "0.8"], [1, 3]),
        ("2.5", "0.3", [0, "0.95"], ["0.3", "0.7"]),
        (2, 0, [0, "0.5", "0.9"], [1, 1, 1]),
    ],
)
def test_mixture_sigma_against_weighted_closed_forms(d, lam, rs, weights):
    model = RestitutionMixture(d, lam, rs, weights)
    value = sigma(model, digits=30)
    ref = mixture_root(d, lam, rs, weights, 50)  # closed form Eq. (main), weighted
    with mpmath.workdps(50):
        assert abs(value - ref) <= mpmath.mpf(10) ** -30 * ref
    # strictly between the components' exponents (G is a weighted mean of decreasing G_k)
    parts = [sigma(d, lam, r, digits=20) for r in rs]
    assert min(parts) < value < max(parts)


def test_mixture_root_function_is_the_weighted_mean():
    model = RestitutionMixture(3, "0.5", ["0.1", "0.7"], [2, 1])
    with mpmath.workdps(30):
        sig = mpmath.mpf("5.1")
        mean = (
            2 * root_function(sig, 3, "0.5", "0.1", digits=25)
            + root_function(sig, 3, "0.5", "0.7", digits=25)
        ) / 3  # Eq. (main) for each component, weights 2/3, 1/3
        assert abs(root_function(sig, model, digits=20) - mean) < 1e-19
        assert abs(root_function_quad(sig, model, digits=20) - mean) < 1e-19


def test_one_component_mixture_is_the_paper_model():
    one = sigma(RestitutionMixture(2, 1, ["0.5"], [1]), digits=25)
    with mpmath.workdps(30):
        assert abs(one - sigma(2, 1, "0.5", digits=30)) < mpmath.mpf(10) ** -25 * one


def test_mixture_sampling_matches_its_quadrature():
    # E_event[alpha^s + beta^s - 1] = G(s) (Eq. (root)); 4e5 samples, 5 standard errors.
    model = RestitutionMixture(3, 1, ["0.2", "0.8"], [1, 3])
    a, b = model.sample_stretches(np.random.default_rng(20261214), 400_000)
    for s in (1.0, 1.5, 2.0):
        m = a**s + b**s - 1
        ref = float(model.root_function_quad(s, 20))
        assert abs(m.mean() - ref) < 5 * m.std() / np.sqrt(m.size)
    assert model.mean_rate() == PaperModel(3, 1, 0).mean_rate()  # rate independent of r


def test_enclosure_refuses_other_models_by_name():
    # the finite law is certified since issue 14 (tests/collision/test_certified_laws.py); a
    # velocity-dependent law has no Arb root function and is refused by name
    from cascade_theory.collision.restitution import ViscoelasticLaw, ViscoelasticModel

    with pytest.raises(NotImplementedError, match="ViscoelasticModel"):
        sigma_enclosure(ViscoelasticModel(2, 1, ViscoelasticLaw("0.9")), digits=15)
    mix = RestitutionMixture(2, 1, [0, "0.5"], [1, 1])
    assert sigma_enclosure(mix, digits=15).contains(sigma(mix, digits=20))
    enc = sigma_enclosure(PaperModel(2, 1, 0), digits=15)
    assert enc.contains(sigma(2, 1, 0, digits=20))


def test_bad_mixture_input():
    with pytest.raises(ParameterError, match="weights"):
        RestitutionMixture(2, 1, [0, "0.5"], [1])
    with pytest.raises(ParameterError, match="weights"):
        RestitutionMixture(2, 1, [0, "0.5"], [1, 0])
    with pytest.raises(ParameterError, match="r"):
        RestitutionMixture(2, 1, [0, 1], [1, 1])
    with pytest.raises(ParameterError, match="lam"):
        sigma(PaperModel(2, 1, 0), 1, digits=15)


@pytest.mark.slow
@settings(max_examples=5)
@given(
    st.fractions(min_value=Fraction(6, 5), max_value=8, max_denominator=20),
    st.fractions(min_value=0, max_value=1, max_denominator=20),
    st.fractions(min_value=0, max_value=Fraction(9, 10), max_denominator=20),
)
@example(Fraction(2), Fraction(1), Fraction(0))
@example(Fraction(3), Fraction(0), Fraction(9, 10))
def test_general_path_at_random_points(d, lam, r):
    # quadrature-only solver against the closed form Eq. (main), 20 digits
    general = sigma(QuadratureOnlyPaper(d, lam, r), digits=20)
    closed = sigma(d, lam, r, digits=25)
    with mpmath.workdps(30):
        assert abs(general - closed) <= mpmath.mpf(10) ** -20 * closed
