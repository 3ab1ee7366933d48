"""The competence estimator and the rate-limited gate (no physics)."""

import math

import numpy as np
import pytest

from spinalcpg.gating import CompetenceGate
from spinalcpg.gating.competence import CompetenceEstimator, RateLimitedGate, upright_score, walking_reward

DT = 0.01
TARGET = 1.0


def _walk(estimator, actor_fn, seconds, speed=1.5, up_z=1.0, fall_at=None):
    """Feed a sinusoidal 'walking' command; the actor's command comes from actor_fn(m, rng)."""
    rng = np.random.default_rng(0)
    phase_shift = np.arange(12) * 0.5
    for k in range(int(seconds / DT)):
        m = 0.6 * np.sin(2 * np.pi * 3.5 * k * DT + phase_shift)
        estimator.update(actor_fn(m, rng), m, speed, up_z, fell=(k == fall_at))
    return estimator.competence


def test_only_an_actor_whose_command_walks_earns_competence():
    zero = _walk(CompetenceEstimator(TARGET, DT), lambda m, rng: np.zeros(12), 60)
    random = _walk(CompetenceEstimator(TARGET, DT), lambda m, rng: rng.uniform(-1, 1, 12), 60)
    constant = _walk(CompetenceEstimator(TARGET, DT), lambda m, rng: np.full(12, 0.3), 60)
    copy = _walk(CompetenceEstimator(TARGET, DT), lambda m, rng: m, 60)
    assert zero == 0.0 and random == 0.0 and constant == 0.0
    assert copy == pytest.approx(1.0 - math.exp(-60 / 20), abs=0.02)


def test_competence_needs_the_robot_to_walk_upright():
    standing = _walk(CompetenceEstimator(TARGET, DT), lambda m, rng: m, 60, speed=0.0)
    slow = _walk(CompetenceEstimator(TARGET, DT), lambda m, rng: m, 60, speed=0.5)
    tilted = _walk(CompetenceEstimator(TARGET, DT), lambda m, rng: m, 60, up_z=0.3)
    assert standing == 0.0 and tilted == 0.0
    assert slow == pytest.approx(0.5 * (1.0 - math.exp(-3)), abs=0.02)


def test_a_fall_costs_competence_at_once():
    est = CompetenceEstimator(TARGET, DT)
    before = _walk(est, lambda m, rng: m, 60)
    est.update(np.zeros(12), np.ones(12), 1.5, 1.0, fell=True)
    assert est.competence == pytest.approx(before - 0.3)


def test_estimator_rejects_bad_parameters():
    with pytest.raises(ValueError, match="target_speed_mps"):
        CompetenceEstimator(0.0, DT)
    with pytest.raises(ValueError, match="window_s"):
        CompetenceEstimator(TARGET, DT, window_s=0.001)
    with pytest.raises(ValueError, match="fall_cost"):
        CompetenceEstimator(TARGET, DT, fall_cost=2.0)


def test_gate_weight_never_jumps():
    gate = RateLimitedGate(max_fall_per_s=0.01, max_rise_per_s=0.05)
    weights = [gate.step(1.0, DT) for _ in range(10_000)]
    steps = np.diff([0.9] + weights)
    assert np.all(steps <= 1e-12) and np.all(steps >= -0.01 * DT - 1e-12)
    assert weights[-1] == pytest.approx(CompetenceGate().w_floor)  # 0.9 -> 0.4 at 0.01/s: 50 s
    assert weights[int(49 / DT)] > 0.4
    after_fall = [gate.step(0.0, DT) for _ in range(100)]
    assert np.all(np.diff([0.4] + after_fall) <= 0.05 * DT + 1e-12)
    assert after_fall[-1] == pytest.approx(0.45)


def test_reward_and_uprightness():
    assert upright_score(0.3) == 0.0 and upright_score(0.95) == 1.0
    assert walking_reward(1.0, 1.0, 1.0) == pytest.approx(1.5)
    assert walking_reward(-0.5, 1.0, 1.0) < walking_reward(0.5, 1.0, 1.0)
