"""The rhythm follower: the CPG follows the rhythm of the command sent (two CPGs, no physics)."""

import dataclasses

import numpy as np
import pytest

from spinalcpg.conventions import wrap_angle
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.gating.actor_gate import ActorGate
from spinalcpg.gating.competence import CompetenceEstimator
from spinalcpg.gating.follow import RhythmFollower
from spinalcpg.gating.probe import ProbeConfig, ProbeGate
from spinalcpg.presets import resolve_config

DT = 0.01


@pytest.fixture(scope="module")
def trot():
    """The Go2's hand-tuned trot config (3.5 Hz)."""
    return resolve_config("go2", None, None, "handtuned")[0]


def _pair(config, actor_config=None):
    cpg = SpinalCPG(12, 3, config)
    other = SpinalCPG(12, 3, actor_config or config)
    return cpg, other


def _run(cpg, actor_cpg, weight, gain, seconds, actor_shift=0.0):
    """The motor command ``weight x cpg + (1 - weight) x actor`` each step, the follower on ``cpg``;
    returns the follower and the actor's phase lead over the CPG (rad) per step."""
    follower = RhythmFollower(DT, gain, 0.2)
    if actor_shift:
        actor_cpg.shift_phases(np.full(4, actor_shift))
    leads = []
    for _ in range(int(round(seconds / DT))):
        c, a = cpg.step(DT), actor_cpg.step(DT)
        follower(cpg, c, weight * c + (1.0 - weight) * a)
        leads.append(float(wrap_angle(actor_cpg.phases[0] - cpg.phases[0])))
    return follower, np.array(leads)


@pytest.mark.parametrize("lead", [0.6, -0.6])
def test_the_cpg_moves_toward_a_command_that_leads_or_lags_it(trot, lead):
    cpg, actor = _pair(trot)
    follower, leads = _run(cpg, actor, 0.5, 40.0, 0.5, actor_shift=lead)
    assert np.sign(follower.last_shift) == np.sign(lead)
    assert abs(leads[-1]) < 0.5 * abs(lead)  # the gap closes


def test_a_copy_of_its_own_command_or_a_zero_actor_shifts_nothing(trot):
    cpg, actor = _pair(trot)
    follower, _ = _run(cpg, actor, 0.5, 40.0, 1.0)
    assert follower.last_shift == pytest.approx(0.0, abs=1e-12)
    cpg = SpinalCPG(12, 3, trot)
    follower, total = RhythmFollower(DT, 40.0, 0.2), 0.0
    for _ in range(300):  # a zero actor at blend weight 0.5: the command sent is half the CPG's
        c = cpg.step(DT)
        total += follower(cpg, c, 0.5 * c)
    assert abs(total) < 0.05


def test_a_faster_rhythm_holding_most_of_the_control_entrains_the_cpg(trot):
    faster = dataclasses.replace(trot, frequency=1.25 * trot.frequency)
    cpg, actor = _pair(trot, faster)
    _, free = _run(cpg, actor, 0.4, 0.0, 4.0)
    cpg, actor = _pair(trot, faster)
    _, followed = _run(cpg, actor, 0.4, 40.0, 4.0)
    late = slice(200, None)
    assert np.ptp(np.unwrap(followed[late])) < 0.3  # locked: a constant phase difference
    assert np.ptp(np.unwrap(free[late])) > 2 * np.pi  # free, the rhythms slip a cycle and more
    assert abs(np.mean(followed[late])) < 0.5  # and nearly in step


def test_the_follower_belongs_to_the_probe_gate_and_its_gain_is_checked(trot):
    probe = ProbeGate(1.6, DT, 0.27)
    assert probe.follower.gain_per_s == ProbeConfig().follow_gain > 0
    cpg, actor = _pair(trot)
    actor.shift_phases(np.full(4, 0.6))
    agreement = ActorGate(CompetenceEstimator(1.3, DT))
    for _ in range(50):
        c, a = cpg.step(DT), actor.step(DT)
        assert agreement.follow(cpg, c, 0.5 * (c + a)) == 0.0
    off = ProbeGate(1.6, DT, 0.27, ProbeConfig(follow_gain=0.0))
    for _ in range(50):
        c, a = cpg.step(DT), actor.step(DT)
        assert off.follow(cpg, c, 0.5 * (c + a)) == 0.0
    with pytest.raises(ValueError, match="follow_gain"):
        ProbeConfig(follow_gain=-1.0)
    with pytest.raises(ValueError, match="gain_per_s"):
        RhythmFollower(DT, float("nan"), 0.2)
    with pytest.raises(ValueError, match="tau_s"):
        RhythmFollower(DT, 40.0, 0.0)
