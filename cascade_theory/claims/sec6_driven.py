"""Ledger entries for Sec. VI (driven steady states): the printed sigma and the simulations.

The simulation statements are statistical: they are read from
``cascade_theory/data/validation.json`` (``cascade-theory validate``) and
``cascade_theory/data/convergence.json`` and carry their intervals; evidence
that is stale or has no provenance supports at most ``qualified``.
"""

from __future__ import annotations

import math
from pathlib import Path

import mpmath

from ..driven.exponent import sigma
from ..sim.provenance import stale_reasons
from .base import Claim, Status, Verdict, claim
from .derivations import register_derivations
from .evidence import (
    CONVERGENCE,
    VALIDATION,
    Evidence,
    capped,
    evidence_claim,
    load_convergence,
    missing_file,
)
from .rules import (
    below_critical_status,
    combine,
    convergence_status,
    coverage_status,
    ensembles_status,
    estimator_status,
    evidence_status,
    extrapolations_status,
    fit_form_status,
    interval_status,
    printed_value_status,
    provenance_status,
    qualified_if_status,
    scaling_regime_status,
)

__all__ = [
    "convergence_claim",
    "lorentzian_claim",
    "scales_1d_claim",
    "scales_2d_claim",
    "sigma_agreement_claim",
]

_DRIVEN = (
    "driven-1d-maxwell",
    "driven-1d-hard-spheres",
    "driven-2d-maxwell",
    "driven-2d-hard-spheres",
    "driven-3d-hard-spheres",
)
_EXPONENT_TOL = 0.1  # absolute, on exponents fitted to three scan points (no error is stored)


@claim("sigma-4.15-sec6", "VI")
def _sec6() -> Claim:
    value = sigma(2, 1, 0, digits=30)
    verdict = printed_value_status("4.15", value)
    return Claim(
        "sigma-4.15-sec6",
        "VI",
        "Simulations with d = 2, lam = 1 (completely inelastic): sigma = 4.15.",
        "4.15",
        mpmath.nstr(value, 12, strip_zeros=False),
        verdict,
        "root of Eq. (main) at 30 digits (r = 0: the simulations of Sec. VI are "
        "completely inelastic)",
        f"sigma(2, 1, 0) rounds to {verdict.reason} at the printed precision.",
    )


register_derivations("VI", ("energy-balance",))


def _scene_verdicts(ev: Evidence) -> tuple[list[str], list[Verdict], list[str], float]:
    rows, verdicts, notes, worst = [], [], [], 0.0
    for name in _DRIVEN:
        res = ev.scenes.get(name)
        if not res or "sigma_estimate" not in res:
            continue
        lo, hi = res["sigma_ci"]
        th, est = res["sigma_theory"], res["sigma_estimate"]
        # Older files store only the combined interval: its systematic share is then unknown.
        has_stat = "sigma_ci_stat" in res
        slo, shi = res["sigma_ci_stat"] if has_stat else (lo, hi)
        systematic = res.get("sigma_window_systematic") if has_stat else None
        v = interval_status(est, slo, shi, systematic, th)
        verdicts.append(v)
        if v.status != "agrees":
            notes.append(f"{name} ({v.reason}; statistical [{slo:.4f}, {shi:.4f}])")
        worst = max(worst, abs(est / th - 1))
        rows.append(f"{name}: {est:.4f} [{lo:.4f}, {hi:.4f}] vs {th:.4f}")
    return rows, verdicts, notes, worst


