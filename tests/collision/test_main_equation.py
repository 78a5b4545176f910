"""Issue 25: Eq. (main) has one home, and certification has one path with one Ziv loop.

* soft potentials and power angle laws take the paper's solver (huge d included, defect 7);
* species mixtures certify through ``sigma_enclosure``/``sigma_certified_digits``;
* equal species (a repeated eigenvalue of the transfer matrix) are certified (defect 9);
* Eq. (main) in Arb survives the degenerate ``c - a - b`` integer (hyp2f1 series fallback).
"""

import json
from fractions import Fraction

import flint
import mpmath
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import cascade_theory as ct
from cascade_theory import sigma_species_certified
from cascade_theory.collision import AngleModel, PowerAngleLaw, SoftPotentialModel
from cascade_theory.collision.main_equation import (
    MainParams,
    hyp2f1_arb,
    hyp2f1_minus_one_arb,
    hyp2f1_series_arb,
    main_root_arb,
    main_root_mp,
)
from cascade_theory.collision.species import (
    SpeciesMixture,
    perron_root_bounds_arb,
)
from cascade_theory.core.precision import VerificationError, arb_workdps
from cascade_theory.driven import exponent as ex


def fr(x: object) -> mpmath.mpf:
    """An exact number as an mpf at the current precision."""
    x = Fraction(x)
    return mpmath.mpf(x.numerator) / x.denominator


def g_direct(s, d: Fraction, lam: Fraction, p: Fraction) -> mpmath.mpf:
    """Eq. (main) written out here, independently of the package: loggamma and the 2F1 series.

    For d >= 1e16 the 2F1 terms fall by about k/c each (a few terms), else at least like z^k;
    loggamma keeps the gamma ratio free of overflow.
    """
    q = fr(1 - p)
    b, c = fr(lam + 1) / 2, fr(d + lam) / 2
    z = 1 - fr(p) ** 2
    logR = (
        mpmath.loggamma(s / 2 + b) + mpmath.loggamma(c) - mpmath.loggamma(s / 2 + c)
    ) - mpmath.loggamma(b)
    a, term, tail = -s / 2, mpmath.mpf(1), mpmath.mpf(0)
    for k in range(20000):
        term *= (a + k) * (b + k) * z / ((c + k) * (k + 1))
        tail += term
        if abs(term) < mpmath.eps * 1e-5 * abs(tail):
            break
    return q**s * mpmath.exp(logR) + tail  # Eq. (main), 2F1 - 1 summed


# -- defect 7: huge d for soft potentials ---------------------------------------
@pytest.mark.parametrize(("d", "digits"), [("1e17", 30), ("1e400", 410)])
@pytest.mark.parametrize("lam", ["0", "0.5", "1"])
def test_soft_potential_at_huge_d_is_the_papers_exponent(d, digits, lam):
    # For 0 <= lam <= 1 the soft-potential model *is* the paper's model (same rate, same
    # rule): the exponent must agree to every digit.  Before issue 25: NoConvergence at 1e17
    # and OverflowError at 1e400.
    soft = ct.sigma(SoftPotentialModel(d, lam, "0.5"), digits=digits)
    paper = ct.sigma(d, lam, "0.5", digits=digits)
    assert mpmath.nstr(soft, digits) == mpmath.nstr(paper, digits)


@pytest.mark.parametrize("lam", ["-0.5", "-0.9"])
def test_soft_potential_negative_lam_at_huge_d_solves_eq_main(lam):
    d = Fraction(10**17)
    model = SoftPotentialModel(d, lam, "0.5")
    value = ct.sigma(model, digits=30)
    lam_, p = Fraction(lam), Fraction(1, 4)
    with mpmath.workdps(90):
        s = value - fr(d + lam_)
        assert 1 < s < 2  # Sec. V's bounds hold for any weight mu^(lam/2) >= 0
        h = mpmath.mpf(10) ** -20
        g0, slope = (
            g_direct(s, d, lam_, p),
            (g_direct(s + h, d, lam_, p) - g_direct(s, d, lam_, p)) / h,
        )
        assert slope < 0
        assert abs(g0 / slope) < mpmath.mpf(10) ** -27 * value  # the root, by the written-out form
    enc = ct.sigma_enclosure(model, digits=25)
    assert enc.contains(value)
    assert "2F1 summed" in enc.method


