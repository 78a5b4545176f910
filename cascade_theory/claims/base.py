"""The ledger's types and registries: statuses, verdicts, claims, rules and checks.

A *rule* is a named function that turns computed quantities into a status;
every rule declares the statuses it can return (``tests/claims/test_rules.py``
drives each rule to each of them on synthetic inputs).  A *check* is a
function of no arguments that computes a claim; it is registered with
:func:`claim` under its identifier and the paper's section.  The status of a
claim is always a :class:`Verdict` made by a rule, so the ledger records which
rule decided it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from enum import StrEnum
from typing import NamedTuple

__all__ = [
    "RULES",
    "SECTIONS",
    "STATUSES",
    "Claim",
    "Ledger",
    "LedgerError",
    "Status",
    "UnknownClaimError",
    "Verdict",
    "check_ids",
    "claim",
    "claim_ids",
    "rule",
    "select_ids",
    "weakest",
]


class Status(StrEnum):
    """The four statuses of a claim (a ``str``: ``Status.AGREES == "agrees"``).

    ``agrees``: the computation confirms the statement; ``qualified``: it holds
    only with a qualification the paper omits, computed to apply;
    ``disagrees``: the computation contradicts it; ``unverifiable``: no
    independent check is possible here.

    Examples
    --------
    >>> Status("qualified") is Status.QUALIFIED
    True
    """

    AGREES = "agrees"
    QUALIFIED = "qualified"
    DISAGREES = "disagrees"
    UNVERIFIABLE = "unverifiable"


STATUSES = tuple(s.value for s in Status)

# The order of strength used when a verdict is capped: agrees > qualified > disagrees.
_STRENGTH = {Status.AGREES: 2, Status.QUALIFIED: 1, Status.DISAGREES: 0, Status.UNVERIFIABLE: -1}

# Paper sections in their order (the ledger is sorted by them).
SECTIONS = ("I", "II", "III", "IV", "V", "VI", "VII", "VIII")


class LedgerError(RuntimeError):
    """A check returned something the ledger cannot accept (wrong id, no rule)."""


class UnknownClaimError(LedgerError, KeyError):
    """An identifier that names no registered claim (the message names close ones)."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class Verdict(NamedTuple):
    """A status, the computed reason for it and the names of the rules that decided it.

    Examples
    --------
    >>> v = Verdict(Status.AGREES, "", ("holds_status",))
    >>> v[0] == "agrees"
    True
    """

    status: Status
    reason: str
    rules: tuple[str, ...]


RULES: dict[str, tuple[Status, ...]] = {}


def rule(*outcomes: Status) -> Callable[[Callable[..., tuple[Status, str]]], Callable]:
    """Register a status rule that can return each of ``outcomes``.

    The decorated function returns ``(status, reason)``; the wrapper returns a
    :class:`Verdict` naming the rule.  A status outside ``outcomes`` raises
    :class:`LedgerError`.

    Examples
    --------
    >>> @rule(Status.AGREES, Status.DISAGREES)
    ... def positive_status(x):
    ...     return (Status.AGREES, "") if x > 0 else (Status.DISAGREES, "x <= 0")
    >>> positive_status(-1)
    Verdict(status=<Status.DISAGREES: 'disagrees'>, reason='x <= 0', rules=('positive_status',))
    >>> _ = RULES.pop("positive_status")
    """
    declared = tuple(Status(o) for o in outcomes)

    def register(fn: Callable[..., tuple[Status, str]]) -> Callable[..., Verdict]:
        name = fn.__name__
        RULES[name] = declared

        @functools.wraps(fn)
        def decided(*args, **kwargs) -> Verdict:
            status, reason = fn(*args, **kwargs)
            if status not in declared:
                raise LedgerError(f"rule {name} returned {status!r}, not one of {declared}")
            return Verdict(Status(status), reason, (name,))

        return decided

    return register


def weakest(verdict: Verdict, cap: Verdict) -> Verdict:
    """Combine a verdict with a cap: the weaker status wins, both rules are recorded.

    Examples
    --------
    >>> a = Verdict(Status.AGREES, "", ("x",))
    >>> weakest(a, Verdict(Status.QUALIFIED, "stale", ("y",))).status
    <Status.QUALIFIED: 'qualified'>
    """
    rules = verdict.rules + cap.rules
    if _STRENGTH[cap.status] < _STRENGTH[verdict.status]:
        return Verdict(cap.status, cap.reason, rules)
    return Verdict(verdict.status, verdict.reason, rules)


