"""Phase-coupled oscillators: pure functions over explicit, batched state.

One oscillator per leg (N robots, legs FL, FR, RL, RR). In angles (rad) the
Kuramoto network the CPG integrates is

    d phi_i / dt = 2 pi f + k sum_j sin(phi_j - phi_i - 2 pi (o_j - o_i))

``f`` is the frequency (Hz, per robot), ``o`` the gait's offsets (fractions of a
cycle) and ``k`` the coupling strength (1/s). The coupling is the gradient of
``-sum cos(theta_j - theta_i)`` in the shifted phases ``theta = phi - 2 pi o``:
all-to-all coupling with identical frequencies, which synchronises the shifted
phases from almost every initial condition, so the legs converge to the gait's
offsets. Near the gait, relative-phase errors decay like ``exp(-4 k t)`` (the
linearisation's rate is ``N_LEGS x k``).

**State as phasors.** Each phase is stored as the unit complex number
``z = exp(i phi)``, so ``sin(phi)``, ``cos(phi)`` are read off ``z`` without a
trigonometric function and the phase never grows: hours of simulated time
lose no precision. One step of ``dt`` is one linear map and a normalisation,

    z_i <- normalise( r (alpha z_i + eps sum_j z_j u_j conj(u_i)) ),
    r = exp(i 2 pi f dt),  eps = k dt,  u = exp(-2 pi i o),

(:func:`step_matrix`, :func:`advance_phasors`). Its phase increment is exactly

    2 pi f dt + atan2(eps C_i, alpha + eps R_i),
    C_i = sum_j sin(theta_j - theta_i)  (:func:`coupling_term`),
    R_i = sum_j cos(theta_j - theta_i)  (in [-2, 4], 4 in the gait),

so with ``k = 0`` it is the spec's ``phase(t+1) = phase(t) + 2 pi f dt``, and
the coupling pulls each phase toward its offsets (the increment has the sign
of ``C_i``, zero exactly in the gait). With ``alpha = 1 - 4 eps`` (used while
``eps <= 1/8``) the denominator is 1 in the gait: the step agrees with the
Euler step ``eps C_i`` to O(eps^3) where it matters. For stronger coupling per
step ``alpha = 2 eps + 1/4``, which keeps the denominator >= 1/4 everywhere:
no state can collapse to zero, so no NaN can arise.
"""

from __future__ import annotations

import numpy as np

from spinalcpg.conventions import N_LEGS, TWO_PI

#: Largest ``eps = k dt`` for which the gait is a fixed point of the un-normalised map.
_EPS_EXACT = 0.125


def phasors_from_phases(phases: np.ndarray) -> np.ndarray:
    """Unit phasors ``exp(i phi)`` for phases in radians."""
    return np.exp(1j * np.asarray(phases, dtype=float))


def phases_from_phasors(z: np.ndarray) -> np.ndarray:
    """Phases in [0, 2 pi) (rad) of phasors."""
    return np.mod(np.angle(z), TWO_PI)


def offset_phasors(offsets: np.ndarray) -> np.ndarray:
    """``u = exp(-2 pi i o)`` for gait offsets ``o`` (cycles): multiplying by it removes the offset."""
    return np.exp(-1j * TWO_PI * np.asarray(offsets, dtype=float))


def coupling_term(z: np.ndarray, unshift: np.ndarray) -> np.ndarray:
    """``C_i = sum_j sin(phi_j - phi_i - 2 pi (o_j - o_i))`` for every leg i (real, shape of ``z``).

    Args:
        z: ``(N, 4)`` phasors.
        unshift: ``(4,)`` :func:`offset_phasors` of the gait.
    """
    w = z * unshift
    return (w.conj() * w.sum(axis=-1, keepdims=True)).imag


def step_matrix(rotation: complex, unshift: np.ndarray, coupling_dt: float) -> np.ndarray:
    """The ``(4, 4)`` complex matrix ``M`` of one step: ``z <- normalise(z @ M)``.

    ``M = r (alpha I + eps u u^H)``, i.e. ``M[j, i] = r (alpha delta_ij + eps u_j conj(u_i))``
    (see the module docstring for ``alpha`` and the phase increment it gives).

    Args:
        rotation: ``r = exp(i 2 pi f dt)`` (complex, modulus 1); 1 to rotate later, per robot.
        unshift: ``(4,)`` :func:`offset_phasors` of the gait.
        coupling_dt: ``eps = k dt`` (coupling strength x step, dimensionless, >= 0).
    """
    eps = float(coupling_dt)
    alpha = 1.0 - 4.0 * eps if eps <= _EPS_EXACT else 2.0 * eps + 0.25
    m = eps * np.outer(unshift, np.conj(unshift))
    m[np.diag_indices(N_LEGS)] += alpha
    return rotation * m


def real_step_matrix(matrix: np.ndarray) -> np.ndarray:
    """The ``(8, 8)`` real form of a :func:`step_matrix` for states stored as columns.

    With ``x = [cos phi (4 legs); sin phi (4 legs)]`` of shape ``(8, N)`` (robots
    last), ``real_step_matrix(M) @ x`` is ``z @ M`` in the same layout.
    """
    a = matrix.T
    return np.block([[a.real, -a.imag], [a.imag, a.real]])


def advance_phasors(z: np.ndarray, matrix: np.ndarray, rotation: np.ndarray | complex = 1.0) -> np.ndarray:
    """One step of the coupled oscillators; returns new unit phasors ``(N, 4)``.

    Args:
        z: ``(N, 4)`` unit phasors.
        matrix: :func:`step_matrix`.
        rotation: an extra ``exp(i 2 pi f dt)`` per robot, ``(N, 1)`` (the map is
            linear, so rotating after the coupling is the same as including it in ``matrix``).
    """
    new = (z @ matrix) * rotation
    return new / np.abs(new)


def phase_error(phases: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Largest deviation (in cycles, 0..0.5) of the legs' relative phases from the gait's.

    Relative to leg FL; shape ``(N,)`` for ``(N, 4)`` phases (rad). Zero in the gait.
    """
    rel = (phases - phases[..., :1]) / TWO_PI - (offsets - offsets[..., :1])
    return np.abs(np.mod(rel + 0.5, 1.0) - 0.5).max(axis=-1)