def _ensemble_levels(convergence: Path) -> tuple[list[str], list[Verdict], Verdict | None]:
    """Per scan of the ensembles (issue 28): the level at which gas and Eq. (main) agree.

    At the largest ``V/v0`` of the scan, the ensemble's local exponent against Eq. (main)
    (agrees within 2 errors, disagrees beyond 3), and the extrapolation beside it.
    """
    loaded = load_convergence(convergence)
    if loaded is None or not loaded[0]:
        return [], [], None
    scenes, provenance = loaded
    rows, verdicts = [], []
    for s in scenes:
        last = max(s.points, key=lambda p: p.V_over_v0)
        dev = last.sigma_local - s.sigma_theory
        v = combine(_scan_verdicts(s, last.sigma_local, last.sem, extrapolation=False))
        limit = combine(_scan_verdicts(s, s.extrapolated, s.err, extrapolation=True))
        if v.status == "disagrees" and limit.status == "agrees":  # a finite-range offset
            v = Verdict(
                Status.QUALIFIED,
                v.reason + ", a finite-range offset: the derived extrapolation agrees",
                (*v.rules, *limit.rules),
            )
        verdicts.append(v._replace(reason=f"{s.name} at V/v0 = {last.V_over_v0:.0f}: {v.reason}"))
        rows.append(
            f"{s.name}: at V/v0 = {last.V_over_v0:.0f} the ensemble gives {last.sigma_local:.4f} "
            f"+- {last.sem:.4f}, {dev:+.4f} ({100 * dev / s.sigma_theory:+.2f}%, "
            f"{dev / last.sem:+.1f} err) from {s.sigma_theory:.4f}; extrapolated "
            f"{s.extrapolated - s.sigma_theory:+.4f}"
            + ("" if s.err is None else f" +- {s.err:.4f}")
        )
    return rows, verdicts, provenance_status(stale_reasons(provenance))


def sigma_agreement_claim(path: Path = VALIDATION, convergence: Path = CONVERGENCE) -> Claim:
    """The claim ``sim-sigma-agreement`` from the validation evidence and the ensembles.

    The validation scenes (one run each, 95% intervals) and, where the convergence
    file holds them, the two-ensemble scans of 1D, 2D Maxwell, 2D and 3D hard
    spheres: for each, the level at which gas and theory agree at its largest range.

    Examples
    --------
    >>> sigma_agreement_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    statement = (
        "Monte Carlo simulations of completely inelastic Maxwell molecules and hard "
        "spheres in 1D and 2D: the tail exponent agrees excellently with Eq. (main)."
    )
    levels, level_verdicts, level_cap = _ensemble_levels(convergence)

    def build(ev: Evidence) -> Claim:
        rows, verdicts, notes, worst = _scene_verdicts(ev)
        present = [n for n in _DRIVEN if ev.scenes.get(n, {}).get("sigma_estimate") is not None]
        coverage = coverage_status(present, _DRIVEN)
        cap = [level_cap] if levels else []  # the convergence file's own provenance
        verdict = combine([*verdicts, coverage, *level_verdicts, *cap])
        if coverage.reason:
            notes.append(coverage.reason)
        notes.extend(v.reason for v in level_verdicts if v.status != "agrees")
        return Claim(
            "sim-sigma-agreement",
            "VI",
            statement,
            None,
            "; ".join([*rows, *levels]),
            verdict,
            "statistical: nonlinear DSMC (cascade_theory/data/validation.json), 95% intervals; "
            "the two-ensemble gamma scans (cascade_theory/data/convergence.json, "
            "docs/convergence.md): the local exponent at each scan's largest V/v0",
            f"The largest deviation of a validation scene from Eq. (main) is {100 * worst:.2f}%; "
            + (
                f"not confirmed for {'; '.join(notes)}; "
                if notes
                else "every statistical interval covers the theory; "
            )
            + "the intervals shown combine batch means over time blocks with the fit-window "
            "systematic, and the local exponent of the gas drifts slowly towards the theory "
            "as v/v0 grows, so agreement needs a long range between v0 and V.",
        )

    return evidence_claim("sim-sigma-agreement", "VI", statement, _DRIVEN, build, path)


claim("sim-sigma-agreement", "VI")(sigma_agreement_claim)


def lorentzian_claim(path: Path = VALIDATION) -> Claim:
    """The claim ``sim-lorentzian`` from the validation evidence at ``path``.

    Examples
    --------
    >>> lorentzian_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    statement = "For 1D Maxwell molecules the simulated velocity distribution is a Lorentzian."
    section = "VI, Fig. (lorentz)"

    def build(ev: Evidence) -> Claim:
        lz = ev.scenes.get("driven-1d-maxwell", {}).get("lorentzian")
        if not lz:
            return Claim(
                "sim-lorentzian", section, statement, None, "no fit",
                evidence_status(False, "no Lorentzian fit in the evidence"), "statistical", "",
            )  # fmt: skip
        return Claim(
            "sim-lorentzian",
            section,
            statement,
            "v0 = 0.055",
            f"v0 = {lz['v0']:.4g}; Kolmogorov-Smirnov distance {lz['ks']:.4f} against the "
            f"fitted Lorentzian (5% critical value {lz['ks_critical_5pct']:.4f}, n = {lz['n']})",
            below_critical_status(lz["ks"], lz["ks_critical_5pct"]),
            "statistical: DSMC at gamma = 1e-4",
            "v0 depends on gamma (v0 ~ gamma^(1/2) here); the paper's v0 = 0.055 is for an "
            "injection rate it does not state, so that number cannot be compared.",
        )

    return evidence_claim("sim-lorentzian", section, statement, ["driven-1d-maxwell"], build, path)


