"""What every reflex knows of the walker: which command slot does what, the control period, the weight.

A reflex is a stage of the control loop (:mod:`spinalcpg.sim.loop`). It reads
only what a real robot senses (``signals.state``: joint angles and velocities,
IMU attitude and rates, foot contacts and forces) and the CPG's own phases, and
acts in one or both of two ways:

* ``phase_shift(signals) -> (4,) rad or None``: feedback *into the oscillators*
  (phase resetting, load feedback), summed over reflexes by the
  :class:`SensoryFeedback` stage that runs just before the CPG;
* ``__call__(signals)``: a correction of the motor command after the CPG
  (posture, stumble, righting), written as a new array (never in place).

Command slots per leg, in the package's conventions (:mod:`spinalcpg.conventions`):
``length`` (+ shortens the leg: the knee's flexion, or the dm quadruped's lift),
``swing`` (+ moves the foot rearward: the hip, or the extend tendon) and
``abd`` (+ moves the foot away from the midline: abduction, or the yaw channel;
None for two-joint legs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.base import MujocoBody
from spinalcpg.conventions import GRAVITY_MPS2, N_LEGS, TWO_PI, joint_names
from spinalcpg.cpg.drive import Feedback
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.cpg.patterns import stance_centre


@dataclass(frozen=True)
class Walker:
    """The facts about a body and its CPG that the reflexes need.

    Attributes:
        dt: control period (s).
        n_commands: command length (4 legs x slots per leg).
        per_leg: command slots per leg.
        length_slot, swing_slot: slot indices (see the module doc).
        abd_slot: slot index, or None (no abduction channel).
        weight_n: the robot's weight (N).
        cpg: the CPG (its phases and duty factor).
        robot: the robot's registry name (its own programs: the righting reflex's).
        height_m: the trunk's standing height above the feet (m).
        abd_roll_axis: per leg (FL, FR, RL, RR), the component along the trunk's forward (+x, roll)
            axis of the abduction joint's axis (1 for a hinge about +x), or None where the abduction
            channel is not one joint per leg (no abduction, tendons); leg odometry reads it.
    """

    dt: float
    n_commands: int
    per_leg: int
    length_slot: int
    swing_slot: int
    abd_slot: int | None
    weight_n: float
    cpg: SpinalCPG
    robot: str = ""
    height_m: float = 0.3
    abd_roll_axis: np.ndarray | None = None

    @classmethod
    def of(cls, body: MujocoBody, cpg: SpinalCPG) -> Walker:
        """The walker facts of ``body`` driven by ``cpg``."""
        per_leg = body.n_commands // N_LEGS
        axis = None
        if body.layout == "tendons":  # [yaw, lift, extend]
            length, swing, abd = 1, 2, 0
        else:
            names = joint_names(body.joints_per_leg)
            length, swing = names.index("knee"), names.index("hip")
            abd = names.index("abd") if "abd" in names else None
            if abd is not None:  # joint layout: the reported joints are the commanded ones, in order
                axis = body.joint_axes()[np.arange(N_LEGS) * per_leg + abd, 0]
        return cls(body.control_dt, body.n_commands, per_leg, length, swing, abd, body.mass * GRAVITY_MPS2, cpg,
                   body.name, body.standing_height, axis)

    def slot(self, slot: int) -> np.ndarray:
        """Command indices of ``slot`` on the four legs (FL, FR, RL, RR)."""
        return np.arange(N_LEGS) * self.per_leg + slot

    def slot_slice(self, slot: int) -> slice:
        """The same indices as :meth:`slot`, as a strided slice: indexing with it is a view, not a gather
        (cheaper in a reflex's every step)."""
        return slice(slot, N_LEGS * self.per_leg, self.per_leg)

    def stance_phase(self, phases: np.ndarray) -> np.ndarray:
        """Each leg's phase measured from the middle of its stance (rad, (-pi, pi]); the stance is
        ``|value| <= pi x duty_factor`` (the hip retracting, see :mod:`spinalcpg.cpg.patterns`)."""
        centre = stance_centre(self.cpg.config.duty_factor)
        return np.mod(phases - centre + math.pi, TWO_PI) - math.pi

    def in_stance(self, phases: np.ndarray) -> list[bool]:
        """Per leg, whether the CPG has it in stance: ``|stance_phase| <= stance_half_width``, worked out
        in Python floats (a third of the numpy version's time on 4 phases)."""
        centre, half = stance_centre(self.cpg.config.duty_factor), self.stance_half_width
        return [abs((p - centre + math.pi) % TWO_PI - math.pi) <= half for p in phases.tolist()]

    @property
    def stance_half_width(self) -> float:
        """Half the stance's phase span (rad): ``pi x duty_factor``."""
        return math.pi * self.cpg.config.duty_factor


#: Time constant of the sustained pitch that :class:`HillRelief` reads (s): a hill, not a stride's rocking.
HILL_TAU_S: float = 1.0


class HillRelief:
    """The share of a reflex left on a climb: ``clip(2 + 2 min(p, 0) / off_rad, 0, 1)``, ``p`` the sustained pitch.

    ``p`` is the IMU's pitch (rad, + nose down) low-passed with :data:`HILL_TAU_S`; ``off_rad`` (rad,
    > 0; 0 turns the relief off: always 1) is the nose-up pitch at which the reflex is off; below half
    of it the reflex is whole (a walker's own lean: the Go2's trot 1 deg, the dm quadruped's -2.5, the
    Ant's -1.2 on flat ground). On a climb the trunk's pitch is the ground's, not a disturbance: a
    reflex that levels the trunk or answers its rocking there pushes it back down the slope (the Go2's
    careful trot climbs 15 deg at 0.67 m/s with the righting reflex alone, at -0.19 with posture and
    sway). Downhill the reflexes stay whole: turned down there too, the Go2 with terrain caution lost
    2 and 1 of 10 descents of 15 deg (seeds 0-9, 10-19) where they kept it up.
    """

    def __init__(self, dt: float, off_rad: float) -> None:
        self.off_rad = float(off_rad)
        self._follow = 1.0 - math.exp(-dt / HILL_TAU_S)
        self.pitch = 0.0

    def reset(self) -> None:
        self.pitch = 0.0

    def __call__(self, pitch: float) -> float:
        """Update with this step's pitch (rad); the share (0..1) of the reflex to apply."""
        sustained = self.pitch = self.pitch + (pitch - self.pitch) * self._follow
        if not self.off_rad or sustained >= 0.0:
            return 1.0
        share = 2.0 + 2.0 * sustained / self.off_rad  # (comparisons: cheaper than min and max, every step)
        return 1.0 if share >= 1.0 else (share if share > 0.0 else 0.0)


class Reflex:
    """Base of the reflexes: no phase shift, no command correction, nothing to reset (override what applies).

    Subclasses set :attr:`name` (the name ``--reflexes`` takes) and build from a :class:`Walker`.
    """

    name: str = ""

    def reset(self) -> None:
        """A new run: forget any state."""

    def phase_shift(self, signals) -> np.ndarray | None:
        """Feedback into the oscillators this step: ``(4,)`` rad, or None."""
        return None

    @property
    def feeds(self) -> bool:
        """Whether it feeds the oscillators (overrides :meth:`phase_shift`): the loop then runs it in
        the :class:`SensoryFeedback` stage before the CPG."""
        return type(self).phase_shift is not Reflex.phase_shift

    def __call__(self, signals) -> None:
        """Correct ``signals.command`` (assign a new array)."""


class GaitGated(Reflex):
    """``reflex``, acting only while the drive names one of ``gaits`` (descending modulation by the gait).

    The wrapped reflex runs every step, so its filters follow the senses throughout; outside those
    gaits its command correction and phase shift are dropped. Terrain caution's careful gait turns
    reflexes on this way (:data:`spinalcpg.brainstem.caution.CARE_REFLEXES`).
    """

    def __init__(self, reflex: Reflex, gaits) -> None:
        self.reflex, self.gaits = reflex, frozenset(gaits)
        self.name = reflex.name

    def reset(self) -> None:
        self.reflex.reset()

    @property
    def feeds(self) -> bool:
        return self.reflex.feeds

    def phase_shift(self, signals) -> np.ndarray | None:
        shift = self.reflex.phase_shift(signals)
        return shift if signals.drive.gait in self.gaits else None

    def __call__(self, signals) -> None:
        before = signals.command
        self.reflex(signals)
        if signals.drive.gait not in self.gaits:
            signals.command = before


class SensoryFeedback:
    """The stage before the CPG: ``signals.feedback`` = the sum of the reflexes' phase shifts."""

    def __init__(self, reflexes) -> None:
        self.reflexes = tuple(reflexes)

    def reset(self) -> None:
        """Nothing of its own (each reflex is reset as a stage)."""

    def __call__(self, signals) -> None:
        total = None
        for reflex in self.reflexes:
            shift = reflex.phase_shift(signals)
            if shift is not None:
                total = shift if total is None else total + shift
        signals.feedback = None if total is None else Feedback(phase_shift=total)
