"""Body adapters: one small module per robot, selected by name.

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

from spinalcpg.bodies.base import BodyState, MujocoBody

ROBOTS: tuple[str, ...] = ("go2", "dm-quadruped", "ant")


def make_body(robot: str, profile: dict | None = None, **kwargs) -> MujocoBody:
    """Construct the body adapter named ``robot`` (see :data:`ROBOTS`).

    Args:
        robot: ``"go2"``, ``"dm-quadruped"`` or ``"ant"``.
        profile: the adapter's profile fields as a dict (e.g. the ``body_profile``
            a shipped or evolved cpg_config.json carries); the profile's defaults if None.
        **kwargs: further arguments of the adapter's constructor.

    Raises:
        ValueError: for an unknown robot name or a bad profile field.
    """
    if robot == "go2":
        from spinalcpg.bodies.go2 import Go2Body as body_class
        from spinalcpg.bodies.go2 import Go2Profile as profile_class
    elif robot == "dm-quadruped":
        from spinalcpg.bodies.dm_quadruped import DmQuadrupedBody as body_class
        from spinalcpg.bodies.dm_quadruped import DmQuadrupedProfile as profile_class
    elif robot == "ant":
        from spinalcpg.bodies.ant import AntBody as body_class
        from spinalcpg.bodies.ant import AntProfile as profile_class
    else:
        raise ValueError(f"robot must be one of {list(ROBOTS)}, got {robot!r}")
    if profile is not None:
        try:
            kwargs["profile"] = profile_class(**profile)
        except TypeError as exc:
            raise ValueError(f"bad {robot} body profile {profile!r}: {exc}") from None
    return body_class(**kwargs)


__all__ = ["ROBOTS", "BodyState", "MujocoBody", "make_body"]
