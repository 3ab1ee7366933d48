"""One scene builder for every robot: the robot's own model, plus terrain, a ball, friction and a payload.

:func:`make_scene_body` takes the registered robot's ``mujoco.MjSpec`` (the
robot on its flat floor, :meth:`spinalcpg.bodies.registry.Robot.model_spec`),
edits it as the :class:`Scene` asks, compiles it and builds the body adapter on
it, with the terrain's ground height, so that ``BodyState.height`` is the trunk's
height above the ground beneath it (and the fall test works on any terrain).

* terrain: a height field (:mod:`spinalcpg.scenes.terrains`); the model's floor
  plane is lowered under it.
* ball: a free sphere ``ball`` (joint ``ball_root``), radius :data:`BALL_RADIUS_M`
  (0.1 m) and mass :data:`BALL_MASS_KG` (0.3 kg), the reference project's ball,
  resting at ``ball_xy``. It rolls with a small rolling resistance (``condim`` 6,
  coefficient about 0.02: a rubber ball on a firm floor; without it a MuJoCo
  sphere rolls on for ever after any touch).
* friction: the sliding friction of the ground (floor and terrain); the ground's
  geoms get contact priority, so a foot meets exactly this coefficient.
* payload: a box of ``payload_kg`` welded to the trunk at its frame's origin (a child body ``payload``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from spinalcpg.bodies import MujocoBody, get_robot, make_profile
from spinalcpg.bodies.base import parse_ball_xy
from spinalcpg.params import check_number
from spinalcpg.scenes.terrains import Flat, parse_terrain

#: Radius of the ball (m), as in the reference project.
BALL_RADIUS_M: float = 0.1
#: Mass of the ball (kg), as in the reference project.
BALL_MASS_KG: float = 0.3
#: Sliding, torsional and rolling friction of the ball (-, m, m).
BALL_FRICTION: tuple[float, float, float] = (0.8, 0.005, 0.002)
#: Name of the ball's body (and geom) and of its free joint.
BALL_BODY: str = "ball"
BALL_JOINT: str = "ball_root"
#: Name of the terrain's height field and geom (dm_control's quadruped has an unused hfield "terrain").
TERRAIN_NAME: str = "scene_terrain"
#: Name of the payload body (welded to the trunk) and its geom.
PAYLOAD_GEOM: str = "payload"
#: Contact priority of the ground's geoms when a friction is set (above every robot geom's 0).
GROUND_PRIORITY: int = 1
#: Accepted ground friction range (sliding coefficient).
FRICTION_RANGE: tuple[float, float] = (0.05, 3.0)
#: Accepted payload range (kg).
PAYLOAD_RANGE_KG: tuple[float, float] = (0.0, 500.0)
_BALL_RGBA = (0.95, 0.45, 0.1, 1.0)
_PAYLOAD_HALF_SIZE_M = (0.06, 0.05, 0.02)


@dataclass(frozen=True)
class Scene:
    """What the world holds besides the robot.

    Attributes:
        terrain: a terrain object or its name (``"flat"``, ``"boxes:0.06"``, see
            :func:`spinalcpg.scenes.terrains.parse_terrain`); default flat.
        terrain_seed: seed of the terrain's random layout (boxes, rough); default 0.
        ball_xy: where a ball rests, ``(x, y)`` or ``"X,Y"`` (m, world), or None for no ball.
        friction: sliding friction of the ground, in [0.05, 3], or None to keep the model's.
        payload_kg: mass fixed on the trunk (kg, [0, 500]); default 0.
    """

    terrain: object = field(default_factory=Flat)
    terrain_seed: int = 0
    ball_xy: tuple[float, float] | None = None
    friction: float | None = None
    payload_kg: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.terrain, str):
            object.__setattr__(self, "terrain", parse_terrain(self.terrain))
        if not callable(getattr(self.terrain, "grid", None)):
            raise ValueError(f"terrain must be a terrain name or object, got {self.terrain!r}")
        seed = self.terrain_seed
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"terrain_seed must be a non-negative integer, got {seed!r}")
        if self.ball_xy is not None:
            object.__setattr__(self, "ball_xy", parse_ball_xy(self.ball_xy))
        if self.friction is not None:
            check_number("friction", self.friction, *FRICTION_RANGE)
        check_number("payload_kg", self.payload_kg, *PAYLOAD_RANGE_KG)

    @property
    def is_plain(self) -> bool:
        """Whether the scene is the robot model as shipped (flat, no ball, friction or payload)."""
        return (isinstance(self.terrain, Flat) and self.ball_xy is None and self.friction is None
                and self.payload_kg == 0.0)


def scene_spec(robot: str, scene: Scene) -> tuple[mujoco.MjSpec, object]:
    """The registered ``robot``'s spec edited for ``scene``, and the terrain's height grid (None if flat)."""
    entry = get_robot(robot)
    spec = entry.model_spec()
    floors = [g for g in spec.worldbody.geoms if g.type == mujoco.mjtGeom.mjGEOM_PLANE]
    grid = scene.terrain.grid(int(scene.terrain_seed))
    if grid is not None:
        grid.add_to(spec, TERRAIN_NAME, floors)
    if scene.friction is not None:
        for geom in spec.worldbody.geoms:
            geom.friction = [float(scene.friction), *list(geom.friction)[1:]]
            geom.priority = GROUND_PRIORITY
    if scene.payload_kg > 0.0:
        trunk = spec.body(entry.body_type.trunk_body)  # a welded child body: the trunk's own inertia stays
        load = trunk.add_body(name=PAYLOAD_GEOM, pos=[0.0, 0.0, 0.0])
        load.add_geom(name=PAYLOAD_GEOM, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(_PAYLOAD_HALF_SIZE_M),
                      mass=float(scene.payload_kg), contype=0, conaffinity=0, rgba=[0.2, 0.2, 0.8, 1.0])
    if scene.ball_xy is not None:
        x, y = scene.ball_xy
        ground = grid.height_at(x, y) if grid is not None else 0.0
        ball = spec.worldbody.add_body(name=BALL_BODY, pos=[x, y, ground + BALL_RADIUS_M])
        ball.add_freejoint(name=BALL_JOINT)
        ball.add_geom(name=BALL_BODY, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[BALL_RADIUS_M, 0.0, 0.0],
                      mass=BALL_MASS_KG, condim=6, friction=list(BALL_FRICTION), rgba=list(_BALL_RGBA))
    return spec, grid


def make_scene_body(robot: str, scene: Scene = Scene(), profile: dict | None = None,  # noqa: B008 -- frozen
                    **kwargs) -> MujocoBody:
    """The body adapter of ``robot`` in ``scene``.

    Args:
        robot: a registered robot name.
        scene: the :class:`Scene`; default flat ground and nothing else.
        profile: the body profile's fields (see :func:`spinalcpg.bodies.make_body`).
        **kwargs: further arguments of the adapter.

    Raises:
        ValueError: for an unknown robot or a bad scene or profile field.
        RuntimeError: if the robot's model cannot be loaded.
    """
    spec, grid = scene_spec(robot, scene)
    return body_on(robot, spec.compile(), grid, profile, **kwargs)


def body_on(robot: str, model: mujoco.MjModel, grid, profile: dict | None = None, **kwargs) -> MujocoBody:
    """The body adapter of ``robot`` on ``model``, a compiled :func:`scene_spec` (the adapter may modify
    it: pass a copy to keep it), standing on ``grid``, the scene's height grid (None: flat)."""
    body = get_robot(robot).body_type(profile=make_profile(robot, profile), model=model, **kwargs)
    if grid is not None:
        body.set_ground(grid.height_at)
    return body


