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

from spinalcpg.conventions import LEGS, attitude_from_quaternion

#: How a reset may start the robot (see :meth:`MujocoBody.reset`).
STARTS: tuple[str, ...] = ("upright", "random")
#: A random start first places the trunk at this fraction of its standing height above the ground.
RANDOM_START_HEIGHT_FRACTION: float = 1.0
#: ... and raises it in steps of this much until nothing touches the ground (m).
RAISE_STEP_M: float = 0.01
#: At most this many raising steps (1 m at 0.01 m).
MAX_RAISE_STEPS: int = 100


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
        foot_forces: per leg, the normal force of the ground on the foot (N, >= 0).

    (A state made by hand, e.g. in a test, may leave the last four at rest: no force, level, still.)

    Where it is (for tasks, metrics and the fall test, not for reflexes):

    Attributes:
        position: trunk position ``(x, y, z)`` (m, world).
        yaw: heading about +z (rad, counter-clockwise positive, (-pi, pi]).
        height: trunk height above the ground beneath it (m; the terrain's, see
            :meth:`MujocoBody.set_ground`).
        linear_velocity: trunk velocity ``(vx, vy, vz)`` in the world frame (m/s).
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
        self._foot_ids = np.array(
            [_name_to_id(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in self.foot_geoms]
        )
        joint_ids = [_name_to_id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in self.state_joints]
        self._qpos_adr = m.jnt_qposadr[joint_ids]
        self._qvel_adr = m.jnt_dofadr[joint_ids]
        # Lookups for foot_contacts: the floor (world) geoms, and the leg of each foot geom.
        self._floor_geoms = frozenset(np.flatnonzero(m.geom_bodyid == 0).tolist())
        self._foot_leg = {int(g): leg for leg, g in enumerate(self._foot_ids)}
        self._contact_force = np.empty(6)
        self.ground_height = flat_ground  # a scene's terrain replaces it (set_ground)
        self.mass = float(m.body_subtreemass[self._trunk_id])
        self._power = np.empty((self.n_substeps, m.nu))  # |force x velocity| per substep
        self._bind_views()
        self._work = np.zeros((self.n_substeps, m.nu))  # sum of the above since reset
        self.reset()
        self.standing_height = self.state().height

    #: attributes that are views into ``data`` or ``_power`` (rebuilt, not copied, by copy and pickle)
    _VIEWS = ("_trunk_xpos", "_trunk_xquat", "_trunk_xmat_flat", "_qpos", "_qvel", "_ctrl", "_force", "_velocity",
              "_power_rows")

    def _bind_views(self) -> None:
        """Views into MjData stay valid across mj_step; made once, they cost nothing per step."""
        self._power_rows = list(self._power)
        d = self.data
        self._trunk_xpos, self._trunk_xquat = d.xpos[self._trunk_id], d.xquat[self._trunk_id]
        self._trunk_xmat_flat = d.xmat[self._trunk_id]
        self._qpos, self._qvel = d.qpos, d.qvel
        self._ctrl = d.ctrl
        self._force, self._velocity = d.actuator_force, d.actuator_velocity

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
                start; it then drops.

        Raises:
            ValueError: for a perturbation outside [0, 1], an unknown ``start``, or
                no ``rng`` where one is needed.
        """
        if not np.isfinite(perturbation) or not 0.0 <= perturbation <= 1.0:
            raise ValueError(f"perturbation must be in [0, 1], got {perturbation!r}")
        if start not in STARTS:
            raise ValueError(f"start must be one of {STARTS}, got {start!r}")
        if rng is None and (perturbation > 0.0 or start == "random"):
            raise ValueError("rng is required for a perturbed or random start")
        self._reset_pose()
        if perturbation > 0.0:
            self._perturb(rng, perturbation)
        if start == "random":
            self._random_orientation(rng)
        self._work[:] = 0.0
        mujoco.mj_forward(self.model, self.data)
        self._ctrl_from_command(np.zeros(self.n_commands))
        return self.state()

    def step(self, command: np.ndarray) -> None:
        """Apply ``command`` (layout of :attr:`n_commands`, values in [-1, 1]) for one
        control period of :attr:`control_dt` s, accumulating actuator work in
        :attr:`energy_j`.

        Raises:
            ValueError: if the command has the wrong shape or a non-finite value
                (nothing reaches an actuator then).
        """
        command = np.asarray(command, dtype=float)
        if command.shape != (self.n_commands,):
            raise ValueError(f"command must have shape ({self.n_commands},), got {command.shape}")
        if not np.isfinite(command).all():
            raise ValueError(f"command must be finite, got {command}")
        # np.minimum/np.maximum: same result as np.clip, at half its call overhead
        self._ctrl_from_command(np.minimum(np.maximum(command, -1.0), 1.0))
        m, d = self.model, self.data
        force, velocity = self._force, self._velocity
        for row in self._power_rows:
            mujoco.mj_step(m, d)
            np.multiply(force, velocity, out=row)
        self._work += np.abs(self._power, out=self._power)

    @property
    def energy_j(self) -> float:
        """Actuator work since reset (J): sum of ``|force x velocity| x timestep`` over
        actuators and physics steps."""
        return float(self._work.sum()) * self.model.opt.timestep

    def state(self) -> BodyState:
        """The robot's state now, in the package's conventions."""
        d = self.data
        vel = np.empty(6)
        mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_BODY, self._trunk_id, vel, 0)
        position = self._trunk_xpos.copy()
        x, y, z = position.tolist()
        yaw, up_z, roll, pitch = attitude_from_quaternion(self._trunk_xquat)
        wx, wy, wz = vel[:3].tolist()
        r = self._trunk_xmat_flat.tolist()  # world -> trunk frame: R^T w, in Python floats
        forces = self.foot_forces()
        return BodyState(
            time=d.time,
            position=position,
            yaw=yaw,
            up_z=up_z,
            height=z - self.ground_height(x, y),
            linear_velocity=vel[3:],
            yaw_rate=wz,
            joint_positions=self._qpos[self._qpos_adr],  # fancy indexing: copies
            joint_velocities=self._qvel[self._qvel_adr],
            foot_contacts=forces > 0.0,
            foot_forces=forces,
            roll=roll,
            pitch=pitch,
            angular_velocity=np.array([r[0] * wx + r[3] * wy + r[6] * wz, r[1] * wx + r[4] * wy + r[7] * wz,
                                       r[2] * wx + r[5] * wy + r[8] * wz]),
        )

    def foot_contacts(self) -> np.ndarray:
        """Per leg (FL, FR, RL, RR): True where the foot geom touches the ground."""
        return self.foot_forces() > 0.0

    def foot_forces(self) -> np.ndarray:
        """Per leg (FL, FR, RL, RR): the ground's normal force on the foot (N), summed over contacts."""
        out = np.zeros(len(LEGS))
        d = self.data
        n = d.ncon
        if n:  # a handful of contacts: a loop over them beats array bookkeeping
            floor, foot_leg, wrench = self._floor_geoms, self._foot_leg, self._contact_force
            for i, (a, b) in enumerate(d.contact.geom[:n].tolist()):
                leg = foot_leg.get(b) if a in floor else foot_leg.get(a) if b in floor else None
                if leg is not None:
                    mujoco.mj_contactForce(self.model, d, i, wrench)
                    out[leg] += max(wrench[0], 1e-9)  # touching counts, even at zero force
        return out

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

    def _random_orientation(self, rng: np.random.Generator) -> None:
        """Turn the trunk (free joint ``qpos[3:7]``) to a uniformly random orientation, then raise it
        in steps of :data:`RAISE_STEP_M` until no geom touches the ground (dm_control's recipe)."""
        d = self.data
        quat = rng.standard_normal(4)
        d.qpos[3:7] = quat / np.linalg.norm(quat)
        d.qvel[:] = 0.0
        ground = self.ground_height(float(d.qpos[0]), float(d.qpos[1]))
        d.qpos[2] = ground + self.standing_height * RANDOM_START_HEIGHT_FRACTION
        for _ in range(MAX_RAISE_STEPS):
            mujoco.mj_forward(self.model, d)
            if not any(a in self._floor_geoms or b in self._floor_geoms for a, b in d.contact.geom[: d.ncon].tolist()):
                break
            d.qpos[2] += RAISE_STEP_M

    def _ctrl_from_command(self, command: np.ndarray) -> None:
        # MuJoCo clamps ctrl to each actuator's ctrlrange itself.
        np.dot(self._mix, command, out=self._ctrl)
        self._ctrl += self._bias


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
