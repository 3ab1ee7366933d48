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
``--reflexes`` takes ``all``, ``none``, ``default`` (the robot's: :func:`default_reflexes`)
or a comma-separated list of names (``default`` among them: the defaults and the others named);
:func:`make_reflexes` builds them for a body and its CPG. ``none`` gives exactly the open-loop commands.
"""

from __future__ import annotations

from collections.abc import Mapping

from spinalcpg.bodies.registry import find_robot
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
#: The reflexes on by default (``--reflexes default``) on a robot whose registry entry names none
#: (:attr:`spinalcpg.bodies.registry.Robot.reflexes`; the Go2's): those that helped somewhere without costing
#: flat speed or turning on the shipped trots (``spinalcpg robustness --ablation``; README, "Reflexes").
DEFAULT_REFLEXES: tuple[str, ...] = ("posture", "sway", "righting")


def default_reflexes(robot: str | None = None) -> tuple[str, ...]:
    """The reflexes ``default`` stands for on ``robot``: its registry entry's
    (:attr:`~spinalcpg.bodies.registry.Robot.reflexes`), else :data:`DEFAULT_REFLEXES` (also for None or a
    body not in the registry)."""
    entry = find_robot(robot)
    return entry.reflexes if entry is not None and entry.reflexes else DEFAULT_REFLEXES


def reflex_spec(spec) -> tuple[str, ...]:
    """``spec`` (``"all"``, ``"none"``, ``"default"``, ``"a,b"`` or a sequence of names) checked and made a
    tuple of names, ``"default"`` kept as a name of its own until a robot resolves it (:func:`reflex_names`).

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
    if not isinstance(spec, (list, tuple)):
        raise ValueError(f"reflexes must be all, none, default or names from {list(REFLEXES)}, got {spec!r}")
    for name in spec:
        if name != "default" and name not in REFLEXES:
            raise ValueError(f"reflexes must be all, none, default or names from {list(REFLEXES)}, got {name!r}")
    return tuple(spec)


def reflex_names(spec, robot: str | None = None) -> tuple[str, ...]:
    """The names ``spec`` asks for on ``robot`` (see :func:`reflex_spec`), in the registry's order, each once;
    ``default``, alone or in a list, stands for :func:`default_reflexes` of ``robot`` (``"default,support"``:
    the defaults and ``support``).

    Raises:
        ValueError: naming an unknown reflex and the known ones.
    """
    names = tuple(n for name in reflex_spec(spec) for n in (default_reflexes(robot) if name == "default" else (name,)))
    return tuple(n for n in REFLEXES if n in names)


def make_reflexes(spec, body, cpg, gains: Mapping[str, object] | None = None) -> list[Reflex]:
    """The reflexes ``spec`` names (see :func:`reflex_names`; ``default``: ``body``'s), built for ``body``, ``cpg``.

    ``gains``: reflex name -> its gains object (e.g. ``{"righting": RightingGains(...)}``), for those
    not to be built with their defaults; a name that is not a reflex is a ValueError.
    """
    gains = dict(gains or {})
    for name in gains:
        if name not in REFLEXES:
            raise ValueError(f"gains: {name!r} is not a reflex; the reflexes are {list(REFLEXES)}")
    walker = Walker.of(body, cpg)
    return [REFLEXES[name](walker, gains[name]) if name in gains else REFLEXES[name](walker)
            for name in reflex_names(spec, body.name)]


__all__ = ["DEFAULT_REFLEXES", "REFLEXES", "GaitGated", "Reflex", "SensoryDelay", "SensoryFeedback", "Walker",
           "default_reflexes", "make_reflexes", "reflex_names", "reflex_spec"]
