import pytest

pytest.importorskip("mujoco_menagerie")

from spinalcpg.bodies import make_body  # noqa: E402
from spinalcpg.cpg import SpinalCPG  # noqa: E402
from spinalcpg.gaits import GAITS, gait_name  # noqa: E402
from spinalcpg.presets import default_config, preset_path, shipped_presets  # noqa: E402
from spinalcpg.simulation.rollout import run_rollout  # noqa: E402


def test_every_robot_ships_a_trot_with_provenance():
    shipped = shipped_presets()
    assert ("go2", "trot") in shipped and ("dm-quadruped", "trot") in shipped
    for robot, gait in shipped:
        config, meta = default_config(robot, gait)
        assert gait_name(config.phase_offsets) == gait
        assert meta["provenance"]["robot"] == robot and meta["provenance"]["gait"] == gait


def test_other_gaits_derive_from_the_trot():
    config, meta = default_config("go2", "bound")
    assert config.phase_offsets == GAITS["bound"]
    assert meta["derived_from"] == "go2_trot"
    with pytest.raises(ValueError, match="robot"):
        preset_path("cheetah", "trot")
    with pytest.raises(ValueError, match="gait"):
        default_config("go2", "canter")


@pytest.mark.parametrize("robot", ["go2", "dm-quadruped"])
def test_shipped_trot_walks_forward_from_the_first_step(robot):
    config, meta = default_config(robot, "trot")
    body = make_body(robot, profile=meta.get("body_profile"))
    result = run_rollout(body, SpinalCPG(body.n_commands, body.joints_per_leg, config), 4.0, seed=1,
                         perturbation=0.5)
    assert result.falls == 0
    assert result.mean_forward_speed_mps > 0.5
    assert result.lateral_drift_m < 0.1 * result.distance_m
