"""The ball scene, the ball chaser with its brake, the fetch runner and ``spinalcpg fetch``."""

import json
import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest

pytest.importorskip("mujoco_menagerie")

from spinalcpg.bodies.base import (
    BodyState,  # noqa: E402
    parse_ball_xy,  # noqa: E402
)
from spinalcpg.brainstem.ball_chaser import DEFAULT_BRAKE, TURN_SLOWDOWN, BallBrake, BallChaser  # noqa: E402
from spinalcpg.cli import main  # noqa: E402
from spinalcpg.presets import default_config  # noqa: E402
from spinalcpg.scenes.builder import (  # noqa: E402
    BALL_BODY,
    BALL_MASS_KG,
    BALL_RADIUS_M,
    make_ball_scene,
)
from spinalcpg.tasks.fetch import ball_placements, run_fetch  # noqa: E402


def test_go2_ball_scene_puts_the_ball_back_at_every_reset():
    scene = make_ball_scene("go2", (2.0, -1.5))
    m = scene.body.model
    ball = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, BALL_BODY)
    assert m.body_mass[ball] == pytest.approx(BALL_MASS_KG)
    assert m.geom_size[m.body_geomadr[ball], 0] == pytest.approx(BALL_RADIUS_M)
    np.testing.assert_allclose(scene.ball_position(), [2.0, -1.5, BALL_RADIUS_M])
    scene.body.data.qpos[scene._qpos_adr : scene._qpos_adr + 3] = [5.0, 5.0, 1.0]
    scene.body.reset()
    np.testing.assert_allclose(scene.ball_position(), [2.0, -1.5, BALL_RADIUS_M])
    assert scene.body.state().position[:2] == pytest.approx([0.0, 0.0], abs=1e-9)  # robot unmoved


def test_dm_quadruped_ball_rests_at_the_asked_place_after_every_reset():
    pytest.importorskip("dm_control")
    scene = make_ball_scene("dm-quadruped", (2.0, 1.0))
    start = scene.ball_position()
    np.testing.assert_allclose(start[:2], [2.0, 1.0])
    scene.body.data.qpos[scene._qpos_adr : scene._qpos_adr + 3] = [5.0, 5.0, 1.0]
    scene.body.reset()
    np.testing.assert_allclose(scene.ball_position(), start)


@pytest.mark.parametrize("bad", ["3", "a,b", "1,2,3", "nan,1", (1.0,), None])
def test_bad_ball_position_names_the_argument(bad):
    with pytest.raises(ValueError, match="ball_xy must be two"):
        parse_ball_xy(bad)


