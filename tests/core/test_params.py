import warnings
from decimal import Decimal
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from cascade_theory import (
    InexactInputWarning,
    ParameterError,
    Params,
    sigma,
    sigma_bounds,
    sigma_enclosure,
)
from cascade_theory.core.params import MAX_DIGITS, check_digits, exact, float_digits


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
    P = Params(2, 1, "0.9")  # Eq. (rule-1d): p = (1 - r)/2, q = 1 - p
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


# -- issue 19 item 3: floats are binary ------------------------------------------------------
def test_float_digits():
    # 0.8 as a double is 3602879701896397 / 2^52 (IEEE 754), 4.44e-17 above 4/5:
    # relative 5.55e-17, so 16 significant digits agree.
    assert Fraction(0.8) == Fraction(3602879701896397, 2**52)
    assert float_digits(0.8) == 16
    assert float_digits(0.5) is None and float_digits(3.0) is None  # dyadic: exact
    assert float_digits(1 / 3) == 16  # repr 0.3333333333333333 vs the double: 16 digits


def test_sigma_warns_for_a_float_beyond_its_digits():
    with pytest.warns(InexactInputWarning, match=r"r = 0\.8 .* 16 significant digits"):
        binary = sigma(3, 1, 0.8, digits=25)
    assert binary == sigma(3, 1, Fraction(0.8), digits=25)  # the exact binary value is used
    decimal_value = sigma(3, 1, "0.8", digits=25)
    with mpmath.workdps(30):
        gap = abs(binary - decimal_value) / decimal_value
    assert mpmath.mpf(10) ** -19 < gap < mpmath.mpf(10) ** -16  # from about the 17th digit
    sigma(3, 1, 0.8, digits=15)  # within the float's 16 digits: silent (warnings are errors)
    sigma(3, 1, 0.5, digits=50)  # dyadic: exact, silent


def test_sigma_bounds_warn_for_binary_floats():
    with pytest.warns(InexactInputWarning, match=r"lam = 0\.1"):
        lo, _ = sigma_bounds(3, 0.1)
    assert lo == 4 + Fraction(0.1) and lo != Fraction(41, 10)
    assert sigma_bounds(3, "0.1") == (Fraction(41, 10), Fraction(51, 10))
    assert sigma_bounds(3, 0.5) == (Fraction(9, 2), Fraction(11, 2))  # exact float: silent


def test_float32_carries_seven_digits():
    # IEEE 754 single: 0.8 is 13421773/2^24 = 0.800000011920929..., 7 digits agree.
    assert Fraction(float(np.float32(0.8))) == Fraction(13421773, 2**24)
    assert float_digits(np.float32(0.8)) == 7
    with pytest.warns(InexactInputWarning, match="agrees with 0.8 to 7"):
        sigma(3, 1, np.float32(0.8), digits=15)
    sigma(3, 1, np.float64(0.8), digits=15)  # a double: 16 digits, silent
    with pytest.warns(InexactInputWarning, match="agrees with 0.8 to 7"):
        sigma(3, 1, np.array([0.8, 0.5], dtype=np.float32), digits=15)


def test_inexact_warning_can_be_silenced():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InexactInputWarning)
        sigma_enclosure(2, 1, 0.9, digits=20)


def test_range_error_comes_before_the_warning():
    with pytest.raises(ParameterError, match=r"r = 1\.3"):
        sigma(2, 1, 1.3, digits=30)


def test_decimal_is_exact():
    assert exact(Decimal("0.7"), "r") == Fraction(7, 10)
    assert sigma(2, 1, Decimal("0.7"), digits=30) == sigma(2, 1, "0.7", digits=30)
    with pytest.raises(ParameterError, match="r = Decimal"):
        exact(Decimal("NaN"), "r")


def test_error_message_for_a_huge_value_is_short_and_does_not_crash():
    # Fraction(10**5000) has no repr under Python's 4300-digit str limit; the message must
    # still be one short line naming the parameter and the value's size
    err = ParameterError("d", Fraction(10**5000), "real 1 <= d <= 1e4000")
    assert str(err).startswith("d = about 1.0e+5000 is out of range")
    assert len(str(err)) < 120


def test_parameter_error_crosses_a_process_as_itself():
    """A point run in a child process (sigma at high digits) raises the parent's error."""
    import pickle

    from cascade_theory.driven.sweep import run_in_child

    err = ParameterError("r", "abc", "0 <= r < 1", "why", kind="type")
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is ParameterError and str(back) == str(err)
    assert (back.name, back.value, back.allowed, back.reason, back.kind) == (
        "r", "abc", "0 <= r < 1", "why", "type")  # fmt: skip
    with pytest.raises(ParameterError, match=r"^r = 1\.5 is out of range: allowed 0 <= r < 1"):
        run_in_child(sigma, 3, 1, "1.5")