claim("sim-lorentzian", "VI")(lorentzian_claim)


def _exponents_agree(res: dict) -> bool:
    fit, th = res["exponent_fit"], res["exponent_theory"]
    return abs(fit["V"] - th["V"]) < _EXPONENT_TOL and abs(fit["v0"] - th["v0"]) < _EXPONENT_TOL


def _decade(x: float) -> int:
    return round(math.log10(x))


def scales_1d_claim(path: Path = VALIDATION) -> Claim:
    """The claim ``sim-scales-1d-maxwell`` from the validation evidence at ``path``.

    Examples
    --------
    >>> scales_1d_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    statement = (
        "d = 1, lam = 0, gamma = 1e-4: V ~ 1e2 and v0 ~ 1e-2, consistent with "
        "V ~ gamma^(-1/(2-lam)) and v0 ~ gamma^((d+2-sigma)/((sigma-d)(2-lam)))."
    )

    def build(ev: Evidence) -> Claim:
        res = ev.scenes.get("scaling-gamma-1d-maxwell")
        if not res:
            return Claim(
                "sim-scales-1d-maxwell", "VI", statement, None, "no scan",
                evidence_status(False, "no scan in the evidence"), "statistical", "",
            )  # fmt: skip
        row = min(res["scan"], key=lambda r: abs(r["rate"] - 1e-4))
        fit, th = res["exponent_fit"], res["exponent_theory"]
        # The printed magnitudes, read as powers of ten: V ~ 1e2, v0 ~ 1e-2.
        off_magnitude = _decade(row["V"]) != 2 or _decade(row["v0"]) != -2
        v_shown = float(f"{row['V']:.1g}")
        return Claim(
            "sim-scales-1d-maxwell",
            "VI",
            statement,
            "V ~ 1e2, v0 ~ 1e-2",
            f"gamma = {row['rate']:g}: V = {row['V']:.3g}, v0 = {row['v0']:.3g}; exponents in "
            f"gamma over {[r['rate'] for r in res['scan']]}: V {fit['V']:.3f} (theory "
            f"{th['V']:.3f}), v0 {fit['v0']:.3f} (theory {th['v0']:.3f})",
            qualified_if_status(_exponents_agree(res), off_magnitude),
            "statistical: DSMC scan in gamma",
            "The exponents agree; the magnitudes carry O(1) prefactors that depend on the "
            "injection protocol (here the award goes to a pair, sharing the energy), so "
            f"V ~ {v_shown:g} rather than 1e2 at gamma = 1e-4 is consistent "
            "with the scaling, not with the printed magnitude taken literally."
            if off_magnitude
            else "The exponents and the printed magnitudes agree.",
        )

    return evidence_claim(
        "sim-scales-1d-maxwell", "VI", statement, ["scaling-gamma-1d-maxwell"], build, path
    )


claim("sim-scales-1d-maxwell", "VI")(scales_1d_claim)


def _scales_2d_claim(res: dict, statement: str) -> Claim:
    fit, th = res["exponent_fit"], res["exponent_theory"]
    eps = -1 / th["V"] - 1  # sigma - d - 2 for d = 2, lam = 1 (th["V"] = -1/(sigma-d-lam))
    rows = ", ".join(
        f"gamma = {r['rate']:g}: V = {r['V']:.3g}, v0 = {r['v0']:.3g} "
        f"((V/v0)^-(sigma-d-2) = {(r['V'] / r['v0']) ** -eps:.2f})"
        for r in res["scan"]
    )
    # The asymptotic regime: the tail's share of the energy has saturated, (V/v0)^-eps < 0.1.
    reached = min((r["V"] / r["v0"]) ** -eps for r in res["scan"]) < 0.1
    balance_ok = abs(res["balance_slope"] - 1) < _EXPONENT_TOL
    verdict = scaling_regime_status(balance_ok, _exponents_agree(res), reached)
    return Claim(
        "sim-scales-2d-hard-spheres",
        "VI",
        statement,
        "V ~ 50",
        f"{rows}; fitted exponents V {fit['V']:.3f} (theory {th['V']:.3f}), v0 "
        f"{fit['v0']:.3f} (theory {th['v0']:.3f}); Eq. (bal) slope "
        f"{res['balance_slope']:.3f} (1 if it holds)",
        verdict,
        "statistical: DSMC scan in gamma",
        "Eq. (bal) holds with the measured V and v0, but v0 is not constant in the "
        f"accessible range. With sigma - d - 2 = {eps:.3f} the tail's share of the energy, "
        "about (1 - (V/v0)^-(sigma-d-2))/(sigma-d-2) in units of v0^2, is still growing: "
        "the factor (V/v0)^-(sigma-d-2) falls below 0.1 only at "
        f"V/v0 = 10^(1/(sigma-d-2)) = {10 ** (1 / eps):.1e}. So v0 falls with gamma and V "
        "grows more slowly than gamma^(-1/(sigma-d-lam)); the asymptotic statement holds "
        "only beyond that range."
        if verdict.status == "qualified"
        else f"{verdict.reason or 'The exponents agree with the theory'}.",
    )


def scales_2d_claim(path: Path = VALIDATION) -> Claim:
    """The claim ``sim-scales-2d-hard-spheres`` from the validation evidence at ``path``.

    Examples
    --------
    >>> scales_2d_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    statement = (
        "sigma > d + 2: v0 ~ 1 is set by the initial conditions and "
        "V ~ gamma^(-1/(sigma-d-lam)); d = 2, lam = 1, gamma = 1e-2 gives V ~ 50."
    )

    def build(ev: Evidence) -> Claim:
        res = ev.scenes.get("scaling-gamma-2d-hard-spheres")
        if not res:
            return Claim(
                "sim-scales-2d-hard-spheres", "VI", statement, None, "no scan",
                evidence_status(False, "no scan in the evidence"), "statistical", "",
            )  # fmt: skip
        return _scales_2d_claim(res, statement)

    return evidence_claim(
        "sim-scales-2d-hard-spheres",
        "VI",
        statement,
        ["scaling-gamma-2d-hard-spheres"],
        build,
        path,
    )


