"""The command line: ``cascade-theory COMMAND [options]`` (``--help`` on each)."""

from .app import main

__all__ = ["main"]
