"""The Unitree Go2 body adapter (MuJoCo Menagerie ``unitree_go2``).

Commands are in the package's joint layout (see :mod:`spinalcpg.conventions`):
``[FL abd, FL hip, FL knee, FR abd, ..., RR knee]``, values in [-1, 1]. Each
becomes a joint-angle target

    target = home + sign x joint_scale x command

around the ``home`` keyframe (abduction 0, thigh 0.9 rad, calf -1.8 rad), with
the per-leg signs below, which make the conventions hold on every leg (checked
in simulation, see ``tests/test_go2_body.py``):

* ``abd`` (``*_hip_joint``, axis +x): +1 on the left legs, -1 on the right legs
  (the foot moves away from the midline on both sides, i.e. mirrored);
* ``hip`` (``*_thigh_joint``, axis +y): +1 (a positive thigh angle swings the foot
  rearward, toward -x);
* ``knee`` (``*_calf_joint``, axis +y): -1 (a more negative calf angle flexes the
  knee and pulls the foot up toward the hip).

Targets are clipped to the joint ranges.

PD control. The model's twelve torque motors (found by name: ``FL_hip``,
``FL_thigh``, ``FL_calf``, ...; the menagerie lists them FR, FL, RR, RL) are
turned, inside this adapter's copy of the model, into MuJoCo position servos
(:mod:`spinalcpg.bodies.joint_pd`):
``gainprm[0] = kp``, ``biasprm[:3] = [0, -kp, -kd]`` (affine bias), force
limited to the motor's original torque range (+-23.7 N m abduction and thigh,
+-45.43 N m calf), control range = the joint range. MuJoCo therefore evaluates
``tau = clip(kp (target - q) - kd qdot)`` at every physics step (500 Hz for the
0.002 s timestep), while the targets change only once per control period
(:attr:`Go2Profile.control_dt`). The derivative term acts on the joint velocity
alone (the target's velocity is not fed forward).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np

from spinalcpg.bodies.base import MujocoBody, add_foot_sensors, check_control_dt
from spinalcpg.bodies.joint_pd import ServoChannel, make_position_servos
from spinalcpg.conventions import JOINTS_3, LEG_SIDE, LEGS

#: Physics timestep of the menagerie Go2 scene (s).
GO2_TIMESTEP: float = 0.002

#: Model joint suffix for each command joint.
_JOINT_SUFFIX = {"abd": "hip_joint", "hip": "thigh_joint", "knee": "calf_joint"}
#: Model actuator suffix for each command joint.
_ACTUATOR_SUFFIX = {"abd": "hip", "hip": "thigh", "knee": "calf"}
#: Command sign per joint type before mirroring (abd is multiplied by the leg side).
_BASE_SIGN = {"abd": 1.0, "hip": 1.0, "knee": -1.0}


def _triple(name: str, value: object) -> tuple[float, float, float]:
    """``value`` as a (abd, hip, knee) float triple; a scalar applies to all three.

    Each must be a number: strings and booleans are refused (ValueError naming ``name``).
    """
    items = (value,) * 3 if np.isscalar(value) else value
    try:
        items = tuple(items)  # type: ignore[arg-type]
    except TypeError:
        items = ()
    if len(items) != 3 or not all(_is_number(v) for v in items):
        raise ValueError(f"{name} must be a number or 3 numbers (abd, hip, knee), got {value!r}")
    return tuple(float(v) for v in items)  # type: ignore[return-value]


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


@dataclass(frozen=True)
class Go2Profile:
    """Control settings of the Go2 adapter.

    Per-joint-type fields take one number (all joints) or three, in the order
    (abd, hip, knee); they are stored as 3-tuples.

    Attributes:
        kp: PD stiffness (N m/rad). Default (150, 150, 150) (hand-tuned for a fast trot;
            stiffness matters more than the waveform on the Go2). Valid: each in (0, 1000].
        kd: PD damping (N m s/rad). Default (2.5, 2.5, 2.5). Valid: each in [0, 50].
            (The model adds its own passive joint damping of 2 N m s/rad.)
        control_dt: control period (s): how often joint targets change. Default 0.01
            (100 Hz). Valid: a whole multiple of the 0.002 s physics timestep, in
            [0.002, 0.1].
        joint_scale: joint-angle change per unit command (rad), for (abd, hip, knee).
            Default (0.3, 0.6, 0.6). Valid: each in (0, 1.5].
    """

    kp: float | tuple[float, float, float] = (150.0, 150.0, 150.0)
    kd: float | tuple[float, float, float] = (2.5, 2.5, 2.5)
    control_dt: float = 0.01
    joint_scale: float | tuple[float, float, float] = (0.3, 0.6, 0.6)

    def __post_init__(self) -> None:
        kp = _triple("kp", self.kp)
        kd = _triple("kd", self.kd)
        scale = _triple("joint_scale", self.joint_scale)
        for name, values, lo, hi, lo_open in (
            ("kp", kp, 0.0, 1000.0, True),
            ("kd", kd, 0.0, 50.0, False),
            ("joint_scale", scale, 0.0, 1.5, True),
        ):
            for v in values:
                bad_lo = v <= lo if lo_open else v < lo
                if not np.isfinite(v) or bad_lo or v > hi:
                    bracket = "(" if lo_open else "["
                    raise ValueError(
                        f"{name} must be in {bracket}{lo:g}, {hi:g}] (each of abd, hip, knee), "
                        f"got {getattr(self, name)!r}"
                    )
        dt = check_control_dt(self.control_dt, GO2_TIMESTEP)
        object.__setattr__(self, "kp", kp)
        object.__setattr__(self, "kd", kd)
        object.__setattr__(self, "joint_scale", scale)
        object.__setattr__(self, "control_dt", dt)


def go2_spec() -> mujoco.MjSpec:
    """The menagerie Go2's default scene (the robot on a flat floor) as a fresh ``mujoco.MjSpec``,
    with the foot contact sensors (:func:`~spinalcpg.bodies.base.add_foot_sensors`).

    Raises:
        RuntimeError: if ``mujoco_menagerie`` is missing or cannot produce the model
            (for example ``MENAGERIE_ROOT`` points to a folder without ``unitree_go2``).
    """
    try:
        import mujoco_menagerie

        spec = mujoco_menagerie.get("unitree_go2").spec()
    except Exception as exc:  # noqa: BLE001 -- any failure means the same thing to the user
        raise RuntimeError(
            "the Unitree Go2 model could not be loaded via mujoco_menagerie.get('unitree_go2').spec(): "
            f"{type(exc).__name__}: {exc}. Install mujoco-menagerie with network access, or set "
            "MENAGERIE_ROOT to a folder that contains unitree_go2/ (an offline copy of the menagerie)."
        ) from exc
    return add_foot_sensors(spec, Go2Body.foot_geoms)


class Go2Body(MujocoBody):
    """The Unitree Go2 driven by joint-angle targets tracked by PD servos.

    Args:
        profile: PD gains, control period and joint scales (:class:`Go2Profile`).
        model: a compiled Go2 model to use (it is copied, then modified), e.g. a scene
            of :mod:`spinalcpg.scenes`; :func:`go2_spec` compiled when None.

    Raises:
        RuntimeError: if the model cannot be loaded (message names MENAGERIE_ROOT).
        ValueError: if the model lacks a joint, actuator, geom or body the adapter needs.
    """

    name = "go2"
    layout = "joints"
    joints_per_leg = 3
    trunk_body = "base"
    foot_geoms = LEGS  # the foot spheres are geoms named FL, FR, RL, RR
    state_joints = tuple(f"{leg}_{_JOINT_SUFFIX[j]}" for leg in LEGS for j in JOINTS_3)

    def __init__(self, profile: Go2Profile = Go2Profile(), model: mujoco.MjModel | None = None):
        if not isinstance(profile, Go2Profile):
            raise ValueError(f"profile must be a Go2Profile, got {type(profile).__name__}")
        m = go2_spec().compile() if model is None else _copy_model(model)
        self.profile = profile
        self.model = m
        self.control_dt = profile.control_dt

        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "home")
        if key < 0:
            raise ValueError("the Go2 model has no keyframe named 'home'")
        self._home_key = key

        n = len(LEGS) * 3
        channels = []
        home = np.empty(n)
        gain = np.empty(n)
        for leg_i, leg in enumerate(LEGS):
            for j_i, joint in enumerate(JOINTS_3):
                c = leg_i * 3 + j_i
                jname = f"{leg}_{_JOINT_SUFFIX[joint]}"
                channels.append(ServoChannel(jname, profile.kp[j_i], profile.kd[j_i],
                                             actuator=f"{leg}_{_ACTUATOR_SUFFIX[joint]}"))
                jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, jname)
                if jid < 0:
                    raise ValueError(f"the Go2 model has no joint {jname!r}")
                side = LEG_SIDE[leg_i] if joint == "abd" else 1.0
                home[c] = m.key_qpos[key, m.jnt_qposadr[jid]]
                gain[c] = side * _BASE_SIGN[joint] * profile.joint_scale[j_i]
        act_ids = make_position_servos(m, channels)  # torque motors -> servos with the motors' torque limits
        if sorted(act_ids.tolist()) != list(range(m.nu)):
            raise ValueError("the Go2 model's actuators do not map one-to-one onto the 12 leg joints")
        # ctrl[act_ids[c]] = home[c] + gain[c] * command[c]
        self._mix = np.zeros((m.nu, n))
        self._mix[act_ids, np.arange(n)] = gain
        self._bias = np.empty(m.nu)
        self._bias[act_ids] = home
        self._finish_init()

    def _reset_pose(self) -> None:
        mujoco.mj_resetDataKeyframe(self.model, self.data, self._home_key)


def _copy_model(model: mujoco.MjModel) -> mujoco.MjModel:
    """A copy of ``model`` so that converting its actuators leaves the caller's alone."""
    if not isinstance(model, mujoco.MjModel):
        raise ValueError(f"model must be a mujoco.MjModel, got {type(model).__name__}")
    return copy.deepcopy(model)
