"""The Sec. VIII outlook claims on collision models (cascade_theory/claims/sec8_models.py)."""

import pytest

from cascade_theory.claims import claim_ids, sec8_models


def test_outlook_model_claims_are_registered_in_section_viii():
    ids = claim_ids()
    assert "outlook-generalized-models" in ids and "outlook-viscoelastic" in ids


def test_generalized_models_agree_with_bounds_and_cascade():
    c = sec8_models._generalized()
    assert c.section == "VIII" and c.status == "agrees", c.verdict
    assert "polydisperse granular media" in c.statement
    # the proved bounds of docs/models.md appear for every model: d + 1 + lam and d + 2 + lam
    assert "in [7/2, 9/2]" in c.computed  # the soft potential lam = -1/2 in d = 3


def test_generalized_claim_fails_when_a_cascade_run_misses(monkeypatch):
    runs = list(sec8_models._CASCADE_RUNS)
    label, estimate, (lo, hi) = runs[0]
    # a cascade 1% low, interval shifted with it: the exact 5.40204 of Eq. (root) lies outside
    runs[0] = (label, estimate * 0.99, (lo * 0.99, hi * 0.99))
    monkeypatch.setattr(sec8_models, "_CASCADE_RUNS", tuple(runs))
    c = sec8_models._generalized()
    assert c.status == "disagrees" and "cascade disagrees" in c.verdict.reason


def test_generalized_claim_fails_outside_the_bounds(monkeypatch):
    # a model whose sigma is pretended to lie above d + 2 + lam: the bound check must catch it
    monkeypatch.setattr(sec8_models, "_within", lambda value, lo, hi: False)
    c = sec8_models._generalized()
    assert c.status == "disagrees" and "outside" in c.verdict.reason


@pytest.mark.parametrize(
    ("value", "lo", "hi", "inside"), [(5.5, 5, 6, True), (6.0001, 5, 6, False)]
)
def test_within_is_exact(value, lo, hi, inside):
    import mpmath

    assert sec8_models._within(mpmath.mpf(value), lo, hi) is inside


@pytest.mark.slow
def test_viscoelastic_claim_rests_on_the_cascade_measurement(ledger):
    """The claim is computed from the recorded cascade-3d-viscoelastic run (s13 brief)."""
    import mpmath

    from cascade_theory import sigma
    from cascade_theory.collision.restitution import AdiabaticModel, ViscoelasticLaw

    (c,) = [c for c in ledger if c.id == "outlook-viscoelastic"]  # sec8_models._viscoelastic
    assert c.status == "qualified"
    assert "cascade-3d-viscoelastic" in c.computed and "largest miss" in c.computed
    # the adiabatic prediction of docs/models.md: 5.70553 at v = 1, 5.45591 at v = 100
    values = [sigma(AdiabaticModel(3, 1, ViscoelasticLaw("0.2"), v), digits=15) for v in (1, 100)]
    assert [mpmath.nstr(x, 8) for x in values] == ["5.7055284", "5.4559085"]
