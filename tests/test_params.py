from fractions import Fraction

import mpmath
import pytest

from cascade_theory import ParameterError, Params
from cascade_theory.params import MAX_DIGITS, check_digits, exact


def test_decimal_string_is_exact():
    assert exact("0.7", "r") == Fraction(7, 10)
    assert exact("0.9999999999999999999999999", "r") == 1 - Fraction(1, 10**25)
    assert exact("1e-30", "x") == Fraction(1, 10**30)
    assert exact("-2.5E+2", "x") == -250


def test_float_fraction_mpf_int_are_exact():
    assert exact(0.1, "r") == Fraction(0.1)  # the double's exact value, not 1/10
    assert exact(Fraction(3, 7), "lam") == Fraction(3, 7)
    assert exact(mpmath.mpf(0.75), "lam") == Fraction(3, 4)
    assert exact(3, "d") == 3


@pytest.mark.parametrize(
    "bad",
    [
        float("nan"),
        float("inf"),
        -float("inf"),
        "nan",
        "abc",
        None,
        True,
        [1],
        "1/0",
        mpmath.inf,
        mpmath.nan,
        "",
    ],
)
def test_non_numbers_refused(bad):
    with pytest.raises(ParameterError) as info:
        exact(bad, "lam")
    assert "lam" in str(info.value)


def test_params_p_q():
    P = Params(2, 1, "0.9")
    assert P.p == Fraction(1, 20) and P.q == Fraction(19, 20)
    assert P.p + P.q == 1


@pytest.mark.parametrize(
    ("d", "lam", "r", "name"),
    [
        ("0.999", 0, 0, "d"),
        (0, 0, 0, "d"),
        (2, "-0.1", 0, "lam"),
        (2, "1.0001", 0, "lam"),
        (2, 0, "-0.1", "r"),
        (2, 0, "1.5", "r"),
        (2, 0, 1, "r"),
    ],
)
def test_out_of_range_names_parameter_value_and_range(d, lam, r, name):
    with pytest.raises(ParameterError) as info:
        Params(d, lam, r)
    err = info.value
    assert err.name == name
    assert "allowed" in str(err) and name in str(err)
    assert isinstance(err, ValueError)


def test_r_equal_one_explains_why():
    with pytest.raises(ParameterError, match="Maxwellian"):
        Params(3, 1, "1.0")


def test_edges_accepted():
    Params(1, 0, 0)
    Params(1000, 1, "0.999999999999999999999999999999")


@pytest.mark.parametrize("bad", [0, -1, MAX_DIGITS + 1, 1.5, "30", True])
def test_digits_refused(bad):
    with pytest.raises(ParameterError, match="digits"):
        check_digits(bad)


def test_digits_range():
    assert check_digits(1) == 1 and check_digits(MAX_DIGITS) == MAX_DIGITS
