"""The robustness tables of issue #9 for every robot: success rate vs difficulty, reflexes on / off / ablated.

For each robot, ``spinalcpg robustness`` with the given seeds and length (the
ablation for the Go2), one CSV and one figure per robot in ``--out``.

    python benchmarks/bench_robustness.py --seeds 10 --seconds 20 --workers 2 --out docs/robustness

The full table (10 seeds x 20 s, ablation on the Go2) is about 2,000 rollouts:
hours on 2 cores; ``--seeds 3 --seconds 10`` gives a first look in about 30 min.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from spinalcpg.bodies import robot_names
from spinalcpg.cli import main as cli


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", default=",".join(robot_names()), help="comma-separated (default all)")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--ablation-robots", default="go2", help="robots that also get the ablation (default go2)")
    parser.add_argument("--out", default="robustness", help="folder of the CSVs and figures")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for robot in args.robots.split(","):
        argv = ["robustness", "--robot", robot, "--seeds", str(args.seeds), "--seconds", str(args.seconds),
                "--csv", str(out / f"{robot}.csv"), "--plot", str(out / f"{robot}.png")]
        if args.workers is not None:
            argv += ["--workers", str(args.workers)]
        if robot in args.ablation_robots.split(","):
            argv.append("--ablation")
        cli(argv)


if __name__ == "__main__":
    main()
