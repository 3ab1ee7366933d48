"""The CPG follows the rhythm the body is sent: a hand-back in step.

While an actor holds a share of the control the body walks the rhythm of the
blend, not the CPG's. An actor with a rhythm of its own (a second CPG at
another frequency, an RL policy) beats against the CPG: the blend of two
trots out of step is a trot of short strides, and handing control back to a
CPG out of step throws the trunk (the evolved Go2 trot as the actor, held a quarter
cycle behind the CPG, fell 6-8 times in 30k steps of probes down to blend weight 0.1). The spinal rhythm
generator of animals is entrained by movement it does not produce itself:
sinusoidal hip movement entrains the fictive locomotor rhythm of the cat
(Andersson & Grillner 1983, Acta Physiol Scand 118:229), so the rhythm that
gets control back is the one the limbs are already walking.

:class:`RhythmFollower` is that entrainment as a phase-locked loop on the command
sent (an efference copy; no world positions, no actor internals). Each control
step, from the CPG's command ``c``, its change since the last step ``dc`` and the
motor command ``m`` (the blend)::

    v     = dc - (<dc, c> / <c, c>) c                         (the CPG's change, less its part along c)
    lag   = EMA_tau(<m - c, v>) / EMA_tau(<v, v>)             (control steps m leads c)
    shift = gain x dt x clip(lag, -MAX_LAG_STEPS, MAX_LAG_STEPS) x dphi     (rad, every leg)

``dphi`` is the CPG's own phase advance in that step (front-left leg), ``EMA_tau``
an exponential mean over ``tau_s`` (about a stride, so the detector sees whole cycles, not
one instant of the waveform). For ``m`` a copy of ``c`` shifted in time the lag is that shift;
``m = w c + (1 - w) a`` gives about ``(1 - w)`` times the actor's lead, so the CPG follows an
actor in proportion to the control the actor holds: at w 0.9 it barely moves, from 0.8 down it
locks to a rhythm 0.9 Hz faster than its own (the evolved Go2 trot on the hand-tuned one, gain 80).
Removing from ``dc`` its part along ``c`` makes the detector blind to a command that only
scales the CPG's (a zero actor, ``m = w c``: no lag, exactly), also while the CPG's amplitude
grows (its maturation at the start) or the brainstem scales it.
"""

from __future__ import annotations

import math

import numpy as np

from spinalcpg.conventions import wrap_angle
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.params import check_number

#: The largest lag the detector reports (control steps); beyond it the linear estimate means nothing.
MAX_LAG_STEPS = 3.0
#: Below this ``<c, c>`` or mean ``<v, v>`` (a CPG at a halt) the detector projects nothing or reports no lag.
MIN_CHANGE = 1e-9


class RhythmFollower:
    """Shifts a CPG's phases toward the rhythm of the command sent (see the module docstring).

    Args:
        control_dt: control period (s), > 0.
        gain_per_s: how fast the CPG follows [1/s, [0, 1000]]; 0 switches it off.
        tau_s: time constant of the detector's means [s, (0, 10]].

    Attributes:
        last_shift: the phase shift of the last step (rad, every leg).
    """

    def __init__(self, control_dt: float, gain_per_s: float, tau_s: float) -> None:
        check_number("control_dt", control_dt, 0.0, 1.0, open_low=True, unit="s")
        check_number("gain_per_s", gain_per_s, 0.0, 1000.0, unit="1/s")
        check_number("tau_s", tau_s, 0.0, 10.0, open_low=True, unit="s")
        self.control_dt, self.gain_per_s = float(control_dt), float(gain_per_s)
        self._k = 1.0 - math.exp(-control_dt / tau_s)
        self.reset()

    def reset(self) -> None:
        """A new rollout: the detector forgets the last command and its means."""
        self._last_command: np.ndarray | None = None
        self._last_phase: float | None = None
        self._lead = self._change = 0.0
        self.last_shift = 0.0

    def __call__(self, cpg: SpinalCPG, cpg_command: np.ndarray, motor_command: np.ndarray) -> float:
        """Detect the lead of ``motor_command`` over ``cpg_command`` and shift ``cpg``'s phases toward it;
        returns the shift (rad, every leg)."""
        if self.gain_per_s == 0.0:  # off: nothing to detect
            return 0.0
        phase = float(cpg.phases[0])
        shift = 0.0
        if self._last_command is not None:
            dc = cpg_command - self._last_command
            size = float(cpg_command @ cpg_command)
            if size > MIN_CHANGE:
                dc = dc - (float(dc @ cpg_command) / size) * cpg_command
            self._lead += self._k * (float((motor_command - cpg_command) @ dc) - self._lead)
            self._change += self._k * (float(dc @ dc) - self._change)
            if self._change > MIN_CHANGE:
                lag = min(MAX_LAG_STEPS, max(-MAX_LAG_STEPS, self._lead / self._change))
                advance = float(wrap_angle(phase - self._last_phase))
                shift = self.gain_per_s * self.control_dt * lag * advance
                if shift != 0.0:
                    cpg.shift_phases(np.full(4, shift))
        self._last_command = np.array(cpg_command, dtype=float)
        self._last_phase = phase + shift
        self.last_shift = shift
        return shift
