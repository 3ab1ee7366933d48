"""Actors behind the competence gate on the Go2: who earns competence, and the spiking actor's rule."""

import numpy as np
import pytest

from spinalcpg.actors import CPGCopyActor, RandomActor, SpikingActor, SpikingActorConfig, ZeroActor
from spinalcpg.actors.base import ActorObservation, observation_size
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.gating.actor_gate import ActorGate, GatedMotor, check_command
from spinalcpg.gating.competence import CompetenceEstimator, RateLimitedGate
from spinalcpg.presets import build
from spinalcpg.sim.rollout import run_rollout

#: Go2 trot speed is about 1.6 m/s; the tools ask for 80 % of it.
TARGET_SPEED = 1.3
SECONDS = 15.0


@pytest.fixture(scope="module")
def go2():
    return build("go2", None, None)[:2]


def _run(go2, actor):
    """A short run with a fast estimator (3 s time constant) and gate (0.05/s)."""
    body, cpg = go2
    gate = ActorGate(CompetenceEstimator(TARGET_SPEED, body.control_dt, time_constant_s=3.0),
                     RateLimitedGate(max_fall_per_s=0.05))
    motor = GatedMotor(actor, cpg, body, gate)
    result = run_rollout(body, cpg, SECONDS, 0, motor=motor, descending=HeadingController(), perturbation=0.5,
                         auto_reset=True, record=True)
    return gate, result


def test_zero_and_random_actors_earn_no_competence(go2):
    for actor in (ZeroActor(12), RandomActor(12, seed=1)):
        gate, result = _run(go2, actor)
        assert gate.competence == 0.0, type(actor).__name__
        assert np.all(result.trace.cpg_weight >= 0.85)
        # the CPG alone still walks the robot: the reference's gate would have handed over here
        assert result.mean_forward_speed_mps > 1.0


def test_a_cpg_copy_earns_the_floor_without_falls(go2):
    gate, result = _run(go2, CPGCopyActor(12))
    assert result.falls == 0
    assert gate.competence > 0.95
    assert result.trace.cpg_weight[-1] == pytest.approx(0.4, abs=0.01)
    assert np.all(np.abs(np.diff(result.trace.cpg_weight)) <= 0.05 * 0.01 + 1e-12)  # never jumps


def _obs(go2, phases=None):
    body, cpg = go2
    state = body.reset()
    cmd = cpg.compute(body.control_dt)
    return ActorObservation(state, cpg.phases if phases is None else phases, cmd, 0.9, body.standing_height, 0.0)


def test_spiking_actor_commands_are_finite_and_in_range(go2):
    actor = SpikingActor(12, 0.01)
    assert 200 <= actor.n_neurons <= 1000
    obs = _obs(go2)
    assert obs.vector().shape == (observation_size(12),)
    for _ in range(50):
        a = actor.act(obs)
        actor.learn(1.0, obs.cpg_command)
        assert a.shape == (12,) and np.all(np.isfinite(a)) and np.all(np.abs(a) <= 1.0)


def test_untrained_spiking_actor_proposes_about_zero(go2):
    actor = SpikingActor(12, 0.01)
    obs = _obs(go2)
    commands = np.array([actor.act(obs) for _ in range(200)])
    assert np.abs(commands[50:].mean(axis=0)).max() < 0.1


def _eligible_actor():
    """An actor with a known positive slow eligibility trace and no motor-error term."""
    actor = SpikingActor(12, 0.01, SpikingActorConfig(error_rate=0.0, reward_rate=1e-3,
                                                         reward_interval_s=0.01))
    actor.trace[:] = 1.0
    actor.learn(1.0, np.zeros(12))  # sets the reward baseline to 1.0
    actor.weights[:] = 0.0
    return actor


