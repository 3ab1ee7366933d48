"""``spinalcpg fetch``: walk to a ball and brake by it; prints how it went.

The robot starts at the origin facing +x; the ball rests at ``--ball X,Y`` (m).
The ball chaser steers toward the ball with the heading controller and scales
the CPG's amplitude with the proximity brake as the ball nears (``--no-brake``:
full amplitude all the way, for comparison). The run lasts ``--seconds``
(default 30) whatever happens, so the push counts what the robot did after it
arrived. Distances are from the trunk's centre to the ball's nearest side.
It runs the robot's default config (the evolved trot on the Go2) with the default
reflexes, as ``spinalcpg walk`` does.
"""

from __future__ import annotations

import argparse

from spinalcpg.bodies.base import parse_ball_xy
from spinalcpg.cli.common import IMAGE_SUFFIXES, add_robot_options, check_outputs, write_json
from spinalcpg.presets import resolve_config
from spinalcpg.tasks.fetch import FETCH_SECONDS, REACH_M, FetchResult, run_fetch

#: (FetchResult field, label, format)
FETCH_ROWS = [
    ("reached", "reached", "{}"),
    ("time_to_reach_s", "time to reach", "{:.2f} s"),
    ("closest_distance_m", "closest distance", "{:.3f} m"),
    ("overshoot_m", "overshoot past the ball", "{:.3f} m"),
    ("ball_pushed_m", "ball pushed", "{:.3f} m"),
    ("falls", "falls", "{:d}"),
]


def add_parser(sub) -> None:
    p = sub.add_parser("fetch", help="walk to a ball and brake by it",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_options(p, seconds=FETCH_SECONDS)
    p.add_argument("--ball", required=True, metavar="X,Y",
                   help="where the ball rests (m, world; the robot starts at the origin facing +x); "
                        "e.g. --ball -3,2")
    p.add_argument("--no-brake", action="store_true", help="walk at full amplitude (no proximity brake)")
    p.add_argument("--reflexes", default="default",
                   help="default (default), all, none, or reflex names joined by commas")
    p.add_argument("--plot", default=None, metavar="FILE.png", help="gait diagram and traces of the run")
    p.set_defaults(run=run)


def run(args) -> int:
    ball_xy = parse_ball_xy(args.ball, name="--ball")
    check_outputs(args, json=(), plot=IMAGE_SUFFIXES)
    config, meta, source = resolve_config(args.robot, args.gait, args.config, args.variant)
    result = run_fetch(args.robot, ball_xy, config, seed=args.seed, seconds=args.seconds,
                       brake=not args.no_brake, body_profile=meta.get("body_profile"),
                       perturbation=args.perturbation, reflexes=args.reflexes, record=args.plot is not None,
                       progress=args.seconds >= 60.0)
    gait = args.gait or "trot"
    x, y = result.ball_start_xy
    brake = "no brake" if args.no_brake else "proximity brake"
    print(f"spinalcpg fetch: {args.robot}, {gait}, ball at ({x:g}, {y:g}) m, {brake}, "
          f"{result.rollout.duration_s:g} s, seed {args.seed}; config: {source}")
    print_fetch(result)
    if args.plot is not None:
        from spinalcpg.viz.plots import plot_rollout

        plot_rollout(result.rollout, args.plot, title=f"{args.robot} fetch, ball at ({x:g}, {y:g}) m, {brake}")
        print(f"  plot written to {args.plot}")
    if args.json is not None:
        write_json(args.json, {**result.to_dict(), "gait": gait, "config": source,
                               "perturbation": args.perturbation, "reach_m": REACH_M})
    return 0


def print_fetch(result: FetchResult) -> None:
    """The fetch figures, one per line."""
    doc = result.to_dict()
    width = max(len(label) for _, label, _ in FETCH_ROWS) + 2
    for key, label, fmt in FETCH_ROWS:
        value = doc[key]
        print(f"  {label:<{width}}{'none' if value is None else fmt.format(value)}")

