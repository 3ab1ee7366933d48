"""The control loop: stages in order, reset by the loop on every reset, the same in rollouts and the env."""

import numpy as np
import pytest

pytest.importorskip("mujoco")

from spinalcpg.bodies import get_robot, make_body, robot_names  # noqa: E402
from spinalcpg.bodies.falls import is_fallen  # noqa: E402
from spinalcpg.cpg.drive import Drive  # noqa: E402
from spinalcpg.presets import make_walker  # noqa: E402
from spinalcpg.sim.loop import ControlLoop, standard_stages  # noqa: E402
from spinalcpg.sim.rollout import run_rollout  # noqa: E402


class Counter:
    """A post-CPG stage that counts its calls and resets, and can collapse the robot after some steps."""

    def __init__(self, collapse_after: int | None = None):
        self.calls = self.resets = self.since_reset = 0
        self.collapse_after = collapse_after

    def reset(self):
        self.resets += 1
        self.since_reset = 0

    def __call__(self, signals):
        self.calls += 1
        self.since_reset += 1
        if self.collapse_after is not None and self.since_reset > self.collapse_after:
            signals.command = np.tile([0.0, 1.0, 0.0], 4)  # every dm quadruped foot pulled up: it drops


def test_the_loop_resets_every_stage_on_every_reset_including_after_a_fall():
    body, cpg = make_walker("dm-quadruped", "trot")
    counter = Counter(collapse_after=100)
    result = run_rollout(body, cpg, 6.0, seed=0, reflexes=[counter], auto_reset=True)
    assert result.falls >= 1
    assert counter.resets == 1 + result.falls  # the start and one restart per fall
    assert counter.calls == result.control_steps


def test_stages_run_in_order_and_the_brainstem_drive_reaches_the_cpg():
    body, cpg = make_walker("dm-quadruped", "trot")
    seen = []

    class Spy(Counter):
        def __call__(self, signals):
            seen.append((signals.drive.steering, signals.cpg_command is signals.command))

    loop = ControlLoop(body, standard_stages(body, cpg, Drive(steering=0.25), [Spy()]))
    loop.reset()
    loop.step()
    assert seen == [(0.25, True)]  # after the CPG, before anything changed its command


def test_a_stage_without_reset_is_refused():
    body = make_body("dm-quadruped")
    with pytest.raises(ValueError, match="reset"):
        ControlLoop(body, [lambda signals: None])


def test_a_stage_added_to_the_list_runs_in_the_gymnasium_env_too():
    import gymnasium as gym

    counter = Counter()
    env = gym.make("spinalcpg/DmQuadruped-v0", target_speed_mps=1.0, reflexes=[counter])
    _, info = env.reset(seed=0)
    for _ in range(5):
        _, _, _, _, info = env.step(info["cpg_command"].astype(np.float32))
    assert counter.resets == 1 and counter.calls == 6  # planned once at reset, then once per step
    env.reset(seed=1)
    assert counter.resets == 2
    env.close()


class Overrule(Counter):
    """A reflex-like stage that replaces the CPG's command with a fixed one."""

    def __init__(self, command):
        super().__init__()
        self.command = np.asarray(command, dtype=float)

    def __call__(self, signals):
        super().__call__(signals)
        signals.command = self.command.copy()


def test_the_gymnasium_envs_gate_blends_the_reflex_corrected_command_as_rollouts_do():
    import gymnasium as gym

    command = np.tile([0.1, -0.2, 0.3], 4)
    env = gym.make("spinalcpg/DmQuadruped-v0", target_speed_mps=1.0, reflexes=[Overrule(command)])
    _, info = env.reset(seed=0)
    action = -info["cpg_command"].astype(np.float32)  # an actor opposite to the CPG
    _, _, _, _, info = env.step(action)
    w = info["blend_weight"]
    assert 0.0 < w < 1.0
    np.testing.assert_allclose(info["motor_command"], w * command + (1.0 - w) * action, atol=1e-6)
    env.close()


def test_the_gymnasium_envs_follower_compares_the_blend_with_the_reflex_corrected_command():
    """An action equal to the command the reflexes left (a copy of what the CPG side sends) is no rhythm
    to follow, as in a rollout; compared with the CPG's command before the reflexes it looked like one."""
    import gymnasium as gym

    command = np.tile([0.1, -0.2, 0.3], 4)
    env = gym.make("spinalcpg/DmQuadruped-v0", target_speed_mps=1.0, reflexes=[Overrule(command)], gate="probe")
    env.reset(seed=0)
    shifts = []
    for _ in range(300):  # 3 s at the gate's w, 0.9 (the first probe starts after 4 s)
        _, _, terminated, truncated, info = env.step(command.astype(np.float32))
        shifts.append(info["probe"]["follow_shift"])
        if terminated or truncated:
            break
    assert len(shifts) == 300
    assert max(abs(s) for s in shifts) == 0.0
    env.close()


def test_registry_lookups_by_name():
    assert {"go2", "dm-quadruped"} <= set(robot_names())
    for name in robot_names():
        entry = get_robot(name)
        assert entry.name == name and entry.body_type.name == name
        assert entry.env_id.startswith("spinalcpg/")
    with pytest.raises(ValueError, match="robot must be one of"):
        get_robot("spot")


def test_standing_height_and_the_fall_test_use_the_ground_beneath():
    from spinalcpg.scenes import Scene, make_scene_body

    body = make_scene_body("dm-quadruped", Scene(terrain="slope:20"))
    state = body.reset()
    assert state.height == pytest.approx(body.standing_height)
    d = body.data  # carry the standing robot 10 m up the slope, onto raised ground
    ground = body.ground_height(10.0, 0.0)
    assert ground > 3.0
    d.qpos[0] += 10.0
    d.qpos[2] += ground
    import mujoco

    mujoco.mj_forward(body.model, d)
    raised = body.state()
    assert raised.height == pytest.approx(state.height, abs=1e-6)
    assert raised.position[2] > ground and not is_fallen(raised, body.standing_height)