def test_dopamine_changes_weights_in_the_sign_of_the_reward():
    better = _eligible_actor()
    better.learn(2.0, np.zeros(12))  # reward above its running mean
    worse = _eligible_actor()
    worse.learn(0.0, np.zeros(12))  # below
    assert np.all(better.weights > 0) and np.all(worse.weights < 0)
    same = _eligible_actor()
    same.learn(1.0, np.zeros(12))
    assert np.all(same.weights == 0)


def test_motor_error_moves_the_command_toward_the_executed_one():
    actor = SpikingActor(12, 0.01, SpikingActorConfig(reward_rate=0.0))
    actor.x_elig[:] = 1.0  # every input just fired
    actor.command = np.zeros(12)
    motor = np.zeros(12)
    motor[3], motor[5] = 0.5, -0.5
    actor.learn(1.0, motor)
    pool = actor.config.pool_size
    assert np.all(actor.weights[:, 3 * pool:4 * pool] > 0)
    assert np.all(actor.weights[:, 5 * pool:6 * pool] < 0)
    assert np.all(actor.weights[:, :3 * pool] == 0)


def test_a_pool_silenced_by_its_weights_still_learns_from_the_motor_error(go2):
    """The error term's eligibility is presynaptic (cerebellar): a pool driven silent, its command
    at -1, is pulled back up by a positive error though it makes no spikes."""
    actor = SpikingActor(12, 0.01, SpikingActorConfig(reward_rate=0.0, noise_std=0.0, weight_decay=0.0))
    pool = actor.config.pool_size
    actor.weights[:, 4 * pool:5 * pool] = -actor.config.w_max
    obs = _obs(go2)
    for _ in range(20):
        command = actor.act(obs)
    assert command[4] == -1.0 and not actor.rate[4 * pool:5 * pool].any()  # silent
    before = actor.weights[:, 4 * pool:5 * pool].copy()
    motor = command.copy()
    motor[4] = 0.5
    actor.learn(0.0, motor)
    grown = actor.weights[:, 4 * pool:5 * pool] - before
    assert grown.max() > 0 and grown.min() >= 0


def test_the_spiking_actor_imitates_the_evolved_default_trot_with_the_cpg_in_control(go2):
    """The default trot's knee command reaches -1 every stride; the STDP-gated error rule silenced
    those pools and its R^2 fell from 0.45 to -0.09 in the second 5k steps (seed 0)."""
    from spinalcpg.learning.imitation import imitation_run, r_squared

    body, cpg = go2
    actor = SpikingActor(body.n_commands, body.control_dt)
    acts, commands = imitation_run(actor, body, cpg, 10_000, seed=0, reflexes="default")
    assert r_squared(acts[5000:], commands[5000:]) > 0.8
    knee = r_squared(acts[5000:], commands[5000:], axis=0)[2::3]
    assert np.all(knee > 0.8), knee


def test_spiking_actor_learns_the_walking_command(go2):
    """Behind a gate frozen at w = 0.9, 20 s of learning take the agreement from low (its first
    seconds) to over 0.5, a gain of more than a quarter."""
    body, cpg = go2
    actor = SpikingActor(12, body.control_dt)
    gate = ActorGate(CompetenceEstimator(TARGET_SPEED, body.control_dt), RateLimitedGate(max_fall_per_s=1e-9))
    motor = GatedMotor(actor, cpg, body, gate)
    run_rollout(body, cpg, 20.0, 0, motor=motor, descending=HeadingController(), perturbation=0.5)
    first, last = gate.history[2].agreement, np.mean([h.agreement for h in gate.history[-5:]])
    assert last > 0.5 and last - first > 0.25, (first, last)