def test_bad_ball_option_is_one_clear_line():
    proc = subprocess.run([sys.executable, "-m", "spinalcpg", "fetch", "--ball", "3;1"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "--ball must be two numbers X,Y (m), got '3;1'" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


def test_brake_is_the_spec_law_beyond_the_stop_distance():
    brake = BallBrake()
    assert brake.amp_scale(5.0) == 1.0
    assert brake.amp_scale(brake.stop_distance_m) == pytest.approx(0.3)  # the spec's 0.3 at distance 0
    assert brake.amp_scale(brake.stop_distance_m + 0.5 * brake.radius_m) == pytest.approx(0.65)
    scales = [brake.amp_scale(d) for d in np.linspace(0.0, 3.0, 50)]
    assert all(np.diff(scales) >= 0.0)
    with pytest.raises(ValueError, match="radius_m"):
        BallBrake(radius_m=0.0)
    with pytest.raises(ValueError, match="resume_m"):
        BallBrake(arrive_m=0.5, resume_m=0.4)


def test_chaser_steers_toward_the_ball_and_brakes_near_it():
    z3 = np.zeros(3)
    state = BodyState(time=0.0, position=z3, yaw=0.0, up_z=1.0, height=0.3, linear_velocity=z3, yaw_rate=0.0,
                      joint_positions=np.zeros(12), joint_velocities=np.zeros(12),
                      foot_contacts=np.zeros(4, dtype=bool))
    ball = np.array([0.0, -3.0, 0.1])  # to the right
    chaser = BallChaser(lambda: ball, BALL_RADIUS_M)
    chaser(state)
    out = chaser(BodyState(**{**state.__dict__, "time": 0.1}))
    # far away the brake is off: a hard turn alone slows it, by turn_slowdown per unit steering
    assert out.steering > 0.0 and chaser.distance_m == pytest.approx(2.9)
    assert out.amp_scale == pytest.approx(1.0 - TURN_SLOWDOWN * out.steering) and out.amp_scale < 1.0
    ball[:] = [0.7, 0.0, 0.1]  # 0.6 m away: braking
    assert 0.3 < chaser(BodyState(**{**state.__dict__, "time": 0.2})).amp_scale < 0.6
    ball[:] = [0.4, 0.0, 0.1]  # 0.3 m: arrived, stands at the brake's floor ...
    assert chaser(BodyState(**{**state.__dict__, "time": 0.3})).amp_scale == pytest.approx(0.1)
    ball[:] = [0.6, 0.0, 0.1]  # ... and stays there until the ball is more than resume_m away
    assert chaser(BodyState(**{**state.__dict__, "time": 0.4})).amp_scale == pytest.approx(0.1)
    ball[:] = [0.8, 0.0, 0.1]
    assert chaser(BodyState(**{**state.__dict__, "time": 0.5})).amp_scale > 0.3 and not chaser.arrived
    assert BallChaser(lambda: ball, BALL_RADIUS_M, brake=None)(state).amp_scale == 1.0  # straight ahead


def test_chaser_turn_slowdown_is_checked_and_zero_turns_at_full_amplitude():
    z3 = np.zeros(3)
    state = BodyState(time=0.0, position=z3, yaw=0.0, up_z=1.0, height=0.3, linear_velocity=z3, yaw_rate=0.0,
                      joint_positions=np.zeros(12), joint_velocities=np.zeros(12),
                      foot_contacts=np.zeros(4, dtype=bool))
    behind = np.array([-3.0, -0.5, 0.1])  # an about-turn: a hard turn
    later = BodyState(**{**state.__dict__, "time": 0.1})
    for brake in (DEFAULT_BRAKE, None):
        slowed, full = (BallChaser(lambda: behind, BALL_RADIUS_M, brake=brake, turn_slowdown=k)
                        for k in (TURN_SLOWDOWN, 0.0))
        slowed(state), full(state)  # the first call starts the heading controller's clock
        slowed, full = slowed(later), full(later)
        assert abs(slowed.steering) > 0.5 and slowed.steering == full.steering
        assert full.amp_scale == 1.0 and slowed.amp_scale == pytest.approx(1.0 - TURN_SLOWDOWN * abs(slowed.steering))
    for bad in (-0.1, 1.5, float("nan")):
        with pytest.raises(ValueError, match="turn_slowdown"):
            BallChaser(lambda: behind, BALL_RADIUS_M, turn_slowdown=bad)


def test_placements_are_fixed_by_the_seed_and_in_range():
    first = ball_placements(20, seed=0)
    assert first[:5] == ball_placements(5, seed=0)
    distances = [math.hypot(x, y) for x, y in first]
    assert 3.0 <= min(distances) and max(distances) <= 8.0


def test_go2_reaches_a_ball_and_brakes_by_it(tmp_path, capsys):
    out = tmp_path / "fetch.json"
    assert main(["fetch", "--ball", "3,1", "--seconds", "8", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["reached"] and doc["falls"] == 0 and doc["time_to_reach_s"] < 6.0
    assert doc["ball_pushed_m"] < 0.3 and doc["overshoot_m"] < 0.05
    assert doc["ball_start_xy"] == [3.0, 1.0] and doc["brake"] is True
    printed = capsys.readouterr().out
    assert "time to reach" in printed and "ball pushed" in printed


def test_without_the_brake_the_go2_runs_the_ball_over():
    config, meta = default_config("go2", "trot")  # what `fetch` runs
    result = run_fetch("go2", (3.0, 0.0), config, seconds=5.0, brake=False, body_profile=meta.get("body_profile"))
    assert result.reached and result.ball_pushed_m > 1.0 and not result.brake