def test_soft_potential_at_d_1e400_negative_lam_inside_its_bounds():
    model = SoftPotentialModel("1e400", "-0.5", "0.5")
    value = ct.sigma(model, digits=420)
    with mpmath.workdps(430):
        d = mpmath.mpf(10) ** 400
        assert d + mpmath.mpf("0.5") < value < d + mpmath.mpf("1.5")
    assert ct.sigma_enclosure(model, digits=410).contains(value)


# -- the angle laws: Eq. (main) at lam + 2k, the rate index kept ---------------
@pytest.mark.parametrize(("d", "lam", "k", "r"), [(3, 1, "-1/2", "0.5"), ("1e17", 1, "-1/4", 0)])
def test_power_angle_law_shifts_the_root_not_the_rate_index(d, lam, k, r):
    # w = mu^k merges with mu^(lam/2): G is Eq. (main) at lam' = lam + 2k (in [0, 1] here,
    # so the paper's root s(d, lam', r)), while sigma = d + lam + s.
    model = AngleModel(d, lam, r, PowerAngleLaw(k))
    lam_eff = Fraction(lam) + 2 * Fraction(k)
    paper = ct.sigma(d, lam_eff, r, digits=40)
    with mpmath.workdps(500):
        want = paper + fr(Fraction(lam) - lam_eff)
    assert mpmath.nstr(ct.sigma(model, digits=30), 30) == mpmath.nstr(want, 30)
    assert ct.sigma_enclosure(model, digits=25).contains(ct.sigma(model, digits=35))


def test_power_angle_law_above_lam_one_at_huge_d_solves_eq_main():
    # lam' = lam + 2k = 3 > 1: Eq. (main) with b = 2, its 2F1 - 1 summed with the general
    # tail bound (hyp2f1_series_arb); the root checked on the written-out form
    d = Fraction(10**17)
    model = AngleModel(d, 1, "0.5", PowerAngleLaw(1))
    value = ct.sigma(model, digits=30)
    with mpmath.workdps(90):
        s = value - fr(d + 1)
        h = mpmath.mpf(10) ** -20
        g0 = g_direct(s, d, Fraction(3), Fraction(1, 4))
        slope = (g_direct(s + h, d, Fraction(3), Fraction(1, 4)) - g0) / h
        assert slope < 0 and abs(g0 / slope) < mpmath.mpf(10) ** -27 * value
    assert ct.sigma_enclosure(model, digits=25).contains(value)


def test_main_root_functions_are_the_one_implementation():
    # the soft-potential names delegate to main_equation: Arb ball against mpmath value
    d, lam, p = Fraction(3), Fraction(-1, 2), Fraction(1, 4)
    with mpmath.workdps(40):
        g = main_root_mp(mpmath.mpf("1.3"), d, lam, p)
        ref = g_direct(mpmath.mpf("1.3"), d, lam, p)  # the written-out form
        assert abs(g - ref) < mpmath.mpf(10) ** -35
    with arb_workdps(40):
        assert main_root_arb(flint.arb("1.3"), d, lam, p).overlaps(flint.arb(mpmath.nstr(ref, 38)))
    assert ct.collision.main_root_mp is main_root_mp
    assert ct.collision.main_root_arb is main_root_arb


def test_main_params_refuse_the_grazing_divergence():
    with pytest.raises(ct.ParameterError, match="lam > -1"):
        MainParams(3, -1, 0)


# -- one certification path for species mixtures --------------------------------
def perron_root_mp(model: SpeciesMixture, s) -> mpmath.mpf:
    """rho(T(s)) by mpmath (its own eig / the K = 2 closed form): independent of Arb."""
    return model.perron_mp(s)[0]


@pytest.mark.parametrize(
    "model",
    [
        SpeciesMixture(3, 1, "0.5", [1, 10], ["0.5", "0.5"]),
        SpeciesMixture("2.5", "0.5", "0.4", [1, 6, 2], ["0.3", "0.5", "0.2"], [1, 2, 1]),
    ],
)
def test_species_enclosure_and_certified_digits_on_the_common_path(model):
    assert model.certifiable
    enc = ct.sigma_enclosure(model, digits=20)
    assert enc.rel_width <= mpmath.mpf(10) ** -20
    with mpmath.workdps(50):  # independent: mpmath's Perron root, its own root finder
        shift = fr(model.d + model.lam)
        s = mpmath.findroot(lambda x: perron_root_mp(model, x) - 1, mpmath.mpf("1.5"))
        ref = shift + s
    assert enc.contains(ref)
    text, proof = ct.sigma_certified_digits(model, digits=20)
    with mpmath.workdps(50):
        assert text == mpmath.nstr(ref, 20, strip_zeros=False)  # twice the precision
    assert proof.rounded(20) == text


