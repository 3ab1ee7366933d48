"""Evaluating the pattern: the waveforms of N robots, refilled in place each step.

:mod:`spinalcpg.cpg.patterns` says *what* the commands are (a linear map ``K`` of a
few per-leg waveforms); this module computes them fast for any batch size, with one
of two strategies that give the same numbers (to rounding):

**Small batches** (fewer than :data:`ELEMENTWISE_MIN_BATCH` robots: one robot in a
rollout), where numpy's per-call overhead is what costs, :class:`PhasorTable` keeps each
leg's phasor ``z = exp(i phase)`` as a complex number and a step is

1. ``z <- z @ M``, then ``z / |z|``: the oscillator step (:func:`~spinalcpg.cpg.oscillators.step_matrix`);
2. the powers ``z^2 .. z^H`` (one product each): ``cos(h phase)`` and ``sin(h phase)`` are their
   real and imaginary parts, so every wave, warped by the duty factor or not, is linear in
   them (its Fourier series, :attr:`~spinalcpg.cpg.patterns.WaveformMap.series`; no arctan2,
   no sine);
3. one product for the waves that are rectified, ``max(S_t, 0)``, and for ``1 - cos(phase)``,
   one ``max(., 0)`` and one square root (the abduction bump);
4. the commands: one product of the features with ``K`` folded onto them (:meth:`PhasorTable.fold`).

Each call runs on small contiguous arrays of one precision with preallocated outputs (a
Python float operand costs a ufunc half a microsecond more than an array).

**Large batches** (from :data:`ELEMENTWISE_MIN_BATCH` robots on), where per-element work
dominates, :class:`WaveformTable` keeps the table of shape ``(channels, 4 legs, N
robots)`` (channel list in :mod:`spinalcpg.cpg.patterns`), robots last, so that every
elementwise pass runs over contiguous memory: ``readout = step @ state`` (the oscillator
step), then :meth:`WaveformTable.fill` normalises each leg's phasor, evaluates each
read-out channel, the warped waves (their series in the powers of ``(cos, sin)``, one
matrix product), the bump and the rectified waves, all in place; ``K`` (which is
block-diagonal in the legs and mostly zeros) is applied per leg
(:meth:`~spinalcpg.cpg.patterns.CommandMap.per_leg`: one small product per leg in float32,
term by term in float64); the norm uses ``sqrt(x^2 + y^2)`` (vectorised) rather than
``np.hypot`` (libm, about 10x slower per element), and ``np.clip`` clips and rectifies
(``np.minimum`` and ``np.maximum`` are 2 to 6x slower per element on large float32
arrays). Such batches may run in float32.

:func:`make_table` picks the strategy; both have the same interface (``advance``,
``fill``, ``set_phasors``, ``phasors``, ``phases``, ``rotate``, ``operator``), which is all
:mod:`spinalcpg.cpg.network` uses.
"""

from __future__ import annotations

import numpy as np

from spinalcpg.conventions import N_LEGS, TWO_PI
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.oscillators import real_step_matrix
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
#: The complex type of each precision (a :class:`PhasorTable`'s phasors).
_COMPLEX = {np.dtype(np.float64): np.dtype(np.complex128), np.dtype(np.float32): np.dtype(np.complex64)}


def check_dtype(dtype) -> np.dtype:
    """``dtype`` as a numpy dtype if it is one of :data:`DTYPES`; ValueError naming it otherwise."""
    try:
        found = np.dtype(dtype)
    except TypeError:
        found = None
    if found not in [np.dtype(d) for d in DTYPES]:
        raise ValueError(f"dtype must be float64 or float32, got {dtype!r}")
    return found


def make_table(wmap: WaveformMap, n_robots: int, dtype=np.float64, rectified: list[int] | None = None):
    """The table of ``n_robots`` robots: a :class:`PhasorTable` below :data:`ELEMENTWISE_MIN_BATCH`
    robots, a :class:`WaveformTable` from there on (arguments as theirs); its phasors are all 1."""
    table_class = WaveformTable if n_robots >= ELEMENTWISE_MIN_BATCH else PhasorTable
    return table_class(wmap, n_robots, dtype, rectified)


