import numpy as np
import pytest

from spinalcpg.conventions import TWO_PI
from spinalcpg.gaits import GAITS, gait_name, gait_offsets
from spinalcpg.oscillators import (
    advance_phasors,
    coupling_term,
    offset_phasors,
    phase_error,
    phases_from_phasors,
    phasors_from_phases,
)


def test_gait_table():
    assert tuple(GAITS["trot"]) == (0.0, 0.5, 0.5, 0.0)  # FL+RR vs FR+RL: diagonal pairs
    assert tuple(GAITS["pace"]) == (0.0, 0.5, 0.0, 0.5)  # FL+RL vs FR+RR: lateral pairs
    assert tuple(GAITS["walk"]) == (0.0, 0.5, 0.75, 0.25)
    assert set(GAITS) >= {"walk", "trot", "pace", "bound", "pronk", "gallop"}
    assert gait_name([0.5, 0.0, 0.5, 0.0]) == "pace"  # the reference's mislabelled "trot"
    assert gait_name([0.25, 0.75, 0.75, 0.25]) == "trot"
    with pytest.raises(ValueError, match="gait"):
        gait_offsets("canter")
    with pytest.raises(ValueError, match="gait offsets"):
        gait_offsets([0, 0.5])
    assert list(gait_offsets([1.25, 0, 0, -0.5])) == [0.25, 0, 0, 0.5]


def test_uncoupled_step_is_exactly_the_spec():
    phases = np.array([[0.1, 1.0, 2.0, 6.0]])
    f, dt = 1.7, 0.005
    rotation = np.exp(1j * TWO_PI * f * dt)
    z = advance_phasors(phasors_from_phases(phases), rotation, offset_phasors(np.zeros(4)), 0.0)
    expected = np.mod(phases + TWO_PI * f * dt, TWO_PI)
    np.testing.assert_allclose(phases_from_phasors(z), expected, atol=1e-12)


def test_coupling_term_matches_the_pairwise_sum():
    rng = np.random.default_rng(0)
    phases = rng.uniform(0, TWO_PI, (5, 4))
    offsets = np.array(GAITS["walk"])
    expected = np.zeros_like(phases)
    for i in range(4):
        for j in range(4):
            expected[:, i] += np.sin(phases[:, j] - phases[:, i] - TWO_PI * (offsets[j] - offsets[i]))
    got = coupling_term(phasors_from_phases(phases), offset_phasors(offsets))
    np.testing.assert_allclose(got, expected, atol=1e-12)


@pytest.mark.parametrize("gait", sorted(GAITS))
def test_converges_to_every_gait_from_random_phases(gait):
    """k = 4/s at 1 Hz: from 200 random starts, every robot is within 0.01 cycle in 3 cycles."""
    rng = np.random.default_rng(42)
    offsets = np.array(GAITS[gait])
    z = phasors_from_phases(rng.uniform(0, TWO_PI, (200, 4)))
    dt, f, k = 0.01, 1.0, 4.0
    rotation = np.exp(1j * TWO_PI * f * dt)
    unshift = offset_phasors(offsets)
    assert phase_error(phases_from_phasors(z), offsets).max() > 0.2
    for _ in range(int(3.0 / (f * dt))):
        z = advance_phasors(z, rotation, unshift, k * dt)
    assert phase_error(phases_from_phasors(z), offsets).max() < 0.01
