"""``spinalcpg protocol``: the reference project's published experiment, run the same way.

Go2, 10 seeds, 250 s of simulated time each (the reference: 50k control steps
of 5 ms). Distance is reported as the reference defines it (the largest
straight-line distance of the trunk from the start) and as we do (net forward
distance along the initial heading); falls use the shared definition, with the
robot reset after a fall as in the reference's runs. Printed beside the
reference's published figures.
"""

from __future__ import annotations

import argparse

import numpy as np

from spinalcpg.cli.common import check_outputs, result_json, write_json
from spinalcpg.presets import build
from spinalcpg.sim.rollout import run_rollout

#: The reference project's published figures (Go2, 10 seeds, 250 s).
REFERENCE_CPG_ONLY_M = (40.73, 6.14)
REFERENCE_BEST_M = (45.15, 0.67)
REFERENCE_CPG_ONLY_FALLS = 0.2
PROTOCOL_SECONDS = 250.0
PROTOCOL_SEEDS = 10


def add_parser(sub) -> None:
    p = sub.add_parser("protocol", help="the reference project's 10-seed, 250 s Go2 experiment",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default=None, metavar="FILE", help="cpg_config.json (default: shipped Go2 trot)")
    p.add_argument("--gait", default=None, help="gait (default: the config's)")
    p.add_argument("--seeds", type=int, default=PROTOCOL_SEEDS, help="number of seeds (default 10)")
    p.add_argument("--seconds", type=float, default=PROTOCOL_SECONDS, help="per seed (s, default 250)")
    p.add_argument("--perturbation", type=float, default=0.5, help="start perturbation 0..1 (default 0.5)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the results as JSON")
    p.set_defaults(run=run)


def run(args) -> int:
    if args.seeds < 1:
        raise ValueError(f"--seeds must be >= 1, got {args.seeds}")
    check_outputs(args, json=())
    body, cpg, source = build("go2", args.gait, args.config)
    results = [
        run_rollout(body, cpg, args.seconds, seed, perturbation=args.perturbation,
                    auto_reset=True, progress=True)
        for seed in range(args.seeds)
    ]
    ref_style = np.array([r.max_distance_m for r in results])
    ours = np.array([r.distance_m for r in results])
    falls = np.array([r.falls for r in results])
    steps = int(round(args.seconds / body.control_dt))
    print(f"spinalcpg protocol: go2, {args.seeds} seeds x {args.seconds:g} s "
          f"({steps} control steps of {body.control_dt * 1000:g} ms); config: {source}")
    print(f"  {'':34s}{'spinalcpg':>22s}{'reference':>22s}")
    print(f"  {'distance, largest from start (m)':34s}{ref_style.mean():>14.2f} +- {ref_style.std():<5.2f}"
          f"{REFERENCE_CPG_ONLY_M[0]:>14.2f} +- {REFERENCE_CPG_ONLY_M[1]:<5.2f} (CPG only)")
    print(f"  {'':34s}{'':>22s}{REFERENCE_BEST_M[0]:>14.2f} +- {REFERENCE_BEST_M[1]:<5.2f} (best)")
    print(f"  {'net forward distance (m)':34s}{ours.mean():>14.2f} +- {ours.std():<5.2f}{'n/a':>22s}")
    print(f"  {'falls per run':34s}{falls.mean():>22.2f}{REFERENCE_CPG_ONLY_FALLS:>22.2f}")
    print(f"  ratio to the reference's CPG-only distance: {ref_style.mean() / REFERENCE_CPG_ONLY_M[0]:.1f}x")
    if args.json is not None:
        write_json(args.json, {
            "config": source, "seconds": args.seconds, "seeds": args.seeds,
            "max_distance_m_mean": float(ref_style.mean()), "max_distance_m_sd": float(ref_style.std()),
            "distance_m_mean": float(ours.mean()), "distance_m_sd": float(ours.std()),
            "falls_total": int(falls.sum()),
            "reference_cpg_only_m": REFERENCE_CPG_ONLY_M, "reference_best_m": REFERENCE_BEST_M,
            "runs": [result_json(r) for r in results],
        })
    return 0
