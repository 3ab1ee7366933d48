"""The dm_control suite quadruped body adapter (``dm_control/suite/quadruped.xml``).

The model
    A 107 kg ellipsoid trunk (``torso``) with four legs splayed at 45 degrees from
    the trunk's x axis (front legs point forward-out, rear legs rearward-out). The
    model faces +x (its eyes are at +x), so forward is +x of the initial heading;
    no rotation is needed. Each leg has a ``yaw`` hinge (axis +z), and a
    ``pitch``/``knee``/``ankle`` chain kept (softly) at ``pitch + knee + ankle = 0``
    by an equality constraint, driven by two fixed tendons:

    * ``lift_*``   = 0.5 pitch - 0.5 ankle  (= pitch + 0.5 knee under the coupling):
      a positive tendon target pushes the toe *down* (the leg stands taller);
    * ``extend_*`` = 0.25 pitch - 0.5 knee + 0.25 ankle (= -0.75 knee): a positive
      target pushes the toe *radially outward*, along the leg's 45 degree direction.

    The 12 actuators are position servos (gain 1000, first-order filter with a
    0.1 s time constant on the control), found here by name:
    ``{yaw,lift,extend}_{front_left,front_right,back_right,back_left}`` (the model
    lists the legs FL, FR, RR, RL; the adapter maps them to the package's LEGS
    order FL, FR, RL, RR). Physics runs at 5 ms.

Commands
    Tendon layout (see :mod:`spinalcpg.conventions`): per leg ``[yaw, lift, extend]``,
    values in [-1, 1]. Each channel drives exactly one actuator of its own leg:

        ctrl = sign x (neutral + scale x command)        (yaw)
        ctrl = neutral + sign x scale x command           (lift, extend)

    (plus ``extend_yaw`` x the extend command on the yaw actuator, see below), with
    the signs below, checked in simulation (``tests/test_dm_quadruped_body.py``):

    * ``yaw`` + (foot away from the midline): the model's yaw joint turns every
      leg counter-clockwise for a positive control, which splays the FL and RR
      feet outward and the FR and RL feet inward; so the sign is +1 on FL and RR,
      -1 on FR and RL. (Because the legs are splayed at 45 degrees, yawing a
      foot outward also moves it rearward on a front leg and forward on a rear leg.)
    * ``lift`` + (foot raised): -1 on every leg (a positive ``lift`` control lowers
      the foot).
    * ``extend`` + (foot rearward): -1 on the front legs, +1 on the rear legs (the
      ``extend`` tendon moves the toe radially; on a front leg outward is forward,
      on a rear leg outward is rearward). Radial motion also has a lateral part:
      a front foot moving rearward moves toward the midline, a rear foot moving
      rearward moves away from it.

    Optionally (:attr:`DmQuadrupedProfile.extend_yaw` > 0, default 0) the extend
    channel also turns the leg's yaw joint so that its foot moves rearward
    (counter-clockwise on the left legs, clockwise on the right ones): the yaw
    joint swings the toe on a 0.8 m radius, far more fore-aft reach than the
    extend tendon's ~0.2 m, which roughly doubles the trot's speed (1.5 vs 0.8 m/s
    in tuning) at the cost of more lateral sway and drift. The extend channel then
    drives two actuators of its own leg (never another leg's).

    The neutral offsets are in the actuator's own units and sense (the same for
    every leg, except ``yaw_neutral``, which is mirrored: + splays every foot
    outward), so they set a symmetric standing posture.

State
    ``state_joints`` per leg (FL, FR, RL, RR) are ``yaw_*``, ``pitch_*`` and
    ``knee_*``, raw joint angles (rad): ``pitch`` stands for the lift channel (the
    lift tendon is pitch + 0.5 knee; pitch + is thigh *down*, i.e. lift -) and
    ``knee`` for the extend channel (the extend tendon is exactly -0.75 knee; knee +
    is a shorter, radially retracted leg).

Loading
    The XML and its ``common/`` assets are read straight from the installed
    ``dm-control`` package's files and edited like dm_control's
    ``quadruped.make_model`` (rangefinders, the terrain height field geom, the
    arena's walls, ball and target removed: :mod:`spinalcpg.scenes` adds terrain
    and a ball to every robot alike), then parsed with ``mujoco.MjSpec.from_string``. Nothing under ``dm_control`` is
    imported: importing ``dm_control.suite`` initialises an OpenGL (GLFW) renderer,
    which warns or fails without a display.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, fields

import mujoco
import numpy as np

from spinalcpg.bodies.base import MujocoBody, add_foot_sensors, centred_facing_forward, check_control_dt, package_folder
from spinalcpg.conventions import LEG_SIDE, LEGS, TENDON_CHANNELS

#: Physics timestep of dm_control's quadruped (s).
DMQ_TIMESTEP: float = 0.005

#: Model leg suffix for each of the package's legs.
_LEG_SUFFIX = {"FL": "front_left", "FR": "front_right", "RL": "back_left", "RR": "back_right"}
#: Per leg (LEGS order), per channel (yaw, lift, extend): the command sign (see the module doc).
_SIGNS = np.array(
    [
        [+1.0, -1.0, -1.0],  # FL
        [-1.0, -1.0, -1.0],  # FR
        [-1.0, -1.0, +1.0],  # RL
        [+1.0, -1.0, +1.0],  # RR
    ]
)
#: Actuator control ranges of the model, per channel (yaw, lift, extend).
_CTRLRANGE = {"yaw": (-1.0, 1.0), "lift": (-1.0, 1.1), "extend": (-0.8, 0.8)}
_ARENA_ONLY = (("geom", "wall_px"), ("geom", "wall_py"), ("geom", "wall_nx"), ("geom", "wall_ny"),
               ("body", "ball"), ("site", "target"), ("geom", "terrain"))


@dataclass(frozen=True)
class DmQuadrupedProfile:
    """Control settings of the dm_control quadruped adapter.

    The defaults are the hand-tuned trot profile (with the trot parameters in
    ``tests/test_dm_quadruped_body.py``: about 0.79 m/s over 10 seeds x 20 s, no falls).

    Every ``*_scale`` / ``*_neutral`` pair must keep ``neutral +- scale`` inside the
    actuator's control range (for ``yaw``: ``|neutral| + scale <= 1``), so the whole
    command range [-1, 1] reaches the actuator unclipped.

    Attributes:
        control_dt: control period (s): how often actuator targets change. Default
            0.01 (100 Hz; walked better in tuning than dm_control's own 0.02). Valid: a whole multiple of the 0.005 s
            physics timestep, in [0.005, 0.1].
        yaw_scale: yaw actuator control per unit command (the yaw servo's target is
            in rad). Default 0.7. Valid: (0, 1].
        yaw_neutral: yaw control at command 0, mirrored (+ splays every foot away
            from the midline). Default -0.3 (feet 0.3 rad toward the midline, a
            narrower stance that tracked straighter in tuning). Valid: [-0.5, 0.5].
        lift_scale: lift tendon control per unit command (tendon-length units,
            rad-weighted). Default 1.037. Valid: (0, 1.05].
        lift_neutral: lift control at command 0, the model's sense (+ = feet lower,
            taller stance). Default 0.063 (torso settles at about 0.49 m). Valid:
            [-0.5, 0.6].
        extend_scale: extend tendon control per unit command. Default 0.6. Valid:
            (0, 0.8].
        extend_neutral: extend control at command 0, the model's sense (+ = feet
            radially farther out). Default -0.004. Valid: [-0.4, 0.4].
        extend_yaw: yaw servo rotation per unit *extend* command (rad), turning the
            leg so that its foot moves rearward (counter-clockwise on the left legs,
            clockwise on the right legs). 0 makes every channel drive its own
            actuator only; > 0 adds the yaw joint's large fore-aft reach to the
            extend channel (see the module doc). Default 0.0. Valid: [0, 0.8], with
            ``|yaw_neutral| + yaw_scale + extend_yaw <= 1``.
    """

    control_dt: float = 0.01
    yaw_scale: float = 0.7
    yaw_neutral: float = -0.3
    lift_scale: float = 1.037
    lift_neutral: float = 0.063
    extend_scale: float = 0.796
    extend_neutral: float = -0.004
    extend_yaw: float = 0.0

    def __post_init__(self) -> None:
        limits = {
            "yaw_scale": (0.0, 1.0, True),
            "yaw_neutral": (-0.5, 0.5, False),
            "lift_scale": (0.0, 1.05, True),
            "lift_neutral": (-0.5, 0.6, False),
            "extend_scale": (0.0, 0.8, True),
            "extend_neutral": (-0.4, 0.4, False),
            "extend_yaw": (0.0, 0.8, False),
        }
        for f in fields(self):
            raw = getattr(self, f.name)
            if isinstance(raw, (bool, np.bool_)) or not isinstance(raw, (int, float, np.integer, np.floating)):
                raise ValueError(f"{f.name} must be a number, got {raw!r}")
            value = float(raw)
            if not np.isfinite(value):
                raise ValueError(f"{f.name} must be finite, got {raw!r}")
            object.__setattr__(self, f.name, value)
        for name, (lo, hi, lo_open) in limits.items():
            v = getattr(self, name)
            if (v <= lo if lo_open else v < lo) or v > hi:
                bracket = "(" if lo_open else "["
                raise ValueError(f"{name} must be in {bracket}{lo:g}, {hi:g}], got {v!r}")
        for channel in TENDON_CHANNELS:
            lo, hi = _CTRLRANGE[channel]
            scale = getattr(self, f"{channel}_scale")
            neutral = getattr(self, f"{channel}_neutral")
            reach_lo, reach_hi = neutral - scale, neutral + scale
            if channel == "yaw":  # mirrored, and the extend channel may add extend_yaw
                reach = abs(neutral) + scale + self.extend_yaw
                reach_lo, reach_hi = -reach, reach
            if reach_lo < lo - 1e-9 or reach_hi > hi + 1e-9:
                extra = " (+ extend_yaw)" if channel == "yaw" else ""
                raise ValueError(
                    f"{channel}_neutral +- {channel}_scale{extra} must stay in the {channel} control "
                    f"range [{lo:g}, {hi:g}], got {channel}_neutral={neutral!r}, "
                    f"{channel}_scale={scale!r}"
                )
        object.__setattr__(self, "control_dt", check_control_dt(self.control_dt, DMQ_TIMESTEP))


def _suite_dir() -> str:
    """The installed ``dm_control/suite`` folder, found without importing dm_control."""
    return os.path.join(package_folder("dm_control", "the dm_control quadruped"), "suite")


def dm_quadruped_xml() -> str:
    """The quadruped's MJCF, edited like ``quadruped.make_model`` (see the module doc), with its
    ``common/`` includes (skybox, visual, materials) inlined."""
    suite = _suite_dir()
    root = ET.parse(os.path.join(suite, "quadruped.xml")).getroot()

    def remove(tag: str, name: str) -> None:
        for parent in root.iter():
            for child in list(parent):
                if child.tag == tag and child.get("name") == name:
                    parent.remove(child)
                    return
        raise RuntimeError(f"quadruped.xml has no <{tag} name={name!r}>")

    for tag, name in _ARENA_ONLY:
        remove(tag, name)
    for sensors in root.iter("sensor"):
        for sensor in list(sensors):
            if sensor.tag == "rangefinder":
                sensors.remove(sensor)
    for include in [c for c in root if c.tag == "include"]:  # inline ./common/*.xml in place
        position = list(root).index(include)
        root.remove(include)
        included = ET.parse(os.path.join(suite, include.get("file"))).getroot()
        for offset, child in enumerate(included):
            root.insert(position + offset, child)
    return ET.tostring(root, encoding="unicode")


def dm_quadruped_spec() -> mujoco.MjSpec:
    """dm_control's quadruped on its flat floor (no rangefinders; see :func:`dm_quadruped_xml`), as a fresh
    spec, with the foot contact sensors (:func:`~spinalcpg.bodies.base.add_foot_sensors`)."""
    return add_foot_sensors(mujoco.MjSpec.from_string(dm_quadruped_xml()), DmQuadrupedBody.foot_geoms)


class DmQuadrupedBody(MujocoBody):
    """dm_control's tendon-driven quadruped, commanded per leg as [yaw, lift, extend].

    Args:
        profile: control settings (see :class:`DmQuadrupedProfile`).
        model: a compiled model to use, e.g. a scene of :mod:`spinalcpg.scenes` (the
            trunk's free joint must stay ``qpos[0:7]``); :func:`dm_quadruped_spec`
            compiled when None.

    The standing pose is computed once here: the model's ``qpos0`` (legs straight
    out, torso 0.57 m up) is dropped onto the floor with the neutral controls held
    and settled for 2 s; every reset restores that settled, upright, motionless
    state (with the actuator filters at the neutral controls) and then applies the
    optional perturbation.
    """

    name = "dm-quadruped"
    layout = "tendons"
    joints_per_leg = 3
    trunk_body = "torso"
    foot_geoms = tuple(f"toe_{_LEG_SUFFIX[leg]}" for leg in LEGS)
    state_joints = tuple(
        f"{joint}_{_LEG_SUFFIX[leg]}" for leg in LEGS for joint in ("yaw", "pitch", "knee")
    )

    def __init__(
        self,
        profile: DmQuadrupedProfile = DmQuadrupedProfile(),
        model: mujoco.MjModel | None = None,
    ) -> None:
        if not isinstance(profile, DmQuadrupedProfile):
            raise ValueError(f"profile must be a DmQuadrupedProfile, got {type(profile).__name__}")
        if model is not None and not isinstance(model, mujoco.MjModel):
            raise ValueError(f"model must be a mujoco.MjModel, got {type(model).__name__}")
        self.profile = profile
        self.model = dm_quadruped_spec().compile() if model is None else model
        self.control_dt = profile.control_dt
        m = self.model

        act_names = [f"{ch}_{_LEG_SUFFIX[leg]}" for leg in LEGS for ch in TENDON_CHANNELS]
        act_ids = []
        for n in act_names:
            idx = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
            if idx < 0:
                raise ValueError(f"the model has no actuator named {n!r}")
            act_ids.append(idx)
        #: Actuator names in command layout (FL yaw, FL lift, FL extend, FR yaw, ...).
        self.actuator_names: tuple[str, ...] = tuple(act_names)
        self._act_idx = np.array(act_ids, dtype=np.intp)
        if len(act_ids) != m.nu:
            raise ValueError(f"expected {len(act_ids)} actuators, the model has {m.nu}")
        scale = np.array([profile.yaw_scale, profile.lift_scale, profile.extend_scale])
        neutral = np.array([profile.yaw_neutral, profile.lift_neutral, profile.extend_neutral])
        bias = np.tile(neutral, (len(LEGS), 1))
        bias[:, 0] *= _SIGNS[:, 0]  # yaw neutral is mirrored
        # ctrl = _bias + _mix @ command, both in the model's actuator order.
        mix = np.zeros((m.nu, len(act_ids)))
        for leg in range(len(LEGS)):
            for ch in range(3):
                k = 3 * leg + ch
                mix[act_ids[k], k] = _SIGNS[leg, ch] * scale[ch]
            # extend command -> yaw rotation moving the foot rearward (CCW on the left).
            mix[act_ids[3 * leg], 3 * leg + 2] = LEG_SIDE[leg] * profile.extend_yaw
        self._mix = mix
        self._bias = np.empty(m.nu)
        self._bias[self._act_idx] = bias.ravel()
        self._settled_qpos = self._settle()
        self._finish_init()

    # -- MujocoBody hooks --------------------------------------------------------------
    def _reset_pose(self) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[:] = self._settled_qpos
        d.act[:] = self._bias  # actuator filters already at the neutral controls
        d.ctrl[:] = self._bias

    # -- helpers -----------------------------------------------------------------------
    def _settle(self, seconds: float = 2.0) -> np.ndarray:
        """Drop ``qpos0`` onto the floor with the neutral controls held; the settled qpos."""
        m = self.model
        d = mujoco.MjData(m)
        d.ctrl[:] = self._bias
        d.act[:] = self._bias
        for _ in range(int(round(seconds / m.opt.timestep))):
            mujoco.mj_step(m, d)
        return centred_facing_forward(d.qpos)  # the heading exactly along +x, over the origin
