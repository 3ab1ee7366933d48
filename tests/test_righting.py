"""The righting reflex rights the Go2 from its back and from random starts; without it the Go2 stays down."""

import mujoco
import numpy as np
import pytest

from spinalcpg.bodies.base import BACK_START_ROLL_RAD
from spinalcpg.bodies.falls import righted
from spinalcpg.evolution.righting import RightingSearch, search_righting
from spinalcpg.parallel import SerialBackend
from spinalcpg.presets import build
from spinalcpg.reflexes import make_reflexes
from spinalcpg.reflexes.righting import RightingGains
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.sim.loop import ControlLoop, standard_stages

pytest.importorskip("mujoco_menagerie")


def _up_z_on_its_back(reflexes: str, seconds: float = 3.0) -> np.ndarray:
    body, cpg, _ = build("go2")
    loop = ControlLoop(body, standard_stages(body, cpg, reflexes=make_reflexes(reflexes, body, cpg)))
    loop.reset()
    body.data.qpos[3:7] = (0.0, 1.0, 0.0, 0.0)  # rolled half a turn: on its back
    body.data.qpos[2] = 0.3
    mujoco.mj_forward(body.model, body.data)
    return np.array([loop.step().up_z for _ in range(int(round(seconds / body.control_dt)))])


def test_the_go2_rolls_off_its_back_within_3_s_with_its_righting_program_and_stays_there_without():
    assert _up_z_on_its_back("righting").max() > 0.8
    assert _up_z_on_its_back("none").max() < -0.9


def test_most_random_starts_of_the_go2_are_righted_and_walk_on():
    conditions = Conditions(start="random", reflexes=("posture", "righting"))
    successes = 0
    for seed in range(8):
        body, cpg, _ = build("go2", scene=conditions.scene(seed))
        trace = run_walk(body, cpg, conditions, 4.0, seed, record=True).trace
        successes += righted(trace.time_s, trace.up_z, trace.position[:, 2], body.standing_height)
    assert successes >= 6  # 47 of 50 on seeds 0-49 (README); without the reflex 10 of 50


@pytest.mark.parametrize("robot", ["go2", "dm-quadruped", "ant"])
def test_a_back_start_lies_the_robot_on_its_back_clear_of_the_ground(robot):
    body, _, _ = build(robot)
    for seed in range(3):
        state = body.reset(np.random.default_rng(seed), start="back")
        assert state.up_z <= -np.cos(BACK_START_ROLL_RAD) + 1e-9
        floor = body._floor_geoms
        assert not any(a in floor or b in floor for a, b in body.data.contact.geom[: body.data.ncon].tolist())
    with pytest.raises(ValueError, match="rng"):
        body.reset(start="back")


def test_the_dm_quadruped_rolls_off_its_back_within_3_s_and_random_starts_are_righted():
    conditions = Conditions(start="back")
    for seed in range(2):
        body, cpg, _ = build("dm-quadruped", scene=conditions.scene(seed))
        trace = run_walk(body, cpg, conditions, 3.5, seed, record=True).trace
        assert righted(trace.time_s, trace.up_z, trace.position[:, 2], body.standing_height)
    random_start = Conditions(start="random")
    body, cpg, _ = build("dm-quadruped", scene=random_start.scene(0))  # lands on its back (without the reflex: stays)
    trace = run_walk(body, cpg, random_start, 4.0, 0, record=True).trace
    assert trace.up_z.min() < -0.9 and righted(trace.time_s, trace.up_z, trace.position[:, 2], body.standing_height)


def test_a_righting_search_writes_a_program_the_reflex_takes_and_refuses_bad_settings(tmp_path):
    out = tmp_path / "dm_righting.json"
    settings = RightingSearch(reach=2.0, starts=1, generations=1, popsize=4, seconds=3.5, start="back")
    best = search_righting("dm-quadruped", settings, SerialBackend(), out, start_from=RightingGains())
    assert out.exists() and best["generations"] == 1 and best["evaluations"] == 4 and best["start"] == "back"
    gains = RightingGains.from_program(best["righting"])
    assert gains.reach == 2.0 and 0.3 <= gains.period_s <= 2.5
    with pytest.raises(ValueError, match="popsize"):
        RightingSearch(popsize=2)
    with pytest.raises(ValueError, match="start"):
        RightingSearch(start="side")
    with pytest.raises(ValueError, match="deadline_s"):
        RightingSearch(seconds=4.0, deadline_s=5.0)


def test_a_shorter_deadline_counts_only_the_starts_righted_in_time():
    time_s = np.arange(0.0, 4.0, 0.01)
    up_z = np.where(time_s < 2.5, -0.9, 1.0)  # on its back, upright at 2.5 s
    height = np.full_like(time_s, 0.3)
    assert righted(time_s, up_z, height, 0.3)  # the figures' 3 s
    assert not righted(time_s, up_z, height, 0.3, deadline_s=2.0)
    assert righted(time_s, up_z, height, 0.3, deadline_s=2.6)
