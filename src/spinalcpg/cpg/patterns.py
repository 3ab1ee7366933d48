"""From oscillator phases to joint commands: the CPG's pattern formation layer.

The linear maps that define the commands, derived once per config (evaluated,
in place and batched, by :mod:`spinalcpg.cpg.waveforms`). With the default config
(duty factor 0.5, powers and multipliers 1, no steering) the formulas are
exactly the specification's, with ``a`` the amplitude pipeline's value:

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
  package's signs) lasts ``beta`` of the period; 0.5 is the identity. The
  warped waves are evaluated algebraically, as their Fourier series to
  :data:`WARP_HARMONICS` harmonics of the phase (:func:`warp_series`),
  written as polynomials in the phasor ``(cos, sin)`` (``cos k phase`` and
  ``sin k phase`` are Chebyshev polynomials of it; :func:`power_weights`): no
  arctan2 and no sine per leg. The series is smooth where the exact warp has a kink (at the
  stance-swing switch), and stays within 0.02 of the exact warped sine at the
  evolved Go2 trot's duty factor 0.44, 0.07 at 0.3 and 0.7, 0.19 at the range's
  ends, 0.2 and 0.8 (the largest over the leads; :func:`warp_error`). The
  hip's rise (the stance) lasts the duty factor to within 0.015 of a cycle at
  0.44 and 0.035 at 0.3 and 0.7 (the series rounds the extremes inward).
* ``stance_power`` / ``swing_power`` scale the hip on the halves where
  ``sin(phase)`` is positive / negative (continuous: the sine is 0 where the
  gain switches); ``knee_swing_mult`` / ``knee_stance_mult`` do the same for
  the knee term's positive (flexing) and negative halves.
* steering ``s`` in [-1, 1] (+ = right): the hip amplitude of each leg is
  multiplied by ``1 + stride_gain x s x side`` (side +1 left, -1 right), so
  + steering shortens the right (inner) strides and lengthens the left; and a
  stance-phase lateral sweep ``abd_gain x s x side x fore_aft x sin(phase - abd_lag)``
  moves the front feet toward the inner side and the rear feet toward the
  outer side during stance, which yaws the trunk the same way. (With a duty-factor
  warp the sweep is ``cos(abd_lag) S_hip - sin(abd_lag) cos(phase)``: the hip's wave
  and the oscillator's own state, both channels of the table.)

Two-joint legs (``[hip, knee]``, :data:`spinalcpg.conventions.JOINTS_2`) have no
abduction channel: the bump and the steering sweep are not read, and steering
acts through the hip stride asymmetry alone. Their hip and knee commands are
those of a three-joint leg with the same config.

Every command is clipped to [-1, 1].

**How it is computed.** Every command is a linear combination of per-leg
waveforms, kept in a *waveform table* of shape ``(channels, 4 legs, N robots)``
(robots last, so each elementwise pass runs over one contiguous block):

=========== =====================================================================
channel     waveform (``psi``: the duty-factor-warped phase)
=========== =====================================================================
0, 1        ``cos(phase)``, ``sin(phase)``: the oscillator state itself
2 .. 1+T    ``S_t = sin(psi + lead_t)``, terms t = hip (lead 0), knee, ankle (warped: its series)
2+T         ``sqrt(1 - cos(phase)) = sqrt(2) sin(phase / 2)``, the abduction bump
3+T .. 2+2T ``max(S_t, 0)``, which carries the sign-dependent gains
=========== =====================================================================

(``T`` = the phase-shifted terms, :func:`shifted_terms`: 2 for [hip, knee] and
[abd, hip, knee] legs and for tendons, 3 with the ankle.) Commands are ``table^T @ K`` with ``K`` derived once
per config (:class:`CommandMap`). Without a duty-factor warp the ``S_t`` are
linear in ``(cos, sin)``; with one, they are linear in ``cos(h phase)`` and
``sin(h phase)``, h <= K (their series, :attr:`WaveformMap.series`), which are the parts
of the phasor's powers ``z^h`` and polynomials in ``(c, s)``
(``[1, c, .., c^K, s, s c, .., s c^(K-1)]``, :attr:`WaveformMap.weights`). A step of
any batch size is a handful of numpy calls on preallocated memory
(:mod:`spinalcpg.cpg.waveforms`: the powers of ``z`` for small batches, of ``(c, s)`` for large ones).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev, polynomial

from spinalcpg.conventions import LEG_FORE_AFT, LEG_SIDE, N_LEGS, joint_names
from spinalcpg.cpg.config import SpinalCPGConfig

_HALF_PI = 0.5 * np.pi
#: The term behind each joint: 0 the abduction bump, 1.. the phase-shifted terms hip, knee, ankle.
JOINT_TERM = {"abd": 0, "hip": 1, "knee": 2, "ankle": 3}
#: Tendon channels [yaw, lift, extend] are the joint terms [abd, knee, hip].
TENDON_FROM_JOINT = (0, 2, 1)
#: Channels of the waveform table holding the oscillator state.
COS, SIN = 0, 1
#: Largest value of the bump channel, sqrt(1 - cos(phase)) (the other channels: 1).
_BUMP_MAX = np.sqrt(2.0)
#: Slack of the clip test for the rounding of a float32 command (about 1e-7 per term).
_ROUNDING_MARGIN = 1e-5


def joint_terms(joints_per_leg: int) -> tuple[int, ...]:
    """The term (:data:`JOINT_TERM`) of each joint slot of a leg of ``joints_per_leg`` (2, 3 or 4) joints."""
    return tuple(JOINT_TERM[name] for name in joint_names(joints_per_leg))


def shifted_terms(joints_per_leg: int) -> int:
    """T, the phase-shifted terms (hip, knee(, ankle)) a leg of ``joints_per_leg`` joints reads."""
    return max(joint_terms(joints_per_leg))


def n_channels(terms: int) -> int:
    """Rows of the waveform table for ``terms`` phase-shifted terms (2 or 3)."""
    return 3 + 2 * terms


def stance_centre(duty_factor: float) -> float:
    """Phase (rad) at the middle of the stance, where the warped phase is 0."""
    return -_HALF_PI + np.pi * duty_factor


def warp_centred(centred: np.ndarray, duty_factor: float, out: np.ndarray | None = None) -> np.ndarray:
    """The warped phase ``psi`` (rad, (-pi, pi]) of phases measured from the stance centre.

    ``centred`` in (-pi, pi]; the stance ``|centred| <= pi beta`` maps linearly onto
    ``[-pi/2, pi/2]`` (slope ``1/(2 beta)``), the swing onto the rest (slope
    ``1/(2 (1 - beta))``): continuous, odd, and ``psi(+-pi) = +-pi``. ``out``: where
    to write it (not ``centred`` itself), allocated when None.
    """
    slope_stance = 0.5 / duty_factor
    slope_swing = 0.5 / (1.0 - duty_factor)
    edge = np.pi * duty_factor
    psi = np.maximum(centred, -edge, out=out)
    np.minimum(psi, edge, out=psi)
    psi *= slope_stance - slope_swing
    psi += slope_swing * centred
    return psi


#: Harmonics of the phase in the series of a warped wave (:func:`warp_series`).
WARP_HARMONICS = 4
#: Samples per cycle from which a series is computed (exact to rounding for WARP_HARMONICS << this).
_SERIES_SAMPLES = 4096


def _exact_warped_wave(duty_factor: float, lead: float, phases: np.ndarray) -> np.ndarray:
    """``sin(psi + lead)`` at ``phases`` (rad), ``psi`` = :func:`warp_centred` of the phase from the stance centre."""
    centred = np.mod(phases - stance_centre(duty_factor) + np.pi, 2 * np.pi) - np.pi
    return np.sin(warp_centred(centred, duty_factor) + lead)


@lru_cache(maxsize=256)
def warp_series(duty_factor: float, lead: float, harmonics: int = WARP_HARMONICS) -> np.ndarray:
    """The Fourier series of a warped wave ``sin(psi + lead)`` in the phase, to ``harmonics`` harmonics.

    Returns ``(2 harmonics + 1,)`` coefficients ``[a_0, a_1, b_1, ..., a_K, b_K]``: the wave is
    ``a_0 + sum_k a_k cos(k phase) + b_k sin(k phase)`` (the least-squares trigonometric polynomial
    of that degree). ``duty_factor`` in [0.2, 0.8], ``lead`` in rad.
    """
    phases = np.arange(_SERIES_SAMPLES) * (2 * np.pi / _SERIES_SAMPLES)
    spectrum = np.fft.rfft(_exact_warped_wave(duty_factor, lead, phases)) / _SERIES_SAMPLES
    out = np.empty(2 * harmonics + 1)
    out[0] = spectrum[0].real
    out[1::2] = 2.0 * spectrum[1: harmonics + 1].real
    out[2::2] = -2.0 * spectrum[1: harmonics + 1].imag
    return out


def power_weights(coefficients: np.ndarray) -> np.ndarray:
    """A :func:`warp_series` as weights of ``[1, c, .., c^K, s, s c, .., s c^(K-1)]`` (``(2 K + 1,)``).

    With ``(c, s) = (cos, sin)(phase)``: ``cos(k phase) = T_k(c)`` and ``sin(k phase) = s U_(k-1)(c)``
    (Chebyshev polynomials of the first and second kind), so the series is
    ``sum_j p_j c^j + s sum_j q_j c^j``.
    """
    harmonics = (len(coefficients) - 1) // 2
    p = chebyshev.cheb2poly(np.r_[coefficients[0], coefficients[1::2]])
    q = np.zeros(harmonics)
    u_prev, u = np.zeros(1), np.ones(1)  # U_(-1), U_0
    for b in coefficients[2::2]:
        q[: len(u)] += b * u
        u_prev, u = u, polynomial.polysub(polynomial.polymulx(2 * u), np.r_[u_prev, 0.0][: len(u) + 1])
    return np.r_[p, q]


def evaluate_series(coefficients: np.ndarray, phases: np.ndarray) -> np.ndarray:
    """A series of :func:`warp_series` at ``phases`` (rad), by the direct formula (a reference)."""
    k = np.arange(1, (len(coefficients) - 1) // 2 + 1)
    angles = np.multiply.outer(phases, k)
    return coefficients[0] + np.cos(angles) @ coefficients[1::2] + np.sin(angles) @ coefficients[2::2]


def series_bound(coefficients: np.ndarray) -> float:
    """An upper bound of ``|series|`` over the cycle: ``|a_0| + sum_k sqrt(a_k^2 + b_k^2)`` (>= 1)."""
    return float(abs(coefficients[0]) + np.hypot(coefficients[1::2], coefficients[2::2]).sum())


def warp_error(duty_factor: float, lead: float, harmonics: int = WARP_HARMONICS) -> float:
    """Largest ``|series - exact warped wave|`` over the cycle (-; about 0.018 at duty factor 0.44)."""
    phases = np.arange(_SERIES_SAMPLES) * (2 * np.pi / _SERIES_SAMPLES)
    series = evaluate_series(warp_series(duty_factor, lead, harmonics), phases)
    return float(np.abs(series - _exact_warped_wave(duty_factor, lead, phases)).max())


class WaveformMap:
    """How a config turns oscillator phasors into the waveform table.

    Attributes:
        terms: T, the phase-shifted terms (hip, knee(, ankle)).
        leads: ``(T,)`` their phase leads over the hip (rad): 0, knee_offset(, ankle_offset).
        duty_factor: the config's; ``warped`` is True unless it is 0.5.
        rows: unwarped, ``(T, 2)``: each ``S_t`` as coefficients of the leg's (cos, sin); warped,
            ``(0, 2)`` (none: the waves are not linear in the state).
        weights: warped only, ``(T, 2 K + 1)``: each wave's :func:`power_weights` (K =
            :data:`WARP_HARMONICS`); None unwarped.
        series: ``(T, 2 H + 1)``: each ``S_t`` as its Fourier series ``[a_0, a_1, b_1, .., a_H, b_H]``
            in the phase (``a_0 + sum_h a_h cos(h phase) + b_h sin(h phase)``; H =
            :data:`WARP_HARMONICS` warped, 1 unwarped: ``[0, sin lead, cos lead]``, exact).
        bounds: ``(T,)`` upper bounds of ``|S_t|`` (1 unwarped; :func:`series_bound`).
    """

    def __init__(self, c: SpinalCPGConfig, terms: int) -> None:
        self.terms = terms
        self.leads = np.array([0.0, c.knee_offset, c.ankle_offset][:terms])
        self.duty_factor = c.duty_factor
        self.warped = c.duty_factor != 0.5
        if self.warped:
            self.series = np.array([warp_series(c.duty_factor, float(lead)) for lead in self.leads])
            self.rows = np.zeros((0, 2))
            self.weights = np.array([power_weights(row) for row in self.series])
            self.bounds = np.array([series_bound(row) for row in self.series])
        else:
            self.rows = np.array([(np.sin(lead), np.cos(lead)) for lead in self.leads])
            self.series = np.column_stack((np.zeros(terms), self.rows))
            self.weights = None
            self.bounds = np.ones(terms)


class CommandMap:
    """The linear map ``K`` from the waveform table to commands, and the clip bound.

    ``commands = table.reshape(channels x 4, N)^T @ (a (straight + s per_steering))``
    for amplitude ``a`` and steering ``s``; ``straight`` and ``per_steering`` are
    ``(channels x 4, 4 J)``. ``bound_straight`` / ``bound_steering`` bound the
    largest ``|command|`` per unit ``a`` and per unit ``a |s|`` (:func:`_bound`): when
    ``a (bound_straight + |s| bound_steering) <= 1`` no command can leave [-1, 1].
    """

    def __init__(self, c: SpinalCPGConfig, joints_per_leg: int, tendons: bool) -> None:
        order = TENDON_FROM_JOINT if tendons else joint_terms(joints_per_leg)
        terms = max(order)
        n_rows = n_channels(terms) * N_LEGS
        n_out = N_LEGS * joints_per_leg
        self.straight = np.zeros((n_rows, n_out))
        self.per_steering = np.zeros((n_rows, n_out))
        # (joint term, amplitude, gain where S_t > 0, gain where S_t < 0), t = term - 1
        shaped = [
            (1, c.hip_amplitude, c.stance_power, c.swing_power),
            (2, c.knee_amplitude, c.knee_swing_mult, c.knee_stance_mult),
            (3, c.ankle_amplitude, 1.0, 1.0),
        ][:terms]
        bump_row = (2 + terms) * N_LEGS
        for leg in range(N_LEGS):
            col = {term: leg * joints_per_leg + slot for slot, term in enumerate(order)}
            hip_row = 2 * N_LEGS + leg
            if 0 in col:  # abduction (two-joint legs have none)
                self.straight[bump_row + leg, col[0]] = c.abd_amplitude / _BUMP_MAX  # sqrt(2) sin(phase / 2)
                sweep = c.steering_abd_gain * LEG_SIDE[leg] * LEG_FORE_AFT[leg]
                self.per_steering[hip_row, col[0]] = sweep * np.cos(c.steering_abd_lag)
                if c.steering_abd_lag:  # sin(x - lag) = cos(lag) sin(x) - sin(lag) cos(x)
                    self.per_steering[COS * N_LEGS + leg, col[0]] = -sweep * np.sin(c.steering_abd_lag)
            for t, (term, amp, positive, negative) in enumerate(shaped):
                wave = (2 + t) * N_LEGS + leg
                rect = (3 + terms + t) * N_LEGS + leg
                # gain g+ where S > 0, g- where S < 0:  g- S + (g+ - g-) max(S, 0)
                self.straight[wave, col[term]] = amp * negative
                self.straight[rect, col[term]] = amp * (positive - negative)
            stride = c.steering_stride_gain * LEG_SIDE[leg]
            for row in (hip_row, (3 + terms) * N_LEGS + leg):
                self.per_steering[row, col[1]] = stride * self.straight[row, col[1]]
        #: per-leg blocks ``(leg, slot, channel)`` of the two matrices (see :meth:`per_leg`)
        self.straight_blocks = self.per_leg(self.straight)
        self.steering_blocks = self.per_leg(self.per_steering)
        used = self.straight_blocks != 0
        used_steered = used | (self.steering_blocks != 0)
        #: per joint slot, the channels that contribute to it, without / with steering
        self.slot_channels = {False: _channels_per_slot(used), True: _channels_per_slot(used_steered)}
        #: the terms t whose rectified channel max(S_t, 0) this map reads
        self.rectified = [t for t in range(terms) if used_steered[:, :, 3 + terms + t].any()]
        self._cast: dict[np.dtype, tuple[np.ndarray, np.ndarray]] = {}
        wave_bounds = waveform_map(c, terms).bounds
        self.bound_straight = _bound(self.straight, terms, wave_bounds)
        self.bound_steering = _bound(self.per_steering, terms, wave_bounds)

    def matrix(self, amplitude: float, steering: float) -> np.ndarray:
        """``a (straight + s per_steering)`` for scalar amplitude and steering."""
        if steering == 0.0:
            return amplitude * self.straight
        return amplitude * (self.straight + steering * self.per_steering)

    def blocks(self, amplitude: float, steering: float) -> np.ndarray:
        """The per-leg blocks of :meth:`matrix`."""
        if steering == 0.0:
            return amplitude * self.straight_blocks
        return amplitude * (self.straight_blocks + steering * self.steering_blocks)

    def cast_blocks(self, dtype: np.dtype) -> tuple[np.ndarray, np.ndarray]:
        """``(straight_blocks, steering_blocks)`` in ``dtype`` (cached)."""
        if dtype not in self._cast:
            self._cast[dtype] = (self.straight_blocks.astype(dtype), self.steering_blocks.astype(dtype))
        return self._cast[dtype]

    @staticmethod
    def per_leg(matrix: np.ndarray) -> np.ndarray:
        """A command matrix's per-leg blocks ``(leg, slot, channel)``, contiguous: commands are per
        leg (the matrix is block-diagonal in the legs), ``command[leg, j] = sum over channels of
        blocks[leg, j, channel] x table[channel, leg]``: one ``(J, C) @ (C, N)`` product per leg."""
        legs = np.arange(N_LEGS)
        blocks = matrix.reshape(-1, N_LEGS, N_LEGS, matrix.shape[1] // N_LEGS)[:, legs, legs, :]
        return np.ascontiguousarray(blocks.transpose(1, 2, 0))

    def may_clip(self, amplitude, steering) -> bool:
        """Whether some command could leave [-1, 1] (conservative: False guarantees it cannot)."""
        a = amplitude if isinstance(amplitude, float) else float(np.max(amplitude))
        s = abs(steering) if isinstance(steering, float) else float(np.max(np.abs(steering)))
        return a * (self.bound_straight + s * self.bound_steering) > 1.0 - _ROUNDING_MARGIN


def _channels_per_slot(used: np.ndarray) -> list[list[int]]:
    """For each slot j of ``used`` ``(leg, slot, channel)``, the channels used by some leg."""
    return [np.flatnonzero(used[:, j, :].any(axis=0)).tolist() for j in range(used.shape[1])]


def _bound(k: np.ndarray, terms: int, wave_bounds: np.ndarray) -> float:
    """Largest ``|table^T @ k|`` over every possible table, per unit input (rigorous, tight).

    A term's wave ``S`` in ``[-m, m]`` (``m`` its entry of ``wave_bounds``: 1 for a sine, a
    little more for a warped wave's series) and its rectified copy ``max(S, 0)`` contribute
    ``k_w S + k_r max(S, 0)``, at most ``m max(|k_w|, |k_w + k_r|)``; the bump at most
    ``sqrt(2) |k_bump|``; the state channels (cos and sin, read by a lagged steering sweep) at most
    ``|k_cos| + |k_sin|``.
    """
    rows = k.reshape(n_channels(terms), N_LEGS, -1)
    state, waves, bump, rect = rows[:2], rows[2: 2 + terms], rows[2 + terms], rows[3 + terms:]
    per_term = (np.maximum(np.abs(waves), np.abs(waves + rect)) * wave_bounds[:, None, None]).sum(axis=0)
    return float((per_term + _BUMP_MAX * np.abs(bump) + np.abs(state).sum(axis=0)).sum(axis=0).max())


@lru_cache(maxsize=64)
def waveform_map(config: SpinalCPGConfig, terms: int) -> WaveformMap:
    """The (cached) :class:`WaveformMap` of a config."""
    return WaveformMap(config, terms)


@lru_cache(maxsize=64)
def command_map(config: SpinalCPGConfig, joints_per_leg: int, tendons: bool) -> CommandMap:
    """The (cached) :class:`CommandMap` of a config."""
    return CommandMap(config, joints_per_leg, tendons)
