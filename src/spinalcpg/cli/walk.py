"""``spinalcpg walk``: the main job. A robot walks with the CPG; prints a summary.

With no options the Go2 trots for 20 s on flat ground with the shipped
configuration and the default reflexes. The reflexes and whether the brainstem holds the start heading are each
robot's own by default (its registry entry: the dm quadruped adds ``support`` and holds its heading;
``--reflexes`` and ``--[no-]hold-heading`` choose). The condition options (``--terrain``,
``--kick``, ``--friction``, ``--payload``, ``--start``, ``--feedback-delay``,
``--reflexes``) test it; each seed lays out a random terrain anew. ``--speed V
[--yaw-rate W]`` commands a forward speed (m/s) and a yaw rate (deg/s, + counter-
clockwise), followed with the config's calibrated velocity map (``spinalcpg calibrate``);
the summary then adds the steady speed and yaw rate reached (after ``--settle`` s).
With ``--gait auto`` the speed chooses the gait as animals do (walk, trot, gallop at
Froude-number speeds, with hysteresis; the robot's shipped gait configs and their maps);
``--gait-sequence walk,trot,pace`` changes gait every ``--gait-every`` s. Either way a
change morphs the CPG into the next gait's config over 0.8 s (GAIT_TRANSITION_S).
Terrain caution (``--caution``, on by default for the default trot where the robot ships a
careful one, the Go2; not with ``--gait auto`` or ``--gait-sequence``, which name their gaits, nor
with ``--speed``, which follows the fast trot's map)
starts the walk in the careful trot and walks fast once the ground has been calm for 2 s,
back to care as soon as the trunk shakes or tilts, the support reflex on while careful
(:mod:`spinalcpg.brainstem.caution`).
"""

from __future__ import annotations

import argparse
import contextlib

import numpy as np

from spinalcpg.brainstem.heading import steady_turn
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
from spinalcpg.cpg.gaits import GAITS, gait_name
from spinalcpg.params import check_number
from spinalcpg.presets import careful_config, gait_repertoire, velocity_map
from spinalcpg.progress import progress_bar
from spinalcpg.sim.conditions import run_walk
from spinalcpg.tasks.walk import walker_for
from spinalcpg.viz.video import VIDEO_SUFFIXES

#: With --speed, the steady state is measured after this (s).
TRACKING_SETTLE_S = 5.0
#: With --gait-sequence, seconds in each gait by default.
GAIT_EVERY_S = 5.0
#: The --gait value that lets the speed choose the gait.
AUTO = "auto"


