"""What every body adapter provides, and the MuJoCo plumbing they share.

A *body* owns one MuJoCo model and its data. It turns a CPG-layout command
(values in [-1, 1], see :mod:`spinalcpg.conventions`) into actuator controls,
advances the physics by one control period, and reports the robot's state in
the package's conventions. Bodies know nothing about tasks, rewards or
metrics (dm_control's split of physics from task).

Subclasses set the class attributes below, the affine command-to-control map
(``_mix``, ``_bias``: ``ctrl = _mix @ command + _bias``) and ``_reset_pose``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from spinalcpg.conventions import LEGS, attitude_from_wxyz

#: How a reset may start the robot (see :meth:`MujocoBody.reset`).
STARTS: tuple[str, ...] = ("upright", "random", "back")
#: A ``"back"`` start rolls the trunk half a turn about its long axis, give or take up to this much (rad).
BACK_START_ROLL_RAD: float = 0.3
#: A random start first places the trunk at this fraction of its standing height above the ground.
RANDOM_START_HEIGHT_FRACTION: float = 1.0
#: ... and raises it in steps of this much until nothing touches the ground (m).
RAISE_STEP_M: float = 0.01
#: At most this many raising steps (1 m at 0.01 m).
MAX_RAISE_STEPS: int = 100
#: The largest command limit :meth:`MujocoBody.step` takes (every joint's range lies within it).
MAX_COMMAND_LIMIT: float = 10.0
#: The force a touching foot reads at least (N): a contact is a force > 0 even when it pushes nothing.
_LEAST_TOUCH_N: float = 1e-9
#: Control steps whose actuator power :meth:`MujocoBody.step` keeps before summing it into the work done.
POWER_BLOCK_STEPS: int = 16


@dataclass
class BodyState:
    """A snapshot of the robot: what its sensors measure, and where it is in the world.

    Treat it as read-only: the control stages pass it along and a sensory delay keeps it
    (it is not frozen only because a frozen dataclass costs 4 us more to build, every step).

    What a real robot senses (the control stages read these):

    Attributes:
        time: simulated time since reset (s).
        joint_positions: actuated joint angles in command layout (rad).
        joint_velocities: the same joints' velocities (rad/s).
        roll: trunk roll (rad, + right side down), from the IMU's attitude
            (:func:`~spinalcpg.conventions.attitude_from_quaternion`).
        pitch: trunk pitch (rad, + nose down).
        up_z: z component of the trunk's up axis (1 upright, < 0.3 fallen).
        angular_velocity: the trunk's angular velocity in its own frame
            ``(roll rate, pitch rate, yaw rate)`` (rad/s), as a gyroscope gives it.
        yaw_rate: angular velocity about world +z (rad/s; negative = turning right).
        foot_contacts: per leg (FL, FR, RL, RR), whether the foot touches the ground.
        foot_forces: per leg, the ground's vertical reaction force on the foot (N, >= 0; > 0
            whenever the foot touches), from a contact sensor per foot.

    (A state made by hand, e.g. in a test, may leave the last four at rest: no force, level, still.)

    Where it is (for tasks, metrics and the fall test, not for reflexes):

    Attributes:
        position: the trunk frame's origin ``(x, y, z)`` (m, world).
        yaw: heading about +z (rad, counter-clockwise positive, (-pi, pi]).
        height: trunk height above the ground beneath it (m; the terrain's, see
            :meth:`MujocoBody.set_ground`).
        linear_velocity: that point's velocity ``(vx, vy, vz)`` in the world frame (m/s).
    """

    time: float
    position: np.ndarray
    yaw: float
    up_z: float
    height: float
    linear_velocity: np.ndarray
    yaw_rate: float
    joint_positions: np.ndarray
    joint_velocities: np.ndarray
    foot_contacts: np.ndarray
    foot_forces: np.ndarray = field(default_factory=lambda: np.zeros(len(LEGS)))
    roll: float = 0.0
    pitch: float = 0.0
    angular_velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))


def forward_speed(state: BodyState, heading: float) -> float:
    """The trunk's velocity along ``heading`` (rad, counter-clockwise about +z) in m/s: along the
    state's own yaw, its forward speed; along the heading at reset, its progress (see conventions)."""
    vx, vy, _ = state.linear_velocity.tolist()
    return vx * math.cos(heading) + vy * math.sin(heading)

