"""The robot registry: the one place that names the robots.

Adding a robot is one module in :mod:`spinalcpg.bodies` (its adapter, profile and
model loader) plus one :class:`Robot` entry in :data:`ROBOTS` below. Everything
else (the CLI's ``--robot``, the scenes, evolution's genes, the plots, the
Gymnasium ids, the shipped presets ``presets/data/<name>_<gait>.json``) reads it
from here. Entries name their module and classes as strings, so reading the
registry imports neither MuJoCo nor the robot models.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

#: An evolution gene as plain numbers: ``(profile field, low, high)`` or
#: ``(profile field, low, high, index)`` for one element of a per-joint field.
GeneSpec = tuple


@dataclass(frozen=True)
class Robot:
    """One registered robot.

    Attributes:
        name: the robot's name on the command line and in file names (``go2``).
        title: a one-line description for help texts.
        module: the adapter's module (``spinalcpg.bodies.go2``).
        body_class: the adapter class in ``module`` (a :class:`~spinalcpg.bodies.base.MujocoBody`).
        profile_class: its profile dataclass in ``module`` (PD gains, scales, control period).
        spec_function: the function in ``module`` returning the robot's ``mujoco.MjSpec``
            on its own flat floor (the scenes add terrain and a ball to it).
        env_id: its Gymnasium id (registered by ``import spinalcpg``).
        profile_genes: profile fields that evolution searches by default.
        scale_genes: joint-scale fields that ``evolve --joint-scales`` adds.
        righting: its roll-over program for the righting reflex, as plain numbers:
            ``(reach, period_s, back x 6, side x 6, rock x 6)`` (see
            :meth:`~spinalcpg.reflexes.righting.RightingGains.from_program`); empty for the reflex's defaults.
        reflexes: the reflexes on by default on this robot (``--reflexes default``; names of
            :data:`spinalcpg.reflexes.REFLEXES`); empty for the package's
            :data:`~spinalcpg.reflexes.DEFAULT_REFLEXES`.
        hold_heading: whether the brainstem holds the start heading (the IMU's yaw) by default where a walk
            commands no steering and no speed (:class:`~spinalcpg.sim.conditions.Conditions`, ``spinalcpg walk``).
    """

    name: str
    title: str
    module: str
    body_class: str
    profile_class: str
    spec_function: str
    env_id: str
    profile_genes: tuple[GeneSpec, ...] = ()
    scale_genes: tuple[GeneSpec, ...] = ()
    righting: tuple[float, ...] = ()
    reflexes: tuple[str, ...] = ()
    hold_heading: bool = False

    def _attr(self, name: str):
        return getattr(importlib.import_module(self.module), name)

    @property
    def body_type(self) -> type:
        """The adapter class (imports its module)."""
        return self._attr(self.body_class)

    @property
    def profile_type(self) -> type:
        """The profile dataclass (imports its module)."""
        return self._attr(self.profile_class)

    def model_spec(self):
        """A fresh ``mujoco.MjSpec`` of the robot on its flat floor (imports its module)."""
        return self._attr(self.spec_function)()


ROBOTS: dict[str, Robot] = {
    entry.name: entry
    for entry in (
        Robot(
            name="go2",
            title="Unitree Go2 (MuJoCo Menagerie), 3 joints per leg, torque motors as PD servos",
            module="spinalcpg.bodies.go2", body_class="Go2Body", profile_class="Go2Profile",
            spec_function="go2_spec", env_id="spinalcpg/Go2-v0",
            profile_genes=(("kp", 20.0, 200.0), ("kd", 0.2, 6.0)),
            scale_genes=(("joint_scale", 0.3, 1.0, 1), ("joint_scale", 0.3, 1.0, 2)),
            # the roll-over program found by `spinalcpg righting --robot go2 --generations 30 --popsize 12
            # --starts 16` (seeds 1000-1015), refined by `... --generations 12 --popsize 10 --starts 40
            # --sigma 0.15` (seeds 1000-1039); README, "Righting"
            righting=(4.5, 2.196,  # reach, period_s
                      4.378, -0.232, 2.424, 3.773, 1.482, 2.601,  # back
                      -2.343, 0.438, 2.646, -3.866, 2.065, 4.036,  # side
                      3.905, -3.977, -3.982, 4.478, -3.643, -1.6),  # rock
        ),
        Robot(
            name="dm-quadruped",
            title="dm_control suite quadruped, tendons [yaw, lift, extend] per leg, position servos",
            module="spinalcpg.bodies.dm_quadruped", body_class="DmQuadrupedBody",
            profile_class="DmQuadrupedProfile", spec_function="dm_quadruped_spec",
            env_id="spinalcpg/DmQuadruped-v0",
            profile_genes=(("yaw_neutral", -0.3, 0.0), ("yaw_scale", 0.2, 0.7), ("extend_yaw", 0.0, 0.6),
                           ("lift_neutral", 0.0, 0.12)),
            scale_genes=(("lift_scale", 0.5, 1.0), ("extend_scale", 0.3, 0.79)),
            # the roll-over program: an open-loop rocking per actuator found by CMA-ES with the robot on its
            # back (a scratch search, 55 generations of 16, rolls -0.3, 0, +0.3 rad) mapped onto the program's
            # poses, refined by `spinalcpg righting --robot dm-quadruped --reach 1.67 --sigma 0.15
            # --generations 20 --popsize 12 --starts 16` (seeds 1000-1015), then, with the stand below up_z 0.8,
            # `... --sigma 0.2 --generations 30 --popsize 12 --starts 20` (seeds 1000-1019), then `... --from
            # <that output> --sigma 0.12 --generations 30 --popsize 12 --starts 20` (the same seeds), then
            # `... --sigma 0.12 --generations 30 --popsize 12 --starts 20 --deadline 2.2` from the registry's
            # (the same seeds, righted within 2.2 s: 18 of 20); README, "Righting"
            righting=(1.67, 1.093,  # reach, period_s
                      # back
                      -1.231, 0.551, 0.165, -1.417, -1.627, -0.084, -1.668, -0.722, 1.533, 1.655, -1.174, 0.533,
                      # side
                      -1.089, 0.821, -0.641, -1.203, -1.392, 1.389, -0.52, 0.415, 1.235, 1.473, -1.63, 0.943,
                      # rock
                      -0.215, 1.525, 1.294, 0.717, -0.567, 0.626, 0.492, 0.762, 0.339, -0.158, -0.536, 0.67,
                      # rock_cos
                      -1.122, -0.414, 1.647, -0.885, 0.02, 1.669, -0.1, -0.611, -0.824, 1.264, 0.875, 0.606),
            # load and slope adaptation on too: stairs of 5 cm 7 -> 10 of 10, no cell of the robustness table
            # lost, every gait's verdict kept (README, "Per-robot defaults")
            reflexes=("posture", "sway", "support", "righting"),
            # open loop it turns downhill on a climb (-0.56 m/s along its start heading on 15 deg); held, it climbs
            # at 1.71, and no cell of its robustness table loses a run (README, "Per-robot defaults")
            hold_heading=True,
        ),
        Robot(
            name="ant",
            title="Gymnasium's Ant (ant.xml), 2 joints per leg [hip, knee], torque motors as PD servos",
            module="spinalcpg.bodies.ant", body_class="AntBody", profile_class="AntProfile",
            spec_function="ant_spec", env_id="spinalcpg/Ant-v0",
            profile_genes=(("kp", 150.0, 1000.0), ("kd", 5.0, 40.0), ("knee_neutral", 0.75, 0.95)),
            scale_genes=(("hip_scale", 0.25, 0.52), ("knee_scale", 0.1, 0.27)),
        ),
    )
}


def robot_names() -> tuple[str, ...]:
    """The registered robot names, in registration order."""
    return tuple(ROBOTS)


def find_robot(name) -> Robot | None:
    """The registry entry of ``name``, or None for a body the registry does not name (a user's own, whose
    per-robot defaults are then the package's)."""
    return ROBOTS.get(name) if isinstance(name, str) else None


def get_robot(name: str) -> Robot:
    """The registry entry of ``name``.

    Raises:
        ValueError: naming the robot and the registered ones when ``name`` is not registered.
    """
    try:
        return ROBOTS[name]
    except (KeyError, TypeError):
        raise ValueError(f"robot must be one of {list(ROBOTS)}, got {name!r}") from None
