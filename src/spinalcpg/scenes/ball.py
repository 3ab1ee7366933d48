"""Scenes with a ball: a body whose model holds a free ball, and where to read it.

* ``go2``: the menagerie ``unitree_go2`` scene (parsed into a ``mujoco.MjSpec``
  with ``mujoco_menagerie.get("unitree_go2").spec()``) plus a free ball body
  ``ball`` (joint ``ball_root``) added to the world body, then compiled and
  given to :class:`~spinalcpg.bodies.go2.Go2Body` (``model=``). The ball is the
  reference project's: radius 0.1 m, mass 0.3 kg. MuJoCo fills the ``home``
  keyframe's missing ball coordinates from the ball body's position, so every
  reset puts the ball back where the scene placed it, at rest.
* ``dm-quadruped``: dm_control's quadruped arena with its own ball
  (``DmQuadrupedBody(with_ball=True)``, radius 0.15 m), moved to the asked
  position at every reset.

The ball rolls with a small rolling resistance (``condim`` 6): a rubber ball on
a firm floor, rolling-resistance coefficient about 0.02 (0.002 m lever arm for
the 0.1 m ball); without it a MuJoCo sphere rolls on for ever after any touch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from spinalcpg.bodies import ROBOTS, MujocoBody, make_body
from spinalcpg.bodies.base import parse_ball_xy

#: Radius of the Go2 scene's ball (m), as in the reference project.
BALL_RADIUS_M = 0.1
#: Mass of the Go2 scene's ball (kg), as in the reference project.
BALL_MASS_KG = 0.3
#: Sliding, torsional and rolling friction of the ball (-, m, m).
BALL_FRICTION = (0.8, 0.005, 0.002)
#: Name of the ball's body and of its free joint in every ball scene.
BALL_BODY = "ball"
BALL_JOINT = "ball_root"
_BALL_RGBA = (0.95, 0.45, 0.1, 1.0)


@dataclass
class BallScene:
    """A body whose model holds a free ball.

    Attributes:
        body: the robot's body adapter (its model has the ball).
        ball_start_xy: where the ball rests after every reset (m, world x, y).
        ball_radius_m: the ball's radius (m).
    """

    body: MujocoBody
    ball_start_xy: tuple[float, float]
    ball_radius_m: float

    def __post_init__(self) -> None:
        m = self.body.model
        jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, BALL_JOINT)
        if jid < 0:
            raise ValueError(f"the {self.body.name} model has no ball joint named {BALL_JOINT!r}")
        self._qpos_adr = int(m.jnt_qposadr[jid])

    def ball_position(self) -> np.ndarray:
        """The ball's centre now, ``(x, y, z)`` (m, world)."""
        return self.body.data.qpos[self._qpos_adr : self._qpos_adr + 3].copy()


def go2_ball_model(ball_xy, radius_m: float = BALL_RADIUS_M, mass_kg: float = BALL_MASS_KG) -> mujoco.MjModel:
    """The menagerie Go2 scene with a free ball resting at ``ball_xy`` (m), compiled.

    Args:
        ball_xy: the ball's resting position ``(x, y)`` (m, world).
        radius_m: ball radius (m), > 0; default 0.1.
        mass_kg: ball mass (kg), > 0; default 0.3.

    Raises:
        ValueError: for a bad position, radius or mass.
        RuntimeError: if the menagerie Go2 cannot be found (names MENAGERIE_ROOT).
    """
    x, y = parse_ball_xy(ball_xy)
    for name, value in (("radius_m", radius_m), ("mass_kg", mass_kg)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    spec = _go2_spec()
    ball = spec.worldbody.add_body(name=BALL_BODY, pos=[x, y, radius_m])
    ball.add_freejoint(name=BALL_JOINT)
    ball.add_geom(
        name=BALL_BODY, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius_m, 0.0, 0.0], mass=mass_kg,
        condim=6, friction=list(BALL_FRICTION), rgba=list(_BALL_RGBA),
    )
    return spec.compile()


def make_ball_scene(robot: str, ball_xy, profile: dict | None = None) -> BallScene:
    """The robot named ``robot`` (:data:`spinalcpg.bodies.ROBOTS`) with a ball resting at ``ball_xy`` (m).

    Args:
        robot: ``"go2"`` or ``"dm-quadruped"``.
        ball_xy: ``(x, y)`` or ``"X,Y"`` (m, world; the robot starts at the origin facing +x).
        profile: the body's profile fields (see :func:`spinalcpg.bodies.make_body`).

    Raises:
        ValueError: for an unknown robot or a bad position; RuntimeError if the model cannot be loaded.
    """
    xy = parse_ball_xy(ball_xy)
    if robot == "go2":
        body = make_body("go2", profile=profile, model=go2_ball_model(xy))
        return BallScene(body, xy, BALL_RADIUS_M)
    if robot == "dm-quadruped":
        from spinalcpg.bodies.dm_quadruped import BALL_RADIUS as DM_BALL_RADIUS

        body = make_body("dm-quadruped", profile=profile, with_ball=True, ball_xy=xy)
        return BallScene(body, xy, DM_BALL_RADIUS)
    raise ValueError(f"ball scenes exist for go2 and dm-quadruped (of {list(ROBOTS)}), got {robot!r}")


def _go2_spec() -> mujoco.MjSpec:
    try:
        import mujoco_menagerie

        return mujoco_menagerie.get("unitree_go2").spec()
    except Exception as exc:  # noqa: BLE001 -- any failure means the same thing to the user
        raise RuntimeError(
            "the Unitree Go2 scene could not be parsed via mujoco_menagerie.get('unitree_go2').spec(): "
            f"{type(exc).__name__}: {exc}. Set MENAGERIE_ROOT to a folder that contains unitree_go2/."
        ) from exc
