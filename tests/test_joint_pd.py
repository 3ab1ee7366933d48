"""Torque motors -> PD position servos (spinalcpg.bodies.joint_pd), on a one-joint pendulum."""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from spinalcpg.bodies.joint_pd import ServoChannel, joint_actuator, make_position_servos, servo_torques  # noqa: E402

#: A horizontal-axis pendulum (gravity loads the joint) driven by an unnamed motor of gear 10.
PENDULUM_XML = """
<mujoco>
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <worldbody>
    <body name="arm">
      <joint name="swing" type="hinge" axis="0 1 0" range="-1 1" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.02" mass="1"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="swing" gear="10" ctrlrange="-0.5 0.5"/>
  </actuator>
</mujoco>
"""


@pytest.fixture
def model():
    return mujoco.MjModel.from_xml_string(PENDULUM_XML)


def _hold(model, target, seconds=2.0):
    data = mujoco.MjData(model)
    data.ctrl[0] = target
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return data


def test_motor_found_by_its_joint_becomes_a_servo_with_the_motors_torque_limit(model):
    ids = make_position_servos(model, [ServoChannel("swing", kp=50.0, kd=1.0)])
    assert ids.tolist() == [0]
    np.testing.assert_array_equal(model.actuator_forcerange[0], [-5.0, 5.0])  # ctrlrange x gear
    np.testing.assert_array_equal(model.actuator_ctrlrange[0], model.jnt_range[0])
    assert model.actuator_gear[0, 0] == 1.0
    np.testing.assert_array_equal(model.actuator_biasprm[0, :3], [0.0, -50.0, -1.0])


def test_servo_holds_its_target_against_gravity(model):
    make_position_servos(model, [ServoChannel("swing", kp=200.0, kd=2.0)])
    data = _hold(model, 0.3)
    # gravity torque ~ 1 kg x 9.81 x 0.25 m ~ 2.5 N m: the steady-state error is about 2.5 / 200
    assert abs(data.qpos[0] - 0.3) < 0.02
    assert abs(data.qvel[0]) < 1e-3


def test_torque_limit_is_respected(model):
    make_position_servos(model, [ServoChannel("swing", kp=1000.0, kd=0.0)])
    data = mujoco.MjData(model)
    data.ctrl[0] = 1.0  # 1 rad away: kp x error = 1000 N m, far above the 5 N m limit
    peak = 0.0
    for _ in range(200):
        mujoco.mj_step(model, data)
        peak = max(peak, abs(data.actuator_force[0]))
    assert peak == pytest.approx(5.0)


def test_servo_torques_are_the_torques_mujoco_applies_limit_included(model):
    ids = make_position_servos(model, [ServoChannel("swing", kp=30.0, kd=0.5)])
    data = mujoco.MjData(model)
    for target in (0.05, 0.9):  # within the 5 N m limit, then far beyond it
        data.ctrl[0] = target
        for _ in range(5):
            mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)  # actuator_force of this state
        torque = servo_torques(model, ids, np.array([target]), data.qpos[:1], data.qvel[:1])
        np.testing.assert_allclose(torque, data.actuator_force[:1], rtol=1e-9, atol=1e-12)
    assert abs(torque[0]) == pytest.approx(5.0)


def test_actuator_by_name_must_drive_the_joint():
    xml = PENDULUM_XML.replace('<motor joint="swing"', '<motor name="m" joint="swing"')
    model = mujoco.MjModel.from_xml_string(xml)
    assert make_position_servos(model, [ServoChannel("swing", 10.0, 0.0, actuator="m")]).tolist() == [0]
    with pytest.raises(ValueError, match="'nope'"):
        make_position_servos(model, [ServoChannel("swing", 10.0, 0.0, actuator="nope")])


@pytest.mark.parametrize(("kwargs", "word"), [
    (dict(joint="swing", kp=0.0, kd=1.0), "kp"),
    (dict(joint="swing", kp=float("nan"), kd=1.0), "kp"),
    (dict(joint="swing", kp=1.0, kd=-1.0), "kd"),
])
def test_bad_gains_name_the_field(kwargs, word):
    with pytest.raises(ValueError, match=word):
        ServoChannel(**kwargs)


def test_bad_channels_raise_and_leave_the_model_alone(model):
    before = model.actuator_gainprm.copy()
    with pytest.raises(ValueError, match="'elbow'"):
        make_position_servos(model, [ServoChannel("elbow", 1.0, 0.0)])
    with pytest.raises(ValueError, match="one channel"):
        make_position_servos(model, [ServoChannel("swing", 1.0, 0.0), ServoChannel("swing", 2.0, 0.0)])
    np.testing.assert_array_equal(model.actuator_gainprm, before)
    make_position_servos(model, [ServoChannel("swing", 1.0, 0.0)])
    with pytest.raises(ValueError, match="torque motor"):  # already a servo
        make_position_servos(model, [ServoChannel("swing", 1.0, 0.0)])


def test_joint_without_a_motor_is_named():
    xml = PENDULUM_XML.replace('<motor joint="swing" gear="10" ctrlrange="-0.5 0.5"/>', "")
    model = mujoco.MjModel.from_xml_string(xml)
    with pytest.raises(ValueError, match="'swing'"):
        joint_actuator(model, 0)
