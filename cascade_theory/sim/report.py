"""Simulation results on disk (``--out``) and the validation report (``validate``)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

__all__ = [
    "measure",
    "plot_bins",
    "plot_collapse",
    "plot_distribution",
    "plot_result",
    "plot_scaling",
    "render_markdown",
    "summary",
    "validate",
    "validation_scenes",
    "write_result",
]

_SECTIONS = ("sigma", "scaling", "cooling", "bins")


def _bins_snapshots(plt, result: dict):
    v = np.array(result["steady"]["v"])
    fs = np.array(result["steady"]["f"])
    widths = v * (10 ** (1 / 32) - 10 ** (-1 / 32))  # log grid, 16 per decade
    fig, ax = plt.subplots(figsize=(5.2, 4))
    ax.loglog(v, fs / widths, "-", color="k", label="steady state")
    for snap, marker in zip(result["snapshots"][::2], "osd", strict=False):
        ratio = np.array(snap["ratio"])
        ax.loglog(
            v[::2],
            (ratio * fs / widths)[::2],
            marker,
            ms=3,
            mfc="none",
            label=f"t = {snap['t']:.2f} after switch-off",
        )
    guide = (v > 1) & (v < 100)
    ax.loglog(
        v[guide],
        0.3 * (v[guide] / v[guide][0]) ** -3 * (fs / widths)[guide][0],
        "--",
        color="0.5",
        label="slope -3",
    )
    ax.set_ylim(1e-12, None)
    ax.set_xlabel("v")
    ax.set_ylabel("f(v, t)")
    ax.legend(frameon=False, fontsize=7)
    return fig


def _bins_collapse(plt, result: dict):
    from ..cooling.cutoff import phi

    fig, ax = plt.subplots(figsize=(5.2, 4))
    for snap in result["snapshots"]:
        if "V" in snap:
            x = np.array(snap["v"]) / snap["V"]
            keep = (x > 1e-2) & (x < 6)
            ax.semilogx(
                x[keep],
                np.array(snap["ratio"])[keep],
                "o",
                ms=3,
                mfc="none",
                label=f"t = {snap['t']:.2f}",
            )
    xs = np.logspace(-2, np.log10(6), 200)
    ax.semilogx(
        xs,
        [float(phi(float(x), 1, digits=8)) for x in xs],
        "-",
        color="k",
        label="phi(x), Eq. (phi-sol)",
    )
    ax.set_xlabel("x = v / V(t)")
    ax.set_ylabel("f(v, t) / f_s(v)")
    ax.legend(frameon=False, fontsize=7)
    return fig


def _bins_vt(plt, result: dict):
    fit = result["cutoff_fit"]
    t = np.array([s["t"] for s in result["snapshots"] if "V" in s])
    V = np.array([s["V"] for s in result["snapshots"] if "V" in s])
    fig, ax = plt.subplots(figsize=(5.2, 4))
    ax.loglog(t, V, "o", color="k", label="V(t) measured")
    tt = np.logspace(np.log10(t[0]), np.log10(t[-1]), 50)
    ax.loglog(
        tt,
        fit["V0"] * (1 + fit["a"] * tt) ** fit["b"],
        "-",
        color="C3",
        label=f"fit to Eq. (decaysoln): b = {fit['b']:.3f}",
    )
    ax.loglog(tt, V[0] * (tt / t[0]) ** -1, "--", color="0.5", label="slope -1")
    ax.set_xlabel("t after switch-off")
    ax.set_ylabel("V(t)")
    ax.legend(frameon=False, fontsize=8)
    return fig


def plot_bins(result: dict, folder: Path, suffix: str = ".png") -> list[Path]:
    """The paper's three cooling figures: snapshots, collapse, V(t) with the fit.

    Written to ``folder`` as ``NAME-snapshots``, ``NAME-collapse`` and ``NAME-vt``
    with the file type of ``suffix`` (``.png``, ``.pdf`` or ``.svg``).
    """
    from ..core.figure_io import pyplot, save

    plt = pyplot()
    name = result["scene"]["scene"]["name"]
    return [
        save(_bins_snapshots(plt, result), Path(folder) / f"{name}-snapshots{suffix}"),
        save(_bins_collapse(plt, result), Path(folder) / f"{name}-collapse{suffix}"),
        save(_bins_vt(plt, result), Path(folder) / f"{name}-vt{suffix}"),
    ]


def plot_collapse(result: dict, path: str | Path) -> Path:
    """n(v, t)/n_s(v) against v/V(t) for each snapshot, with the exact phi (Eq. (phig-sol))."""
    from ..cooling.cutoff import phi
    from ..core.figure_io import pyplot, save

    plt = pyplot()
    lam = result["scene"]["scene"]["lam"]
    fig, ax = plt.subplots(figsize=(5.2, 4))
    for snap, marker in zip(result["snapshots"], "osd^v", strict=False):
        if "V" not in snap:
            continue
        x = np.array(snap["v"]) / snap["V"]
        keep = (x > 1e-2) & (x < 20)
        ax.semilogx(
            x[keep],
            np.array(snap["ratio"])[keep],
            marker,
            ms=4,
            mfc="none",
            label=f"t = {snap['t']:g}",
        )
    xs = np.logspace(-2, np.log10(20), 200)
    ax.semilogx(
        xs,
        [float(phi(float(x), str(lam) if lam != 1 else 1, digits=8)) for x in xs],
        "-",
        color="k",
        label="phi(x), exact",
    )
    ax.set_xlabel("x = v / V(t)")
    ax.set_ylabel("f(v, t) / f_s(v)")
    ax.set_title(result["scene"]["scene"]["name"], fontsize=10)
    ax.legend(frameon=False, fontsize=8)
    return save(fig, Path(path))


def plot_scaling(result: dict, path: str | Path) -> Path:
    """V and v0 against gamma with the fitted and the Sec. VI exponents."""
    from ..core.figure_io import pyplot, save

    plt = pyplot()
    rows = result["scan"]
    g = np.array([r["rate"] for r in rows])
    fig, ax = plt.subplots(figsize=(5.2, 4))
    for q, color in (("V", "C3"), ("v0", "C0")):
        y = np.array([r[q] for r in rows])
        ax.loglog(g, y, "o", color=color, label=f"{q} (fit slope {result['exponent_fit'][q]:.3f})")
        th = result["exponent_theory"][q]
        ax.loglog(g, y[0] * (g / g[0]) ** th, "--", color=color, label=f"theory slope {th:.3f}")
    ax.set_xlabel("injection rate gamma")
    ax.set_ylabel("velocity scale")
    ax.set_title(result["scene"]["scene"]["name"], fontsize=10)
    ax.legend(frameon=False, fontsize=8)
    return save(fig, Path(path))


def _default(x):
    if isinstance(x, np.generic):
        return x.item()
    raise TypeError(type(x).__name__)


def plot_distribution(result: dict, path: str | Path) -> Path:
    """f(v) of a result in log-log with the theory slope ``v^-sigma`` through the fit window."""
    from ..core.figure_io import pyplot, save
    from .observe import density

    plt = pyplot()
    hist = result["histogram"]
    edges, counts = np.array(hist["edges"]), np.array(hist["counts"])
    d = result["scene"]["scene"]["d"]
    v, f = density(counts, edges, d)
    keep = counts > 0
    fig, ax = plt.subplots(figsize=(5.2, 4))
    ax.loglog(v[keep], f[keep], "o", ms=3, color="k", label="simulation")
    if "sigma_theory" in result and "fit_window" in result:
        lo, hi = result["fit_window"]
        mid = math.sqrt(lo * hi)
        k = np.argmin(np.abs(np.log(v[keep] / mid)))
        xs = np.array([lo, hi])
        ax.loglog(
            xs,
            f[keep][k] * (xs / v[keep][k]) ** (-result["sigma_theory"]),
            "-",
            color="C3",
            label=f"theory slope -{result['sigma_theory']:.4f}",
        )
        ax.axvspan(lo, hi, color="C0", alpha=0.08, lw=0)
    if "lorentzian" in result:
        v0 = result["lorentzian"]["v0"]
        # f(v) per unit v of |v| in 1D: the density of |v| is 2/(pi v0 (1 + (v/v0)^2)), over S_1 = 2
        ax.loglog(
            v,
            1 / (math.pi * v0 * (1 + (v / v0) ** 2)),
            "--",
            color="C2",
            label=f"Lorentzian, v0 = {v0:.3g}",
        )
    ax.set_xlabel("v")
    ax.set_ylabel("f(v)")
    ax.set_title(result["scene"]["scene"]["name"], fontsize=10)
    ax.legend(frameon=False, fontsize=8)
    return save(fig, Path(path))


def _figure_suffix(path: str | Path, name: str) -> str:
    """The file type of a figure path (one of :data:`~cascade_theory.outputs.plots.FORMATS`)."""
    from ..core.figure_io import FORMATS
    from ..core.params import ParameterError

    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise ParameterError(name, str(path), "a file ending in " + ", ".join(FORMATS))
    return suffix


def plot_result(result: dict, path: str | Path) -> list[Path]:
    """The figure of a simulation result, as the file type of ``path`` (png, pdf, svg).

    A result with a histogram gives f(v) (:func:`plot_distribution`), a gamma
    scan V and v0 against gamma (:func:`plot_scaling`), a bins run its three
    cooling figures (:func:`plot_bins`, named after ``path``'s stem) and a
    cooling cascade its collapse (:func:`plot_collapse`).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from cascade_theory.sim.run import simulate
    >>> from cascade_theory.sim.scene import scene_from_dict
    >>> res = simulate(scene_from_dict({"scene": {"engine": "cascade", "d": 3, "lines": 2000},
    ...                                 "observe": {"distribution": True}}))
    >>> [p.suffix for p in plot_result(res, pathlib.Path(tempfile.mkdtemp()) / "f.svg")]
    ['.svg']
    """
    path = Path(path)
    suffix = _figure_suffix(path, "path")
    if "histogram" in result:
        return [plot_distribution(result, path)]
    if "exponent_fit" in result:
        return [plot_scaling(result, path)]
    if "steady" in result and "cutoff_fit" in result:
        named = {**result, "scene": {**result["scene"], "scene": {"name": path.stem}}}
        return plot_bins(named, path.parent, suffix)
    if any("ratio" in snap for snap in result.get("snapshots", [])):
        return [plot_collapse(result, path)]
    from ..core.params import ParameterError

    held = "partial: " + result["partial_reason"] if result.get("partial") else "complete"
    raise ParameterError(
        "result",
        f"a {result.get('engine', '?')} result without figure data ({held})",
        "a result with a histogram (observe.distribution = true), a gamma scan with its "
        "exponent fit, or cooling snapshots",
    )


def write_result(
    result: dict, out_dir: str | Path, *, figure: str = "distribution.png"
) -> list[Path]:
    """``result.json``, ``histogram.csv`` and the f(v) figure ``figure`` in ``out_dir``.

    The figure's file type follows its name's suffix (``.png``, ``.pdf``, ``.svg``).

    Examples
    --------
    >>> import tempfile
    >>> from cascade_theory.sim.run import simulate
    >>> from cascade_theory.sim.scene import scene_from_dict
    >>> res = simulate(scene_from_dict({"scene": {"engine": "cascade", "d": 3, "lines": 2000},
    ...                                 "observe": {"distribution": True}}))
    >>> [p.name for p in write_result(res, tempfile.mkdtemp(), figure="f.svg")]
    ['result.json', 'histogram.csv', 'f.svg']
    """
    from ..core.atomic import write_atomic

    _figure_suffix(figure, "figure")  # refused before anything is written
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    text = json.dumps(result, indent=1, default=_default, allow_nan=False)  # strict JSON
    paths = [write_atomic(out / "result.json", text)]
    if "histogram" in result:
        edges, counts = result["histogram"]["edges"], result["histogram"]["counts"]
        rows = ["v_low,v_high,count"] + [
            f"{a!r},{b!r},{c!r}" for a, b, c in zip(edges[:-1], edges[1:], counts, strict=True)
        ]
        paths.append(write_atomic(out / "histogram.csv", "\n".join(rows) + "\n"))
        paths.append(plot_distribution(result, out / figure))
    return paths


def _section(scene) -> str:
    """Which part of the report a scene's result belongs to."""
    if scene.scan is not None:
        return "scaling"
    if scene.engine == "bins":
        return "bins"
    if scene.engine == "cascade" and scene.switch_off is not None:
        return "cooling"
    return "sigma"


def validation_scenes(quick: bool = False) -> dict[str, list[str]]:
    """The built-in scenes marked ``validate`` in their files, by report section.

    ``validate = "quick"`` scenes are in both the quick and the full run;
    ``validate = true`` scenes only in the full run.  Within a section the
    order is model, d, r, lam.

    Examples
    --------
    >>> validation_scenes(quick=True)["sigma"]
    ['cascade-3d-hard-spheres-quick', 'driven-2d-maxwell-quick']
    """
    from .scene import builtin_scenes, load_scene

    scenes = [load_scene(name) for name in builtin_scenes()]
    chosen = [s for s in scenes if s.validate == "quick" or (s.validate is True and not quick)]
    chosen.sort(key=lambda s: (s.engine != "cascade", s.engine, s.d, s.r, s.lam, s.name))
    return {sec: [s.name for s in chosen if _section(s) == sec] for sec in _SECTIONS}


def measure(quick: bool = False, progress=None) -> dict:
    """Run the validation scenes; returns ``{"quick", "sections": {section: [results]}}``.

    No file is written: :func:`render_markdown` and :func:`summary` turn the
    data into the report and the stored evidence.
    """
    from .run import simulate

    names = validation_scenes(quick)
    total = sum(len(v) for v in names.values())
    sections: dict[str, list] = {sec: [] for sec in _SECTIONS}
    done = 0
    for sec in _SECTIONS:
        for name in names[sec]:
            sections[sec].append(simulate(name))
            done += 1
            if progress:
                progress(done, total)
    return {"quick": quick, "sections": sections}


def _fmt(x, spec: str = ".4f") -> str:
    return "-" if x is None else format(x, spec)


def _covers(res: dict) -> str:
    if "theory_in_interval" not in res:
        return res.get("fit_error", "-")
    word = "yes" if res["theory_in_interval"] else "**no**"
    if res.get("sigma_window_systematic", 0.0) is None:
        word += " (systematic unknown: statistical interval)"
    return word


def _sigma_row(res: dict) -> str:
    sc = res["scene"]["scene"]
    th = res.get("sigma_theory")
    if "sigma_estimate" in res:
        lo, hi = res["sigma_ci"]
        est = f"{res['sigma_estimate']:.4f}"
        interval = f"[{lo:.4f}, {hi:.4f}]"
        rel_s = f"{100 * abs(res['sigma_estimate'] / th - 1):.2f}%"
    else:
        est = interval = rel_s = res.get("fit_error", "-")
    if "collisions" in res:
        work = f"{res['collisions']:.3g} collisions"
    else:
        work = f"{res['events']:.3g} events"
    return (
        f"| {sc['name']} | {res['engine']} | {sc['d']} | {float(sc['lam']):g} | "
        f"{float(sc['r']):g} | {est} | {interval} | {_fmt(th)} | {rel_s} | {_covers(res)} | "
        f"{work} | {res['wall_seconds']:.1f} |"
    )


_INTRO = (
    ". Intervals are 95%: batch means (independent line batches for the cascade, "
    "time blocks for the gas) plus the fit-window systematic (see "
    "`cascade_theory/sim/observe.py`); where the window is too short to split, the "
    "systematic is unknown and the row says so (the interval is then statistical only). "
    "Gas fit windows end at V/4 and start at the lower edge of smallest Kolmogorov-Smirnov "
    "distance from 4 v0 up (Clauset, Shalizi and Newman 2009); this rule replaced a fixed "
    "[4 v0, V/4] after that one missed the theory for 2D Maxwell molecules "
    "(docs/simulations.md). The scenes are those marked `validate` in their files."
)


def _sigma_lines(data: dict) -> list[str]:
    lines = [
        "# Validation: the reference simulations against the theory",
        "",
        "Generated by `cascade-theory validate" + (" --quick`" if data["quick"] else "`") + _INTRO,
        "",
        "| scene | model | d | lam | r | sigma (sim) | 95% interval | theory | rel. error | "
        "covers | work | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    return lines + [_sigma_row(res) for res in data["sections"]["sigma"]]


def _scaling_lines(results: list) -> list[str]:
    if not results:
        return []
    lines = [
        "",
        "## V and v0 against the injection rate (Sec. VI)",
        "",
        "| scene | exponent of V: fit | theory | exponent of v0: fit | theory | "
        "Eq. (bal) slope (1 if it holds) |",
        "|---|---|---|---|---|---|",
    ]
    notes = []
    for res in results:
        name = res["scene"]["scene"]["name"]
        fit, th = res["exponent_fit"], res["exponent_theory"]
        lines.append(
            f"| {name} | {fit['V']:.3f} | {th['V']:.3f} | {fit['v0']:.3f} | {th['v0']:.3f} "
            f"| {res['balance_slope']:.3f} |"
        )
        rows_txt = ", ".join(
            f"gamma = {r['rate']:g}: V = {r['V']:.3g}, v0 = {r['v0']:.3g}" for r in res["scan"]
        )
        notes += [
            f"{name}: {rows_txt} (wall {res['wall_seconds']:.0f} s).",
            "",
            f"![{name}](figures/validation/{name}.png)",
            "",
        ]
    return [
        *lines,
        "",
        *notes,
        "The theory exponents assume the asymptotic regime of Sec. VI; for sigma > d + 2 they "
        "assume v0 constant. With sigma - d - 2 = 0.149 (2D hard spheres) the tail keeps a "
        "sizeable share of the energy over any accessible V/v0, v0 falls with gamma, and V "
        "grows more slowly; the Eq. (bal) column tests the balance itself with the measured "
        "V and v0 (the slope of ln gamma against (lam + d - sigma) ln V + (sigma - d) ln v0).",
    ]


def _cooling_row(res: dict) -> str:
    fit = res["cutoff_fit"]
    tail = res.get("tail_rate")
    return (
        f"| {res['scene']['scene']['name']} | {float(res['scene']['scene']['lam']):g} | "
        f"{res['collapse_max_deviation']:.4f} | {fit['b']:.4f} ({fit['b_theory']:g}) | "
        f"{fit['A']:.3f} ({fit['A_theory']:g}) | "
        f"{_fmt(tail, '.3f')} ({res.get('tail_rate_theory', 0):.3f}) |"
    )


def _bins_row(res: dict) -> str:
    fit = res["cutoff_fit"]
    label = "bins, Monte Carlo" if res.get("method") == "monte-carlo" else "bins"
    return (
        f"| {res['scene']['scene']['name']} (nonlinear, {label}) | 1 | "
        f"{res['collapse_max_deviation']:.4f} | {fit['b']:.4f} +- {fit['b_err']:.4f} (-1) | "
        f"c = {fit['c']:.4f} +- {fit['c_err']:.4f} ({fit['c_theory']:g}) | "
        f"{res['tail_rate']:.3f} (2.000) |"
    )


def _agreement(res: dict) -> str:
    return (
        f"{res['scene']['scene']['name']}: the Monte Carlo steady state agrees with the "
        f"deterministic integrator on the same grid to {100 * res['steady_agreement']:.1f}% "
        f"over 1 < v < V_inj/4, V(t) to {100 * res['cutoff_agreement']:.1f}%; the "
        f"deterministic twin's collapse deviation is "
        f"{res['deterministic_collapse_max_deviation']:.4f}."
    )


def _cooling_lines(cooling: list, bins: list) -> list[str]:
    if not cooling and not bins:
        return []
    lines = [
        "",
        "## Freely cooling states: the collapse onto phi (Sec. VII)",
        "",
        "| scene | lam | collapse max deviation (0.05 <= phi <= 0.95) | V(t) = A t^b: "
        "b (theory) | A (theory) | tail rate (theory) |",
        "|---|---|---|---|---|---|",
        *[_cooling_row(res) for res in cooling],
        *[_bins_row(res) for res in bins],
        "",
        *[_agreement(res) for res in bins if "steady_agreement" in res],
        "",
    ]
    for res in cooling:
        name = res["scene"]["scene"]["name"]
        lines += [f"![{name}](figures/validation/{name}.png)", ""]
    for res in bins:
        name = res["scene"]["scene"]["name"]
        for kind in ("snapshots", "collapse", "vt"):
            lines += [f"![{name} {kind}](figures/validation/{name}-{kind}.png)", ""]
    lines.append(
        "V(t) is measured from each snapshot as the speed where the ratio crosses 1/2, "
        "divided by the x where phi = 1/2. The linear cascade has no v0, so V(t) = "
        "(c lam t)^(-1/lam) = 2 t^(-1/lam) with the paper's c = 2^-lam/lam holds with no "
        "fitted constant; the tail rate is the slope of -ln(ratio) against (v/V)^lam where "
        "the ratio is below 0.05 (theory 2^lam from phi ~ a_1 exp(-(2x)^lam))."
    )
    return lines


_FACT_KEYS = (
    "v0",
    "V",
    "acceptance",
    "collisions_per_second",
    "energy_ledger_error",
    "sigma_window_systematic",
    "fit_window",
)


def _detail_lines(res: dict) -> list[str]:
    name = res["scene"]["scene"]["name"]
    facts = []
    for key in _FACT_KEYS:
        if key in res:
            value = res[key]
            if value is None:
                value = "unknown"
            facts.append(f"{key} = {value:.4g}" if isinstance(value, float) else f"{key} = {value}")
    if "fit_ks_distance" in res:
        facts.append(
            f"lower edge {res['fit_window'][0] / res['v0']:.3g} v0, Kolmogorov-Smirnov "
            f"distance {res['fit_ks_distance']:.2g}"
        )
    if "lorentzian" in res:
        lz = res["lorentzian"]
        facts.append(
            f"Lorentzian v0 = {lz['v0']:.4g}, Kolmogorov-Smirnov distance "
            f"{lz['ks']:.4f} (5% critical value {lz['ks_critical_5pct']:.4f})"
        )
    if "verdict" in res:
        facts.append(res["verdict"])
    lines = [f"### {name}", "", "; ".join(facts) + ".", ""]
    if "histogram" in res:
        lines += [f"![{name}](figures/validation/{name}.png)", ""]
    return lines


def render_markdown(data: dict) -> str:
    """The validation report (Markdown) from :func:`measure`'s data; pure (writes nothing).

    Examples
    --------
    >>> text = render_markdown({"quick": True, "sections": {s: [] for s in _SECTIONS}})
    >>> text.splitlines()[0]
    '# Validation: the reference simulations against the theory'
    """
    sec = data["sections"]
    lines = _sigma_lines(data)
    lines += _scaling_lines(sec["scaling"])
    lines += _cooling_lines(sec["cooling"], sec["bins"])
    lines += _convergence_lines(data.get("convergence"))
    lines += ["", "## Details", ""]
    for res in sec["sigma"]:
        lines += _detail_lines(res)
    return "\n".join(lines) + "\n"


def _convergence_lines(conv: dict | None) -> list[str]:
    """The driven gas's approach to Eq. (main) (``data/convergence.json``), if present."""
    if not conv:
        return []
    lines = [
        "",
        "## The driven gas's approach to Eq. (main)",
        "",
        "Local exponent against `x = V/v0` along gamma scans, extrapolated to `x -> oo` by "
        "the derived form `sigma_inf + a x^-w` (or, in a file without it, `sigma_inf + "
        "a / ln x`); the ensembles, the thermal-target cascade and the checks that decide "
        "whether an extrapolation is a measurement: [convergence.md](convergence.md); data: "
        "`cascade_theory/data/convergence.json`, "
        f"made {conv.get('_provenance', {}).get('created', 'at an unknown date')}).",
        "",
        "| scan | V/v0 | extrapolated | Eq. (main) | (extrapolated - theory)/err | chi2/dof |",
        "|---|---|---|---|---|---|",
    ]
    for name, sc in sorted(conv.get("scenes", {}).items()):
        ex, fit = sc["extrapolated"], sc.get("fit_theory", sc.get("fit_log", {}))
        xs = [pt["V_over_v0"] for pt in sc["points"]]
        pull = (ex["sigma"] - sc["sigma_theory"]) / ex["err"]
        lines.append(
            f"| {name} | {min(xs):.0f} to {max(xs):.0f} | {ex['sigma']:.4f} +- {ex['err']:.4f} "
            f"| {sc['sigma_theory']:.4f} | {pull:+.1f} | {fit.get('chi2', float('nan')):.1f}/"
            f"{fit.get('dof', '?')} |"
        )
    return [*lines, "", "![convergence](figures/convergence.png)"]


_BULKY = ("histogram", "snapshots", "per_batch", "energy_series", "steady")


def summary(data: dict, *, created: str | None = None) -> dict:
    """The stored evidence: each result without its bulky arrays, plus ``"_provenance"``."""
    from .provenance import current_provenance

    out = {}
    for sec in _SECTIONS:
        for res in data["sections"][sec]:
            keep = {k: v for k, v in res.items() if k not in _BULKY}
            out[res["scene"]["scene"]["name"]] = keep
    out["_provenance"] = current_provenance(sorted(out), created=created)
    return out


def _figures(data: dict, folder: Path) -> None:
    sec = data["sections"]
    for res in sec["sigma"]:
        if "histogram" in res:
            plot_distribution(res, folder / f"{res['scene']['scene']['name']}.png")
    for res in sec["scaling"]:
        plot_scaling(res, folder / f"{res['scene']['scene']['name']}.png")
    for res in sec["cooling"]:
        plot_collapse(res, folder / f"{res['scene']['scene']['name']}.png")
    for res in sec["bins"]:
        plot_bins(res, folder)


def validate(out_dir: str | Path = "docs", *, quick: bool = False, progress=None) -> Path:
    """Run the validation scenes; write ``validation.md``, its figures and the evidence JSON.

    The full run stores the evidence in the package
    (``cascade_theory/data/validation.json``, read by the ledger, so installed
    copies have it too); ``quick`` writes ``validation-quick.json`` next to the
    report.  Returns the report's path.
    """
    from ..core.atomic import write_atomic

    out = Path(out_dir)
    figures = out / "figures" / "validation"
    figures.mkdir(parents=True, exist_ok=True)
    data = measure(quick, progress)
    conv = Path(__file__).resolve().parent.parent / "data" / "convergence.json"
    if conv.is_file():  # measured apart (sim.convergence, docs/convergence.md), reported here
        data["convergence"] = json.loads(conv.read_text(encoding="utf-8"))
    _figures(data, figures)
    stem = "validation-quick" if quick else "validation"
    package_data = Path(__file__).resolve().parent.parent / "data" / "validation.json"
    target = out / f"{stem}.json" if quick else package_data
    text = json.dumps(summary(data), indent=1, sort_keys=True, default=_default, allow_nan=False)
    text += "\n"
    write_atomic(target, text)
    return write_atomic(out / f"{stem}.md", render_markdown(data))