class PhasorTable:
    """Small batches: each leg's phasor as a complex number, and the features the commands are linear in.

    Args:
        wmap: the config's :class:`~spinalcpg.cpg.patterns.WaveformMap`.
        n_robots: N.
        dtype: ``np.float64`` (default) or ``np.float32``.
        rectified: the terms whose rectified wave ``max(S_t, 0)`` some command map of this config
            reads (the others are not computed); all when None.

    Attributes:
        features: ``(N, P)``, per robot: the powers ``z^0 .. z^H`` of the four legs' phasors
            (``H + 1`` blocks of four complex numbers, stored as (real, imaginary) pairs; ``H`` =
            :data:`~spinalcpg.cpg.patterns.WARP_HARMONICS` warped, 1 not), then ``max(S_t, 0)`` for
            each rectified term (four legs each), then the bump ``sqrt(1 - cos(phase))`` (four legs).
        flat: the same array (what a folded command matrix multiplies).
        z: ``(N, 4)`` view of the phasors (the oscillator state, ``z^1``).
        elementwise: False (this is the small-batch strategy).
    """

    elementwise = False

    def __init__(self, wmap: WaveformMap, n_robots: int, dtype=np.float64,
                 rectified: list[int] | None = None) -> None:
        n, terms = n_robots, wmap.terms
        self.wmap = wmap
        self.dtype = check_dtype(dtype)
        self.rectified = list(range(terms)) if rectified is None else sorted(rectified)
        self.harmonics = harmonics = wmap.series.shape[1] // 2
        n_powers = 2 * N_LEGS * (harmonics + 1)  # floats
        n_nonlinear = N_LEGS * (len(self.rectified) + 1)
        self.features = self.flat = np.zeros((n, n_powers + n_nonlinear), self.dtype)
        powers = self.features[:, :n_powers].view(_COMPLEX[self.dtype]).reshape(n, harmonics + 1, N_LEGS)
        powers[:, :2] = 1.0  # z^0 (never written again) and the phasors, until set
        self.z = powers[:, 1]
        self._powers_flat = self.features[:, :n_powers]
        self._nonlinear = self.features[:, n_powers:]
        self._bump = self.features[:, n_powers + N_LEGS * len(self.rectified):]
        # z^h = z^(h - 1) z, one product each (cheaper than a broadcast doubling or np.power here)
        self._products = [(powers[:, h - 1], powers[:, h]) for h in range(2, harmonics + 1)]
        self._next = np.empty((n, N_LEGS), self.z.dtype)
        # |z| copied into a complex array (imaginary part 0): complex / complex is cheaper than complex /
        # float, and exact here (Smith's division by c + 0i gives a / c and b / c)
        self._norm = np.empty((n, N_LEGS), self.dtype)
        self._complex_norm = np.zeros((n, N_LEGS), self.z.dtype)
        self._complex_norm_real = self._complex_norm.real
        self._zero = np.zeros_like(self._nonlinear)
        # rectified waves and 1 - cos(phase) from the powers: one product
        weights = np.zeros((n_powers, n_nonlinear))
        for i, t in enumerate(self.rectified):
            weights[:, i * N_LEGS: (i + 1) * N_LEGS] = self._wave_weights(wmap.series[t])
        one_minus_cos = np.zeros(2 * harmonics + 1)
        one_minus_cos[:2] = (1.0, -1.0)
        weights[:, -N_LEGS:] = self._wave_weights(one_minus_cos)
        self._nonlinear_weights = weights.astype(self.dtype)
        # np.dot writes only into a contiguous array: that slice is one for a single robot
        self._product = np.dot if n == 1 else np.matmul
        self._folded: dict[int, tuple[CommandMap, np.ndarray, np.ndarray]] = {}

    def _wave_weights(self, series: np.ndarray) -> np.ndarray:
        """``(powers floats, 4)``: the weights of the power features that give each leg's value of the
        Fourier series ``[a_0, a_1, b_1, ..]`` (padded with zeros to this table's harmonics)."""
        coefficients = np.zeros(2 * self.harmonics + 2)  # (re, im) weight of z^h, h = 0 .. H
        coefficients[0] = series[0]
        coefficients[2: 1 + len(series)] = series[1:]
        weights = np.zeros((self.harmonics + 1, N_LEGS, 2, N_LEGS))
        for leg in range(N_LEGS):
            weights[:, leg, :, leg] = coefficients.reshape(-1, 2)
        return weights.reshape(-1, N_LEGS)

    def __reduce__(self):
        """Copies and pickles rebuild the views into :attr:`features`; only the values travel."""
        return _restored, (PhasorTable, self.wmap, len(self.features), self.dtype, self.rectified,
                           self.features.copy())

    def _restore(self, values: np.ndarray) -> None:
        self.features[...] = values

    def operator(self, step: np.ndarray) -> np.ndarray:
        """What :meth:`advance` takes, from the oscillators' ``(4, 4)`` complex :func:`step_matrix`."""
        return step.astype(self.z.dtype)

    def advance(self, operator: np.ndarray, turn: np.ndarray | None = None) -> None:
        """One oscillator step (``z <- normalise(z @ operator)``, each robot's phasors turned by
        ``turn`` (rad, ``(N,)``) first when given), then :meth:`fill`."""
        z = self.z
        if turn is not None:
            z *= np.exp(1j * turn).astype(z.dtype)[:, None]
        np.dot(z, operator, out=self._next)
        np.abs(self._next, out=self._norm)  # (into the real view directly is slower: it is strided)
        np.copyto(self._complex_norm_real, self._norm)
        np.divide(self._next, self._complex_norm, out=z)
        self.fill()

    def fill(self) -> None:
        """Derive every feature from the (unit) phasors."""
        z = self.z
        for previous, power in self._products:
            np.multiply(previous, z, out=power)
        nonlinear = self._nonlinear
        self._product(self._powers_flat, self._nonlinear_weights, out=nonlinear)
        np.maximum(nonlinear, self._zero, out=nonlinear)  # 1 - cos >= 0 too: rounding cannot make a NaN
        np.sqrt(self._bump, out=self._bump)

    def fold(self, cmap: CommandMap) -> tuple[np.ndarray, np.ndarray]:
        """``cmap``'s ``straight`` and ``per_steering`` as ``(P, 4 J)`` maps of :attr:`features` (cached).

        A linear channel (cos, sin, a wave ``S_t``) is a combination of the powers, so its rows
        of ``K`` fold onto them; a rectified wave's and the bump's rows carry over.
        """
        cached = self._folded.get(id(cmap))
        if cached is not None and cached[0] is cmap:
            return cached[1], cached[2]
        terms = self.wmap.terms
        linear = [np.zeros(2 * self.harmonics + 1) for _ in range(2)]
        linear[COS][1], linear[SIN][2] = 1.0, 1.0
        linear.extend(self.wmap.series)
        maps = []
        for k in (cmap.straight, cmap.per_steering):
            rows = k.reshape(n_channels(terms), N_LEGS, -1)
            unread = [t for t in range(terms) if t not in self.rectified]
            if np.any(rows[3 + terms + np.array(unread, dtype=int)]):
                raise ValueError(f"the command map reads rectified waves {unread} that this table does not compute")
            folded = sum(self._wave_weights(series) @ rows[channel]
                         for channel, series in enumerate(linear))  # (powers, 4) @ (4, out)
            nonlinear = [rows[3 + terms + t] for t in self.rectified] + [rows[2 + terms]]
            maps.append(np.vstack([folded, *nonlinear]).astype(self.dtype))
        self._folded[id(cmap)] = (cmap, maps[0], maps[1])
        return maps[0], maps[1]

    def set_phasors(self, z: np.ndarray) -> None:
        """Write ``(N, 4)`` unit phasors (the features are derived at the next :meth:`fill`)."""
        self.z[...] = z

    def phases(self) -> np.ndarray:
        """The state as ``(N, 4)`` phases (rad, [0, 2 pi)), float64."""
        return np.mod(np.angle(self.z).astype(float), TWO_PI)

    def rotate(self, shift: np.ndarray) -> None:
        """Advance each leg's phase by ``shift`` (rad, ``(4,)`` for every robot or ``(N, 4)``), in place."""
        self.z *= np.exp(1j * shift).astype(self.z.dtype)

    def phasors(self) -> np.ndarray:
        """The state as ``(N, 4)`` complex phasors (a copy)."""
        return self.z.astype(complex)


