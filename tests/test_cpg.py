import copy
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spinalcpg.conventions import TWO_PI
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import GAITS
from spinalcpg.cpg.network import BatchedSpinalCPG, SpinalCPG
from spinalcpg.cpg.oscillators import phase_error
from spinalcpg.cpg.waveforms import ELEMENTWISE_MIN_BATCH


def test_first_step_by_hand():
    c = SpinalCPGConfig()
    cpg = SpinalCPG(12, 3, c)
    dt = 0.01
    out = cpg.compute(dt, arousal=0.5)
    phases = TWO_PI * (np.array(c.phase_offsets) + c.frequency * dt)
    a = (0.3 + 0.4 / 5000) * 1.0  # maturation after one step; arousal 0.5 -> x1.0
    expected = np.stack([
        0.05 * np.sin(np.mod(phases, TWO_PI) / 2),
        0.35 * np.sin(phases),
        0.25 * np.sin(phases - math.pi / 2),
    ], axis=1).ravel() * a
    np.testing.assert_allclose(out, expected, atol=1e-12)
    np.testing.assert_allclose(cpg.phases, np.mod(phases, TWO_PI), atol=1e-12)


def test_arousal_and_amp_scale_pipeline():
    c = SpinalCPGConfig(maturation_steps=0, abd_amplitude=0.0)
    ref = SpinalCPG(12, 3, c).compute(0.01, arousal=0.5)
    high = SpinalCPG(12, 3, c).compute(0.01, arousal=1.0, amp_scale=0.5)
    np.testing.assert_allclose(high, ref * 1.3 * 0.5)


def test_freq_scale_speeds_the_phase():
    c = SpinalCPGConfig(coupling_strength=0.0)
    a, b = SpinalCPG(12, 3, c), SpinalCPG(12, 3, c)
    a.compute(0.01, freq_scale=1.0)
    b.compute(0.01, freq_scale=1.4)
    start = TWO_PI * np.array(c.phase_offsets)
    np.testing.assert_allclose(np.mod(b.phases - start, TWO_PI),
                               1.4 * np.mod(a.phases - start, TWO_PI), atol=1e-12)


def test_inputs_are_validated_and_clipped():
    cpg = SpinalCPG(12, 3)
    for bad_dt in (0.0, -0.01, math.nan, math.inf):
        with pytest.raises(ValueError, match="dt"):
            cpg.compute(bad_dt)
    for name in ("arousal", "freq_scale", "amp_scale", "steering"):
        for bad in (math.nan, math.inf, -math.inf):
            with pytest.raises(ValueError, match=name):
                cpg.compute(0.01, **{name: bad})
    a, b = SpinalCPG(12, 3), SpinalCPG(12, 3)
    np.testing.assert_array_equal(a.compute(0.01, steering=5.0, arousal=9.0),
                                  b.compute(0.01, steering=1.0, arousal=1.0))
    with pytest.raises(ValueError, match="n_actuators"):
        SpinalCPG(10, 3)
    with pytest.raises(ValueError, match="joints_per_leg"):
        SpinalCPG(20, 5)
    with pytest.raises(ValueError, match="compute_tendon"):
        SpinalCPG(16, 4).compute_tendon(0.01)


def test_cpg_weight_schedule():
    c = SpinalCPGConfig(cpg_weight_fade_steps=100)
    cpg = SpinalCPG(12, 3, c)
    assert cpg.get_cpg_weight() == pytest.approx(0.8)
    for _ in range(50):
        cpg.compute(0.01)
    assert cpg.get_cpg_weight() == pytest.approx(0.5)
    for _ in range(100):
        cpg.compute(0.01)
    assert cpg.get_cpg_weight() == pytest.approx(0.2)


