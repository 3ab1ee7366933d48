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

Every command is clipped to [-1, 1]. Computationally each joint is a linear
combination of three per-leg waveforms, ``sin(phase/2)``, ``sin(psi)`` and
``cos(psi)`` (``sin(phase/2) = sqrt((1 - cos phase) / 2)`` on [0, 2 pi)), with
coefficients derived once per config, followed by the sign-dependent gains.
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
    amplitude: np.ndarray,
    steering: np.ndarray | float,
    joints_per_leg: int,
) -> np.ndarray:
    """Per-joint commands ``(N, 4, joints_per_leg)`` as [abd, hip, knee(, ankle)] per leg.

    Args:
        z: ``(N, 4)`` oscillator phasors ``exp(i phase)``.
        config: the CPG parameters.
        amplitude: ``(N,)`` amplitude pipeline value ``a`` (>= 0).
        steering: scalar or ``(N,)`` steering in [-1, 1], + turns right.
        joints_per_leg: 3 (abd, hip, knee) or 4 (with ankle).
    """
    k = _coefficients(config, joints_per_leg)
    if config.duty_factor == 0.5:
        sin_psi, cos_psi = z.imag, z.real
    else:
        psi = warp_phase(phases_from_phasors(z), config.duty_factor)
        sin_psi, cos_psi = np.sin(psi), np.cos(psi)
    bump = np.sqrt(np.maximum(0.5 - 0.5 * z.real, 0.0))  # sin(phase / 2), phase in [0, 2 pi)
    if np.ndim(steering) == 0:
        sin_coeff = k.sin + steering * k.sin_per_steering
    else:
        sin_coeff = k.sin + np.asarray(steering)[:, None, None] * k.sin_per_steering
    raw = bump[..., None] * k.bump + sin_psi[..., None] * sin_coeff + cos_psi[..., None] * k.cos
    if k.signed:
        raw *= np.where(raw > 0.0, k.gain_positive, k.gain_negative)
    raw *= amplitude[:, None, None]
    return np.clip(raw, -1.0, 1.0, out=raw)


def tendon_pattern(
    z: np.ndarray,
    config: SpinalCPGConfig,
    amplitude: np.ndarray,
    steering: np.ndarray | float,
) -> np.ndarray:
    """Per-channel commands ``(N, 4, 3)`` as [yaw, lift, extend] per leg.

    The same formulas as :func:`joint_pattern`, assigned by function: yaw is the
    abduction term (foot away from the midline), lift is the knee term (the foot
    rises in swing), extend is the hip term (the foot pushes rearward in stance).
    """
    return joint_pattern(z, config, amplitude, steering, 3)[..., TENDON_FROM_JOINT]


class _Coefficients:
    """Per-config coefficients of the three waveforms, each ``(4, J)``, and the sign gains ``(J,)``."""

    def __init__(self, c: SpinalCPGConfig, joints_per_leg: int) -> None:
        shape = (N_LEGS, joints_per_leg)
        self.bump = np.zeros(shape)
        self.sin = np.zeros(shape)
        self.cos = np.zeros(shape)
        self.sin_per_steering = np.zeros(shape)
        self.bump[:, 0] = c.abd_amplitude
        self.sin_per_steering[:, 0] = c.steering_abd_gain * LEG_SIDE * LEG_FORE_AFT
        self.sin[:, 1] = c.hip_amplitude
        self.sin_per_steering[:, 1] = c.hip_amplitude * c.steering_stride_gain * LEG_SIDE
        terms = [(2, c.knee_amplitude, c.knee_offset), (3, c.ankle_amplitude, c.ankle_offset)]
        for j, amp, offset in terms[: joints_per_leg - 2]:
            self.sin[:, j] = amp * np.cos(offset)
            self.cos[:, j] = amp * np.sin(offset)
        positive = [1.0, c.stance_power, c.knee_swing_mult, 1.0][:joints_per_leg]
        negative = [1.0, c.swing_power, c.knee_stance_mult, 1.0][:joints_per_leg]
        self.gain_positive = np.array(positive)
        self.gain_negative = np.array(negative)
        self.signed = positive != negative


@lru_cache(maxsize=64)
def _coefficients(config: SpinalCPGConfig, joints_per_leg: int) -> _Coefficients:
    return _Coefficients(config, joints_per_leg)
