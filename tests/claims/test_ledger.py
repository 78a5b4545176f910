import ast
from pathlib import Path

import mpmath
import pytest

import cascade_theory.claims
from cascade_theory.claims import STATUSES, claim, claim_ids, printed_value_status
from cascade_theory.claims.base import SECTIONS, LedgerError
from cascade_theory.driven.symbolic import derivation_ids


def test_printed_value_rounding_rule():
    assert printed_value_status("5.23365", mpmath.mpf("5.2336526"))[0] == "agrees"
    assert printed_value_status("5.23366", mpmath.mpf("5.2336526"))[0] == "disagrees"
    assert printed_value_status("3.19520", mpmath.mpf("3.195202133"))[0] == "agrees"
    # truncation is not rounding
    assert printed_value_status("4.1492", mpmath.mpf("4.14926"))[0] == "disagrees"


def test_ledger_covers_issue_claims():
    ids = set(claim_ids())
    for needed in (
        "sigma-1d",
        "sigma-bounds",
        "sigma-hs-2d",
        "sigma-hs-3d",
        "sigma-mm-2d",
        "sigma-mm-3d",
        "sigma-4.15-sec6",
        "quasi-elastic-limit",
        "non-commuting-limits",
        "monotonicity",
    ):
        assert needed in ids


@pytest.mark.slow
def test_ledger_statuses(ledger):
    claims = ledger
    assert all(c.status in STATUSES for c in claims)
    status = {c.id: c.status for c in claims}
    # Sec. V prints 4.1922 for d = 2 hard spheres; the root of Eq. (main) is 4.1492...
    assert status["sigma-hs-2d"] == "disagrees"
    assert status["sigma-4.15-sec6"] == "agrees"
    assert all(status[k] == "agrees" for k in ("sigma-hs-3d", "sigma-mm-2d", "sigma-mm-3d"))


def test_sec7_statuses(ledger):
    status = {c.id: c.status for c in ledger}
    assert status["cutoff-a1"] == "agrees"  # a_1 = 3.46275 (Sec. VII)
    # Sec. VII prints A = C/4; the fit and the saddle point give A = C.
    assert status["one-minus-phi-small-x"] == "disagrees"
    # Sec. VII prints c = (1 - 2^-lam) int phi dy; integrating the equation gives lam c = ...
    assert status["sym-cutoff-normalisation"] == "disagrees"
    for cid in ("cutoff-phi0", "cutoff-functional-equation", "cutoff-laplace", "cutoff-tail"):
        assert status[cid] == "agrees"


def test_ledger_is_ordered_by_section(ledger):
    ranks = [SECTIONS.index(c.section.split(",")[0].split()[0]) for c in ledger]
    assert ranks == sorted(ranks)
    assert [c.id for c in ledger] == claim_ids()


def test_registry_refuses_duplicates_and_unknown_sections():
    with pytest.raises(LedgerError, match="twice"):
        claim("sigma-1d", "V")
    with pytest.raises(LedgerError, match="unknown section"):
        claim("new-claim", "IX")


def test_every_derivation_registered_once():
    ids = claim_ids()
    assert len(ids) == len(set(ids))
    assert sorted(i[4:] for i in ids if i.startswith("sym-")) == sorted(derivation_ids())


def test_no_assert_does_a_check():
    # python -O removes asserts: the ledger package must not rely on any
    package = Path(cascade_theory.claims.__file__).parent
    for path in package.glob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        asserts = [n.lineno for n in ast.walk(tree) if isinstance(n, ast.Assert)]
        assert not asserts, f"{path.name}: assert at lines {asserts}"


def test_written_in_statuses_are_computed(ledger):
    # issue 18 item 4: these claims had literal statuses or last-point decisions
    decided_by = {
        "g-large-s": "log_asymptote_status",
        "one-minus-phi-small-x": "printed_coefficient_status",
        "sim-scales-2d-hard-spheres": "scaling_regime_status",
        "sym-cutoff-normalisation": "contradiction_status",
        "cutoff-tail": "tail_convergence_status",
        "sim-sigma-agreement": "interval_status",
    }
    by_id = {c.id: c for c in ledger}
    for cid, rule_name in decided_by.items():
        assert rule_name in by_id[cid].verdict.rules, cid
    assert by_id["g-large-s"].status == "qualified"  # g exp(C ln^2 s) grows like s^(1/2)
    # c / [(1 - 2^-lam) int phi dy] = 1/lam (sympy derivation): 2 at lam = 1/2
    assert "= 2.0 at lam = 1/2" in by_id["sym-cutoff-normalisation"].computed


def test_sigma_1d_is_solved_not_assumed(ledger):
    c = {c.id: c for c in ledger}["sigma-1d"]
    assert c.status == "agrees" and "roots of p^s + q^s = 1" in c.computed


def test_claim_json_keys_unchanged(ledger):
    keys = {"id", "section", "statement", "seed_value", "computed", "status", "method"}
    assert all(set(c.as_dict()) == keys | {"explanation"} for c in ledger)
    assert all(isinstance(c.as_dict()["status"], str) for c in ledger)