def test_a_gait_actor_walks_its_own_rhythm_and_the_agreement_rule_scores_it_zero(go2):
    """The evolved trot as the actor, behind the hand-tuned CPG at w 0.9 (no physics)."""
    from spinalcpg.conventions import wrap_angle
    from spinalcpg.learning.run import make_actor

    body, cpg, _ = build("go2", None, None, "handtuned")  # joint scale 0.6 rad; the evolved trot's 0.436
    actor = make_actor("gait:src/spinalcpg/presets/data/go2_trot.json", 12, body.control_dt, body=body)
    assert actor.command_scale[[0, 1, 2]] == pytest.approx([1.0, 0.7264, 0.7302], abs=1e-4)
    assert actor.cpg.config.frequency > 1.2 * cpg.config.frequency  # a faster gait
    state = body.reset()
    cpg.reset()
    estimator = CompetenceEstimator(TARGET_SPEED, body.control_dt)
    turns = np.zeros(2)
    for _ in range(1000):
        before = np.array([actor.cpg.phases[0], cpg.phases[0]])
        command = cpg.step(body.control_dt)
        a = actor.act(ActorObservation(state, cpg.phases, command, 0.9, body.standing_height, 0.0))
        assert a.shape == (12,) and np.all(np.isfinite(a)) and np.all(np.abs(a) <= 1.0)
        estimator.update(a, 0.9 * command + 0.1 * a, 1.5, 1.0)
        turns += wrap_angle(np.array([actor.cpg.phases[0], cpg.phases[0]]) - before) / (2 * np.pi)
    seconds = 1000 * body.control_dt
    assert turns / seconds == pytest.approx([actor.cpg.config.frequency, cpg.config.frequency], rel=0.02)
    assert estimator.competence == 0.0
    with pytest.raises(ValueError, match="actor"):
        make_actor("gait:", 12, body.control_dt, body=body)


def test_a_zero_actor_s_probes_on_the_go2_are_caught_without_a_fall(go2):
    from spinalcpg.gating.probe import ProbeGate

    body, cpg = go2
    gate = ProbeGate(2.5, body.control_dt, body.standing_height)  # the evolved trot's speed
    motor = GatedMotor(ZeroActor(12), cpg, body, gate)
    result = run_rollout(body, cpg, 16.0, 0, motor=motor, descending=HeadingController(), perturbation=0.5,
                         record=True)
    assert result.falls == 0 and gate.probes >= 2 and gate.last_score == 0.0
    assert gate.competence == 0.0 and gate.cpg_weight == pytest.approx(0.9)
    assert result.trace.cpg_weight.min() <= 0.5 + 1e-9  # the trace records the blend: the probes lent control


def test_bad_actor_commands_are_rejected():
    with pytest.raises(ValueError, match="actor command"):
        check_command(np.full(12, np.nan), 12)
    with pytest.raises(ValueError, match="shape"):
        check_command(np.zeros(3), 12)
    with pytest.raises(ValueError, match="control_dt"):
        SpikingActor(12, 0.0123)
    with pytest.raises(ValueError, match="pool_size"):
        SpikingActorConfig(pool_size=0)


def test_each_rollout_of_a_learning_run_is_scored_against_the_cpg_from_its_own_start(monkeypatch):
    from spinalcpg.gating.probe import ProbeGate
    from spinalcpg.learning import run

    measured, set_to = [], []
    real_speed, real_set = run.cpg_only_speed, ProbeGate.set_reference_speed

    def spy(body, cpg, seed, perturbation, **kwargs):
        measured.append((seed, real_speed(body, cpg, seed, perturbation, **kwargs)))
        return measured[-1][1]

    def spy_set(gate, speed):
        set_to.append(speed)
        real_set(gate, speed)

    monkeypatch.setattr(run, "cpg_only_speed", spy)
    monkeypatch.setattr(ProbeGate, "set_reference_speed", spy_set)
    result = run.run_learning("go2", "zero", 300, 3, rows=3, progress=False)
    assert [seed for seed, _ in measured] == [3, 4, 5]  # row i's start: seed + i
    assert set_to == [speed for _, speed in measured]  # each row's probes against its own
    assert result.cpg_speed_mps == pytest.approx(np.mean(set_to))
