"""Evaluating the pattern: the waveform table of N robots, refilled in place each step.

:mod:`spinalcpg.cpg.patterns` says *what* the commands are (a linear map ``K`` of a
few per-leg waveforms); this module computes them fast for any batch size. The
table has shape ``(channels, 4 legs, N robots)``, robots last, so every
elementwise pass runs over contiguous memory (channel list in
:mod:`spinalcpg.cpg.patterns`). A step is

1. ``readout = step_matrix @ state``: the oscillator step (and, for small
   batches, the linear read-out of the waves) as one matrix product;
2. :meth:`WaveformTable.fill`: normalise each leg's phasor, derive the waves
   (with a duty-factor warp: their series in the phase's harmonics, as one
   matrix product with the powers of the phasor; no arctan2, no sine),
   the abduction bump and the rectified waves, all in place;
3. :func:`commands`: the commands, ``table^T @ K``.

Two strategies give the same numbers (to rounding). Below
:data:`ELEMENTWISE_MIN_BATCH` robots numpy's per-call overhead dominates, so the
read-out is folded into the step's matrix product and ``K`` is applied as one
dense product. From that batch size on, per-element work dominates: the
read-out is evaluated per channel, ``K`` (which is block-diagonal in the legs and
mostly zeros) is applied per leg (:meth:`~spinalcpg.cpg.patterns.CommandMap.per_leg`: one small
product per leg in float32, term by term in float64),
the norm uses ``sqrt(x^2 + y^2)`` (vectorised) rather than ``np.hypot``
(libm, about 10x slower per element), and ``np.clip`` clips and rectifies (``np.minimum`` and
``np.maximum`` are 2 to 6x slower per element on large float32 arrays). Such batches may run in float32.
"""

from __future__ import annotations

import numpy as np

from spinalcpg.conventions import N_LEGS, TWO_PI
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.patterns import (
    COS,
    SIN,
    WARP_HARMONICS,
    CommandMap,
    WaveformMap,
    command_map,
    n_channels,
    shifted_terms,
    waveform_map,
)

#: Batches at least this large use the elementwise strategy (see the module docstring).
ELEMENTWISE_MIN_BATCH = 32
#: Precisions a table may have.
DTYPES = (np.float64, np.float32)


def check_dtype(dtype) -> np.dtype:
    """``dtype`` as a numpy dtype if it is one of :data:`DTYPES`; ValueError naming it otherwise."""
    try:
        found = np.dtype(dtype)
    except TypeError:
        found = None
    if found not in [np.dtype(d) for d in DTYPES]:
        raise ValueError(f"dtype must be float64 or float32, got {dtype!r}")
    return found


