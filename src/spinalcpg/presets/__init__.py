"""The CPG configurations shipped with the package, per robot and gait.

Files live in ``spinalcpg/presets/data/<robot>_<gait>.json`` (our cpg_config format,
with their provenance in the metadata). :func:`default_config` is what
``spinalcpg walk`` uses when no ``--config`` is given.

Each shipped config was tuned or evolved together with a body profile (PD
gains, joint scales), stored in its metadata as ``body_profile``: a config
belongs with its profile, so build the pair with :func:`make_walker` (or pass
``profile=metadata["body_profile"]`` to :func:`spinalcpg.bodies.make_body`).

A config calibrated for velocity commands carries its map in ``metadata.velocity_map``
(:mod:`spinalcpg.brainstem.velocity_map`; written by ``spinalcpg calibrate``):
:func:`velocity_map` reads it.
"""

from __future__ import annotations

import dataclasses
from importlib import resources
from pathlib import Path

from spinalcpg.bodies import ROBOTS, MujocoBody, make_body, make_profile
from spinalcpg.brainstem.gait_choice import GaitLadder, Repertoire
from spinalcpg.brainstem.velocity_map import VelocityMap
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import GAITS, gait_offsets
from spinalcpg.cpg.io import load_cpg_config
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.scenes import Scene, make_scene_body

#: The variant ``learn`` prefers where a robot ships it: the hand-tuned Go2 trot (1.66 m/s), the
#: rhythm the spiking actor imitates best (its #14 figures were measured on it). ``fetch`` and the
#: Gymnasium envs run the default (evolved) trot, which turns harder (+-120 deg/s at full steering).
MANEUVERING_VARIANT = "handtuned"
#: The variant of the trot that terrain caution walks in (:mod:`spinalcpg.brainstem.caution`).
CAREFUL_VARIANT = "careful"


def preset_path(robot: str, gait: str, variant: str | None = None) -> Path | None:
    """Path of the shipped config for ``robot``, ``gait`` and ``variant``, or None if none is shipped.

    Files are named ``<robot>_<gait>.json``, variants ``<robot>_<gait>-<variant>.json``.
    """
    if robot not in ROBOTS:
        raise ValueError(f"robot must be one of {list(ROBOTS)}, got {robot!r}")
    name = f"{robot}_{gait}" + (f"-{variant}" if variant else "")
    path = Path(str(resources.files("spinalcpg.presets") / "data" / f"{name}.json"))
    return path if path.is_file() else None


def shipped_presets() -> list[tuple[str, str, str | None]]:
    """``(robot, gait, variant)`` of every shipped config (variant None for the default one)."""
    out = []
    for entry in (resources.files("spinalcpg.presets") / "data").iterdir():
        name = Path(str(entry)).stem
        for robot in ROBOTS:
            if name.startswith(robot + "_"):
                gait, _, variant = name[len(robot) + 1:].partition("-")
                out.append((robot, gait, variant or None))
    return sorted(out, key=lambda row: (row[0], row[1], row[2] or ""))


def default_config(robot: str, gait: str = "trot", variant: str | None = None) -> tuple[SpinalCPGConfig, dict]:
    """The shipped config for ``robot`` and ``gait`` (and ``variant``), and its metadata.

    If no config is shipped for that gait, the robot's trot config (of the same
    variant) is used with the gait's offsets (metadata ``"derived_from"`` says so).

    Raises:
        ValueError: for an unknown robot, gait or variant, or a robot without a trot config.
    """
    offsets = gait_offsets(gait)
    path = preset_path(robot, gait, variant)
    if path is not None:
        return load_cpg_config(path)
    trot = preset_path(robot, "trot", variant)
    if trot is None:
        what = f"variant {variant!r} of robot {robot!r}" if variant else f"robot {robot!r}"
        raise ValueError(f"no shipped configuration for {what}")
    config, meta = load_cpg_config(trot)
    config = dataclasses.replace(config, phase_offsets=tuple(float(o) for o in offsets))
    return config, {**meta, "derived_from": trot.stem, "gait": gait}


