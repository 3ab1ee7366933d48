"""Steering in simulation (+ turns right on both robots) and the heading controller."""

import math

import numpy as np
import pytest

pytest.importorskip("mujoco_menagerie")

from spinalcpg.bodies import make_body  # noqa: E402
from spinalcpg.bodies.base import BodyState  # noqa: E402
from spinalcpg.brainstem.heading import (  # noqa: E402
    HeadingController,
    HeadingGains,
    mean_heading_change,
    steady_turn,
)
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG  # noqa: E402
from spinalcpg.presets import build, default_config  # noqa: E402
from spinalcpg.reflexes import make_reflexes  # noqa: E402
from spinalcpg.sim.rollout import run_rollout  # noqa: E402

#: Stride period of the shipped Go2 trot (s); heading is averaged over whole strides.
GO2_STRIDE_S = 1.0 / default_config("go2", "trot")[0].frequency


@pytest.fixture(scope="module")
def go2():
    return make_body("go2", profile=default_config("go2", "trot")[1].get("body_profile"))


@pytest.fixture(scope="module")
def go2_trot():
    return default_config("go2", "trot")[0]


def _body_and_config(robot, go2, go2_trot):
    if robot == "go2":
        return go2, go2_trot
    pytest.importorskip("dm_control")
    config, meta = default_config("dm-quadruped", "trot")
    return make_body("dm-quadruped", profile=meta.get("body_profile")), config


def _turn(body, config, steering, seconds=4.0, seed=0):
    cpg = SpinalCPG(body.n_commands, body.joints_per_leg, config)
    result = run_rollout(body, cpg, seconds, seed, descending=Drive(steering=steering),
                         perturbation=0.5, record=True)
    assert result.falls == 0
    return steady_turn(result.trace, settle_s=1.5)


@pytest.mark.parametrize("robot", ["go2", "dm-quadruped"])
def test_plus_steering_turns_right_and_minus_left(robot, go2, go2_trot):
    body, config = _body_and_config(robot, go2, go2_trot)
    right, speed_right = _turn(body, config, +0.5)
    left, speed_left = _turn(body, config, -0.5)
    assert right < -5.0 and left > 5.0  # deg/s; yaw is CCW+, so right is negative
    assert speed_right > 0.2 and speed_left > 0.2  # still walking forward


def test_go2_yaw_rate_is_monotonic_and_fast_enough(go2, go2_trot):
    rates = [_turn(go2, go2_trot, s)[0] for s in (-1.0, -0.5, 0.0, 0.5, 1.0)]
    assert all(np.diff(rates) < 0), rates
    assert abs(rates[2]) < 3.0
    assert rates[3] <= -30.0 and rates[1] >= 30.0  # the target at |steering| = 0.5


@pytest.mark.parametrize("steering", [-0.5, 1.0])
def test_the_shipped_go2_walk_holds_a_hard_turn_with_its_reflexes_without_a_fall(steering):
    body, cpg, _ = build("go2", "walk")
    result = run_rollout(body, cpg, 8.0, 0, descending=Drive(steering=steering), perturbation=0.5,
                         reflexes=make_reflexes("default", body, cpg), record=True)
    yaw_rate, speed = steady_turn(result.trace, settle_s=2.0)
    assert result.falls == 0
    assert -yaw_rate * np.sign(steering) > 10.0 and speed > 0.3  # deg/s: + steering turns right (yaw rate < 0)


def _state(yaw=0.0, yaw_rate=0.0, time=0.0):
    z3 = np.zeros(3)
    return BodyState(time=time, position=z3, yaw=yaw, up_z=1.0, height=0.3, linear_velocity=z3,
                     yaw_rate=yaw_rate, joint_positions=np.zeros(12), joint_velocities=np.zeros(12),
                     foot_contacts=np.zeros(4, dtype=bool))


def test_heading_controller_sign_and_turn_rate_limit():
    gains = HeadingGains(max_turn_rate_dps=45.0)
    hc = HeadingController(target_yaw=math.radians(90.0), gains=gains)
    hc(_state(time=0.0))
    out = hc(_state(time=0.1))
    assert out.steering < 0.0  # target to the left (CCW): steer left, i.e. negative
    assert hc.setpoint == pytest.approx(math.radians(4.5))  # 45 deg/s x 0.1 s, not the whole 90
    hc = HeadingController(target_yaw=-math.radians(90.0), gains=gains)
    hc(_state(time=0.0))
    assert hc(_state(time=0.1)).steering > 0.0
    # holds the heading it starts with; a reset (the control loop calls it) restarts it
    hold = HeadingController()
    assert hold(_state(yaw=1.0, time=0.0)).steering == 0.0
    assert hold(_state(yaw=1.1, time=0.01)).steering > 0.0
    hold.reset()
    hold(_state(yaw=-2.0, time=0.0))
    assert hold.target == -2.0