class WaveformTable:
    """The waveform table of ``N`` robots, with the scratch space to refill it in place.

    Args:
        wmap: the config's :class:`~spinalcpg.cpg.patterns.WaveformMap`.
        n_robots: N.
        dtype: ``np.float64`` (default) or ``np.float32``.
        rectified: the terms whose rectified channel ``max(S_t, 0)`` is filled (the
            others are left at 0: no command map of this config reads them); all when None.

    Attributes:
        values: ``(n_channels, 4, N)``, the table (channel 0, 1: the oscillator state).
        state: ``(8, N)`` view of channels 0 and 1: ``[cos phase x 4; sin phase x 4]``.
        readout: where a step writes ``step_readout(M) @ state`` before :meth:`fill`.
        elementwise: which strategy this table uses (True from
            :data:`ELEMENTWISE_MIN_BATCH` robots).
    """

    def __init__(self, wmap: WaveformMap, n_robots: int, dtype=np.float64,
                 rectified: list[int] | None = None) -> None:
        terms, n = wmap.terms, n_robots
        self.wmap = wmap
        self.dtype = check_dtype(dtype)
        self._rectified = rectified
        self.elementwise = n >= ELEMENTWISE_MIN_BATCH
        self.values = np.zeros((n_channels(terms), N_LEGS, n), self.dtype)
        self.state = self.values[:2].reshape(2 * N_LEGS, n)
        n_read = 2 if self.elementwise else 2 + len(wmap.rows)
        self.readout = np.empty((n_read * N_LEGS, n), self.dtype)
        self.flat = self.values.reshape(-1, n).T
        q = self.readout.reshape(-1, N_LEGS, n)
        v = self.values
        # views, made once: a step is then a few ufunc calls on preallocated memory
        self._q_cos, self._q_sin = q[COS], q[SIN]
        self._norm = np.empty((N_LEGS, n), self.dtype)
        self._scratch = np.empty((N_LEGS, n), self.dtype)
        self._cos, self._sin = v[COS], v[SIN]
        self._waves, self._bump = v[2: 2 + terms], v[2 + terms]
        rectified = list(range(terms)) if rectified is None else sorted(rectified)
        if rectified == list(range(terms)):
            self._rectify = [(self._waves, v[3 + terms:])]  # all of them: one call
        else:
            self._rectify = [(v[2 + t], v[3 + terms + t]) for t in rectified]
        n_rows = len(wmap.rows)
        self._q_normalised, self._normalised = (q, v[: 2 + n_rows]) if not self.elementwise else (q, v[:2])
        if wmap.warped:
            # the powers [1, c, .., c^K, s, s c, .., s c^(K-1)] of each leg's phasor (c, s)
            k = WARP_HARMONICS
            powers = self._powers = np.ones((2 * k + 1, N_LEGS, n), self.dtype)
            self._weights = wmap.weights.astype(self.dtype)
            self._doubling, done = [], 1  # c^(done + 1 .. 2 done) = c^(1 .. done) x c^done
            while done < k:
                more = min(done, k - done)
                self._doubling.append((powers[1: 1 + more], powers[done], powers[done + 1: done + 1 + more]))
                done += more
            self._times_sin = (powers[:k], powers[k + 1:])
            self._flat_powers, self._flat_waves = powers.reshape(2 * k + 1, -1), self._waves.reshape(terms, -1)
        # python floats: they keep a float32 table in float32 (numpy scalars would promote it)
        self._rows = [(t, (float(a), float(b))) for t, (a, b) in zip(self._waves[:n_rows], wmap.rows, strict=True)]

    def __reduce__(self):
        """Copies and pickles rebuild the views into :attr:`values`; only the values travel."""
        n = self.values.shape[-1]
        return _restored_table, (self.wmap, n, self.dtype, self._rectified, self.values.copy())

    def step_readout(self, step: np.ndarray) -> np.ndarray:
        """The matrix a step applies to :attr:`state`, from the oscillators' ``(8, 8)`` real step."""
        matrix = step if self.elementwise else self.wmap.readout @ step
        return matrix.astype(self.dtype)

    def fill(self) -> None:
        """Normalise the state in :attr:`readout` per leg and derive every channel from it."""
        if self.elementwise:
            norm = np.multiply(self._q_cos, self._q_cos, out=self._norm)
            norm += np.multiply(self._q_sin, self._q_sin, out=self._scratch)
            np.sqrt(norm, out=norm)
        else:
            norm = np.hypot(self._q_cos, self._q_sin, out=self._norm)
        np.divide(self._q_normalised, norm, out=self._normalised)
        if self.elementwise:
            for target, (a, b) in self._rows:  # each read-out channel: a cos + b sin
                np.multiply(self._sin, b, out=target)
                if a != 0.0:
                    target += np.multiply(self._cos, a, out=self._scratch)
        if self.wmap.warped:
            self._warped_waves()
        # cos <= 1 exactly after the division (the norm is >= |cos| as rounded), so no NaN
        np.sqrt(np.subtract(1.0, self._cos, out=self._bump), out=self._bump)
        for wave, rect in self._rectify:
            if self.elementwise:  # the same numbers; np.maximum is 2x slower on large arrays (float32)
                np.clip(wave, 0.0, np.inf, out=rect)
            else:  # np.clip's call overhead is 2x np.maximum's
                np.maximum(wave, 0.0, out=rect)

    def _warped_waves(self) -> None:
        """The warped waves: :attr:`WaveformMap.weights` times the powers of the normalised phasor."""
        np.copyto(self._powers[1], self._cos)
        for low, top, out in self._doubling:  # (np.multiply.accumulate is slower)
            np.multiply(low, top, out=out)
        np.multiply(self._times_sin[0], self._sin, out=self._times_sin[1])
        np.dot(self._weights, self._flat_powers, out=self._flat_waves)

    def set_phasors(self, z: np.ndarray) -> None:
        """Write ``(N, 4)`` unit phasors into the state channels."""
        self.values[COS] = z.real.T
        self.values[SIN] = z.imag.T

    def phases(self) -> np.ndarray:
        """The state as ``(N, 4)`` phases (rad, [0, 2 pi)), float64."""
        return np.mod(np.arctan2(self.values[SIN], self.values[COS], dtype=float).T, TWO_PI)

    def rotate(self, shift: np.ndarray) -> None:
        """Advance each leg's phase by ``shift`` (rad, ``(4,)`` for every robot or ``(N, 4)``), in place."""
        shift = shift.T if shift.ndim == 2 else shift[:, None]
        c, s = np.cos(shift), np.sin(shift)
        cos, sin = self.values[COS], self.values[SIN]
        rotated_cos = cos * c - sin * s
        sin *= c
        sin += cos * s
        cos[...] = rotated_cos

    def phasors(self) -> np.ndarray:
        """The state as ``(N, 4)`` complex phasors (a copy)."""
        return (self.values[COS].astype(float) + 1j * self.values[SIN]).T


def _restored_table(wmap: WaveformMap, n_robots: int, dtype, rectified, values: np.ndarray) -> WaveformTable:
    table = WaveformTable(wmap, n_robots, dtype, rectified)
    table.values[...] = values
    return table


class PreparedCommands:
    """``K = a (straight + s per_steering)`` for one scalar amplitude and steering, in a
    table's precision and in the form its strategy applies (see :func:`commands`)."""

    def __init__(self, cmap: CommandMap, amplitude: float, steering: float, table: WaveformTable) -> None:
        if table.elementwise:
            self.blocks = cmap.blocks(amplitude, steering).astype(table.dtype, copy=False)
            self.slot_channels = cmap.slot_channels[steering != 0.0]
        else:
            self.matrix = cmap.matrix(amplitude, steering).astype(table.dtype, copy=False)
        self.may_clip = cmap.may_clip(amplitude, steering)