def add_parser(sub) -> None:
    p = sub.add_parser("walk", help="walk a robot with the CPG and print a summary",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_options(p, seconds=20.0, auto_gait=True)
    add_condition_options(p)
    p.add_argument("--steering", type=float, default=0.0, help="-1..1, + turns right (default 0)")
    p.add_argument("--speed", type=float, default=None, metavar="V",
                   help="commanded forward speed (m/s, 0..10; the config's velocity map; excludes --steering)")
    p.add_argument("--yaw-rate", type=float, default=0.0, metavar="W",
                   help="with --speed: commanded yaw rate (deg/s, -360..360, + counter-clockwise = left; default 0)")
    p.add_argument("--settle", type=float, default=TRACKING_SETTLE_S, metavar="S",
                   help=f"with --speed: the steady state is measured after S s (default {TRACKING_SETTLE_S:g})")
    p.add_argument("--gait-sequence", default=None, metavar="G,G,...",
                   help=f"change gait every --gait-every s through these ({', '.join(GAITS)}; the robot's shipped "
                        f"configs for its body), starting in the first")
    p.add_argument("--gait-every", type=float, default=GAIT_EVERY_S, metavar="S",
                   help=f"with --gait-sequence: seconds in each gait (default {GAIT_EVERY_S:g})")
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
    commanded = args.speed is not None
    conditions = conditions_from(args, args.steering, args.speed, args.yaw_rate)
    if commanded:
        check_number("--settle", args.settle, 0.0, args.seconds - 1.0, unit="s")
    check_outputs(args, json=(), plot=IMAGE_SUFFIXES, video=VIDEO_SUFFIXES)
    schedule = _gait_schedule(args)
    auto = args.gait == AUTO
    if auto and not commanded:
        raise ValueError("--gait auto chooses the gait by the commanded speed: give --speed")
    if (auto or schedule) and args.config is not None:
        raise ValueError("--gait auto and --gait-sequence use the robot's shipped gait configs: drop --config")
    gait = None if auto else (schedule[0][1] if schedule else args.gait)
    body, cpg, source = walker_for(args.robot, conditions, args.seed, gait, args.config, args.variant)
    repertoire = gait_repertoire(args.robot, body.standing_height, args.variant) if auto or schedule else None
    if schedule:
        missing = sorted({g for _, g in schedule} - set(repertoire.configs))
        if missing:
            raise ValueError(f"--gait-sequence: {args.robot} ships no config of {missing} for its body "
                             f"(it has {sorted(repertoire.configs)})")
    velocity = velocity_map(args.robot, gait, args.config, args.variant) if commanded and not auto else None
    careful = (careful_config(args.robot, gait, args.config, args.variant)
               if conditions.caution and repertoire is None else None)  # a gait the user names is walked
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
                body, cpg, _ = walker_for(args.robot, conditions, seed, gait, args.config, args.variant)
            results.append(run_walk(
                body, cpg, conditions, args.seconds, seed,
                perturbation=args.perturbation,
                record=(args.plot is not None and first) or commanded or repertoire is not None or careful is not None,
                progress=video is None and args.seeds == 1 and args.seconds >= 60.0,
                on_step=video if first else None, velocity=velocity,
                repertoire=repertoire, gait_schedule=schedule or None, careful=careful,
            ))
    gait = args.gait_sequence if schedule else (args.gait or "trot")
    title = (f"spinalcpg walk: {body.name}, {gait}, {results[0].duration_s:g} s, "
             f"seed{'s' if args.seeds > 1 else ''} {args.seed}"
             f"{'..' + str(args.seed + args.seeds - 1) if args.seeds > 1 else ''}; config: {source}\n"
             f"  conditions: {conditions.label(body.name)}")
    print_summary(title, results)
    if careful is not None:
        changes = ", ".join(f"{g} from {t:.1f} s" for t, g in results[0].trace.gait_changes())
        print(f"  {'terrain caution, seed ' + str(args.seed):<30}{changes}")
    tracked = None
    if commanded:
        tracked = np.array([steady_turn(r.trace, args.settle) for r in results])  # (yaw rate, speed) per seed
        print(f"  {'steady speed, after ' + f'{args.settle:g} s':<30}{tracked[:, 1].mean():.3f} +- "
              f"{tracked[:, 1].std():.3g} m/s (commanded {args.speed:g})")
        print(f"  {'steady yaw rate':<30}{tracked[:, 0].mean():+.2f} +- {tracked[:, 0].std():.3g} deg/s "
              f"(commanded {args.yaw_rate:+g}; + counter-clockwise)")
    if args.plot is not None:
        from spinalcpg.viz.plots import plot_rollout

        plot_rollout(results[0], args.plot, title=f"{body.name} {gait}")
        print(f"  plot written to {args.plot}")
    if video is not None:
        print(f"  video written to {args.video} ({video.frames} frames at {video.fps} fps, seed {args.seed})")
    if args.json is not None:
        doc = result_json(results[0], gait=gait, config=source, steering=args.steering,
                          perturbation=args.perturbation, conditions=conditions.label(body.name),
                          reflexes=list(conditions.reflex_names(body.name)))
        named = gait_name(cpg.home_config.phase_offsets)
        walked = repertoire is not None or careful is not None
        doc["gaits"] = results[0].trace.gait_sequence() if walked else [named] if named else []
        if tracked is not None:
            doc.update(commanded_speed_mps=args.speed, commanded_yaw_rate_dps=args.yaw_rate,
                       steady_speed_mps=float(tracked[:, 1].mean()), steady_yaw_rate_dps=float(tracked[:, 0].mean()))
        if len(results) > 1:
            doc["runs"] = [result_json(r) for r in results]
        write_json(args.json, doc)
    return 0


def _gait_schedule(args) -> list[tuple[float, str]]:
    """``(time s, gait)`` of ``--gait-sequence`` (empty without it); ValueError naming the option."""
    if args.gait_sequence is None:
        return []
    if args.gait is not None:
        raise ValueError("--gait-sequence names the gaits itself: drop --gait")
    check_number("--gait-every", args.gait_every, 0.0, 1e6, open_low=True, unit="s")
    gaits = [g.strip() for g in args.gait_sequence.split(",")]
    unknown = [g for g in gaits if g not in GAITS]
    if unknown or not gaits:
        raise ValueError(f"--gait-sequence must be gaits of {list(GAITS)} joined by commas, got {args.gait_sequence!r}")
    return [(i * args.gait_every, g) for i, g in enumerate(gaits)]