def test_batched_matches_single_and_has_batched_shapes():
    c = SpinalCPGConfig(phase_offsets=GAITS["trot"])
    batch = BatchedSpinalCPG(5, 12, 3, c)
    single = SpinalCPG(12, 3, c)
    steer = np.linspace(-1, 1, 5)
    for _ in range(30):
        out = batch.compute(0.01, steering=steer)
        ref = single.compute(0.01, steering=float(steer[3]))
    assert out.shape == (5, 12)
    assert batch.phases.shape == (5, 4)
    np.testing.assert_allclose(out[3], ref, atol=1e-12)
    tendon = BatchedSpinalCPG(5, 12, 3, c).compute_tendon(0.01, amp_scale=np.full(5, 0.5))
    assert tendon.shape == (5, 12)
    with pytest.raises(ValueError, match="steering"):
        batch.compute(0.01, steering=np.zeros(4))


STRATEGY_CONFIGS = {
    "spec": (SpinalCPGConfig(), 3),
    "shaped-warped": (SpinalCPGConfig(phase_offsets=GAITS["trot"], duty_factor=0.62, stance_power=1.7,
                                      swing_power=0.6, knee_swing_mult=1.3, knee_stance_mult=0.4,
                                      maturation_steps=20), 3),
    "ankle": (SpinalCPGConfig(ankle_amplitude=0.3, knee_swing_mult=0.5, duty_factor=0.4), 4),
}


@pytest.mark.parametrize(("name", "tendons"), [("spec", False), ("spec", True), ("shaped-warped", False),
                                               ("shaped-warped", True), ("ankle", False)])
def test_large_batches_compute_what_small_ones_do(name, tendons):
    """From ELEMENTWISE_MIN_BATCH robots the step is evaluated channel by channel: same numbers."""
    config, jpl = STRATEGY_CONFIGS[name]
    n = ELEMENTWISE_MIN_BATCH + 8
    rng = np.random.default_rng(7)
    phases = rng.uniform(0, TWO_PI, (n, 4))
    steering, arousal = rng.uniform(-1, 1, n), rng.uniform(0, 1, n)
    large = BatchedSpinalCPG(n, 4 * jpl, jpl, config)
    small = BatchedSpinalCPG(1, 4 * jpl, jpl, config)
    large.reset(phases)
    assert large._table.elementwise and not small._table.elementwise
    robots = [3, n - 1]
    outputs = {r: [] for r in robots}
    for r in robots:
        small.reset(phases[r: r + 1])
        for k in range(40):
            step = small.compute_tendon if tendons else small.compute
            if k < 20:  # scalar inputs, steering changing mid-way
                outputs[r].append(step(0.01, steering=0.0 if k < 10 else 0.6)[0])
            else:  # per-robot inputs, as the large batch gets them
                outputs[r].append(step(0.01, arousal=float(arousal[r]), steering=float(steering[r]))[0])
    step = large.compute_tendon if tendons else large.compute
    for k in range(40):
        if k < 20:
            out = step(0.01, steering=0.0 if k < 10 else 0.6)
        else:
            out = step(0.01, arousal=arousal, steering=steering)
        assert out.shape == (n, 4 * jpl)
        for r in robots:
            np.testing.assert_allclose(out[r], outputs[r][k], atol=1e-12)


def test_float32_batches_agree_with_float64():
    config, jpl = STRATEGY_CONFIGS["shaped-warped"]
    rng = np.random.default_rng(8)
    phases = rng.uniform(0, TWO_PI, (64, 4))
    cpgs = [BatchedSpinalCPG(64, 12, 3, config, dtype=dtype) for dtype in (np.float64, np.float32)]
    for cpg in cpgs:
        cpg.reset(phases)
    for _ in range(300):
        wide, narrow = (cpg.compute(0.01, steering=0.3) for cpg in cpgs)
        assert narrow.dtype == np.float32
        np.testing.assert_allclose(narrow, wide, atol=2e-5)
    np.testing.assert_allclose(np.abs(cpgs[1].phasors), 1.0, atol=1e-6)
    small = BatchedSpinalCPG(2, 12, 3, config, dtype=np.float32)  # the dense strategy keeps float32 too
    assert small.compute(0.01, steering=np.array([0.2, -0.4])).dtype == np.float32
    with pytest.raises(ValueError, match="dtype"):
        BatchedSpinalCPG(2, 12, 3, config, dtype=np.int32)


