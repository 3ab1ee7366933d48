"""The competence rules by name: which gate lends an actor control, and how it judges the actor.

* ``"probe"``: :class:`~spinalcpg.gating.probe.ProbeGate`, competence earned by walking in
  guarded probes of control, against the CPG's own speed;
* ``"agreement"``: :class:`~spinalcpg.gating.actor_gate.ActorGate`, competence as how well the
  actor's command predicts the command sent (the earlier rule), full speed credit at
  :data:`~spinalcpg.gating.actor_gate.TARGET_SPEED_FRACTION` of the CPG's speed.
"""

from __future__ import annotations

from spinalcpg.bodies.base import MujocoBody
from spinalcpg.gating.actor_gate import TARGET_SPEED_FRACTION, ActorGate
from spinalcpg.gating.competence import CompetenceEstimator
from spinalcpg.gating.probe import ProbeGate

#: The competence rules' names.
GATES: tuple[str, ...] = ("probe", "agreement")


def make_gate(name: str, reference_speed_mps: float, body: MujocoBody):
    """The competence rule ``name`` (one of :data:`GATES`) for ``body``, against the CPG's
    own speed ``reference_speed_mps`` (m/s); ValueError for another name."""
    if name == "probe":
        return ProbeGate(reference_speed_mps, body.control_dt, body.standing_height)
    if name == "agreement":
        return ActorGate(CompetenceEstimator(TARGET_SPEED_FRACTION * reference_speed_mps, body.control_dt))
    raise ValueError(f"gate must be one of {list(GATES)}, got {name!r}")
