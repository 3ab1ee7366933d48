"""The probe gate: the guard, the bounds of a probe, and who earns competence (a toy plant, no physics)."""

import dataclasses

import numpy as np
import pytest

from spinalcpg.bodies.base import BodyState
from spinalcpg.gating import CompetenceGate
from spinalcpg.gating.competence import RateLimitedGate
from spinalcpg.gating.guard import TRIPS, GuardThresholds, ProbeGuard
from spinalcpg.gating.probe import PROBING, ProbeConfig, ProbeGate

DT = 0.01
V_CPG = 1.6
HEIGHT = 0.27


def _state(t=0.0, roll=0.0, pitch=0.0, height=HEIGHT, rates=(0.0, 0.0), yaw_rate=0.0, up_z=1.0):
    zeros = np.zeros(12)
    return BodyState(t, np.zeros(3), 0.0, up_z, height, np.zeros(3), yaw_rate, zeros, zeros, np.ones(4, bool),
                     roll=roll, pitch=pitch, angular_velocity=np.array([*rates, yaw_rate]))


#: Probes every second and a gate five times faster than the default, for short tests.
FAST = ProbeConfig(interval_s=1.0, competence_rate=0.3, ramp_s=0.5)


def _fast_gate(config=FAST):
    return ProbeGate(V_CPG, DT, HEIGHT, config, gate=RateLimitedGate(max_fall_per_s=0.05))


#: One state per trip condition, each just past its default threshold.
TRIPPING = {
    "tilt": dict(roll=0.41), "sink": dict(height=0.79 * HEIGHT), "spin": dict(rates=(4.5, 4.0)),
}


def _walk(gate, actor_share_speed, seconds, tripping=None, trip_at=None):
    """A toy plant: the trunk's speed is ``V_CPG x (b + (1 - b) x actor_share_speed)`` for the
    last blend weight b; records every step's blend weight, phase and guard trips."""
    rng = np.random.default_rng(0)
    cpg = np.sin(np.arange(12))
    log = []
    b = gate.blend_weight
    for k in range(int(round(seconds / DT))):
        speed = V_CPG * (b + (1.0 - b) * actor_share_speed)
        kwargs = tripping if (trip_at is not None and k == trip_at) else {}
        trips = gate.trips
        gate.step(_state(k * DT, **kwargs), speed, cpg, cpg * 0.0 + rng.normal(0, 1e-3, 12))
        b = gate.blend_weight
        log.append((b, gate.phase, gate.trips > trips, gate.cpg_weight, gate.competence))
    return log


def test_the_guard_trips_on_each_condition_and_not_on_a_trot():
    guard = ProbeGuard(GuardThresholds(), HEIGHT, V_CPG, DT)
    for k in range(300):  # a trot's own excursions: 0.09 rad, 2.2 rad/s, 0.9 x height, at speed
        assert guard.check(_state(k * DT, roll=0.09, pitch=-0.09, height=0.9 * HEIGHT, rates=(1.5, 1.6),
                                  yaw_rate=1.0), V_CPG) is None
    for reason, kwargs in {**TRIPPING, "spin_yaw": dict(yaw_rate=-3.1)}.items():
        assert guard.check(_state(**kwargs), V_CPG) == reason.split("_")[0]
    slow = ProbeGuard(GuardThresholds(), HEIGHT, V_CPG, DT)
    reasons = [slow.check(_state(), 0.3 * V_CPG) for _ in range(200)]
    grace = int(GuardThresholds().speed_grace_s / DT)
    assert set(reasons[:grace - 1]) == {None} and reasons[-1] == "slow"
    assert set(TRIPS) == {"tilt", "sink", "spin", "slow"}


def test_spin_needs_a_turn_that_lasts_two_steps_not_the_sway_reflexes_chatter():
    guard = ProbeGuard(GuardThresholds(), HEIGHT, V_CPG, DT)
    rates = np.array([4.5, 4.0])  # 6.0 rad/s, beyond max_tilt_rate_rps
    assert guard.check(_state(rates=tuple(-0.5 * rates)), V_CPG) is None  # the chatter building up
    for k in range(200):  # the reading alternating in sign every control step
        assert guard.check(_state(k * DT, rates=tuple(rates * (-1) ** k)), V_CPG) is None
    assert guard.check(_state(2.0, rates=tuple(rates * -1)), V_CPG) == "spin"  # the same sign twice


