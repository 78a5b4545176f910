import flint
import mpmath
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default", max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile("default")


@pytest.fixture(autouse=True)
def _reset_precision():
    """Every test starts and ends at mpmath's and python-flint's defaults."""
    mpmath.mp.dps = 15
    flint.ctx.default()
    yield
    assert mpmath.mp.dps == 15, "a routine leaked mpmath precision"
    assert flint.ctx.prec == 53, "a routine leaked python-flint precision"
    mpmath.mp.dps = 15
    flint.ctx.default()


@pytest.fixture(scope="session")
def ledger():
    """The claims ledger, checked once per test session (it takes several seconds)."""
    from cascade_theory.claims import check_all

    claims = check_all()
    mpmath.mp.dps = 15
    flint.ctx.default()
    return claims