class WaveformTable:
    """Large batches: the waveform table of ``N`` robots, with the scratch space to refill it in place.

    Args:
        wmap: the config's :class:`~spinalcpg.cpg.patterns.WaveformMap`.
        n_robots: N.
        dtype: ``np.float64`` (default) or ``np.float32``.
        rectified: the terms whose rectified channel ``max(S_t, 0)`` is filled (the
            others are left at 0: no command map of this config reads them); all when None.

    Attributes:
        values: ``(n_channels, 4, N)``, the table (channel 0, 1: the oscillator state).
        state: ``(8, N)`` view of channels 0 and 1: ``[cos phase x 4; sin phase x 4]``.
        readout: where a step writes ``operator @ state`` before :meth:`fill`.
        elementwise: True (this is the large-batch strategy).
    """

    elementwise = True

    def __init__(self, wmap: WaveformMap, n_robots: int, dtype=np.float64,
                 rectified: list[int] | None = None) -> None:
        terms, n = wmap.terms, n_robots
        self.wmap = wmap
        self.dtype = check_dtype(dtype)
        self._rectified = rectified
        self.values = np.zeros((n_channels(terms), N_LEGS, n), self.dtype)
        self.values[COS] = 1.0
        self.state = self.values[:2].reshape(2 * N_LEGS, n)
        self.readout = np.empty((2 * N_LEGS, n), self.dtype)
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
        linear = self._waves[: len(wmap.rows)]
        self._rows = [(t, (float(a), float(b))) for t, (a, b) in zip(linear, wmap.rows, strict=True)]

    def __reduce__(self):
        """Copies and pickles rebuild the views into :attr:`values`; only the values travel."""
        return _restored, (WaveformTable, self.wmap, self.values.shape[-1], self.dtype, self._rectified,
                           self.values.copy())

    def _restore(self, values: np.ndarray) -> None:
        self.values[...] = values

    def operator(self, step: np.ndarray) -> np.ndarray:
        """What :meth:`advance` takes, from the oscillators' ``(4, 4)`` complex :func:`step_matrix`:
        its ``(8, 8)`` real form."""
        return real_step_matrix(step).astype(self.dtype)

    def advance(self, operator: np.ndarray, turn: np.ndarray | None = None) -> None:
        """One oscillator step (each robot's phasors turned by ``turn``, rad ``(N,)``, first when
        given), then :meth:`fill`."""
        state = self.state
        if turn is not None:
            z = (state[:N_LEGS] + 1j * state[N_LEGS:]) * np.exp(1j * turn)
            state = np.concatenate((z.real, z.imag)).astype(self.dtype, copy=False)
        np.dot(operator, state, out=self.readout)
        self.fill()

    def fill(self) -> None:
        """Normalise the state in :attr:`readout` per leg and derive every channel from it."""
        norm = np.multiply(self._q_cos, self._q_cos, out=self._norm)
        norm += np.multiply(self._q_sin, self._q_sin, out=self._scratch)
        np.sqrt(norm, out=norm)
        np.divide(self.readout.reshape(-1, N_LEGS, self.values.shape[-1]), norm, out=self.values[:2])
        for target, (a, b) in self._rows:  # each read-out channel: a cos + b sin
            np.multiply(self._sin, b, out=target)
            if a != 0.0:
                target += np.multiply(self._cos, a, out=self._scratch)
        if self.wmap.warped:
            self._warped_waves()
        # cos <= 1 exactly after the division (the norm is >= |cos| as rounded), so no NaN
        np.sqrt(np.subtract(1.0, self._cos, out=self._bump), out=self._bump)
        for wave, rect in self._rectify:  # the same numbers; np.maximum is 2x slower on large arrays (float32)
            np.clip(wave, 0.0, np.inf, out=rect)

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