def maneuvering_variant(robot: str, gait: str = "trot") -> str | None:
    """:data:`MANEUVERING_VARIANT` if ``robot`` ships it (for ``gait`` or its trot), else None."""
    if preset_path(robot, gait, MANEUVERING_VARIANT) or preset_path(robot, "trot", MANEUVERING_VARIANT):
        return MANEUVERING_VARIANT
    return None


def resolve_config(robot: str, gait: str | None, config_path: str | None,
                   variant: str | None = None) -> tuple[SpinalCPGConfig, dict, str]:
    """The CPG config the options ask for, its metadata, and a one-line description of its origin.

    A ``metadata.body_profile`` of a ``config_path`` file is checked against ``robot``'s profile
    here (ValueError naming the file and the field); ``variant`` and ``config_path`` exclude
    each other.
    """
    if config_path is not None:
        if variant is not None:
            raise ValueError(f"--variant {variant} names a shipped config: it and --config exclude each other")
        config, meta = load_cpg_config(config_path)
        if "body_profile" in meta:
            try:
                make_profile(robot, meta["body_profile"])
            except ValueError as exc:
                field = str(exc).split(" ", 1)[0]
                raise ValueError(f"{config_path}: field 'metadata.body_profile.{field}': {exc}") from None
        source = str(config_path)
        if gait is not None:
            config = dataclasses.replace(config, phase_offsets=tuple(gait_offsets(gait).tolist()))
            source += f" with {gait} offsets"
        return config, meta, source
    config, meta = default_config(robot, gait or "trot", variant)
    origin = meta.get("provenance", {}).get("method", "shipped")
    name = f"{robot} {gait or 'trot'}" + (f" {variant}" if variant else "")
    source = f"shipped {name} ({origin})"
    if "derived_from" in meta:
        source = f"shipped {meta['derived_from']} with {gait} offsets"
    return config, meta, source


def velocity_map(robot: str, gait: str | None = None, config_path: str | None = None,
                 variant: str | None = None) -> VelocityMap:
    """The calibrated :class:`~spinalcpg.brainstem.velocity_map.VelocityMap` of the config the options name.

    Raises:
        ValueError: if that config has none (a config with another gait's offsets has none
            either: the map was measured on the gait it was calibrated with), or it is malformed
            (naming the file and the field).
    """
    config, meta, source = resolve_config(robot, gait, config_path, variant)
    if "velocity_map" not in meta or "derived_from" in meta or (config_path is not None and gait is not None):
        raise ValueError(f"the config ({source}) has no velocity map (metadata.velocity_map): "
                         f"make one with spinalcpg calibrate")
    return _stored_map(meta, source)


def _stored_map(meta: dict, source: str) -> VelocityMap:
    """The velocity map in a config's metadata; ValueError naming ``source`` and the field if malformed."""
    try:
        return VelocityMap.from_dict(meta["velocity_map"], "metadata.velocity_map")
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None


def careful_config(robot: str, gait: str | None = None, config_path: str | None = None,
                   variant: str | None = None) -> SpinalCPGConfig | None:
    """The careful gait of terrain caution for the config the options name, or None.

    It is the robot's shipped ``<robot>_trot-careful.json`` (:data:`CAREFUL_VARIANT`), for the
    robot's shipped default trot (``gait`` None or ``"trot"``, no ``config_path``, no ``variant``)
    when its ``metadata.body_profile`` is the careful one's (the body cannot change its servos to
    change gait). None otherwise: caution's thresholds are the trot's own rocking (other gaits
    rock the trunk more), and a user's config is another body's.
    """
    path = preset_path(robot, "trot", CAREFUL_VARIANT)
    if path is None or gait not in (None, "trot") or config_path is not None or variant is not None:
        return None
    careful, careful_meta = load_cpg_config(path)
    _, meta = default_config(robot, "trot")
    return careful if meta.get("body_profile") == careful_meta.get("body_profile") else None


def make_cpg(body: MujocoBody, config: SpinalCPGConfig) -> SpinalCPG:
    """A CPG of the body's layout (4 x 3 commands: joints, or tendon channels)."""
    return SpinalCPG(body.n_commands, body.joints_per_leg, config)


