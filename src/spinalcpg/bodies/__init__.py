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

from spinalcpg.bodies.base import BodyState, MujocoBody

ROBOTS: tuple[str, ...] = ("go2", "dm-quadruped")


def make_body(robot: str, **kwargs) -> MujocoBody:
    """Construct the body adapter named ``robot`` (see :data:`ROBOTS`).

    Keyword arguments go to the adapter's constructor (e.g. ``profile=``).

    Raises:
        ValueError: for an unknown robot name.
    """
    if robot == "go2":
        from spinalcpg.bodies.go2 import Go2Body

        return Go2Body(**kwargs)
    if robot == "dm-quadruped":
        from spinalcpg.bodies.dm_quadruped import DmQuadrupedBody

        return DmQuadrupedBody(**kwargs)
    raise ValueError(f"robot must be one of {list(ROBOTS)}, got {robot!r}")


__all__ = ["ROBOTS", "BodyState", "MujocoBody", "make_body"]
