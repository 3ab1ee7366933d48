import pytest

pytest.importorskip("mujoco_menagerie")

from spinalcpg.bodies import make_body  # noqa: E402
from spinalcpg.cpg.gaits import GAITS, gait_name  # noqa: E402
from spinalcpg.cpg.network import SpinalCPG  # noqa: E402
from spinalcpg.presets import (  # noqa: E402
    MANEUVERING_VARIANT,
    default_config,
    maneuvering_variant,
    preset_path,
    shipped_presets,
)
from spinalcpg.sim.rollout import run_rollout  # noqa: E402


def test_every_robot_ships_a_trot_with_provenance_and_its_body_profile():
    shipped = shipped_presets()
    assert {("go2", "trot", None), ("dm-quadruped", "trot", None), ("ant", "trot", None)} <= set(shipped)
    assert ("go2", "trot", "handtuned") in shipped
    for robot, gait, variant in shipped:
        config, meta = default_config(robot, gait, variant)
        assert gait_name(config.phase_offsets) == gait
        assert meta["provenance"]["robot"] == robot and meta["provenance"]["gait"] == gait
        assert "body_profile" in meta  # a config always travels with the profile it was tuned on
        make_body(robot, profile=meta["body_profile"])  # and the profile is valid


def test_learn_prefers_the_maneuvering_variant_where_shipped():
    assert maneuvering_variant("go2") == MANEUVERING_VARIANT
    assert maneuvering_variant("go2", "walk") == MANEUVERING_VARIANT  # derived from its trot
    assert maneuvering_variant("dm-quadruped") is None
    with pytest.raises(ValueError, match="variant 'nimble'"):
        default_config("go2", "trot", "nimble")


def test_a_gait_a_variant_does_not_ship_derives_from_its_trot():
    config, meta = default_config("go2", "bound", "robust")
    assert config.phase_offsets == GAITS["bound"]
    assert meta["derived_from"] == "go2_trot-robust"
    with pytest.raises(ValueError, match="robot"):
        preset_path("cheetah", "trot")
    with pytest.raises(ValueError, match="gait"):
        default_config("go2", "canter")


@pytest.mark.parametrize(("robot", "variant"), [("go2", None), ("go2", "handtuned"), ("dm-quadruped", None),
                                                ("ant", None)])
def test_shipped_trot_walks_forward_from_the_first_step(robot, variant):
    config, meta = default_config(robot, "trot", variant)
    body = make_body(robot, profile=meta.get("body_profile"))
    result = run_rollout(body, SpinalCPG(body.n_commands, body.joints_per_leg, config), 4.0, seed=1,
                         perturbation=0.5)
    assert result.falls == 0
    assert result.mean_forward_speed_mps > 0.5
    assert result.lateral_drift_m < 0.1 * result.distance_m
