"""Gymnasium's Ant body adapter (``gymnasium/envs/mujoco/assets/ant.xml``).

The model
    A 0.91 kg robot: a sphere trunk (``torso``, radius 0.25 m) and four legs
    along the diagonals, each a hip hinge about +z (``hip_*``, +-30 degrees) and
    an ``ankle_*`` hinge about a horizontal axis that tips the lower leg (the
    ``*_ankle_geom`` capsule, 0.57 m, the foot) down toward the floor (30 to 70
    degrees below horizontal). Every leg joint has an armature of 1 kg m^2 and a
    damping of 1 N m s/rad. Eight unnamed torque motors (gear 150, control +-1,
    i.e. +-150 N m) drive the joints. Physics: RK4 with a 0.01 s timestep
    (Gymnasium steps it 5 times per action: 0.05 s).

Forward and the legs
    Gymnasium rewards the Ant for +x, so forward is +x. The model's leg names do
    **not** say where the legs are (checked from the geometry at reset in
    ``tests/test_ant_body.py``):

    ======= ================== =========== ========= ========= ===================
    package model body         at (x, y)   hip       ankle     foot geom
    ======= ================== =========== ========= ========= ===================
    FL      ``front_left_leg`` (+0.2, +0.2) ``hip_1`` ``ankle_1`` ``left_ankle_geom``
    FR      ``right_back_leg`` (+0.2, -0.2) ``hip_4`` ``ankle_4`` ``fourth_ankle_geom``
    RL      ``front_right_leg`` (-0.2, +0.2) ``hip_2`` ``ankle_2`` ``right_ankle_geom``
    RR      ``back_leg``       (-0.2, -0.2) ``hip_3`` ``ankle_3`` ``third_ankle_geom``
    ======= ================== =========== ========= ========= ===================

Commands
    Joint layout with two joints per leg (:data:`spinalcpg.conventions.JOINTS_2`):
    ``[FL hip, FL knee, FR hip, ..., RR knee]``, values in [-1, 1]. The ankle is the
    ``knee`` (lift) channel. Each command becomes a joint-angle target

        hip target   = hip_sign  x hip_scale  x command
        ankle target = ankle_sign x (knee_neutral - knee_scale x command)

    with the signs below (:data:`HIP_SIGN`, :data:`ANKLE_SIGN`), which make the
    conventions hold on every leg (checked in simulation, ``tests/test_ant_body.py``):

    * ``hip`` + moves the foot rearward (-x): a positive hip angle turns the leg
      counter-clockwise seen from above, which moves a left foot rearward and a
      right foot forward; so the sign is +1 on the left legs, -1 on the right.
    * ``knee`` + lifts the foot: the ankle angle's magnitude is how far the lower
      leg tips below horizontal (``ankle_1`` and ``ankle_4`` range +30..+70
      degrees, ``ankle_2`` and ``ankle_3`` -70..-30: their axes are mirrored), so
      the foot rises as the magnitude shrinks; ``ANKLE_SIGN`` is +1 on the front
      legs, -1 on the rear legs, and ``knee_neutral`` is the standing tip angle.

PD control
    The motors are found by the joint they drive (``actuator_trnid``) and turned
    into position servos by :mod:`spinalcpg.bodies.joint_pd` (force limited to
    +-150 N m, control range = the joint range).

Standing pose
    Computed once: hips at 0, ankles at ``knee_neutral``, dropped from just above
    the floor with those targets held and settled for :data:`SETTLE_S`; every
    reset restores that settled state, centred at the origin facing +x, then
    applies the optional perturbation.

Falls
    :mod:`spinalcpg.bodies.falls` counts a fall below 0.45 x the standing height
    (about 0.5 m here, so 0.23 m) or with ``up_z < 0.3``. The trunk sphere's radius
    is 0.25 m, so for the Ant the height rule cannot fire (a trunk lying on the
    floor is at about 0.26 m): only a flip counts as a fall.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import mujoco
import numpy as np

from spinalcpg.bodies.base import MujocoBody, add_foot_sensors, centred_facing_forward, check_control_dt, package_folder
from spinalcpg.bodies.joint_pd import ServoChannel, make_position_servos
from spinalcpg.conventions import JOINTS_2, LEGS
from spinalcpg.params import check_number

#: Physics timestep of Gymnasium's ant.xml (s).
ANT_TIMESTEP: float = 0.01
#: Per package leg (LEGS order): the model's leg body, hip joint, ankle joint and foot geom.
LEG_ELEMENTS: dict[str, tuple[str, str, str, str]] = {
    "FL": ("front_left_leg", "hip_1", "ankle_1", "left_ankle_geom"),  # at (+0.2, +0.2)
    "FR": ("right_back_leg", "hip_4", "ankle_4", "fourth_ankle_geom"),  # at (+0.2, -0.2)
    "RL": ("front_right_leg", "hip_2", "ankle_2", "right_ankle_geom"),  # at (-0.2, +0.2)
    "RR": ("back_leg", "hip_3", "ankle_3", "third_ankle_geom"),  # at (-0.2, -0.2)
}
#: Hip command sign per leg (LEGS order): + turns a left leg's foot rearward when counter-clockwise.
HIP_SIGN: np.ndarray = np.array([+1.0, -1.0, +1.0, -1.0])
#: Ankle angle sign per leg (LEGS order): the sign of the ankle's range (tip below horizontal).
ANKLE_SIGN: np.ndarray = np.array([+1.0, +1.0, -1.0, -1.0])
#: Joint ranges of the model (rad): hip +-30 degrees; ankle tip 30..70 degrees below horizontal.
HIP_LIMIT: float = np.deg2rad(30.0)
ANKLE_TIP_RANGE: tuple[float, float] = (float(np.deg2rad(30.0)), float(np.deg2rad(70.0)))
#: Length of the lower leg (foot) capsule (m) and its radius (m): they set the standing height.
FOOT_LENGTH: float = 0.4 * np.sqrt(2.0)
FOOT_RADIUS: float = 0.08
#: Clearance (m) of the feet above the floor when the standing pose is dropped.
DROP_CLEARANCE: float = 0.02
#: Duration (s) of the settling of the standing pose.
SETTLE_S: float = 1.0


@dataclass(frozen=True)
class AntProfile:
    """Control settings of the Ant adapter.

    Attributes:
        control_dt: control period (s): how often joint targets change. Default 0.01
            (100 Hz, every physics step: a trot of 2-3 Hz gets 30-50 targets per
            cycle; Gymnasium's 0.05 would give 7-10). Valid: a whole multiple of the
            0.01 s physics timestep, in [0.01, 0.1].
        kp: PD stiffness of every joint (N m/rad). Default 400. Valid: (0, 2000].
            (The joints carry 1 kg m^2 of armature, so sqrt(kp) is the servo's
            natural frequency in rad/s.)
        kd: PD damping of every joint (N m s/rad), on top of the model's 1 N m s/rad.
            Default 20. Valid: [0, 200].
        hip_scale: hip angle per unit command (rad). Default 0.45. Valid: (0, 0.5236]
            (the hip range is +-30 degrees).
        knee_scale: ankle tip change per unit command (rad; + command lifts).
            Default 0.3. Valid: (0, 0.35], with ``knee_neutral +- knee_scale`` in
            the ankle's 30..70 degree range.
        knee_neutral: ankle tip below horizontal at command 0 (rad), the standing
            posture. Default 0.87 (50 degrees, trunk at about 0.5 m). Valid:
            [0.5236, 1.2217] (30 to 70 degrees).
    """

    control_dt: float = 0.01
    kp: float = 400.0
    kd: float = 20.0
    hip_scale: float = 0.45
    knee_scale: float = 0.3
    knee_neutral: float = 0.87

    def __post_init__(self) -> None:
        lo, hi = ANKLE_TIP_RANGE
        limits = {
            "kp": (0.0, 2000.0, True),
            "kd": (0.0, 200.0, False),
            "hip_scale": (0.0, HIP_LIMIT, True),
            "knee_scale": (0.0, 0.5 * (hi - lo), True),
            "knee_neutral": (lo, hi, False),
        }
        object.__setattr__(self, "control_dt", check_control_dt(self.control_dt, ANT_TIMESTEP))
        for name, (low, high, open_low) in limits.items():
            value = getattr(self, name)
            check_number(name, value, low, high, open_low)
            object.__setattr__(self, name, float(value))
        if self.knee_neutral - self.knee_scale < lo - 1e-9 or self.knee_neutral + self.knee_scale > hi + 1e-9:
            raise ValueError(
                f"knee_neutral +- knee_scale must stay in the ankle range [{lo:.4f}, {hi:.4f}] rad, got "
                f"knee_neutral={self.knee_neutral!r}, knee_scale={self.knee_scale!r}"
            )


def ant_xml_path() -> str:
    """The installed ``gymnasium/envs/mujoco/assets/ant.xml`` (found without importing gymnasium)."""
    path = os.path.join(package_folder("gymnasium", "the Ant"), "envs", "mujoco", "assets", "ant.xml")
    if not os.path.isfile(path):
        raise RuntimeError(f"the installed gymnasium has no Ant model at {path}")
    return path


def ant_spec() -> mujoco.MjSpec:
    """Gymnasium's ant.xml as shipped (the Ant on its flat floor), as a fresh ``mujoco.MjSpec``, with the
    foot contact sensors (:func:`~spinalcpg.bodies.base.add_foot_sensors`)."""
    return add_foot_sensors(mujoco.MjSpec.from_file(ant_xml_path()), AntBody.foot_geoms)


class AntBody(MujocoBody):
    """Gymnasium's Ant driven by joint-angle targets tracked by PD servos, per leg [hip, knee].

    Args:
        profile: PD gains, control period, joint scales and posture (:class:`AntProfile`).
        model: a compiled Ant model to use (it is modified), e.g. a scene of
            :mod:`spinalcpg.scenes`; :func:`ant_spec` compiled when None.

    Raises:
        RuntimeError: if gymnasium or its ant.xml is missing.
        ValueError: if the model lacks a joint, motor, geom or body the adapter needs.
    """

    name = "ant"
    layout = "joints"
    joints_per_leg = len(JOINTS_2)
    trunk_body = "torso"
    foot_geoms = tuple(LEG_ELEMENTS[leg][3] for leg in LEGS)
    state_joints = tuple(LEG_ELEMENTS[leg][1 + j] for leg in LEGS for j in range(len(JOINTS_2)))

    def __init__(self, profile: AntProfile = AntProfile(), model: mujoco.MjModel | None = None) -> None:
        if not isinstance(profile, AntProfile):
            raise ValueError(f"profile must be an AntProfile, got {type(profile).__name__}")
        if model is not None and not isinstance(model, mujoco.MjModel):
            raise ValueError(f"model must be a mujoco.MjModel, got {type(model).__name__}")
        self.profile = profile
        self.model = m = ant_spec().compile() if model is None else model
        self.control_dt = profile.control_dt
        p = profile
        channels = [ServoChannel(joint, p.kp, p.kd) for joint in self.state_joints]
        act_ids = make_position_servos(m, channels)  # motors found by the joint they drive
        if sorted(act_ids.tolist()) != list(range(m.nu)):
            raise ValueError("the Ant model's motors do not map one-to-one onto the 8 leg joints")
        n = len(self.state_joints)
        # ctrl[act_ids[c]] = bias[c] + gain[c] x command[c]
        gain = np.column_stack([HIP_SIGN * p.hip_scale, -ANKLE_SIGN * p.knee_scale]).ravel()
        bias = np.column_stack([np.zeros(len(LEGS)), ANKLE_SIGN * p.knee_neutral]).ravel()
        self._mix = np.zeros((m.nu, n))
        self._mix[act_ids, np.arange(n)] = gain
        self._bias = np.empty(m.nu)
        self._bias[act_ids] = bias
        self._joint_qpos_adr = m.jnt_qposadr[m.actuator_trnid[act_ids, 0]]
        self._settled_qpos = self._settle(bias)
        self._finish_init()

    def _reset_pose(self) -> None:
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = self._settled_qpos

    def _settle(self, targets: np.ndarray) -> np.ndarray:
        """The standing pose: joints at ``targets`` (command layout), dropped and settled; its qpos."""
        m = self.model
        d = mujoco.MjData(m)
        d.qpos[self._joint_qpos_adr] = targets
        d.qpos[2] = FOOT_LENGTH * np.sin(self.profile.knee_neutral) + FOOT_RADIUS + DROP_CLEARANCE
        d.ctrl[:] = self._bias
        for _ in range(int(round(SETTLE_S / m.opt.timestep))):
            mujoco.mj_step(m, d)
        return centred_facing_forward(d.qpos)
