"""An outside judge: dm_control's quadruped ``walk`` and ``run`` task rewards, scored on our walks.

dm_control's suite (``dm_control/suite/quadruped.py``, the ``Move`` task) rewards its quadruped,
every control step, with::

    reward = upright x move
    upright = tolerance(torso_upright, bounds=(1, inf), margin=2, value_at_margin=0, sigmoid="linear")
    move = tolerance(torso_velocity_x, bounds=(speed, inf), margin=speed, value_at_margin=0.5, sigmoid="linear")

``torso_upright`` the z component of the torso's up axis (1 upright, -1 on its back: ``upright``
is then ``(1 + up_z) / 2``), ``torso_velocity_x`` the torso-frame forward velocity (its
``velocimeter`` sensor, m/s), ``speed`` :data:`WALK_SPEED_MPS` (``walk``) or :data:`RUN_SPEED_MPS`
(``run``). An episode lasts :data:`EPISODE_S` (1000 control steps of 0.02 s) and starts from a
uniformly random orientation, dropped: the robustness table's ``random start``, made by the same
recipe (:meth:`~spinalcpg.bodies.base.MujocoBody.reset`). So the return of a run is 1000 x the mean
reward over its control steps (ours are 0.01 s: the same 20 s, twice as finely sampled), in [0, 1000].

The reward is dm_control's own code (:func:`dm_control.utils.rewards.tolerance`, imported without
the suite, whose import starts an OpenGL renderer); the walk is ours: the shipped trot with the
default reflexes and terrain caution, from the start the task uses. The velocimeter is read on the
dm quadruped; a robot without one (the Go2, the Ant) is scored on its trunk's velocity along its own
forward axis (the same quantity, from the trunk body's velocity).

Gymnasium's ``Ant-v5`` is run as it is (its own model, its 0.05 s steps of five physics steps, its
reward ``healthy + forward x-velocity - control cost - contact cost`` and its 1000-step episodes, its
reset noise): the policy is the shipped Ant trot's CPG, stepped every 0.05 s, whose joint-angle targets
(:meth:`~spinalcpg.bodies.base.MujocoBody.controls`) become the environment's torque actions through the
Ant body's own PD servo law (:func:`~spinalcpg.bodies.joint_pd.servo_torques`, divided by each motor's
gear), joints matched by name. Open loop: no reflexes, no heading hold (the environment's observation
is not our body's senses), and the servo law updated at 20 Hz rather than every physics step.
"""

from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
from dm_control.utils import rewards

from spinalcpg.bodies.falls import UPRIGHT_UP_Z
from spinalcpg.bodies.joint_pd import joint_actuator, servo_torques
from spinalcpg.presets import build, careful_config
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.tasks.walk import walker_for

#: dm_control's quadruped ``walk`` speed (m/s; ``quadruped._WALK_SPEED``).
WALK_SPEED_MPS: float = 0.5
#: dm_control's quadruped ``run`` speed (m/s; ``quadruped._RUN_SPEED``).
RUN_SPEED_MPS: float = 5.0
#: The tasks' speeds by name.
TASK_SPEEDS: dict[str, float] = {"walk": WALK_SPEED_MPS, "run": RUN_SPEED_MPS}
#: An episode of the tasks (s; ``quadruped._DEFAULT_TIME_LIMIT``).
EPISODE_S: float = 20.0
#: The return of an episode whose every step earns reward 1.
MAX_RETURN: float = 1000.0
#: The dm quadruped's torso velocity sensor.
VELOCIMETER: str = "velocimeter"
#: Gymnasium's Ant environment, run with its defaults.
GYM_ANT_ID: str = "Ant-v5"


def move_rewards(up_z: np.ndarray, forward_mps: np.ndarray, speed_mps: float) -> np.ndarray:
    """Per-step rewards of dm_control's ``Move`` task (module doc) for the torso's up-axis z and its
    forward velocity (m/s, torso frame); ValueError for a speed <= 0 or arrays of other shapes."""
    up_z, forward_mps = np.asarray(up_z, dtype=float), np.asarray(forward_mps, dtype=float)
    if up_z.shape != forward_mps.shape:
        raise ValueError(f"up_z and forward_mps must have one shape, got {up_z.shape} and {forward_mps.shape}")
    if not (np.isfinite(speed_mps) and speed_mps > 0.0):
        raise ValueError(f"speed_mps must be a finite number > 0 (m/s), got {speed_mps!r}")
    upright = rewards.tolerance(up_z, bounds=(1.0, float("inf")), sigmoid="linear", margin=2.0, value_at_margin=0.0)
    move = rewards.tolerance(forward_mps, bounds=(speed_mps, float("inf")), margin=speed_mps,
                             value_at_margin=0.5, sigmoid="linear")
    return upright * move


def episode_return(rewards_per_step: np.ndarray) -> float:
    """The task's return, ``MAX_RETURN`` x the mean of the per-step rewards (module doc)."""
    return MAX_RETURN * float(np.mean(rewards_per_step))


