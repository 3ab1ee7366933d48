"""The descending drive: brainstem controllers that set the CPG's :class:`~spinalcpg.cpg.drive.Drive`.

* :mod:`~spinalcpg.brainstem.heading`: heading hold and steering (PID with a turn-rate limit).
* :mod:`~spinalcpg.brainstem.ball_chaser`: turn to a ball, walk to it, brake.
* :mod:`~spinalcpg.brainstem.brake`: the proximity brake of the specification.
"""

from spinalcpg.brainstem.brake import proximity_brake

__all__ = ["proximity_brake"]