claim("sim-scales-2d-hard-spheres", "VI")(scales_2d_claim)


_CONVERGENCE_STATEMENT = (
    "The driven nonlinear gas's tail exponent converges to sigma of Eq. (main) as V/v0 grows "
    "(the approach measured over gamma scans and extrapolated to V/v0 -> oo)."
)


def _scan_row(s) -> str:
    """One scan's evidence: its range, the extrapolation, the ensembles and the thermal cascade."""
    pts = sorted(s.points, key=lambda p: p.V_over_v0)
    span = (
        f"local sigma {pts[0].sigma_local:.4f} at V/v0 = {pts[0].V_over_v0:.3g} to "
        f"{pts[-1].sigma_local:.4f} +- {pts[-1].sem:.4f} at {pts[-1].V_over_v0:.3g}; "
        if pts
        else ""
    )
    err = "unknown" if s.err is None else f"{s.err:.4f}"
    dev = "" if s.err is None else f" ({(s.extrapolated - s.sigma_theory) / s.err:+.1f} err)"
    row = (
        f"{s.name} (d = {s.d}, lam = {s.lam:g}, r = {s.r:g}): {span}extrapolated "
        f"{s.extrapolated:.4f} +- {err} vs {s.sigma_theory:.4f}{dev}"
    )
    if s.ensemble_p is not None:
        row += f"; two ensembles: p = {s.ensemble_p:.2g}, max |z| = {s.ensemble_max_z:.1f}"
    if s.ensemble_extrapolation_z is not None:
        row += f", their extrapolations {s.ensemble_extrapolation_z:+.1f} errors apart"
    if s.gas_minus_thermal is not None:
        chi2, dof = s.thermal_chi2_dof
        row += (
            f"; gas - thermal-target cascade {s.gas_minus_thermal:+.4f} +- "
            f"{s.gas_minus_thermal_err:.4f} (chi2 {chi2:.1f}/{dof})"
        )
    return row


