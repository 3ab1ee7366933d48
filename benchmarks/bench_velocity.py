"""Velocity-command tracking: commanded vs steady speed and yaw rate, per robot (flat ground).

Each command runs ``--seeds`` seeds x ``--seconds`` s through ``sim.conditions.run_walk`` (as ``spinalcpg walk
--speed V --yaw-rate W`` does: default reflexes, perturbed starts) with the shipped config's
calibrated velocity map; the steady state is the mean trunk speed along its heading and the
slope of the heading (:func:`spinalcpg.brainstem.heading.steady_turn`) after ``--settle`` s.
A speed passes within 10 % or 0.05 m/s of its command, a yaw rate within 15 % (yaw rates are
+ counter-clockwise). Commands: the Go2, 0.3 m/s to the map's top speed, and +-30, 60, 90 deg/s
at 1 m/s; the dm quadruped and the Ant over their maps' ranges (speeds from the slowest node
to the top, yaw rates at half and all of what the map reaches at the middle speed).

    python benchmarks/bench_velocity.py                       # 10 seeds x 20 s, every robot
    python benchmarks/bench_velocity.py --robots go2 --seeds 3 --plot docs/images/velocity_tracking.png
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from spinalcpg.atomic import save_figure
from spinalcpg.brainstem.heading import steady_turn
from spinalcpg.presets import velocity_map
from spinalcpg.progress import progress_bar
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.tasks.walk import walker_for

#: Go2 commands of the issue: speeds (m/s, the top speed added), yaw rates at 1 m/s (deg/s).
GO2_SPEEDS = (0.3, 0.6, 1.0, 1.5, 2.0, 2.5)
GO2_YAW_RATES = (-90.0, -60.0, -30.0, 30.0, 60.0, 90.0)
#: Tolerances: speed 10 % or 0.05 m/s, yaw rate 15 %.
SPEED_TOLERANCE, SPEED_FLOOR_MPS, YAW_TOLERANCE = 0.10, 0.05, 0.15


def commands(robot: str, vmap) -> list[tuple[float, float]]:
    """(speed m/s, yaw rate deg/s) to run for ``robot``."""
    top = vmap.top_speed_mps
    if robot == "go2":
        speeds = [v for v in GO2_SPEEDS if v < top] + [round(top, 2)]
        return [(v, 0.0) for v in speeds] + [(1.0, w) for w in GO2_YAW_RATES]
    speeds = np.round(np.linspace(vmap.speed_mps[0], top, 5), 2)
    middle = round(float(np.median(speeds)), 2)
    low, high = vmap.yaw_range_dps(middle)
    reach = min(-low, high)
    yaws = [round(x * reach, 0) for x in (-1.0, -0.5, 0.5, 1.0)]
    return [(float(v), 0.0) for v in speeds] + [(middle, w) for w in yaws]


def passes(commanded: float, reached: float, relative: float, floor: float = 0.0) -> bool:
    return abs(reached - commanded) <= max(relative * abs(commanded), floor)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", default="go2,dm-quadruped,ant", help="comma-separated (default: all three)")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--seconds", type=float, default=20.0, help="per run (s, default 20)")
    parser.add_argument("--settle", type=float, default=5.0, help="steady state after this (s, default 5)")
    parser.add_argument("--plot", default=None, metavar="FILE.png", help="save the tracking curves")
    args = parser.parse_args()
    robots = args.robots.split(",")
    table: dict[str, list] = {}
    for robot in robots:
        vmap = velocity_map(robot)
        body, cpg, source = walker_for(robot, Conditions(), 0)
        rows = []
        t0 = time.perf_counter()
        todo = commands(robot, vmap)
        bar = progress_bar(total=len(todo) * args.seeds, desc=f"{robot} tracking", unit="run")
        for speed, yaw_rate in todo:
            conditions = Conditions(speed_mps=speed, yaw_rate_dps=yaw_rate)
            results = []
            for seed in range(args.seeds):
                results.append(run_walk(body, cpg, conditions, args.seconds, seed, velocity=vmap, record=True))
                bar.update(1)
            steady = np.array([steady_turn(r.trace, args.settle) for r in results])  # (yaw, speed)
            rows.append((speed, yaw_rate, steady[:, 1].mean(), steady[:, 1].std(), steady[:, 0].mean(),
                         steady[:, 0].std(), sum(r.falls for r in results)))
        bar.close()
        table[robot] = rows
        print(f"\n{robot}: {source}; {args.seeds} seeds x {args.seconds:g} s, steady after {args.settle:g} s "
              f"({time.perf_counter() - t0:.0f} s wall)")
        print(f"  {'command':>22}  {'speed (m/s)':>16}  {'error':>7}  {'yaw rate (deg/s)':>17}  {'error':>7}  falls")
        for speed, yaw, v, v_sd, w, w_sd, falls in rows:
            v_ok = passes(speed, v, SPEED_TOLERANCE, SPEED_FLOOR_MPS)
            turning = yaw != 0.0
            w_ok = passes(yaw, w, YAW_TOLERANCE) if turning else True
            w_err = f"{100 * (w - yaw) / abs(yaw):+6.1f}%" if turning else f"{w - yaw:+5.1f}dps"
            print(f"  {speed:6.2f} m/s {yaw:+7.1f} dps  {v:7.3f} +- {v_sd:5.3f}  {100 * (v - speed) / speed:+6.1f}%"
                  f"  {w:+8.1f} +- {w_sd:5.1f}  {w_err:>7}  {falls:>3}  "
                  f"{'ok' if v_ok and w_ok and not falls else 'MISSED'}")
    if args.plot:
        plot(table, args.plot, args)
        print(f"\nplot written to {args.plot}")


def plot(table: dict, path: str, args) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(table), figsize=(4.2 * len(table), 7.5), squeeze=False)
    for col, (robot, rows) in enumerate(table.items()):
        rows = np.array(rows)
        straight, turning = rows[rows[:, 1] == 0.0], rows[rows[:, 1] != 0.0]
        ax = axes[0, col]
        top = straight[:, 0].max() * 1.1
        ax.plot([0, top], [0, top], color="0.6", lw=1, label="commanded")
        ax.fill_between([0, top], [0, top * (1 - SPEED_TOLERANCE)], [0, top * (1 + SPEED_TOLERANCE)], color="0.9")
        ax.errorbar(straight[:, 0], straight[:, 2], yerr=straight[:, 3], fmt="o", capsize=3, label="reached")
        ax.set(title=f"{robot}: speed", xlabel="commanded speed (m/s)", ylabel="steady speed (m/s)")
        ax.legend(loc="upper left")
        ax = axes[1, col]
        if len(turning):
            reach = np.abs(turning[:, 1]).max() * 1.15
            ax.plot([-reach, reach], [-reach, reach], color="0.6", lw=1, label="commanded")
            ax.fill_between([-reach, reach], [-reach * (1 - YAW_TOLERANCE), reach * (1 - YAW_TOLERANCE)],
                            [-reach * (1 + YAW_TOLERANCE), reach * (1 + YAW_TOLERANCE)], color="0.9")
            ax.errorbar(turning[:, 1], turning[:, 4], yerr=turning[:, 5], fmt="o", capsize=3, color="C1",
                        label=f"reached at {turning[0, 0]:g} m/s")
            ax.legend(loc="upper left")
        ax.set(title=f"{robot}: yaw rate (+ counter-clockwise)", xlabel="commanded yaw rate (deg/s)",
               ylabel="steady yaw rate (deg/s)")
    fig.suptitle(f"Velocity-command tracking, {args.seeds} seeds x {args.seconds:g} s, steady after "
                 f"{args.settle:g} s (shaded: +-10 % speed, +-15 % yaw rate)")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