def commands(table: WaveformTable, cmap: CommandMap, amplitude, steering,
             prepared: PreparedCommands | None = None) -> np.ndarray:
    """Commands ``(N, 4 J)`` in [-1, 1] from a filled waveform table.

    Args:
        table: the filled :class:`WaveformTable`.
        cmap: the config's :class:`~spinalcpg.cpg.patterns.CommandMap`.
        amplitude: ``a`` >= 0, a float or ``(N,)``.
        steering: in [-1, 1], a float or ``(N,)``.
        prepared: ``PreparedCommands(cmap, amplitude, steering, table)`` if at hand
            (scalar inputs only; a CPG keeps it while the inputs stay the same).

    Large tables return a Fortran-ordered array (a transposed view of ``(4 J, N)``).
    """
    scalar = isinstance(amplitude, float) and isinstance(steering, float)
    if scalar:
        if prepared is None:
            prepared = PreparedCommands(cmap, amplitude, steering, table)
        if table.elementwise:
            out = _apply_per_leg(table, prepared.slot_channels, prepared.blocks)
        else:
            out = np.dot(table.flat, prepared.matrix)
        may_clip = prepared.may_clip
    else:
        steered = not (isinstance(steering, float) and steering == 0.0)
        if table.elementwise:
            dtype = table.dtype
            straight, per_steering = cmap.cast_blocks(dtype)
            out = _apply_per_leg(table, cmap.slot_channels[False], straight)
            if steered:
                steer = np.reshape(np.asarray(steering, dtype), (-1, 1))
                out += steer * _apply_per_leg(table, cmap.slot_channels[True], per_steering)
            out *= np.reshape(np.asarray(amplitude, dtype), (-1, 1))
        else:
            out = table.flat @ cmap.straight
            if steered:
                out += np.reshape(steering, (-1, 1)) * (table.flat @ cmap.per_steering)
            out *= np.reshape(amplitude, (-1, 1))
            out = out.astype(table.dtype, copy=False)  # the maps are float64
        may_clip = cmap.may_clip(amplitude, steering)
    if may_clip:
        if table.elementwise:  # one pass, vectorised: 6x faster here than np.minimum + np.maximum
            np.clip(out, -1.0, 1.0, out=out)
        else:  # small: half np.clip's call overhead
            np.minimum(out, 1.0, out=out)
            np.maximum(out, -1.0, out=out)
    return out


def _apply_per_leg(table: WaveformTable, slot_channels: list[list[int]], blocks: np.ndarray) -> np.ndarray:
    """``(N, 4 J)`` (a transposed ``(4, J, N)`` array) from per-leg blocks ``(leg, J, channel)``.

    In float32, one ``(J, C) @ (C, N)`` product per leg over the table's ``(channel, leg, N)``
    values (3x faster than the loop for 4096 robots); in float64, where that product is bound by
    memory (1.5x slower than the loop), a multiply-add per slot and used channel (``slot_channels``).
    """
    values, n = table.values, table.values.shape[-1]
    if table.dtype == np.float32:
        return np.matmul(blocks, values.transpose(1, 0, 2)).reshape(-1, n).T
    out = np.empty((N_LEGS, len(slot_channels), n), table.dtype)
    scratch = table._scratch
    for j, channels in enumerate(slot_channels):
        target = out[:, j]
        if not channels:
            target[...] = 0.0
            continue
        first, *rest = channels
        np.multiply(values[first], blocks[:, j, first, None], out=target)
        for ch in rest:
            target += np.multiply(values[ch], blocks[:, j, ch, None], out=scratch)
    return out.reshape(-1, n).T


def waveform_table(z: np.ndarray, wmap: WaveformMap) -> WaveformTable:
    """The filled waveform table of ``(N, 4)`` unit phasors."""
    table = WaveformTable(wmap, len(z))
    table.set_phasors(z)
    np.dot(table.step_readout(np.eye(2 * N_LEGS)), table.state, out=table.readout)
    table.fill()
    return table


def joint_pattern(
    z: np.ndarray,
    config: SpinalCPGConfig,
    amplitude: np.ndarray | float,
    steering: np.ndarray | float,
    joints_per_leg: int,
) -> np.ndarray:
    """Per-joint commands ``(N, 4 x joints_per_leg)``, leg-major, per leg
    :func:`spinalcpg.conventions.joint_names`: [hip, knee], [abd, hip, knee] or [abd, hip, knee, ankle].

    Args:
        z: ``(N, 4)`` oscillator phasors ``exp(i phase)``.
        config: the CPG parameters.
        amplitude: amplitude pipeline value ``a`` (>= 0), a float or ``(N,)``.
        steering: steering in [-1, 1] (+ turns right), a float or ``(N,)``.
        joints_per_leg: 2 (hip, knee), 3 (abd, hip, knee) or 4 (with ankle).
    """
    table = waveform_table(z, waveform_map(config, shifted_terms(joints_per_leg)))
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
