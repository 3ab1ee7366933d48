"""The ``spinalcpg`` command line: ``spinalcpg <command> [options]``.

Each command is a module of this package with ``add_parser(subparsers)`` and
``run(args) -> int``. Errors a user can fix (unknown robot, missing model, bad
config file, bad option) are printed as one line and exit with code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

#: command name -> module (in this package) that implements it.
COMMANDS: dict[str, str] = {
    "walk": "walk",
    "protocol": "protocol",
    "evolve": "evolve",
    "fetch": "fetch",
    "learn": "learn",
    "gaits": "gaits",
}

EXIT_USAGE = 2


def build_parser() -> argparse.ArgumentParser:
    from spinalcpg import __version__

    parser = argparse.ArgumentParser(
        prog="spinalcpg", description="A spinal CPG that makes simulated quadrupeds walk in MuJoCo."
    )
    parser.add_argument("--version", action="version", version=f"spinalcpg {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="command")
    sub.required = True
    for module in COMMANDS.values():
        try:
            mod = importlib.import_module(f"spinalcpg.cli.{module}")
        except ModuleNotFoundError as exc:
            if exc.name == f"spinalcpg.cli.{module}":
                continue  # command not built in this version
            raise
        mod.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except (ValueError, RuntimeError, OSError) as exc:
        print(f"spinalcpg {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"spinalcpg {args.command}: interrupted", file=sys.stderr)
        return 130
