import copy
import pickle

import numpy as np
import pytest

pytest.importorskip("mujoco_menagerie")

from spinalcpg.bodies import make_body  # noqa: E402
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG  # noqa: E402
from spinalcpg.presets import default_config, make_walker  # noqa: E402
from spinalcpg.sim.rollout import run_rollout  # noqa: E402


@pytest.fixture(scope="module")
def go2():
    return make_body("go2")


def test_dt_mismatch_is_an_error(go2):
    cpg = SpinalCPG(12, 3, default_config("go2")[0])
    with pytest.raises(ValueError, match="does not match the body's control period"):
        run_rollout(go2, cpg, 1.0, dt=0.005)


def test_layout_mismatch_and_bad_arguments(go2):
    with pytest.raises(ValueError, match="commands"):
        run_rollout(go2, SpinalCPG(16, 4), 1.0)
    cpg = SpinalCPG(12, 3)
    with pytest.raises(ValueError, match="seconds"):
        run_rollout(go2, cpg, 0.0)
    with pytest.raises(ValueError, match="seed"):
        run_rollout(go2, cpg, 1.0, seed=-1)


def test_a_fall_is_counted_once_and_auto_reset_counts_each(go2):
    cpg = SpinalCPG(12, 3, default_config("go2")[0])

    def flip_at_half_a_second(state, cpg_command):
        # A test-only shove: at t = 0.5 s of each segment the trunk is turned upside down.
        if abs(state.time - 0.5) < 1e-9:
            go2.data.qpos[2] = 0.4
            go2.data.qpos[3:7] = [0.0, 1.0, 0.0, 0.0]
        return cpg_command

    result = run_rollout(go2, cpg, 3.0, motor=flip_at_half_a_second)
    assert result.falls == 1  # lying there for 2.5 s is one fall
    assert 0.5 < result.time_to_first_fall_s < 0.6
    again = run_rollout(go2, cpg, 3.0, motor=flip_at_half_a_second, auto_reset=True)
    assert again.falls >= 3  # reset, walk 0.5 s, flipped again ...
    stopped = run_rollout(go2, cpg, 3.0, motor=flip_at_half_a_second, stop_on_fall=True)
    assert stopped.falls == 1 and stopped.control_steps < 60


def test_trace_and_descending_function(go2):
    cpg = SpinalCPG(12, 3, default_config("go2")[0])
    seen = []

    def descending(state):
        seen.append(state.time)
        return Drive(steering=0.3, amp_scale=0.8)

    result = run_rollout(go2, cpg, 0.5, descending=descending, record=True)
    tr = result.trace
    n = result.control_steps
    assert len(seen) == n == 50
    assert tr.position.shape == (n, 3) and tr.phases.shape == (n, 4) and tr.commands.shape == (n, 12)
    np.testing.assert_allclose(tr.steering, 0.3)
    np.testing.assert_allclose(tr.amp_scale, 0.8)
    assert np.all(np.isnan(tr.cpg_weight))
    np.testing.assert_allclose(tr.time_s, np.arange(1, n + 1) * go2.control_dt)


@pytest.mark.parametrize("robot", ["go2", "dm-quadruped"])
def test_copied_and_pickled_walkers_step_like_the_original_and_apart_from_it(robot):
    """Bodies and CPGs keep views into their own buffers: a copy must get its own, rebuilt."""
    body, cpg = make_walker(robot, "trot")
    step = cpg.compute_tendon if body.layout == "tendons" else cpg.compute
    for _ in range(20):
        body.step(step(body.control_dt))
    twins = [copy.deepcopy((body, cpg)), pickle.loads(pickle.dumps((body, cpg)))]
    for _ in range(20):
        command = step(body.control_dt)
        body.step(command)
        for twin_body, twin_cpg in twins:
            twin_step = twin_cpg.compute_tendon if body.layout == "tendons" else twin_cpg.compute
            np.testing.assert_array_equal(twin_step(body.control_dt), command)
            twin_body.step(command)
            np.testing.assert_array_equal(twin_body.data.qpos, body.data.qpos)
    assert twins[0][0].energy_j == pytest.approx(body.energy_j)
    twins[0][0].reset()  # the twin is apart: resetting it leaves the original where it is
    assert body.data.time > 0.3 and twins[0][0].data.time == 0.0
    twin_cpg = twins[0][1]
    twin_step = twin_cpg.compute_tendon if body.layout == "tendons" else twin_cpg.compute
    twin_step(body.control_dt)  # the twin CPG one step ahead: the original does not follow
    assert not np.array_equal(twin_step(body.control_dt), step(body.control_dt))

