"""The command line: ``cascade-theory COMMAND [options]`` (``--help`` on each).

Numbers
    ``sigma``     the tail exponent sigma(d, lam, r): value, bounds, certified enclosure
    ``phi``       the scaling function phi(x) of the freely cooling states, and 1 - phi
    ``an``        the coefficients a_n of phi (Eq. (an-g))
    ``table``     a table of sigma over a grid of (d, lam, r): LaTeX, CSV or Markdown
    ``tables``    check (or ``--write``) the committed publication tables of tables/
Checks
    ``verify``    the claims ledger: every claim of the paper, recomputed independently
    ``prove``     the symbolic suite: sympy proofs and Arb-certified signs
    ``docs``      check (or ``--write``) the generated docs/api.md and docs/verification.md
Figures
    ``plot``      the figures (``--list``), PNG, PDF or SVG
    ``explore``   the interactive bounds explorer (``--save FILE`` without a display)
Simulations
    ``simulate``  run a scene (a TOML file or a built-in name)
    ``scenes``    list the built-in scenes
    ``validate``  run the validation scenes, write docs/validation.md
Cost
    ``bench``     what accuracy costs: timing benchmarks (topics sigma, phi, sweep, sim, models)

``lam`` is the homogeneity index of the collision rate: lam = 1 is hard
spheres, lam = 0 Maxwell molecules.  Numbers are read exactly (``0.7`` is
7/10) and ``r`` may be written as a sum such as ``1-1e-50``; ``sigma``, ``phi``
and ``an`` take comma-separated lists and print one row (or one JSON line) per
point.  Every ``--out`` path follows one rule: missing folders are created,
and a path that cannot be written is refused before any work starts.

Bad input exits with status 2 and one line on stderr; an unverifiable result
exits with status 1 and one line on stderr; Ctrl-C exits with status 130 and
one line; nothing prints a traceback.

The package is thin: :mod:`.main` builds the parser from :data:`COMMANDS` and
turns errors into exit statuses, and one module per command group parses its
options, calls the library (result objects with ``as_record()`` and
``lines()``) and prints: :mod:`.sigma`, :mod:`.phi` (and ``an``),
:mod:`.tables`, :mod:`.ledger` (verify, prove, docs), :mod:`.figures` (plot,
explore), :mod:`.sim` (simulate, scenes, validate) and :mod:`.bench`;
:mod:`.common` holds what they share.
"""

from .main import COMMANDS, Command, build_parser, main

__all__ = ["COMMANDS", "Command", "build_parser", "main"]
