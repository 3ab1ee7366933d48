"""Actors behind the competence gate: the interface, reference actors, the spiking actor.

* :mod:`~spinalcpg.tools.actors.base`: :class:`Actor`, :class:`ActorObservation`.
* :mod:`~spinalcpg.tools.actors.simple`: zero, random and CPG-copy actors.
* :mod:`~spinalcpg.tools.actors.snn`: the spiking actor (LIF, reward-modulated STDP).
* :mod:`~spinalcpg.tools.actors.gated`: the actor behind the gate, as a ``motor`` for ``run_rollout``.
* :mod:`~spinalcpg.tools.actors.learning`: the online-learning loop of ``spinalcpg learn``.
"""

from spinalcpg.tools.actors.base import Actor, ActorObservation
from spinalcpg.tools.actors.simple import CPGCopyActor, RandomActor, ZeroActor
from spinalcpg.tools.actors.snn import SpikingActor, SpikingActorConfig

__all__ = ["Actor", "ActorObservation", "CPGCopyActor", "RandomActor", "SpikingActor", "SpikingActorConfig",
           "ZeroActor"]
