"""Fetch: the robot walks to a ball with the ball chaser; what it measured.

A fetch run is one :func:`~spinalcpg.sim.rollout.run_rollout` of
``seconds`` (default 30) in a ball scene (:mod:`spinalcpg.scenes.builder`),
the robot starting at the origin facing +x, driven by a
:class:`~spinalcpg.brainstem.ball_chaser.BallChaser`. It runs the whole time
(the chaser keeps braking by the ball), so the push counts what happened after
the arrival too. Definitions (horizontal distances; the *ball distance* is the
chaser's, from the trunk's centre to the ball's nearest side, i.e. to its centre
less its radius):

* ``reached``: the ball distance fell below ``reach_m`` (0.35 m) at some step;
  ``time_to_reach_s`` is the first such time (None if never). (The Go2's head
  touches the 0.1 m ball at a ball distance of about 0.29 m.)
* ``closest_distance_m``: the smallest ball distance of the run (negative if
  the ball went under the trunk).
* ``overshoot_m``: how far the trunk went past the ball's starting point along
  the line from its own start to the ball, at most (>= 0; 0 if it never passed).
* ``ball_pushed_m``: the ball's displacement from its start at the end of the run.
* ``falls``: as everywhere (:mod:`spinalcpg.bodies.falls`); a fall ends the run.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from spinalcpg.brainstem.ball_chaser import DEFAULT_BRAKE, BallBrake, BallChaser
from spinalcpg.brainstem.heading import DEFAULT_GAINS, HeadingGains
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.reflexes import make_reflexes
from spinalcpg.scenes.builder import BallScene, make_ball_scene
from spinalcpg.sim.metrics import RolloutResult
from spinalcpg.sim.rollout import run_rollout

#: Ball distance (trunk centre to the ball's side) that counts as reaching the ball (m).
REACH_M = 0.35
#: Default duration of a fetch run (s).
FETCH_SECONDS = 30.0


@dataclass(frozen=True)
class FetchResult:
    """What one fetch run measured (see the module docstring for the definitions)."""

    robot: str
    seed: int
    ball_start_xy: tuple[float, float]
    brake: bool
    reached: bool
    time_to_reach_s: float | None
    closest_distance_m: float
    overshoot_m: float
    ball_pushed_m: float
    falls: int
    rollout: RolloutResult = field(compare=False, repr=False)
    ball_track: np.ndarray = field(compare=False, repr=False)

    def to_dict(self) -> dict:
        """The figures as a JSON-ready dict (with the rollout's metrics, without traces)."""
        out = asdict(self)
        out["rollout"] = self.rollout.to_dict()
        out.pop("ball_track")
        return out


def ball_placements(n: int, seed: int = 0, min_m: float = 3.0, max_m: float = 8.0) -> list[tuple[float, float]]:
    """``n`` ball positions (m) at uniform distances in [min_m, max_m] and uniform bearings, from ``seed``."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    if not (math.isfinite(min_m) and math.isfinite(max_m) and 0.0 < min_m <= max_m):
        raise ValueError(f"need 0 < min_m <= max_m, got min_m={min_m!r}, max_m={max_m!r}")
    u = np.random.default_rng(seed).random((n, 2))  # row k is placement k, whatever n
    distance = min_m + (max_m - min_m) * u[:, 0]
    bearing = math.pi * (2.0 * u[:, 1] - 1.0)
    return [(float(d * math.cos(b)), float(d * math.sin(b))) for d, b in zip(distance, bearing, strict=True)]


def run_fetch(
    robot: str,
    ball_xy,
    config: SpinalCPGConfig,
    *,
    seed: int = 0,
    seconds: float = FETCH_SECONDS,
    brake: bool = True,
    body_profile: dict | None = None,
    gains: HeadingGains = DEFAULT_GAINS,
    ball_brake: BallBrake = DEFAULT_BRAKE,
    perturbation: float = 0.5,
    reach_m: float = REACH_M,
    reflexes: str | tuple[str, ...] = "default",
    record: bool = False,
    progress: bool = False,
) -> FetchResult:
    """Walk ``robot`` to a ball resting at ``ball_xy`` (m) and measure it.

    Args:
        robot: a registered robot (``"go2"``, ``"dm-quadruped"``, ``"ant"``).
        ball_xy: ``(x, y)`` or ``"X,Y"`` (m, world); the robot starts at the origin facing +x.
        config: the CPG's parameters (e.g. ``presets.default_config(robot, "trot")[0]``).
        seed: seeds the start perturbation.
        seconds: run length (s), > 0; default 30.
        brake: use the proximity brake (False: full amplitude all the way, ``--no-brake``).
        body_profile: the body's profile fields (a config's ``body_profile`` metadata).
        gains: heading PID gains.
        ball_brake: the brake's parameters.
        perturbation: start perturbation 0..1 (see ``MujocoBody.reset``); default 0.5.
        reach_m: ball distance that counts as reached (m), > 0; default 0.35.
        reflexes: the reflexes (:func:`spinalcpg.reflexes.make_reflexes`: ``"default"``, as
            ``spinalcpg walk``; ``"none"``, ``"all"`` or names).
        record: keep the rollout's trace (``result.rollout.trace``).
        progress: show a progress bar.

    Raises:
        ValueError: for a bad robot, position, seconds, seed or reach distance.
    """
    if not (math.isfinite(reach_m) and reach_m > 0.0):
        raise ValueError(f"reach_m must be a finite number > 0 (m), got {reach_m!r}")
    scene = make_ball_scene(robot, ball_xy, profile=body_profile)
    cpg = SpinalCPG(scene.body.n_commands, scene.body.joints_per_leg, config)
    chaser = BallChaser(scene.ball_position, scene.ball_radius_m, gains, ball_brake if brake else None)
    track = _Track(scene, chaser)
    rollout = run_rollout(scene.body, cpg, seconds, seed, descending=track, perturbation=perturbation,
                          reflexes=make_reflexes(reflexes, scene.body, cpg),
                          stop_on_fall=True, record=record, progress=progress)
    track.add_final()
    return track.result(rollout, robot, seed, brake, reach_m)


class _Track:
    """The chaser, recording trunk and ball positions at every step."""

    def __init__(self, scene: BallScene, chaser: BallChaser) -> None:
        self.scene = scene
        self.chaser = chaser
        self.times: list[float] = []
        self.trunk: list[np.ndarray] = []
        self.ball: list[np.ndarray] = []

    def __call__(self, state):
        self.times.append(state.time)
        self.trunk.append(state.position[:2].copy())
        self.ball.append(self.scene.ball_position()[:2])
        return self.chaser(state)

    def add_final(self) -> None:
        body = self.scene.body
        self.times.append(float(body.data.time))
        self.trunk.append(body.state().position[:2].copy())
        self.ball.append(self.scene.ball_position()[:2])

    def result(self, rollout: RolloutResult, robot: str, seed: int, brake: bool, reach_m: float) -> FetchResult:
        t = np.array(self.times)
        trunk = np.array(self.trunk)
        ball = np.array(self.ball)
        start_ball = np.array(self.scene.ball_start_xy)
        distance = np.hypot(*(ball - trunk).T) - self.scene.ball_radius_m
        inside = np.flatnonzero(distance < reach_m)
        approach = start_ball - trunk[0]
        u = approach / max(float(np.hypot(*approach)), 1e-9)
        past = (trunk - start_ball) @ u
        return FetchResult(
            robot=robot,
            seed=int(seed),
            ball_start_xy=self.scene.ball_start_xy,
            brake=brake,
            reached=bool(inside.size),
            time_to_reach_s=float(t[inside[0]]) if inside.size else None,
            closest_distance_m=float(distance.min()),
            overshoot_m=max(0.0, float(past.max())),
            ball_pushed_m=float(np.hypot(*(ball[-1] - start_ball))),
            falls=rollout.falls,
            rollout=rollout,
            ball_track=np.column_stack([t, ball]),
        )