def build(robot: str, gait: str | None = None, config_path: str | None = None, variant: str | None = None,
          scene: Scene | None = None, **body_kwargs) -> tuple[MujocoBody, SpinalCPG, str]:
    """(body, cpg, config source) for the options, in ``scene`` (:mod:`spinalcpg.scenes`) if given.

    A config whose metadata carries a ``body_profile`` (shipped configs do) sets
    the body's profile too.
    """
    config, meta, source = resolve_config(robot, gait, config_path, variant)
    if scene is None:
        body = make_body(robot, profile=meta.get("body_profile"), **body_kwargs)
    else:
        body = make_scene_body(robot, scene, meta.get("body_profile"), **body_kwargs)
    return body, make_cpg(body, config), source


def make_walker(robot: str, gait: str = "trot", variant: str | None = None,
                **body_kwargs) -> tuple[MujocoBody, SpinalCPG]:
    """The body and CPG of the shipped configuration for ``robot`` and ``gait``, matched.

    The body gets the profile stored with the config (``metadata["body_profile"]``),
    the CPG the config and the body's layout (see :func:`build`, which also takes a file).

    Args:
        robot: a registered robot name (:func:`spinalcpg.bodies.robot_names`).
        gait: a gait name (see :func:`default_config`).
        variant: a shipped variant (e.g. :data:`MANEUVERING_VARIANT`), or None for the default.
        **body_kwargs: further arguments of the body adapter (e.g. ``model=`` for a scene).
    """
    body, cpg, _ = build(robot, gait, None, variant, **body_kwargs)
    return body, cpg


#: The gaits ``--gait auto`` climbs through, slowest first; then the fastest of :data:`FAST_GAITS`
#: whose map goes faster than the trot's (those a robot ships for its body, with a velocity map).
AUTO_GAITS: tuple[str, ...] = ("walk", "trot")
#: The gaits beyond the trot, as animals gallop or bound at the highest speeds.
FAST_GAITS: tuple[str, ...] = ("gallop", "bound")


def gait_repertoire(robot: str, hip_height_m: float, variant: str | None = None) -> Repertoire:
    """The robot's gait repertoire: every gait it ships a config of for the same body.

    A gait's shipped config joins when its ``metadata.body_profile`` is the trot's (the
    body cannot change gait by changing its servos). The ladder (:class:`GaitLadder`) is made
    of the :data:`AUTO_GAITS` that joined and carry a velocity map, then the fastest of the
    :data:`FAST_GAITS` whose map's top speed beats the last one's, changing at the Froude
    speeds of ``hip_height_m`` (m; the body's :attr:`~spinalcpg.bodies.base.MujocoBody.standing_height`),
    each moved down to what the slower gait reaches.

    Raises:
        ValueError: for an unknown robot or variant, or if no ladder gait has a map.
    """
    shipped = {g: default_config(robot, g, variant) for g in GAITS if preset_path(robot, g, variant) is not None}
    _, trot_meta = shipped["trot"] if "trot" in shipped else default_config(robot, "trot", variant)
    configs, maps = {}, {}
    for gait, (config, meta) in shipped.items():
        if meta.get("body_profile") != trot_meta.get("body_profile"):
            continue
        configs[gait] = config
        if "velocity_map" in meta:
            maps[gait] = _stored_map(meta, f"shipped {robot} {gait}")
    climb = [g for g in AUTO_GAITS if g in maps]
    if not climb:
        raise ValueError(f"robot {robot!r} ships no gait of {list(AUTO_GAITS)} with a velocity map for its body")
    faster = [g for g in FAST_GAITS if g in maps and maps[g].top_speed_mps > maps[climb[-1]].top_speed_mps]
    if faster:
        climb.append(max(faster, key=lambda g: maps[g].top_speed_mps))
    ladder = GaitLadder.from_froude(tuple(climb), hip_height_m, {g: maps[g].top_speed_mps for g in climb})
    return Repertoire(configs, maps, ladder)
