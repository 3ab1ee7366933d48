"""The velocity command: the calibrated map, its fits, the brainstem stage, its sign and its input checks."""

import numpy as np
import pytest

from spinalcpg.brainstem.heading import steady_turn
from spinalcpg.brainstem.velocity import OPEN_LOOP, VelocityController, VelocityGains, check_velocity_command
from spinalcpg.brainstem.velocity_map import (
    VelocityMap,
    fit_speed_path,
    fit_turn_table,
    monotone_decreasing,
)
from spinalcpg.conventions import STEERING_YAW_SIGN, YAW_RATE_SIGN
from spinalcpg.cpg.drive import Drive
from spinalcpg.presets import make_walker, shipped_presets, velocity_map
from spinalcpg.reflexes import make_reflexes
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.sim.rollout import run_rollout
from spinalcpg.sim.velocity_calibration import CalibrationSettings, calibrate_velocity

#: A small hand-made map: speed nodes at 0.5, 1, 2 m/s; turning at 0.5 and 2 m/s.
MAP = {
    "version": 1,
    "speed": {"speed_mps": [0.5, 1.0, 2.0], "freq_scale": [0.5, 0.7, 1.0], "amp_scale": [0.4, 0.7, 1.0]},
    "turn": {"speed_mps": [0.5, 2.0], "steering": [-1.0, 0.0, 1.0],
             "yaw_rate_dps": [[20.0, 0.0, -20.0], [80.0, 0.0, -80.0]], "max_steering": [1.0, 1.0]},
}


def shipped_maps():
    return [(r, g, v) for r, g, v in shipped_presets() if _has_map(r, g, v)]


def _has_map(robot, gait, variant):
    try:
        velocity_map(robot, gait, None, variant)
    except ValueError:
        return False
    return True


def test_yaw_rate_sign_is_defined_once_and_steering_turns_the_other_way():
    assert YAW_RATE_SIGN == 1.0  # + counter-clockwise, as the heading (yaw) grows
    assert STEERING_YAW_SIGN == -YAW_RATE_SIGN  # + steering turns right: clockwise


def test_map_reads_back_and_drives_monotonically():
    vmap = VelocityMap.from_dict(MAP)
    assert VelocityMap.from_dict(vmap.to_dict()).to_dict() == vmap.to_dict()
    speeds = np.linspace(0.0, 3.0, 61)
    drives = np.array([vmap.drive_for(v) for v in speeds])
    assert np.all(np.diff(drives, axis=0) >= -1e-12)  # frequency and amplitude never fall with speed
    assert vmap.drive_for(0.0) == (0.5, 0.0)  # standing: no amplitude
    assert vmap.drive_for(1.5) == pytest.approx((0.85, 0.85))
    assert vmap.drive_for(9.0) == (1.0, 1.0)  # clipped to the top node
    # the inverse of the turning curve, interpolated between the levels (1.25 m/s: +-50 deg/s at +-1)
    assert vmap.steering_for(25.0, 1.25) == pytest.approx(-0.5)
    assert vmap.steering_for(-25.0, 1.25) == pytest.approx(0.5)
    assert vmap.steering_for(500.0, 2.0) == -1.0  # beyond reach: the usable limit
    assert vmap.yaw_range_dps(0.5) == (-20.0, 20.0)


def test_a_flat_turn_curve_asks_for_no_steering():
    """Where steering turns nothing (the slowest node) or a run of it turns alike, the steering nearest 0."""
    flat = {**MAP, "turn": {"speed_mps": [0.5, 2.0], "steering": [-1.0, -0.5, 0.0, 0.5, 1.0],
                            "yaw_rate_dps": [[0.01] * 5, [80.0, 0.0, 0.0, 0.0, -80.0]], "max_steering": [1.0, 1.0]}}
    vmap = VelocityMap.from_dict(flat)
    for yaw in (-30.0, 0.0, 0.01, 30.0):
        assert vmap.steering_for(yaw, 0.5) == 0.0
    assert vmap.steering_for(0.0, 2.0) == 0.0  # the plateau -0.5 .. 0.5 holds 0 deg/s
    assert vmap.steering_for(40.0, 2.0) == pytest.approx(-0.75)
    assert vmap.steering_for(-500.0, 2.0) == 1.0


@pytest.mark.parametrize(("robot", "gait", "variant"), shipped_maps())
def test_shipped_velocity_maps_are_monotonic_in_speed(robot, gait, variant):
    vmap = velocity_map(robot, gait, None, variant)
    assert np.all(np.diff(vmap.speed_mps) > 0)
    drives = np.array([vmap.drive_for(v) for v in np.linspace(0.0, vmap.top_speed_mps, 50)])
    assert np.all(np.diff(drives, axis=0) >= 0)
    assert np.all(np.diff(vmap.yaw_rate_dps, axis=1) <= 0)  # + steering turns right
    prov = vmap.provenance
    assert {"command", "seeds", "date", "machine", "method"} <= set(prov)
    assert prov["command"].startswith("spinalcpg calibrate")


