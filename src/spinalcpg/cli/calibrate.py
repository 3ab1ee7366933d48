"""``spinalcpg calibrate``: measure a config's velocity map on its robot and store it with the config.

The map (:mod:`spinalcpg.brainstem.velocity_map`) turns a commanded speed (m/s) and yaw
rate (deg/s) into the CPG's frequency and amplitude scales and steering; ``spinalcpg walk
--speed V --yaw-rate W`` and the Gymnasium environments' reset options use it. It is
measured (:mod:`spinalcpg.sim.velocity_calibration`: a grid of freq_scale x amp_scale with
the heading held, then held steering at speed levels), fitted monotonic, and written into
the config file's ``metadata.velocity_map`` with its provenance (command, seeds, date,
machine), atomically: to ``--out``, or with ``--in-place`` back into the file it was read
from (a shipped config included).
"""

from __future__ import annotations

import argparse

from spinalcpg.cli.common import add_robot_options, check_outputs
from spinalcpg.cpg.io import save_cpg_config
from spinalcpg.presets import build, preset_path, resolve_config
from spinalcpg.sim.velocity_calibration import CalibrationSettings, calibrate_velocity


def add_parser(sub) -> None:
    p = sub.add_parser("calibrate", help="measure a config's velocity map and store it with the config",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_options(p, seconds=CalibrationSettings.seconds)
    p.add_argument("--seeds", type=int, default=CalibrationSettings.seeds,
                   help=f"rollouts per grid point, seeds seed .. seed+N-1 (default {CalibrationSettings.seeds})")
    p.add_argument("--settle", type=float, default=CalibrationSettings.settle_s, metavar="S",
                   help=f"each rollout is measured after S s (default {CalibrationSettings.settle_s:g})")
    p.add_argument("--reflexes", default="default", metavar="LIST",
                   help="the reflexes the walk will use (default: default)")
    p.add_argument("--out", default=None, metavar="FILE", help="write the calibrated config here")
    p.add_argument("--in-place", action="store_true", help="write it back into the config file it was read from")
    p.set_defaults(run=run)


def run(args) -> int:
    if (args.out is None) == (not args.in_place):
        raise ValueError("give one of --out FILE and --in-place")
    check_outputs(args, out=(".json",))
    settings = CalibrationSettings(seeds=args.seeds, seed=args.seed, seconds=args.seconds, settle_s=args.settle,
                                   perturbation=args.perturbation)
    config, meta, source = resolve_config(args.robot, args.gait, args.config, args.variant)
    if "derived_from" in meta or (args.config is not None and args.gait is not None):
        raise ValueError(f"--gait {args.gait} is not the config's own gait ({source}): calibrate the config "
                         f"that walks it")
    target = args.out or args.config or preset_path(args.robot, args.gait or "trot", args.variant)
    body, cpg, _ = build(args.robot, args.gait, args.config, args.variant)
    command = " ".join(["spinalcpg calibrate", f"--robot {args.robot}",
                        *([f"--gait {args.gait}"] if args.gait else []),
                        *([f"--variant {args.variant}"] if args.variant else []),
                        *([f"--config {args.config}"] if args.config else []),
                        f"--seeds {args.seeds}", f"--seed {args.seed}", f"--seconds {args.seconds:g}",
                        f"--settle {args.settle:g}", f"--perturbation {args.perturbation:g}",
                        f"--reflexes {args.reflexes}"])
    vmap = calibrate_velocity(body, cpg, settings, reflexes=args.reflexes, command=command)
    save_cpg_config(target, config, {**meta, "velocity_map": vmap.to_dict()})
    last = settings.seed + settings.seeds - 1
    print(f"spinalcpg calibrate: {body.name}, config {source}; seeds {settings.seed}..{last} x {settings.seconds:g} s")
    print(f"  speed path: {len(vmap.speed_mps)} nodes, {vmap.speed_mps[0]:.3f} .. {vmap.top_speed_mps:.3f} m/s")
    for v, f, a in zip(vmap.speed_mps, vmap.freq_scale, vmap.amp_scale, strict=True):
        print(f"    {v:6.3f} m/s   freq_scale {f:.2f}   amp_scale {a:.2f}")
    for level, v in enumerate(vmap.turn_speed_mps):
        low, high = vmap.yaw_range_dps(v)
        print(f"  at {v:.2f} m/s: yaw rate {low:+.1f} .. {high:+.1f} deg/s "
              f"(|steering| <= {vmap.max_steering[level]:g})")
    print(f"  written to {target}")
    return 0
