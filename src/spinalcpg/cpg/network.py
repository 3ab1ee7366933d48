"""The spinal CPG: coupled leg oscillators plus pattern formation, batched.

:class:`BatchedSpinalCPG` steps N robots at once with one numpy call per
operation (no Python loop over robots or legs; how a step is evaluated:
:mod:`spinalcpg.cpg.waveforms`); :class:`SpinalCPG` is the specification's
single-robot API, a thin wrapper over a batch of one.

Inputs of ``compute`` / ``compute_tendon`` (scalars, or shape ``(N,)`` for a batch):

=========== ============ ======= ==================================================
argument    clipped to   default meaning
=========== ============ ======= ==================================================
dt          (must be >0) --      step (s); the body's control period
arousal     [0, 1]       0.5     amplitude x (0.7 + 0.6 arousal): 0.7 .. 1.3
freq_scale  [0, 3]       1.0     frequency multiplier (1.0 walk, 1.4 trot)
amp_scale   [0, 2]       1.0     amplitude multiplier (1.0 normal, 0.1 brake floor)
steering    [-1, 1]      0.0     + turns right (clockwise seen from above)
=========== ============ ======= ==================================================

NaN or inf in any argument, or ``dt <= 0``, raises ``ValueError`` naming it;
out-of-range values are clipped as above. Commands are finite and in [-1, 1].
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Sequence
from os import PathLike

import numpy as np

from spinalcpg.conventions import N_LEGS, TENDON_CHANNELS, TWO_PI, joint_names
from spinalcpg.cpg.config import SpinalCPGConfig, blend_configs
from spinalcpg.cpg.drive import Drive, Feedback
from spinalcpg.cpg.gaits import GAIT_TRANSITION_S, gait_offsets, transition_progress
from spinalcpg.cpg.io import load_cpg_config, save_cpg_config
from spinalcpg.cpg.oscillators import (
    offset_phasors,
    phasors_from_phases,
    step_matrix,
)
from spinalcpg.cpg.patterns import command_map, shifted_terms, waveform_map
from spinalcpg.cpg.waveforms import PreparedCommands, check_dtype, commands, make_table

AROUSAL_RANGE = (0.0, 1.0)
FREQ_SCALE_RANGE = (0.0, 3.0)
AMP_SCALE_RANGE = (0.0, 2.0)
STEERING_RANGE = (-1.0, 1.0)
_INPUT_BOUNDS = (*AROUSAL_RANGE, *FREQ_SCALE_RANGE, *AMP_SCALE_RANGE, *STEERING_RANGE)


class BatchedSpinalCPG:
    """The CPG of ``n_robots`` robots stepped together.

    Args:
        n_robots: batch size N (>= 1).
        n_actuators: commands per robot: ``4 x joints_per_leg`` (12 for the Go2, 8
            for the Ant, 16 for four-joint legs; 12 for ``compute_tendon``).
        joints_per_leg: 2 ([hip, knee]: no abduction, steering by stride asymmetry
            alone), 3 ([abd, hip, knee]) or 4 ([abd, hip, knee, ankle]).
        config: parameters; ``SpinalCPGConfig()`` (the spec's defaults) if None.
        dtype: precision of the state and the commands, ``np.float64`` (default) or
            ``np.float32`` (for large batches: about twice as fast; phases stay unit
            phasors, commands agree with float64 to about 1e-5).

    State (all public, nothing hidden): ``phasors`` ``(N, 4)`` unit complex
    ``exp(i phase)`` (read ``phases`` for radians in [0, 2 pi)), ``steps``
    compute calls since reset (the batch steps together), ``offsets`` ``(4,)`` the gait the
    coupling pulls toward (cycles), ``config`` the parameters the pattern is read with now
    (``home_config`` the one it was built with, which :meth:`reset` returns to), and a gait
    transition or config morph in progress, if any.
    The phasors live in the first two channels of the waveform table
    (:mod:`spinalcpg.cpg.waveforms`); the rest of the table and the cached step and
    command matrices are derived from them and from the inputs.
    """

    def __init__(
        self,
        n_robots: int,
        n_actuators: int,
        joints_per_leg: int = 4,
        config: SpinalCPGConfig | None = None,
        dtype=np.float64,
    ) -> None:
        if isinstance(n_robots, bool) or not isinstance(n_robots, (int, np.integer)) or n_robots < 1:
            raise ValueError(f"n_robots must be a positive integer, got {n_robots!r}")
        joint_names(joints_per_leg)  # validates 2, 3 or 4
        if n_actuators != N_LEGS * joints_per_leg:
            raise ValueError(
                f"n_actuators must be {N_LEGS} x joints_per_leg = {N_LEGS * joints_per_leg}, "
                f"got {n_actuators!r}"
            )
        if config is not None and not isinstance(config, SpinalCPGConfig):
            raise ValueError(f"config must be a SpinalCPGConfig, got {type(config).__name__}")
        self.n_robots = int(n_robots)
        self.n_actuators = int(n_actuators)
        self.joints_per_leg = int(joints_per_leg)
        self.dtype = check_dtype(dtype)
        self.home_config = config or SpinalCPGConfig()
        self._install(self.home_config)
        self.reset()

    def _install(self, config: SpinalCPGConfig) -> None:
        """Make ``config`` the one the pattern is read with (its maps and table), keeping the phases
        (none yet while the CPG is being built)."""
        phasors = self._table.phasors() if hasattr(self, "_table") else None
        self.config = config
        self._waves = waveform_map(config, shifted_terms(self.joints_per_leg))
        self._maps = {False: command_map(config, self.joints_per_leg, False)}
        if self.n_actuators == N_LEGS * len(TENDON_CHANNELS):
            self._maps[True] = command_map(config, len(TENDON_CHANNELS), True)
        rectified = sorted({t for cmap in self._maps.values() for t in cmap.rectified})
        self._table = make_table(self._waves, self.n_robots, self.dtype, rectified)
        if phasors is not None:
            self._table.set_phasors(phasors)
        self._step_key = self._command_key = None

    # -- state ------------------------------------------------------------------------
    def reset(self, phases: np.ndarray | None = None) -> None:
        """Back to step 0, in the config the CPG was built with (:attr:`home_config`; a
        :meth:`set_config` morph is undone), at its gait (or at the given ``(N, 4)`` phases, rad)."""
        self._morph: tuple[SpinalCPGConfig, SpinalCPGConfig, float, float] | None = None
        if self.config is not self.home_config:
            self._install(self.home_config)
        self._set_offsets(np.array(self.config.phase_offsets, dtype=float))
        if phases is None:
            phases = np.tile(TWO_PI * self.offsets, (self.n_robots, 1))
        else:
            phases = np.asarray(phases, dtype=float)
            if phases.shape != (self.n_robots, N_LEGS) or not np.all(np.isfinite(phases)):
                raise ValueError(
                    f"phases must be finite with shape ({self.n_robots}, {N_LEGS}), got {phases!r}"
                )
        self.phasors = phasors_from_phases(phases)
        self.steps = 0
        self._transition: tuple[np.ndarray, np.ndarray, float, float] | None = None
        self._command_key: tuple | None = None

    @property
    def phasors(self) -> np.ndarray:
        """Leg phasors ``exp(i phase)``, shape ``(N, 4)`` (a copy; assign to set them)."""
        return self._table.phasors()

    @phasors.setter
    def phasors(self, z: np.ndarray) -> None:
        z = np.asarray(z, dtype=complex)
        if z.shape != (self.n_robots, N_LEGS) or not np.all(np.isfinite(z)) or np.any(z == 0):
            raise ValueError(f"phasors must be finite, non-zero, shape ({self.n_robots}, {N_LEGS}), got {z!r}")
        self._table.set_phasors(z / np.abs(z))

    @property
    def phases(self) -> np.ndarray:
        """Leg phases (rad, [0, 2 pi)), shape ``(N, 4)``."""
        return self._table.phases()

    def _set_offsets(self, offsets: np.ndarray) -> None:
        self.offsets = offsets
        self._unshift = offset_phasors(offsets)
        self._step_key: tuple[float, float] | None = None

    def set_gait(self, gait: str | Sequence[float], transition_s: float = 1.0) -> None:
        """Move to another gait over ``transition_s`` seconds without a jump in any command.

        The target offsets move from the current gait to the new one along the
        shortest way round the circle, on a smooth (raised-cosine) schedule; the
        phases are carried along with them and the coupling keeps them locked; the legs
        that move forward do so by the others slowing down, so no leg's phase runs faster
        than the clock and no command changes faster than in a steady gait. A leg
        half a cycle away moves forward (its phase advances): trot -> pace then passes
        through the lateral-sequence walk (0, 0.5, 0.75, 0.25), the way animals go between
        the two; the other way, through the diagonal one, fell 1 to 2 times in 4 runs out of the
        Go2's 2.6 m/s trot (seeds 0-3), going forward none.

        Args:
            gait: a gait name (:data:`spinalcpg.cpg.gaits.GAITS`) or four offsets (cycles).
            transition_s: duration (s), >= 0; 0 switches at the next step.
        """
        target = gait_offsets(gait)
        if not (math.isfinite(transition_s) and transition_s >= 0.0):
            raise ValueError(f"transition_s must be a finite number >= 0, got {transition_s!r}")
        delta = target - self.offsets
        delta -= delta[0]  # only relative phases matter: leave FL where it is
        delta = np.mod(delta, 1.0)
        delta[delta > 0.5] -= 1.0  # the shortest way, in (-0.5, 0.5]: half a cycle goes forward
        self._transition = (self.offsets.copy(), delta, 0.0, float(transition_s))

    def set_config(self, config: SpinalCPGConfig, transition_s: float = GAIT_TRANSITION_S) -> None:
        """Morph into another config (another gait's parameters) over ``transition_s`` seconds.

        Every parameter moves from the current config to ``config`` on the raised-cosine
        schedule of :meth:`set_gait` (:func:`~spinalcpg.cpg.config.blend_configs`), and the
        offsets with it along the shortest way round the circle, the phases carried along,
        so no command jumps: each step's change is a ``dt / transition_s`` share of the way.
        When it ends, the pattern is ``config``'s (its offsets up to a common shift).
        :meth:`reset` returns to :attr:`home_config`.

        Args:
            config: the target :class:`~spinalcpg.cpg.config.SpinalCPGConfig`.
            transition_s: duration (s), >= 0; 0 switches at the next step.
        """
        if not isinstance(config, SpinalCPGConfig):
            raise ValueError(f"config must be a SpinalCPGConfig, got {type(config).__name__}")
        self.set_gait(config.phase_offsets, transition_s)
        self._morph = (self.config, config, 0.0, float(transition_s))

    # -- stepping ---------------------------------------------------------------------
    def compute(
        self,
        dt: float,
        arousal=0.5,
        freq_scale=1.0,
        amp_scale=1.0,
        steering=0.0,
    ) -> np.ndarray:
        """One step of per-joint commands, shape ``(N, n_actuators)``, leg-major:
        ``[FL abd, FL hip, FL knee(, FL ankle), FR ..., RL ..., RR ...]`` (``[FL hip,
        FL knee, FR ...]`` for two-joint legs)."""
        return self._step(dt, arousal, freq_scale, amp_scale, steering, False)

    def compute_tendon(
        self,
        dt: float,
        arousal=0.5,
        freq_scale=1.0,
        amp_scale=1.0,
        steering=0.0,
    ) -> np.ndarray:
        """One step of per-leg ``[yaw, lift, extend]`` commands, shape ``(N, 12)``."""
        if self.n_actuators != N_LEGS * len(TENDON_CHANNELS):
            raise ValueError(
                f"compute_tendon needs n_actuators == {N_LEGS * len(TENDON_CHANNELS)}, "
                f"got {self.n_actuators}"
            )
        return self._step(dt, arousal, freq_scale, amp_scale, steering, True)

    def step(self, dt: float, drive: Drive = Drive(), feedback: Feedback | None = None,  # noqa: B008 -- frozen
             tendons: bool = False) -> np.ndarray:
        """The one entry point: a step under ``drive`` with sensory ``feedback``; ``(N, n_actuators)``.

        Args:
            dt: step (s), > 0; the body's control period.
            drive: the descending :class:`~spinalcpg.cpg.drive.Drive` (scalars or ``(N,)`` arrays).
            feedback: :class:`~spinalcpg.cpg.drive.Feedback`, or None: its ``phase_shift``
                (rad, ``(4,)`` or ``(N, 4)``) is added to the leg phases before the step.
            tendons: per-leg ``[yaw, lift, extend]`` commands (as :meth:`compute_tendon`)
                instead of per-joint ones.
        """
        if tendons and self.n_actuators != N_LEGS * len(TENDON_CHANNELS):
            raise ValueError(
                f"tendon commands need n_actuators == {N_LEGS * len(TENDON_CHANNELS)}, got {self.n_actuators}"
            )
        if feedback is not None and feedback.phase_shift is not None:
            self.shift_phases(feedback.phase_shift)
        return self._step(dt, drive.arousal, drive.freq_scale, drive.amp_scale, drive.steering, tendons)

    def shift_phases(self, shift) -> None:
        """Add ``shift`` (rad, ``(4,)`` or ``(N, 4)``, finite) to the leg phases now."""
        shift = np.asarray(shift, dtype=float)
        if shift.shape not in ((N_LEGS,), (self.n_robots, N_LEGS)) or not np.isfinite(shift).all():
            raise ValueError(f"phase_shift must be finite with shape ({N_LEGS},) or ({self.n_robots}, {N_LEGS}), "
                             f"got {shift!r}")
        self._table.rotate(shift)

    def get_cpg_weight(self) -> float:
        """The spec's weight schedule: start -> end linearly over cpg_weight_fade_steps."""
        c = self.config
        fade = min(1.0, self.steps / max(c.cpg_weight_fade_steps, 1))
        return c.cpg_weight_start + (c.cpg_weight_end - c.cpg_weight_start) * fade

    def _step(self, dt, arousal, freq_scale, amp_scale, steering, tendons: bool) -> np.ndarray:
        """Validate and clip the inputs, advance the oscillators and steps, return the commands."""
        if not (dt.__class__ is float and 0.0 < dt < math.inf):
            if not (isinstance(dt, (int, float, np.floating)) and math.isfinite(dt) and dt > 0.0):
                raise ValueError(f"dt must be a finite number > 0 (s), got {dt!r}")
            dt = float(dt)
        a0, a1, f0, f1, m0, m1, s0, s1 = _INPUT_BOUNDS
        if not (arousal.__class__ is freq_scale.__class__ is amp_scale.__class__ is steering.__class__ is float
                and a0 <= arousal <= a1 and f0 <= freq_scale <= f1 and m0 <= amp_scale <= m1
                and s0 <= steering <= s1):  # four floats in range (the common case) need nothing more
            arousal = self._input("arousal", arousal, AROUSAL_RANGE)
            freq_scale = self._input("freq_scale", freq_scale, FREQ_SCALE_RANGE)
            amp_scale = self._input("amp_scale", amp_scale, AMP_SCALE_RANGE)
            steering = self._input("steering", steering, STEERING_RANGE)
        if self._transition is not None:
            self._step_transition(dt)
        if self._morph is not None:
            self._step_morph(dt)
        c = self.config
        turn = TWO_PI * c.frequency * dt * freq_scale
        per_robot = turn.__class__ is not float
        key = (1.0 if per_robot else turn, c.coupling_strength * dt)
        table = self._table
        if key != self._step_key:
            rotation = 1.0 if per_robot else cmath.exp(1j * turn)
            self._operator = table.operator(step_matrix(rotation, self._unshift, key[1]))
            self._step_key = key
        table.advance(self._operator, turn if per_robot else None)
        self.steps += 1
        amplitude = c.amplitude(self.steps) * (0.7 + 0.6 * arousal) * amp_scale
        if c.steering_amp_relief:
            amplitude = amplitude * (1.0 - c.steering_amp_relief * abs(steering))
        cmap = self._maps[tendons]
        if amplitude.__class__ is float and steering.__class__ is float:
            key = (amplitude, steering, tendons)
            if key != self._command_key:
                self._prepared = PreparedCommands(cmap, amplitude, steering, table)
                self._command_key = key
            return self._prepared.apply(table)
        return commands(table, cmap, amplitude, steering)

    def _step_transition(self, dt: float) -> None:
        start, delta, elapsed, duration = self._transition
        elapsed = min(elapsed + dt, duration)
        progress = transition_progress(elapsed, duration)
        new_offsets = np.mod(start + delta * progress, 1.0)
        shift = np.mod(new_offsets - self.offsets + 0.5, 1.0) - 0.5  # this step's move of each offset (cycles)
        # every leg steps back by the largest advance: no leg runs ahead of the clock, so no
        # command changes faster than in the gaits themselves (only relative phases matter)
        self.phasors = self.phasors * np.conj(offset_phasors(shift - max(float(shift.max()), 0.0)))
        self._set_offsets(new_offsets)
        self._transition = None if elapsed >= duration else (start, delta, elapsed, duration)

    def _step_morph(self, dt: float) -> None:
        start, target, elapsed, duration = self._morph
        elapsed = min(elapsed + dt, duration)
        progress = transition_progress(elapsed, duration)
        offsets = tuple(o if o < 1.0 else 0.0 for o in self.offsets.tolist())  # np.mod(-0.0, 1) may round to 1
        self._install(blend_configs(start, target, progress, offsets))
        self._morph = None if elapsed >= duration else (start, target, elapsed, duration)

    def _input(self, name: str, value, bounds: tuple[float, float]):
        """A scalar or ``(N,)`` input, checked finite and clipped to ``bounds``."""
        low, high = bounds
        if value.__class__ is float and low <= value <= high:  # the common case, fast
            return value
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            if not math.isfinite(value):
                raise ValueError(f"{name} must be finite, got {value!r}")
            return min(max(float(value), low), high)
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a number or an array of numbers, got {value!r}") from None
        if arr.shape not in ((), (self.n_robots,)):
            raise ValueError(f"{name} must be a scalar or shape ({self.n_robots},), got {arr.shape}")
        if not np.isfinite(arr).all():
            raise ValueError(f"{name} must be finite, got {value!r}")
        if arr.ndim == 0:
            return min(max(float(arr), low), high)
        return np.clip(arr, low, high)


class SpinalCPG:
    """The specification's single-robot CPG: ``SpinalCPG(n_actuators, joints_per_leg=4, config=None)``.

    A thin wrapper over a :class:`BatchedSpinalCPG` of one robot; ``compute``
    and ``compute_tendon`` return ``(n_actuators,)`` arrays and ``get_cpg_weight``
    a float. See :class:`BatchedSpinalCPG` for arguments and state.
    """

    def __init__(self, n_actuators: int, joints_per_leg: int = 4, config: SpinalCPGConfig | None = None):
        self.batch = BatchedSpinalCPG(1, n_actuators, joints_per_leg, config)

    @property
    def config(self) -> SpinalCPGConfig:
        return self.batch.config

    @property
    def home_config(self) -> SpinalCPGConfig:
        """The config the CPG was built with, which :meth:`reset` returns to (:attr:`config` is the one walked now)."""
        return self.batch.home_config

    @property
    def n_actuators(self) -> int:
        return self.batch.n_actuators

    @property
    def joints_per_leg(self) -> int:
        return self.batch.joints_per_leg

    @property
    def phases(self) -> np.ndarray:
        """Current leg phases (rad, FL, FR, RL, RR), shape (4,)."""
        return self.batch.phases[0]

    @property
    def steps(self) -> int:
        return self.batch.steps

    def reset(self, phases: Sequence[float] | None = None) -> None:
        self.batch.reset(None if phases is None else np.asarray(phases, dtype=float)[None, :])

    def set_gait(self, gait: str | Sequence[float], transition_s: float = 1.0) -> None:
        self.batch.set_gait(gait, transition_s)

    def set_config(self, config: SpinalCPGConfig, transition_s: float = GAIT_TRANSITION_S) -> None:
        """Morph into another config over ``transition_s`` s (see :meth:`BatchedSpinalCPG.set_config`)."""
        self.batch.set_config(config, transition_s)

    def compute(self, dt: float, arousal: float = 0.5, freq_scale: float = 1.0,
                amp_scale: float = 1.0, steering: float = 0.0) -> np.ndarray:
        """One step of per-joint commands in [-1, 1], shape ``(n_actuators,)``."""
        return self.batch._step(dt, arousal, freq_scale, amp_scale, steering, False)[0]

    def compute_tendon(self, dt: float, arousal: float = 0.5, freq_scale: float = 1.0,
                       amp_scale: float = 1.0, steering: float = 0.0) -> np.ndarray:
        """One step of per-leg ``[yaw, lift, extend]`` commands in [-1, 1], shape ``(12,)``."""
        return self.batch.compute_tendon(dt, arousal, freq_scale, amp_scale, steering)[0]

    def step(self, dt: float, drive: Drive = Drive(), feedback: Feedback | None = None,  # noqa: B008 -- frozen
             tendons: bool = False) -> np.ndarray:
        """The one entry point (see :meth:`BatchedSpinalCPG.step`); shape ``(n_actuators,)``."""
        return self.batch.step(dt, drive, feedback, tendons)[0]

    def shift_phases(self, shift) -> None:
        """Add ``shift`` (rad, shape ``(4,)``, finite; + advances a leg) to the leg phases now."""
        self.batch.shift_phases(shift)

    def get_cpg_weight(self) -> float:
        return self.batch.get_cpg_weight()

    @classmethod
    def from_evolved(cls, path: str | PathLike, n_actuators: int, jpleg: int = 4) -> SpinalCPG:
        """A CPG with the parameters of a ``cpg_config.json`` (ours or the reference project's).

        See :func:`spinalcpg.cpg.io.load_cpg_config` for the formats and errors.
        """
        config, _ = load_cpg_config(path)
        return cls(n_actuators, jpleg, config)

    def save(self, path: str | PathLike, metadata: dict | None = None) -> None:
        """Write this CPG's config atomically (see :func:`spinalcpg.cpg.io.save_cpg_config`)."""
        save_cpg_config(path, self.config, metadata)