class MujocoBody:
    """Common MuJoCo plumbing of a body adapter.

    Class attributes a subclass sets:
        name: the robot's CLI name (``"go2"``, ``"dm-quadruped"``, ``"ant"``).
        layout: ``"joints"`` (``compute``) or ``"tendons"`` (``compute_tendon``).
        joints_per_leg: 2, 3 or 4 for ``"joints"``, 3 channels for ``"tendons"``.
        trunk_body: name of the trunk body in the model.
        foot_geoms: foot geom names in LEGS order.
        state_joints: names of the joints reported in ``joint_positions``, in command layout.

    Instance attributes set by the subclass constructor before calling
    :meth:`_finish_init`: ``model`` (``mujoco.MjModel``), ``control_dt`` (s), and
    ``_mix`` ``(nu, n_commands)`` and ``_bias`` ``(nu,)``: the actuator controls are
    ``_mix @ command + _bias`` (by name: the subclass builds them from actuator names).
    """

    name: str = ""
    layout: str = "joints"
    joints_per_leg: int = 3
    trunk_body: str = ""
    foot_geoms: tuple[str, ...] = ()
    state_joints: tuple[str, ...] = ()

    model: mujoco.MjModel
    data: mujoco.MjData
    control_dt: float

    @property
    def n_commands(self) -> int:
        """Length of the command vector (4 legs x joints or channels per leg)."""
        return len(LEGS) * self.joints_per_leg

    # -- construction -----------------------------------------------------------------
    def _finish_init(self) -> None:
        """Resolve names to ids, check the control period, and reset."""
        m = self.model
        self.data = mujoco.MjData(m)
        steps = self.control_dt / m.opt.timestep
        self.n_substeps = int(round(steps))
        if self.n_substeps < 1 or abs(steps - self.n_substeps) > 1e-9:
            raise ValueError(
                f"control_dt must be a whole multiple of the physics timestep "
                f"{m.opt.timestep} s, got {self.control_dt!r}"
            )
        self._trunk_id = _name_to_id(m, mujoco.mjtObj.mjOBJ_BODY, self.trunk_body)
        root = int(m.body_jntadr[self._trunk_id])
        if root < 0 or m.jnt_type[root] != mujoco.mjtJoint.mjJNT_FREE or m.jnt_qposadr[root] != 0:
            raise ValueError(f"the trunk body {self.trunk_body!r} must hang on the model's first joint, a free joint")
        self._foot_ids = np.array(
            [_name_to_id(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in self.foot_geoms]
        )
        joint_ids = [_name_to_id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in self.state_joints]
        self._qpos_adr = m.jnt_qposadr[joint_ids]
        self._qvel_adr = m.jnt_dofadr[joint_ids]
        # a run of consecutive addresses (every robot here) reads as a slice, 2 us faster than an index array
        self._qpos_index = _as_slice(self._qpos_adr)
        self._qvel_index = _as_slice(self._qvel_adr)
        # Lookups for foot_contacts: the floor (world) geoms, and the leg of each foot geom.
        self._floor_geoms = frozenset(np.flatnonzero(m.geom_bodyid == 0).tolist())
        self._foot_leg = {int(g): leg for leg, g in enumerate(self._foot_ids)}
        self._foot_sensors = _foot_sensor_slice(m)
        self.ground_height = flat_ground  # a scene's terrain replaces it (set_ground)
        self.mass = float(m.body_subtreemass[self._trunk_id])
        # force x velocity of each actuator in each physics step of the last control steps (a block of
        # POWER_BLOCK_STEPS of them), summed as |.| into _work when the block is full: the sum costs
        # two numpy calls, which one control step would otherwise pay
        self._power = np.empty((POWER_BLOCK_STEPS, self.n_substeps, m.nu))
        self._bind_views()
        self._work = np.zeros(m.nu)  # sum of |force x velocity| over the full blocks since reset
        self._filled = 0  # control steps of the block written
        # the clip's bounds for the gait's commands, as arrays (a float operand costs more)
        self._high = np.ones(self.n_commands)
        self._low = -self._high
        self._clipped = np.empty(self.n_commands)
        self.reset()
        self.standing_height = self.state().height

    #: attributes that are views into ``data`` or ``_power`` (rebuilt, not copied, by copy and pickle)
    _VIEWS = ("_root_qpos", "_root_qvel", "_qpos", "_qvel", "_ctrl", "_force", "_velocity", "_power_rows",
              "_foot_readings")

    def _bind_views(self) -> None:
        """Views into MjData stay valid across mj_step; made once, they cost nothing per step."""
        self._power_rows = [list(block) for block in self._power]  # per control step of a block, its rows
        d = self.data
        self._root_qpos, self._root_qvel = d.qpos[:7], d.qvel[:6]  # the trunk's free joint
        self._qpos, self._qvel = d.qpos, d.qvel
        self._ctrl = d.ctrl
        self._force, self._velocity = d.actuator_force, d.actuator_velocity
        self._foot_readings = d.sensordata[self._foot_sensors]

    def __getstate__(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k not in self._VIEWS}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._bind_views()

    # -- the interface ----------------------------------------------------------------
    def set_ground(self, ground_height) -> None:
        """Use ``ground_height(x, y) -> z`` (m, world) as the ground under the trunk (a scene's
        terrain); :attr:`BodyState.height` is measured from it. The start is on flat ground at
        height 0, so :attr:`standing_height` stays as measured."""
        if not callable(ground_height):
            raise ValueError(f"ground_height must be a function (x, y) -> z, got {ground_height!r}")
        self.ground_height = ground_height

    def reset(self, rng: np.random.Generator | None = None, perturbation: float = 0.0,
              start: str = "upright") -> BodyState:
        """Put the robot in its standing pose, optionally perturbed, or in a random orientation.

        Args:
            rng: random generator for the perturbation and the random start.
            perturbation: scale of a random start perturbation, 0..1: joint angles
                get uniform noise of +-0.05 x perturbation rad, the trunk's yaw
                +-0.1 x perturbation rad and its height +-0.01 x perturbation m.
            start: ``"upright"`` (standing), or ``"random"``: the trunk turned to an
                orientation drawn uniformly (often on its side or back) and raised
                until nothing touches the ground, as dm_control's quadruped tasks
                start; it then drops. ``"back"``: on its back, rolled half a turn about its
                long axis +- a uniform :data:`BACK_START_ROLL_RAD`, raised and dropped alike
                (the hardest case of a random start, for the righting reflex).

        Raises:
            ValueError: for a perturbation outside [0, 1], an unknown ``start``, or
                no ``rng`` where one is needed.
        """
        if not np.isfinite(perturbation) or not 0.0 <= perturbation <= 1.0:
            raise ValueError(f"perturbation must be in [0, 1], got {perturbation!r}")
        if start not in STARTS:
            raise ValueError(f"start must be one of {STARTS}, got {start!r}")
        if rng is None and (perturbation > 0.0 or start != "upright"):
            raise ValueError("rng is required for a perturbed, random or back start")
        self._reset_pose()
        if perturbation > 0.0:
            self._perturb(rng, perturbation)
        if start != "upright":
            self._drop_turned(rng, start)
        self._work[:] = 0.0
        self._filled = 0
        mujoco.mj_forward(self.model, self.data)
        self._ctrl_from_command(np.zeros(self.n_commands))
        return self.state()

    def step(self, command: np.ndarray, limit: float = 1.0) -> None:
        """Apply ``command`` (layout of :attr:`n_commands`, values in [-1, 1]) for one
        control period of :attr:`control_dt` s, accumulating actuator work in
        :attr:`energy_j`.

        ``limit`` (in [1, :data:`MAX_COMMAND_LIMIT`]): the command is clipped to [-limit, limit]. The gait stays within
        [-1, 1] (the profile's joint scales); a motor program that needs the joints' whole
        range (the righting reflex) passes more, and MuJoCo clamps each target to its
        actuator's control range (the joint's range).

        Raises:
            ValueError: if the command has the wrong shape or a non-finite value, or the limit
                is out of range (nothing reaches an actuator then).
        """
        command = np.asarray(command, dtype=float)
        if command.shape != (self.n_commands,):
            raise ValueError(f"command must have shape ({self.n_commands},), got {command.shape}")
        # a NaN or an infinity makes the sum non-finite (the cheap test, in Python floats; huge finite
        # values may too)
        if not math.isfinite(sum(command.tolist())) and not np.isfinite(command).all():
            raise ValueError(f"command must be finite, got {command}")
        if limit == 1.0:  # np.minimum/np.maximum: same result as np.clip, at half its call overhead
            clipped = np.maximum(command, self._low, out=self._clipped)
            np.minimum(clipped, self._high, out=clipped)
        elif 1.0 <= limit <= MAX_COMMAND_LIMIT:
            clipped = np.minimum(np.maximum(command, -limit), limit)
        else:
            raise ValueError(f"limit must be a number in [1, {MAX_COMMAND_LIMIT:g}], got {limit!r}")
        self._ctrl_from_command(clipped)
        m, d = self.model, self.data
        force, velocity = self._force, self._velocity
        for row in self._power_rows[self._filled]:
            mujoco.mj_step(m, d)
            np.multiply(force, velocity, out=row)
        self._filled += 1
        if self._filled == POWER_BLOCK_STEPS:
            self._work += np.abs(self._power).sum(axis=(0, 1))
            self._filled = 0

    @property
    def energy_j(self) -> float:
        """Actuator work since reset (J): sum of ``|force x velocity| x timestep`` over
        actuators and physics steps."""
        open_block = np.abs(self._power[: self._filled]).sum()
        return float(self._work.sum() + open_block) * self.model.opt.timestep

    def state(self) -> BodyState:
        """The robot's state now, in the package's conventions.

        Joint angles and velocities and the trunk's pose and velocity come from ``qpos`` and
        ``qvel``, all at :attr:`BodyState.time`: the trunk's from its free joint (position of
        the trunk frame's origin, world linear velocity, angular velocity in the trunk frame
        as a gyroscope measures it). Foot forces come from the contacts of the last physics
        step (MuJoCo finds contacts before it integrates: they are one physics step old).
        """
        root_qpos = self._root_qpos.copy()  # copies: the state outlives this step
        root_qvel = self._root_qvel.copy()
        x, y, z, w, qx, qy, qz = root_qpos.tolist()
        _, _, _, wx, wy, wz = root_qvel.tolist()
        yaw, up_z, roll, pitch = attitude_from_wxyz(w, qx, qy, qz)
        forces, contacts = self._feet()
        return BodyState(
            self.data.time,
            root_qpos[:3],
            yaw,
            up_z,
            z - self.ground_height(x, y),
            root_qvel[:3],
            # world z of the trunk-frame rate: the third row of the trunk's rotation matrix
            2.0 * (qx * qz - w * qy) * wx + 2.0 * (qy * qz + w * qx) * wy + up_z * wz,
            self._qpos[self._qpos_index].copy(),
            self._qvel[self._qvel_index].copy(),
            contacts,
            forces,
            roll,
            pitch,
            root_qvel[3:],
        )

    def foot_contacts(self) -> np.ndarray:
        """Per leg (FL, FR, RL, RR): True where the foot geom touches the ground."""
        return self._feet()[1]

    def foot_forces(self) -> np.ndarray:
        """Per leg (FL, FR, RL, RR): the ground's vertical reaction force on the foot (N, >= 0), the
        net over its contacts (a force plate's reading; on flat ground the normal force); a touching
        foot reads > 0 even at zero force. From the foot sensors (:func:`add_foot_sensors`)."""
        return self._feet()[0]

    def _feet(self) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`foot_forces` and the contacts (force > 0), in one pass over the foot sensors."""
        found_1, _, _, z_1, found_2, _, _, z_2, found_3, _, _, z_3, found_4, _, _, z_4 = self._foot_readings.tolist()
        forces = np.array(((-z_1 if -z_1 > _LEAST_TOUCH_N else _LEAST_TOUCH_N) if found_1 else 0.0,
                           (-z_2 if -z_2 > _LEAST_TOUCH_N else _LEAST_TOUCH_N) if found_2 else 0.0,
                           (-z_3 if -z_3 > _LEAST_TOUCH_N else _LEAST_TOUCH_N) if found_3 else 0.0,
                           (-z_4 if -z_4 > _LEAST_TOUCH_N else _LEAST_TOUCH_N) if found_4 else 0.0))
        return forces, np.array((found_1 > 0.0, found_2 > 0.0, found_3 > 0.0, found_4 > 0.0))

    def joint_axes(self) -> np.ndarray:
        """``(len(state_joints), 3)``: each reported joint's axis in the trunk's frame at the current pose
        (unit vectors; the body's kinematics, as a robot's model gives it, not a measurement)."""
        m, d = self.model, self.data
        ids = [_name_to_id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in self.state_joints]
        return d.xaxis[ids] @ d.xmat[self._trunk_id].reshape(3, 3)

    def other_ground_contact(self) -> bool:
        """Whether any robot geom other than a foot (a shin, a knee, the trunk) touches the ground now."""
        floor, feet = self._floor_geoms, self._foot_leg
        for a, b in self.data.contact.geom[: self.data.ncon].tolist():
            if (a in floor and b not in floor and b not in feet) or (b in floor and a not in floor and a not in feet):
                return True
        return False

    # -- for subclasses ---------------------------------------------------------------
    def _reset_pose(self) -> None:
        raise NotImplementedError

    def _perturb(self, rng: np.random.Generator, scale: float) -> None:
        """Random start perturbation; assumes the trunk's free joint is qpos[0:7]."""
        d = self.data
        d.qpos[self._qpos_adr] += rng.uniform(-0.05, 0.05, len(self._qpos_adr)) * scale
        d.qpos[2] += rng.uniform(-0.01, 0.01) * scale
        half_yaw = 0.5 * rng.uniform(-0.1, 0.1) * scale
        turn = np.array([np.cos(half_yaw), 0.0, 0.0, np.sin(half_yaw)])
        quat = np.empty(4)
        mujoco.mju_mulQuat(quat, turn, d.qpos[3:7].copy())
        d.qpos[3:7] = quat

    def _drop_turned(self, rng: np.random.Generator, start: str) -> None:
        """Turn the trunk (free joint ``qpos[3:7]``) to a uniformly random orientation (``"random"``) or onto
        its back (``"back"``), then raise it in steps of :data:`RAISE_STEP_M` until no geom touches the
        ground (dm_control's recipe)."""
        d = self.data
        if start == "random":
            quat = rng.standard_normal(4)
        else:
            half_roll = 0.5 * (np.pi + rng.uniform(-BACK_START_ROLL_RAD, BACK_START_ROLL_RAD))
            quat = np.array([np.cos(half_roll), np.sin(half_roll), 0.0, 0.0])
        d.qpos[3:7] = quat / np.linalg.norm(quat)
        d.qvel[:] = 0.0
        ground = self.ground_height(float(d.qpos[0]), float(d.qpos[1]))
        d.qpos[2] = ground + self.standing_height * RANDOM_START_HEIGHT_FRACTION
        for _ in range(MAX_RAISE_STEPS):
            mujoco.mj_forward(self.model, d)
            if not any(a in self._floor_geoms or b in self._floor_geoms for a, b in d.contact.geom[: d.ncon].tolist()):
                break
            d.qpos[2] += RAISE_STEP_M

    def controls(self, command: np.ndarray) -> np.ndarray:
        """The actuator controls ``(nu,)`` that :meth:`step` sets for ``command`` (clipped to [-1, 1];
        each control clamped to its actuator's range, as MuJoCo does): e.g. the joint-angle targets of a
        servo body, for a controller that runs the body in another simulator (a copy)."""
        command = np.asarray(command, dtype=float)
        if command.shape != (self.n_commands,) or not np.isfinite(command).all():
            raise ValueError(f"command must be finite with shape ({self.n_commands},), got {command!r}")
        ctrl = self._mix @ np.clip(command, -1.0, 1.0) + self._bias
        low, high = self.model.actuator_ctrlrange.T
        return np.where(self.model.actuator_ctrllimited.astype(bool), np.clip(ctrl, low, high), ctrl)

    def _ctrl_from_command(self, command: np.ndarray) -> None:
        # MuJoCo clamps ctrl to each actuator's ctrlrange itself.
        np.dot(self._mix, command, out=self._ctrl)
        self._ctrl += self._bias


#: What each foot sensor reports: the number of contacts found between the foot and the ground,
#: then their net force (N, world frame, the foot's push on the ground), MuJoCo's ``netforce`` reduction.
_FOUND_AND_FORCE = sum(1 << int(field) for field in (mujoco.mjtConDataField.mjCONDATA_FOUND,
                                                    mujoco.mjtConDataField.mjCONDATA_FORCE))
_NETFORCE = 3  # mjtConReduce: the net force of all matching contacts
_FOOT_SENSOR_DIM = 4  # found, force x 3


def foot_sensor_name(leg: str) -> str:
    """Name of the contact sensor of ``leg``'s foot (see :func:`add_foot_sensors`)."""
    return f"spinalcpg_foot_{leg}"


def add_foot_sensors(spec: mujoco.MjSpec, foot_geoms: tuple[str, ...]) -> mujoco.MjSpec:
    """Add to ``spec`` one MuJoCo contact sensor per foot (LEGS order): the contacts between the
    foot geom and the ground (every geom of the world body: floor and terrain), their count and
    net force, computed by MuJoCo in each step. Every robot's model spec carries them; the body's
    :meth:`MujocoBody.foot_forces` reads them. Returns ``spec``."""
    for leg, geom in zip(LEGS, foot_geoms, strict=True):
        sensor = spec.add_sensor(name=foot_sensor_name(leg), type=mujoco.mjtSensor.mjSENS_CONTACT,
                                 objtype=mujoco.mjtObj.mjOBJ_GEOM, objname=geom,
                                 reftype=mujoco.mjtObj.mjOBJ_BODY, refname="world")
        sensor.intprm[:3] = (_FOUND_AND_FORCE, _NETFORCE, 1)  # data, reduction, one (net) result
    return spec


#: Longest control period a body accepts (s).
MAX_CONTROL_DT_S: float = 0.1


def check_control_dt(value, timestep: float) -> float:
    """``value`` (s) as a float if it is a whole multiple of the physics ``timestep`` (s) in
    ``[timestep, MAX_CONTROL_DT_S]``; ValueError naming ``control_dt`` otherwise (every profile's check)."""
    ok = not isinstance(value, bool) and isinstance(value, (int, float, np.floating)) and math.isfinite(value)
    steps = value / timestep if ok else 0.0
    if not (ok and timestep - 1e-12 <= value <= MAX_CONTROL_DT_S + 1e-12 and abs(steps - round(steps)) <= 1e-6):
        raise ValueError(f"control_dt must be a whole multiple of the {timestep} s physics timestep "
                         f"in [{timestep:g}, {MAX_CONTROL_DT_S:g}] s, got {value!r}")
    return float(value)


def package_folder(package: str, what: str) -> str:
    """The folder of the installed ``package`` (found without importing it); RuntimeError naming
    ``what`` needs it when it is not installed."""
    import importlib.util

    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError(f"{what} needs the {package} package (pip install {package})")
    return list(spec.submodule_search_locations)[0]


def centred_facing_forward(qpos: np.ndarray) -> np.ndarray:
    """A settled pose (free joint ``qpos[0:7]``) moved over the origin with its residual yaw removed
    (only roll and pitch kept), so that it faces exactly +x: a copy."""
    qpos = qpos.copy()
    qpos[0:2] = 0.0
    w, z = qpos[3], qpos[6]
    norm = np.hypot(w, z)
    if norm > 0:
        q = qpos[3:7].copy()
        mujoco.mju_mulQuat(qpos[3:7], np.array([w / norm, 0.0, 0.0, -z / norm]), q)
    return qpos


def flat_ground(x: float, y: float) -> float:  # noqa: ARG001 -- the same everywhere
    """The ground height of a flat floor: 0 m everywhere."""
    return 0.0


def _foot_sensor_slice(m: mujoco.MjModel) -> slice:
    """Where the foot sensors of :func:`add_foot_sensors` sit in ``sensordata``; ValueError if absent."""
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, foot_sensor_name(leg)) for leg in LEGS]
    if min(ids) < 0:
        raise ValueError("the model lacks the foot contact sensors: build it from the robot's model spec "
                         "(they carry them) or add them with spinalcpg.bodies.base.add_foot_sensors")
    start = int(m.sensor_adr[ids[0]])
    if (m.sensor_adr[ids] != start + _FOOT_SENSOR_DIM * np.arange(len(LEGS))).any():
        raise ValueError("the foot contact sensors must be consecutive, as add_foot_sensors adds them")
    return slice(start, start + _FOOT_SENSOR_DIM * len(LEGS))


def _as_slice(addresses: np.ndarray) -> slice | np.ndarray:
    """``addresses`` as a slice where they run consecutively, else as they are."""
    first = int(addresses[0]) if len(addresses) else 0
    if len(addresses) and (np.diff(addresses) == 1).all():
        return slice(first, first + len(addresses))
    return addresses


def _name_to_id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    """Id of a named model element; ValueError naming it when absent."""
    idx = mujoco.mj_name2id(model, kind, name)
    if idx < 0:
        raise ValueError(f"the model has no {kind.name[6:].lower()} named {name!r}")
    return idx


def parse_ball_xy(ball_xy, name: str = "ball_xy") -> tuple[float, float]:
    """``(x, y)`` (m) from two numbers or a string ``"X,Y"``; ValueError naming ``name`` otherwise."""
    values = ball_xy.split(",") if isinstance(ball_xy, str) else ball_xy
    try:
        x, y = (float(v) for v in values)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers X,Y (m), got {ball_xy!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"{name} must be two finite numbers X,Y (m), got {ball_xy!r}")
    return x, y
