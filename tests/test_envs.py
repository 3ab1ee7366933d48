"""The Gymnasium environments: registration, the env checker, and PPO from Stable-Baselines3."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import spinalcpg
from spinalcpg.actors.base import observation_size
from spinalcpg.bodies.registry import ROBOTS

#: Skip the CPG-only speed measurement at construction (about 0.8 x the Go2 trot).
TARGET_SPEED = 1.3


@pytest.fixture(scope="module")
def go2_env():
    env = gym.make("spinalcpg/Go2-v0", target_speed_mps=TARGET_SPEED)
    yield env
    env.close()


def test_import_spinalcpg_registers_every_robot_s_id_and_register_envs_names_it():
    gym.register_envs(spinalcpg)
    for entry in ROBOTS.values():
        assert entry.env_id in gym.registry
        assert gym.registry[entry.env_id].kwargs["robot"] == entry.name


def test_go2_env_passes_the_env_checker(go2_env):
    check_env(go2_env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize("env_id", [e.env_id for e in ROBOTS.values() if e.name != "go2"])
def test_every_other_registered_env_passes_the_env_checker(env_id):
    env = gym.make(env_id, target_speed_mps=0.5)
    check_env(env.unwrapped, skip_render_check=True)
    n = env.unwrapped.body.n_commands
    assert env.action_space.shape == (n,) and env.observation_space.shape == (observation_size(n),)


def test_go2_env_spaces_reward_and_gate(go2_env):
    env = go2_env
    assert env.action_space.shape == (12,)
    assert env.observation_space.shape == (observation_size(12),)
    obs, info = env.reset(seed=3)
    assert info["cpg_weight"] == pytest.approx(0.9) and info["competence"] == 0.0
    rewards = []
    for _ in range(300):
        obs, reward, terminated, truncated, info = env.step(np.zeros(12, dtype=np.float32))
        rewards.append(reward)
        assert not terminated
    # the CPG walks the robot, but a zero actor earns no competence and w stays at 0.9
    assert np.mean(rewards[100:]) > 1.0
    assert info["competence"] == 0.0 and info["cpg_weight"] == pytest.approx(0.9)
    with pytest.raises(ValueError, match="action"):
        env.step(np.full(12, np.nan, dtype=np.float32))


def test_go2_env_is_truncated_at_its_time_limit(go2_env):
    _, info = go2_env.reset(seed=0)
    for _ in range(1000):  # a CPG copy: the action is the CPG's command of the step
        _, _, terminated, truncated, info = go2_env.step(info["cpg_command"].astype(np.float32))
        assert not terminated
    # a CPG copy's one probe in 10 s (at 4 s, 1 s ramps and a 1 s hold) scores fully: competence_rate 0.25
    assert truncated and info["probe"]["probes"] == 1 and info["probe"]["failed"] == 0
    assert info["competence"] == pytest.approx(0.25, abs=0.02)


def test_go2_env_info_shows_the_probe_and_the_agreement_rule_is_there_by_name():
    from spinalcpg.presets import preset_path

    # the hand-tuned trot, whose CPG-only speed (1.56 m/s) the target 1.3 = 0.8 x 1.625 m/s stands for
    env = gym.make("spinalcpg/Go2-v0", target_speed_mps=TARGET_SPEED,
                   config_path=str(preset_path("go2", "trot", "handtuned")))
    _, info = env.reset(seed=0)
    assert info["gate"] == "probe" and info["probe"]["phase"] == "wait" and info["probe"]["weight"] is None
    seen = []
    for _ in range(700):  # a zero actor: its first probe (at 4 s) slows the robot and the guard ends it
        _, _, terminated, _, info = env.step(np.zeros(12, dtype=np.float32))
        assert not terminated
        seen.append((info["probe"]["phase"], info["blend_weight"], info["cpg_weight"]))
        assert abs(info["probe"]["follow_shift"]) < 1e-9  # a command that only scales the CPG's moves no rhythm
    assert {"wait", "in", "hold"} <= {phase for phase, _, _ in seen}
    assert min(b for _, b, _ in seen) == pytest.approx(0.5) and min(w for _, _, w in seen) == pytest.approx(0.9)
    assert info["probe"]["probes"] == 1 and info["probe"]["last_score"] == 0.0 and info["competence"] == 0.0
    env.close()
    env = gym.make("spinalcpg/Go2-v0", target_speed_mps=TARGET_SPEED, gate="agreement")
    _, info = env.reset(seed=0)
    assert info["gate"] == "agreement" and info["probe"] is None and info["blend_weight"] == info["cpg_weight"]
    env.close()


def test_ppo_trains_on_the_go2_env(go2_env):
    sb3 = pytest.importorskip("stable_baselines3")
    import torch

    torch.set_num_threads(1)
    model = sb3.PPO("MlpPolicy", go2_env, n_steps=1000, batch_size=250, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=2000)
    action, _ = model.predict(go2_env.reset(seed=1)[0], deterministic=True)
    assert action.shape == (12,) and np.all(np.isfinite(action))


def test_a_policy_that_walks_its_own_way_takes_over_through_the_env_behind_the_probe_gate():
    """A second CPG (the evolved trot, at its own rhythm) as the agent: the probe gate lends it
    control and lowers w within 3000 steps; the agreement rule keeps w at 0.9 on the same steps."""
    from spinalcpg.learning.run import gait_actor
    from spinalcpg.presets import preset_path

    weights = {}
    for gate in ("probe", "agreement"):
        env = gym.make("spinalcpg/Go2-v0", config_path=str(preset_path("go2", "trot", "handtuned")), gate=gate)
        u = env.unwrapped
        policy = gait_actor(str(preset_path("go2", "trot")), u.body)
        env.reset(seed=0)
        for _ in range(3000):
            action = policy.act(u.actor_observation())
            _, _, terminated, truncated, info = env.step(action.astype(np.float32))
            assert not terminated
            if truncated:
                env.reset()
                policy.reset()
        weights[gate] = info["cpg_weight"]
        env.close()
    assert weights["probe"] < 0.75 and weights["agreement"] == pytest.approx(0.9)
