"""The entry point: the table of commands, the parser built from it, and the exit statuses."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from .. import __version__
from ..core.params import ParameterError
from ..core.precision import VerificationError
from . import bench, figures, ledger, phi, sigma, sim, tables
from .common import Command, Parser, UsageError

__all__ = ["COMMANDS", "Command", "build_parser", "main"]

COMMANDS: tuple[Command, ...] = (
    Command("sigma", "the tail exponent sigma(d, lam, r)", sigma.args_sigma, sigma.cmd_sigma),
    Command(
        "verify", "check the paper's claims (the claims ledger)", ledger.args_verify,
        ledger.cmd_verify,
    ),
    Command("phi", "the scaling function phi(x) of the cooling cut-off", phi.args_phi, phi.cmd_phi),
    Command("an", "the coefficient a_n of phi (Eq. (an-g))", phi.args_an, phi.cmd_an),
    Command(
        "table", "a table of sigma over a grid of (d, lam, r)", tables.args_table,
        tables.cmd_table,
    ),
    Command(
        "tables", "the committed publication tables of tables/", tables.args_tables,
        tables.cmd_tables,
    ),
    Command(
        "plot", "figures: sigma-vs-r and the others (--list)", figures.args_plot,
        figures.cmd_plot,
    ),
    Command(
        "explore", "the interactive bounds explorer", figures.args_explore, figures.cmd_explore
    ),
    Command(
        "simulate", "run a scene (a TOML file or a built-in name)", sim.args_simulate,
        sim.cmd_simulate,
    ),
    Command("scenes", "list the built-in scenes", lambda p: None, sim.cmd_scenes),
    Command(
        "validate", "run the validation scenes, write docs/validation.md", sim.args_validate,
        sim.cmd_validate,
    ),
    Command("docs", "regenerate or check the generated docs", ledger.args_docs, ledger.cmd_docs),
    Command(
        "prove", "the symbolic suite: proofs and certified signs", ledger.args_prove,
        ledger.cmd_prove,
    ),
    Command("bench", "what accuracy costs: timing benchmarks", bench.args_bench, bench.cmd_bench),
)  # fmt: skip
"""Every sub-command, defined once: the parser and the dispatch both come from here."""


def build_parser() -> argparse.ArgumentParser:
    """The parser of every sub-command in :data:`COMMANDS`."""
    parser = Parser(
        prog="cascade-theory",
        description="Power-law velocity distributions in granular gases: exact, verified numbers.",
        epilog="lam = 1 is hard spheres, lam = 0 Maxwell molecules. "
        "Run cascade-theory COMMAND --help for a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"cascade-theory {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in COMMANDS:
        p = sub.add_parser(
            command.name, help=command.help, description=command.description or command.help
        )
        command.arguments(p)
        p.set_defaults(func=command.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except ParameterError as exc:
        print(f"cascade-theory: error: {exc}", file=sys.stderr)
        return 2
    except VerificationError as exc:
        print(f"cascade-theory: not verified: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("cascade-theory: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. piped into head: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # a file that could not be written after all
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"cascade-theory: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
