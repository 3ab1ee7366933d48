"""The ``spinalcpg`` command line: ``spinalcpg <command> [options]``.

Each command is a module of this package with ``add_parser(subparsers)`` and
``run(args) -> int``. Errors a user can fix (unknown robot, missing model, bad
config file, bad option) are printed as one line and exit with code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from spinalcpg.progress import draw_always

#: command name -> module (in this package) that implements it.
COMMANDS: dict[str, str] = {
    "walk": "walk",
    "protocol": "protocol",
    "evolve": "evolve",
    "fetch": "fetch",
    "learn": "learn",
    "gaits": "gaits",
    "robustness": "robustness",
    "calibrate": "calibrate",
    "righting": "righting",
}

EXIT_USAGE = 2
#: Options whose value may start with '-' (a negative first coordinate: ``--ball -3,4.5``).
NEGATIVE_VALUE_OPTIONS: tuple[str, ...] = ("--ball",)


def join_negative_values(argv: list[str]) -> list[str]:
    """``[..., "--ball", "-3,4.5", ...]`` -> ``[..., "--ball=-3,4.5", ...]``.

    argparse takes a value that starts with '-' and is not a plain negative
    number for an option; for the options of :data:`NEGATIVE_VALUE_OPTIONS` such
    a value (a digit or '.' after the '-') is joined to its option.
    """
    out: list[str] = []
    i = 0
    while i < len(argv):
        arg = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if arg in NEGATIVE_VALUE_OPTIONS and len(nxt) > 1 and nxt[0] == "-" and (nxt[1].isdigit() or nxt[1] == "."):
            out.append(f"{arg}={nxt}")
            i += 2
        else:
            out.append(arg)
            i += 1
    return out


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
    for command in sub.choices.values():
        command.add_argument("--progress", action="store_true",
                             help="draw progress bars even when stderr is not a terminal (default: only on one)")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    draw_always(args.progress)  # for this command only: reset however it ends
    try:
        return int(args.run(args) or 0)
    except (ValueError, RuntimeError, OSError) as exc:
        message = "; ".join(line.strip() for line in str(exc).splitlines() if line.strip())
        print(f"spinalcpg {args.command}: error: {message}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"spinalcpg {args.command}: interrupted", file=sys.stderr)
        return 130
    finally:
        draw_always(False)
