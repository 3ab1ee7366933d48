"""Phase-coupled oscillators: pure functions over explicit, batched state.

One oscillator per leg. In angles (N robots, legs FL, FR, RL, RR, radians),
one Euler step is

    phi_i <- phi_i + 2 pi f dt + k dt * sum_j sin(phi_j - phi_i - 2 pi (o_j - o_i))

``f`` is the frequency (Hz, per robot), ``o`` the gait's offsets (fractions of a
cycle) and ``k`` the coupling strength (1/s). With ``k = 0`` this is exactly the
spec's ``phase(t+1) = phase(t) + 2 pi f dt``. The coupling is the gradient of
``-sum cos(theta_j - theta_i)`` in the shifted phases ``theta = phi - 2 pi o``:
all-to-all Kuramoto coupling with identical frequencies, which synchronises
the shifted phases from almost every initial condition, so the legs converge
to the gait's offsets. Near the gait, relative-phase errors decay like
``exp(-4 k t)`` (the linearisation's rate is ``N_LEGS x k``).

**State as phasors.** Each phase is stored as the unit complex number
``z = exp(i phi)`` and a step is a rotation ``z <- z exp(i (2 pi f dt)) (1 + i eps) / |1 + i eps|``
with ``eps = k dt C`` (the coupling increment; the normalised ``1 + i eps`` is a
rotation by ``atan(eps)``, which differs from ``eps`` by O(eps^3), below the
Euler step's own O(eps^2) error). Every step divides by the modulus, so a
phasor never grows or shrinks, so hours of simulated
time lose no precision, and ``sin(phi)``, ``cos(phi)`` are read off ``z``
without evaluating a trigonometric function: this is what keeps a step cheap
for thousands of robots. The coupling sum uses the order parameter
``Z = sum_j w_j``, ``w = z exp(-2 pi i o)``: ``sum_j sin(theta_j - theta_i) = Im(conj(w_i) Z)``.
"""

from __future__ import annotations

import numpy as np

from spinalcpg.conventions import TWO_PI


def phasors_from_phases(phases: np.ndarray) -> np.ndarray:
    """Unit phasors ``exp(i phi)`` for phases in radians."""
    return np.exp(1j * np.asarray(phases, dtype=float))


def phases_from_phasors(z: np.ndarray) -> np.ndarray:
    """Phases in [0, 2 pi) (rad) of phasors."""
    return np.mod(np.angle(z), TWO_PI)


def offset_phasors(offsets: np.ndarray) -> np.ndarray:
    """``exp(-2 pi i o)`` for gait offsets ``o`` (cycles): multiplying by it removes the offset."""
    return np.exp(-1j * TWO_PI * np.asarray(offsets, dtype=float))


def coupling_term(z: np.ndarray, unshift: np.ndarray) -> np.ndarray:
    """``sum_j sin(phi_j - phi_i - 2 pi (o_j - o_i))`` for every leg i (real, shape of ``z``).

    Args:
        z: ``(N, 4)`` phasors.
        unshift: ``(4,)`` or ``(N, 4)`` :func:`offset_phasors` of the gait.
    """
    w = z * unshift
    return (w.conj() * w.sum(axis=-1, keepdims=True)).imag


def advance_phasors(
    z: np.ndarray,
    rotation: np.ndarray | complex,
    unshift: np.ndarray,
    coupling_dt: float,
) -> np.ndarray:
    """One step of the coupled oscillators; returns new unit phasors.

    Args:
        z: ``(N, 4)`` phasors.
        rotation: ``exp(i 2 pi f dt)``, a complex scalar or ``(N, 1)``.
        unshift: ``(4,)`` or ``(N, 4)`` :func:`offset_phasors` of the gait.
        coupling_dt: ``k dt`` (coupling strength x step, dimensionless, >= 0).
    """
    new = z * rotation
    if coupling_dt > 0.0:
        new *= 1.0 + 1j * (coupling_dt * coupling_term(z, unshift))
    new /= np.abs(new)
    return new


def phase_error(phases: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Largest deviation (in cycles, 0..0.5) of the legs' relative phases from the gait's.

    Relative to leg FL; shape ``(N,)`` for ``(N, 4)`` phases (rad). Zero in the gait.
    """
    rel = (phases - phases[..., :1]) / TWO_PI - (offsets - offsets[..., :1])
    return np.abs(np.mod(rel + 0.5, 1.0) - 0.5).max(axis=-1)
