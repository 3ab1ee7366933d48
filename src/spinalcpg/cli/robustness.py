"""``spinalcpg robustness``: success rate against difficulty, reflexes on, off and each off in turn.

Every condition of the issue's table (boxes, rough ground, kicks, slopes,
friction, payload, held steering, random starts, delayed feedback) for
``--seeds`` seeds of ``--seconds`` each, with the default reflexes, none and all
(``--ablation``: also each reflex alone and all but each one). Rollouts are spread
over local processes (``--workers``) or Ray (``--backend ray``). Writes a CSV and
a figure.

Example: ``spinalcpg robustness --robot go2 --seeds 10 --ablation --workers 2 --csv go2.csv --plot go2.png``
"""

from __future__ import annotations

import argparse
import csv
import io

from spinalcpg.atomic import write_text_atomic
from spinalcpg.bodies import ROBOTS
from spinalcpg.cli.common import IMAGE_SUFFIXES, check_outputs
from spinalcpg.parallel import BACKENDS, make_backend
from spinalcpg.tasks.robustness import CONDITION_NAMES, robustness_table

#: Columns of the CSV, in order.
CSV_COLUMNS = ("robot", "condition", "reflexes", "reflex_names", "runs", "successes", "success_rate",
               "mean_speed_mps", "falls")


def add_parser(sub) -> None:
    p = sub.add_parser("robustness", help="success rate vs difficulty, with and without reflexes",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="go2", help=f"one of {', '.join(ROBOTS)} (default go2)")
    p.add_argument("--config", default=None, metavar="FILE", help="cpg_config.json (default: the shipped trot)")
    p.add_argument("--variant", default=None, metavar="NAME", help="a shipped variant of the trot")
    p.add_argument("--seeds", type=int, default=10, help="seeds per cell; random starts use 5x (default 10)")
    p.add_argument("--seconds", type=float, default=20.0, help="length of each run (s, default 20)")
    p.add_argument("--ablation", action="store_true", help="also each reflex alone, and all but each one")
    p.add_argument("--only", default=None, metavar="LIST",
                   help="comma-separated conditions (default all): " + "; ".join(CONDITION_NAMES).replace("%", "%%"))
    p.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    p.add_argument("--backend", default="local", choices=BACKENDS, help="local (default) or ray")
    p.add_argument("--address", default=None, help="Ray cluster address (default: start a local Ray)")
    p.add_argument("--csv", default=None, metavar="FILE.csv", help="write the table as CSV")
    p.add_argument("--plot", default=None, metavar="FILE.png", help="write the figure")
    p.set_defaults(run=run)


def run(args) -> int:
    if args.seeds < 1:
        raise ValueError(f"--seeds must be >= 1, got {args.seeds}")
    if not args.seconds > 0:
        raise ValueError(f"--seconds must be > 0, got {args.seconds}")
    only = None
    if args.only is not None:
        only = tuple(name.strip() for name in args.only.split(";" if ";" in args.only else ","))
        unknown = [name for name in only if name not in CONDITION_NAMES]
        if unknown:
            raise ValueError(f"--only: unknown condition {unknown[0]!r}; conditions: {'; '.join(CONDITION_NAMES)}")
    check_outputs(args, csv=(".csv",), plot=IMAGE_SUFFIXES)
    backend = make_backend(args.backend, args.workers, args.address)
    try:
        table = robustness_table(args.robot, backend, seeds=args.seeds, seconds=args.seconds,
                                 ablation=args.ablation, only=only, config_path=args.config, variant=args.variant)
    finally:
        backend.close()
    print(f"spinalcpg robustness: {args.robot}, {args.seeds} seeds x {args.seconds:g} s "
          f"(random starts: {5 * args.seeds} x {min(args.seconds, 6.0):g} s), {backend.workers} worker(s)")
    print(f"  {'condition':<26s} {'reflexes':<20s} {'success':>9s} {'speed m/s':>10s}")
    for row in table:
        print(f"  {row['condition']:<26s} {row['reflexes']:<20s} {row['successes']:>3d}/{row['runs']:<3d} "
              f"{100 * row['success_rate']:>4.0f}% {row['mean_speed_mps']:>7.2f}")
    if args.csv is not None:
        text = io.StringIO()
        writer = csv.DictWriter(text, fieldnames=CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
        writer.writeheader()
        writer.writerows(table)
        write_text_atomic(args.csv, text.getvalue())
        print(f"  table written to {args.csv}")
    if args.plot is not None:
        from spinalcpg.viz.robustness import plot_robustness

        plot_robustness(table, args.plot, title=f"{args.robot}: success (no fall) per condition")
        print(f"  figure written to {args.plot}")
    return 0
