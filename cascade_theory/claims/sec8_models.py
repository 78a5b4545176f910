"""Ledger entries for Sec. VIII (outlook): collision models beyond the paper's (issue 14).

The paper closes: the cascade equation "can be generalized to nonuniform
distributions of impact angles and collision parameters as well as
polydisperse granular media", and "the cascade dynamics should extend to
viscoelastic collision rules".  The models of :mod:`cascade_theory.collision`
make both statements checkable.  The ledger stays fast: it recomputes sigma at
15 digits and the proved bounds ``d + 1 + lam <= sigma <= d + 2 + lam``
(docs/models.md) and compares with the cascade runs recorded by
``tests/sim/test_cascade_models.py`` (seed 1; the table of docs/models.md), which
the test suite reruns.
"""

from __future__ import annotations

import math
from itertools import pairwise

import mpmath

from .base import Claim, claim
from .rules import combine, holds_status, independent_check_status, qualified_if_status

__all__ = ["VISCOELASTIC_RUN"]

_GENERALIZED = (
    "it can be generalized to nonuniform distributions of impact angles and collision "
    "parameters as well as polydisperse granular media"
)
_VISCOELASTIC = "the cascade dynamics should extend to viscoelastic collision rules"

# Cascade runs of tests/sim/test_cascade_models.py (50000 lines, 10 batches, seed 1), as
# tabulated in docs/models.md: (label, estimate, 95% interval); the test suite reruns them.
_CASCADE_RUNS = (
    ("uniform r on [0, 0.8], d = 3, lam = 1", 5.3938, (5.3763, 5.4112)),
    ("angle law mu^2, d = 3, lam = 1, r = 0", 5.1395, (5.1251, 5.1539)),
    ("soft potential lam = -1/2, d = 3, r = 0", 3.8245, (3.8075, 3.8415)),
)


# Scene cascade-3d-viscoelastic (200000 lines, 20 batches, seed 1), law r = 1 - C1 g_n^(1/5):
# (window centre v, local slope, its standard error, adiabatic guess sigma(3, 1, r(v mu^(1/2)))),
# reproduced by tests/sim/test_viscoelastic_cascade.py.
_VISCOELASTIC_LAW = ("0.9", "0")
VISCOELASTIC_RUN = (
    ("3.16e-09", 5.9706, 0.0034, 5.9667),
    ("1e-08", 5.9717, 0.0037, 5.9583),
    ("3.16e-08", 5.9592, 0.0036, 5.9479),
    ("1e-07", 5.948, 0.0031, 5.9351),
    ("3.16e-07", 5.9353, 0.0036, 5.9194),
    ("1e-06", 5.9153, 0.0027, 5.9001),
    ("3.16e-06", 5.8981, 0.0031, 5.8767),
    ("1e-05", 5.8736, 0.0027, 5.8484),
    ("3.16e-05", 5.8414, 0.0025, 5.8148),
    ("0.0001", 5.8118, 0.0025, 5.7752),
    ("0.000316", 5.7667, 0.0035, 5.7292),
    ("0.001", 5.7292, 0.0031, 5.6769),
    ("0.00316", 5.6689, 0.0025, 5.6185),
)


def _within(value: mpmath.mpf, lo, hi) -> bool:
    """``lo <= value <= hi`` for exact (Fraction) bounds, compared exactly."""
    from fractions import Fraction

    man, exp = mpmath.mpf(value).man_exp  # a binary number: exactly man * 2^exp
    x = Fraction(man) * Fraction(2) ** exp
    return Fraction(lo) <= x <= Fraction(hi)


def _models() -> list[tuple[str, object]]:
    from ..collision import AngleModel, PowerAngleLaw, RestitutionMixture, SoftPotentialModel
    from ..collision.restitution import RandomRestitutionModel, UniformLaw
    from ..collision.species import SpeciesMixture

    return [  # the first three are the cascade runs above, in order
        (
            "uniform r on [0, 0.8], d = 3, lam = 1",
            RandomRestitutionModel(3, 1, UniformLaw(0, "0.8")),
        ),
        ("angle law mu^2, d = 3, lam = 1, r = 0", AngleModel(3, 1, 0, PowerAngleLaw(2))),
        ("soft potential lam = -1/2, d = 3, r = 0", SoftPotentialModel(3, "-0.5", 0)),
        ("r in {0.2, 0.8} (1:3), d = 2, lam = 1", RestitutionMixture(2, 1, ["0.2", "0.8"], [1, 3])),
        (
            "masses 1, 10 (x = 0.5, 0.5), d = 3, lam = 1, r = 0.5",
            SpeciesMixture(3, 1, "0.5", [1, 10], ["0.5", "0.5"]),
        ),
    ]


