"""Scenes: every terrain on every robot, the ground height the fall test reads, friction, payload, bad input."""

import mujoco
import numpy as np
import pytest

from spinalcpg.bodies import robot_names
from spinalcpg.scenes import Scene, make_scene_body, parse_terrain
from spinalcpg.scenes.builder import GROUND_PRIORITY, PAYLOAD_GEOM, TERRAIN_NAME
from spinalcpg.scenes.terrains import TERRAINS, Boxes, Rough, Slope, Stairs
from spinalcpg.scenes.terrains.grid import START_PAD_M

TERRAIN_CASES = ["boxes:0.06", "rough:0.04", "slope:15", "slope:-15", "stairs:0.05"]


@pytest.mark.parametrize("robot", robot_names())
@pytest.mark.parametrize("terrain", TERRAIN_CASES)
def test_every_terrain_builds_on_every_robot_and_the_robot_stands_on_it(robot, terrain):
    body = make_scene_body(robot, Scene(terrain=terrain, terrain_seed=3))
    m = body.model
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, TERRAIN_NAME) >= 0
    state = body.reset()
    assert state.height == pytest.approx(body.standing_height)
    for _ in range(50):
        body.step(np.zeros(body.n_commands))
    assert body.state().up_z > 0.9  # standing still on the start pad
    terrain = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, TERRAIN_NAME)
    touching = {int(g) for pair in body.data.contact.geom[: body.data.ncon] for g in pair}
    assert terrain in touching  # on the terrain, not on the floor beneath it


def test_grids_are_flat_on_the_start_pad_and_reach_their_height():
    for terrain in (Boxes(0.06), Rough(0.04), Stairs(0.05), Slope(15.0)):
        grid = terrain.grid(seed=1)
        assert grid.height_at(0.0, 0.0) == 0.0 and grid.height_at(0.5 * START_PAD_M, 0.0) == 0.0
    boxes = Boxes(0.06).grid(1)
    assert 0.05 < boxes.heights.max() <= 0.06 and boxes.heights.min() == 0.0
    rough = Rough(0.04).grid(1)
    assert rough.heights.min() == pytest.approx(-0.04, abs=0.01) or rough.heights.max() == pytest.approx(0.04)
    assert np.abs(rough.heights).max() == pytest.approx(0.04)
    assert Slope(15.0).grid(0).height_at(11.0, 2.0) == pytest.approx(10.0 * np.tan(np.radians(15.0)), rel=1e-6)
    assert Slope(-15.0).grid(0).height_at(11.0, 2.0) < -2.5
    # the hill goes on to the sides: a robot turning across it does not walk off a cliff at the grid's edge
    hill = Slope(15.0).grid(0)
    assert hill.height_at(30.0, 35.0) == hill.height_at(30.0, -35.0) == pytest.approx(hill.height_at(30.0, 0.0))
    assert Stairs(0.05).grid(0).height_at(1.0 + 2.5 * 0.3, 0.0) == pytest.approx(0.15)
    assert not np.array_equal(Boxes(0.06).grid(1).heights, Boxes(0.06).grid(2).heights)  # the seed lays them out


def test_the_body_reads_the_height_field_it_stands_on():
    body = make_scene_body("dm-quadruped", Scene(terrain="rough:0.05", terrain_seed=0))
    grid_height = body.ground_height
    d = body.data
    gid = np.zeros(1, np.int32)
    for x, y in ((3.0, 1.0), (7.3, -2.2), (20.05, 0.4)):
        top = mujoco.mj_ray(body.model, d, np.array([x, y, 5.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, gid)
        assert 5.0 - top == pytest.approx(grid_height(x, y), abs=0.004)


def test_friction_payload_and_ball():
    body = make_scene_body("go2", Scene(friction=0.3, payload_kg=15.0, ball_xy=(2.0, 1.0)))
    m = body.model
    world = np.flatnonzero(m.geom_bodyid == 0)
    assert np.all(m.geom_friction[world, 0] == 0.3) and np.all(m.geom_priority[world] == GROUND_PRIORITY)
    payload = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, PAYLOAD_GEOM)
    assert m.body_parentid[m.geom_bodyid[payload]] == body._trunk_id
    assert body.mass == pytest.approx(make_scene_body("go2").mass + 15.0 + 0.0)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "ball") >= 0


@pytest.mark.parametrize("text, message", [
    ("lava", "terrain must be one of"), ("boxes", "needs a number"), ("boxes:x", "needs a number"),
    ("boxes:-1", "height"), ("rough:0", "height"), ("slope:0", "must not be 0"), ("slope:60", "angle"),
    ("flat:1", "takes no value"), (3, "must be a string"),
])
def test_bad_terrains_are_refused_naming_the_value(text, message):
    with pytest.raises(ValueError, match=message):
        parse_terrain(text)


@pytest.mark.parametrize("field, value", [("friction", 0.0), ("friction", True), ("payload_kg", -1.0),
                                          ("terrain_seed", -2), ("ball_xy", "a,b")])
def test_bad_scene_fields_are_refused_naming_them(field, value):
    with pytest.raises(ValueError, match=field):
        Scene(**{field: value})


def test_terrain_registry_names_every_module():
    assert set(TERRAINS) == {"flat", "boxes", "rough", "slope", "stairs"}
    assert str(parse_terrain("boxes:0.1")) == "boxes:0.1" and str(parse_terrain("flat")) == "flat"
