import mpmath

from cascade_theory.claims import STATUSES, claim_ids, printed_value_status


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
