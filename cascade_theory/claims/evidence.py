"""Stored simulation evidence for the ledger: reading it and judging its provenance.

``cascade_theory/data/validation.json`` (written by ``cascade-theory
validate``) maps scene names to results; ``cascade_theory/data/convergence.json``
holds the driven gas's approach to the theory.  Either may carry a top-level
``"_provenance"`` entry (:func:`cascade_theory.sim.provenance.current_provenance`);
it is not a scene.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from ..sim.provenance import stale_reasons
from .base import Claim, Verdict
from .rules import combine, evidence_status, provenance_status

__all__ = [
    "CONVERGENCE",
    "PROVENANCE_KEY",
    "VALIDATION",
    "ConvergencePoint",
    "ConvergenceScene",
    "Evidence",
    "capped",
    "evidence_claim",
    "load_convergence",
    "load_evidence",
    "missing_file",
]

_DATA = Path(__file__).resolve().parent.parent / "data"
VALIDATION = _DATA / "validation.json"
CONVERGENCE = _DATA / "convergence.json"
PROVENANCE_KEY = "_provenance"


@dataclass(frozen=True)
class Evidence:
    """An evidence file: its per-scene results and its recorded provenance (or ``None``)."""

    path: Path
    scenes: dict
    provenance: dict | None

    def stale(self, names: Iterable[str]) -> list[str]:
        """Why the evidence for scenes ``names`` does not match the code as it is now.

        Examples
        --------
        >>> Evidence(Path("x.json"), {}, None).stale(["driven-2d-maxwell"])
        ['no provenance recorded']
        """
        return stale_reasons(self.provenance, list(names))

    def cap(self, names: Iterable[str]) -> Verdict:
        """The provenance cap for a claim resting on scenes ``names``.

        Examples
        --------
        >>> Evidence(Path("x.json"), {}, None).cap(["driven-2d-maxwell"]).status
        <Status.QUALIFIED: 'qualified'>
        """
        return provenance_status(self.stale(names))


def _read_json(path: Path) -> dict | None:
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def load_evidence(path: Path = VALIDATION) -> Evidence | None:
    """The validation results at ``path`` (``None`` if absent or unreadable).

    Examples
    --------
    >>> ev = load_evidence()
    >>> "_provenance" in ev.scenes
    False
    """
    data = _read_json(path)
    if data is None:
        return None
    scenes = {k: v for k, v in data.items() if k != PROVENANCE_KEY}
    return Evidence(Path(path), scenes, data.get(PROVENANCE_KEY))


def missing_file(path: Path) -> Verdict:
    """The verdict for a claim whose evidence file is absent.

    Examples
    --------
    >>> missing_file(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    return evidence_status(False, f"{_shown(path)} not found")


def _shown(path: Path) -> str:
    try:
        return str(Path(path).relative_to(_DATA.parent.parent))
    except ValueError:
        return str(path)


def capped(c: Claim, cap: Verdict) -> Claim:
    """``c`` with its verdict capped by ``cap``; the cap's reason joins the explanation.

    Examples
    --------
    >>> from .rules import holds_status
    >>> c = Claim("x", "V", "s", None, "c", holds_status(True), "m", "e.")
    >>> capped(c, provenance_status(["no provenance recorded"])).explanation
    'e. Status capped: the simulation evidence is stale (no provenance recorded).'
    """
    verdict = combine([c.verdict, cap])
    explanation = c.explanation
    if cap.status != "agrees":
        explanation += f" Status capped: {cap.reason}."
    return Claim(
        c.id, c.section, c.statement, c.seed_value, c.computed, verdict, c.method, explanation
    )


def evidence_claim(
    cid: str,
    section: str,
    statement: str,
    scenes: Iterable[str],
    build: Callable[[Evidence], Claim],
    path: Path = VALIDATION,
) -> Claim:
    """A simulation claim built from the validation evidence at ``path``, capped by provenance.

    ``build`` turns the evidence into the uncapped claim; the cap (stale or
    unprovenanced evidence for ``scenes``) and its reason are added here.  Without
    the evidence file the claim is unverifiable.

    Examples
    --------
    >>> evidence_claim("x", "VI", "s", [], None, Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    ev = load_evidence(path)
    if ev is None:
        return Claim(
            cid, section, statement, None, f"{_shown(path)} not found", missing_file(path),
            "reference simulations (cascade-theory validate)",
            "Run cascade-theory validate to produce the simulation results.",
        )  # fmt: skip
    return capped(build(ev), ev.cap(scenes))


@dataclass(frozen=True)
class ConvergencePoint:
    """One run of a gamma scan: the scale ratio and the local exponent with its error."""

    V_over_v0: float
    sigma_local: float
    sem: float


@dataclass(frozen=True)
class ConvergenceScene:
    """The local exponent of one driven scene against V/v0 and its extrapolation."""

    name: str
    d: int
    lam: float
    r: float
    sigma_theory: float
    points: tuple[ConvergencePoint, ...]
    extrapolated: float
    err: float | None
    method: str
    ensemble_p: float | None = None  # two independent ensembles: chi-square p of their gaps
    ensemble_max_z: float | None = None
    ensemble_extrapolation_z: float | None = None  # the two ensembles' own extrapolations
    gas_minus_thermal: float | None = None  # weighted mean over rates, with its error
    gas_minus_thermal_err: float | None = None
    thermal_chi2_dof: tuple[float, int] | None = None
    fit_chi2_dof: tuple[float, int] | None = None  # the derived form's goodness of fit
    long_range: tuple[tuple[float, float, float], ...] = ()  # thermal: (V/v0, sigma, sem)


def _optional(raw: dict) -> dict:
    """The ensemble and thermal-cascade entries of a scan (issue 28), where present."""
    out: dict = {}
    if ens := raw.get("ensembles"):
        out.update(ensemble_p=float(ens["p_value"]), ensemble_max_z=float(ens["max_abs_z"]))
        if ext := ens.get("extrapolations"):
            out["ensemble_extrapolation_z"] = float(ext["z"])
    if ft := raw.get("fit_theory"):
        out["fit_chi2_dof"] = (float(ft["chi2"]), int(ft["dof"]))
    if rows := raw.get("long_range_thermal"):
        out["long_range"] = tuple(
            (float(r["V_over_v0"]), float(r["sigma_local"]), float(r["sem"])) for r in rows
        )
    if th := raw.get("thermal"):
        out.update(
            gas_minus_thermal=float(th["gas_minus_thermal"]),
            gas_minus_thermal_err=float(th["err"]),
            thermal_chi2_dof=(float(th["chi2"]), int(th["dof"])),
        )
    return out


def _scene(name: str, raw: dict) -> ConvergenceScene:
    ext = raw["extrapolated"]
    err = ext.get("err")
    return ConvergenceScene(
        name,
        int(raw["d"]),
        float(raw["lam"]),
        float(raw["r"]),
        float(raw["sigma_theory"]),
        tuple(
            ConvergencePoint(float(p["V_over_v0"]), float(p["sigma_local"]), float(p["sem"]))
            for p in raw["points"]
        ),
        float(ext["sigma"]),
        None if err is None else float(err),
        str(raw["method"]),
        **_optional(raw),
    )


def load_convergence(
    path: Path = CONVERGENCE,
) -> tuple[list[ConvergenceScene], dict | None] | None:
    """The scenes and provenance of a convergence file (``None`` if absent or malformed).

    Examples
    --------
    >>> load_convergence(Path("/nonexistent.json")) is None
    True
    """
    data = _read_json(path)
    if data is None or not isinstance(data.get("scenes"), dict):
        return None
    try:
        scenes = [_scene(name, raw) for name, raw in sorted(data["scenes"].items())]
    except (KeyError, TypeError, ValueError):
        return None
    return scenes, data.get(PROVENANCE_KEY)