def judged_walk(robot: str, seed: int, seconds: float = EPISODE_S) -> dict:
    """One episode of ``robot`` from the tasks' random start: ``{"walk": return, "run": return,
    "mean_forward_mps", "righted_s"}`` (pure, for backends). ``righted_s``: when up-axis z first
    passed :data:`~spinalcpg.bodies.falls.UPRIGHT_UP_Z` (s), None if never."""
    conditions = Conditions(start="random")  # the robot's default reflexes
    body, cpg, _ = walker_for(robot, conditions, seed)
    forward = _forward_velocity(body)
    up_z, speed = [], []

    def record(b) -> None:
        up_z.append(b.state().up_z)
        speed.append(forward())

    run_walk(body, cpg, conditions, seconds, seed, stop_on_fall=False, careful=careful_config(robot), on_step=record)
    up_z, speed = np.array(up_z), np.array(speed)
    upright = np.flatnonzero(up_z > UPRIGHT_UP_Z)  # entry k: after control step k + 1
    out = {task: episode_return(move_rewards(up_z, speed, v)) for task, v in TASK_SPEEDS.items()}
    out.update(mean_forward_mps=float(speed.mean()),
               righted_s=float((upright[0] + 1) * body.control_dt) if upright.size else None)
    return out


def _forward_velocity(body):
    """``() -> m/s``: the trunk's forward velocity in its own frame, from the velocimeter where the
    model has one, else from the trunk body's velocity (its frame's +x: the robot's forward)."""
    m, d = body.model, body.data
    sensor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, VELOCIMETER)
    if sensor >= 0:
        start = m.sensor_adr[sensor]
        return lambda: float(d.sensordata[start])
    trunk = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body.trunk_body)
    velocity = np.zeros(6)

    def from_body() -> float:
        # the body's own frame (XBODY; BODY would be its principal axes of inertia), local: [rot, lin]
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_XBODY, trunk, velocity, 1)
        return float(velocity[3])
    return from_body


def gymnasium_ant_return(seed: int, policy: str = "cpg") -> dict:
    """One episode of Gymnasium's own ``Ant-v5`` (reset with ``seed``): ``{"return", "steps", "x_m"}``
    (its summed reward, the steps before it ended, the torso's x travel in m; pure, for backends).
    ``policy``: ``"cpg"``, the shipped Ant trot's CPG (module doc), or ``"zero"``, every action 0 (the
    reference: what standing still earns)."""
    if policy not in ("cpg", "zero"):
        raise ValueError(f"policy must be 'cpg' or 'zero', got {policy!r}")
    body, cpg, _ = build("ant")
    env = gymnasium.make(GYM_ANT_ID)
    try:
        env.reset(seed=seed)
        sim = env.unwrapped
        servos, gym_actuators, qpos, qvel = _matched_servos(body.model, sim.model)
        gear = sim.model.actuator_gear[gym_actuators, 0]
        action = np.zeros(sim.model.nu)
        total, steps, x0 = 0.0, 0, float(sim.data.qpos[0])
        done = False
        while not done:
            if policy == "cpg":
                target = body.controls(cpg.compute(sim.dt))[servos]
                torque = servo_torques(body.model, servos, target, sim.data.qpos[qpos], sim.data.qvel[qvel])
                action[gym_actuators] = torque / gear
            _, reward, terminated, truncated, _ = env.step(np.clip(action, -1.0, 1.0))
            total, steps, done = total + float(reward), steps + 1, terminated or truncated
        return {"return": total, "steps": steps, "x_m": float(sim.data.qpos[0]) - x0}
    finally:
        env.close()


def _matched_servos(ours: mujoco.MjModel, theirs: mujoco.MjModel):
    """Our servo actuators and, in ``theirs``, the actuator, qpos and dof address of the joint of the same name
    as each one's; ValueError naming a joint that ``theirs`` lacks, or drives with no actuator or with two
    (:func:`~spinalcpg.bodies.joint_pd.joint_actuator`)."""
    servos = np.flatnonzero(ours.actuator_biastype == mujoco.mjtBias.mjBIAS_AFFINE)
    joints = [mujoco.mj_id2name(ours, mujoco.mjtObj.mjOBJ_JOINT, ours.actuator_trnid[a, 0]) for a in servos]
    actuators, qpos, qvel = [], [], []
    for name in joints:
        joint = mujoco.mj_name2id(theirs, mujoco.mjtObj.mjOBJ_JOINT, name)
        if joint < 0:
            raise ValueError(f"joint {name!r} is not in the environment's model")
        actuators.append(joint_actuator(theirs, joint))
        qpos.append(theirs.jnt_qposadr[joint])
        qvel.append(theirs.jnt_dofadr[joint])
    return servos, np.array(actuators), np.array(qpos), np.array(qvel)
