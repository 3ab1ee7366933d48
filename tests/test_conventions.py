import numpy as np
import pytest

from spinalcpg.conventions import (
    LEG_FORE_AFT,
    LEG_SIDE,
    LEGS,
    command_index,
    joint_names,
    up_z_from_quaternion,
    wrap_angle,
    yaw_from_quaternion,
)


def test_leg_order_and_sides():
    assert LEGS == ("FL", "FR", "RL", "RR")
    assert list(LEG_SIDE) == [1, -1, 1, -1]  # left is +y
    assert list(LEG_FORE_AFT) == [1, 1, -1, -1]


def test_command_index_is_leg_major():
    assert command_index("FL", "abd", 3) == 0
    assert command_index("FR", "hip", 3) == 4
    assert command_index("RR", "knee", 3) == 11
    assert command_index("RL", "ankle", 4) == 11
    with pytest.raises(ValueError, match="leg"):
        command_index("XX", "hip", 3)
    with pytest.raises(ValueError, match="joint"):
        command_index("FL", "ankle", 3)
    with pytest.raises(ValueError, match="joints_per_leg"):
        joint_names(5)


@pytest.mark.parametrize("yaw", [0.0, 0.5, np.pi / 2, -2.0, 3.0])
def test_yaw_from_quaternion_matches_rotation_about_z(yaw):
    quat = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
    assert yaw_from_quaternion(quat) == pytest.approx(yaw)
    assert up_z_from_quaternion(quat) == pytest.approx(1.0)


def test_yaw_is_not_the_quaternion_w_and_survives_roll():
    # 90 degrees of yaw then 30 degrees of roll: heading still 90 degrees.
    yaw = np.array([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)])
    roll = np.array([np.cos(np.pi / 12), np.sin(np.pi / 12), 0, 0])
    w0, x0, y0, z0 = yaw
    w1, x1, y1, z1 = roll
    quat = np.array([
        w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1,
        w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
        w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
        w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
    ])
    assert yaw_from_quaternion(quat) == pytest.approx(np.pi / 2)
    assert up_z_from_quaternion(quat) == pytest.approx(np.cos(np.pi / 6))


def test_upside_down_and_wrap():
    assert up_z_from_quaternion(np.array([0.0, 1.0, 0.0, 0.0])) == pytest.approx(-1.0)
    assert wrap_angle(3 * np.pi / 2) == pytest.approx(-np.pi / 2)
    assert wrap_angle(np.pi) == pytest.approx(np.pi)


def test_attitude_signs_roll_right_side_down_pitch_nose_down():
    import math

    from spinalcpg.conventions import attitude_from_quaternion

    a = 0.2
    yaw, up_z, roll, pitch = attitude_from_quaternion(np.array([math.cos(a / 2), math.sin(a / 2), 0.0, 0.0]))
    assert roll == pytest.approx(a) and pitch == pytest.approx(0.0) and yaw == pytest.approx(0.0)
    assert up_z == pytest.approx(math.cos(a))
    # about +y: the body's x axis (the nose) tips toward -z
    _, _, roll, pitch = attitude_from_quaternion(np.array([math.cos(a / 2), 0.0, math.sin(a / 2), 0.0]))
    assert pitch == pytest.approx(a) and roll == pytest.approx(0.0)
    yaw, _, _, _ = attitude_from_quaternion(np.array([math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)]))
    assert yaw == pytest.approx(a)
