"""Steering curves, heading hold and the 20-placement ball table (brake vs no brake).

    python benchmarks/bench_steering.py                      # everything, shipped configs
    python benchmarks/bench_steering.py --plot steering.png  # and a picture of the curves
    python benchmarks/bench_steering.py --skip-fetch --config dm-quadruped:trot=dm_trot.json

Steering curve: for each robot and gait, a rollout of ``--seconds`` at each
fixed steering value; the yaw rate is the slope of the heading after the first
2 s (:func:`spinalcpg.brainstem.heading.steady_turn`), the speed the mean
speed along the heading. Heading hold: the Go2 trotting ``--hold-seconds`` with
the heading controller; the drift is the heading averaged over the last 7
strides minus the start heading, and the sideways offset from the start line. Ball
table: ``--placements`` balls at 3 to 8 m and any bearing from
``--placement-seed``, fetch run ``i`` with seed ``i``, with and without the brake.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time

import numpy as np
from tqdm import tqdm

from spinalcpg.bodies import make_body
from spinalcpg.brainstem.heading import HeadingController, mean_heading_change, steady_turn
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.io import load_cpg_config
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.presets import default_config
from spinalcpg.sim.rollout import run_rollout
from spinalcpg.tasks.fetch import FETCH_SECONDS, ball_placements, run_fetch

STEERINGS = (-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0)
#: Heading drift is averaged over this many whole strides at the end of the hold run.
HOLD_STRIDES = 7


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robots", default="go2,dm-quadruped", help="comma-separated (default go2,dm-quadruped)")
    p.add_argument("--gaits", default="walk,trot", help="comma-separated (default walk,trot)")
    p.add_argument("--steerings", default=",".join(f"{s:g}" for s in STEERINGS), help="steering values")
    p.add_argument("--seconds", type=float, default=8.0, help="per curve point (s, default 8)")
    p.add_argument("--seed", type=int, default=0, help="seed of the curve and hold runs (default 0)")
    p.add_argument("--stride-gain", type=float, default=None, help="override steering_stride_gain")
    p.add_argument("--abd-gain", type=float, default=None, help="override steering_abd_gain")
    p.add_argument("--config", action="append", default=[], metavar="ROBOT:GAIT=FILE",
                   help="use FILE instead of the shipped config for ROBOT and GAIT (repeatable)")
    p.add_argument("--plot", default=None, metavar="FILE.png", help="save the steering curves as a picture")
    p.add_argument("--hold-seconds", type=float, default=60.0, help="heading-hold run (s, default 60; 0 skips)")
    p.add_argument("--hold-seeds", type=int, default=3, help="heading-hold seeds (default 3)")
    p.add_argument("--placements", type=int, default=20, help="ball placements (default 20)")
    p.add_argument("--placement-seed", type=int, default=0, help="seed of the placements (default 0)")
    p.add_argument("--fetch-robot", default="go2", help="robot of the ball table (default go2)")
    p.add_argument("--fetch-seconds", type=float, default=FETCH_SECONDS, help="per fetch run (s, default 30)")
    p.add_argument("--skip-curves", action="store_true")
    p.add_argument("--skip-fetch", action="store_true")
    return p.parse_args()


def configs_from_options(entries: list[str]) -> dict[tuple[str, str], str]:
    out = {}
    for entry in entries:
        key, sep, path = entry.partition("=")
        robot, colon, gait = key.partition(":")
        if not (sep and colon and robot and gait and path):
            raise ValueError(f"--config must be ROBOT:GAIT=FILE, got {entry!r}")
        out[(robot, gait)] = path
    return out


def config_for(robot: str, gait: str, overrides: dict, args) -> tuple[object, dict] | None:
    """(config, metadata) for robot and gait with the gain overrides, or None if none is shipped."""
    if (robot, gait) in overrides:
        config, meta = load_cpg_config(overrides[(robot, gait)])
    else:
        try:
            config, meta = default_config(robot, gait)
        except ValueError as exc:
            print(f"  {robot} {gait}: skipped ({exc}; pass --config {robot}:{gait}=FILE)")
            return None
    changes = {}
    if args.stride_gain is not None:
        changes["steering_stride_gain"] = args.stride_gain
    if args.abd_gain is not None:
        changes["steering_abd_gain"] = args.abd_gain
    return dataclasses.replace(config, **changes), meta


def steering_curves(args, overrides) -> dict:
    steerings = [float(s) for s in args.steerings.split(",")]
    curves = {}
    print(f"Steering curves ({args.seconds:g} s per point, seed {args.seed}, perturbation 0.5; "
          "yaw rate CCW+, so + steering should give a negative rate)")
    print(f"  {'robot':<13}{'gait':<6}{'stride':>7}{'abd':>6}{'steering':>10}{'yaw rate':>12}{'speed':>10}{'falls':>7}")
    for robot in args.robots.split(","):
        for gait in args.gaits.split(","):
            found = config_for(robot, gait, overrides, args)
            if found is None:
                continue
            config, meta = found
            body = make_body(robot, profile=meta.get("body_profile"))
            cpg = SpinalCPG(body.n_commands, body.joints_per_leg, config)
            rows = []
            for s in tqdm(steerings, desc=f"{robot} {gait}", unit="point", leave=False):
                result = run_rollout(body, cpg, args.seconds, args.seed, descending=Drive(steering=s),
                                     perturbation=0.5, record=True)
                rate, speed = steady_turn(result.trace)
                rows.append((s, rate, speed, result.falls))
                print(f"  {robot:<13}{gait:<6}{config.steering_stride_gain:>7.2f}{config.steering_abd_gain:>6.2f}"
                      f"{s:>+10.2f}{rate:>+8.1f} °/s{speed:>6.2f} m/s{result.falls:>7d}")
            rates = [r[1] for r in rows]
            monotonic = all(np.diff(rates) < 0)
            print(f"  {robot} {gait}: yaw rate {'is' if monotonic else 'is NOT'} strictly decreasing in steering")
            curves[(robot, gait)] = rows
    return curves


def plot_curves(curves: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_rate, ax_speed) = plt.subplots(1, 2, figsize=(11, 4.2))
    for (robot, gait), rows in curves.items():
        s, rate, speed, _ = np.array(rows).T
        ax_rate.plot(s, rate, "o-", label=f"{robot} {gait}")
        ax_speed.plot(s, speed, "o-", label=f"{robot} {gait}")
    ax_rate.axhline(0.0, color="k", lw=0.5)
    for sign in (-1, 1):
        ax_rate.plot([0.5 * sign], [-30.0 * sign], "k+", ms=12)
    ax_rate.set(xlabel="steering (+ = right)", ylabel="yaw rate (deg/s, CCW +)",
                title="Steering -> yaw rate (+ marks the 30 deg/s target at |s| = 0.5)")
    ax_speed.set(xlabel="steering (+ = right)", ylabel="forward speed (m/s)", title="Steering -> forward speed")
    for ax in (ax_rate, ax_speed):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"  steering curves plotted to {path}")


def heading_hold(args, overrides) -> None:
    found = config_for("go2", "trot", overrides, args)
    if found is None:
        return
    config, meta = found
    body = make_body("go2", profile=meta.get("body_profile"))
    cpg = SpinalCPG(12, 3, config)
    print(f"\nHeading hold: go2 trot, {args.hold_seconds:g} s with the heading controller (default gains), "
          "perturbation 0.5")
    print(f"  {'seed':>4}{'distance':>11}{'heading drift':>16}{'heading at end':>17}{'sideways':>11}"
          f"{'%':>7}{'falls':>7}")
    for seed in range(args.seed, args.seed + args.hold_seeds):
        r = run_rollout(body, cpg, args.hold_seconds, seed, descending=HeadingController(), perturbation=0.5,
                        record=True, progress=True)
        drift = mean_heading_change(r.trace, HOLD_STRIDES / config.frequency)  # freq_scale 1
        print(f"  {seed:>4}{r.distance_m:>9.1f} m{drift:>+12.2f} deg{r.heading_change_deg:>+13.2f} deg"
              f"{r.lateral_drift_m:>9.3f} m{100 * r.lateral_drift_m / max(r.distance_m, 1e-9):>7.2f}{r.falls:>7d}")
    print(f"  (drift: heading averaged over the last {HOLD_STRIDES} strides minus the start; 'at end': the last "
          "step's, which carries the stride's few-degree wobble)")


def fetch_table(args, overrides) -> None:
    robot = args.fetch_robot
    found = config_for(robot, "trot", overrides, args)
    if found is None:
        return
    config, meta = found
    placements = ball_placements(args.placements, args.placement_seed)
    print(f"\nBall table: {robot} trot, {len(placements)} placements (seed {args.placement_seed}), "
          f"{args.fetch_seconds:g} s each, run i with seed i; distances from the trunk centre to the ball's side")
    head = f"{'reach':>6}{'t (s)':>7}{'closest':>8}{'over':>6}{'push':>6}{'fall':>5}"
    print(f"  {'#':>2}{'x':>7}{'y':>7}{'dist':>6}{'bear':>6} | brake {head} | no brake {head}")
    results = {True: [], False: []}
    wall = time.perf_counter()
    for i, xy in enumerate(tqdm(placements, desc="placements", unit="ball")):
        bearing = math.degrees(math.atan2(xy[1], xy[0]))
        line = f"  {i:>2}{xy[0]:>+7.2f}{xy[1]:>+7.2f}{math.hypot(*xy):>6.2f}{bearing:>+6.0f}"
        for brake in (True, False):
            r = run_fetch(robot, xy, config, seed=i, seconds=args.fetch_seconds, brake=brake,
                          body_profile=meta.get("body_profile"))
            results[brake].append(r)
            t = f"{r.time_to_reach_s:.2f}" if r.reached else "-"
            line += (f" | {'':6}{'yes' if r.reached else 'NO':>6}{t:>7}{r.closest_distance_m:>8.3f}"
                     f"{r.overshoot_m:>6.2f}{r.ball_pushed_m:>6.2f}{r.falls:>5d}")
        tqdm.write(line)
    print(f"  ({time.perf_counter() - wall:.0f} s wall)")
    for brake in (True, False):
        rs = results[brake]
        times = [r.time_to_reach_s for r in rs if r.reached]
        push = np.array([r.ball_pushed_m for r in rs])
        over = np.array([r.overshoot_m for r in rs])
        print(f"  {'brake   ' if brake else 'no brake'}: reached {sum(r.reached for r in rs)}/{len(rs)}, "
              f"slowest {max(times) if times else float('nan'):.2f} s, falls {sum(r.falls for r in rs)}, "
              f"ball pushed {push.mean():.3f} +- {push.std():.3f} m (max {push.max():.2f}), "
              f"overshoot {over.mean():.2f} m (max {over.max():.2f})")


def main() -> None:
    args = parse_args()
    overrides = configs_from_options(args.config)
    if not args.skip_curves:
        curves = steering_curves(args, overrides)
        if args.plot is not None and curves:
            plot_curves(curves, args.plot)
    if args.hold_seconds > 0:
        heading_hold(args, overrides)
    if not args.skip_fetch:
        fetch_table(args, overrides)


if __name__ == "__main__":
    main()