def test_speed_path_rises_strictly_and_avoids_falls():
    rng = np.random.default_rng(0)
    f, a = np.meshgrid(np.linspace(0.4, 1.1, 6), np.linspace(0.25, 1.0, 6), indexing="ij")
    speed = 2.5 * f * a + rng.normal(0, 0.05, f.shape)
    usable = np.ones(f.shape, bool)
    usable[2:4, 4:] = False  # a region that falls
    speed[0, 5] = 3.0  # fast but unusable
    usable[0, 5] = False
    path = fit_speed_path(speed, usable, cost=np.ones(f.shape))
    speeds = [speed[node] for node in path]
    assert np.all(np.diff(speeds) > 0) and all(usable[node] for node in path)
    assert path[0] == (0, 0) and path[-1] == (5, 5)  # the widest span
    for (i, j), (k, m) in zip(path, path[1:], strict=False):
        assert (k - i, m - j) in ((0, 1), (1, 0), (1, 1))
    with pytest.raises(ValueError, match="no grid point"):
        fit_speed_path(speed, np.zeros(f.shape, bool), np.ones(f.shape))


def test_turn_table_is_made_monotonic_and_stops_before_a_fall():
    steering = np.array([-1.0, -0.5, 0.0, 0.5, 1.0])
    measured = np.array([[40.0, 22.0, 1.0, 3.0, -38.0], [90.0, 50.0, 0.0, -45.0, -10.0]])
    fell = np.array([[False] * 5, [False, False, False, False, True]])
    yaw, usable = fit_turn_table(steering, measured, fell)
    assert np.all(np.diff(yaw, axis=1) <= 0)
    assert usable.tolist() == [1.0, 0.5]
    np.testing.assert_allclose(monotone_decreasing([3, 1, 2, 0]), [3, 1.5, 1.5, 0])


def test_bad_velocity_input_raises_naming_the_field():
    for speed, yaw, field in [(-0.1, 0.0, "speed_mps"), (float("nan"), 0.0, "speed_mps"), (11.0, 0.0, "speed_mps"),
                              (1.0, 400.0, "yaw_rate_dps"), (1.0, float("inf"), "yaw_rate_dps"),
                              (True, 0.0, "speed_mps"), (1.0, "fast", "yaw_rate_dps")]:
        with pytest.raises(ValueError, match=field):
            check_velocity_command(speed, yaw)
        with pytest.raises(ValueError, match=field):
            Conditions(speed_mps=speed, yaw_rate_dps=yaw)
    with pytest.raises(ValueError, match="yaw_rate_dps"):
        Conditions(yaw_rate_dps=10.0)  # a yaw rate without a speed
    with pytest.raises(ValueError, match="steering"):
        Conditions(speed_mps=1.0, steering=0.3)
    with pytest.raises(ValueError, match="kp_speed"):
        VelocityGains(kp_speed=-1.0)
    bad = {**MAP, "speed": {**MAP["speed"], "speed_mps": [0.5, 0.4, 2.0]}}
    with pytest.raises(ValueError, match="velocity_map.speed.speed_mps"):
        VelocityMap.from_dict(bad)
    bad = {**MAP, "turn": {**MAP["turn"], "yaw_rate_dps": [[0.0, 1.0, 2.0], [80.0, 0.0, -80.0]]}}
    with pytest.raises(ValueError, match="velocity_map.turn.yaw_rate_dps"):
        VelocityMap.from_dict(bad)
    bad = {**MAP, "speed": {**MAP["speed"], "freq_scale": [0.5, 0.7, 9.0]}}
    with pytest.raises(ValueError, match="velocity_map.speed.freq_scale"):
        VelocityMap.from_dict(bad)
    with pytest.raises(ValueError, match="no velocity map"):
        velocity_map("go2", "gallop")  # a derived gait has none


def test_the_controller_never_sends_nan_and_stands_at_zero_speed():
    vmap = VelocityMap.from_dict(MAP)
    controller = VelocityController(vmap, 0.0, 0.0)
    from spinalcpg.bodies.base import BodyState

    state = BodyState(time=0.01, position=np.zeros(3), yaw=0.0, up_z=1.0, height=0.3,
                      linear_velocity=np.array([np.nan, 0.0, 0.0]), yaw_rate=np.nan,
                      joint_positions=np.zeros(12), joint_velocities=np.zeros(12), foot_contacts=np.ones(4, bool))
    drive = controller(state)
    assert drive.amp_scale == 0.0 and np.isfinite([drive.steering, drive.freq_scale]).all()


@pytest.fixture(scope="module")
def go2_walker(go2_model):
    robot = "go2"
    if not _has_map(robot, "trot", None):
        pytest.skip("the shipped Go2 trot has no velocity map")
    return (*make_walker(robot, model=go2_model), velocity_map(robot))


