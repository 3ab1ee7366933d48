"""``spinalcpg walk``: the main job. A robot walks with the CPG; prints a summary.

With no options the Go2 trots for 20 s on flat ground with the shipped
configuration and the default reflexes. The condition options (``--terrain``,
``--kick``, ``--friction``, ``--payload``, ``--start``, ``--feedback-delay``,
``--reflexes``) test it; each seed lays out a random terrain anew.
"""

from __future__ import annotations

import argparse
import contextlib

from spinalcpg.cli.common import (
    IMAGE_SUFFIXES,
    add_condition_options,
    add_robot_options,
    check_outputs,
    conditions_from,
    print_summary,
    result_json,
    write_json,
)
from spinalcpg.params import check_number
from spinalcpg.progress import progress_bar
from spinalcpg.sim.conditions import run_walk
from spinalcpg.tasks.walk import walker_for
from spinalcpg.viz.video import VIDEO_SUFFIXES


def add_parser(sub) -> None:
    p = sub.add_parser("walk", help="walk a robot with the CPG and print a summary",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_options(p, seconds=20.0)
    add_condition_options(p)
    p.add_argument("--steering", type=float, default=0.0, help="-1..1, + turns right (default 0)")
    p.add_argument("--seeds", type=int, default=1,
                   help="run seeds seed .. seed+N-1 and report mean +- sd (default 1)")
    p.add_argument("--plot", default=None, metavar="FILE.png", help="gait diagram and traces")
    p.add_argument("--video", default=None, metavar="FILE.mp4", help="offscreen video (.mp4 or .gif)")
    p.add_argument("--fps", type=int, default=30,
                   help="video frames per second of simulated time, 1..control rate (default 30)")
    p.add_argument("--resolution", default="640x480", help="video resolution WxH (default 640x480)")
    p.set_defaults(run=run)


def run(args) -> int:
    if args.seeds < 1:
        raise ValueError(f"--seeds must be >= 1, got {args.seeds}")
    check_number("--steering", args.steering, -1.0, 1.0)
    check_outputs(args, json=(), plot=IMAGE_SUFFIXES, video=VIDEO_SUFFIXES)
    conditions = conditions_from(args, args.steering)
    body, cpg, source = walker_for(args.robot, conditions, args.seed, args.gait, args.config, args.variant)
    video = None
    if args.video is not None:  # made first: a missing video backend fails before the rollouts
        from spinalcpg.viz.video import VideoRecorder, parse_resolution

        width, height = parse_resolution(args.resolution)
        video = VideoRecorder(body, args.video, fps=args.fps, width=width, height=height,
                              duration_s=args.seconds)
    results = []
    seeds = range(args.seed, args.seed + args.seeds)
    if args.seeds > 1:  # one bar over the seeds; a bar inside a rollout only for a single long one
        seeds = progress_bar(seeds, desc=f"{body.name} walk", unit="seed")
    with video or contextlib.nullcontext():
        for seed in seeds:
            first = seed == args.seed
            if not first and not conditions.scene(seed).is_plain:  # a terrain of this seed
                body, cpg, _ = walker_for(args.robot, conditions, seed, args.gait, args.config, args.variant)
            results.append(run_walk(
                body, cpg, conditions, args.seconds, seed,
                perturbation=args.perturbation,
                record=args.plot is not None and first,
                progress=video is None and args.seeds == 1 and args.seconds >= 60.0,
                on_step=video if first else None,
            ))
    gait = args.gait or "trot"
    title = (f"spinalcpg walk: {body.name}, {gait}, {results[0].duration_s:g} s, "
             f"seed{'s' if args.seeds > 1 else ''} {args.seed}"
             f"{'..' + str(args.seed + args.seeds - 1) if args.seeds > 1 else ''}; config: {source}\n"
             f"  conditions: {conditions.label}")
    print_summary(title, results)
    if args.plot is not None:
        from spinalcpg.viz.plots import plot_rollout

        plot_rollout(results[0], args.plot, title=f"{body.name} {gait}")
        print(f"  plot written to {args.plot}")
    if video is not None:
        print(f"  video written to {args.video} ({video.frames} frames at {video.fps} fps, seed {args.seed})")
    if args.json is not None:
        doc = result_json(results[0], gait=gait, config=source, steering=args.steering,
                          perturbation=args.perturbation, conditions=conditions.label,
                          reflexes=list(conditions.reflexes))
        if len(results) > 1:
            doc["runs"] = [result_json(r) for r in results]
        write_json(args.json, doc)
    return 0
