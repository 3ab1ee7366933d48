"""The dm_control quadruped body adapter: channel mapping and signs, errors, determinism, a tuned trot.

Needs mujoco and dm-control (only its XML files are read; nothing under dm_control is imported).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from spinalcpg.bodies.dm_quadruped import (  # noqa: E402
    DmQuadrupedBody,
    DmQuadrupedProfile,
    dm_quadruped_xml,
)
from spinalcpg.conventions import LEG_FORE_AFT, LEG_SIDE, LEGS, TENDON_CHANNELS  # noqa: E402
from spinalcpg.cpg.config import SpinalCPGConfig  # noqa: E402
from spinalcpg.cpg.network import SpinalCPG  # noqa: E402
from spinalcpg.sim.rollout import run_rollout  # noqa: E402

try:
    dm_quadruped_xml()
except RuntimeError as exc:  # pragma: no cover - depends on the environment
    pytest.skip(f"dm-control is not installed: {exc}", allow_module_level=True)

# Tuned (random search + hill climb; 10 seeds x 20 s, perturbation 0.5: 0.79 +- 0.00 m/s,
# no falls, mean |lateral drift| 0.79 m, mean |heading change| 2.5 deg, CoT 5.6).
# TUNED_PROFILE equals the DmQuadrupedProfile defaults; every channel drives its own actuator.
TUNED_PROFILE = DmQuadrupedProfile(
    control_dt=0.01,
    yaw_scale=0.7,
    yaw_neutral=-0.3,
    lift_scale=1.037,
    lift_neutral=0.063,
    extend_scale=0.796,
    extend_neutral=-0.004,
)
TUNED_TROT = SpinalCPGConfig(
    frequency=2.06, phase_offsets=(0.0, 0.5, 0.5, 0.0), hip_amplitude=1.0, knee_amplitude=0.918,
    abd_amplitude=0.089, knee_offset=-2.298, stance_power=1.0, swing_power=0.998, knee_swing_mult=0.961,
    knee_stance_mult=0.370, duty_factor=0.529, base_amplitude=0.5, max_amplitude=1.0, maturation_steps=100,
)

# Faster, with the extend channel also swinging the yaw joint (extend_yaw): 1.50 +- 0.02 m/s,
# no falls, but mean |lateral drift| 2.6 m and mean |heading change| 8.9 deg over 20 s; CoT 4.2.
FAST_PROFILE = DmQuadrupedProfile(
    control_dt=0.01,
    yaw_scale=0.384,
    yaw_neutral=-0.1,
    lift_scale=0.980,
    lift_neutral=0.120,
    extend_scale=0.796,
    extend_neutral=-0.004,
    extend_yaw=0.516,
)
FAST_TROT = dataclasses.replace(
    TUNED_TROT,
    frequency=1.818,
    knee_amplitude=0.994,
    abd_amplitude=0.056,
    swing_power=1.0,
    knee_stance_mult=0.397,
    duty_factor=0.610,
)

_SUFFIX = {"FL": "front_left", "FR": "front_right", "RL": "back_left", "RR": "back_right"}


@pytest.fixture(scope="module")
def body():
    return DmQuadrupedBody()


@pytest.fixture(scope="module")
def tuned_body():
    return DmQuadrupedBody(TUNED_PROFILE)


def _toes_in_trunk_frame(b: DmQuadrupedBody) -> np.ndarray:
    d = b.data
    rot = d.xmat[b._trunk_id].reshape(3, 3)
    return (d.geom_xpos[b._foot_ids] - d.xpos[b._trunk_id]) @ rot


def test_layout_and_names(body):
    assert body.name == "dm-quadruped"
    assert body.layout == "tendons"
    assert body.n_commands == 12
    assert body.foot_geoms == ("toe_front_left", "toe_front_right", "toe_back_left", "toe_back_right")
    assert body.actuator_names[:3] == ("yaw_front_left", "lift_front_left", "extend_front_left")
    assert body.actuator_names[6:9] == ("yaw_back_left", "lift_back_left", "extend_back_left")


def test_model_faces_plus_x_and_stands(body):
    s = body.reset()
    m, d = body.model, body.data
    eye = d.geom_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "eye_l")]
    assert eye[0] > s.position[0] + 0.1  # the head is at +x
    assert abs(s.yaw) < 1e-9 and s.up_z > 0.999
    assert s.foot_contacts.all()
    toes = d.geom_xpos[body._foot_ids]
    assert np.all(np.sign(toes[:, 0]) == [1, 1, -1, -1]) and np.all(np.sign(toes[:, 1]) == LEG_SIDE)
    for _ in range(50):  # already settled: holding the neutral command does not move it
        body.step(np.zeros(12))
    assert np.allclose(body.state().position, s.position, atol=2e-3)


@pytest.mark.parametrize("leg", range(4))
@pytest.mark.parametrize("channel", range(3))
def _hold(b: DmQuadrupedBody, cmd: np.ndarray, steps: int = 50) -> tuple[np.ndarray, np.ndarray]:
    """From the standing pose, hold ``cmd``; the leg joint angles and toes (trunk frame) after."""
    b.reset()
    for _ in range(steps):
        b.step(cmd)
    return b.data.qpos[7:].copy(), _toes_in_trunk_frame(b)


@pytest.fixture(scope="module")
def weightless():
    """A body floating free (gravity and contacts off), and its pose after holding the zero command 1 s."""
    b = DmQuadrupedBody()
    b.model.opt.gravity[:] = 0.0
    b.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return b, _hold(b, np.zeros(12))


@pytest.mark.parametrize("leg", range(4))
@pytest.mark.parametrize("channel", range(3))
def test_each_channel_drives_its_own_actuator_and_joints_with_convention_signs(weightless, leg, channel):
    b, (q0, toes0) = weightless
    b.reset()
    ctrl0 = b.data.ctrl.copy()
    cmd = np.zeros(12)
    cmd[3 * leg + channel] = 0.5
    b.step(cmd)
    changed = np.flatnonzero(np.abs(b.data.ctrl - ctrl0) > 1e-12)
    name = f"{TENDON_CHANNELS[channel]}_{_SUFFIX[LEGS[leg]]}"
    assert [b.model.actuator(i).name for i in changed] == [name]
    q, toes = _hold(b, cmd)
    # joints: this leg's moved, every other leg's stayed put
    dq = (q - q0).reshape(4, 4)  # model leg order FL, FR, BR, BL; joints yaw, pitch, knee, ankle
    model_leg = ["FL", "FR", "RR", "RL"].index(LEGS[leg])
    assert np.abs(np.delete(dq, model_leg, axis=0)).max() < 1e-3
    yaw, pitch, knee, ankle = dq[model_leg]
    if channel == 0:  # the yaw joint alone
        assert abs(yaw) > 0.1 and max(abs(pitch), abs(knee), abs(ankle)) < 1e-3
    elif channel == 1:  # lift tendon = 0.5 pitch - 0.5 ankle (the knee only where a limit binds)
        assert abs(yaw) < 1e-3 and pitch < -0.05 and ankle > 0.05 and abs(knee) < 0.5 * abs(pitch)
    else:  # extend tendon = -0.75 knee: rearward = radially in on a front leg, out on a rear leg
        fa = LEG_FORE_AFT[leg]
        assert abs(yaw) < 1e-3 and fa * knee > 0.05 and fa * pitch < 0.0 and fa * ankle < 0.0
    # the toe moves as the conventions say; no other toe moves
    delta = toes - toes0
    assert np.abs(np.delete(delta, leg, axis=0)).max() < 1e-3
    dx, dy, dz = delta[leg]
    if channel == 0:  # yaw +: away from the midline
        assert dy * LEG_SIDE[leg] > 0.03
    elif channel == 1:  # lift +: raised
        assert dz > 0.05
    else:  # extend +: rearward
        assert dx < -0.02


def test_extend_yaw_mix_stays_in_the_leg_and_moves_the_foot_rearward():
    plain, mixed = DmQuadrupedBody(), DmQuadrupedBody(DmQuadrupedProfile(yaw_scale=0.4, extend_yaw=0.3))
    for b in (plain, mixed):
        b.model.opt.gravity[:] = 0.0
        b.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    rest = {id(b): _hold(b, np.zeros(12))[1] for b in (plain, mixed)}
    for leg in range(4):
        cmd = np.zeros(12)
        cmd[3 * leg + 2] = 0.5
        dx = []
        for b in (plain, mixed):
            b.reset()
            ctrl0 = b.data.ctrl.copy()
            b.step(cmd)
            changed = {b.model.actuator(i).name for i in np.flatnonzero(np.abs(b.data.ctrl - ctrl0) > 1e-12)}
            want = {f"extend_{_SUFFIX[LEGS[leg]]}"} | ({f"yaw_{_SUFFIX[LEGS[leg]]}"} if b is mixed else set())
            assert changed == want
            delta = _hold(b, cmd)[1] - rest[id(b)]
            assert np.abs(np.delete(delta, leg, axis=0)).max() < 1e-3
            dx.append(delta[leg, 0])
        assert dx[1] < dx[0] < 0.0  # the yaw mix adds rearward reach


@pytest.mark.parametrize(
    "command",
    [np.zeros(11), np.zeros(13), np.zeros((4, 3)), np.full(12, np.nan), np.r_[np.zeros(11), np.inf]],
)
def test_bad_commands_raise(body, command):
    body.reset()
    ctrl = body.data.ctrl.copy()
    with pytest.raises(ValueError):
        body.step(command)
    assert np.array_equal(body.data.ctrl, ctrl)


@pytest.mark.parametrize("dt", [0.0, 0.003, 0.0125, 0.021, -0.01, float("nan"), 0.2])
def test_control_dt_must_be_a_multiple_of_the_timestep(dt):
    with pytest.raises(ValueError, match="control_dt"):
        DmQuadrupedProfile(control_dt=dt)


@pytest.mark.parametrize(
    "field, value",
    [("yaw_scale", 0.0), ("lift_scale", 1.2), ("extend_scale", 0.9), ("lift_neutral", 0.7),
     ("extend_neutral", 0.5), ("yaw_neutral", -0.6), ("extend_yaw", -0.1), ("extend_scale", "x")],
)
def test_profile_validation_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        DmQuadrupedProfile(**{field: value})


def test_profile_reach_must_fit_the_ctrlrange():
    with pytest.raises(ValueError, match="lift"):
        DmQuadrupedProfile(lift_neutral=0.5, lift_scale=1.0)
    with pytest.raises(ValueError, match="yaw"):
        DmQuadrupedProfile(yaw_scale=0.8, extend_yaw=0.3)
    assert DmQuadrupedProfile(control_dt=0.015).control_dt == 0.015


def _trajectory(b: DmQuadrupedBody, seed: int, steps: int) -> np.ndarray:
    b.reset(np.random.default_rng(seed), perturbation=0.5)
    cpg = SpinalCPG(12, 3, TUNED_TROT)
    out = []
    for _ in range(steps):
        b.step(cpg.compute_tendon(b.control_dt))
        out.append(np.r_[b.data.qpos, b.data.qvel])
    return np.array(out)


def test_same_seed_same_trajectory(tuned_body):
    a = _trajectory(tuned_body, 3, 100)
    b = _trajectory(tuned_body, 3, 100)
    c = _trajectory(tuned_body, 4, 100)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def _walk(b: DmQuadrupedBody, trot, seconds: float = 5.0, seed: int = 0) -> tuple[float, float, float]:
    """Walk ``seconds`` from a perturbed start; (speed, lateral drift, heading change). Asserts no fall."""
    result = run_rollout(b, SpinalCPG(12, 3, trot), seconds, seed, perturbation=0.5)
    assert result.falls == 0
    return result.mean_forward_speed_mps, result.lateral_drift_m, np.radians(result.heading_change_deg)


def test_tuned_trot_walks_forward_without_falling(tuned_body):
    speed, drift, turn = _walk(tuned_body, TUNED_TROT)
    assert speed > 0.6, speed
    assert abs(drift) < 0.5 and abs(turn) < 0.2, (drift, turn)


def test_fast_trot_with_the_yaw_mix_runs_over_one_metre_per_second():
    speed, drift, turn = _walk(DmQuadrupedBody(FAST_PROFILE), FAST_TROT)
    assert speed > 1.0, speed
    assert abs(drift) < 1.0 and abs(turn) < 0.3, (drift, turn)


def test_a_ball_scene_keeps_the_trunk_first_and_rests_the_ball_where_asked():
    from spinalcpg.scenes import make_ball_scene

    scene = make_ball_scene("dm-quadruped", (3.0, 0.0))
    s = scene.body.reset()
    ball = scene.ball_position()
    assert ball[0] == pytest.approx(3.0, abs=1e-3) and abs(ball[1]) < 1e-3 and ball[2] < 0.2
    assert s.height == pytest.approx(scene.body.standing_height)
    assert scene.body.data.qpos[0:3] == pytest.approx(DmQuadrupedBody().data.qpos[0:3], abs=1e-6)
