"""The issue-15 acceptances, each refused or recorded as what ran (fast checks, no rollouts)."""

import numpy as np
import pytest

from spinalcpg.bodies import make_profile
from spinalcpg.cli import join_negative_values
from spinalcpg.gating.actor_gate import check_command
from spinalcpg.progress import draw_always, progress_bar


@pytest.mark.parametrize("shape", [(12, 1), (1, 12), (3, 4)])
def test_an_action_of_another_shape_is_refused(shape):
    with pytest.raises(ValueError, match=r"action must have shape \(12,\)"):
        check_command(np.zeros(shape), 12, "action")
    with pytest.raises(ValueError, match="action must be 12 numbers"):
        check_command(["a"] * 12, 12, "action")


@pytest.mark.parametrize(("robot", "field", "value"), [
    ("go2", "kd", True), ("go2", "kp", "abc"), ("go2", "control_dt", False), ("dm-quadruped", "yaw_scale", True),
    ("dm-quadruped", "lift_scale", "0.5"), ("go2", "stiffness", 1.0),
])
def test_a_body_profile_field_that_is_not_a_number_is_refused_naming_it(robot, field, value):
    with pytest.raises(ValueError, match=f"^{field} "):
        make_profile(robot, {field: value})


def test_a_negative_ball_coordinate_after_a_space_is_joined_to_its_option():
    assert join_negative_values(["fetch", "--ball", "-3,4.5", "--seed", "-1"]) == [
        "fetch", "--ball=-3,4.5", "--seed", "-1"]
    assert join_negative_values(["fetch", "--ball", "--seed"]) == ["fetch", "--ball", "--seed"]


def test_bars_are_off_off_a_terminal_unless_asked_for():
    assert progress_bar(total=3).disable  # pytest captures stderr: not a terminal
    draw_always(True)
    try:
        bar = progress_bar(total=3)
        assert not bar.disable
        bar.close()
    finally:
        draw_always(False)
