"""Time of one CPG step: one robot (``SpinalCPG.compute``) and a batch (``BatchedSpinalCPG``).

Targets (issue 2): 15 us per call for one robot, 150 us per step for 4096 robots.

    python benchmarks/bench_cpg.py
"""

from __future__ import annotations

import argparse
import timeit

import numpy as np

from spinalcpg.cpg import BatchedSpinalCPG, SpinalCPG
from spinalcpg.presets import default_config


def per_call_us(fn, number: int, repeats: int) -> float:
    return min(timeit.repeat(fn, number=number, repeat=repeats)) / number * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, default=4096)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    config, _ = default_config("go2", "trot")
    single = SpinalCPG(12, 3, config)
    batch = BatchedSpinalCPG(args.batch, 12, 3, config)
    steering = np.linspace(-1.0, 1.0, args.batch)
    rows = [
        ("SpinalCPG.compute, 1 robot", per_call_us(lambda: single.compute(0.01), 20000, args.repeats), 15.0),
        ("SpinalCPG.compute, steering", per_call_us(lambda: single.compute(0.01, steering=0.3), 20000,
                                                     args.repeats), 15.0),
        ("compute_tendon, 1 robot", per_call_us(lambda: single.compute_tendon(0.01), 20000, args.repeats), 15.0),
        (f"BatchedSpinalCPG, {args.batch} robots", per_call_us(lambda: batch.compute(0.01), 200, args.repeats),
         150.0),
        ("  with per-robot steering", per_call_us(lambda: batch.compute(0.01, steering=steering), 200,
                                                   args.repeats), None),
    ]
    for name, us, target in rows:
        goal = f"(target {target:g} us)" if target else ""
        print(f"{name:<36s}{us:>9.1f} us per step {goal}")


if __name__ == "__main__":
    main()
