"""The one definition of every convention in spinalcpg.

Every other module imports these names; none restates them.

Legs
    ``LEGS = ("FL", "FR", "RL", "RR")``: front-left, front-right, rear-left,
    rear-right. Every per-leg array in the package (phases, offsets, contacts,
    duty factors) is in this order. Robot models list their legs in other
    orders (the menagerie Go2: FR, FL, RR, RL; dm_control's quadruped: front
    left, front right, back right, back left); body adapters map by *name*.

Joints per leg (direct-joint robots)
    ``JOINTS_3 = ("abd", "hip", "knee")`` or ``JOINTS_4`` with ``"ankle"``;
    ``JOINTS_2 = ("hip", "knee")`` for two-joint legs (Gymnasium's Ant): no
    abduction, ``hip`` the fore-aft swing, ``knee`` the lift (flexion) joint.
    Command signs, identical for every leg (bodies mirror left and right):

    * ``abd`` +: abduction, the foot moves away from the body's midline.
    * ``hip`` +: retraction, the foot moves rearward (toward -x).
    * ``knee`` +: flexion, the foot is pulled up toward the hip.
    * ``ankle`` +: plantar flexion (push-off).

Channels per leg (tendon-driven robots)
    ``TENDON_CHANNELS = ("yaw", "lift", "extend")``.

    * ``yaw`` +: the foot moves away from the body's midline.
    * ``lift`` +: the foot is raised (leg flexed).
    * ``extend`` +: the foot moves rearward (the leg pushes back).

Frames and signs
    * Forward is +x of the robot's heading at reset; lateral is +y (left);
      up is +z.
    * Yaw is the heading angle about +z, counter-clockwise positive seen from
      above (right-handed), in radians, wrapped to (-pi, pi].
    * Yaw rate (the IMU's, and every commanded ``yaw_rate_dps``) is **+
      counter-clockwise** seen from above, i.e. + is a *left* turn (the sign of
      the heading's change): :data:`YAW_RATE_SIGN`.
    * Steering is in [-1, 1]; **+ turns right**, i.e. clockwise seen from
      above, i.e. a *negative* yaw rate (:data:`STEERING_YAW_SIGN`).
    * Phases are in radians, wrapped to [0, 2 pi). Gait offsets are fractions
      of a cycle in [0, 1).
"""

from __future__ import annotations

import math

import numpy as np

LEGS: tuple[str, ...] = ("FL", "FR", "RL", "RR")
N_LEGS: int = len(LEGS)

JOINTS_2: tuple[str, ...] = ("hip", "knee")
JOINTS_3: tuple[str, ...] = ("abd", "hip", "knee")
JOINTS_4: tuple[str, ...] = ("abd", "hip", "knee", "ankle")
TENDON_CHANNELS: tuple[str, ...] = ("yaw", "lift", "extend")

#: +1 for a left leg, -1 for a right leg (the sign of the leg's y in the trunk frame).
LEG_SIDE: np.ndarray = np.array([1.0, -1.0, 1.0, -1.0])
#: +1 for a front leg, -1 for a rear leg (the sign of the leg's x in the trunk frame).
LEG_FORE_AFT: np.ndarray = np.array([1.0, 1.0, -1.0, -1.0])

TWO_PI: float = 2.0 * np.pi
#: Standard gravity (m/s^2): weights, costs of transport, Froude numbers.
GRAVITY_MPS2: float = 9.81

#: The sign of the yaw rate of a counter-clockwise (left, seen from above) turn: the one
#: definition of the yaw-rate sign (IMU rates and ``yaw_rate_dps`` commands alike).
YAW_RATE_SIGN: float = 1.0
#: The sign of the yaw rate that a + steering makes: + steering turns right (clockwise), so -1.
STEERING_YAW_SIGN: float = -YAW_RATE_SIGN


def joint_names(joints_per_leg: int) -> tuple[str, ...]:
    """Return the per-leg joint names for ``joints_per_leg`` (2, 3 or 4).

    Raises:
        ValueError: if ``joints_per_leg`` is not 2, 3 or 4.
    """
    if joints_per_leg == 2:
        return JOINTS_2
    if joints_per_leg == 3:
        return JOINTS_3
    if joints_per_leg == 4:
        return JOINTS_4
    raise ValueError(f"joints_per_leg must be 2, 3 or 4, got {joints_per_leg!r}")


def command_index(leg: str, joint: str, joints_per_leg: int) -> int:
    """Index of ``(leg, joint)`` in a flat per-joint command vector.

    The layout is leg-major: ``[FL abd, FL hip, FL knee, FR abd, ...]``.

    Raises:
        ValueError: naming the leg or joint if it is unknown.
    """
    names = joint_names(joints_per_leg)
    if leg not in LEGS:
        raise ValueError(f"leg must be one of {LEGS}, got {leg!r}")
    if joint not in names:
        raise ValueError(f"joint must be one of {names}, got {joint!r}")
    return LEGS.index(leg) * joints_per_leg + names.index(joint)


def attitude_from_quaternion(quat: np.ndarray) -> tuple[float, float, float, float]:
    """The trunk's attitude from a MuJoCo ``[w, x, y, z]`` quaternion: ``(yaw, up_z, roll, pitch)``.

    * yaw: heading (rad, counter-clockwise about +z), the yaw of the body's x axis projected
      on the ground plane, well defined whatever the roll and pitch (never read it off ``w``);
    * up_z: z component of the body's up axis in the world frame (1 upright, -1 upside down);
    * roll, pitch: Z-Y-X Euler angles as an IMU gives them (rad): roll about the forward (+x)
      axis, + when the right side is down; pitch about the left (+y) axis, + when the nose is
      down; both 0 upright and level, pitch in [-pi/2, pi/2].

    See :func:`attitude_from_wxyz` (the same, from four floats).
    """
    return attitude_from_wxyz(*np.asarray(quat, dtype=float).tolist())


def attitude_from_wxyz(w: float, x: float, y: float, z: float) -> tuple[float, float, float, float]:
    """:func:`attitude_from_quaternion` of the unit quaternion ``w + xi + yj + zk`` given as four
    floats: one pass in Python floats, for the body's state read every control step."""
    xx_yy = x * x + y * y
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * xx_yy)
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    return yaw, 1.0 - 2.0 * xx_yy, roll, pitch


def yaw_from_quaternion(quat: np.ndarray) -> float:
    """Heading (rad, counter-clockwise about +z): see :func:`attitude_from_quaternion`."""
    return attitude_from_quaternion(quat)[0]


def up_z_from_quaternion(quat: np.ndarray) -> float:
    """z component of the body's up axis (1 upright, -1 upside down): see :func:`attitude_from_quaternion`."""
    return attitude_from_quaternion(quat)[1]


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Wrap an angle (rad) to (-pi, pi]; a float for a float."""
    if isinstance(angle, float):
        return math.pi - (math.pi - angle) % TWO_PI  # Python's % has the divisor's sign: [0, 2 pi)
    return np.pi - np.mod(np.pi - np.asarray(angle), TWO_PI)
