"""The Unitree Go2 body adapter: signs, PD servos, errors, determinism and a tuned trot.

Needs mujoco, mujoco-menagerie and the Go2 model (set MENAGERIE_ROOT to an offline copy).
"""

from __future__ import annotations

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("mujoco_menagerie")

from spinalcpg.bodies.go2 import Go2Body, Go2Profile  # noqa: E402
from spinalcpg.conventions import JOINTS_3, LEG_SIDE, LEGS, command_index  # noqa: E402
from spinalcpg.presets import make_walker  # noqa: E402
from spinalcpg.sim.rollout import run_rollout  # noqa: E402

TUNED_PROFILE = Go2Profile()  # the defaults: kp 150, kd 2.5, 100 Hz, scales 0.3/0.6/0.6


def test_trots_forward_without_falling(go2_model):
    body, cpg = make_walker("go2", "trot", model=go2_model)  # the shipped trot on its own profile
    result = run_rollout(body, cpg, 5.0, seed=0, perturbation=0.5)
    assert result.falls == 0
    assert result.mean_forward_speed_mps > 1.0, result
    assert result.lateral_drift_m < 0.05 * result.distance_m
    assert abs(result.heading_change_deg) < 10.0
    assert result.energy_j > 0.0 and result.cost_of_transport > 0.0
    assert all(0.2 < d < 0.9 for d in result.duty_factor.values())


@pytest.mark.parametrize("leg", LEGS)
@pytest.mark.parametrize("joint", JOINTS_3)
def test_single_joint_command_moves_that_joint_in_the_conventional_direction(go2_model, leg, joint):
    body = Go2Body(Go2Profile(kp=100.0, kd=3.0), model=go2_model)
    m, d = body.model, body.data
    m.opt.gravity[:] = 0.0  # the legs swing freely in the air
    body.reset()
    d.qpos[2] = 1.0
    mujoco.mj_forward(m, d)
    li = LEGS.index(leg)
    ci = command_index(leg, joint, 3)
    thigh = m.jnt_bodyid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{leg}_thigh_joint")]

    def foot_and_hip_in_trunk():
        rot = d.xmat[body._trunk_id].reshape(3, 3)
        origin = d.xpos[body._trunk_id]
        return rot.T @ (d.geom_xpos[body._foot_ids[li]] - origin), rot.T @ (d.xpos[thigh] - origin)

    q0 = body.state().joint_positions
    foot0, hip0 = foot_and_hip_in_trunk()
    command = np.zeros(12)
    command[ci] = 0.5
    for _ in range(30):
        body.step(command)
    q1 = body.state().joint_positions
    foot1, _ = foot_and_hip_in_trunk()
    dq = q1 - q0
    # the commanded joint reaches its target, home + sign x 0.5 x joint_scale
    scale = body.profile.joint_scale[JOINTS_3.index(joint)]
    assert abs(abs(dq[ci]) - 0.5 * scale) < 0.02
    assert np.max(np.abs(np.delete(dq, ci))) < 0.01
    moved = foot1 - foot0
    if joint == "abd":
        assert LEG_SIDE[li] * moved[1] > 0.02  # away from the midline on both sides
    elif joint == "hip":
        assert moved[0] < -0.03  # rearward
    else:
        assert moved[2] > 0.02  # flexion pulls the foot up toward the hip
        assert np.linalg.norm(foot1 - hip0) < np.linalg.norm(foot0 - hip0) - 0.02


def test_actuators_become_torque_limited_position_servos(go2_model):
    original_range = go2_model.actuator_ctrlrange.copy()
    body = Go2Body(TUNED_PROFILE, model=go2_model)
    m = body.model
    np.testing.assert_array_equal(go2_model.actuator_ctrlrange, original_range)  # caller's model untouched
    np.testing.assert_array_equal(m.actuator_forcerange, original_range)
    assert np.all(m.actuator_forcelimited == 1)
    assert np.all(m.actuator_biastype == mujoco.mjtBias.mjBIAS_AFFINE)
    np.testing.assert_allclose(m.actuator_gainprm[:, 0], 150.0)
    np.testing.assert_allclose(m.actuator_biasprm[:, 1], -150.0)
    np.testing.assert_allclose(m.actuator_biasprm[:, 2], -2.5)
    for a in range(m.nu):
        np.testing.assert_array_equal(m.actuator_ctrlrange[a], m.jnt_range[m.actuator_trnid[a, 0]])
    # the zero command holds the home pose
    body.reset()
    np.testing.assert_allclose(body.state().joint_positions, np.tile([0.0, 0.9, -1.8], 4))
    name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, int(np.argmax(body.data.ctrl)))
    assert name.endswith("_thigh")


