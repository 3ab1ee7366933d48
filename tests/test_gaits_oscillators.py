import numpy as np
import pytest

from spinalcpg.conventions import TWO_PI
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import GAITS, gait_name, gait_offsets
from spinalcpg.cpg.network import BatchedSpinalCPG
from spinalcpg.cpg.oscillators import (
    advance_phasors,
    coupling_term,
    offset_phasors,
    phase_error,
    phases_from_phasors,
    phasors_from_phases,
    step_matrix,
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


def _cpg(gait="trot", frequency=1.7, coupling=4.0, n=1):
    config = SpinalCPGConfig(phase_offsets=GAITS[gait], frequency=frequency, coupling_strength=coupling)
    return BatchedSpinalCPG(n, 12, 3, config)


def test_uncoupled_step_is_exactly_the_spec():
    phases = np.array([[0.1, 1.0, 2.0, 6.0]])
    f, dt = 1.7, 0.005
    expected = np.mod(phases + TWO_PI * f * dt, TWO_PI)
    z = advance_phasors(phasors_from_phases(phases), step_matrix(np.exp(1j * TWO_PI * f * dt), np.ones(4), 0.0))
    np.testing.assert_allclose(phases_from_phasors(z), expected, atol=1e-12)
    cpg = _cpg(frequency=f, coupling=0.0)
    cpg.reset(phases)
    cpg.compute(dt)
    np.testing.assert_allclose(cpg.phases, expected, atol=1e-12)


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


@pytest.mark.parametrize("coupling", [4.0, 30.0])  # eps = k dt = 0.04 and 0.3 (the two alphas)
def test_coupled_step_increment_by_hand(coupling):
    """Each phase advances by 2 pi f dt + atan2(eps C_i, alpha + eps R_i) (the oscillators' docstring)."""
    rng = np.random.default_rng(1)
    phases = rng.uniform(0, TWO_PI, (6, 4))
    offsets = np.array(GAITS["walk"])
    f, dt, freq_scale = 1.7, 0.01, 1.3
    eps = coupling * dt
    alpha = 1 - 4 * eps if eps <= 0.125 else 2 * eps + 0.25
    theta = phases - TWO_PI * offsets
    diff = theta[:, None, :] - theta[:, :, None]  # [n, i, j] = theta_j - theta_i
    c, r = np.sin(diff).sum(axis=2), np.cos(diff).sum(axis=2)
    expected = phases + TWO_PI * f * freq_scale * dt + np.arctan2(eps * c, alpha + eps * r)
    cpg = _cpg("walk", f, coupling, n=6)
    cpg.reset(phases)
    cpg.compute(dt, freq_scale=freq_scale)
    np.testing.assert_allclose(np.exp(1j * cpg.phases), np.exp(1j * expected), atol=1e-12)
    # per-robot frequencies take the other path through the same map
    cpg.reset(phases)
    cpg.compute(dt, freq_scale=np.full(6, freq_scale))
    np.testing.assert_allclose(np.exp(1j * cpg.phases), np.exp(1j * expected), atol=1e-12)
    unshift = offset_phasors(offsets)
    z = advance_phasors(phasors_from_phases(phases), step_matrix(np.exp(1j * TWO_PI * f * freq_scale * dt),
                                                                   unshift, eps))
    np.testing.assert_allclose(z, np.exp(1j * expected), atol=1e-12)


@pytest.mark.parametrize("gait", sorted(GAITS))
def test_converges_to_every_gait_from_random_phases(gait):
    """k = 4/s at 1 Hz: from 200 random starts, every robot is within 0.01 cycle in 3 cycles."""
    rng = np.random.default_rng(42)
    offsets = np.array(GAITS[gait])
    cpg = _cpg(gait, frequency=1.0, coupling=4.0, n=200)
    cpg.reset(rng.uniform(0, TWO_PI, (200, 4)))
    assert phase_error(cpg.phases, offsets).max() > 0.2
    dt = 0.01
    for _ in range(int(3.0 / dt)):
        cpg.compute(dt)
    assert phase_error(cpg.phases, offsets).max() < 0.01


def test_strong_coupling_per_step_stays_finite_and_converges():
    """eps = k dt = 1: the un-normalised map never collapses (alpha = 2 eps + 1/4)."""
    rng = np.random.default_rng(3)
    cpg = _cpg("trot", frequency=1.0, coupling=100.0, n=500)
    cpg.reset(rng.uniform(0, TWO_PI, (500, 4)))
    for _ in range(300):
        out = cpg.compute(0.01)
        assert np.isfinite(out).all()
    np.testing.assert_allclose(np.abs(cpg.phasors), 1.0, atol=1e-12)
    assert phase_error(cpg.phases, np.array(GAITS["trot"])).max() < 0.01
