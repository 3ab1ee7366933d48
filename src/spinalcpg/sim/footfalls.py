"""Footfalls: which gait the feet actually make, read from the foot contacts of a rollout.

The stride period is the rhythm's: the CPG's cycle (:func:`period_from_phases`
reads it off the recorded oscillator phases). Each leg's *footfall lag* is the
phase lag of its contact pattern behind front-left's at the stride frequency:
with ``c_i(t)`` 1 while foot ``i`` is on the ground and
``C_i = sum_t c_i(t) exp(-2 pi j t / period)`` over the samples after ``settle_s``,
the lag is ``(arg C_FL - arg C_i) / (2 pi)`` cycles, in [0, 1), FL 0. For feet
with equal duty factors it is the delay of each touchdown behind front-left's,
and it needs no threshold for contact chatter or a bounce within a stance.

A gait's phase offsets (:mod:`spinalcpg.cpg.gaits`) put a leg with offset ``o``
that fraction of a cycle *ahead*, so its foot lands ``o`` cycles before
front-left's: :func:`expected_lags` is ``(o_FL - o) mod 1``; :func:`lag_error`
is the largest circular distance between the two (cycles, [0, 0.5]).
"""

from __future__ import annotations

import numpy as np

from spinalcpg.conventions import N_LEGS

#: Samples before this time are skipped by default (the gait's start-up, s).
SETTLE_S: float = 2.0
#: Fewest whole periods after ``settle_s`` for the lags to be defined.
MIN_PERIODS: int = 3


def period_from_phases(time_s: np.ndarray, phases: np.ndarray) -> float:
    """The rhythm's period (s) from recorded oscillator phases ``(T, 4)`` (rad): front-left's mean rate;
    NaN if it does not advance."""
    turned = np.unwrap(np.asarray(phases, dtype=float)[:, 0])
    rate = (turned[-1] - turned[0]) / (time_s[-1] - time_s[0])  # rad/s
    return float(2.0 * np.pi / rate) if rate > 0 else float("nan")


def footfall_lags(time_s: np.ndarray, contacts: np.ndarray, period_s: float,
                  settle_s: float = SETTLE_S) -> np.ndarray:
    """Each leg's footfall lag behind front-left (cycles in [0, 1), FL 0; see the module docstring).

    Args:
        time_s: ``(T,)`` increasing sample times (s), evenly spaced.
        contacts: ``(T, 4)`` bool, foot on the ground, legs FL, FR, RL, RR.
        period_s: the stride period (s).
        settle_s: samples before this time are skipped (s).

    Returns:
        ``(4,)`` lags; all NaN with fewer than :data:`MIN_PERIODS` periods after ``settle_s``,
        a leg's NaN where its contact pattern has no rhythm (never or always on the ground).
    """
    time_s = np.asarray(time_s, dtype=float)
    contacts = np.asarray(contacts, dtype=bool)
    if contacts.shape != (len(time_s), N_LEGS):
        raise ValueError(f"contacts must have shape ({len(time_s)}, {N_LEGS}), got {contacts.shape}")
    lags = np.full(N_LEGS, np.nan)
    kept = time_s >= settle_s
    if not (np.isfinite(period_s) and period_s > 0) or kept.sum() < 2:
        return lags
    t = time_s[kept]
    periods = int((t[-1] - t[0]) // period_s)
    if periods < MIN_PERIODS:
        return lags
    whole = t < t[0] + periods * period_s  # a whole number of periods: no bias from a partial one
    signal = contacts[kept][whole].astype(float)
    signal -= signal.mean(axis=0)
    amplitude = np.exp(-2j * np.pi * t[whole] / period_s) @ signal  # (4,) first harmonic of each foot
    rhythmic = np.abs(amplitude) > 1e-9 * len(signal)
    if not rhythmic[0]:
        return lags
    lags[rhythmic] = np.mod((np.angle(amplitude[0]) - np.angle(amplitude[rhythmic])) / (2.0 * np.pi), 1.0)
    lags[0] = 0.0
    return lags


def expected_lags(offsets) -> np.ndarray:
    """The footfall lags (cycles, FL 0) that phase offsets ``offsets`` (FL, FR, RL, RR; cycles) make."""
    offsets = np.asarray(offsets, dtype=float)
    return np.mod(offsets[0] - offsets, 1.0)


def lag_error(lags: np.ndarray, offsets) -> float:
    """Largest circular distance (cycles, [0, 0.5]) between measured ``lags`` and those of ``offsets``;
    NaN if a lag is undetermined."""
    diff = np.mod(np.asarray(lags, dtype=float) - expected_lags(offsets) + 0.5, 1.0) - 0.5
    return float(np.max(np.abs(diff)))