@dataclass(frozen=True)
class Claim:
    """One checked statement of the paper; ``verdict`` holds its status and deciding rules."""

    id: str
    section: str
    statement: str
    seed_value: str | None
    computed: str
    verdict: Verdict
    method: str
    explanation: str

    @property
    def status(self) -> Status:
        """The status the deciding rule returned."""
        return self.verdict.status

    def _repr_html_(self) -> str:
        from ..outputs.notebook import claim_html

        return claim_html(self)

    def as_dict(self) -> dict:
        """The claim as a JSON-ready dictionary (the rules are in ``verdict``, not here)."""
        return {
            "id": self.id,
            "section": self.section,
            "statement": self.statement,
            "seed_value": self.seed_value,
            "computed": self.computed,
            "status": str(self.status),
            "method": self.method,
            "explanation": self.explanation,
        }


class Ledger(list):
    """The claims :func:`~.parallel.check_all` returns: a list, shown as a table in Jupyter.

    Examples
    --------
    >>> Ledger() == []
    True
    """

    def _repr_html_(self) -> str:
        from ..outputs.notebook import ledger_html

        return ledger_html(self)

    def to_pandas(self):
        """The claims as a DataFrame (see :func:`~.notebook.ledger_to_pandas`)."""
        from ..outputs.notebook import ledger_to_pandas

        return ledger_to_pandas(self)


class _Entry(NamedTuple):
    claim_id: str
    section: str
    check: Callable[[], Claim]
    order: int


_REGISTRY: list[_Entry] = []


def _section_rank(section: str) -> int:
    head = section.split(",")[0].split()[0]
    if head not in SECTIONS:
        raise LedgerError(f"unknown section {section!r}; known: {', '.join(SECTIONS)}")
    return SECTIONS.index(head)


def claim(claim_id: str, section: str) -> Callable[[Callable[[], Claim]], Callable[[], Claim]]:
    """Register the check ``claim_id`` of the paper's ``section`` (a Roman numeral).

    Examples
    --------
    >>> "sigma-1d" in claim_ids()
    True
    """
    rank = _section_rank(section)
    if any(e.claim_id == claim_id for e in _REGISTRY):
        raise LedgerError(f"claim {claim_id!r} is registered twice")

    def register(fn: Callable[[], Claim]) -> Callable[[], Claim]:
        _REGISTRY.append(_Entry(claim_id, section, fn, rank))
        _REGISTRY.sort(key=lambda e: e.order)  # stable: registration order within a section
        return fn

    return register


def _entries() -> Iterable[_Entry]:
    return tuple(_REGISTRY)


def claim_ids() -> list[str]:
    """Identifiers of all registered claims, in ledger order.

    Examples
    --------
    >>> "sigma-1d" in claim_ids()
    True
    """
    return [e.claim_id for e in _entries()]


def _accepted(entry: _Entry, result: object) -> Claim:
    if not isinstance(result, Claim) or result.id != entry.claim_id:
        raise LedgerError(f"check {entry.claim_id!r} returned {result!r}")
    if not isinstance(result.verdict, Verdict) or not result.verdict.rules:
        raise LedgerError(f"claim {entry.claim_id!r} has no deciding rule")
    unknown = [r for r in result.verdict.rules if r not in RULES]
    if unknown:
        raise LedgerError(f"claim {entry.claim_id!r} was decided by unregistered rules {unknown}")
    if _section_rank(result.section) != entry.order:
        raise LedgerError(
            f"claim {entry.claim_id!r} is in Sec. {result.section}, not {entry.section}"
        )
    return result


def select_ids(ids: Iterable[str] | None = None) -> list[str]:
    """The registered claims ``ids`` names, in ledger order (all of them for ``None``).

    Nothing is computed: the registry is looked up only.

    Raises
    ------
    UnknownClaimError
        An identifier that is not registered; the message names the closest ones.

    Examples
    --------
    >>> select_ids(["sigma-bounds", "rule-1d"])
    ['rule-1d', 'sigma-bounds']
    >>> select_ids(["sigma-bound"])
    Traceback (most recent call last):
    ...
    cascade_theory.claims.base.UnknownClaimError: no claim 'sigma-bound'; close: sigma-bounds, ...
    """
    known = claim_ids()
    if ids is None:
        return known
    wanted = set(ids)
    for cid in wanted:
        if cid not in known:
            import difflib

            close = difflib.get_close_matches(cid, known, n=3, cutoff=0.5)
            hint = f"; close: {', '.join(close)}" if close else "; see `verify --list`"
            raise UnknownClaimError(f"no claim {cid!r}{hint}")
    return [cid for cid in known if cid in wanted]


def check_ids(ids: Iterable[str]) -> list[Claim]:
    """Run the checks of the claims ``ids`` (registered identifiers), in the order given.

    Only these checks run: the unit of work of :func:`~.parallel.check_all`'s workers.
    """
    entries = {e.claim_id: e for e in _entries()}
    out = []
    for cid in ids:
        if cid not in entries:
            select_ids([cid])  # raises UnknownClaimError with close names
        out.append(_accepted(entries[cid], entries[cid].check()))
    return out
