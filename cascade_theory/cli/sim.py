"""``simulate``, ``scenes`` and ``validate``: run a scene, list the built-in ones, validate.

A run is a :class:`~cascade_theory.sim.run.Result`; the command prints its
``as_record()`` (``--json``) or its summary
(:func:`~cascade_theory.outputs.terminal.sim_summary`).
"""

from __future__ import annotations

import argparse
import sys

from ..core.atomic import strict_json
from ..core.params import ParameterError
from . import common
from .common import UsageError, add_max_seconds, budget, int_arg, max_seconds, out_path

__all__ = [
    "args_simulate",
    "args_validate",
    "cmd_scenes",
    "cmd_simulate",
    "cmd_validate",
]


def args_simulate(p: argparse.ArgumentParser) -> None:
    """The options of ``simulate``."""
    p.add_argument("scene", help="path or built-in name (see: cascade-theory scenes)")
    p.add_argument("--json", action="store_true", help="print JSON (strict: no NaN)")
    p.add_argument(
        "--out", default=None, help="folder for result.json, histogram.csv and the figure"
    )
    p.add_argument(
        "--figure",
        default="distribution.png",
        help="file name of the figure in --out; its type follows the suffix (.png, .pdf, .svg)",
    )
    p.add_argument(
        "--replicas",
        default=None,
        help="run N independent replicas (seeds derived from the scene's seed) and combine "
        "them into one interval (--out: ensemble.json)",
    )
    p.add_argument(
        "--workers", default=None, help="processes for --replicas (default: one per core)"
    )
    add_max_seconds(p)


def cmd_simulate(args: argparse.Namespace) -> int:
    """``simulate``: one run (130 when interrupted: its partial result is printed)."""
    from ..outputs.terminal import sim_summary
    from ..sim.run import result_record, simulate
    from ..sim.scene import load_scene

    scene = load_scene(args.scene)  # validated before anything runs
    _check_figure_name(args.figure)
    if args.replicas is None and args.workers is not None:
        raise UsageError("cascade-theory simulate: --workers needs --replicas")
    if args.replicas is not None:
        args.replicas = int_arg("replicas", args.replicas)  # checked before the budget reads it
        if args.workers is not None:
            args.workers = common.workers_arg(args.workers)
    _simulate_budget(args, scene)
    if args.replicas is not None:
        return _simulate_replicas(args, scene)
    out = out_path(args.out, "out", folder=True)
    bar, update = common.progress_bar(f"simulating {scene.name}")  # looked up when run
    with bar:
        result = simulate(scene, progress=update)
    data = result_record(result)
    if out is not None:
        from ..sim.report import write_result

        write_result(result, out, figure=args.figure)
        if data.get("engine") == "hcs":  # write_result draws f(v) only: the hcs figure here
            from ..outputs.plots import plot_hcs

            plot_hcs(data, out / args.figure)
    print(strict_json(data) if args.json else sim_summary(data))
    if data.get("partial"):
        print("cascade-theory: interrupted; the results above are partial", file=sys.stderr)
        return 130
    return 0


def _check_figure_name(name: str) -> None:
    """``--figure``: a bare file name whose suffix is a figure format (checked before the run)."""
    from pathlib import Path

    from ..outputs.plots import FORMATS

    if Path(name).name != name or Path(name).suffix.lower() not in FORMATS:
        raise ParameterError("figure", name, "a file name ending in " + ", ".join(FORMATS))


def _simulate_replicas(args: argparse.Namespace, scene) -> int:
    """``simulate --replicas N``: independent replicas in parallel, one combined interval."""
    from ..outputs.terminal import ensemble_summary
    from ..sim.run import MAX_REPLICAS, simulate_ensemble

    replicas = int_arg("replicas", args.replicas)
    if not 2 <= replicas <= MAX_REPLICAS:
        raise ParameterError("replicas", args.replicas, f"an integer from 2 to {MAX_REPLICAS}")
    workers = common.workers_arg(args.workers)
    out = out_path(args.out, "out", folder=True)
    data = simulate_ensemble(scene, replicas, workers=workers).as_record()
    if out is not None:
        from ..core.atomic import write_atomic

        write_atomic(out / "ensemble.json", strict_json(data) + "\n")
    print(strict_json(data) if args.json else ensemble_summary(data))
    return 0


def _simulate_budget(args: argparse.Namespace, scene) -> None:
    from ..cost.prediction import predict_seconds
    from ..sim.scene import builtin_scenes

    where = {"replicas": getattr(args, "replicas", None), "workers": getattr(args, "workers", None)}
    cheaper = ["a scene with fewer particles or lines, or a shorter duration"]
    if scene.name + "-quick" in set(builtin_scenes()):
        cheaper.insert(0, f"the scene {scene.name}-quick")
    budget(args, predict_seconds("simulate", scene=scene, **where), f"scene {scene.name}", cheaper)


def cmd_scenes(args: argparse.Namespace) -> int:
    """``scenes``: the built-in scenes, one or two lines each."""
    from ..outputs.terminal import scene_lines
    from ..sim.scene import builtin_scenes, load_scene

    for name, _ in sorted(builtin_scenes().items()):
        print("\n".join(scene_lines(name, load_scene(name))))
    return 0


def args_validate(p: argparse.ArgumentParser) -> None:
    """The options of ``validate``."""
    p.add_argument("--quick", action="store_true", help="the reduced scenes only")
    p.add_argument("--out", default="docs", help="folder for validation.md (default docs)")
    add_max_seconds(p)


def cmd_validate(args: argparse.Namespace) -> int:
    """``validate``: run the validation scenes and write validation.md."""
    from ..cost.prediction import predict_seconds
    from ..outputs.terminal import rounded_seconds
    from ..sim.report import validate

    cheaper = [] if args.quick else ["--quick"]
    if not args.quick and max_seconds(args) is not None:
        quick = predict_seconds("validate", quick=True)
        cheaper = [f"--quick ({rounded_seconds(quick)})"] if quick <= max_seconds(args) else []
    budget(args, predict_seconds("validate", quick=args.quick), "validation", cheaper)
    out = out_path(args.out, "out", folder=True)
    bar, update = common.progress_bar("validation scenes")
    with bar:
        path = validate(out, quick=args.quick, progress=update)
    print(path)
    return 0
