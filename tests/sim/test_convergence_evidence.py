"""The stored convergence evidence (cascade_theory/data/convergence.json) against a rerun.

One replica of the cheapest point (2D Maxwell molecules at gamma = 1e-3, the first
replica of ensemble 1) is run again from its seed and must fall within the stored
point's replica scatter: the stored means and errors describe what the code produces.
"""

import json
import math

import pytest

from cascade_theory.claims.evidence import CONVERGENCE
from cascade_theory.sim.convergence import ENSEMBLES, SCANS, measure_replica, particles_at
from cascade_theory.sim.provenance import stale_reasons
from cascade_theory.sim.run import replica_seeds

pytestmark = pytest.mark.machine  # a compiled kernel's output: rerun under numba's generic target


@pytest.fixture(scope="module")
def stored():
    data = json.loads(CONVERGENCE.read_text())
    assert stale_reasons(data["_provenance"], scenes=[]) == []  # the evidence is current
    return data


def test_one_replica_rerun_lies_within_the_stored_scatter(stored):
    name, rate = "convergence-2d-maxwell", 1e-3
    spec = SCANS[name]
    seed = replica_seeds(ENSEMBLES[0], spec["replicas"])[0]
    row = measure_replica((name, spec, rate, seed))
    point = next(p for p in stored["scenes"][name]["ensemble_runs"]["1"] if p["rate"] == rate)
    assert point["replicas"] == spec["replicas"]
    spread = point["sem"] * math.sqrt(point["replicas"])  # one replica's standard deviation
    assert abs(row["sigma_local"] - point["sigma_local"]) < 4 * spread
    spread_th = point["sem_thermal"] * math.sqrt(point["replicas"])
    assert abs(row["sigma_thermal"] - point["sigma_thermal"]) < 4 * spread_th
    assert abs(row["V_over_v0"] / point["V_over_v0"] - 1) < 0.2


def test_every_scan_has_two_ensembles_of_the_stated_size(stored):
    for name, spec in SCANS.items():
        entry = stored["scenes"][name]
        assert sorted(entry["ensemble_runs"]) == [str(k) for k in ENSEMBLES]
        for pts in entry["ensemble_runs"].values():
            assert [p["rate"] for p in pts] == spec["rates"]
            assert all(p["replicas"] == spec["replicas"] for p in pts)
        assert all(p["replicas"] == 2 * spec["replicas"] for p in entry["runs"])
        assert [p["particles"] for p in entry["runs"]] == [
            particles_at(spec, r) for r in spec["rates"]
        ]
