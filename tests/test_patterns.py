import math

import numpy as np
import pytest

from spinalcpg.conventions import LEG_SIDE
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.oscillators import phasors_from_phases
from spinalcpg.cpg.patterns import evaluate_series, warp_error, warp_series
from spinalcpg.cpg.waveforms import joint_pattern, tendon_pattern

PHASES = np.array([[0.3, 1.9, 3.5, 5.9]])


def pattern(config, phases=PHASES, amplitude=1.0, steering=0.0, jpl=3):
    return joint_pattern(phasors_from_phases(phases), config, amplitude, steering, jpl)[0].reshape(4, jpl)


def test_spec_formulas_by_hand():
    c = SpinalCPGConfig(abd_amplitude=0.05, hip_amplitude=0.35, knee_amplitude=0.25, knee_offset=0.4)
    out = pattern(c, amplitude=0.7)
    for leg, phi in enumerate(PHASES[0]):
        assert out[leg, 0] == pytest.approx(math.sin(phi * 0.5) * 0.05 * 0.7)
        assert out[leg, 1] == pytest.approx(math.sin(phi) * 0.35 * 0.7)
        assert out[leg, 2] == pytest.approx(math.sin(phi + 0.4) * 0.25 * 0.7)


def test_ankle_term():
    c = SpinalCPGConfig(ankle_amplitude=0.15, ankle_offset=1.1)
    out = pattern(c, jpl=4)
    np.testing.assert_allclose(out[:, 3], np.sin(PHASES[0] + 1.1) * 0.15)


def test_abduction_bump_is_non_negative_and_continuous_at_the_wrap():
    c = SpinalCPGConfig(abd_amplitude=1.0, steering_abd_gain=0.0)
    phases = np.array([[0.0, 1e-9, np.pi, 2 * np.pi - 1e-9]])
    abd = pattern(c, phases)[:, 0]
    np.testing.assert_allclose(abd, [0.0, 0.0, 1.0, 0.0], atol=1e-6)
    sweep = np.linspace(0, 2 * np.pi, 400, endpoint=False)[None, :].repeat(4, 0).T
    values = joint_pattern(phasors_from_phases(sweep), c, 1.0, 0.0, 3)[:, 0]
    assert values.min() >= 0.0


def test_stance_swing_powers_and_knee_multipliers():
    c = SpinalCPGConfig(hip_amplitude=0.3, knee_amplitude=0.2, knee_offset=0.0,
                        stance_power=1.5, swing_power=0.5, knee_swing_mult=2.0, knee_stance_mult=0.25)
    out = pattern(c)
    s = np.sin(PHASES[0])
    np.testing.assert_allclose(out[:, 1], np.where(s > 0, 1.5, 0.5) * 0.3 * s)
    np.testing.assert_allclose(out[:, 2], np.where(s > 0, 2.0, 0.25) * 0.2 * s)


def warped_waves(duty, phases, lead=-np.pi / 2):
    """The hip and knee waves as the CPG makes them (amplitudes 0.5, so no clipping; no rectified gains)."""
    c = SpinalCPGConfig(duty_factor=duty, hip_amplitude=0.5, knee_amplitude=0.5, knee_offset=lead)
    z = phasors_from_phases(np.repeat(phases[:, None], 4, axis=1))
    out = joint_pattern(z, c, 1.0, 0.0, 3).reshape(len(phases), 4, 3)[:, 0]
    return 2.0 * out[:, 1], 2.0 * out[:, 2]


def by_hand(duty, phases, lead):
    """The stance starts where sin(phase) is lowest (phase -pi/2) and lasts ``duty`` of the cycle,
    the swing the rest, each warped linearly onto a half of the sine."""
    u = np.mod(phases + np.pi / 2, 2 * np.pi)
    psi = np.where(u < 2 * np.pi * duty, u / (2 * duty), np.pi + (u - 2 * np.pi * duty) / (2 * (1 - duty)))
    return np.sin(psi - np.pi / 2 + lead)


def test_duty_factor_warp():
    """The warped waves are the piecewise-linear warp's, to the series' stated accuracy; the
    hip retracts (its wave rises: the stance) for ``duty`` of the cycle."""
    phases = np.linspace(0, 2 * np.pi, 1000, endpoint=False)
    for sample in (slice(None, None, 125), slice(None)):  # 8 robots (dense), then 1000 (elementwise)
        hip, knee = warped_waves(0.5, phases[sample])
        np.testing.assert_allclose(hip, np.sin(phases[sample]), atol=1e-12)
        np.testing.assert_allclose(knee, np.sin(phases[sample] - np.pi / 2), atol=1e-12)
        for duty, tolerance in ((0.44, 0.02), (0.3, 0.07), (0.7, 0.07), (0.8, 0.19)):
            for lead in (0.0, -np.pi / 2, -2.43):
                _, wave = warped_waves(duty, phases[sample], lead)
                error = np.abs(wave - by_hand(duty, phases[sample], lead)).max()
                assert error < tolerance
                assert error <= warp_error(duty, lead) + 1e-3  # (its samples differ from these)
    for duty, tolerance in ((0.44, 0.015), (0.3, 0.035), (0.7, 0.035)):  # the series rounds the extremes
        hip, _ = warped_waves(duty, phases)
        rising = np.mod(np.argmax(hip) - np.argmin(hip), len(phases)) / len(phases)
        assert rising == pytest.approx(duty, abs=tolerance)
        assert rising != pytest.approx(0.5, abs=0.04)  # the warp is there