def test_heading_controller_steers_the_short_way_round():
    hc = HeadingController(target_yaw=math.radians(-170.0))
    hc(_state(yaw=math.radians(170.0), time=0.0))
    assert hc(_state(yaw=math.radians(170.0), time=0.1)).steering < 0.0  # 20 deg left, not 340 right


@pytest.mark.parametrize(
    "kwargs", [{"kp": -1.0}, {"ki": float("nan")}, {"max_steering": 0.0}, {"max_turn_rate_dps": 1e4},
               {"kd": "1"}, {"integral_limit": 2.0}],
)
def test_bad_gains_name_the_field(kwargs):
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        HeadingGains(**kwargs)
    with pytest.raises(ValueError, match="target_yaw"):
        HeadingController(target_yaw=float("inf"))
    with pytest.raises(ValueError, match="amp_scale"):
        HeadingController(amp_scale=3.0)


#: The heading controller brings a 30 degree error to within CORRECTION_BAND_DEG (stride-averaged) in this time (s).
CORRECTION_TIME_S = 2.5
#: The band (deg): 4, since the Go2 trot's strides shorten in a turn (steering_amp_relief 0.15) and it overshoots
#: by up to 3.6 degrees (2.2 without the relief; seed 0).
CORRECTION_BAND_DEG = 4.0


@pytest.mark.parametrize("sign", [+1.0, -1.0])
def test_heading_controller_corrects_a_30_degree_error(go2, go2_trot, sign):
    target_offset = sign * math.radians(30.0)
    hc = HeadingController()

    def descending(state):
        if hc.target is None:  # first step: 30 degrees away from where the robot points
            hc.set_target(state.yaw + target_offset)
        return hc(state)

    cpg = SpinalCPG(12, 3, go2_trot)
    result = run_rollout(go2, cpg, 5.0, 0, descending=descending, perturbation=0.5, record=True)
    trace = result.trace
    window = int(round(GO2_STRIDE_S / go2.control_dt))
    heading = np.degrees(np.unwrap(trace.yaw) - trace.yaw[0]) * sign
    averaged = np.convolve(heading, np.ones(window) / window, mode="valid")
    after = trace.time_s[window - 1:] >= CORRECTION_TIME_S
    assert np.all(np.abs(averaged[after] - 30.0) < CORRECTION_BAND_DEG), (averaged[after].min(), averaged[after].max())
    assert result.falls == 0


def test_heading_hold_on_a_straight_trot(go2, go2_trot):
    cpg = SpinalCPG(12, 3, go2_trot)
    result = run_rollout(go2, cpg, 10.0, 1, descending=HeadingController(), perturbation=0.5, record=True)
    assert abs(mean_heading_change(result.trace, 5 * GO2_STRIDE_S)) < 1.0
    assert result.lateral_drift_m < 0.01 * result.distance_m


def test_each_robot_holds_its_heading_by_default_where_its_registry_entry_says_so():
    from spinalcpg.bodies import ROBOTS
    from spinalcpg.sim.conditions import Conditions

    for name, entry in ROBOTS.items():
        assert Conditions().holds_heading(name) is entry.hold_heading
    assert Conditions().holds_heading("dm-quadruped") and not Conditions().holds_heading("go2")
    # a commanded steering or speed, or an explicit choice, overrides the robot's default
    assert not Conditions(steering=0.5).holds_heading("dm-quadruped")
    assert not Conditions(speed_mps=1.0).holds_heading("dm-quadruped")
    assert not Conditions(hold_heading=False).holds_heading("dm-quadruped")
    assert Conditions(hold_heading=True).holds_heading("go2")
    assert "heading held" in Conditions().label("dm-quadruped") and "heading" not in Conditions().label("go2")
    with pytest.raises(ValueError, match="hold_heading"):
        Conditions(hold_heading="yes")


def test_the_dm_quadruped_climbs_a_slope_straight_by_default_where_free_it_turns_downhill():
    from spinalcpg.sim.conditions import Conditions, run_walk

    walks = {}
    for hold in (None, False):  # the robot's default (held), and free
        conditions = Conditions(terrain="slope:15", hold_heading=hold)
        body, cpg, _ = build("dm-quadruped", scene=conditions.scene(0))
        walks[hold] = run_walk(body, cpg, conditions, 10.0, 0)
    assert walks[None].falls == 0 and abs(walks[None].heading_change_deg) < 15.0
    assert walks[None].mean_forward_speed_mps > 1.2  # uphill, along the start heading
    assert abs(walks[False].heading_change_deg) > 45.0  # free, it turns across and down the hill
    assert walks[False].mean_forward_speed_mps < walks[None].mean_forward_speed_mps - 0.3
