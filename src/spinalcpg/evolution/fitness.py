"""Fitness of a genome: rollouts on a few seeds, scored from their RolloutResult.

The score of one rollout (higher is better, in m/s-like units)::

    score = v - w_fall * falls - w_drift * drift / T - w_heading * |heading| / T
              - w_cot * max(0, CoT - cot_target) - w_gait * lag_error

with ``v`` the mean forward speed (m/s; the rollout stops at the first fall,
so a fall also costs the distance not walked), ``drift`` the lateral drift (m),
``heading`` the heading change (rad), ``T`` the duration (s) and ``CoT`` the
mechanical cost of transport, capped at ``NO_MOVE_COT`` (which a robot that
did not move gets), so that a robot that barely moves is not scored on the
blow-up of energy / tiny distance, and ``lag_error`` the largest distance (cycles,
[0, 0.5]; 0.5 where the feet make no rhythm) of the footfall lags measured from the
foot contacts from those of the config's phase offsets (:mod:`spinalcpg.sim.footfalls`):
with ``w_gait`` > 0 the gait must make its own footfall pattern. A genome's fitness is the mean score over its rollouts:
each seed starts from a randomly perturbed state (``perturbation``) under every one of the
task's :class:`~spinalcpg.sim.conditions.Conditions` (flat ground and no reflexes by default;
randomised terrain, kicks, friction, payload and reflexes for a robust gait), a random
terrain laid out as one of the task's ``layouts`` (default :data:`TERRAIN_LAYOUTS`) layouts picked by the seed.

:func:`evaluate_genome` is a pure function of ``(task, x, seeds)``: the same
arguments give the same scores on any backend and in any process.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.evolution.genome import Genome
from spinalcpg.scenes import Scene
from spinalcpg.scenes.builder import body_on, scene_spec
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.sim.footfalls import SETTLE_S, footfall_lags, lag_error, period_from_phases

#: CoT charged to a rollout that did not move (no path to divide by), and the cap of every CoT.
NO_MOVE_COT = 10.0
#: Score of a genome that decodes to an invalid profile or config.
INVALID_SCORE = -10.0
#: Random terrains of a run are laid out in this many ways by default (picked by the rollout's seed), so
#: that each process compiles each scene once and reuses it. A gait evolved on few layouts can fit them
#: (a careful trot evolved on 4 box fields kept its heading on them and wandered on others), so a run
#: may ask for more (``RolloutTask.layouts``; a scene not cached costs a compile, about 0.2 s for the Go2).
TERRAIN_LAYOUTS = 4
#: Compiled scene models kept per process (a Go2 on boxes is about 40 MB).
MODEL_CACHE_SIZE = 16
#: Flat ground, no reflexes, the heading free: the fitness of a plain run.
PLAIN = (Conditions(reflexes="none", hold_heading=False),)
#: Metrics of RolloutResult averaged into a genome's record.
METRIC_KEYS = ("mean_forward_speed_mps", "distance_m", "lateral_drift_m", "heading_change_deg",
               "falls", "cost_of_transport", "energy_j", "footfall_lag_error")


@dataclass(frozen=True)
class FitnessWeights:
    """Weights of the fitness terms (see the module docstring).

    Attributes:
        fall: per fall (m/s). Default 1.0. Valid: >= 0.
        drift: per m/s of lateral drift rate. Default 1.0. Valid: >= 0.
        heading: per rad/s of heading change rate. Default 1.0. Valid: >= 0.
        cot: per unit of CoT above ``cot_target`` (m/s). Default 0.0 (CoT ignored). Valid: >= 0.
        cot_target: CoT below which energy is free (-). Default 0.0 (a plain
            linear CoT term). Valid: >= 0.
        gait: per cycle of footfall lag error (m/s per cycle). Default 0.0 (footfalls ignored). Valid: >= 0.
    """

    fall: float = 1.0
    drift: float = 1.0
    heading: float = 1.0
    cot: float = 0.0
    cot_target: float = 0.0
    gait: float = 0.0

    def __post_init__(self) -> None:
        for name, value in ((f.name, getattr(self, f.name)) for f in dataclasses.fields(self)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"fitness weight {name} must be a finite number >= 0, got {value!r}")

    def score(self, metrics: dict) -> float:
        """The score of one rollout's ``RolloutResult.to_dict()``."""
        duration = metrics["duration_s"]
        cot = metrics["cost_of_transport"]
        cot = NO_MOVE_COT if cot is None else min(cot, NO_MOVE_COT)
        return (metrics["mean_forward_speed_mps"]
                - self.fall * metrics["falls"]
                - self.drift * metrics["lateral_drift_m"] / duration
                - self.heading * abs(math.radians(metrics["heading_change_deg"])) / duration
                - self.cot * max(0.0, cot - self.cot_target)
                - self.gait * metrics.get("footfall_lag_error", 0.0))