def _estimator_check(s) -> Verdict:
    """The estimator on the linear theory at the scan's largest long range (issue 28)."""
    if not s.long_range:
        return estimator_status(None, None, 0.0)
    x, value, sem = max(s.long_range)
    return estimator_status(value - s.sigma_theory, sem, x)


def _scan_verdicts(s, value: float, err: float | None, *, extrapolation: bool) -> list[Verdict]:
    """A scan's value against Eq. (main), with the ensembles', form's and estimator's checks.

    The checks apply where the file has them; a rejected form or estimator leaves the
    scan qualified (no measurement, so no disagreement either).
    """
    subject = "the extrapolation" if extrapolation else "it"
    if s.ensemble_p is None and s.gas_minus_thermal is None:  # a file of single runs
        return [convergence_status(value, err, s.sigma_theory, subject)]
    checks = [ensembles_status(s.ensemble_p)]
    if extrapolation:
        checks.append(extrapolations_status(s.ensemble_extrapolation_z))
    blocking = [_estimator_check(s)]
    if extrapolation and s.fit_chi2_dof is not None:
        blocking.append(fit_form_status(*s.fit_chi2_dof))
    if any(c.status != "agrees" for c in blocking):  # no measurement: no disagreement either
        return [*checks, *blocking]
    return [convergence_status(value, err, s.sigma_theory, subject), *checks, *blocking]


def convergence_claim(path: Path = CONVERGENCE) -> Claim:
    """The claim ``sim-gas-convergence`` from the convergence file at ``path``.

    Per scene: agrees if the extrapolated exponent is within 2 errors of the
    theory, disagrees beyond 3 (any scene), qualified otherwise, and at most
    qualified when the scan's two independent ensembles disagree (their errors are
    then not confirmed); capped by the file's provenance.

    Examples
    --------
    >>> convergence_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    loaded = load_convergence(path)
    if loaded is None or not loaded[0]:
        return Claim(
            "sim-gas-convergence", "VI", _CONVERGENCE_STATEMENT, None,
            "no convergence evidence", missing_file(path), "statistical",
            "The driven-gas convergence study has not been stored (cascade_theory/data/"
            "convergence.json).",
        )  # fmt: skip
    scenes, provenance = loaded
    rows, verdicts = [], []
    for s in scenes:
        v = combine(_scan_verdicts(s, s.extrapolated, s.err, extrapolation=True))
        verdicts.append(v._replace(reason=f"{s.name}: {v.reason}" if v.reason else ""))
        rows.append(_scan_row(s))
    verdict = combine(verdicts)
    reasons = [v.reason for v in verdicts if v.reason]
    c = Claim(
        "sim-gas-convergence",
        "VI",
        _CONVERGENCE_STATEMENT,
        None,
        "; ".join(rows),
        verdict,
        "statistical: "
        + "; ".join(sorted({s.method for s in scenes}))
        + " (method, figure and the gas against the thermal-target cascade: "
        "docs/convergence.md)",
        ("; ".join(reasons) + ".") if reasons else "Every extrapolation is within 2 errors.",
    )
    return capped(c, provenance_status(stale_reasons(provenance)))


claim("sim-gas-convergence", "VI")(convergence_claim)
