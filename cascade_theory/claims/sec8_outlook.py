"""Ledger entries for Sec. VIII (outlook): the cooling cut-off beyond one dimension.

The paper solves the cut-off scaling function only in 1D and writes: "Although
we analyzed only the one-dimensional case, we expect the same behavior in
higher-dimension".  :mod:`cascade_theory.cooling.cutoff_d` solves the d-dimensional
equation (derivation and error control in docs/cooling.md); these claims check
the statement point by point on its verified solutions for 2D and 3D hard
spheres (``lam = 1``, ``r = 0``): the V(t) law, the large-x form, the small-x form.
The freely cooling cascade (scenes ``cooling-cascade-{2d,3d}-*``) is the
simulation evidence: its recorded runs (:data:`COOLING_RUNS`, reproduced by
``tests/sim/test_cooling_cascade.py``) enter the V(t) claim and the shape of phi.

The homogeneous cooling state and the crossover to it rest on the gas DSMC of
:mod:`cascade_theory.sim.hcs` and :mod:`cascade_theory.sim.crossover`, stored in
``cascade_theory/data/hcs.json`` (:data:`HCS_EVIDENCE`): :func:`psi_claim` (the
claim of Eq. (psi), registered in Sec. II) and :func:`crossover_claim`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from .base import Claim, claim
from .evidence import PROVENANCE_KEY, Evidence, capped, missing_file
from .rules import combine, evidence_status, holds_status, qualified_if_status

__all__ = ["COOLING_RUNS", "HCS_EVIDENCE", "crossover_claim", "gas_switchoff_claim", "psi_claim"]

# The cooling-cascade scenes (200000 lines, seed 1, snapshots t = 200, 400, 600): (scene, d, lam,
# largest |ratio - phi_d| where 0.05 <= phi_d <= 0.95, the same against the 1D phi,
# relative error of the Haff slope a of V^-lam = a (t + t0) against 2^-lam <mu^(lam/2)>,
# largest |ln(ratio / phi_d)| where 1e-4 < phi_d < 0.05).
COOLING_RUNS = (
    ("cooling-cascade-2d-hard-spheres", 2, 1, 0.0063, 0.0123, 0.0019, 0.89),
    ("cooling-cascade-3d-hard-spheres", 3, 1, 0.0044, 0.017, -0.0037, 0.39),
    ("cooling-cascade-3d-lam-half", 3, 0.5, 0.0061, 0.0293, -0.0018, 0.71),
)
_COLLAPSE_TOL = 0.05  # issue 15: largest deviation of the collapse from phi_d
_HAFF_TOL = 0.01  # about two standard errors of the slope (V from the ratio's 1/2-crossing)


def _simulation_rows() -> str:
    return "; ".join(
        f"{name} (d = {d}, lam = {lam}): max |ratio - phi_d| = {dev}, against the 1D phi {dev1}, "
        f"Haff slope {100 * haff:+.2f}%"
        for name, d, lam, dev, dev1, haff, _ in COOLING_RUNS
    )


_CASES = ((2, 1, 0), (3, 1, 0))  # (d, lam, r): hard spheres, completely inelastic
_STATEMENT = (
    "Although we analyzed only the one-dimensional case, we expect the same behavior in "
    "higher-dimension"
)


def _measure():
    from ..cooling.cutoff_d import measure_asymptotics

    return {case: measure_asymptotics(case[1], case[0], case[2]) for case in _CASES}


@claim("cooling-higher-d-haff", "VIII")
def _haff() -> Claim:
    from ..cooling.cutoff_d import solve_cutoff_d
    from ..core.precision import VerificationError

    found, failures = [], []
    for d, lam, r in _CASES:
        try:
            sol = solve_cutoff_d(lam, d, r)  # verified: residual and a second resolution
            found.append(f"d = {d}: c = {sol.c:.6g}")
        except VerificationError as err:
            failures.append(f"d = {d}: {err}")
    haff_off = [name for name, *_, haff, _tail in COOLING_RUNS if abs(haff) > _HAFF_TOL]
    return Claim(
        "cooling-higher-d-haff",
        "VIII, Eq. (Vhaff)",
        f"{_STATEMENT}: the cut-off decays by Haff's law V'/V = -c V^lam.",
        None,
        "f = v^-sigma phi(v/V) closes Eq. (lbe) with V'/V = -c V^lam in every d; verified "
        "solutions (lam = 1, r = 0): "
        + "; ".join(found + failures)
        + ". Cooling cascade, V(t) from the collapse fitted by V^-lam = a (t + t0): "
        + _simulation_rows(),
        combine(
            [
                holds_status(not failures, "no verified solution: " + "; ".join(failures)),
                holds_status(
                    not haff_off, "the cooling cascade misses Haff's law: " + ", ".join(haff_off)
                ),
            ]
        ),
        "cutoff_d: Chebyshev collocation, residual at 20 points and a second resolution; "
        "the recorded cooling-cascade runs (tests/sim/test_cooling_cascade.py)",
        "The normalisation of V is lam c / <mu^(lam/2)> = 2^-lam (docs/cooling.md); "
        "in 1D, r = 0 it is the paper's c = 2^-lam / lam. The simulated cascade follows "
        "V^-lam = c lam (t + t0) with that c within 1% in d = 2, 3 (t0 absorbs the source).",
    )


@claim("cooling-higher-d-large-x", "VIII")
def _large_x() -> Claim:
    rows, leading_same, prefactor_new = [], True, True
    for (d, _lam, _r), a in _measure().items():
        # ln phi + (2x)^lam ~ a x^(lam(1-nu)) / (1 - nu) or a ln x: sub-leading iff nu > 0
        leading_same = leading_same and math.isfinite(a.nu_measured) and a.nu_measured > 0
        # the local rate at Y/2 within 2%; its extrapolation in 1/x (cutoff_d) within 1e-3
        extrapolated = a.tail_rate_extrapolated
        consistent = abs(a.tail_rate_measured - a.tail_rate) <= 0.02 * abs(a.tail_rate) and (
            math.isfinite(extrapolated) and abs(extrapolated - a.tail_rate) <= 1e-3 * a.tail_rate
        )
        prefactor_new = prefactor_new and consistent and abs(a.tail_rate_measured) > 0.1
        rows.append(
            f"d = {d}: phi ~ D x^a exp(-2x), a = {a.tail_rate_measured:.4f} measured at Y/2, "
            f"{extrapolated:.6f} extrapolated, {a.tail_rate:.6f} derived, "
            f"D = {a.tail_amplitude:.4f}"
        )
    rows_sim = _simulation_rows()
    collapses = all(
        dev <= _COLLAPSE_TOL and dev < dev1 for _, _, _, dev, dev1, _, _ in COOLING_RUNS
    )
    worst_tail = max(run[-1] for run in COOLING_RUNS)
    return Claim(
        "cooling-higher-d-large-x",
        "VIII, Sec. VII",
        f"{_STATEMENT}: phi(x) ~ a_1 exp(-2x) at large x (hard spheres), as in 1D.",
        None,
        "; ".join(rows) + " (1D: a = 0, a pure exponential). Cooling cascade: " + rows_sim,
        combine(
            [
                qualified_if_status(leading_same, prefactor_new),
                holds_status(
                    collapses, "the cooling cascade does not collapse onto phi_d: " + rows_sim
                ),
            ]
        ),
        "cutoff_d.measure_asymptotics against the derived grazing-impact prefactor; the "
        "recorded cooling-cascade runs (tests/sim/test_cooling_cascade.py)",
        "The leading exp(-C x^lam) survives in d > 1, but grazing impacts (beta -> 1) add a "
        "power-law prefactor x^a (for lam < 1 a stretched correction) that 1D does not have. "
        "Checked two ways (the derivation in docs/cooling.md and the numerical solution). "
        "The simulated cooling cascade collapses onto phi_d (deviation below 0.05 and below "
        "that from the 1D phi); its deep tail (phi < 0.05) is too noisy, and too near the "
        f"source, to see the prefactor (|ln(ratio/phi_d)| up to {worst_tail}).",
    )


@claim("cooling-higher-d-small-x", "VIII")
def _small_x() -> Claim:
    rows, lognormal = [], True
    for (d, _lam, _r), a in _measure().items():
        # 1D: 1 - phi ~ exp[-A ln^2(1/x)], local slope 2 A ln(1/x) with A = (2 ln 2)^-1
        slope_1d = 2 * math.log(1 / a.x_small) / (2 * math.log(2))
        lognormal = lognormal and abs(a.small_power_measured - slope_1d) < 0.05 * slope_1d
        rows.append(
            f"d = {d}: d ln(1 - phi)/d ln x = {a.small_power_measured:.4f} at x = "
            f"{a.x_small:.3g} (power law sigma - d + 1 + lam = {a.small_power:.4f}; the 1D "
            f"log-normal would give {slope_1d:.2f})"
        )
    return Claim(
        "cooling-higher-d-small-x",
        "VIII, Sec. VII",
        f"{_STATEMENT}: 1 - phi(x) ~ exp[-A (ln 1/x)^2] at small x, flat at the origin.",
        None,
        "; ".join(rows),
        holds_status(lognormal, "1 - phi is a power law of x in d > 1, not log-normal"),
        "cutoff_d.measure_asymptotics; the derived power from single grazing events",
        "In d > 1 one grazing collision can send a particle to alpha v with alpha as small as "
        "one likes, so 1 - phi ~ C x^(sigma - d + 1 + lam): phi is not flat to all orders at "
        "x = 0 as in 1D. Derivation and numerical solution agree; the cooling cascade does "
        "not reach this regime (its collapse is resolved only where 0.05 <= phi <= 0.95, "
        "1 - phi below its noise of a few 1e-3 is not measured).",
    )


# ------------------------------------------------ the homogeneous cooling state ----
HCS_EVIDENCE = Path(__file__).resolve().parent.parent / "data" / "hcs.json"
"""Evidence of the HCS and crossover claims (``python -m cascade_theory.sim.hcs --write``)."""
_HCS_SCENES = ("hcs-2d-hard-spheres", "hcs-3d-hard-spheres")
_CROSSOVER = "crossover-2d-hard-spheres"


def _hcs_evidence(path: Path) -> Evidence | None:
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        return Evidence(Path(path), dict(data["scenes"]), data.get(PROVENANCE_KEY))
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _hcs_claim(cid, section, statement, scenes, build, path) -> Claim:
    ev = _hcs_evidence(path)
    if ev is None or any(name not in ev.scenes for name in scenes):
        return Claim(
            cid, section, statement, None, f"{path.name}: absent or incomplete",
            missing_file(path), "statistical: gas DSMC (engine hcs)",
            "Run python -m cascade_theory.sim.hcs --write to produce the evidence.",
        )  # fmt: skip
    return capped(build(ev), ev.cap(scenes))


def _tail_rows(ev: Evidence) -> tuple[list[str], bool, bool]:
    rows, holds, covers = [], True, True
    for name in _HCS_SCENES:
        tail = ev.scenes[name]["tail"]
        inner, outer = tail["windows"][0], tail["windows"][-1]
        lam = outer["b_psi"]
        lo, hi = outer["b_ci"]
        ok = lo <= lam <= hi
        covers = covers and ok
        holds = holds and (ok or lam < outer["b"] < 2)  # pre-asymptotic: between psi and a Gaussian
        rows.append(
            f"{name}: b = {outer['b']:.3f} [{lo:.3f}, {hi:.3f}] for c in [{outer['c_from']:g}, "
            f"{outer['c_to']:.2f}], b = {inner['b']:.3f} [{inner['b_ci'][0]:.3f}, "
            f"{inner['b_ci'][1]:.3f}] from c = {inner['c_from']:g}, "
            f"{tail['decades']:.1f} decades of F"
        )
    return rows, holds, covers


def psi_claim(path: Path = HCS_EVIDENCE) -> Claim:
    """The claim ``psi-freely-cooling`` (Eq. (psi)) from the HCS evidence at ``path``.

    Examples
    --------
    >>> psi_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    statement = "Homogeneous cooling state: psi(z) ~ exp(-|z|^lam) as |z| -> oo, lam > 0."

    def build(ev: Evidence) -> Claim:
        rows, holds, covers = _tail_rows(ev)
        return Claim(
            "psi-freely-cooling",
            "II, Eq. (psi)",
            statement,
            None,
            "fit of ln F = ln C - A c^b to the scaled HCS distribution (hard spheres, lam = 1, "
            "r = 0): " + "; ".join(rows),
            qualified_if_status(holds, not covers),
            "statistical: gas DSMC from a Maxwellian in scaled velocity (cascade_theory/data/"
            "hcs.json), batch means over 10 time blocks, 95% intervals",
            "For hard spheres the tail of the scaled distribution is exponential, b = lam = 1, "
            "as Eq. (psi) says (and van Noije & Ernst 1998 derived); the window from c = 2 "
            "gives a slightly larger b, the pre-asymptotic bend towards the Gaussian core. "
            "Only lam = 1 is simulated; for Maxwell molecules (lam = 0, outside Eq. (psi)) "
            "the tail is not a stretched exponential (scene hcs-3d-maxwell).",
        )

    return _hcs_claim("psi-freely-cooling", "II, Eq. (psi)", statement, _HCS_SCENES, build, path)


