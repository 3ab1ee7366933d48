"""Random starts righted, per robot, with the righting reflex and without; and whether a foot can reach the ground
from the robot's back at all.

1. Random starts (a uniformly random orientation, dropped, as dm_control's tasks start): for seeds
   ``--seed .. --seed + --starts - 1``, ``--seconds`` each, the robot's shipped trot with the default
   reflexes (posture and righting: the robot's own program from its registry entry) and with none.
   Success is the robustness table's rule (:func:`spinalcpg.bodies.falls.righted`: upright within
   3 s, not fallen after); the table itself uses seeds 0-49.
2. Reach from its back: the robot laid on its back (rolled half a turn) holds every pose with each
   command slot at -R, 0 or +R (R: far enough to reach each actuator's range ends, :func:`full_reach`) for
   1 s; prints the largest total foot force seen (N). 0 means no foot touches the ground from the
   back in any such pose: a roll-over then cannot push with the feet.

    python benchmarks/bench_righting.py [--robots go2 dm-quadruped ant] [--starts 50] [--seed 0]
"""

from __future__ import annotations

import argparse
import itertools

import mujoco
import numpy as np

from spinalcpg.bodies import ROBOTS
from spinalcpg.conventions import GRAVITY_MPS2
from spinalcpg.presets import build
from spinalcpg.reflexes.righting import MAX_REACH
from spinalcpg.tasks.robustness import evaluate

#: Physics time each pose is held in the reach test (s).
HOLD_S: float = 1.0


def full_reach(body) -> float:
    """The command reach that takes every actuator to both ends of its control range: per actuator, the
    farther end's distance from the standing control (``_bias``) over its largest command gain, the
    largest over actuators, at most :data:`MAX_REACH`."""
    gain = np.abs(body._mix).max(axis=1)
    low, high = body.model.actuator_ctrlrange.T
    ends = np.maximum(np.abs(low - body._bias), np.abs(high - body._bias))
    return min(float((ends / gain).max()), MAX_REACH)


def largest_foot_force_on_its_back(robot: str, reach: float) -> float:
    """The largest total foot force (N) over every pose with each slot at -reach, 0 or +reach, on its back."""
    body, _, _ = build(robot)
    per_leg = body.n_commands // 4
    largest = 0.0
    for pose in itertools.product((-reach, 0.0, reach), repeat=per_leg):
        body.reset()
        body.data.qpos[3:7] = (0.0, 1.0, 0.0, 0.0)  # rolled half a turn about +x
        body.data.qpos[2] = 1.2 * body.standing_height
        mujoco.mj_forward(body.model, body.data)
        command = np.tile(pose, 4)
        for _ in range(int(round(HOLD_S / body.control_dt))):
            body.step(command, reach)
            largest = max(largest, float(body.state().foot_forces.sum()))
    return largest


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", nargs="+", default=list(ROBOTS), choices=list(ROBOTS))
    parser.add_argument("--starts", type=int, default=50, help="random starts per robot (default 50)")
    parser.add_argument("--seed", type=int, default=0, help="the first start's seed (default 0)")
    parser.add_argument("--seconds", type=float, default=6.0, help="each start's run (s, default 6, the table's)")
    args = parser.parse_args()
    seeds = range(args.seed, args.seed + args.starts)
    print(f"random starts, seeds {seeds[0]}..{seeds[-1]} x {args.seconds:g} s; success: upright within 3 s, "
          f"not fallen after")
    for robot in args.robots:
        for label, names in (("default", ("default",)), ("none", ())):
            runs = [evaluate(robot, "random start", names, seed, args.seconds) for seed in seeds]
            righted = sum(r["success"] for r in runs)
            print(f"  {robot:<13s} reflexes {label:<8s} righted {righted:>3d}/{len(runs)}  "
                  f"mean speed {np.mean([r['speed_mps'] for r in runs]):.2f} m/s")
        body = build(robot)[0]
        reach, weight = full_reach(body), body.mass * GRAVITY_MPS2
        force = largest_foot_force_on_its_back(robot, reach)
        print(f"  {robot:<13s} on its back, every pose at -{reach:.2f}/0/+{reach:.2f}: largest foot force "
              f"{force:.1f} N (weight {weight:.1f} N)")


if __name__ == "__main__":
    main()
