"""Through the Gymnasium environment: a policy that walks its own way takes over behind the probe gate.

The policy is a second CPG running a shipped config at its own rhythm (the evolved Go2 trot,
:func:`spinalcpg.learning.run.gait_actor`), stepping ``spinalcpg/Go2-v0`` (the hand-tuned trot's
CPG, the env's own 1000-step episodes, resets without a seed keep the gate's competence) as an RL
agent would, through the env's ``actor_observation()``. Prints every ``--every``
steps the gate's w, competence, the mean forward speed since the last line and the falls, for
the probe gate and the agreement rule.

    python benchmarks/bench_env_handover.py --steps 30000 --seed 0
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import spinalcpg  # noqa: F401 -- registers the environments
from spinalcpg.learning.run import gait_actor
from spinalcpg.presets import preset_path


def run(gate: str, steps: int, seed: int, every: int, policy_config: str) -> None:
    env = gym.make("spinalcpg/Go2-v0", config_path=str(preset_path("go2", "trot", "handtuned")), gate=gate)
    u = env.unwrapped
    policy = gait_actor(policy_config, u.body)
    env.reset(seed=seed)
    policy.reset()
    falls, speeds = 0, []
    for step in range(1, steps + 1):
        action = policy.act(u.actor_observation())
        _, _, terminated, truncated, info = env.step(action.astype(np.float32))
        speeds.append(info["forward_speed_mps"])
        if terminated or truncated:
            falls += int(terminated)
            env.reset()
            policy.reset()
        if step % every == 0:
            print(f"{gate:>9s} step {step:6d}: w {info['cpg_weight']:.3f}, competence {info['competence']:.3f}, "
                  f"speed {np.mean(speeds[-every:]):.3f} m/s, falls {falls}", flush=True)
    env.close()


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=30_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--every", type=int, default=5_000, help="steps between lines (default 5000)")
    p.add_argument("--policy-config", default=str(preset_path("go2", "trot")),
                   help="the config the policy's CPG runs (default: the evolved Go2 trot)")
    args = p.parse_args()
    for gate in ("probe", "agreement"):
        run(gate, args.steps, args.seed, args.every, args.policy_config)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
