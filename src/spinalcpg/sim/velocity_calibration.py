"""Calibrating a config's velocity map on its robot (``spinalcpg calibrate``).

Two measurements, then the fits of :mod:`spinalcpg.brainstem.velocity_map`:

1. **Speed grid.** For every ``(freq_scale, amp_scale)`` of a grid, ``seeds`` rollouts of
   ``seconds`` with the heading held (:class:`~spinalcpg.brainstem.heading.HeadingController`,
   so a drifting gait does not circle): the forward speed (m/s, the trunk's velocity along
   its heading, mean after ``settle_s``), the cost of transport and the falls.
   :func:`~spinalcpg.brainstem.velocity_map.fit_speed_path` picks the monotonic path.
2. **Turning table.** At a few nodes of the path (speed levels), ``seeds`` rollouts at
   each held steering: the steady yaw rate (deg/s, the heading's slope after ``settle_s``,
   :func:`~spinalcpg.brainstem.heading.steady_turn`) and the falls;
   :func:`~spinalcpg.brainstem.velocity_map.fit_turn_table` makes it monotonic.

The rollouts run with the given reflexes (those the walk will use) and start perturbed
(``perturbation``) from seeds ``seed .. seed + seeds - 1``. The returned map's provenance
records the command, seeds, durations, grid, date and machine.
"""

from __future__ import annotations

import datetime
import os
import platform
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import MujocoBody
from spinalcpg.brainstem.heading import HeadingController, steady_turn
from spinalcpg.brainstem.velocity_map import VelocityMap, fit_speed_path, fit_turn_table
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.params import check_fields, param
from spinalcpg.progress import progress_bar
from spinalcpg.reflexes import make_reflexes, reflex_names
from spinalcpg.sim.rollout import run_rollout

#: Default grid of the speed measurement.
FREQ_SCALES = (0.4, 0.55, 0.7, 0.85, 1.0, 1.1)
AMP_SCALES = (0.25, 0.4, 0.55, 0.7, 0.85, 1.0)
#: Default steering values of the turning table (must include 0).
STEERINGS = (-1.0, -0.7, -0.4, -0.2, 0.0, 0.2, 0.4, 0.7, 1.0)
#: Fractions of the path's speed span at which the turning table is measured.
TURN_LEVELS = (0.0, 0.35, 0.7, 1.0)


@dataclass(frozen=True)
class CalibrationSettings:
    """How much a calibration measures.

    Attributes:
        seeds: rollouts per grid point [-, [1, 100]]; default 2.
        seed: the first seed [-, >= 0]; default 0.
        seconds: per rollout [s, [2, 600]]; default 10.
        settle_s: measured after this [s, [0, 60]]; default 3 (the amplitude matures in 1 s).
        perturbation: start perturbation [-, [0, 1]]; default 0.5.
    """

    seeds: int = param(2, "-", 1, 100, "rollouts per grid point", integer=True)
    seed: int = param(0, "-", 0, 2**31, "first seed", integer=True)
    seconds: float = param(10.0, "s", 2.0, 600.0, "per rollout")
    settle_s: float = param(3.0, "s", 0.0, 60.0, "measured after this")
    perturbation: float = param(0.5, "-", 0.0, 1.0, "start perturbation")

    def __post_init__(self) -> None:
        check_fields(self)
        if self.settle_s >= self.seconds - 1.0:
            raise ValueError(f"settle_s must be at least 1 s below seconds ({self.seconds:g}), got {self.settle_s!r}")


