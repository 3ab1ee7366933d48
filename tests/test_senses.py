"""What the body senses: foot forces from its contact sensors, the trunk's rates, one instant for all."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from spinalcpg.bodies import ROBOTS, make_body  # noqa: E402
from spinalcpg.conventions import GRAVITY_MPS2  # noqa: E402


def _body(robot):
    if robot == "go2":
        pytest.importorskip("mujoco_menagerie")
    return make_body(robot)


@pytest.mark.parametrize("robot", ROBOTS)
def test_standing_feet_carry_the_robots_weight(robot):
    body = _body(robot)
    body.reset()
    for _ in range(int(round(1.0 / body.control_dt))):  # settle 1 s on the neutral command
        body.step(np.zeros(body.n_commands))
    state = body.state()
    assert state.foot_contacts.all()
    assert state.foot_forces.sum() == pytest.approx(body.mass * GRAVITY_MPS2, rel=0.15)


@pytest.mark.parametrize("robot", ROBOTS)
def test_state_reads_the_trunk_and_joints_at_the_same_instant(robot):
    body = _body(robot)
    body.reset()
    d = body.data
    half = np.pi / 6  # trunk rolled by 60 degrees, spinning about its own y axis
    d.qpos[3:7] = (np.cos(half), np.sin(half), 0.0, 0.0)
    d.qvel[3:6] = (0.0, 1.5, 0.0)
    state = body.state()
    rotation = np.empty(9)
    mujoco.mju_quat2Mat(rotation, d.qpos[3:7])
    np.testing.assert_allclose(state.angular_velocity, (0.0, 1.5, 0.0))
    assert state.yaw_rate == pytest.approx((rotation.reshape(3, 3) @ d.qvel[3:6])[2])
    assert state.yaw_rate != pytest.approx(0.0)  # the body's y axis has a vertical part when rolled
    np.testing.assert_array_equal(state.position, d.qpos[:3])
    np.testing.assert_array_equal(state.joint_positions, d.qpos[body._qpos_adr])
    state.joint_positions[0] += 1.0  # a copy: the state outlives the step
    assert d.qpos[body._qpos_adr[0]] != state.joint_positions[0]


def test_a_model_without_foot_sensors_is_refused():
    from spinalcpg.bodies.ant import AntBody, ant_xml_path

    bare = mujoco.MjSpec.from_file(ant_xml_path()).compile()
    with pytest.raises(ValueError, match="foot contact sensors"):
        AntBody(model=bare)
