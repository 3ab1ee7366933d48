"""The CPG for two-joint legs, per leg [hip, knee] (Gymnasium's Ant): no abduction channel."""

from __future__ import annotations

import numpy as np
import pytest

from spinalcpg.conventions import JOINTS_2, LEG_SIDE, command_index, joint_names
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import GAITS
from spinalcpg.cpg.network import BatchedSpinalCPG, SpinalCPG
from spinalcpg.cpg.oscillators import phasors_from_phases
from spinalcpg.cpg.waveforms import ELEMENTWISE_MIN_BATCH, joint_pattern

PHASES = np.array([[0.3, 1.9, 3.5, 5.9]])
SHAPED = SpinalCPGConfig(phase_offsets=GAITS["trot"], abd_amplitude=0.2, hip_amplitude=0.6, knee_amplitude=0.5,
                         knee_offset=-1.2, duty_factor=0.6, stance_power=1.4, swing_power=0.7,
                         knee_swing_mult=1.5, knee_stance_mult=0.3, steering_abd_gain=0.2)


def test_joint_order_is_hip_then_knee():
    assert joint_names(2) == JOINTS_2 == ("hip", "knee")
    assert command_index("FR", "knee", 2) == 3
    with pytest.raises(ValueError, match="abd"):
        command_index("FL", "abd", 2)


@pytest.mark.parametrize("steering", [0.0, 0.7, -1.0])
def test_hip_and_knee_are_those_of_a_three_joint_leg(steering):
    z = phasors_from_phases(PHASES)
    two = joint_pattern(z, SHAPED, 0.8, steering, 2).reshape(4, 2)
    three = joint_pattern(z, SHAPED, 0.8, steering, 3).reshape(4, 3)
    np.testing.assert_allclose(two, three[:, 1:], atol=1e-15)


def test_shape_and_range_single_and_batched():
    cpg = SpinalCPG(8, 2, SHAPED)
    n = ELEMENTWISE_MIN_BATCH + 2  # the elementwise strategy
    batch = BatchedSpinalCPG(n, 8, 2, SHAPED)
    for _ in range(50):
        out = cpg.compute(0.01, arousal=1.0, amp_scale=2.0, steering=0.9)
        many = batch.compute(0.01, arousal=1.0, amp_scale=2.0, steering=0.9)
        assert out.shape == (8,) and many.shape == (n, 8)
        assert np.all(np.isfinite(out)) and np.all(np.abs(out) <= 1.0)
        np.testing.assert_allclose(many[n - 1], out, atol=1e-12)
    with pytest.raises(ValueError, match="n_actuators"):
        SpinalCPG(12, 2)
    with pytest.raises(ValueError, match="compute_tendon"):
        cpg.compute_tendon(0.01)


def test_plus_steering_shortens_the_right_hip_strides():
    c = SpinalCPGConfig(hip_amplitude=0.4, steering_stride_gain=0.5)
    phases = np.full((1, 4), np.pi / 2)  # sin = 1: every hip at its peak
    z = phasors_from_phases(phases)

    def hips(steering):
        return joint_pattern(z, c, 1.0, steering, 2).reshape(4, 2)[:, 0]

    straight, right, left = hips(0.0), hips(0.8), hips(-0.8)
    is_right = LEG_SIDE < 0
    np.testing.assert_allclose(right[is_right], 0.4 * (1 - 0.4))
    np.testing.assert_allclose(right[~is_right], 0.4 * (1 + 0.4))
    np.testing.assert_allclose(straight, 0.4)
    np.testing.assert_allclose(left[is_right], right[~is_right])
