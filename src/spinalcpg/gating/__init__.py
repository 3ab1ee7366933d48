"""The competence gate: how much of the motor command the CPG keeps while an actor learns.

* :mod:`~spinalcpg.gating.gate`: the specification's gate, ``w = max(0.4, 0.9 - 0.5 competence)``.
* :mod:`~spinalcpg.gating.competence`: competence by agreement (the ``agreement`` rule) and the rate-limited gate.
* :mod:`~spinalcpg.gating.probe`: competence earned in guarded probes of control (the ``probe`` rule).
* :mod:`~spinalcpg.gating.guard`: the guard that hands control back to the CPG.
* :mod:`~spinalcpg.gating.actor_gate`: an actor behind the gate, as the loop's motor stage.
* :mod:`~spinalcpg.gating.rules`: the rules by name (``probe``, ``agreement``).
"""

from spinalcpg.gating.gate import CompetenceGate

__all__ = ["CompetenceGate"]