def test_gait_transition_has_no_jump():
    c = SpinalCPGConfig(phase_offsets=GAITS["walk"], frequency=2.0, maturation_steps=0)
    cpg = SpinalCPG(12, 3, c)
    dt = 0.005
    prev = cpg.compute(dt)
    steady = max(np.abs(cpg.compute(dt) - prev).max() for _ in range(1))
    cpg.set_gait("trot", transition_s=1.0)
    largest = 0.0
    for _ in range(int(1.5 / dt)):
        out = cpg.compute(dt)
        largest = max(largest, np.abs(out - prev).max())
        prev = out
    # the largest per-step change stays of the order of the steady gait's own
    assert largest < 2.0 * max(steady, 2 * math.pi * 2.0 * dt * 0.7)
    assert phase_error(cpg.phases[None], np.array(GAITS["trot"]))[0] < 1e-6
    assert tuple(cpg.batch.offsets) == pytest.approx(GAITS["trot"])


def test_coupling_pulls_a_perturbed_robot_back_into_the_gait():
    c = SpinalCPGConfig(phase_offsets=GAITS["trot"], coupling_strength=4.0)
    cpg = SpinalCPG(12, 3, c)
    cpg.reset(phases=[0.0, 1.0, 4.0, 2.0])
    for _ in range(300):  # 3 s at 1 Hz
        cpg.compute(0.01)
    assert phase_error(cpg.phases[None], np.array(GAITS["trot"]))[0] < 0.01


def test_long_runs_stay_exact():
    """50k coupled steps: the common phase equals 2 pi f t to 1e-9 rad; phasors stay unit."""
    c = SpinalCPGConfig(phase_offsets=GAITS["trot"], frequency=2.3)
    cpg = BatchedSpinalCPG(1, 12, 3, c)
    dt = 0.002
    for _ in range(50_000):
        cpg.compute(dt)
    expected = np.mod(TWO_PI * (np.array(GAITS["trot"]) + 2.3 * dt * 50_000), TWO_PI)
    err = np.angle(np.exp(1j * (cpg.phases[0] - expected)))
    assert np.abs(err).max() < 1e-9
    np.testing.assert_allclose(np.abs(cpg.phasors), 1.0, atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    dt=st.floats(1e-6, 1.0),
    arousal=st.floats(allow_nan=False, allow_infinity=False),
    freq_scale=st.floats(allow_nan=False, allow_infinity=False),
    amp_scale=st.floats(allow_nan=False, allow_infinity=False),
    steering=st.floats(allow_nan=False, allow_infinity=False),
    jpl=st.sampled_from([3, 4]),
    duty=st.floats(0.2, 0.8),
)
def test_any_finite_input_gives_finite_commands_in_range(dt, arousal, freq_scale, amp_scale, steering, jpl, duty):
    c = SpinalCPGConfig(duty_factor=duty, hip_amplitude=2.0, stance_power=3.0, max_amplitude=2.0)
    cpg = SpinalCPG(4 * jpl, jpl, c)
    for _ in range(3):
        out = cpg.compute(dt, arousal, freq_scale, amp_scale, steering)
        assert out.shape == (4 * jpl,)
        assert np.all(np.isfinite(out)) and np.all(np.abs(out) <= 1.0)
    if jpl == 3:
        out = cpg.compute_tendon(dt, arousal, freq_scale, amp_scale, steering)
        assert np.all(np.isfinite(out)) and np.all(np.abs(out) <= 1.0)


