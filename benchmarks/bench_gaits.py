"""The gait table: every named gait on every robot, its speed, falls and the footfalls it really makes.

For each robot and gait (:data:`spinalcpg.cpg.gaits.GAITS`) the default config
(a shipped config of that gait, or the robot's trot with the gait's offsets, as
``spinalcpg walk --gait G`` takes it) walks ``--seeds`` seeds x ``--seconds`` s
with ``--reflexes`` (default: the default set, as ``spinalcpg walk``). The table gives
the mean forward speed (m/s), falls, the footfall lags behind front-left measured from
the foot contacts (cycles; FR, RL, RR;
:mod:`spinalcpg.sim.footfalls`, circular mean over seeds) against the gait's,
and the largest lag error (cycles). Issue #13 asks >= 0.5 m/s, 0 falls and
a lag error <= 0.1 for every gait on every robot. The heading is each robot's default (held on the dm
quadruped, as ``spinalcpg walk``); ``--hold-heading``: the brainstem holds the start
heading from the IMU's yaw (:class:`~spinalcpg.brainstem.heading.HeadingController`, as ``spinalcpg walk
--hold-heading``) on every robot, so a gait that wanders sideways open loop (the Ant's gallop) is measured walking
straight; ``--no-hold-heading`` frees it on every robot.

    python benchmarks/bench_gaits.py [--robots go2 ant] [--gaits trot pace] [--seeds 10] [--seed 0] [--seconds 20]
        [--reflexes none] [--[no-]hold-heading] [--variant fast]
"""

from __future__ import annotations

import argparse

import numpy as np

from spinalcpg.bodies import ROBOTS
from spinalcpg.cpg.gaits import GAITS
from spinalcpg.presets import build
from spinalcpg.progress import progress_bar
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.sim.footfalls import expected_lags, footfall_lags, lag_error, period_from_phases

#: The issue's targets.
MIN_SPEED_MPS = 0.5
MAX_LAG_ERROR = 0.1
#: How the table's title names the heading: --hold-heading, --no-hold-heading, or each robot's default.
HEADING = {True: ", heading held", False: ", heading free", None: ", heading as each robot's default"}


def _circular_mean(lags: np.ndarray) -> np.ndarray:
    """Mean over rows of lags in cycles, on the circle (NaN rows skipped)."""
    lags = lags[~np.isnan(lags).any(axis=1)]
    if not len(lags):
        return np.full(lags.shape[1], np.nan)
    return np.mod(np.angle(np.exp(2j * np.pi * lags).mean(axis=0)) / (2 * np.pi), 1.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", nargs="+", default=list(ROBOTS), choices=ROBOTS)
    parser.add_argument("--gaits", nargs="+", default=list(GAITS), choices=list(GAITS))
    parser.add_argument("--seeds", type=int, default=10, help="how many seeds (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="the first seed (default 0)")
    parser.add_argument("--seconds", type=float, default=20.0, help="per seed (s, default 20)")
    parser.add_argument("--reflexes", default="default", help="default (default), all, none or names")
    parser.add_argument("--hold-heading", action=argparse.BooleanOptionalAction, default=None,
                        help="hold the start heading (IMU yaw), or not (default: each robot's)")
    parser.add_argument("--variant", default=None, help="a shipped variant of each config (default: the default)")
    args = parser.parse_args()
    conditions = Conditions(reflexes=args.reflexes, hold_heading=args.hold_heading)
    rows = []
    with progress_bar(total=len(args.robots) * len(args.gaits) * args.seeds, desc="gaits", unit="run") as bar:
        for robot in args.robots:
            for gait in args.gaits:
                body, cpg, source = build(robot, gait, variant=args.variant)
                speeds, falls, lags = [], 0, []
                for seed in range(args.seed, args.seed + args.seeds):
                    result = run_walk(body, cpg, conditions, args.seconds, seed, perturbation=0.5, record=True)
                    trace = result.trace
                    speeds.append(result.mean_forward_speed_mps)
                    falls += result.falls
                    period = period_from_phases(trace.time_s, trace.phases)
                    lags.append(footfall_lags(trace.time_s, trace.foot_contacts, period))
                    bar.update(1)
                mean_lags = _circular_mean(np.array(lags))
                rows.append((robot, gait, source, float(np.mean(speeds)), falls, mean_lags,
                             lag_error(mean_lags, GAITS[gait])))
    print(f"gait table: seeds {args.seed}-{args.seed + args.seeds - 1} x {args.seconds:g} s, "
          f"reflexes {args.reflexes}, perturbation 0.5{HEADING[args.hold_heading]}; "
          f"targets >= {MIN_SPEED_MPS} m/s, 0 falls, lag error <= {MAX_LAG_ERROR} cycle")
    print(f"{'robot':<14}{'gait':<8}{'speed':>7}{'falls':>6}  {'lags FR RL RR (want)':<34}{'error':>6}  ok  config")
    for robot, gait, source, speed, falls, lags, error in rows:
        want = expected_lags(GAITS[gait])
        shown = " ".join(f"{v:.2f}" for v in lags[1:]) + " (" + " ".join(f"{v:.2f}" for v in want[1:]) + ")"
        ok = "yes" if speed >= MIN_SPEED_MPS and falls == 0 and error <= MAX_LAG_ERROR else "no"
        print(f"{robot:<14}{gait:<8}{speed:>7.3f}{falls:>6}  {shown:<34}{error:>6.2f}  {ok:<3} {source}")


if __name__ == "__main__":
    main()
