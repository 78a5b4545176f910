"""The conformance battery (tests/collision/conformance.py) on one model of every registered family.

Each family appears twice where it can: at generic parameters, and at degenerate ones
where it is the paper's model (so the reduction check has something to compare).
"""

import pytest

from cascade_theory.collision import law_names, parse_model
from tests.collision.conformance import CHECKS

MODELS = {
    "paper": "d=3 lam=1 r=1/2",
    "soft": "d=3 lam=-1/2 r=1/2",
    "soft at lam >= 0": "d=2 lam=1/2 r=0",
    "uniform": "d=3 lam=1 r=uniform:3/5:19/20",
    "uniform to r = 1": "d=2 lam=1/2 r=uniform:1/2:1",
    "uniform, a point": "d=3 lam=0 r=uniform:1/4:1/4",
    "beta": "d=3 lam=0 r=beta:2:3",
    "finite": "d=2 lam=0 r=values:1/5,4/5:weights:1/4,3/4",
    "finite, one value": "d=2 lam=1 r=values:1/2:weights:1",
    "angle law": "d=3 lam=1 r=1/2 angle=power:1",
    "angle law, k = 0": "d=2 lam=1 r=0 angle=power:0",
    "species": "d=2 lam=0 r=1/10 masses=1,4 fractions=1/2,1/2 radii=1,2",
    "species, equal masses": "d=2 lam=0 r=1/10 masses=3,3,3 fractions=1/4,1/4,1/2 radii=1,2,3",
    "viscoelastic": "d=3 lam=1 r=viscoelastic:1/10:1/200",
}


def test_every_registered_law_has_a_model_here():
    spelled = {text.split("r=")[1].split(":")[0] for text in MODELS.values()}
    for name in law_names():
        assert name in spelled, f"the law {name} is registered but not in the battery"


# the quadratures over a continuous law of r (and a cascade run with r(v)) take seconds:
# the full suite runs them, the fast tier (-m "not slow") leaves them out
SLOW = {
    ("uniform", "root function vs quadrature"),
    ("uniform", "sigma inside the bounds"),
    ("uniform", "enclosure and certified digits"),
    ("uniform", "engines"),
    ("uniform to r = 1", "root function vs quadrature"),
    ("uniform to r = 1", "sigma inside the bounds"),
    ("uniform to r = 1", "enclosure and certified digits"),
    ("uniform to r = 1", "engines"),
    ("beta", "root function vs quadrature"),
    ("beta", "sigma inside the bounds"),
    ("beta", "enclosure and certified digits"),
    ("beta", "engines"),
    ("viscoelastic", "engines"),
}
CASES = [
    pytest.param(
        family, check, id=f"{family}-{check}", marks=[pytest.mark.slow] * ((family, check) in SLOW)
    )
    for family in MODELS
    for check in CHECKS
]


@pytest.mark.parametrize(("family", "check"), CASES)
def test_conformance(family, check):
    CHECKS[check](parse_model(MODELS[family]))
