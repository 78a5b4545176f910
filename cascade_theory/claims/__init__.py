"""The claims ledger: every checked statement of the paper, checked independently.

Each claim carries the paper's statement, the value the paper prints (if
any), what the toolkit computed, a status and the evidence.  A printed value
*agrees* only if it equals the computed value rounded to the digits printed.
The ledger reports; it never bends a computation towards a printed value.

Statuses
--------
``agrees``        the computation confirms the statement;
``qualified``     it holds, but only with a qualification the paper omits (a non-strict
                  inequality called strict, an equality case left out, a condition);
``disagrees``     the computation contradicts it (the explanation says how);
``unverifiable``  no independent check is possible here.

Every status comes from a named rule (:mod:`.rules`) recorded in the claim's
``verdict``.  Layout: :mod:`.base` (types and registries), :mod:`.rules`,
:mod:`.evidence` (stored simulation results and their provenance),
:mod:`.render` (Markdown), :mod:`.parallel` (the checks over worker processes),
:mod:`.derivations` (the symbolic suite) and one
module per section of the paper (``sec2_inelastic_gases`` ...
``sec7_time_dependent``); importing this package registers them all.
"""

from __future__ import annotations

from . import (  # registration: one module per section of the paper, in order
    sec2_inelastic_gases,
    sec3_exact_solution,
    sec4_cascade,
    sec5_stationary,
    sec6_driven,
    sec7_time_dependent,
    sec8_models,
    sec8_outlook,
)
from .base import (
    RULES,
    STATUSES,
    Claim,
    Ledger,
    Status,
    UnknownClaimError,
    Verdict,
    check_ids,
    claim,
    claim_ids,
    rule,
    select_ids,
)
from .parallel import check_all
from .render import ledger_markdown
from .rules import printed_value_status

__all__ = [
    "RULES",
    "STATUSES",
    "Claim",
    "Ledger",
    "Status",
    "UnknownClaimError",
    "Verdict",
    "check_all",
    "check_ids",
    "claim",
    "claim_ids",
    "ledger_markdown",
    "printed_value_status",
    "rule",
    "select_ids",
]

_SECTIONS = (
    sec2_inelastic_gases,
    sec3_exact_solution,
    sec4_cascade,
    sec5_stationary,
    sec6_driven,
    sec7_time_dependent,
    sec8_outlook,
    sec8_models,
)
