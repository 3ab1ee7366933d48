"""Conditions a walk is tested or evolved under (terrain, pushes, friction, payload, start, delay,
reflexes, steering) and one rollout under them.

:class:`Conditions` holds everything a walk is tested under, :func:`parse_conditions` reads
one from a short spec (``boxes:0.06+kick:1.5``), and :func:`run_walk` runs one seed of it on a
body built in its scene (:meth:`Conditions.scene`: a random terrain is laid out by the same
seed as the start perturbation), with the reflexes for the body and its CPG and the kicks as
disturbances. ``spinalcpg walk``, ``spinalcpg robustness`` and the randomised fitness of
``spinalcpg evolve`` all go through it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from spinalcpg.bodies.base import STARTS, MujocoBody
from spinalcpg.bodies.registry import find_robot
from spinalcpg.brainstem.caution import CARE_REFLEXES, CAREFUL_ENTRY_S, CAREFUL_GAIT, TerrainCaution
from spinalcpg.brainstem.gait_choice import GaitSchedule, Repertoire
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.brainstem.velocity import VelocityController, check_velocity_command
from spinalcpg.brainstem.velocity_map import VelocityMap
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.gaits import gait_name
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.params import check_number
from spinalcpg.reflexes import GaitGated, make_reflexes, reflex_names, reflex_spec
from spinalcpg.reflexes.delay import MAX_DELAY_S
from spinalcpg.scenes import TERRAINS, Scene, parse_terrain
from spinalcpg.sim.disturbances import MAX_KICK_MPS, LateralKicks
from spinalcpg.sim.metrics import RolloutResult
from spinalcpg.sim.rollout import run_rollout

#: Keyed options of a condition spec -> (Conditions field, converter).
_OPTIONS = {"kick": ("kick_mps", float), "friction": ("friction", float), "payload": ("payload_kg", float),
            "delay": ("feedback_delay_s", float), "steering": ("steering", float)}


@dataclass(frozen=True)
class Conditions:
    """What a walk is tested under.

    Attributes:
        terrain: ``flat``, ``boxes:H``, ``rough:H``, ``slope:DEG``, ``stairs:H`` (H in m); default flat.
        kick_mps: lateral velocity kicks of this size every 3 s, alternating sides (m/s, [0, 10]); 0 none.
        friction: ground sliding friction ([0.05, 3]), or None for the model's.
        payload_kg: mass on the trunk (kg, [0, 500]); default 0.
        start: ``"upright"``, ``"random"`` (a random orientation, as dm_control's tasks start) or ``"back"``.
        feedback_delay_s: sensory delay of every control stage (s, [0, 1]); default 0.
        reflexes: ``"default"``, ``"all"``, ``"none"`` or names (see :mod:`spinalcpg.reflexes`), kept as a
            tuple of names (:func:`~spinalcpg.reflexes.reflex_spec`) in which ``default`` stands for the
            walking robot's defaults (:func:`~spinalcpg.reflexes.default_reflexes`, resolved by :meth:`reflex_names`).
        steering: held steering, [-1, 1], + turns right; default 0.
        hold_heading: the brainstem holds the start heading (from the IMU's yaw) by steering
            (:class:`~spinalcpg.brainstem.heading.HeadingController`); True excludes ``steering``; None (the
            default) is the walking robot's default (:attr:`spinalcpg.bodies.registry.Robot.hold_heading`) where
            no steering and no speed are commanded, else False (:meth:`holds_heading`).
        speed_mps: a commanded forward speed (m/s, [0, 10]), or None for the config's own
            drive: the brainstem follows it with the config's velocity map
            (:class:`~spinalcpg.brainstem.velocity.VelocityController`); excludes ``steering``
            and ``hold_heading``.
        yaw_rate_dps: with ``speed_mps``, a commanded yaw rate (deg/s, [-360, 360], + counter-clockwise).
        caution: terrain caution (:mod:`spinalcpg.brainstem.caution`): on ground that shakes or tilts
            the trunk, walk in the careful gait; default True (it acts where :func:`run_walk` is given
            a careful config, :func:`spinalcpg.presets.careful_config`, and no ``speed_mps``).
    """

    terrain: str = "flat"
    kick_mps: float = 0.0
    friction: float | None = None
    payload_kg: float = 0.0
    start: str = "upright"
    feedback_delay_s: float = 0.0
    reflexes: str | tuple[str, ...] = "default"
    steering: float = 0.0
    hold_heading: bool | None = None
    speed_mps: float | None = None
    yaw_rate_dps: float = 0.0
    caution: bool = True

    def __post_init__(self) -> None:
        parse_terrain(self.terrain)
        check_number("kick_mps", self.kick_mps, 0.0, MAX_KICK_MPS)
        check_number("feedback_delay_s", self.feedback_delay_s, 0.0, MAX_DELAY_S)
        check_number("steering", self.steering, -1.0, 1.0)
        if self.start not in STARTS:
            raise ValueError(f"start must be one of {STARTS}, got {self.start!r}")
        object.__setattr__(self, "reflexes", reflex_spec(self.reflexes))
        if not isinstance(self.caution, bool):
            raise ValueError(f"caution must be True or False, got {self.caution!r}")
        if self.hold_heading is not None and not isinstance(self.hold_heading, bool):
            raise ValueError(f"hold_heading must be True, False or None (the robot's), got {self.hold_heading!r}")
        if self.hold_heading and self.steering:
            raise ValueError(f"hold_heading and steering ({self.steering!r}) exclude each other")
        if self.speed_mps is None:
            if self.yaw_rate_dps != 0.0:
                raise ValueError(f"yaw_rate_dps ({self.yaw_rate_dps!r}) needs a speed_mps")
        else:
            check_velocity_command(self.speed_mps, self.yaw_rate_dps)
            if self.hold_heading or self.steering:
                raise ValueError(f"speed_mps ({self.speed_mps!r}) excludes steering and hold_heading")
        self.scene(0)  # checks friction and payload

    def holds_heading(self, robot: str | None) -> bool:
        """Whether the brainstem holds the start heading when ``robot`` walks these conditions."""
        if self.hold_heading is not None:
            return self.hold_heading
        entry = find_robot(robot)
        return entry is not None and entry.hold_heading and not self.steering and self.speed_mps is None

    def reflex_names(self, robot: str | None) -> tuple[str, ...]:
        """The reflexes these conditions switch on for ``robot`` (a registry name; ``default`` resolved)."""
        return reflex_names(self.reflexes, robot)

    def scene(self, seed: int) -> Scene:
        """The scene of seed ``seed`` (the terrain laid out by it)."""
        return Scene(terrain=self.terrain, terrain_seed=int(seed), friction=self.friction,
                     payload_kg=self.payload_kg)

    def label(self, robot: str | None = None) -> str:
        """A short description, e.g. ``boxes:0.06, kicks 1.5 m/s, reflexes load+posture`` (the heading and the
        reflexes as on ``robot``: :meth:`holds_heading`, :meth:`reflex_names`)."""
        parts = [self.terrain]
        if self.kick_mps:
            parts.append(f"kicks {self.kick_mps:g} m/s")
        if self.friction is not None:
            parts.append(f"friction {self.friction:g}")
        if self.payload_kg:
            parts.append(f"payload {self.payload_kg:g} kg")
        if self.start != "upright":
            parts.append(f"{self.start} start")
        if self.feedback_delay_s:
            parts.append(f"delay {1000 * self.feedback_delay_s:g} ms")
        if self.steering:
            parts.append(f"steering {self.steering:+g}")
        if self.holds_heading(robot):
            parts.append("heading held")
        if self.speed_mps is not None:
            parts.append(f"command {self.speed_mps:g} m/s, {self.yaw_rate_dps:+g} deg/s")
        parts.append("reflexes " + ("+".join(self.reflex_names(robot)) or "none"))
        if not self.caution:
            parts.append("no caution")
        return ", ".join(parts)


def parse_conditions(spec: str, reflexes: str | tuple[str, ...] = "default") -> Conditions:
    """The :class:`Conditions` of a spec: ``+``-joined parts, each a terrain (``flat``, ``boxes:H``,
    ``rough:H``, ``slope:DEG``, ``stairs:H``) or ``kick:MPS``, ``friction:MU``, ``payload:KG``,
    ``delay:S``, ``steering:X``; e.g. ``boxes:0.06+kick:1.5``. ValueError naming a bad part."""
    if not isinstance(spec, str) or not spec:
        raise ValueError(f"condition spec must be a non-empty string, got {spec!r}")
    fields: dict = {"reflexes": reflexes}
    for part in spec.split("+"):
        key, _, value = part.partition(":")
        if key in TERRAINS:
            if "terrain" in fields:
                raise ValueError(f"condition spec {spec!r} names two terrains")
            fields["terrain"] = part
        elif key in _OPTIONS and value:
            name, convert = _OPTIONS[key]
            try:
                fields[name] = convert(value)
            except ValueError:
                raise ValueError(f"condition {key} needs a number, got {value!r} in {spec!r}") from None
        else:
            raise ValueError(f"unknown condition {part!r} in {spec!r}: a terrain ({', '.join(TERRAINS)}) "
                             f"or one of {', '.join(k + ':VALUE' for k in _OPTIONS)}")
    return Conditions(**fields)


def run_walk(body: MujocoBody, cpg: SpinalCPG, conditions: Conditions, seconds: float, seed: int, *,
             perturbation: float = 0.5, velocity: VelocityMap | None = None,
             repertoire: Repertoire | None = None, gait_schedule: Sequence[tuple[float, str]] | None = None,
             reflex_gains: Mapping[str, object] | None = None, careful: SpinalCPGConfig | None = None,
             **rollout_kwargs) -> RolloutResult:
    """One rollout of ``body`` and ``cpg`` (built in ``conditions.scene(seed)``) under ``conditions``.

    ``velocity``: the config's velocity map (:func:`spinalcpg.presets.velocity_map`), needed when the
    conditions command a speed, unless ``repertoire`` (:func:`spinalcpg.presets.gait_repertoire`) is
    given: then the gait follows the commanded speed (``--gait auto``,
    :class:`~spinalcpg.brainstem.gait_choice.AutoGaitController`). ``gait_schedule``: ``(time s, gait)``
    changes of gait over the walk (:class:`~spinalcpg.brainstem.gait_choice.GaitSchedule`; the gaits
    from ``repertoire``). ``reflex_gains``: gains of some reflexes instead of their defaults
    (:func:`~spinalcpg.reflexes.make_reflexes`). ``careful``: the careful gait's config
    (:func:`spinalcpg.presets.careful_config`, same body): with ``conditions.caution`` and no speed
    command (the velocity map is the fast gait's) the drive names it while the ground shakes or tilts
    the trunk (:class:`~spinalcpg.brainstem.caution.TerrainCaution`,
    the repertoire's :data:`~spinalcpg.brainstem.caution.CAREFUL_GAIT`), with the
    :data:`~spinalcpg.brainstem.caution.CARE_REFLEXES` on while it does. ``rollout_kwargs`` go to
    :func:`~spinalcpg.sim.rollout.run_rollout` (``record``, ``on_step``, ...).
    """
    disturbances = [LateralKicks(conditions.kick_mps)] if conditions.kick_mps else []
    if (gait_schedule is not None or (conditions.speed_mps is not None and velocity is None)) and repertoire is None:
        raise ValueError("repertoire: a gait schedule or a speed command without a velocity map needs the "
                         "robot's gait repertoire (presets.gait_repertoire)")
    if conditions.speed_mps is not None:
        if velocity is None:
            drive = repertoire.controller(conditions.speed_mps, conditions.yaw_rate_dps)
        else:
            drive = VelocityController(velocity, conditions.speed_mps, conditions.yaw_rate_dps)
    else:
        drive = HeadingController() if conditions.holds_heading(body.name) else Drive(steering=conditions.steering)
    if gait_schedule is not None:
        drive = GaitSchedule(gait_schedule, drive)
    gaits, entry_s = None if repertoire is None else dict(repertoire.configs), None
    names, care = conditions.reflex_names(body.name), ()
    if careful is not None and conditions.caution and conditions.speed_mps is None:
        # the config a reset returns to, not the one the last rollout ended in (a CPG walked again after a
        # rollout that ended careful would otherwise take its careful gait for its fast one)
        home = gait_name(cpg.home_config.phase_offsets) or "own"
        gaits = {home: cpg.home_config, **(gaits or {}), CAREFUL_GAIT: careful}
        drive, entry_s = TerrainCaution(home, body.control_dt, drive), {CAREFUL_GAIT: CAREFUL_ENTRY_S}
        care = tuple(n for n in CARE_REFLEXES if n not in names)
    reflexes = [GaitGated(r, {CAREFUL_GAIT}) if r.name in care else r
                for r in make_reflexes(names + care, body, cpg, reflex_gains)]
    return run_rollout(body, cpg, seconds, seed, perturbation=perturbation, descending=drive, gaits=gaits,
                       gait_entry_s=entry_s, reflexes=reflexes, disturbances=disturbances,
                       start=conditions.start, feedback_delay_s=conditions.feedback_delay_s, **rollout_kwargs)
