"""From oscillator phases to joint commands: the CPG's pattern formation layer.

Pure functions, batched over robots. With the default config (duty factor 0.5,
powers and multipliers 1, no steering) the formulas are exactly the
specification's, with ``a`` the amplitude pipeline's value:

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

Every command is clipped to [-1, 1].

**How it is computed.** Every command is a linear combination of per-leg
waveforms, kept in a *waveform table* of shape ``(channels, 4 legs, N robots)``
(robots last, so each elementwise pass runs over one contiguous block):

=========== =====================================================================
channel     waveform (``psi``: the duty-factor-warped phase)
=========== =====================================================================
0, 1        ``cos(phase)``, ``sin(phase)``: the oscillator state itself
2 .. 1+T    ``S_t = sin(psi + lead_t)``, terms t = hip (lead 0), knee, ankle
2+T         ``sqrt(1 - cos(phase)) = sqrt(2) sin(phase / 2)``, the abduction bump
3+T .. 2+2T ``max(S_t, 0)``, which carries the sign-dependent gains
=========== =====================================================================

(``T`` = joints per leg - 1.) Commands are ``table^T @ K`` with ``K`` derived once
per config (:class:`CommandMap`). Without a duty-factor warp the ``S_t`` are
linear in ``(cos, sin)``, so the oscillator step and their read-out are one
matrix product (:class:`WaveformMap`), and a step of any batch size is a
handful of numpy calls on preallocated memory (:class:`WaveformTable`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spinalcpg.config import SpinalCPGConfig
from spinalcpg.conventions import LEG_FORE_AFT, LEG_SIDE, N_LEGS, TWO_PI

_HALF_PI = 0.5 * np.pi
#: Tendon channels [yaw, lift, extend] are the joint terms [abd, knee, hip].
TENDON_FROM_JOINT = (0, 2, 1)
#: Channels of the waveform table holding the oscillator state.
COS, SIN = 0, 1
#: Largest value of the bump channel, sqrt(1 - cos(phase)) (the other channels: 1).
_BUMP_MAX = np.sqrt(2.0)
#: Batches at least this large normalise with sqrt(x^2 + y^2) (vectorised) instead of
#: np.hypot (libm, about 10x slower per element, but one call instead of four).
_VECTOR_NORM_MIN_BATCH = 32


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


def warp_phase(phases: np.ndarray, duty_factor: float) -> np.ndarray:
    """Warp phases (rad) so the stance half (sin rising) lasts ``duty_factor`` of the cycle.

    Returns ``psi`` in [-pi, pi); the stance is ``psi`` in [-pi/2, pi/2], centred on
    :func:`stance_centre`. With ``duty_factor == 0.5`` this is the phase itself, wrapped.
    """
    centre = stance_centre(duty_factor)
    centred = np.mod(np.asarray(phases, dtype=float) - centre + np.pi, TWO_PI) - np.pi
    return warp_centred(centred, duty_factor)


class WaveformMap:
    """How a config turns oscillator phasors into the waveform table.

    Attributes:
        terms: T, the phase-shifted terms (hip, knee(, ankle)).
        leads: ``(T,)`` their phase leads over the hip (rad): 0, knee_offset(, ankle_offset).
        duty_factor: the config's; ``warped`` is True unless it is 0.5.
        readout: ``(Q x 4, 8)``: from ``[cos(phase) x 4, sin(phase) x 4]`` to the
            table's first ``Q`` channels (un-normalised when applied to an
            un-normalised state). Unwarped: cos, sin and the ``S_t`` (Q = 2 + T);
            warped: cos, sin, and cos, sin of the phase from the stance centre (Q = 4).
    """

    def __init__(self, c: SpinalCPGConfig, terms: int) -> None:
        self.terms = terms
        self.leads = np.array([0.0, c.knee_offset, c.ankle_offset][:terms])
        self.duty_factor = c.duty_factor
        self.warped = c.duty_factor != 0.5
        eye = np.eye(N_LEGS)
        if self.warped:
            cc, sc = np.cos(stance_centre(c.duty_factor)), np.sin(stance_centre(c.duty_factor))
            rows = [(1.0, 0.0), (0.0, 1.0), (cc, sc), (-sc, cc)]  # (coefficient of cos, of sin)
        else:
            rows = [(1.0, 0.0), (0.0, 1.0)] + [(np.sin(lead), np.cos(lead)) for lead in self.leads]
        self.readout = np.block([[a * eye, b * eye] for a, b in rows])


class CommandMap:
    """The linear map ``K`` from the waveform table to commands, and the clip bound.

    ``commands = table.reshape(channels x 4, N)^T @ (a (straight + s per_steering))``
    for amplitude ``a`` and steering ``s``; ``straight`` and ``per_steering`` are
    ``(channels x 4, 4 J)``. ``bound_straight`` / ``bound_steering`` bound the
    largest ``|command|`` per unit ``a`` and per unit ``a |s|`` (:func:`_bound`): when
    ``a (bound_straight + |s| bound_steering) <= 1`` no command can leave [-1, 1].
    """

    def __init__(self, c: SpinalCPGConfig, joints_per_leg: int, tendons: bool) -> None:
        terms = joints_per_leg - 1
        n_rows = n_channels(terms) * N_LEGS
        n_out = N_LEGS * joints_per_leg
        self.straight = np.zeros((n_rows, n_out))
        self.per_steering = np.zeros((n_rows, n_out))
        order = TENDON_FROM_JOINT if tendons else tuple(range(joints_per_leg))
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
            self.straight[bump_row + leg, col[0]] = c.abd_amplitude / _BUMP_MAX  # bump: sqrt(2) sin(phase / 2)
            self.per_steering[hip_row, col[0]] = c.steering_abd_gain * LEG_SIDE[leg] * LEG_FORE_AFT[leg]
            for t, (term, amp, positive, negative) in enumerate(shaped):
                wave = (2 + t) * N_LEGS + leg
                rect = (3 + terms + t) * N_LEGS + leg
                # gain g+ where S > 0, g- where S < 0:  g- S + (g+ - g-) max(S, 0)
                self.straight[wave, col[term]] = amp * negative
                self.straight[rect, col[term]] = amp * (positive - negative)
            stride = c.steering_stride_gain * LEG_SIDE[leg]
            for row in (hip_row, (3 + terms) * N_LEGS + leg):
                self.per_steering[row, col[1]] = stride * self.straight[row, col[1]]
        self.bound_straight = _bound(self.straight, terms)
        self.bound_steering = _bound(self.per_steering, terms)

    def matrix(self, amplitude: float, steering: float) -> np.ndarray:
        """``a (straight + s per_steering)`` for scalar amplitude and steering."""
        if steering == 0.0:
            return amplitude * self.straight
        return amplitude * (self.straight + steering * self.per_steering)

    def may_clip(self, amplitude, steering) -> bool:
        """Whether some command could leave [-1, 1] (conservative: False guarantees it cannot)."""
        a = amplitude if isinstance(amplitude, float) else float(np.max(amplitude))
        s = abs(steering) if isinstance(steering, float) else float(np.max(np.abs(steering)))
        return a * (self.bound_straight + s * self.bound_steering) > 1.0


def _bound(k: np.ndarray, terms: int) -> float:
    """Largest ``|table^T @ k|`` over every possible table, per unit input (rigorous, tight).

    A term's wave ``S`` in [-1, 1] and its rectified copy ``max(S, 0)`` contribute
    ``k_w S + k_r max(S, 0)``, at most ``max(|k_w|, |k_w + k_r|)``; the bump at most
    ``sqrt(2) |k_bump|``; the state channels have no weight.
    """
    rows = k.reshape(n_channels(terms), N_LEGS, -1)
    waves, bump, rect = rows[2: 2 + terms], rows[2 + terms], rows[3 + terms:]
    per_term = np.maximum(np.abs(waves), np.abs(waves + rect)).sum(axis=0)
    return float((per_term + _BUMP_MAX * np.abs(bump)).sum(axis=0).max())


@lru_cache(maxsize=64)
def waveform_map(config: SpinalCPGConfig, terms: int) -> WaveformMap:
    """The (cached) :class:`WaveformMap` of a config."""
    return WaveformMap(config, terms)


@lru_cache(maxsize=64)
def command_map(config: SpinalCPGConfig, joints_per_leg: int, tendons: bool) -> CommandMap:
    """The (cached) :class:`CommandMap` of a config."""
    return CommandMap(config, joints_per_leg, tendons)


class WaveformTable:
    """The waveform table of ``N`` robots, with the scratch space to refill it in place.

    Attributes:
        values: ``(n_channels, 4, N)``, the table (channel 0, 1: the oscillator state).
        state: ``(8, N)`` view of channels 0 and 1: ``[cos phase x 4; sin phase x 4]``.
        readout: ``(Q x 4, N)``: where a step writes ``readout_matrix @ state`` (the
            un-normalised new state and its linear read-out, see :class:`WaveformMap`)
            before :meth:`fill`.
        flat: ``(N, n_channels x 4)`` view of ``values``, the left operand of the commands.
    """

    def __init__(self, wmap: WaveformMap, n_robots: int) -> None:
        terms, n = wmap.terms, n_robots
        self.wmap = wmap
        self.values = np.empty((n_channels(terms), N_LEGS, n))
        self.state = self.values[:2].reshape(2 * N_LEGS, n)
        self.readout = np.empty((len(wmap.readout), n))
        self.flat = self.values.reshape(-1, n).T
        q = self.readout.reshape(-1, N_LEGS, n)
        v = self.values
        # views, made once: a step is then a few ufunc calls on preallocated memory
        self._q_cos, self._q_sin = q[COS], q[SIN]
        self._q_normalised, self._normalised = (q[:2], v[:2]) if wmap.warped else (q, v[: 2 + terms])
        self._q_centred = (q[3], q[2])
        self._cos, self._sin = v[COS], v[SIN]
        self._waves, self._bump, self._rect = v[2: 2 + terms], v[2 + terms], v[3 + terms:]
        self._norm = np.empty((N_LEGS, n))
        self._scratch = np.empty((N_LEGS, n))
        self._leads = wmap.leads[:, None, None]
        self._vector_norm = n >= _VECTOR_NORM_MIN_BATCH

    def fill(self) -> None:
        """Normalise the state in :attr:`readout` per leg and derive every channel from it."""
        if self._vector_norm:
            norm = np.multiply(self._q_cos, self._q_cos, out=self._norm)
            norm += np.multiply(self._q_sin, self._q_sin, out=self._scratch)
            np.sqrt(norm, out=norm)
        else:
            norm = np.hypot(self._q_cos, self._q_sin, out=self._norm)
        np.divide(self._q_normalised, norm, out=self._normalised)
        if self.wmap.warped:
            centred = np.arctan2(*self._q_centred, out=self._scratch)  # scale-free: no need to normalise
            psi = warp_centred(centred, self.wmap.duty_factor, out=self._norm)
            np.sin(np.add(psi, self._leads, out=self._waves), out=self._waves)
        # cos <= 1 exactly after the division (the norm is >= |cos| as rounded), so no NaN
        np.sqrt(np.subtract(1.0, self._cos, out=self._bump), out=self._bump)
        np.maximum(self._waves, 0.0, out=self._rect)


def commands(table: WaveformTable, cmap: CommandMap, amplitude, steering,
             matrix: np.ndarray | None = None) -> np.ndarray:
    """Commands ``(N, 4 J)`` in [-1, 1] from a filled waveform table.

    Args:
        table: the filled :class:`WaveformTable`.
        cmap: the config's :class:`CommandMap`.
        amplitude: ``a`` >= 0, a float or ``(N,)``.
        steering: in [-1, 1], a float or ``(N,)``.
        matrix: ``cmap.matrix(amplitude, steering)`` if already at hand (scalar inputs only).
    """
    flat = table.flat
    if isinstance(amplitude, float) and isinstance(steering, float):
        out = np.dot(flat, cmap.matrix(amplitude, steering) if matrix is None else matrix)
    else:
        out = flat @ cmap.straight
        if not (isinstance(steering, float) and steering == 0.0):
            out += np.reshape(steering, (-1, 1)) * (flat @ cmap.per_steering)
        out *= np.reshape(amplitude, (-1, 1))
    if cmap.may_clip(amplitude, steering):
        np.minimum(out, 1.0, out=out)
        np.maximum(out, -1.0, out=out)
    return out


def waveform_table(z: np.ndarray, wmap: WaveformMap) -> WaveformTable:
    """The filled waveform table of ``(N, 4)`` unit phasors."""
    table = WaveformTable(wmap, len(z))
    np.dot(wmap.readout, np.concatenate((z.real.T, z.imag.T)), out=table.readout)
    table.fill()
    return table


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
        amplitude: amplitude pipeline value ``a`` (>= 0), a float or ``(N,)``.
        steering: steering in [-1, 1] (+ turns right), a float or ``(N,)``.
        joints_per_leg: 3 (abd, hip, knee) or 4 (with ankle).
    """
    table = waveform_table(z, waveform_map(config, joints_per_leg - 1))
    return commands(table, command_map(config, joints_per_leg, False), amplitude, steering)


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
    table = waveform_table(z, waveform_map(config, 2))
    return commands(table, command_map(config, 3, True), amplitude, steering)
