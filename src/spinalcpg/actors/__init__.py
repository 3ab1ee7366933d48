"""Actors behind the competence gate: the interface, reference actors, the spiking actor.

* :mod:`~spinalcpg.actors.base`: :class:`Actor`, :class:`ActorObservation`.
* :mod:`~spinalcpg.actors.simple`: zero, random and CPG-copy actors.
* :mod:`~spinalcpg.actors.snn`: the spiking actor (LIF, reward-modulated STDP).
* :mod:`~spinalcpg.gating.actor_gate`: the actor behind the gate, as a ``motor`` for ``run_rollout``.
* :mod:`~spinalcpg.learning.run`: the online-learning loop of ``spinalcpg learn``.
"""

from spinalcpg.actors.base import Actor, ActorObservation
from spinalcpg.actors.simple import CPGCopyActor, RandomActor, ZeroActor
from spinalcpg.actors.snn import SpikingActor, SpikingActorConfig

__all__ = ["Actor", "ActorObservation", "CPGCopyActor", "RandomActor", "SpikingActor", "SpikingActorConfig",
           "ZeroActor"]