@dataclass
class BallScene:
    """A body whose model holds the scene's ball.

    Attributes:
        body: the robot's body adapter (its model has the ball).
        ball_start_xy: where the ball rests after every reset (m, world x, y).
        ball_radius_m: the ball's radius (m).
    """

    body: MujocoBody
    ball_start_xy: tuple[float, float]
    ball_radius_m: float = BALL_RADIUS_M

    def __post_init__(self) -> None:
        m = self.body.model
        jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, BALL_JOINT)
        if jid < 0:
            raise ValueError(f"the {self.body.name} model has no ball joint named {BALL_JOINT!r}")
        self._qpos_adr = int(m.jnt_qposadr[jid])

    def ball_position(self) -> np.ndarray:
        """The ball's centre now, ``(x, y, z)`` (m, world)."""
        return self.body.data.qpos[self._qpos_adr : self._qpos_adr + 3].copy()


def make_ball_scene(robot: str, ball_xy, profile: dict | None = None, scene: Scene = Scene()) -> BallScene:  # noqa: B008
    """``robot`` with a ball resting at ``ball_xy`` (``(x, y)`` or ``"X,Y"``, m; the robot starts at
    the origin facing +x), in ``scene`` (its other fields: terrain, friction, payload)."""
    xy = parse_ball_xy(ball_xy)
    body = make_scene_body(robot, Scene(scene.terrain, scene.terrain_seed, xy, scene.friction, scene.payload_kg),
                           profile)
    return BallScene(body, xy)
