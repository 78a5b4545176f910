"""Terminal text: pure functions that render results as the lines the command line prints.

Each takes what a computation returned (a bench row, a proof, a simulation
result, a scene) and returns strings; nothing here computes.  The command line
(:mod:`cascade_theory.cli`) prints them and formats no number itself.

Examples
--------
>>> over_budget("sigma at 30 digits", 120.0, 10.0, ["--digits 15 (~3 s)"])
'sigma at 30 digits is predicted to take 2 min, over --max-seconds 10; cheaper: --digits 15 (~3 s)'
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

__all__ = [
    "BENCH_SIGMA_HEADER",
    "bench_cost_cells",
    "bench_mixture_cells",
    "bench_phi_cells",
    "bench_sigma_cells",
    "bench_sim_line",
    "bench_worst_cost_line",
    "ensemble_summary",
    "hcs_lines",
    "over_budget",
    "predicted_line",
    "proof_cells",
    "proofs_line",
    "rounded_seconds",
    "scene_lines",
    "sim_summary",
]


# ------------------------------------------------------------------ budget ----
def over_budget(what: str, predicted: float, limit: float, cheaper: Sequence[str]) -> str:
    """The refusal of a prediction over ``--max-seconds``, with the cheaper options."""
    from ..cost.prediction import format_seconds

    options = "; ".join(c for c in cheaper if c) or "none predicted within the limit"
    return (
        f"{what} is predicted to take {format_seconds(predicted)}, "
        f"over --max-seconds {limit:g}; cheaper: {options}"
    )


def rounded_seconds(seconds: float) -> str:
    """``~N s``: a duration to the second (the time of a scene, of the quick validation).

    Examples
    --------
    >>> rounded_seconds(41.6)
    '~42 s'
    """
    return f"~{seconds:.0f} s"


def predicted_line(predicted: float) -> str:
    """The announcement of a long prediction on a terminal.

    Examples
    --------
    >>> predicted_line(75)
    'cascade-theory: predicted 1.2 min'
    """
    from ..cost.prediction import format_seconds

    return f"cascade-theory: predicted {format_seconds(predicted)}"


# ------------------------------------------------------------------- bench ----
BENCH_SIGMA_HEADER = (
    "digits",
    "sigma (s)",
    "eval (s)",
    "sigma/eval",
    "enclosure (s)",
    "enc/sigma",
    "findroot/sigma",
)


def bench_sigma_cells(r) -> tuple:
    """A ``SigmaTiming`` row's cells, in the order of :data:`BENCH_SIGMA_HEADER`."""
    fr = "" if r.findroot_over_sigma is None else f"{r.findroot_over_sigma:.1f}"
    return (
        r.digits,
        f"{r.seconds:.3g}",
        f"{r.eval_seconds:.3g}",
        f"{r.sigma_over_eval:.2f}",
        f"{r.enclosure_seconds:.3g}",
        f"{r.enclosure_over_sigma:.2f}",
        fr,
    )


def bench_sim_line(r) -> str:
    """A ``GasRate`` or ``SimError`` row as one line."""
    if hasattr(r, "collisions_per_second"):
        return (
            f"{r.system}: {r.collisions_per_second:.3g} collisions/s "
            f"(acceptance {r.acceptance:.2f}); plain acceptance-rejection "
            f"{r.plain_collisions_per_second:.3g}/s (acceptance "
            f"{r.plain_acceptance:.3g}); ratio {r.ratio_to_plain:.1f}"
        )
    return (
        f"sigma error, {r.engine}: work {r.work:g}, {r.seconds:.2f} s, "
        f"95% half-width {r.half_width:.3g}, |error| {r.error:.3g}"
    )


def bench_phi_cells(r) -> tuple:
    """A ``PhiTiming`` or ``PhiVsX`` row's cells."""
    where = r.x if r.x is not None else getattr(r, "n", "")
    dps = "" if r.working_dps is None else r.working_dps
    depth = "" if r.depth is None else f"{r.depth:.0f}"
    return (r.quantity, where, r.lam, r.digits, f"{r.seconds:.3g}", dps, depth)