def test_warped_waves_are_their_series():
    phases = np.random.default_rng(3).uniform(0, 2 * np.pi, 50)
    hip, knee = warped_waves(0.62, phases, lead=-2.0)
    np.testing.assert_allclose(hip, evaluate_series(warp_series(0.62, 0.0), phases), atol=1e-12)
    np.testing.assert_allclose(knee, evaluate_series(warp_series(0.62, -2.0), phases), atol=1e-12)


def test_plus_steering_shortens_the_right_strides():
    c = SpinalCPGConfig(hip_amplitude=0.4, steering_stride_gain=0.5)
    phases = np.full((1, 4), np.pi / 2)  # sin = 1: the hip at its peak
    straight = pattern(c, phases)[:, 1]
    right = pattern(c, phases, steering=0.8)[:, 1]
    left = pattern(c, phases, steering=-0.8)[:, 1]
    is_right = LEG_SIDE < 0
    assert np.all(right[is_right] < straight[is_right])
    assert np.all(right[~is_right] > straight[~is_right])
    np.testing.assert_allclose(right[is_right], 0.4 * (1 - 0.4))
    np.testing.assert_allclose(left[is_right], right[~is_right])


def test_steering_abduction_sweep_signs():
    c = SpinalCPGConfig(abd_amplitude=0.0, steering_abd_gain=0.2)
    phases = np.full((1, 4), np.pi / 2)
    abd = pattern(c, phases, steering=1.0)[:, 0]
    # + steering (right turn), feet at the end of stance: the front feet have been swept
    # left (FL outward +, FR inward -) and the rear feet right (RL inward -, RR outward +),
    # as planted feet are when the trunk yaws clockwise over them.
    np.testing.assert_allclose(abd, [0.2, -0.2, -0.2, 0.2])


@pytest.mark.parametrize("lag", [0.45, -0.3])
def test_a_lagged_steering_sweep_is_the_sine_delayed_by_its_lag(lag):
    c = SpinalCPGConfig(abd_amplitude=0.0, steering_abd_gain=0.4, steering_abd_lag=lag)
    sign = np.array([1.0, -1.0, -1.0, 1.0])  # side x fore-aft: FL +, FR -, RL -, RR +
    for phases in (PHASES, PHASES + 1.0):
        abd = pattern(c, phases, steering=0.5)[:, 0]
        np.testing.assert_allclose(abd, 0.5 * 0.4 * sign * np.sin(phases[0] - lag), atol=1e-12)


@pytest.mark.parametrize("duty", [0.5, 0.44])
def test_a_lagged_sweep_peaks_later_in_the_cycle_and_lag_0_is_the_hip_wave(duty):
    phases = np.linspace(0.0, 2 * np.pi, 721)[:-1]
    grid = np.tile(phases[:, None], (1, 4))

    def sweep(lag):
        c = SpinalCPGConfig(abd_amplitude=0.0, steering_abd_gain=0.4, steering_abd_lag=lag, duty_factor=duty)
        return joint_pattern(phasors_from_phases(grid), c, 1.0, 1.0, 3).reshape(-1, 4, 3)[:, 0, 0]

    c0 = SpinalCPGConfig(abd_amplitude=0.0, steering_abd_gain=0.4, duty_factor=duty, steering_stride_gain=0.0)
    hip = joint_pattern(phasors_from_phases(grid), c0, 1.0, 0.0, 3).reshape(-1, 4, 3)[:, 0, 1]
    np.testing.assert_allclose(sweep(0.0), 0.4 * hip / c0.hip_amplitude, atol=1e-12)  # FL: side +1, front +1
    peak_delay = phases[np.argmax(sweep(0.5))] - phases[np.argmax(sweep(0.0))]
    assert 0.3 < peak_delay < 0.7


def test_batched_steering_per_robot():
    c = SpinalCPGConfig()
    z = phasors_from_phases(np.tile(PHASES, (3, 1)))
    steer = np.array([-1.0, 0.0, 1.0])
    out = joint_pattern(z, c, 1.0, steer, 3).reshape(3, 4, 3)
    for n in range(3):
        np.testing.assert_allclose(out[n], pattern(c, steering=steer[n]))


def test_tendon_channels_are_abd_knee_hip():
    c = SpinalCPGConfig()
    joints = pattern(c)
    tendons = tendon_pattern(phasors_from_phases(PHASES), c, 1.0, 0.0)[0].reshape(4, 3)
    np.testing.assert_allclose(tendons, joints[:, [0, 2, 1]])


def test_clipped_to_unit_range():
    c = SpinalCPGConfig(hip_amplitude=2.0, stance_power=3.0)
    out = pattern(c, amplitude=2.0)
    assert out.max() <= 1.0 and out.min() >= -1.0