def test_a_yaw_rate_command_turns_the_way_its_sign_says(go2_walker):
    body, cpg, vmap = go2_walker
    turns = {}
    for yaw_rate in (-25.0, 25.0):
        trace = run_rollout(body, cpg, 5.0, 0, perturbation=0.5, record=True,
                            descending=VelocityController(vmap, 1.0, yaw_rate)).trace
        turns[yaw_rate] = steady_turn(trace, 2.0)[0]
    assert turns[25.0] > 10.0 and turns[-25.0] < -10.0  # + counter-clockwise: the heading grows
    trace = run_rollout(body, cpg, 4.0, 0, record=True, descending=Drive(steering=0.5)).trace
    assert np.sign(steady_turn(trace, 2.0)[0]) == STEERING_YAW_SIGN  # + steering: clockwise


def test_a_speed_command_is_followed(go2_walker):
    body, cpg, vmap = go2_walker
    for speed in (0.5, 1.5):  # with the default reflexes, as the map was calibrated
        result = run_walk(body, cpg, Conditions(speed_mps=speed), 8.0, 0, velocity=vmap, record=True)
        assert steady_turn(result.trace, 4.0)[1] == pytest.approx(speed, rel=0.1)
    reflexes = make_reflexes("default", body, cpg)
    open_loop = run_rollout(body, cpg, 8.0, 0, perturbation=0.5, record=True, reflexes=reflexes,
                            descending=VelocityController(vmap, 1.5, 0.0, OPEN_LOOP))
    assert steady_turn(open_loop.trace, 4.0)[1] == pytest.approx(1.5, rel=0.25)  # the map alone, roughly


def test_the_go2_trot_turns_at_90_deg_per_s_at_1_mps(go2_walker):
    body, cpg, vmap = go2_walker
    for yaw_rate in (-90.0, 90.0):  # issue #13's hardest turn, within its 15 %, with the default reflexes
        result = run_walk(body, cpg, Conditions(speed_mps=1.0, yaw_rate_dps=yaw_rate), 14.0, 0, velocity=vmap,
                          record=True)
        turn, speed = steady_turn(result.trace, 6.0)  # the speed correction settles in about 6 s
        assert result.falls == 0
        assert turn == pytest.approx(yaw_rate, rel=0.15) and speed == pytest.approx(1.0, rel=0.1)


def test_calibration_measures_and_fits_a_small_grid():
    body, cpg = make_walker("ant")
    vmap = calibrate_velocity(body, cpg, CalibrationSettings(seeds=1, seconds=3.0, settle_s=1.0),
                              freq_scales=(0.6, 1.0), amp_scales=(0.6, 1.0), steerings=(-1.0, 0.0, 1.0),
                              command="test", progress=False)
    assert np.all(np.diff(vmap.speed_mps) > 0) and len(vmap.speed_mps) >= 2
    assert np.all(np.diff(vmap.yaw_rate_dps, axis=1) <= 0)
    assert VelocityMap.from_dict(vmap.to_dict()).speed_mps.tolist() == vmap.speed_mps.tolist()
    assert vmap.provenance["seeds"] == [0] and vmap.provenance["command"] == "test"
    with pytest.raises(ValueError, match="steerings"):
        calibrate_velocity(body, cpg, steerings=(-1.0, 1.0), progress=False)
    with pytest.raises(ValueError, match="settle_s"):
        CalibrationSettings(seconds=3.0, settle_s=2.5)


def test_walk_cli_and_env_take_a_velocity_command(go2_walker, tmp_path):
    import json

    import gymnasium as gym

    from spinalcpg.cli import main

    out = tmp_path / "walk.json"
    assert main(["walk", "--seconds", "6", "--speed", "1.0", "--yaw-rate", "20", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["commanded_speed_mps"] == 1.0 and doc["steady_yaw_rate_dps"] > 10.0
    assert main(["walk", "--seconds", "2", "--speed", "-1"]) == 2  # a bad command: one line, exit 2
    env = gym.make("spinalcpg/Go2-v0", target_speed_mps=1.0)
    with pytest.raises(ValueError, match="speed_mps"):
        env.unwrapped.reset(seed=0, options={"speed_mps": -1.0})
    with pytest.raises(ValueError, match="yaw_rate_dps"):
        env.unwrapped.reset(seed=0, options={"speed_mps": 1.0, "yaw_rate_dps": 1e6})
    env.reset(seed=0, options={"speed_mps": 1.0, "yaw_rate_dps": 20.0})
    zero = np.zeros(env.action_space.shape, np.float32)
    for _ in range(300):
        _, _, terminated, _, info = env.step(zero)
        assert not terminated
    env.close()


def test_calibrate_cli_refuses_without_a_destination_and_a_derived_gait(tmp_path):
    from spinalcpg.cli import main

    assert main(["calibrate", "--robot", "ant"]) == 2  # neither --out nor --in-place
    assert main(["calibrate", "--robot", "ant", "--out", str(tmp_path / "a.json"), "--in-place"]) == 2
    assert main(["calibrate", "--robot", "ant", "--gait", "pace", "--out", str(tmp_path / "a.json")]) == 2
    assert not (tmp_path / "a.json").exists()