def test_a_new_reference_speed_moves_the_slow_trip_and_the_score():
    gate = _fast_gate()
    gate.set_reference_speed(0.5 * V_CPG)  # a start from which the CPG itself walks at half speed
    log = _walk(gate, 0.5, 30.0)  # the actor walks at half the plant's speed
    assert gate.failed == 0 and gate.competence > 0.9  # as fast as the CPG from here: full marks
    assert log[-1][3] < CompetenceGate().w_start
    with pytest.raises(ValueError, match="reference_speed_mps"):
        gate.set_reference_speed(0.0)
    guard = ProbeGuard(GuardThresholds(), HEIGHT, V_CPG, DT)  # 0.3 x V_CPG trips slow against V_CPG ...
    guard.set_reference_speed(0.5 * V_CPG)  # ... not against half of it (min_speed_fraction 0.5)
    assert {guard.check(_state(), 0.3 * V_CPG) for _ in range(200)} == {None}


@pytest.mark.parametrize("reason", sorted(TRIPPING))
@pytest.mark.parametrize("when", ["hold", "wait"])
def test_a_trip_returns_control_to_the_cpg_within_one_step(reason, when):
    gate = ProbeGate(V_CPG, DT, HEIGHT)
    config = gate.config
    first_hold = int(round((config.interval_s + config.ramp_s) / DT)) + 20
    trip_at = first_hold if when == "hold" else 100
    log = _walk(gate, 1.0, (trip_at + 50) * DT, TRIPPING[reason], trip_at)
    before, at = log[trip_at - 1], log[trip_at]
    assert before[0] < 1.0 and (before[1] == "hold") == (when == "hold")
    assert at[2] and at[0] == 1.0 and at[1] == "recover"  # the command after the tripping state is the CPG's
    assert gate.last_trip == reason and gate.failed == (1 if when == "hold" else 0)
    assert all(row[0] == 1.0 for row in log[trip_at:trip_at + 50])  # held for the recovery


def test_a_slow_probe_ends_at_once_and_ramps_back():
    gate = ProbeGate(V_CPG, DT, HEIGHT)
    log = _walk(gate, -0.2, 9.0)  # an actor that brakes: its probe (at 4 s) slows the plant below half speed
    trip = next(k for k, row in enumerate(log) if row[2])
    assert gate.last_trip == "slow" and gate.failed == 1 and gate.competence == 0.0
    assert log[trip - 1][1] in ("in", "hold") and log[trip][1] == "out"
    blend = np.array([row[0] for row in log[trip - 1:]])
    ramp = int(round(gate.config.ramp_s / DT))
    assert np.all(np.diff(blend[:ramp + 1]) > 0)  # rising from the step after the slow state
    assert blend[ramp] == pytest.approx(gate.cpg_weight) and log[trip + ramp][1] == "wait"


def test_a_zero_actor_earns_nothing_and_w_stays_up():
    gate = _fast_gate()
    log = _walk(gate, 0.0, 60.0)
    assert gate.probes >= 15
    assert gate.competence == 0.0 and gate.last_score == 0.0
    assert min(row[3] for row in log) == pytest.approx(CompetenceGate().w_start)
    assert min(row[0] for row in log) <= 0.5 + 1e-9  # it was lent control, and lost nothing by it


def test_a_cpg_copy_earns_the_floor():
    gate = _fast_gate()
    log = _walk(gate, 1.0, 60.0)
    assert gate.failed == 0 and gate.competence > 0.99
    assert log[-1][3] == pytest.approx(CompetenceGate().w_floor, abs=1e-2)
    w = np.array([row[3] for row in log])
    assert np.all(np.diff(w) <= 1e-12) and np.all(np.diff(w) >= -gate.gate.max_fall_per_s * DT - 1e-12)


def test_a_half_speed_actor_earns_part():
    """An actor whose own walking makes half the CPG's speed: its probes score part, w stays well above the floor."""
    gate = _fast_gate()
    _walk(gate, 0.5, 60.0)
    assert 0.05 < gate.competence < 0.5 and gate.failed == 0 and gate.cpg_weight > 0.7


