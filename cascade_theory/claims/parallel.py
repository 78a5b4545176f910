"""Running the ledger: :func:`check_all`, in one process or spread over worker processes.

Every check is a function of no arguments that computes its claim from
scratch, so the checks are independent and any process may run any of them.
Two things only are shared in one process: caches (the verified solutions of
:func:`~cascade_theory.cooling.cutoff_d.solve_cutoff_d` serve three claims),
and the start-up.  Claims that share a cache form one *batch* (:data:`BATCHES`),
run in one worker; the batches are handed out longest first (:data:`COSTS`, a
rough measured time of each check alone), so that the longest ones do not
start last.  The result is the list of claims in ledger order, the same
claims as one process computes.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import as_completed

from ..driven.sweep import owned_pool
from .base import Claim, Ledger, check_ids, select_ids

__all__ = ["BATCHES", "COSTS", "batches", "check_all", "check_parallel"]

BATCHES = (
    # share the two verified solutions of solve_cutoff_d (lam = 1, r = 0, d = 2 and 3)
    ("cooling-higher-d-haff", "cooling-higher-d-large-x", "cooling-higher-d-small-x"),
)
"""Claims run in one process because they share a cache."""

COSTS = {  # seconds of each check alone, one process, measured 2026-12-24 (2-core AMD EPYC)
    "cooling-higher-d-haff": 2.9,  # each of the three alone; the batch of three also 2.9
    "cooling-higher-d-large-x": 3.1,
    "cooling-higher-d-small-x": 3.1,
    "outlook-viscoelastic": 1.7,
    "one-minus-phi-small-x": 1.5,
    "sym-main-reduction": 1.0,
    "lorentzian-fixed-point": 0.66,
    "cutoff-lambda-trend": 0.47,
    "sym-kappa-closed-form": 0.40,
    "cutoff-laplace": 0.39,
    "outlook-generalized-models": 0.29,
    "rule-1d": 0.28,
}
"""Rough cost of the slow checks (the others take under 0.25 s): the order of the batches."""


def batches(ids: Sequence[str]) -> list[tuple[str, ...]]:
    """The selected ``ids`` cut into batches, costliest first.

    Examples
    --------
    >>> batches(["rule-1d", "cooling-higher-d-small-x", "sigma-bounds"])
    [('cooling-higher-d-small-x',), ('rule-1d',), ('sigma-bounds',)]
    """
    wanted, seen, out = set(ids), set(), []
    for cid in ids:
        if cid in seen:
            continue
        batch = next((b for b in BATCHES if cid in b), (cid,))
        batch = tuple(c for c in batch if c in wanted)
        seen.update(batch)
        out.append(batch)
    return sorted(out, key=lambda b: -sum(COSTS.get(c, 0.2) for c in b))


def check_parallel(
    ids: Sequence[str], workers: int, progress: Callable[[str], None] | None = None
) -> list[Claim]:
    """Run the checks ``ids`` in ``workers`` processes; the claims in the order of ``ids``.

    ``progress`` is called with each claim's identifier as it arrives.  On Ctrl-C (or any
    exception) the workers are terminated at once: nothing waits for a running check.
    """
    done: dict[str, Claim] = {}
    with owned_pool(workers) as pool:  # forked workers that leave Ctrl-C to this process
        futures = [pool.submit(check_ids, batch) for batch in batches(ids)]
        for future in as_completed(futures):
            for c in future.result():
                done[c.id] = c
                if progress is not None:
                    progress(c.id)
    return [done[cid] for cid in ids]


def check_all(
    progress: Callable[[str], None] | None = None,
    *,
    ids: Iterable[str] | None = None,
    workers: int = 1,
) -> list[Claim]:
    """Run the checks of the ledger (or only those of ``ids``) and return the claims in order.

    ``ids`` selects before anything is computed (:func:`select_ids`).  ``workers > 1``
    spreads the checks over that many processes (:func:`check_parallel`); the claims come
    back in ledger order, each computed exactly as in one process.
    """
    chosen = select_ids(ids)
    out = Ledger()  # a list that Jupyter shows as a table
    if workers > 1 and len(chosen) > 1:
        out.extend(check_parallel(chosen, workers, progress))
        return out
    for cid in chosen:
        if progress is not None:
            progress(cid)
        out.extend(check_ids([cid]))
    return out
