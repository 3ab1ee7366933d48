"""Sensory feedback and reflexes: stages of the control loop between the senses and the motor command.

=============== ============================================================ ==========
name            what                                                          acts on
=============== ============================================================ ==========
``load``        load feedback into each leg's phase (Tegotae)                 phases
``posture``     vestibulospinal: roll and pitch -> leg length, abduction      command
``stumble``     flexor reflex: a swing foot that meets resistance lifts       both
``righting``    on its side or back: a roll-over program                      command
``support``     load and slope adaptation: longer legs, lean, stance push     command
``sway``        semicircular canals: roll rate -> abduction, leg length       command
=============== ============================================================ ==========

Adding a reflex is one module here and one entry in :data:`REFLEXES`.
``--reflexes`` takes ``all``, ``none``, ``default`` (:data:`DEFAULT_REFLEXES`)
or a comma-separated list of names (``default`` among them: the defaults and the others named);
:func:`make_reflexes` builds them for a body and its CPG. ``none`` gives exactly the open-loop commands.
"""

from __future__ import annotations

from collections.abc import Mapping

from spinalcpg.reflexes.base import GaitGated, Reflex, SensoryFeedback, Walker
from spinalcpg.reflexes.delay import SensoryDelay
from spinalcpg.reflexes.load import LoadFeedback
from spinalcpg.reflexes.posture import Posture
from spinalcpg.reflexes.righting import Righting
from spinalcpg.reflexes.stumble import Stumble
from spinalcpg.reflexes.support import Support
from spinalcpg.reflexes.sway import Sway

#: Reflex name -> class, in the order they run after the CPG.
REFLEXES: dict[str, type[Reflex]] = {cls.name: cls for cls in (LoadFeedback, Stumble, Posture, Sway, Support, Righting)}
#: The reflexes on by default (``--reflexes default``): those that helped somewhere without costing
#: flat speed or turning on the shipped trots (``spinalcpg robustness --ablation``; README, "Reflexes").
DEFAULT_REFLEXES: tuple[str, ...] = ("posture", "sway", "righting")


def reflex_names(spec) -> tuple[str, ...]:
    """The names ``spec`` asks for: ``"all"``, ``"none"``, ``"default"``, ``"a,b"`` or a sequence of names;
    in a list, ``default`` stands for :data:`DEFAULT_REFLEXES` (``"default,support"``: the defaults and ``support``).

    Raises:
        ValueError: naming an unknown reflex and the known ones.
    """
    if isinstance(spec, str):
        text = spec.strip()
        if text == "all":
            return tuple(REFLEXES)
        if text == "none":
            return ()
        spec = [name.strip() for name in text.split(",")]
    names = tuple(n for name in spec for n in (DEFAULT_REFLEXES if name == "default" else (name,)))
    for name in names:
        if name not in REFLEXES:
            raise ValueError(f"reflexes must be all, none, default or names from {list(REFLEXES)}, got {name!r}")
    return tuple(n for n in REFLEXES if n in names)  # the registry's order, each once


def make_reflexes(spec, body, cpg, gains: Mapping[str, object] | None = None) -> list[Reflex]:
    """The reflexes ``spec`` names (see :func:`reflex_names`), built for ``body`` and ``cpg``.

    ``gains``: reflex name -> its gains object (e.g. ``{"righting": RightingGains(...)}``), for those
    not to be built with their defaults; a name that is not a reflex is a ValueError.
    """
    gains = dict(gains or {})
    for name in gains:
        if name not in REFLEXES:
            raise ValueError(f"gains: {name!r} is not a reflex; the reflexes are {list(REFLEXES)}")
    walker = Walker.of(body, cpg)
    return [REFLEXES[name](walker, gains[name]) if name in gains else REFLEXES[name](walker)
            for name in reflex_names(spec)]


__all__ = ["DEFAULT_REFLEXES", "REFLEXES", "GaitGated", "Reflex", "SensoryDelay", "SensoryFeedback", "Walker",
           "make_reflexes", "reflex_names"]