def crossover_claim(path: Path = HCS_EVIDENCE) -> Claim:
    """The claim ``crossover-to-hcs`` (Sec. VIII) from the crossover evidence at ``path``.

    Examples
    --------
    >>> crossover_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    statement = (
        "After the cut-off velocity becomes comparable to the typical velocity, the velocity "
        "distribution presumably crosses over to the freely cooling solutions"
    )

    def build(ev: Evidence) -> Claim:
        res = ev.scenes[_CROSSOVER]
        ref, fin, first = res["reference"], res["final"], res["crossover"][0]
        leave, join = res.get("t_leave"), res.get("t_join")
        joined = join is not None and fin["ks"] < ref["ks_threshold"]
        ordered = leave is not None and joined and first["rho"] > 3 and leave <= join
        computed = (
            f"{_CROSSOVER}: at switch-off V_8/v_T is {first['rho']:.1f} times its HCS value; "
            f"it is within 2x of it after {_fmt(leave)} mean free times; the Kolmogorov distance "
            f"to an independent HCS run stays below the noise threshold "
            f"{ref['ks_threshold']:.4f} from {_fmt(join)} mean free times on (final "
            f"{fin['ks']:.4f}); a2 = {fin['a2']:.3f} at the end, {ref['a2']:.3f} in the HCS"
        )
        return Claim(
            "crossover-to-hcs",
            "VIII",
            statement,
            None,
            computed,
            qualified_if_status(joined, not ordered),
            "statistical: gas DSMC, lottery injection switched off, followed in scaled "
            "velocity (cascade_theory/data/hcs.json)",
            "It does cross over, and promptly: the cut-off form is left when V reaches about "
            "twice the HCS ratio to v_T, and the scaled distribution is indistinguishable from "
            "the HCS a few mean free times later; the power-law range (here one decade of V) "
            "is gone within about two mean free times of the bulk (docs/cooling.md, Crossover).",
        )

    return _hcs_claim("crossover-to-hcs", "VIII", statement, (_CROSSOVER,), build, path)


def _fmt(x) -> str:
    return "never" if x is None else f"{x:.3g}"


claim("crossover-to-hcs", "VIII")(crossover_claim)


# ---------------------------------------- the gas after the switch-off, onto phi_d ----
_SIGMAS = 3.0  # Haff slope: agreement within three jackknife errors


def _switchoff_verdicts(coll: dict) -> tuple[bool, bool, str]:
    """(holds, the contrasts are not rejected, text) of a switch-off collapse record."""
    theory, haff = coll["shapes"][coll["theory"]], coll["haff"]
    a, err, a_th = haff["a"], haff["a_error"], haff["a_theory"]
    holds = theory["max_deviation"] <= _COLLAPSE_TOL and abs(a - a_th) <= _SIGMAS * err
    rows, rejected = [], True
    for name, shape in coll["shapes"].items():
        if name == coll["theory"]:
            continue
        slope_off = abs(shape["haff_slope"] - a_th) > _SIGMAS * err
        off = shape["max_deviation"] > _COLLAPSE_TOL or (
            shape["lam"] == theory["lam"] and slope_off
        )
        rejected = rejected and off
        rows.append(
            f"{name}: max deviation {shape['max_deviation']:.4f}, Haff slope "
            f"{shape['haff_slope']:.4f}"
        )
    text = (
        f"{_CROSSOVER}, branched switch-offs: max |f/f_ss - {coll['theory']}(v/V)| = "
        f"{theory['max_deviation']:.4f} over the window at {len(theory['fits'])} times "
        f"(chi2/dof {theory['chi2_dof']:.2f}); V^-lam against t: slope {a:.4f} +- {err:.4f}, "
        f"predicted (N-1)/N 2^-lam <mu^(lam/2)> = {a_th:.4f}. Contrasts: " + "; ".join(rows)
    )
    return holds, not rejected, text


def gas_switchoff_claim(path: Path = HCS_EVIDENCE) -> Claim:
    """The claim ``gas-switchoff-collapse`` (Sec. VIII) from the crossover scene's ``switchoff``.

    Examples
    --------
    >>> gas_switchoff_claim(Path("/nonexistent.json")).status
    <Status.UNVERIFIABLE: 'unverifiable'>
    """
    cid = "gas-switchoff-collapse"
    statement = (
        f"{_STATEMENT}: after the switch-off the tail of the driven gas is "
        "f(v, t) = f_s(v) phi(v/V(t)) (Eq. (scaling)) with dV/dt = -c V^(1+lam) (Eq. (Vhaff))."
    )
    method = (
        "statistical: gas DSMC (2D hard spheres), 200 short switch-offs branched from one "
        "driven run, V fitted per time, delete-one-group jackknife (cascade_theory/data/hcs.json)"
    )

    def build(ev: Evidence) -> Claim:
        coll = ev.scenes[_CROSSOVER].get("switchoff", {}).get("collapse")
        if coll is None:
            verdict = evidence_status(False, f"no switch-off collapse in {path.name}")
            how = "Run python -m cascade_theory.sim.hcs --write to produce the evidence."
            return Claim(cid, "VIII", statement, None, "absent", verdict, method, how)
        holds, weak, text = _switchoff_verdicts(coll)
        return Claim(
            cid,
            "VIII, Eqs. (scaling), (Vhaff)",
            statement,
            None,
            text,
            qualified_if_status(holds, weak),
            method,
            "The 2D gas's tail collapses onto phi_2 within the acceptance 0.05, and V(t) follows "
            "Haff's law with the rate constant derived from the gas's pair rate (no fit). On one "
            "window the 1D shape phi_1 fits about as well once its own V is chosen; it is told "
            "apart by that V, whose Haff slope misses the derived one (docs/cooling.md, Sec. 7). "
            "A cut-off with lam = 1/2 misses the shape itself.",
        )

    return _hcs_claim(cid, "VIII", statement, (_CROSSOVER,), build, path)


claim("gas-switchoff-collapse", "VIII")(gas_switchoff_claim)
