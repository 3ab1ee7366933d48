"""Body adapters: one small module per robot, selected by name.

=============== ======================================== ======================
name            model                                    command layout
=============== ======================================== ======================
``go2``         menagerie ``unitree_go2`` (torque motors  joints: [abd, hip, knee]
                turned into PD servos)                   per leg
``dm-quadruped`` dm_control suite quadruped (tendons,    tendons: [yaw, lift,
                position servos)                         extend] per leg
=============== ======================================== ======================
"""

from __future__ import annotations

import dataclasses

from spinalcpg.bodies.base import BodyState, MujocoBody

ROBOTS: tuple[str, ...] = ("go2", "dm-quadruped")


def make_body(robot: str, profile: dict | None = None, **kwargs) -> MujocoBody:
    """Construct the body adapter named ``robot`` (see :data:`ROBOTS`).

    Args:
        robot: ``"go2"`` or ``"dm-quadruped"``.
        profile: the adapter's profile fields as a dict (e.g. the ``body_profile``
            a shipped or evolved cpg_config.json carries); the profile's defaults if None.
        **kwargs: further arguments of the adapter's constructor.

    Raises:
        ValueError: for an unknown robot name or a bad profile field (see :func:`make_profile`).
    """
    body_class, _ = _classes(robot)
    if profile is not None:
        kwargs["profile"] = make_profile(robot, profile)
    return body_class(**kwargs)


def make_profile(robot: str, profile: dict):
    """The profile object of ``robot`` from a dict of its fields (no model is loaded).

    Raises:
        ValueError: for an unknown robot, a profile that is not a dict, an unknown field,
            or a bad value (numbers only; booleans and strings are refused). The message
            starts with the field's name.
    """
    _, profile_class = _classes(robot)
    if not isinstance(profile, dict):
        raise ValueError(f"body_profile must be an object of the {robot} profile's fields, got {profile!r}")
    names = [f.name for f in dataclasses.fields(profile_class)]
    unknown = sorted(set(profile) - set(names))
    if unknown:
        raise ValueError(f"{unknown[0]} is not a field of the {robot} body profile (fields: {', '.join(names)})")
    return profile_class(**profile)


def _classes(robot: str):
    """(body class, profile class) of ``robot``."""
    if robot == "go2":
        from spinalcpg.bodies.go2 import Go2Body, Go2Profile

        return Go2Body, Go2Profile
    if robot == "dm-quadruped":
        from spinalcpg.bodies.dm_quadruped import DmQuadrupedBody, DmQuadrupedProfile

        return DmQuadrupedBody, DmQuadrupedProfile
    raise ValueError(f"robot must be one of {list(ROBOTS)}, got {robot!r}")


__all__ = ["ROBOTS", "BodyState", "MujocoBody", "make_body", "make_profile"]
