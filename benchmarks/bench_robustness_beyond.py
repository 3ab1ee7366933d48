"""Robustness beyond the table's conditions: other heights, pushes, slopes, frictions and payloads, and stairs.

The issue's table (``spinalcpg robustness``) fixes one difficulty per condition; this runs the same rule
(no fall in ``--seconds``; the default reflexes and terrain caution, as ``spinalcpg walk`` walks) at others,
on seeds the table never used (``--seed``, default 100), for each robot's shipped trot:

    python benchmarks/bench_robustness_beyond.py [--robots go2 dm-quadruped ant] [--seed 100] [--seeds 10] [--workers 2]

Prints, per robot and condition, the runs without a fall, the mean forward speed (m/s, along the start
heading) and the seeds that fell.
"""

from __future__ import annotations

import argparse

import numpy as np

from spinalcpg.bodies import robot_names
from spinalcpg.parallel import make_backend
from spinalcpg.sim.conditions import parse_conditions
from spinalcpg.tasks.robustness import Condition, evaluate_row

#: (name, condition spec as ``--conditions`` takes it, payload as a fraction of the robot's mass).
BEYOND: tuple[tuple[str, str, float], ...] = (
    ("boxes 4 cm", "boxes:0.04", 0.0), ("boxes 8 cm", "boxes:0.08", 0.0),
    ("rough +-2 cm", "rough:0.02", 0.0), ("rough +-6 cm", "rough:0.06", 0.0),
    ("stairs 5 cm", "stairs:0.05", 0.0), ("stairs 8 cm", "stairs:0.08", 0.0),
    ("kicks 1.0 m/s", "kick:1.0", 0.0), ("kicks 2.0 m/s", "kick:2.0", 0.0),
    ("kicks 1.5 m/s on rough +-4 cm", "rough:0.04+kick:1.5", 0.0),
    ("slope +10 deg", "slope:10", 0.0), ("slope -10 deg", "slope:-10", 0.0),
    ("slope +20 deg", "slope:20", 0.0), ("slope -20 deg", "slope:-20", 0.0),
    ("friction 0.2", "friction:0.2", 0.0), ("friction 0.5", "friction:0.5", 0.0), ("friction 2.0", "friction:2.0", 0.0),
    ("payload +50 %", "flat", 0.5), ("payload +150 %", "flat", 1.5),
    ("steering +0.25", "steering:0.25", 0.0), ("steering -0.75", "steering:-0.75", 0.0),
    ("boxes 6 cm, 20 ms delay", "boxes:0.06+delay:0.02", 0.0),
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", nargs="+", default=list(robot_names()))
    parser.add_argument("--seed", type=int, default=100, help="first seed (default 100)")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    args = parser.parse_args()
    rows = [Condition(name, parse_conditions(spec, ()), payload_fraction=payload) for name, spec, payload in BEYOND]
    seeds = range(args.seed, args.seed + args.seeds)
    work = [(robot, row, ("default",), seed, args.seconds)
            for robot in args.robots for row in rows for seed in seeds]
    results = iter(make_backend("local", args.workers).map(evaluate_row, work))
    print(f"seeds {seeds.start}-{seeds.stop - 1} x {args.seconds:g} s, default reflexes and terrain caution")
    for robot in args.robots:
        for row in rows:
            runs = [next(results) for _ in seeds]
            fell = [seed for seed, r in zip(seeds, runs, strict=True) if not r["success"]]
            speed = float(np.mean([r["speed_mps"] for r in runs]))
            print(f"{robot:13s} {row.name:30s} {len(runs) - len(fell):3d}/{len(runs):<3d} {speed:6.2f} m/s"
                  f"  fell: {fell or '-'}", flush=True)


if __name__ == "__main__":
    main()