@pytest.mark.parametrize(
    "command",
    [np.zeros(11), np.zeros(13), np.zeros((4, 3)), np.r_[np.zeros(11), np.nan], np.r_[np.inf, np.zeros(11)]],
)
def test_bad_command_raises(go2_model, command):
    body = Go2Body(model=go2_model)
    ctrl = body.data.ctrl.copy()
    with pytest.raises(ValueError):
        body.step(command)
    np.testing.assert_array_equal(body.data.ctrl, ctrl)


def test_commands_are_clipped_at_the_limit_a_motor_program_may_raise(go2_model):
    body = Go2Body(model=go2_model)
    thigh = command_index("FL", "hip", 3)
    body.step(np.full(12, 3.0))  # the gait's reach: +-1
    reach_1 = body.data.ctrl[thigh]
    body.step(np.full(12, 3.0), limit=3.0)  # a righting program's reach: the thigh's target 3x further
    assert body.data.ctrl[thigh] - body._bias[thigh] == pytest.approx(3.0 * (reach_1 - body._bias[thigh]))
    for bad in (0.5, float("nan"), 11.0):
        with pytest.raises(ValueError, match="limit"):
            body.step(np.zeros(12), limit=bad)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(control_dt=0.003),
        dict(control_dt=0.0),
        dict(control_dt=-0.01),
        dict(control_dt=float("nan")),
        dict(kp=-1.0),
        dict(kp=(100.0, 100.0)),
        dict(kd=-0.1),
        dict(joint_scale=0.0),
        dict(joint_scale=(0.3, 0.6, float("nan"))),
    ],
)
def test_invalid_profile_raises_naming_the_field(kwargs):
    field = next(iter(kwargs))
    with pytest.raises(ValueError, match=field):
        Go2Profile(**kwargs)


def test_profile_stores_per_joint_triples():
    p = Go2Profile(kp=120.0, kd=(1.0, 2.0, 3.0), control_dt=0.004)
    assert p.kp == (120.0, 120.0, 120.0)
    assert p.kd == (1.0, 2.0, 3.0)
    assert p.control_dt == 0.004


def test_missing_model_gives_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("MENAGERIE_ROOT", str(tmp_path))
    with pytest.raises(RuntimeError, match="MENAGERIE_ROOT") as info:
        Go2Body()
    assert "Go2 model could not be loaded" in str(info.value)


def test_same_seed_same_trajectory(go2_model):
    def run(seed):
        body, cpg = make_walker("go2", "trot", model=go2_model)
        result = run_rollout(body, cpg, 1.0, seed, perturbation=0.5, record=True)
        doc = result.to_dict()
        doc.pop("steps_per_second")  # wall-clock, not simulation
        return doc, result.trace.position

    (a, pa), (b, pb), (_, pc) = run(3), run(3), run(4)
    assert a == b
    np.testing.assert_array_equal(pa, pb)
    assert not np.array_equal(pa, pc)


def test_the_reflexes_know_the_go2_hips_and_the_sway_reflex_keeps_it_up_under_kicks(go2_model):
    from spinalcpg.reflexes import Walker
    from spinalcpg.sim.conditions import Conditions, run_walk

    body, cpg = make_walker("go2", "trot", model=go2_model)
    walker = Walker.of(body, cpg)
    np.testing.assert_allclose(walker.abd_roll_axis, 1.0)  # every hip_joint turns about the trunk's +x
    assert walker.height_m == body.standing_height
    falls = {}
    for reflexes in ("posture", "posture,sway"):  # two 1.5 m/s kicks, at 3 s (to the left) and 6 s
        falls[reflexes] = run_walk(body, cpg, Conditions(kick_mps=1.5, reflexes=reflexes), 7.0, 0).falls
    assert falls == {"posture": 1, "posture,sway": 0}


def test_actuator_work_is_the_sum_over_every_physics_step_across_power_blocks(go2_model):
    """energy_j = sum of |force x velocity| x timestep over every physics step, whether the steps' powers
    are still in the open block or already summed (the body sums a block of POWER_BLOCK_STEPS at once)."""
    from spinalcpg.bodies.base import POWER_BLOCK_STEPS

    body, cpg = make_walker("go2", "trot", model=go2_model)
    body.reset()
    m, d = body.model, body.data
    expected = 0.0
    for step in range(POWER_BLOCK_STEPS + 3):  # one full block and an open one
        command = cpg.compute(body.control_dt)
        twin = mujoco.MjData(m)  # the same physics step by step, summed here
        mujoco.mj_copyData(twin, m, d)
        twin.ctrl[:] = body._mix @ np.clip(command, -1.0, 1.0) + body._bias
        for _ in range(body.n_substeps):
            mujoco.mj_step(m, twin)
            expected += float(np.abs(twin.actuator_force * twin.actuator_velocity).sum()) * m.opt.timestep
        body.step(command)
        np.testing.assert_array_equal(d.qpos, twin.qpos)
        assert body.energy_j == pytest.approx(expected, rel=1e-12), step
    body.reset()
    assert body.energy_j == 0.0
