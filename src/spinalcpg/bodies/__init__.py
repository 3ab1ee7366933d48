"""Body adapters: one small module per robot, found through the registry (:mod:`spinalcpg.bodies.registry`).

=============== ======================================== ======================
name            model                                    command layout
=============== ======================================== ======================
``go2``         menagerie ``unitree_go2`` (torque motors  joints: [abd, hip, knee]
                turned into PD servos)                   per leg
``dm-quadruped`` dm_control suite quadruped (tendons,    tendons: [yaw, lift,
                position servos)                         extend] per leg
``ant``         Gymnasium's ``ant.xml`` (torque motors   joints: [hip, knee]
                turned into PD servos)                   per leg
=============== ======================================== ======================
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

from spinalcpg.bodies.registry import ROBOTS, Robot, get_robot, robot_names

if TYPE_CHECKING:
    from spinalcpg.bodies.base import BodyState, MujocoBody


def make_profile(robot: str, profile: dict | None = None):
    """The profile dataclass of ``robot`` from a dict of its fields (its defaults for None).

    Raises:
        ValueError: for an unknown robot, a profile that is not a dict, an unknown field, or a bad
            value (numbers only; booleans and strings are refused). The message starts with the field's name.
    """
    profile_type = get_robot(robot).profile_type
    if profile is None:
        return profile_type()
    if not isinstance(profile, dict):
        raise ValueError(f"body_profile must be an object of the {robot} profile's fields, got {profile!r}")
    names = [f.name for f in dataclasses.fields(profile_type)]
    unknown = sorted(set(profile) - set(names))
    if unknown:
        raise ValueError(f"{unknown[0]} is not a field of the {robot} body profile (fields: {', '.join(names)})")
    return profile_type(**profile)


def make_body(robot: str, profile: dict | None = None, **kwargs) -> MujocoBody:
    """Construct the body adapter of the registered robot ``robot``.

    Args:
        robot: a registered name (:func:`robot_names`: ``go2``, ``dm-quadruped``, ...).
        profile: the adapter's profile fields as a dict (e.g. the ``body_profile``
            a shipped or evolved cpg_config.json carries); the profile's defaults if None.
        **kwargs: further arguments of the adapter's constructor (``model=`` a compiled
            scene, see :mod:`spinalcpg.scenes`).

    Raises:
        ValueError: for an unknown robot name or a bad profile field (see :func:`make_profile`).
    """
    return get_robot(robot).body_type(profile=make_profile(robot, profile), **kwargs)


def __getattr__(name: str):
    # BodyState and MujocoBody import MuJoCo: only when asked for, so that reading the registry stays light.
    if name in ("BodyState", "MujocoBody"):
        from spinalcpg.bodies import base

        return getattr(base, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["ROBOTS", "BodyState", "MujocoBody", "Robot", "get_robot", "make_body", "make_profile", "robot_names"]