def test_probes_are_bounded_in_length_and_depth():
    config = FAST
    gate = _fast_gate(config)
    log = _walk(gate, 1.0, 60.0)
    blend = np.array([row[0] for row in log])
    w = np.array([row[3] for row in log])
    assert blend.min() >= config.min_weight - 1e-12 and np.all(blend <= np.maximum(w, 1.0))
    in_probe = np.array([row[1] in PROBING for row in log])
    edges = np.flatnonzero(np.diff(in_probe.astype(int)))
    edges = edges[:len(edges) // 2 * 2]  # whole probes only
    lengths = edges[1::2] - edges[::2]
    assert len(lengths) >= 12
    assert lengths.max() * DT <= 2 * config.ramp_s + config.hold_end_s + 1e-9
    assert lengths[0] * DT == pytest.approx(2 * config.ramp_s + config.hold_start_s, abs=2 * DT)
    assert lengths[-1] > lengths[0]  # longer as competence grows
    depths = [blend[a + 1:b + 1].min() for a, b in zip(edges[::2], edges[1::2], strict=True)]
    assert depths[0] == pytest.approx(CompetenceGate().w_start - config.depth_start)
    assert depths[1] < depths[0] and depths[-1] == pytest.approx(config.min_weight)  # deeper as it stays safe
    ramp_steps = config.ramp_s / DT
    assert np.abs(np.diff(blend)).max() <= config.depth_end / ramp_steps + 1e-9  # no jumps without a trip


def test_probes_grow_deeper_while_safe_and_retreat_after_a_danger_trip():
    """Depth follows the probes' safety, not their score: an actor that earns nothing is still lent
    deeper control while the guard finds no danger, and a tilt makes the next probe shallower."""
    gate = _fast_gate(dataclasses.replace(FAST, min_weight=0.3))  # room below the retreat's depth
    log = _walk(gate, 0.0, 12.0)
    assert gate.competence == 0.0 and gate.boldness == 1.0
    assert min(row[0] for row in log) == pytest.approx(gate.config.min_weight)
    while gate.phase != "hold":
        _walk(gate, 0.0, DT)
    _walk(gate, 0.0, DT, TRIPPING["tilt"], 0)
    assert gate.last_trip == "tilt" and gate.boldness == pytest.approx(1.0 - gate.config.bold_cost)
    probes = gate.probes
    while gate.probes == probes:
        _walk(gate, 0.0, DT)
    assert gate.probe_weight == pytest.approx(gate.cpg_weight - gate.config.depth(1.0 - gate.config.bold_cost))
    assert gate.probe_weight > gate.config.min_weight + 0.05


def test_an_actor_that_walks_only_when_it_holds_most_control_earns_it():
    """Its probes at 0.5 are slow; it walks at the CPG's speed only at blend weights <= 0.45. Deeper
    probes find that, so it earns competence (depth by competence alone never went deeper than 0.5)."""
    gate = _fast_gate()
    rng = np.random.default_rng(0)
    cpg = np.sin(np.arange(12))
    b = gate.blend_weight
    for k in range(int(60.0 / DT)):
        speed = V_CPG * (b if b > 0.45 else 1.1) * (0.3 if 0.45 < b < 0.8 else 1.0)
        gate.step(_state(k * DT), speed, cpg, rng.normal(0, 1e-3, 12))
        b = gate.blend_weight
    assert gate.competence > 0.5 and gate.cpg_weight < 0.7


def test_probe_parameters_are_checked():
    for kwargs, name in ((dict(interval_s=0.0), "interval_s"), (dict(hold_end_s=0.5), "hold_end_s"),
                         (dict(depth_start=0.0), "depth_start"), (dict(settle_s=2.0), "settle_s"),
                         (dict(speed_full=0.4), "speed_full"), (dict(min_weight=float("nan")), "min_weight")):
        with pytest.raises(ValueError, match=name):
            ProbeConfig(**kwargs)
    with pytest.raises(ValueError, match="max_tilt_rad"):
        GuardThresholds(max_tilt_rad=-1.0)
    with pytest.raises(ValueError, match="reference_speed_mps"):
        ProbeGate(0.0, DT, HEIGHT)
