"""Gait changes: the switch sequence and the ``--gait auto`` speed sweep, per robot (flat ground).

**Switch sequence.** walk -> trot -> pace -> bound -> gallop -> trot, ``--every`` s in each
(each change morphs the CPG into the next gait's shipped config over 0.8 s; as
``spinalcpg walk --gait-sequence walk,trot,pace,bound,gallop,trot``), default reflexes, the
heading each robot's default (held on the dm quadruped; ``--hold-heading`` holds it on every robot: the heading
hold's steering throws the Go2's pace, which falls with any steering at its speed): falls and the mean forward
speed in each gait (after its first second).

**Auto sweep.** The commanded speed ramps 0.2 m/s -> the fastest ladder gait's top speed ->
0.2 m/s over ``--sweep-seconds`` (half up, half down) with ``--gait auto`` (the ladder of
:func:`spinalcpg.presets.gait_repertoire`): falls, the gait sequence, and at each change
the commanded and the sensed (filtered) speed.

Issue #13 asks 0 falls for both (10 seeds). Seeds ``--seed`` .. ``--seed`` + N - 1, start perturbation 0.5.

    python benchmarks/bench_gait_changes.py [--robots go2] [--seeds 10] [--every 5] [--sweep-seconds 60]
"""

from __future__ import annotations

import argparse

import numpy as np

from spinalcpg.bodies import ROBOTS
from spinalcpg.brainstem.gait_choice import AutoGaitController
from spinalcpg.presets import gait_repertoire
from spinalcpg.progress import progress_bar
from spinalcpg.reflexes import make_reflexes
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.sim.rollout import run_rollout
from spinalcpg.tasks.walk import walker_for

SEQUENCE = ("walk", "trot", "pace", "bound", "gallop", "trot")
SWEEP_FROM_MPS = 0.2


class SpeedRamp:
    """A ``descending`` function: ``controller`` with its speed command ramped up and back down."""

    def __init__(self, controller: AutoGaitController, low: float, high: float, seconds: float) -> None:
        self.controller, self.low, self.high, self.seconds = controller, low, high, seconds

    def reset(self) -> None:
        self.controller.reset()

    def command(self, time_s: float) -> float:
        half = self.seconds / 2.0
        up = min(time_s, half) / half
        down = max(time_s - half, 0.0) / half
        return self.low + (self.high - self.low) * (up - down)

    def __call__(self, state):
        self.controller.set_command(max(self.command(state.time), 0.0))
        return self.controller(state)


def switch_row(robot: str, seeds: range, every: float,
               hold_heading: bool | None) -> tuple[int, dict[int, list[float]]]:
    """Falls and, per position in the sequence, the mean forward speed of every seed."""
    conditions = Conditions(hold_heading=hold_heading)
    schedule = [(i * every, g) for i, g in enumerate(SEQUENCE)]
    falls, speeds = 0, {i: [] for i in range(len(SEQUENCE))}
    body, cpg, _ = walker_for(robot, conditions, 0, SEQUENCE[0])
    repertoire = gait_repertoire(robot, body.standing_height)
    for seed in progress_bar(seeds, desc=f"{robot} switch", unit="seed"):
        r = run_walk(body, cpg, conditions, every * len(SEQUENCE), seed, repertoire=repertoire,
                     gait_schedule=schedule, record=True)
        falls += r.falls
        t, v = r.trace.time_s, r.trace.forward_speed
        for i in range(len(SEQUENCE)):
            keep = (t >= i * every + 1.0) & (t < (i + 1) * every)
            speeds[i].append(float(v[keep].mean()))
    return falls, speeds


def sweep_row(robot: str, seeds: range, seconds: float) -> tuple[int, list[list[tuple[float, str, float, float]]]]:
    """Falls and per seed the changes: (time s, gait, commanded m/s, sensed m/s)."""
    body, cpg, _ = walker_for(robot, Conditions(), 0, "trot")
    repertoire = gait_repertoire(robot, body.standing_height)
    top = max(repertoire.maps[g].top_speed_mps for g in repertoire.ladder.gaits)
    falls, runs = 0, []
    for seed in progress_bar(seeds, desc=f"{robot} sweep", unit="seed"):
        controller = repertoire.controller(SWEEP_FROM_MPS)
        ramp = SpeedRamp(controller, SWEEP_FROM_MPS, top, seconds)
        changes = []

        def note(_body, ramp=ramp, changes=changes):
            c = ramp.controller
            if c.changes and (not changes or changes[-1][1] != c.changes[-1][1]):
                t = c.changes[-1][0]
                changes.append((t, c.gait, ramp.command(t), c.velocity.speed_mps_sensed))

        r = run_rollout(body, cpg, seconds, seed, perturbation=0.5, descending=ramp,
                        reflexes=make_reflexes("default", body, cpg), gaits=repertoire.configs, on_step=note)
        falls += r.falls
        runs.append(changes)
    return falls, runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", nargs="+", default=["go2"], choices=ROBOTS)
    parser.add_argument("--seeds", type=int, default=10, help="how many seeds (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="the first seed (default 0)")
    parser.add_argument("--every", type=float, default=5.0, help="seconds in each gait of the sequence (default 5)")
    parser.add_argument("--sweep-seconds", type=float, default=60.0, help="the auto sweep's length (s, default 60)")
    parser.add_argument("--hold-heading", action=argparse.BooleanOptionalAction, default=None,
                        help="hold the heading in the switch sequence, or not (default: each robot's)")
    parser.add_argument("--skip-switch", action="store_true")
    parser.add_argument("--skip-sweep", action="store_true")
    args = parser.parse_args()
    seeds = range(args.seed, args.seed + args.seeds)
    for robot in args.robots:
        if not args.skip_switch:
            falls, speeds = switch_row(robot, seeds, args.every, args.hold_heading)
            shown = "  ".join(f"{g} {np.mean(speeds[i]):.2f}" for i, g in enumerate(SEQUENCE))
            print(f"{robot} switch {' -> '.join(SEQUENCE)}, {args.every:g} s each, "
                  f"seeds {seeds.start}-{seeds.stop - 1}: {falls} falls; mean speed per gait (m/s): {shown}")
        if not args.skip_sweep:
            falls, runs = sweep_row(robot, seeds, args.sweep_seconds)
            print(f"{robot} --gait auto sweep {SWEEP_FROM_MPS} -> top -> {SWEEP_FROM_MPS} m/s over "
                  f"{args.sweep_seconds:g} s, seeds {seeds.start}-{seeds.stop - 1}: {falls} falls")
            for seed, changes in zip(seeds, runs, strict=True):
                steps = ", ".join(f"{g} at {t:.1f} s (cmd {cmd:.2f}, sensed {v:.2f} m/s)" for t, g, cmd, v in changes)
                print(f"  seed {seed}: {steps}")


if __name__ == "__main__":
    main()