def test_sigma_species_certified_delegates_to_the_one_ziv_loop(monkeypatch):
    model = SpeciesMixture(2, 1, 0, [1, 5], ["0.1", "0.9"])
    want = ct.sigma_certified_digits(model, digits=15)
    calls = []
    real = ex.sigma_enclosure

    def spy(*args, **kwargs):
        calls.append(kwargs.get("digits"))
        return real(*args, **kwargs)

    monkeypatch.setattr(ex, "sigma_enclosure", spy)
    text, enc = sigma_species_certified(model, digits=15)
    assert calls  # the common loop asked the common enclosure
    assert (text, enc.lower, enc.upper) == (want[0], want[1].lower, want[1].upper)
    assert isinstance(enc, ct.Enclosure)


# -- defect 9: equal species, a repeated eigenvalue ------------------------------
def test_three_equal_species_give_the_papers_exponent():
    # Equal masses: a_kj = (1 + r)/2 = q, c_kj = p for every pair, so
    # T(s) = F(s) I + q^s R(s) P with P_kj = nu_kj / sum_l nu_kl row-stochastic and positive:
    # rho(T) = F + q^s R, and rho(T) - 1 is Eq. (main) (the paper's G).  With equal radii
    # P = 1 x^T has rank one: the eigenvalue F is repeated (K - 1 times).
    model = SpeciesMixture(2, 0, "0.1", [3, 3, 3], ["0.25", "0.25", "0.5"])
    value = ct.sigma(model, digits=30)
    paper = ct.sigma(2, 0, "0.1", digits=30)
    assert mpmath.nstr(value, 30) == mpmath.nstr(paper, 30)
    assert ct.sigma_enclosure(model, digits=25).contains(ct.sigma(2, 0, "0.1", digits=35))
    assert (
        ct.sigma_certified_digits(model, digits=25)[0]
        == ct.sigma_certified_digits(2, 0, "0.1", digits=25)[0]
    )


def test_nearly_equal_species_cluster_and_stay_at_the_papers_exponent():
    # masses 3, 3 + 1e-40, 3: the eigenvalues F cluster within ~1e-40 (Arb cannot isolate
    # them at working precision); sigma moves by O(1e-40), so 30 digits are the paper's
    heavy = "3." + "0" * 39 + "1"
    model = SpeciesMixture(2, 0, "0.1", [3, heavy, 3], ["0.25", "0.25", "0.5"])
    assert mpmath.nstr(ct.sigma(model, digits=30), 30) == mpmath.nstr(
        ct.sigma(2, 0, "0.1", digits=30), 30
    )


def test_collatz_wielandt_bounds_with_a_repeated_eigenvalue():
    # [[2,1,1],[1,2,1],[1,1,2]] = I + J: eigenvalues 4, 1, 1 (closed form)
    with arb_workdps(50):
        A = [[flint.arb(2 if i == j else 1) for j in range(3)] for i in range(3)]
        rho = perron_root_bounds_arb(A)
        assert rho.contains(4) and rho.rad() < flint.arb(10) ** -45


@settings(max_examples=20, deadline=None)
@given(st.lists(st.fractions(min_value=Fraction(1, 10), max_value=10, max_denominator=50),
                min_size=9, max_size=9))  # fmt: skip
def test_collatz_wielandt_bounds_contain_mpmaths_perron_root(entries):
    A = [[entries[3 * i + j] for j in range(3)] for i in range(3)]
    with mpmath.workdps(60):  # independent: mpmath's eigenvalues of the exact matrix
        E, _ = mpmath.eig(mpmath.matrix([[fr(x) for x in row] for row in A]))
        ref = max(mpmath.re(e) for e in E)
    with arb_workdps(40):
        rho = perron_root_bounds_arb([[flint.arb(flint.fmpq(x.numerator, x.denominator))
                                       for x in row] for row in A])  # fmt: skip
        assert rho.rad() < flint.arb(10) ** -30
        assert rho.overlaps(flint.arb(mpmath.nstr(ref, 55), flint.arb(10) ** -50))


