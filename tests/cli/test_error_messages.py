"""Messages that say what is wrong (issue 27, item 8): not a number, no such file, exact values.

Each message was wrong before: ``--r abc`` said "out of range", a Fraction printed as
``Fraction(4, 1)``, a missing scene file said "out of range" and listed 31 names.
"""

from fractions import Fraction

import pytest

import cascade_theory as ct
from cascade_theory.core.params import ParameterError
from cascade_theory.sim.scene import load_scene


def test_a_word_for_r_is_not_a_number(cli):
    with pytest.raises(ParameterError, match=r"^r = abc is not a number: allowed a number in"):
        ct.sigma(3, 1, "abc")
    out = cli.run("sigma", "--d", "3", "--lam", "1", "--r", "abc")
    assert out.returncode == 2 and "r = abc is not a number" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    # an unknown law with arguments stays an unknown law
    with pytest.raises(ParameterError, match="unknown restitution law"):
        ct.sigma(3, 1, "gauss:0:1")


def test_a_fraction_prints_as_a_number():
    with pytest.raises(ParameterError) as err:
        ct.sigma(Fraction(4), Fraction(3, 2), 0)
    assert "Fraction" not in str(err.value) and "lam = 3/2 is out of range" in str(err.value)


def test_a_missing_scene_file_says_so_and_suggests(cli):
    with pytest.raises(ParameterError, match=r"does not exist.*did you mean cascade-3d-maxwell"):
        load_scene("cascade-3d-maxwel")
    out = cli.run("simulate", "no-such-scene.toml")
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
    assert "no-such-scene.toml does not exist" in out.stderr
    assert "out of range" not in out.stderr and "cascade-2d-maxwell-r05" not in out.stderr
