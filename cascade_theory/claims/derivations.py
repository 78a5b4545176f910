"""Ledger entries for the symbolic suite (:mod:`cascade_theory.driven.symbolic`), by section.

Each section module registers the derivations of its section with
:func:`register_derivations`; ``tests/claims/test_ledger.py`` checks that every
derivation of the suite is registered once, in the section it reports.
"""

from __future__ import annotations

from collections.abc import Iterable

from .base import Claim, Verdict, claim
from .rules import derivation_status

__all__ = ["register_derivations", "symbolic_claim"]


def symbolic_claim(did: str, verdict: Verdict | None = None) -> Claim:
    """The claim ``sym-<did>`` from the derivation's result (``verdict`` overrides the rule).

    Examples
    --------
    >>> symbolic_claim("ineq-sum").status
    <Status.QUALIFIED: 'qualified'>
    """
    from ..driven.symbolic import prove

    result = prove(did)
    if verdict is None:
        verdict = derivation_status(result.status, result.contradicts, result.qualification)
    return Claim(
        f"sym-{did}",
        result.section,
        result.paper,
        None,
        result.shown,
        verdict,
        f"{result.method} ({result.status})",
        result.qualification or result.note or "Holds as stated.",
    )


def register_derivations(section: str, dids: Iterable[str]) -> None:
    """Register the claims ``sym-<did>`` of ``section`` for the derivations ``dids``.

    Examples
    --------
    >>> from cascade_theory.claims import claim_ids
    >>> "sym-ms-signs" in claim_ids()
    True
    """
    for did in dids:
        claim(f"sym-{did}", section)(lambda did=did: symbolic_claim(did))