@settings(max_examples=60, deadline=None)
@given(
    amplitudes=st.lists(st.floats(0.0, 2.0), min_size=4, max_size=4),
    gains=st.lists(st.floats(0.0, 3.0), min_size=4, max_size=4),
    steering_gains=st.lists(st.floats(0.0, 1.0), min_size=2, max_size=2),
    lag=st.floats(-math.pi / 2, math.pi / 2),
    duty=st.sampled_from([0.5, 0.3, 0.71]),
    max_amplitude=st.floats(0.0, 2.0),
    n=st.sampled_from([1, ELEMENTWISE_MIN_BATCH + 3]),
    dtype=st.sampled_from([np.float64, np.float32]),
    seed=st.integers(0, 2**16),
)
def test_commands_stay_in_range_whether_or_not_the_bound_skips_the_clip(
        amplitudes, gains, steering_gains, lag, duty, max_amplitude, n, dtype, seed):
    """The clip is skipped only where a bound proves it unnecessary: check that bound."""
    c = SpinalCPGConfig(abd_amplitude=amplitudes[0], hip_amplitude=amplitudes[1], knee_amplitude=amplitudes[2],
                        ankle_amplitude=amplitudes[3], stance_power=gains[0], swing_power=gains[1],
                        knee_swing_mult=gains[2], knee_stance_mult=gains[3], steering_stride_gain=steering_gains[0],
                        steering_abd_gain=steering_gains[1], steering_abd_lag=lag, duty_factor=duty, base_amplitude=0.0,
                        max_amplitude=max_amplitude, maturation_steps=0)
    rng = np.random.default_rng(seed)
    cpg = BatchedSpinalCPG(n, 16, 4, c, dtype=dtype)
    cpg.reset(rng.uniform(0, TWO_PI, (n, 4)))
    for k in range(6):
        if k % 2:
            out = cpg.compute(0.01, arousal=rng.uniform(0, 1, n), amp_scale=rng.uniform(0, 2, n),
                              steering=rng.uniform(-1, 1, n))
        else:
            out = cpg.compute(0.01, arousal=float(rng.uniform(0, 1)), amp_scale=float(rng.uniform(0, 2)),
                              steering=float(rng.uniform(-1, 1)))
        assert np.all(np.isfinite(out)) and np.all(np.abs(out) <= 1.0)


@pytest.mark.parametrize("n", [1, 3, ELEMENTWISE_MIN_BATCH + 1])
def test_a_copied_batch_of_cpgs_is_independent(n):
    batch = BatchedSpinalCPG(n, 12, 3, dtype=np.float32)
    batch.compute(0.01)
    twin = copy.deepcopy(batch)
    np.testing.assert_array_equal(twin.compute(0.01), batch.compute(0.01))
    twin.compute(0.01)  # one step ahead now
    assert not np.array_equal(twin.compute(0.01), batch.compute(0.01))


@pytest.mark.parametrize("steering", [-1.0, -0.5, 0.0, 0.7])
def test_steering_amp_relief_shortens_every_stride_in_proportion_to_the_turn(steering):
    relieved = SpinalCPG(12, 3, SpinalCPGConfig(steering_amp_relief=0.5))
    plain = SpinalCPG(12, 3, SpinalCPGConfig())
    for _ in range(50):
        a = relieved.compute(0.01, steering=steering)
        b = plain.compute(0.01, steering=steering, amp_scale=1.0 - 0.5 * abs(steering))
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("n", [5, ELEMENTWISE_MIN_BATCH + 2])
@pytest.mark.parametrize("name", ["spec", "shaped-warped", "ankle"])
def test_a_batch_with_per_robot_inputs_steps_each_robot_as_alone(name, n):
    """Per-robot frequency (each robot's own phase turn), steering and arousal, in a small batch (the
    phasor strategy, several robots) and a large one (the channel table): each robot as if stepped alone."""
    config, jpl = STRATEGY_CONFIGS[name]
    rng = np.random.default_rng(3)
    phases = rng.uniform(0, TWO_PI, (n, 4))
    freq, steer, arousal = rng.uniform(0.5, 1.5, n), rng.uniform(-1, 1, n), rng.uniform(0, 1, n)
    batch = BatchedSpinalCPG(n, 4 * jpl, jpl, config)
    batch.reset(phases)
    out = np.array([batch.compute(0.01, arousal=arousal, freq_scale=freq, steering=steer) for _ in range(30)])
    for r in (0, n - 1):
        alone = BatchedSpinalCPG(1, 4 * jpl, jpl, config)
        alone.reset(phases[r: r + 1])
        for k in range(30):
            step = alone.compute(0.01, arousal=float(arousal[r]), freq_scale=float(freq[r]), steering=float(steer[r]))
            np.testing.assert_allclose(out[k, r], step[0], atol=1e-12)
        np.testing.assert_allclose(batch.phasors[r], alone.phasors[0], atol=1e-12)
