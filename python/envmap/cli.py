"""The ``envmap`` command line.

Every subcommand is a thin layer over the Python API. Errors on bad input print one line,
``envmap: error: <file or field>: <problem>``, to stderr and exit with status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from envmap.errors import EnvmapError

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    import envmap

    parser = argparse.ArgumentParser(prog="envmap", description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--version", action="version", version=f"envmap {envmap.__version__}")
    parser.add_subparsers(dest="command", metavar="COMMAND")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the process exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
        return int(args.run(args) or 0)
    except (EnvmapError, OSError, ValueError) as exc:
        print(f"envmap: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("envmap: interrupted", file=sys.stderr)
        return 130