def bench_mixture_cells(r) -> tuple:
    """A ``MixtureTiming`` row's cells."""
    return (r.model, r.digits, f"{r.seconds:.3g}", f"{r.paper_seconds:.3g}", f"{r.ratio:.2f}")


def bench_cost_cells(r) -> tuple:
    """A ``CostCheck`` row's cells."""
    return (
        r.kind, r.where, r.digits or "", f"{r.predicted:.3g}", f"{r.seconds:.3g}",
        f"{r.ratio:.2f}",
    )  # fmt: skip


def bench_worst_cost_line(checks: Sequence, w) -> str:
    """The count within a factor of 2 and the worst row ``w`` (predicted/measured) of bench cost."""
    inside = sum(r.within_factor_2 for r in checks)
    return (
        f"cost model: {inside} of {len(checks)} rows within a factor of 2; worst "
        f"predicted/measured {w.ratio:.2f} ({w.kind}, {w.where}, {w.digits or '-'} digits)"
    )


# ------------------------------------------------------------------ proofs ----
def proof_cells(r) -> tuple[str, str, str, str, str]:
    """A proof's ``(id, section, status, time (s), shown)``."""
    return (r.id, r.section, r.status, f"{r.seconds:.2f}", r.shown)


def proofs_line(results: Sequence, failed: int, total: float) -> str:
    """The suite's last line: how many were established and in what time."""
    return f"{len(results) - failed} of {len(results)} established in {total:.1f} s"


# ------------------------------------------------------------- simulations ----
_SUMMARY_KEYS = (
    "collisions",
    "events",
    "lines",
    "acceptance",
    "collisions_per_second",
    "wall_seconds",
    "v0",
    "V",
    "energy_ledger_error",
)


def _interval(value: float, ci) -> str:
    lo, hi = ci
    return f"{value:.5g}  95% CI [{lo:.5g}, {hi:.5g}]"


def hcs_lines(result: Mapping) -> list[str]:
    """An ``hcs`` result's a2, Haff law and tail fits, as the lines ``simulate`` prints.

    Examples
    --------
    >>> hcs_lines({"a2": 0.2082, "a2_ci": [0.2054, 0.2109], "a2_exact": 0.2069,
    ...            "haff": {"law": "T = T_a exp(-zeta (t - t_a))", "zeta": 0.12497,
    ...                     "zeta_ci": [0.1249, 0.1250], "span_decades_T": 8.68,
    ...                     "max_abs_ln_residual": 0.0087}})[0]
    '  a2 = 0.2082  95% CI [0.2054, 0.2109]  exact 0.2069 (Maxwell molecules, Santos 2003)'
    """
    lines = []
    if "a2" in result:
        line = f"  a2 = {_interval(result['a2'], result['a2_ci'])}"
        if "a2_exact" in result:
            line += f"  exact {result['a2_exact']:.5g} (Maxwell molecules, Santos 2003)"
        if "a2_sonine_vne" in result:
            line += f"  first Sonine {result['a2_sonine_vne']:.5g} (van Noije-Ernst)"
        if "a2_sonine_b" in result:
            line += f", {result['a2_sonine_b']:.5g} (Sonine method B)"
        lines.append(line)
    haff = result.get("haff")
    if haff:
        lines.append(f"  Haff law: {haff['law']}")
        if "m" in haff:
            lines.append(
                f"    exponent m = {_interval(haff['m'], haff['m_ci'])}  theory 2/lam = "
                f"{haff['m_theory']:.5g}  (t0 = {haff['t0']:.4g}, zeta = {haff['zeta']:.5g})"
            )
        else:
            lines.append(f"    cooling rate zeta = {_interval(haff['zeta'], haff['zeta_ci'])}")
        lines.append(
            f"    over {haff['span_decades_T']:.3g} decades of T, max |ln residual| "
            f"{haff['max_abs_ln_residual']:.3g}"
        )
    tail = result.get("tail")
    if tail:
        reach = ""
        if "c_max" in tail:
            reach = f" (data to c = {tail['c_max']:.4g}, {tail['decades']:.3g} decades of F)"
        lines.append(f"  tail: fits of F(c) ~ exp(-A c^b) from c_from{reach}")
        for w in tail.get("windows", []):
            if "b" not in w:
                lines.append(f"    c >= {w['c_from']:g}: no fit")
                continue
            b = _interval(w["b"], w["b_ci"]) if "b_ci" in w else f"{w['b']:.5g}"
            lines.append(
                f"    c = {w['c_from']:g} .. {w['c_to']:.4g}: b = {b}, A = {w['A']:.4g}  "
                f"(Eq. (psi): b_psi = lam = {w['b_psi']:g})"
            )
    for key, why in (result.get("reasons") or {}).items():
        lines.append(f"  {key}: {why}")
    return lines


