"""``verify``: selection before computation, unknown ids, the piped format, the parallel ledger.

Issue 27 item 2.  The CLI behaviour is tested in a subprocess; which checks run is
tested in-process, with every registered check replaced by a counting stand-in.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from cascade_theory.claims import Claim, Status, Verdict, base, check_all, claim_ids, select_ids
from cascade_theory.claims.parallel import BATCHES, COSTS, batches

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def counted(monkeypatch):
    """Every check replaced by a stand-in that records its call and returns a valid claim."""
    calls: list[str] = []

    def stand_in(entry):
        def check():
            calls.append(entry.claim_id)
            verdict = Verdict(Status.AGREES, "", ("holds_status",))
            return Claim(entry.claim_id, entry.section, "s", None, "c", verdict, "m", "e")

        return entry._replace(check=check)

    monkeypatch.setattr(base, "_REGISTRY", [stand_in(e) for e in base._REGISTRY])
    return calls


def test_selection_runs_only_the_selected_checks(counted):
    out = check_all(ids=["sigma-bounds", "rule-1d"])
    assert counted == ["rule-1d", "sigma-bounds"]  # ledger order, nothing else
    assert [c.id for c in out] == ["rule-1d", "sigma-bounds"]


def test_unknown_id_computes_nothing(counted):
    with pytest.raises(KeyError, match="sigma-bounds"):
        check_all(ids=["sigma-bound"])
    assert counted == []


def test_all_checks_run_once_without_selection(counted):
    out = check_all()
    assert counted == claim_ids() and [c.id for c in out] == claim_ids()


def test_parallel_ledger_keeps_the_order_and_runs_each_check_once(counted):
    # fork: the workers see the stand-ins; each returns its claims, the parent orders them
    ids = claim_ids()
    out = check_all(workers=2)
    assert [c.id for c in out] == ids
    assert counted == []  # the parent computed none itself: the workers did


def test_batches_cover_the_selection_once_and_name_registered_claims():
    ids = claim_ids()
    cut = batches(ids)
    assert sorted(c for b in cut for c in b) == sorted(ids)
    assert all(c in ids for b in BATCHES for c in b) and all(c in ids for c in COSTS)
    assert BATCHES[0] in cut  # the claims sharing solve_cutoff_d stay together
    assert batches(["sigma-bounds"]) == [("sigma-bounds",)]


def test_select_ids_is_ledger_ordered_and_deduplicated():
    assert select_ids(["sigma-bounds", "rule-1d", "rule-1d"]) == ["rule-1d", "sigma-bounds"]


# ------------------------------------------------------------------- the CLI --
def test_cli_unknown_id_exits_2_with_one_line_naming_close_ids(cli):
    r = cli.run("verify", "--id", "sigma-bound")
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "sigma-bound" in lines[0] and "sigma-bounds" in lines[0]


def test_cli_piped_table_says_which_flag_gives_the_plain_format(cli):
    r = cli.run("verify", "--id", "rule-1d")
    assert r.returncode == 0, r.stderr
    assert "│" in r.stdout and "--format plain" in r.stderr


def test_cli_plain_format_is_one_line_per_claim(cli):
    r = cli.run("verify", "--id", "rule-1d", "--id", "sigma-bounds", "--format", "plain")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) == 3, r.stdout  # two claims and the summary
    assert lines[0].split()[:2] == ["rule-1d", "agrees"]
    assert lines[1].split()[:2] == ["sigma-bounds", "agrees"]
    assert lines[2].endswith("of 2 claims")
    assert all(len(line) <= 160 for line in lines)
    assert not any(ch in r.stdout for ch in "┃│━─")  # no table rules
    assert r.stderr == ""


def test_cli_table_on_request_without_the_hint(cli):
    r = cli.run("verify", "--id", "rule-1d", "--format", "table")
    assert r.returncode == 0, r.stderr
    assert "│" in r.stdout and r.stderr == ""


def test_cli_list_names_every_claim_without_computing(cli):
    r = cli.run("verify", "--list")
    assert r.returncode == 0 and r.stdout.split() == claim_ids()


# --------------------------------------------- the claims that were sped up --
def _status(ledger, cid: str) -> dict:
    """The claim as ``verify --json`` prints it, from the session's ledger (computed once)."""
    (c,) = [c.as_dict() for c in ledger if c.id == cid]
    return c


def test_haff_outlook_claim_agrees_with_independent_c(ledger):
    # lam c / <mu^(lam/2)> = 2^-lam (docs/cooling.md): for lam = 1, r = 0 in d dimensions
    # <mu^(1/2)> = B(1, (d-1)/2) / B(1/2, (d-1)/2) over Eq. (g); c = <mu^(1/2)> / 2
    c = _status(ledger, "cooling-higher-d-haff")
    assert c["status"] == "agrees"
    for d in (2, 3):
        beta = math.exp(math.lgamma(1) + math.lgamma((d - 1) / 2) - math.lgamma((d + 1) / 2))
        beta_half = math.exp(math.lgamma(0.5) + math.lgamma((d - 1) / 2) - math.lgamma(d / 2))
        expected = 0.5 * beta / beta_half
        assert f"d = {d}: c = {expected:.6g}" in c["computed"]


def test_haff_v0_agrees_and_its_closed_form_matches_a_numerical_solution(ledger):
    from scipy.integrate import solve_ivp

    c = _status(ledger, "haff-v0")
    assert c["status"] == "agrees" and "-> -1/lambda" in c["computed"]
    lam, k, a0 = 0.5, 1.3, 2.0  # dv/dt = -k v^(1 + lam), v(0) = a0, integrated numerically
    ts = [0.5, 3.0, 20.0]
    num = solve_ivp(
        lambda t, v: -k * v ** (1 + lam), (0, 20), [a0], t_eval=ts, rtol=1e-11, atol=1e-14
    )
    for t, v in zip(ts, num.y[0], strict=True):
        assert abs(v / (a0 * (1 + lam * k * a0**lam * t) ** (-1 / lam)) - 1) < 1e-7


def test_main_reduction_still_proved(ledger):
    # the Beta integral by Meijer-G integration: the identity B(a, b) = G(a)G(b)/G(a+b)
    # is the classical one; the claim must still be proved (status agrees)
    c = _status(ledger, "sym-main-reduction")
    assert c["status"] == "agrees" and "Meijer-G" in c["computed"]
