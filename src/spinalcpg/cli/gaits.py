"""``spinalcpg gaits``: every named gait on the Go2, compared in one table and one figure.

Each gait of :data:`spinalcpg.cpg.gaits.GAITS` runs with the shipped Go2
configuration for that gait (the shipped trot with the gait's phase offsets
where none is shipped) and the default reflexes, as ``spinalcpg walk`` does, for
the same time and seed. The figure shows the mean
forward speed, the mechanical cost of transport, the duty factor of each leg
and a footfall diagram of each gait.
"""

from __future__ import annotations

import argparse

from spinalcpg.cli.common import IMAGE_SUFFIXES, check_outputs, result_json, write_json
from spinalcpg.cpg.gaits import GAITS
from spinalcpg.presets import build
from spinalcpg.progress import progress_bar
from spinalcpg.sim.conditions import Conditions, run_walk

ROBOT = "go2"
DEFAULT_SECONDS = 10.0
DEFAULT_OUT = "gaits.png"


def add_parser(sub) -> None:
    p = sub.add_parser("gaits", help="compare every named gait on the Go2 (table and figure)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=DEFAULT_SECONDS,
                   help=f"simulated time per gait (s, default {DEFAULT_SECONDS:g})")
    p.add_argument("--seed", type=int, default=0, help="seed of the start perturbation (default 0)")
    p.add_argument("--perturbation", type=float, default=0.5,
                   help="start perturbation scale 0..1 (default 0.5; see MujocoBody.reset)")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="FILE.png",
                   help=f"figure to write (default {DEFAULT_OUT}); 'none' for no figure")
    p.add_argument("--json", default=None, metavar="FILE", help="write the results as JSON")
    p.add_argument("--variant", default=None, metavar="NAME",
                   help="shipped config variant to derive the gaits from, e.g. 'handtuned' (default: the evolved)")
    p.set_defaults(run=run)


def run(args) -> int:
    check_outputs(args, json=())
    if args.out.lower() != "none":
        check_outputs(args, out=IMAGE_SUFFIXES)
    results, sources = {}, {}
    for gait in progress_bar(GAITS, desc="gaits", unit="gait"):
        body, cpg, sources[gait] = build(ROBOT, gait, None, args.variant)
        results[gait] = run_walk(body, cpg, Conditions(), args.seconds, args.seed,
                                 perturbation=args.perturbation, record=True)
    print(f"spinalcpg gaits: {ROBOT}, {args.seconds:g} s per gait, seed {args.seed}, "
          f"perturbation {args.perturbation:g}")
    print(f"  {'gait':8s}{'speed m/s':>11s}{'CoT':>8s}{'duty FL FR RL RR':>24s}{'drift m':>9s}{'falls':>7s}  config")
    for gait, r in results.items():
        cot = "n/a" if r.cost_of_transport is None else f"{r.cost_of_transport:.2f}"
        duty = " ".join(f"{d:.2f}" for d in r.duty_factor.values())
        print(f"  {gait:8s}{r.mean_forward_speed_mps:>11.3f}{cot:>8s}{duty:>24s}{r.lateral_drift_m:>9.2f}"
              f"{r.falls:>7d}  {sources[gait]}")
    if args.out.lower() != "none":
        from spinalcpg.viz.compare import plot_gait_comparison

        plot_gait_comparison(results, args.out, title="spinalcpg gaits: every named gait on the Go2")
        print(f"  figure written to {args.out}")
    if args.json is not None:
        write_json(args.json, {
            "robot": ROBOT, "seconds": args.seconds, "seed": args.seed, "perturbation": args.perturbation,
            "gaits": {g: result_json(r, gait=g, config=sources[g]) for g, r in results.items()},
        })
    return 0