def sim_summary(result: Mapping) -> str:
    """A simulation result (its JSON record) as the lines ``simulate`` prints.

    An ``hcs`` result adds :func:`hcs_lines`; a result with a verdict on the
    theory (a fitted tail exponent) prints it.
    """
    lines = [f"scene {result['scene']['scene']['name']} ({result['engine']})"]
    for key in _SUMMARY_KEYS:
        if key in result:
            value = result[key]
            lines.append(
                f"  {key}: {value:.6g}" if isinstance(value, float) else f"  {key}: {value}"
            )
    if "sigma_estimate" in result:
        lo, hi = result["sigma_ci"]
        theory = result.get("sigma_theory")  # absent for a model without one exponent
        lines.append(
            f"  sigma = {result['sigma_estimate']:.5f}  95% CI [{lo:.5f}, {hi:.5f}]  theory "
            f"{'none' if theory is None else f'{theory:.5f}'}  (fit window "
            f"{result['fit_window'][0]:.3g} .. {result['fit_window'][1]:.3g}, "
            f"{result['batches']} batches)"
        )
    asks_tail = result.get("scene", {}).get("observe", {}).get("tail_exponent")
    if "fit_error" in result:
        lines.append(f"  tail exponent: {result['fit_error']}")
    elif result.get("partial") and asks_tail and "sigma_estimate" not in result:
        lines.append("  tail exponent: none (interrupted before the tail could be fitted)")
    if "lorentzian" in result:
        lz = result["lorentzian"]
        lines.append(
            f"  Lorentzian: v0 = {lz['v0']:.4g}, KS = {lz['ks']:.4g} "
            f"(5% critical {lz['ks_critical_5pct']:.4g})"
        )
    if "verdict" in result:
        lines.append(f"  verdict: {result['verdict']}")
    if result.get("engine") == "hcs":
        lines.extend(hcs_lines(result))
    return "\n".join(lines)


def ensemble_summary(data: Mapping) -> str:
    """An ensemble's combined record as the lines ``simulate --replicas`` prints."""
    name = data["scene"]["scene"]["name"]
    lines = [f"scene {name} ({data['engine']}), {data['replicas']} replicas"]
    for row in data["per_replica"]:
        est = row["sigma_estimate"]
        lines.append(f"  seed {row['seed']}: sigma = {est:.5f}" if est is not None else
                     f"  seed {row['seed']}: no exponent")  # fmt: skip
    if "sigma_estimate" in data:
        lo, hi = data["sigma_ci"]
        lines.append(
            f"  combined sigma = {data['sigma_estimate']:.5f}  95% CI [{lo:.5f}, {hi:.5f}]  "
            f"theory {data['sigma_theory']:.5f}  (heterogeneity p = {data['heterogeneity_p']:.3g})"
        )
    for key, why in (data.get("reasons") or {}).items():
        lines.append(f"  {key}: {why}")
    return "\n".join(lines)


def scene_lines(name: str, s) -> list[str]:
    """A built-in scene as the lines ``scenes`` prints (name, engine, point, injection, time)."""
    inj = s.injection["kind"] if s.injection else "no injection"
    took = rounded_seconds(s.typical_seconds) if s.typical_seconds is not None else "time unknown"
    out = [f"{name:34s} {s.engine:8s} d={s.d} lam={s.lam:g} r={s.r:g}  {inj:12s} {took:>8s}"]
    if s.description:
        out.append(f"{'':34s} {s.description}")
    return out
