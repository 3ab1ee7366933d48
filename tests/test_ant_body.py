"""Gymnasium's Ant body adapter: leg mapping, signs, PD servos, profile checks and the shipped trot.

Needs mujoco and gymnasium (its ant.xml is read from the installed package; no env is made).
"""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("gymnasium")

from spinalcpg.bodies import make_body  # noqa: E402
from spinalcpg.bodies.ant import LEG_ELEMENTS, AntBody, AntProfile  # noqa: E402
from spinalcpg.conventions import JOINTS_2, LEGS, command_index  # noqa: E402
from spinalcpg.cpg.drive import Drive  # noqa: E402
from spinalcpg.presets import make_walker  # noqa: E402
from spinalcpg.sim.rollout import run_rollout  # noqa: E402

#: Sign of (x, y) of each leg in the trunk frame: FL front-left, FR front-right, RL rear-left, RR rear-right.
QUADRANT = {"FL": (1, 1), "FR": (1, -1), "RL": (-1, 1), "RR": (-1, -1)}


@pytest.fixture(scope="module")
def body():
    return AntBody()


def _in_trunk(body, point):
    d = body.data
    rot = d.xmat[body._trunk_id].reshape(3, 3)
    return rot.T @ (point - d.xpos[body._trunk_id])


def test_trots_forward_without_falling_and_straight_with_its_heading_held():
    from spinalcpg.brainstem.heading import HeadingController

    body, cpg = make_walker("ant", "trot")  # the shipped trot on its own profile
    assert body.joints_per_leg == 2 and cpg.n_actuators == 8
    result = run_rollout(body, cpg, 5.0, seed=0, perturbation=0.5)
    assert result.falls == 0
    assert result.mean_forward_speed_mps > 1.3, result  # open loop its heading wanders (README)
    # 20 s, the length: the first second's hops may throw it sideways by a few decimetres
    held = run_rollout(body, cpg, 20.0, seed=0, perturbation=0.5, descending=HeadingController())
    assert held.falls == 0 and held.mean_forward_speed_mps > 1.5
    assert held.lateral_drift_m < 0.05 * held.distance_m
    assert abs(held.heading_change_deg) < 10.0  # at the last instant it swings a few degrees about the held one


@pytest.mark.parametrize("leg", LEGS)
def test_legs_are_mapped_by_name_to_where_they_are(body, leg):
    body.reset()
    m = body.model
    model_leg, hip, ankle, foot = LEG_ELEMENTS[leg]
    sx, sy = QUADRANT[leg]
    foot_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, foot)
    hip_body = m.jnt_bodyid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, hip)]
    assert m.body_parentid[hip_body] == mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, model_leg)
    ankle_body = m.jnt_bodyid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, ankle)]
    assert m.geom_bodyid[foot_id] == ankle_body and m.body_parentid[ankle_body] == hip_body
    for point in (body.data.geom_xpos[foot_id], body.data.xpos[hip_body]):
        x, y, _ = _in_trunk(body, point)
        assert sx * x > 0.1 and sy * y > 0.1
    assert body.foot_contacts()[LEGS.index(leg)]  # standing on it


@pytest.mark.parametrize("leg", LEGS)
@pytest.mark.parametrize("joint", JOINTS_2)
def test_single_joint_command_moves_the_foot_in_the_conventional_direction(leg, joint):
    body = AntBody()
    m, d = body.model, body.data
    m.opt.gravity[:] = 0.0  # the legs swing freely in the air
    body.reset()
    d.qpos[2] = 1.5
    mujoco.mj_forward(m, d)
    li, ci = LEGS.index(leg), command_index(leg, joint, 2)
    tip = body._foot_ids[li]

    def foot_tip():  # the far end of the lower-leg capsule, in the trunk frame
        axis = d.geom_xmat[tip].reshape(3, 3)[:, 2]
        return _in_trunk(body, d.geom_xpos[tip] + m.geom_size[tip, 1] * np.sign(axis[2]) * -axis)

    q0, foot0 = body.state().joint_positions, foot_tip()
    command = np.zeros(8)
    command[ci] = 0.5
    for _ in range(50):
        body.step(command)
    dq = body.state().joint_positions - q0
    moved = foot_tip() - foot0
    scale = body.profile.hip_scale if joint == "hip" else body.profile.knee_scale
    assert abs(abs(dq[ci]) - 0.5 * scale) < 0.02  # the commanded joint reaches its target
    assert np.max(np.abs(np.delete(dq, ci))) < 0.01
    if joint == "hip":
        assert moved[0] < -0.05  # rearward
    else:
        assert moved[2] > 0.05  # lifted (the lower leg tips up toward horizontal)


def test_steering_sign():
    yaw_rates = {}
    for steering in (0.5, -0.5):
        body, cpg = make_walker("ant", "trot")
        result = run_rollout(body, cpg, 4.0, seed=0, perturbation=0.5, descending=Drive(steering=steering))
        assert result.falls == 0
        yaw_rates[steering] = result.heading_change_deg / result.duration_s
    assert yaw_rates[0.5] < -3.0 < 3.0 < yaw_rates[-0.5]  # + turns right: clockwise, negative yaw rate


def test_motors_found_by_their_joints_become_150_nm_servos(body):
    m = body.model
    joints = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, m.actuator_trnid[a, 0]) for a in range(m.nu)]
    assert sorted(joints) == sorted(body.state_joints)
    np.testing.assert_array_equal(m.actuator_forcerange, np.tile([-150.0, 150.0], (m.nu, 1)))
    np.testing.assert_allclose(m.actuator_gainprm[:, 0], body.profile.kp)
    for a in range(m.nu):
        np.testing.assert_array_equal(m.actuator_ctrlrange[a], m.jnt_range[m.actuator_trnid[a, 0]])
    body.reset()  # the zero command holds the standing pose
    q = body.state().joint_positions.reshape(4, 2)
    np.testing.assert_allclose(q[:, 0], 0.0, atol=1e-6)
    np.testing.assert_allclose(np.abs(q[:, 1]), body.profile.knee_neutral, atol=2e-3)
    assert 0.45 < body.standing_height < 0.6


def test_controls_are_the_targets_a_step_sets(body):
    body.reset()
    command = np.linspace(-1.5, 1.5, body.n_commands)  # beyond [-1, 1] at the ends: clipped as a step clips
    targets = body.controls(command)
    body.step(command)
    np.testing.assert_allclose(targets, body.data.ctrl, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="command"):
        body.controls(np.zeros(3))
    with pytest.raises(ValueError, match="command"):
        body.controls(np.full(body.n_commands, np.nan))


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(control_dt=0.015),
        dict(control_dt=0.0),
        dict(control_dt=float("nan")),
        dict(kp=0.0),
        dict(kp="stiff"),
        dict(kd=-1.0),
        dict(hip_scale=0.6),
        dict(knee_scale=0.0),
        dict(knee_neutral=1.5),
        dict(knee_neutral=1.2, knee_scale=0.3),
    ],
)
def test_invalid_profile_raises_naming_the_field(kwargs):
    field = list(kwargs)[-1]
    with pytest.raises(ValueError, match=field):
        AntProfile(**kwargs)


def test_make_body_takes_a_profile_dict():
    body = make_body("ant", profile={"kp": 300.0, "control_dt": 0.02})
    assert body.n_substeps == 2 and body.profile.kp == 300.0
    with pytest.raises(ValueError, match="AntProfile"):
        AntBody(profile={"kp": 300.0})