def test_collatz_wielandt_refuses_a_matrix_not_proved_positive():
    with arb_workdps(30), pytest.raises(VerificationError, match="positive"):
        perron_root_bounds_arb([[flint.arb(1), flint.arb(0)], [flint.arb(0), flint.arb(1)]])


# -- Eq. (main) in Arb where Arb's own 2F1 is NaN --------------------------------
@pytest.mark.parametrize(
    ("a", "b", "c", "z"),
    [
        ("-0.35", "0.5", "1.15", "0.774375"),
        ("0.6", "1.75", "0.3", "0.9"),
        ("-1.2", "3", "2", "0.5"),
    ],
)
def test_hyp2f1_series_against_mpmath(a, b, c, z):
    with arb_workdps(60):
        ball = hyp2f1_series_arb(*(flint.arb(x) for x in (a, b, c, z)))
        assert ball.rad() < flint.arb(10) ** -55
        with mpmath.workdps(80):  # independent: mpmath's hyp2f1
            ref = mpmath.hyp2f1(*(mpmath.mpf(x) for x in (a, b, c, z))) - 1
        assert ball.overlaps(flint.arb(mpmath.nstr(ref, 75), flint.arb(10) ** -70))


def test_hyp2f1_minus_one_with_b_above_one_against_mpmath():
    with arb_workdps(60):
        a, b, c, z = (flint.arb(x) for x in ("-0.8", 2, 50, "0.6"))
        ball = hyp2f1_minus_one_arb(a, b, c, z)
        with mpmath.workdps(80):  # independent: mpmath's hyp2f1
            ref = mpmath.hyp2f1(fr("-0.8"), 2, 50, fr("0.6")) - 1
        assert ball.rad() < flint.arb(10) ** -55
        assert ball.overlaps(flint.arb(mpmath.nstr(ref, 75), flint.arb(10) ** -70))


def test_hyp2f1_arb_at_the_degenerate_point_where_arb_is_nan():
    # (d - 1 + s)/2 = 1 exactly for d = 23/10, s = 7/10: c - a - b = 1
    s, d = Fraction(7, 10), Fraction(23, 10)
    with arb_workdps(40):
        a, b, c = -flint.arb(flint.fmpq(7, 20)), flint.arb("0.5"), flint.arb(flint.fmpq(23, 20))
        z = 1 - flint.arb(flint.fmpq(19, 40)) ** 2
        assert not z.hypgeom_2f1(a, b, c).is_finite()  # the defect this fallback is for
        ball = hyp2f1_arb(a, b, c, z)
        with mpmath.workdps(60):  # independent: mpmath's hyp2f1 (direct series, |z| < 1)
            ref = mpmath.hyp2f1(-fr(s) / 2, fr("0.5"), fr(d) / 2, 1 - fr(Fraction(19, 40)) ** 2)
        assert ball.rad() < flint.arb(10) ** -35
        assert ball.overlaps(flint.arb(mpmath.nstr(ref, 50), flint.arb(10) ** -45))


def test_hyp2f1_series_refuses_z_at_one():
    with arb_workdps(30), pytest.raises(VerificationError, match="z < 1"):
        hyp2f1_series_arb(flint.arb(-1), flint.arb(1), flint.arb(2), flint.arb(1))


# -- the same through the CLI (a subprocess) ---------------------------------------
def sigma_json(cli, *args: str) -> dict:
    out = cli.run("sigma", *args, "--json")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_cli_soft_potential_at_huge_d_certified(cli):
    row = sigma_json(
        cli, "--d", "1e17", "--lam=-0.5", "--r", "0.5", "--digits", "20", "--certified"
    )
    with mpmath.workdps(40):  # the enclosure contains the Python API's value
        value = ct.sigma(SoftPotentialModel("1e17", "-0.5", "0.5"), digits=30)
        assert mpmath.mpf(row["lower"]) <= value <= mpmath.mpf(row["upper"])


def test_cli_three_equal_species_certified(cli):
    args = ("--masses", "3,3,3", "--fractions", "0.25,0.25,0.5", "--certified")
    row = sigma_json(cli, "--d", "2", "--lam", "0", "--r", "0.1", "--digits", "20", *args)
    with mpmath.workdps(40):  # equal masses: the paper's exponent (see above)
        value = ct.sigma(2, 0, "0.1", digits=30)
        assert mpmath.mpf(row["lower"]) <= value <= mpmath.mpf(row["upper"])
    assert row["sigma"] == mpmath.nstr(value, 20, strip_zeros=False)