def calibrate_velocity(body: MujocoBody, cpg: SpinalCPG, settings: CalibrationSettings = CalibrationSettings(),  # noqa: B008
                       *, reflexes: str | Sequence[str] = "default", freq_scales: Sequence[float] = FREQ_SCALES,
                       amp_scales: Sequence[float] = AMP_SCALES, steerings: Sequence[float] = STEERINGS,
                       command: str = "", progress: bool = True) -> VelocityMap:
    """Measure and fit the velocity map of ``cpg`` on ``body`` (see the module docstring).

    Args:
        body, cpg: the robot and its CPG (reset by every rollout).
        settings: :class:`CalibrationSettings`.
        reflexes: the reflex set the walk will use (:func:`spinalcpg.reflexes.reflex_names`).
        freq_scales, amp_scales: the grid, each increasing, within the CPG's input ranges.
        steerings: the turning table's steering values, increasing, including 0.
        command: the command line that asked for it (for the provenance).
        progress: show a progress bar.

    Raises:
        ValueError: bad grids or settings, or a grid where nothing walks.
    """
    if not isinstance(settings, CalibrationSettings):
        raise ValueError(f"settings must be a CalibrationSettings, got {type(settings).__name__}")
    names = reflex_names(reflexes, body.name)
    freqs, amps, steer = (_increasing(name, values, low, high) for name, values, low, high in (
        ("freq_scales", freq_scales, 0.05, 3.0), ("amp_scales", amp_scales, 0.05, 2.0),
        ("steerings", steerings, -1.0, 1.0)))
    if 0.0 not in steer.tolist():
        raise ValueError(f"steerings must include 0, got {steer.tolist()}")
    seeds = list(range(settings.seed, settings.seed + settings.seeds))
    bar = progress_bar(total=len(seeds) * (len(freqs) * len(amps) + len(TURN_LEVELS) * len(steer)),
                       desc=f"{body.name} calibration", unit="run") if progress else None

    def rollouts(descending) -> list:
        out = []
        for seed in seeds:
            out.append(run_rollout(body, cpg, settings.seconds, seed, perturbation=settings.perturbation,
                                   descending=descending, reflexes=make_reflexes(names, body, cpg), record=True))
            if bar is not None:
                bar.update(1)
        return out

    speed = np.zeros((len(freqs), len(amps)))
    cost = np.full_like(speed, np.inf)
    fell = np.zeros(speed.shape, bool)
    for i, f in enumerate(freqs):
        for j, a in enumerate(amps):
            runs = rollouts(HeadingController(amp_scale=float(a), freq_scale=float(f)))
            speed[i, j] = np.mean([steady_turn(r.trace, settings.settle_s)[1] for r in runs])
            fell[i, j] = any(r.falls for r in runs)
            costs = [r.cost_of_transport for r in runs if r.cost_of_transport is not None]
            cost[i, j] = np.mean(costs) if costs else np.inf
    usable = ~fell & (speed > 0.0) & np.isfinite(cost)
    path = fit_speed_path(speed, usable, np.where(usable, cost, 0.0))
    path_speeds = np.array([speed[node] for node in path])

    span = path_speeds[-1] - path_speeds[0]
    level_nodes = sorted({int(np.argmin(np.abs(path_speeds - (path_speeds[0] + x * span)))) for x in TURN_LEVELS})
    yaw = np.zeros((len(level_nodes), len(steer)))
    turn_speed = np.zeros_like(yaw)
    turn_fell = np.zeros(yaw.shape, bool)
    for level, k in enumerate(level_nodes):
        f, a = freqs[path[k][0]], amps[path[k][1]]
        for m, s in enumerate(steer):
            runs = rollouts(Drive(steering=float(s), amp_scale=float(a), freq_scale=float(f)))
            turn_fell[level, m] = any(r.falls for r in runs)
            yaw[level, m], turn_speed[level, m] = np.mean([steady_turn(r.trace, settings.settle_s) for r in runs],
                                                          axis=0)
    if bar is not None:
        bar.close()
    fitted, max_steering = fit_turn_table(steer, yaw, turn_fell)
    return VelocityMap(
        speed_mps=path_speeds,
        freq_scale=np.array([freqs[i] for i, _ in path]),
        amp_scale=np.array([amps[j] for _, j in path]),
        turn_speed_mps=path_speeds[level_nodes],
        steering=steer, yaw_rate_dps=fitted, max_steering=max_steering,
        provenance={
            "method": "speed: grid of freq_scale x amp_scale with the heading held, the monotonic path of widest "
                      "speed span and lowest cost of transport through it; turning: held steering at speed "
                      "levels of the path, yaw rate made non-increasing in steering (pool adjacent violators)",
            "command": command, "seeds": seeds, "seconds": settings.seconds, "settle_s": settings.settle_s,
            "perturbation": settings.perturbation, "reflexes": list(names), "robot": body.name,
            "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
            "machine": machine_description(),
        },
        grid={"freq_scale": freqs.tolist(), "amp_scale": amps.tolist(), "speed_mps": speed.round(4).tolist(),
              "fell": fell.tolist(), "cost_of_transport": np.where(np.isfinite(cost), cost, -1.0).round(4).tolist(),
              "turn_yaw_rate_dps_measured": yaw.round(3).tolist(),
              "turn_speed_mps_measured": turn_speed.round(4).tolist(), "turn_fell": turn_fell.tolist()},
    )


def machine_description() -> str:
    """The machine, in words: CPU model, core count, OS (for provenance)."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            model = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), model)
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def _increasing(name: str, values: Sequence[float], low: float, high: float) -> np.ndarray:
    try:
        arr = np.array([float(v) for v in values])
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers, got {values!r}") from None
    if arr.size < 2 or not np.all(np.isfinite(arr)) or np.any(np.diff(arr) <= 0) or arr[0] < low or arr[-1] > high:
        raise ValueError(f"{name} must be at least 2 increasing numbers in [{low:g}, {high:g}], got {list(values)!r}")
    return arr
