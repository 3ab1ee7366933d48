"""Reproduce the figures of the shipped configurations (src/spinalcpg/presets/data/<robot>_<gait>.json).

Each shipped config walks (as ``spinalcpg walk`` does: body profile from its
metadata, perturbed starts, no steering) for ``--seeds`` seeds x ``--seconds``
s; the table gives mean forward speed (m/s, mean +- sd over seeds), falls (in
all runs), lateral drift (% of the net forward distance, mean over seeds),
heading change (deg, mean |.|) and the mechanical cost of transport (-).

    python benchmarks/bench_shipped_configs.py                 # every shipped config, 10 seeds x 20 s
    python benchmarks/bench_shipped_configs.py --only go2_trot --seeds 3
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from tqdm import tqdm

from spinalcpg.presets import build, resolve_config, shipped_presets
from spinalcpg.sim.rollout import run_rollout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--seconds", type=float, default=20.0, help="per seed (s, default 20)")
    parser.add_argument("--perturbation", type=float, default=0.5, help="start perturbation 0..1 (default 0.5)")
    parser.add_argument("--only", nargs="*", default=None, metavar="NAME",
                        help="file stems, e.g. go2_trot go2_trot-handtuned (default: every shipped config)")
    args = parser.parse_args()
    presets = [(r, g, v) for r, g, v in shipped_presets()
               if args.only is None or f"{r}_{g}" + (f"-{v}" if v else "") in args.only]
    if not presets:
        parser.error(f"no shipped config matches {args.only}")
    rows = []
    for robot, gait, variant in presets:
        name = f"{robot}_{gait}" + (f"-{variant}" if variant else "")
        body, cpg, _ = build(robot, gait, None, variant)
        method = resolve_config(robot, gait, None, variant)[1].get("provenance", {}).get("method", "?")
        t0 = time.perf_counter()
        results = [run_rollout(body, cpg, args.seconds, seed, perturbation=args.perturbation)
                   for seed in tqdm(range(args.seeds), desc=name, unit="seed")]
        speed = np.array([r.mean_forward_speed_mps for r in results])
        drift = np.array([100.0 * r.lateral_drift_m / max(abs(r.distance_m), 1e-9) for r in results])
        cot = np.array([np.nan if r.cost_of_transport is None else r.cost_of_transport for r in results])
        rows.append((name, method, f"{speed.mean():.3f} +- {speed.std():.3f}",
                     str(sum(r.falls for r in results)), f"{drift.mean():.2f} (max {drift.max():.2f})",
                     f"{np.mean([abs(r.heading_change_deg) for r in results]):.2f}", f"{np.nanmean(cot):.3f}",
                     f"{time.perf_counter() - t0:.0f}"))
    header = ("config", "method", "speed (m/s)", "falls", "drift %", "|heading| deg", "CoT", "wall s")
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    print(f"shipped configs: {args.seeds} seeds x {args.seconds:g} s, perturbation {args.perturbation:g}")
    for row in (header, *rows):
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)))


if __name__ == "__main__":
    main()
