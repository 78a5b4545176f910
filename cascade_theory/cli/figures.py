"""``plot`` and ``explore``: the figures, and the interactive bounds explorer."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..core.params import ParameterError
from .common import LAM_HELP, UsageError, figure_path, items, params

__all__ = ["args_explore", "args_plot", "cmd_explore", "cmd_plot"]

_SIMULATION_FIGURE = "the figure of a simulation result (--result DIR/result.json)"


def args_plot(p: argparse.ArgumentParser) -> None:
    """The options of ``plot``."""
    p.add_argument("name", nargs="?", help="the figure (see --list)")
    p.add_argument("--out", default=None, help="file (.png, .pdf or .svg); default NAME.png")
    p.add_argument("--list", action="store_true", help="list the figures")
    p.add_argument("--d", default=None, help="sigma-vs-r: comma-separated dimensions (default 3,2)")
    p.add_argument(
        "--lam", default=None, help="sigma-vs-r: comma-separated lam (default 1,0); " + LAM_HELP
    )
    p.add_argument(
        "--result",
        default=None,
        help="simulation: the result.json written by simulate --out",
    )


def cmd_plot(args: argparse.Namespace) -> int:
    """``plot``: draw a figure (``--list`` names them)."""
    from ..outputs.plots import FIGURES

    if not args.name and not args.list and (args.out or args.d or args.lam or args.result):
        raise UsageError(
            "cascade-theory: error: plot needs a figure name before its options "
            "(cascade-theory plot --list shows them)"
        )
    if args.list or not args.name:
        for name, (_, what) in FIGURES.items():
            print(f"{name:14s} {what}")
        print(f"{'simulation':14s} {_SIMULATION_FIGURE}")
        return 0
    if args.name != "simulation" and args.name not in FIGURES:
        raise ParameterError("figure", args.name, "one of " + ", ".join([*FIGURES, "simulation"]))
    _plot_options_apply(args)
    out = figure_path(args.out or f"{args.name}.png", "out")
    if args.name == "simulation":
        for path in _plot_simulation(args.result, out):
            print(path)
        return 0
    kwargs = {}
    if args.d is not None:
        kwargs["ds"] = items(args.d)
    if args.lam is not None:
        kwargs["lams"] = items(args.lam)
    print(FIGURES[args.name][0](out, **kwargs))
    return 0


def _plot_options_apply(args: argparse.Namespace) -> None:
    """Refuse options that the chosen figure does not take (before any work)."""
    if args.name != "sigma-vs-r" and (args.d is not None or args.lam is not None):
        raise UsageError(
            f"cascade-theory: error: --d and --lam apply to sigma-vs-r, not {args.name}"
        )
    if args.name == "simulation" and args.result is None:
        raise UsageError("cascade-theory: error: plot simulation needs --result DIR/result.json")
    if args.name != "simulation" and args.result is not None:
        raise UsageError(f"cascade-theory: error: --result applies to simulation, not {args.name}")
    for d in items(args.d) if args.d is not None else ["3"]:
        for lam in items(args.lam) if args.lam is not None else ["1"]:
            params({"d": d, "lam": lam}, d, lam, 0)  # every curve checked before drawing


def _plot_simulation(result_path: str, out: Path) -> list[Path]:
    """Redraw a saved simulation result in the format of ``out``."""
    import json

    from ..sim.report import plot_result

    try:
        data = json.loads(Path(result_path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise UsageError(
            f"cascade-theory: error: cannot read --result {result_path}: {reason}"
        ) from None
    if not isinstance(data, dict) or "scene" not in data:
        raise ParameterError("result", result_path, "a result.json written by simulate --out")
    if data.get("engine") == "hcs":  # drawn from the result dict in outputs/
        from ..outputs.plots import plot_hcs

        return [plot_hcs(data, out)]
    return plot_result(data, out)


def args_explore(p: argparse.ArgumentParser) -> None:
    """The options of ``explore``."""
    p.add_argument(
        "--d",
        default=None,
        help="initial d (1 to 10, default 3); with --html: the page's d (default 1,2,3)",
    )
    p.add_argument("--lam", default="1", help="initial lam (0 to 1); " + LAM_HELP)
    p.add_argument("--r", default="0.5", help="initial r (0 to 0.999)")
    p.add_argument("--save", default=None, help="render headless to this file (png, pdf, svg)")
    p.add_argument(
        "--html",
        default=None,
        help="write the explorer as one self-contained HTML page (needs the [web] extra)",
    )
    p.add_argument("--workers", default=None, help="with --html: processes for the nodes")
    p.add_argument(
        "--mixture",
        action="store_true",
        help="the model view: sigma of a binary mixture against mass ratio and composition",
    )
    p.add_argument("--mass-ratio", default="10", help="with --mixture: initial m2/m1 (0.01 to 100)")
    p.add_argument("--x1", default="0.5", help="with --mixture: initial fraction x1 (0.01 to 0.99)")


def _has_display() -> bool:
    """Whether a window can open: a display server (on Linux) and an interactive backend."""
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        return False
    import matplotlib
    from matplotlib import rcsetup

    backend = matplotlib.get_backend().lower()
    return backend not in {b.lower() for b in rcsetup.non_interactive_bk}


def cmd_explore(args: argparse.Namespace) -> int:
    """``explore``: open the explorer window, or ``--save`` it to a file."""
    from ..outputs.explore import Explorer, MixtureExplorer

    if args.html is not None:
        return _explore_html(args)
    save = figure_path(args.save, "save") if args.save else None
    if save is None and not _has_display():
        raise UsageError(
            "cascade-theory: error: no display to open the explorer window; "
            "render it to a file with --save FILE (.png, .pdf or .svg)"
        )
    if args.mixture:
        explorer = MixtureExplorer(
            args.d or 3, args.lam, args.r, mass_ratio=args.mass_ratio, x1=args.x1,
            interactive=save is None,
        )  # fmt: skip
    else:
        explorer = Explorer(args.d or 3, args.lam, args.r, interactive=save is None)
    if save is not None:
        print(explorer.save(save))
    else:  # pragma: no cover - needs a display
        explorer.show()
    return 0


def _explore_html(args: argparse.Namespace) -> int:
    """``explore --html FILE``: the self-contained page (exit 2 without the [web] extra)."""
    from ..outputs.explore_html import WEB_EXTRA, explore_html
    from .common import out_path, workers_arg

    if args.save is not None or args.mixture:
        raise UsageError("cascade-theory: error: --html does not combine with --save or --mixture")
    if not args.html.endswith((".html", ".htm")):
        raise ParameterError("html", args.html, "a file ending in .html or .htm")
    try:
        import bokeh  # noqa: F401
    except ModuleNotFoundError:
        raise UsageError(f"cascade-theory: error: {WEB_EXTRA}") from None
    out = out_path(args.html, "html")
    ds = items(args.d) if args.d is not None else ["1", "2", "3"]
    print(explore_html(out, ds, lam=args.lam, r=args.r, workers=workers_arg(args.workers)))
    return 0
