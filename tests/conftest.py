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


@pytest.hookimpl(tryfirst=True)  # before `-m` deselects: the ledger's tests count as slow
def pytest_collection_modifyitems(config, items):
    """Mark the ledger's tests slow; keep shared fixtures computed once under pytest-xdist.

    Every test that uses the session's ``ledger`` (which checks every claim, tens of
    seconds) is marked ``slow``, so the fast tier (``-m "not slow"``) leaves it out. Under
    ``--dist loadgroup`` the ledger's tests run on one worker, and the tests of a module
    with a module-scoped fixture stay on one worker together; all others are spread test
    by test.
    """
    xdist = config.pluginmanager.hasplugin("xdist")
    for item in items:
        defs = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
        # the suite's own fixtures (pytest's and plugins' have an empty baseid)
        scopes = {name: fd[-1].scope for name, fd in defs.items() if fd and fd[-1].baseid}
        if "ledger" in scopes:
            item.add_marker(pytest.mark.slow)
            if xdist:
                item.add_marker(pytest.mark.xdist_group("ledger"))
        elif xdist and any(scope != "function" for scope in scopes.values()):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
