"""The posture reflex's attitude reference on hills: level against gravity, adapting, or no reflex.

For each terrain, ``--seeds`` seeds x ``--seconds`` s of the Go2 (shipped config ``--variant``, or the
default) with no reflex, and with the posture reflex at each ``--adapt`` time constant
(:attr:`spinalcpg.reflexes.posture.PostureGains.adapt_s`; 0 levels the trunk against gravity, the
default). Prints runs without a fall and the mean forward speed.

    python benchmarks/bench_posture_adapt.py [--variant robust] [--seeds 5] [--adapt 0 1 3]
"""

from __future__ import annotations

import argparse

import numpy as np

from spinalcpg.presets import build
from spinalcpg.reflexes.base import Walker
from spinalcpg.reflexes.posture import Posture, PostureGains
from spinalcpg.scenes import Scene
from spinalcpg.sim.rollout import run_rollout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--variant", default=None, help="a shipped variant of the Go2 trot (default: the default)")
    parser.add_argument("--terrains", nargs="+", default=["slope:15", "slope:-15", "flat"])
    parser.add_argument("--adapt", nargs="+", type=float, default=[0.0, 1.0, 3.0], help="adapt_s values (s)")
    parser.add_argument("--seeds", type=int, default=5, help="seeds 0..N-1 (default 5)")
    parser.add_argument("--seconds", type=float, default=20.0, help="per seed (s, default 20)")
    args = parser.parse_args()
    print(f"go2 trot {args.variant or 'default'}: {args.seeds} seeds x {args.seconds:g} s, perturbation 0.5")
    for terrain in args.terrains:
        for adapt in [None, *args.adapt]:
            survived, speeds = 0, []
            for seed in range(args.seeds):
                body, cpg, _ = build("go2", "trot", None, args.variant, scene=Scene(terrain=terrain, terrain_seed=seed))
                reflexes = [] if adapt is None else [Posture(Walker.of(body, cpg), PostureGains(adapt_s=adapt))]
                result = run_rollout(body, cpg, args.seconds, seed, perturbation=0.5, reflexes=reflexes)
                survived += result.falls == 0
                speeds.append(result.mean_forward_speed_mps)
            label = "no reflex" if adapt is None else f"posture, adapt_s {adapt:g} s"
            print(f"  {terrain:<12}{label:<24}{survived}/{args.seeds} without a fall, {np.mean(speeds):.2f} m/s")


if __name__ == "__main__":
    main()