def _restored(table_class, wmap: WaveformMap, n_robots: int, dtype, rectified, values: np.ndarray):
    table = table_class(wmap, n_robots, dtype, rectified)
    table._restore(values)
    return table


class PreparedCommands:
    """``K = a (straight + s per_steering)`` for one scalar amplitude and steering, in a
    table's precision and in the form its strategy applies (see :func:`commands`)."""

    def __init__(self, cmap: CommandMap, amplitude: float, steering: float, table) -> None:
        if table.elementwise:
            self.blocks = cmap.blocks(amplitude, steering).astype(table.dtype, copy=False)
            self.slot_channels = cmap.slot_channels[steering != 0.0]
        else:
            straight, per_steering = table.fold(cmap)
            self.matrix = amplitude * straight if steering == 0.0 else amplitude * (straight + steering * per_steering)
            # the clip's bounds as arrays of the commands' shape: a float operand, or one broadcast,
            # costs a small ufunc call half a microsecond more
            self._high = np.ones((len(table.flat), self.matrix.shape[1]), table.dtype)
            self._low = -self._high
        self.may_clip = cmap.may_clip(amplitude, steering)

    def apply(self, table) -> np.ndarray:
        """The commands ``(N, 4 J)`` of the filled table (what :func:`commands` returns)."""
        if table.elementwise:
            out = _apply_per_leg(table, self.slot_channels, self.blocks)
            if self.may_clip:  # one pass, vectorised: 6x faster here than np.minimum + np.maximum
                np.clip(out, -1.0, 1.0, out=out)
            return out
        out = np.dot(table.flat, self.matrix)
        if self.may_clip:
            np.minimum(out, self._high, out=out)
            np.maximum(out, self._low, out=out)
        return out


