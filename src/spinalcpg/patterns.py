"""From oscillator phases to joint commands: the CPG's pattern formation layer.

Pure functions, batched over robots: the oscillator state ``z`` is ``(N, 4)``
unit phasors ``exp(i phase)`` (legs FL, FR, RL, RR; see
:mod:`spinalcpg.oscillators`), ``amplitude`` is ``(N,)`` and ``steering`` a
scalar or ``(N,)``. With the
default config (duty factor 0.5, powers and multipliers 1, no steering) the
formulas are exactly the specification's:

    hip  = sin(phase)               x hip_amplitude  x a
    knee = sin(phase + knee_offset) x knee_amplitude x a
    abd  = sin(phase x 0.5)         x abd_amplitude  x a

**The abduction term and the wrap.** Phases are wrapped to [0, 2 pi), so
``phase x 0.5`` runs over [0, pi) and ``sin(phase x 0.5)`` is a non-negative
bump, 0 at the start of each cycle, 1 at mid-cycle, back to 0 at the wrap: a
once-per-cycle outward push that is continuous (no jump at the wrap) but has a
kink there. It is not a half-frequency sine: unwrapped phases would give one,
and a phase that grows for hours would lose precision, which is why the wrap
is kept and documented rather than removed.

Extensions, each neutral at its default:

* duty factor ``beta``: the phase is warped piecewise-linearly so that the
  hip-retraction half of the sine (``sin`` rising, the stance with the
  package's signs) lasts ``beta`` of the period; 0.5 is the identity.
* ``stance_power`` / ``swing_power`` scale the hip on the halves where
  ``sin(phase)`` is positive / negative (continuous: the sine is 0 where the
  gain switches); ``knee_swing_mult`` / ``knee_stance_mult`` do the same for
  the knee term's positive (flexing) and negative halves.
* steering ``s`` in [-1, 1] (+ = right): the hip amplitude of each leg is
  multiplied by ``1 + stride_gain x s x side`` (side +1 left, -1 right), so
  + steering shortens the right (inner) strides and lengthens the left; and a
  stance-phase lateral sweep ``abd_gain x s x side x fore_aft x sin(phase)``
  moves the front feet toward the inner side and the rear feet toward the
  outer side during stance, which yaws the trunk the same way.

Every command is clipped to [-1, 1]. Computationally each command is a linear
combination of three per-leg waveforms, ``sin(phase/2)``, ``sin(psi)`` and
``cos(psi)`` (``2 sin(phase/2) = |exp(i phase) - 1|`` on [0, 2 pi)): one
matrix product with coefficients derived once per config (plus one for
steering), then the sign-dependent gains, so a step costs a dozen numpy calls
whatever the batch size.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spinalcpg.config import SpinalCPGConfig
from spinalcpg.conventions import LEG_FORE_AFT, LEG_SIDE, N_LEGS, TWO_PI
from spinalcpg.oscillators import phases_from_phasors

_HALF_PI = 0.5 * np.pi
#: Tendon channels [yaw, lift, extend] are the joint terms [abd, knee, hip].
TENDON_FROM_JOINT = (0, 2, 1)


def warp_phase(phases: np.ndarray, duty_factor: float) -> np.ndarray:
    """Warp phases so the stance half (sin rising, phase in [-pi/2, pi/2]) lasts ``duty_factor``.

    Returns phases in [-pi/2, 3 pi/2); ``duty_factor == 0.5`` returns ``phases`` unchanged.
    """
    if duty_factor == 0.5:
        return phases
    u = np.mod(phases + _HALF_PI, TWO_PI)
    split = TWO_PI * duty_factor
    warped = np.where(
        u < split,
        u / (2.0 * duty_factor),
        np.pi + (u - split) / (2.0 * (1.0 - duty_factor)),
    )
    return warped - _HALF_PI


def joint_pattern(
    z: np.ndarray,
    config: SpinalCPGConfig,
    amplitude: np.ndarray | float,
    steering: np.ndarray | float,
    joints_per_leg: int,
) -> np.ndarray:
    """Per-joint commands ``(N, 4 x joints_per_leg)``, leg-major: [abd, hip, knee(, ankle)] per leg.

    Args:
        z: ``(N, 4)`` oscillator phasors ``exp(i phase)``.
        config: the CPG parameters.
        amplitude: amplitude pipeline value ``a`` (>= 0), a scalar or ``(N, 1)``.
        steering: steering in [-1, 1] (+ turns right), a scalar or ``(N,)``.
        joints_per_leg: 3 (abd, hip, knee) or 4 (with ankle).
    """
    return _pattern(z, config, amplitude, steering, _coefficients(config, joints_per_leg, False))


def tendon_pattern(
    z: np.ndarray,
    config: SpinalCPGConfig,
    amplitude: np.ndarray | float,
    steering: np.ndarray | float,
) -> np.ndarray:
    """Per-channel commands ``(N, 12)``, leg-major: [yaw, lift, extend] per leg.

    The same formulas as :func:`joint_pattern`, assigned by function: yaw is the
    abduction term (foot away from the midline), lift is the knee term (the foot
    rises in swing), extend is the hip term (the foot pushes rearward in stance).
    """
    return _pattern(z, config, amplitude, steering, _coefficients(config, 3, True))


def _pattern(z, config, amplitude, steering, k: _Coefficients) -> np.ndarray:
    if config.duty_factor == 0.5:
        sin_psi, cos_psi = z.imag, z.real
    else:
        psi = warp_phase(phases_from_phasors(z), config.duty_factor)
        sin_psi, cos_psi = np.sin(psi), np.cos(psi)
    # |exp(i phase) - 1| = 2 sin(phase / 2) >= 0 for phase in [0, 2 pi); the 1/2 is in the coefficients
    twice_bump = np.abs(z - 1.0)
    features = np.concatenate((twice_bump, sin_psi, cos_psi), axis=1)
    out = features @ k.straight
    if isinstance(steering, float):
        if steering != 0.0:
            out += steering * (features @ k.per_steering)
    else:
        out += steering[:, None] * (features @ k.per_steering)
    if k.signed:
        out *= np.where(out > 0.0, k.gain_positive, k.gain_negative)
    out *= amplitude
    np.minimum(out, 1.0, out=out)
    return np.maximum(out, -1.0, out=out)


class _Coefficients:
    """Linear maps from the 12 waveform features ``[2 sin(phase/2) x 4, sin(psi) x 4, cos(psi) x 4]``
    to the ``4 J`` leg-major outputs (``straight`` and ``per_steering``, each ``(12, 4J)``), and the
    sign-dependent gains ``(4J,)``."""

    def __init__(self, c: SpinalCPGConfig, joints_per_leg: int, tendons: bool) -> None:
        n_out = N_LEGS * joints_per_leg
        self.straight = np.zeros((3 * N_LEGS, n_out))
        self.per_steering = np.zeros((3 * N_LEGS, n_out))
        positive = [1.0, c.stance_power, c.knee_swing_mult, 1.0][:joints_per_leg]
        negative = [1.0, c.swing_power, c.knee_stance_mult, 1.0][:joints_per_leg]
        order = TENDON_FROM_JOINT if tendons else tuple(range(joints_per_leg))
        for leg in range(N_LEGS):
            bump, sin, cos = leg, N_LEGS + leg, 2 * N_LEGS + leg
            col = {term: leg * joints_per_leg + slot for slot, term in enumerate(order)}
            self.straight[bump, col[0]] = 0.5 * c.abd_amplitude  # the feature is 2 sin(phase / 2)
            self.per_steering[sin, col[0]] = c.steering_abd_gain * LEG_SIDE[leg] * LEG_FORE_AFT[leg]
            self.straight[sin, col[1]] = c.hip_amplitude
            self.per_steering[sin, col[1]] = c.hip_amplitude * c.steering_stride_gain * LEG_SIDE[leg]
            shifted = [(2, c.knee_amplitude, c.knee_offset), (3, c.ankle_amplitude, c.ankle_offset)]
            for term, amp, offset in shifted[: joints_per_leg - 2]:
                self.straight[sin, col[term]] = amp * np.cos(offset)
                self.straight[cos, col[term]] = amp * np.sin(offset)
        self.gain_positive = np.tile([positive[t] for t in order], N_LEGS)
        self.gain_negative = np.tile([negative[t] for t in order], N_LEGS)
        self.signed = positive != negative


@lru_cache(maxsize=64)
def _coefficients(config: SpinalCPGConfig, joints_per_leg: int, tendons: bool) -> _Coefficients:
    return _Coefficients(config, joints_per_leg, tendons)
