"""The CPG configurations shipped with the package, per robot and gait.

Files live in ``spinalcpg/data/<robot>_<gait>.json`` (our cpg_config format,
with their provenance in the metadata). :func:`default_config` is what
``spinalcpg walk`` uses when no ``--config`` is given.

Each shipped config was tuned or evolved together with a body profile (PD
gains, joint scales), stored in its metadata as ``body_profile``: a config
belongs with its profile, so build the pair with :func:`make_walker` (or pass
``profile=metadata["body_profile"]`` to :func:`spinalcpg.bodies.make_body`).
"""

from __future__ import annotations

import dataclasses
from importlib import resources
from pathlib import Path

from spinalcpg.bodies import ROBOTS, MujocoBody, make_body
from spinalcpg.config import SpinalCPGConfig
from spinalcpg.config_io import load_cpg_config
from spinalcpg.cpg import SpinalCPG
from spinalcpg.gaits import gait_offsets


def preset_path(robot: str, gait: str) -> Path | None:
    """Path of the shipped config for ``robot`` and ``gait``, or None if none is shipped."""
    if robot not in ROBOTS:
        raise ValueError(f"robot must be one of {list(ROBOTS)}, got {robot!r}")
    path = Path(str(resources.files("spinalcpg") / "data" / f"{robot}_{gait}.json"))
    return path if path.is_file() else None


def shipped_presets() -> list[tuple[str, str]]:
    """``(robot, gait)`` of every shipped config."""
    out = []
    for entry in (resources.files("spinalcpg") / "data").iterdir():
        name = Path(str(entry)).stem
        for robot in ROBOTS:
            if name.startswith(robot + "_"):
                out.append((robot, name[len(robot) + 1:]))
    return sorted(out)


def default_config(robot: str, gait: str = "trot") -> tuple[SpinalCPGConfig, dict]:
    """The shipped config for ``robot`` and ``gait``, and its metadata.

    If no config is shipped for that gait, the robot's trot config is used with
    the gait's offsets (metadata ``"derived_from"`` says so).

    Raises:
        ValueError: for an unknown robot or gait, or a robot without a trot config.
    """
    offsets = gait_offsets(gait)
    path = preset_path(robot, gait)
    if path is not None:
        return load_cpg_config(path)
    trot = preset_path(robot, "trot")
    if trot is None:
        raise ValueError(f"no shipped configuration for robot {robot!r}")
    config, meta = load_cpg_config(trot)
    config = dataclasses.replace(config, phase_offsets=tuple(float(o) for o in offsets))
    return config, {**meta, "derived_from": f"{robot}_trot", "gait": gait}


def make_walker(robot: str, gait: str = "trot", **body_kwargs) -> tuple[MujocoBody, SpinalCPG]:
    """The body and CPG of the shipped configuration for ``robot`` and ``gait``, matched.

    The body gets the profile stored with the config (``metadata["body_profile"]``),
    the CPG the config and the body's layout.

    Args:
        robot: ``"go2"`` or ``"dm-quadruped"``.
        gait: a gait name (see :func:`default_config`).
        **body_kwargs: further arguments of the body adapter (e.g. ``model=`` for a scene).
    """
    config, meta = default_config(robot, gait)
    body = make_body(robot, profile=meta.get("body_profile"), **body_kwargs)
    return body, SpinalCPG(body.n_commands, body.joints_per_leg, config)