def commands(table, cmap: CommandMap, amplitude, steering,
             prepared: PreparedCommands | None = None) -> np.ndarray:
    """Commands ``(N, 4 J)`` in [-1, 1] from a filled table (:func:`make_table`).

    Args:
        table: the filled :class:`PhasorTable` or :class:`WaveformTable`.
        cmap: the config's :class:`~spinalcpg.cpg.patterns.CommandMap`.
        amplitude: ``a`` >= 0, a float or ``(N,)``.
        steering: in [-1, 1], a float or ``(N,)``.
        prepared: ``PreparedCommands(cmap, amplitude, steering, table)`` if at hand
            (scalar inputs only; a CPG keeps it while the inputs stay the same).

    Large tables return a Fortran-ordered array (a transposed view of ``(4 J, N)``).
    """
    if isinstance(amplitude, float) and isinstance(steering, float):
        return (prepared or PreparedCommands(cmap, amplitude, steering, table)).apply(table)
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
        straight, per_steering = table.fold(cmap)
        out = table.flat @ straight
        if steered:
            out += np.reshape(np.asarray(steering, table.dtype), (-1, 1)) * (table.flat @ per_steering)
        out *= np.reshape(np.asarray(amplitude, table.dtype), (-1, 1))
    if cmap.may_clip(amplitude, steering):
        np.clip(out, -1.0, 1.0, out=out)
    return out


def _apply_per_leg(table: WaveformTable, slot_channels: list[list[int]], blocks: np.ndarray) -> np.ndarray:
    """``(N, 4 J)`` (a transposed ``(4, J, N)`` array) from per-leg blocks ``(leg, J, channel)``.

    In float32, one ``(J, C) @ (C, N)`` product per leg over the table's ``(channel, leg, N)``
    values (3x faster than the loop for 4096 robots); in float64, where that product is bound by
    memory (1.5x slower than the loop), a multiply-add per slot and used channel (``slot_channels``).
    """
    values, n = table.values, table.values.shape[-1]
    if table.dtype == np.float32:
        # from the first channel a slot reads on (the oscillator state, channels 0 and 1, is read by
        # none of the shipped maps): that much less memory to stream (44 -> 33 us for 4096 robots)
        first = min((ch for channels in slot_channels for ch in channels), default=0)
        return np.matmul(blocks[:, :, first:], values[first:].transpose(1, 0, 2)).reshape(-1, n).T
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


def waveform_table(z: np.ndarray, wmap: WaveformMap) -> PhasorTable | WaveformTable:
    """The filled table (:func:`make_table`) of ``(N, 4)`` unit phasors."""
    table = make_table(wmap, len(z))
    table.set_phasors(z)
    table.advance(table.operator(np.eye(N_LEGS, dtype=complex)))  # the identity step: it fills the table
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
