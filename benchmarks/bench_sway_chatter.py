"""Does the sway reflex chatter? Its roll-rate loop on the Go2, at its gains and scaled down.

For each condition of the robustness table named in ``--conditions`` and each gain scale of
``--scales`` (all four gains of :class:`~spinalcpg.reflexes.sway.SwayGains`, ``abd``,
``stance``, ``swing`` and ``lift``, times the scale), ``--seeds`` seeds x ``--seconds`` s of the
default Go2 walk (default reflexes and terrain caution, as the table walks it). Prints runs without
a fall; how often the IMU's roll rate changes sign from one control step to the next, over the
whole walk (a walk's own roll changes sign a few times a stride, about 0.1 of its steps; a loop
chattering at half the control rate changes it at every step it acts on); and the share of steps
whose front-left abduction command lies beyond the posture reflex's limit from the CPG's (only
sway's correction reaches there, :data:`BEYOND_POSTURE`).

    python benchmarks/bench_sway_chatter.py [--conditions "kicks 1.5 m/s" "boxes 6 cm"] [--scales 1 0.25 0.1]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from spinalcpg.presets import careful_config
from spinalcpg.reflexes.posture import PostureGains
from spinalcpg.reflexes.sway import SwayGains
from spinalcpg.sim.conditions import run_walk
from spinalcpg.tasks.robustness import CONDITION_NAMES, CONDITIONS
from spinalcpg.tasks.walk import walker_for

#: The gains the scale multiplies.
SCALED_GAINS: tuple[str, ...] = ("abd_gain", "stance_gain", "swing_gain", "lift_gain")
#: Front-left's abduction command slot (leg FL, joint 0).
FL_ABD_SLOT = 0
#: A deviation of that command from the CPG's beyond posture's largest correction (PostureGains.limit, 0.4).
BEYOND_POSTURE = PostureGains().limit + 0.05


def measure(condition: str, scale: float, seed: int, seconds: float) -> tuple[bool, float, float]:
    """``(no fall, sign changes of the roll rate per step, share of steps beyond posture's reach)`` of one walk."""
    row = CONDITIONS[CONDITION_NAMES.index(condition)]
    conditions = dataclasses.replace(row.conditions, reflexes="default", caution=True)
    defaults = SwayGains()
    gains = dataclasses.replace(defaults, **{k: scale * getattr(defaults, k) for k in SCALED_GAINS})
    body, cpg, _ = walker_for("go2", conditions, seed)
    rates: list[float] = []
    result = run_walk(body, cpg, conditions, seconds, seed, record=True, stop_on_fall=True,
                      careful=careful_config("go2", None, None, None), reflex_gains={"sway": gains},
                      on_step=lambda b: rates.append(float(b.state().angular_velocity[0])))
    trace = result.trace
    beyond = np.abs(trace.commands[:, FL_ABD_SLOT] - trace.cpg_commands[:, FL_ABD_SLOT]) > BEYOND_POSTURE
    roll = np.asarray(rates)
    flips = np.sign(roll[1:]) != np.sign(roll[:-1])
    return result.falls == 0, float(flips.mean()), float(beyond.mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--conditions", nargs="+", default=["kicks 1.5 m/s", "boxes 6 cm", "flat"],
                        help=f"robustness-table conditions (of: {', '.join(CONDITION_NAMES)})")
    parser.add_argument("--scales", nargs="+", type=float, default=[1.0, 0.25, 0.15, 0.1],
                        help="factors on sway's four gains (default 1 0.25 0.15 0.1)")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--seconds", type=float, default=20.0, help="per seed (s, default 20)")
    args = parser.parse_args()
    for name in args.conditions:
        if name not in CONDITION_NAMES:
            parser.error(f"--conditions: unknown condition {name!r}")
    print(f"go2 default walk, {args.seeds} seeds x {args.seconds:g} s: sway's gains x scale")
    print(f"{'condition':24s} {'scale':>6s} {'no fall':>8s} {'roll-rate sign changes':>23s} {'beyond posture':>15s}")
    for name in args.conditions:
        for scale in args.scales:
            runs = [measure(name, scale, seed, args.seconds) for seed in range(args.seeds)]
            ok = sum(r[0] for r in runs)
            print(f"{name:24s} {scale:6.2f} {ok:>5d}/{args.seeds:<2d} {np.mean([r[1] for r in runs]):23.2f} "
                  f"{np.mean([r[2] for r in runs]):15.2f}", flush=True)


if __name__ == "__main__":
    main()
