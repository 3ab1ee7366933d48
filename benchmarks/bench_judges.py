"""Outside judges: dm_control's quadruped ``walk`` and ``run`` returns of our walks (0 to 1000), and
Gymnasium's own ``Ant-v5`` episode return with the Ant's CPG as its policy.

Each episode is :func:`spinalcpg.tasks.judges.judged_walk`: the robot's shipped trot with the default
reflexes and terrain caution, for the task's 20 s from the task's random start (a uniformly random
orientation, dropped), scored every control step with dm_control's own reward (``rewards.tolerance``,
the ``Move`` task's upright x speed terms: 0.5 m/s for ``walk``, 5 m/s for ``run``). The task is
dm_control's quadruped's; the Go2 and the Ant are scored by the same rule for comparison. Then
:func:`spinalcpg.tasks.judges.gymnasium_ant_return`: ``Ant-v5`` as Gymnasium makes it (1000 steps of
0.05 s, its reward), the shipped Ant trot's CPG open loop through the Ant's PD servo law, against the
zero action (standing still) on the same seeds.

    python benchmarks/bench_judges.py [--robots dm-quadruped go2 ant] [--seeds 10] [--seed 0] [--workers 2]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from spinalcpg.bodies import ROBOTS
from spinalcpg.bodies.falls import RIGHTING_DEADLINE_S
from spinalcpg.parallel import make_backend
from spinalcpg.progress import progress_bar
from spinalcpg.tasks.judges import EPISODE_S, GYM_ANT_ID, TASK_SPEEDS, gymnasium_ant_return, judged_walk


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", nargs="+", default=["dm-quadruped", "go2", "ant"], choices=ROBOTS)
    parser.add_argument("--seeds", type=int, default=10, help="episodes per robot (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="the first episode's seed (default 0)")
    parser.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    args = parser.parse_args()
    seeds = range(args.seed, args.seed + args.seeds)
    work = [(robot, seed) for robot in args.robots for seed in seeds]
    gym_work = [(seed, policy) for policy in ("cpg", "zero") for seed in seeds]
    backend = make_backend("local", args.workers)
    started = time.time()
    try:
        with progress_bar(total=len(work) + len(gym_work), desc="episodes", unit="ep") as bar:
            results = _mapped(backend, judged_walk, work, bar)
            gym_results = _mapped(backend, gymnasium_ant_return, gym_work, bar)
    finally:
        backend.close()
    print(f"dm_control quadruped Move rewards, {EPISODE_S:g} s episodes from random starts, seeds "
          f"{seeds[0]}-{seeds[-1]} ({time.time() - started:.0f} s wall)")
    heads = [f"{task} ({speed:g} m/s)" for task, speed in TASK_SPEEDS.items()]
    righted_head = f"righted by {RIGHTING_DEADLINE_S:g} s"
    print(f"{'robot':14s}" + "".join(f"{h:>26s}" for h in heads) + f"{'forward m/s':>14s}{righted_head:>16s}")
    for robot in args.robots:
        rows = [r for (name, _), r in zip(work, results, strict=True) if name == robot]
        cells = []
        for task in TASK_SPEEDS:
            values = np.array([r[task] for r in rows])
            cells.append(f"{values.mean():7.1f} +- {values.std():5.1f} (min {values.min():5.1f})")
        righted = sum(r["righted_s"] is not None and r["righted_s"] <= RIGHTING_DEADLINE_S for r in rows)
        forward = np.mean([r["mean_forward_mps"] for r in rows])
        print(f"{robot:14s}" + "".join(f"{c:>26s}" for c in cells) + f"{forward:14.2f}{f'{righted}/{len(rows)}':>16s}")
    print(f"\nGymnasium {GYM_ANT_ID} (its own env, model, reward and 1000-step episodes), seeds {seeds[0]}-{seeds[-1]}")
    for policy, label in (("cpg", "the Ant trot's CPG"), ("zero", "zero action")):
        rows = [r for (_, p), r in zip(gym_work, gym_results, strict=True) if p == policy]
        values, full = np.array([r["return"] for r in rows]), sum(r["steps"] == 1000 for r in rows)
        print(f"  {label:20s} return {values.mean():7.1f} +- {values.std():5.1f} (min {values.min():6.1f}), "
              f"x travel {np.mean([r['x_m'] for r in rows]):5.1f} m, full episodes {full}/{len(rows)}")


def _mapped(backend, fn, work: list[tuple], bar) -> list:
    """``backend.map(fn, work)`` a chunk of ``backend.workers`` items at a time, so that the bar moves."""
    results = []
    for start in range(0, len(work), backend.workers):
        chunk = work[start: start + backend.workers]
        results += backend.map(fn, chunk)
        bar.update(len(chunk))
    return results


if __name__ == "__main__":
    main()