@dataclass(frozen=True)
class RolloutTask:
    """What every rollout of a run shares (picklable, sent to the workers).

    Attributes:
        robot: a registered robot name (:mod:`spinalcpg.bodies.registry`).
        genome: the genome (holds the base config and profile).
        seconds: rollout length (s), > 0.
        perturbation: start perturbation scale 0..1 (``MujocoBody.reset``).
        weights: fitness weights.
        conditions: every seed runs once under each (default: flat ground, no reflexes).
        layouts: random terrains are laid out in this many ways, picked by the rollout's seed (>= 1;
            default :data:`TERRAIN_LAYOUTS`).
        fast_config: None (default), or the gait whose *careful* gait the genome is: every rollout then
            walks ``fast_config`` with terrain caution (:mod:`spinalcpg.brainstem.caution`) and the
            decoded config as its careful gait, as ``spinalcpg walk`` walks the default trot.
    """

    robot: str
    genome: Genome
    seconds: float
    perturbation: float
    weights: FitnessWeights
    conditions: tuple[Conditions, ...] = PLAIN
    layouts: int = TERRAIN_LAYOUTS
    fast_config: SpinalCPGConfig | None = None


def evaluate_genome(task: RolloutTask, x: np.ndarray, seeds: tuple[int, ...]) -> list[tuple[float, dict | None]]:
    """``(score, metrics)`` of one rollout of genome ``x`` per start seed in ``seeds`` and condition of
    the task (seed-major).

    A genome whose decoded config or profile is invalid scores
    :data:`INVALID_SCORE` with metrics None on every rollout.
    """
    runs = [(int(seed), c) for seed in seeds for c in task.conditions]
    try:
        config, profile = task.genome.decode(x)
        # refuses a bad profile before any rollout
        first = _make_body(task.robot, profile, _scene(*runs[0], task.layouts))
    except ValueError:
        return [(INVALID_SCORE, None)] * len(runs)
    careful = None
    if task.fast_config is not None:  # the genome is the careful gait of the fast one
        config, careful = task.fast_config, config
    cpg = SpinalCPG(first.n_commands, first.joints_per_leg, config)  # every rollout resets it
    out = []
    for k, (seed, conditions) in enumerate(runs):
        # one body at a time: each holds its own copy of a scene model (tens of MB on a terrain)
        body = first if k == 0 else _make_body(task.robot, profile, _scene(seed, conditions, task.layouts))
        result = run_walk(body, cpg, conditions, task.seconds, seed, perturbation=task.perturbation,
                          stop_on_fall=True, record=task.weights.gait > 0.0, careful=careful)
        metrics = result.to_dict()
        if result.trace is not None:
            metrics["footfall_lag_error"] = _footfall_lag_error(result.trace, config.phase_offsets)
        out.append((task.weights.score(metrics), metrics))
    return out


def _footfall_lag_error(trace, offsets) -> float:
    """The trace's footfall lag error against ``offsets`` (cycles); 0.5 (the largest) where undefined."""
    lags = footfall_lags(trace.time_s, trace.foot_contacts, period_from_phases(trace.time_s, trace.phases),
                         settle_s=min(SETTLE_S, 0.25 * trace.time_s[-1]))
    error = lag_error(lags, offsets)
    return 0.5 if math.isnan(error) else error


def mean_metrics(runs: list[dict | None]) -> dict | None:
    """Mean of :data:`METRIC_KEYS` over a genome's rollouts (falls summed); None if any is invalid."""
    if any(r is None for r in runs):
        return None
    out = {}
    for key in METRIC_KEYS:
        values = [r.get(key) for r in runs]
        if key == "falls":
            out[key] = int(sum(values))
        elif any(v is None for v in values):
            out[key] = None
        else:
            out[key] = float(np.mean(values))
    out["lateral_drift_percent"] = 100.0 * out["lateral_drift_m"] / max(abs(out["distance_m"]), 1e-9)
    out["rollouts"] = len(runs)
    return out


def _scene(seed: int, conditions: Conditions, layouts: int) -> Scene:
    """The scene of one rollout: its terrain laid out as one of ``layouts`` layouts, picked by ``seed``."""
    return conditions.scene(seed % layouts)


def _make_body(robot: str, profile: dict, scene: Scene):
    """The body with ``profile`` in ``scene``; each scene's model is compiled once per process (and copied per body)."""
    model, grid = _scene_model(robot, scene)
    return body_on(robot, copy.deepcopy(model), grid, profile)


@functools.lru_cache(maxsize=MODEL_CACHE_SIZE)
def _scene_model(robot: str, scene: Scene):
    spec, grid = scene_spec(robot, scene)
    return spec.compile(), grid