@claim("outlook-generalized-models", "VIII")
def _generalized() -> Claim:
    from ..driven.exponent import sigma

    rows, outside, missed = [], [], []
    values = {}
    for label, model in _models():
        value = sigma(model, digits=15)  # verified root of the model's Eq. (root)
        values[label] = float(value)
        lo, hi = model.d + 1 + model.lam, model.d + 2 + model.lam
        if not _within(value, lo, hi):
            outside.append(label)
        rows.append(f"{label}: sigma = {mpmath.nstr(value, 15)} in [{lo}, {hi}]")
    for label, estimate, (stat_lo, stat_hi) in _CASCADE_RUNS:
        theory = values[label]
        if not (stat_lo <= theory <= stat_hi and abs(estimate - theory) <= 0.003 * theory):
            missed.append(f"{label}: {estimate} [{stat_lo}, {stat_hi}] vs {theory:.6f}")
    verdict = combine(
        [
            holds_status(
                not outside, "outside d + 1 + lam <= sigma <= d + 2 + lam: " + ", ".join(outside)
            ),
            holds_status(not missed, "cascade disagrees: " + "; ".join(missed)),
        ]
    )
    return Claim(
        "outlook-generalized-models",
        "VIII",
        f"This equation [the linear cascade equation] should be valid under very broad "
        f"conditions and {_GENERALIZED}.",
        None,
        "; ".join(rows)
        + ". Cascade runs (exact sigma inside the 95% interval, within 0.3%): "
        + ", ".join(f"{label}: {est}" for label, est, _ in _CASCADE_RUNS),
        verdict,
        "sigma(model, digits=15) for random restitution, an impact-angle law, a soft potential, "
        "a finite law of r and a binary mixture; the proved bounds; the recorded cascade runs "
        "of tests/sim/test_cascade_models.py (species: tests/collision/test_species.py)",
        "Each generalization has a root sigma of its own Eq. (root) inside the paper's bounds, "
        "and the cascade simulation of the same model measures it; mixtures share one sigma "
        "across species (docs/models.md).",
    )


@claim("outlook-viscoelastic", "VIII")
def _viscoelastic() -> Claim:
    from ..collision.restitution import ViscoelasticLaw, ViscoelasticModel
    from ..driven.exponent import sigma

    model = ViscoelasticModel(3, 1, ViscoelasticLaw(*_VISCOELASTIC_LAW))
    lo, hi = model.d + 1 + model.lam, model.d + 2 + model.lam
    checked = [VISCOELASTIC_RUN[k] for k in (0, len(VISCOELASTIC_RUN) // 2, -1)]
    recomputed = {v: float(sigma(model.local_model(v), digits=8)) for v, *_ in checked}
    same_guess = all(abs(recomputed[v] - guess) <= 1e-4 for v, _, _, guess in checked)
    misses = [(v, (slope - guess) / guess) for v, slope, _, guess in VISCOELASTIC_RUN]
    inside = all(lo <= slope <= hi for _, slope, _, _ in VISCOELASTIC_RUN)
    drifts = all(  # the slope falls with v as the guess does, beyond 2 combined errors
        b[1] < a[1] + 2 * math.hypot(a[2], b[2]) for a, b in pairwise(VISCOELASTIC_RUN)
    )
    tracks = inside and drifts and all(abs(m) <= 0.01 for _, m in misses)
    close = [v for v, m in misses if abs(m) <= 0.003]
    worst_v, worst = max(misses, key=lambda vm: abs(vm[1]))
    verdict = combine(
        [
            independent_check_status(same_guess, "the recorded adiabatic guesses are stale"),
            qualified_if_status(tracks, any(abs(m) > 0.003 for _, m in misses)),
        ]
    )
    rows = "; ".join(
        f"v = {v}: {slope:.4f} +- {sem:.4f} (guess {guess:.4f})"
        for v, slope, sem, guess in VISCOELASTIC_RUN
    )
    return Claim(
        "outlook-viscoelastic",
        "VIII",
        f"Additionally, {_VISCOELASTIC} (r = 1 - C1 g_n^(1/5) + ...).",
        None,
        f"cascade-3d-viscoelastic (d = 3, lam = 1, r(g_n) = 1 - 0.9 g_n^(1/5), source speed 1, "
        f"seed 1): local slope in one-decade windows (standard error over 20 batches) against "
        f"the adiabatic sigma(3, 1, r(v mu^(1/2))): {rows}. Within 0.3% of the guess for "
        f"v <= {close[-1] if close else 'none'}; largest miss {100 * worst:+.2f}% at v = {worst_v}",
        verdict,
        "the cascade engine with ViscoelasticModel (sample_stretches_at, g_n = v mu^(1/2)); "
        "sigma(ViscoelasticModel.local_model(v)) recomputed at three windows; the run is "
        "reproduced by tests/sim/test_viscoelastic_cascade.py",
        "The cascade carries the viscoelastic law: the tail is a slowly bending power law whose "
        "local slope stays inside [d + 1 + lam, d + 2 + lam] and follows the adiabatic guess, "
        "closely where r(v) is near 1 (slow collisions) and lagging it as r(v) falls: the "
        "measured slope is above the guess, by up to about 1% two decades below the source. "
        "There is no single exponent (docs/models.md).",
    )
