"""Load feedback into each leg's oscillator (Tegotae): the legs' timing follows the ground, not the clock alone.

Biology and robots: a loaded leg does not lift, an unloaded one does not wait
(load receptors, Duysens et al. 2000); Owaki & Ishiguro (2013, "Tegotae") feed
each leg's own ground force into its own phase oscillator, and a quadruped's
gaits then emerge and adapt to the ground; Aoi et al. (2011) reset a leg's phase
at touchdown.

Formula, per leg i, each control step of ``dt`` seconds::

    delta_phase_i = -gain x dt x n_i x sin(theta_i)        (rad)
    n_i = min(F_i / (W / 2), LOAD_CAP)                      (the leg's load, in half body weights)

``theta_i`` is the leg's phase from the middle of its stance, ``F_i`` its
foot's ground force (N), ``W`` the robot's weight (N). A leg loaded late in
stance (theta > 0) is held back: it does not lift while it carries the body; a
foot that meets the ground before its stance (theta < 0, late swing) is
advanced into stance: an early touchdown advances that leg's phase. In swing
(no load) it does nothing; with no contact at all it changes nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spinalcpg.params import check_fields, param
from spinalcpg.reflexes.base import Reflex, Walker

#: Loads above this many half body weights count as this (a landing's spike is not a longer hold).
LOAD_CAP: float = 2.0


@dataclass(frozen=True)
class LoadGains:
    """Gains of the load feedback.

    Attributes:
        gain: phase change per unit load and unit sine [rad/s, [0, 50]]; default 4
            (at full load, late in stance, the leg's phase slows by 4 rad/s, against
            the Go2 trot's 28 rad/s).
    """

    gain: float = param(4.0, "rad/s", 0.0, 50.0, "phase change per unit load")

    def __post_init__(self) -> None:
        check_fields(self)


class LoadFeedback(Reflex):
    """Tegotae-style load feedback into the phases (see the module doc)."""

    name = "load"

    def __init__(self, walker: Walker, gains: LoadGains = LoadGains()) -> None:  # noqa: B008 -- frozen
        self.walker, self.gains = walker, gains
        self._scale = -gains.gain * walker.dt / (0.5 * walker.weight_n)

    def phase_shift(self, signals) -> np.ndarray | None:
        forces = signals.state.foot_forces
        if not forces.any():
            return None
        load = np.minimum(forces, LOAD_CAP * 0.5 * self.walker.weight_n)
        return self._scale * load * np.sin(self.walker.stance_phase(self.walker.cpg.phases))
