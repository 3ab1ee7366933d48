"""Footfall lags read from foot contacts: synthetic gaits, chatter, and a real trot."""

from __future__ import annotations

import numpy as np
import pytest

from spinalcpg.cpg.gaits import GAITS
from spinalcpg.sim.footfalls import expected_lags, footfall_lags, lag_error, period_from_phases

DT = 0.01


PERIOD = 0.5


def _contacts(offsets, duty=0.6, seconds=8.0):
    """Each leg on the ground while its phase (cycles, ``t / PERIOD + offset``) is in [0, duty)."""
    t = np.arange(0.0, seconds, DT)
    phase = np.mod(t[:, None] / PERIOD + np.asarray(offsets)[None, :], 1.0)
    return t, phase < duty


def test_the_period_is_read_off_the_oscillator_phases():
    t = np.arange(0.0, 4.0, DT)
    phases = np.mod(2 * np.pi * (t[:, None] / PERIOD + np.array(GAITS["walk"])), 2 * np.pi)
    assert period_from_phases(t, phases) == pytest.approx(PERIOD)


@pytest.mark.parametrize("gait", sorted(GAITS))
def test_each_gaits_contacts_give_its_own_lags(gait):
    t, contacts = _contacts(GAITS[gait])
    lags = footfall_lags(t, contacts, PERIOD)
    assert lag_error(lags, GAITS[gait]) < 0.03
    others = [g for g in GAITS if not np.allclose(expected_lags(GAITS[g]), expected_lags(GAITS[gait]))]
    assert all(lag_error(lags, GAITS[g]) > 0.05 for g in others)  # it tells the gaits apart


def test_chatter_and_a_bounce_within_a_stance_leave_the_lags():
    t, contacts = _contacts(GAITS["walk"])
    stance = np.flatnonzero(contacts[:, 1])
    contacts[stance[5::7], 1] = False  # lost contact now and then
    contacts[stance[3::11] + 1, 2] ^= True
    assert lag_error(footfall_lags(t, contacts, PERIOD), GAITS["walk"]) < 0.03


def test_too_short_a_run_gives_no_lags():
    t, contacts = _contacts(GAITS["trot"], seconds=2.5)
    assert np.isnan(footfall_lags(t, contacts, PERIOD)).all()
    with pytest.raises(ValueError, match="contacts"):
        footfall_lags(t, contacts[:, :3], PERIOD)


def test_the_shipped_go2_trot_lands_its_diagonals_together():
    pytest.importorskip("mujoco_menagerie")
    from spinalcpg.presets import make_walker
    from spinalcpg.sim.rollout import run_rollout

    body, cpg = make_walker("go2", "trot")
    trace = run_rollout(body, cpg, 6.0, seed=0, perturbation=0.5, record=True).trace
    lags = footfall_lags(trace.time_s, trace.foot_contacts, period_from_phases(trace.time_s, trace.phases))
    assert lag_error(lags, GAITS["trot"]) < 0.1, lags
    assert lag_error(lags, GAITS["pace"]) > 0.3
