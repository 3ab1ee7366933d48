"""Time of one CPG step: one robot (``SpinalCPG.compute``) and 4096 robots (``BatchedSpinalCPG``).

Targets (issues 2 and 13): 15 us per call for one robot, 150 us per step for 4096 robots
(in float32), evolved configs included. Rows: the spec's default config and the shipped
Go2 trots (the evolved one warps the phase for its 0.44 duty factor: its waves are their
4-harmonic series, one matrix product with the powers of the phasor; the largest
difference from the exact warped sine is printed).
Each CPG is stepped past its amplitude maturation first (steady state), then
timed as the best of ``--repeats`` runs; batches run in float64 and float32.

    python benchmarks/bench_cpg.py [--batch 4096]
"""

from __future__ import annotations

import argparse
import timeit
from functools import partial

import numpy as np

from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.network import BatchedSpinalCPG, SpinalCPG
from spinalcpg.cpg.patterns import warp_error
from spinalcpg.presets import default_config

DT = 0.01


def per_call_us(fn, number: int, repeats: int) -> float:
    return min(timeit.repeat(fn, number=number, repeat=repeats)) / number * 1e6


def steady_us(cpg, step, number: int, repeats: int) -> float:
    """Per-call time of ``step`` after stepping ``cpg`` past its amplitude maturation."""
    for _ in range(cpg.config.maturation_steps + 1):
        step()
    return per_call_us(step, number, repeats)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, default=4096)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    configs = {
        "spec defaults (duty 0.5)": SpinalCPGConfig(),
        "go2 trot, hand-tuned (duty 0.5)": default_config("go2", "trot", "handtuned")[0],
        "go2 trot, evolved (duty 0.44)": default_config("go2", "trot")[0],
    }
    n = args.batch
    print(f"{'config':<34s}{'1 robot':>10s}{'+steering':>11s}{'tendons':>10s}"
          f"{f'{n} f64':>11s}{f'{n} f32':>11s}{'f32 steer/robot':>17s}   (us per step)")
    for name, config in configs.items():
        single = SpinalCPG(12, 3, config)
        tendon = SpinalCPG(12, 3, config)
        wide = BatchedSpinalCPG(n, 12, 3, config)
        narrow = BatchedSpinalCPG(n, 12, 3, config, dtype=np.float32)
        steering = np.linspace(-1.0, 1.0, n)
        r = args.repeats
        cells = [
            steady_us(single, partial(single.compute, DT), 20000, r),
            steady_us(single, partial(single.compute, DT, steering=0.3), 20000, r),
            steady_us(tendon, partial(tendon.compute_tendon, DT), 20000, r),
            steady_us(wide, partial(wide.compute, DT), 300, r),
            steady_us(narrow, partial(narrow.compute, DT), 300, r),
            steady_us(narrow, partial(narrow.compute, DT, steering=steering), 300, r),
        ]
        widths = (10, 11, 10, 11, 11, 17)
        print(f"{name:<34s}" + "".join(f"{c:>{w}.1f}" for c, w in zip(cells, widths, strict=True)))
    print("targets: 15 us for 1 robot, 150 us for 4096 robots")
    evolved = configs["go2 trot, evolved (duty 0.44)"]
    errors = [warp_error(evolved.duty_factor, lead) for lead in (0.0, evolved.knee_offset)]
    print(f"evolved trot's warped waves (hip, knee): within {errors[0]:.4f}, {errors[1]:.4f} of the exact warp")


if __name__ == "__main__":
    main()
