"""dm_control's quadruped Move rewards, as the judge module scores our walks with them."""

import numpy as np
import pytest

from spinalcpg.tasks.judges import (
    MAX_RETURN,
    RUN_SPEED_MPS,
    WALK_SPEED_MPS,
    episode_return,
    gymnasium_ant_return,
    judged_walk,
    move_rewards,
)


def test_the_move_reward_is_upright_times_speed_as_dm_control_defines_it():
    up = np.ones(3)
    np.testing.assert_allclose(move_rewards(up, np.array([0.5, 2.0, 0.0]), WALK_SPEED_MPS), [1.0, 1.0, 0.5])
    # run: 0.5 at a standstill (the margin is the speed), 0.75 at half the speed, 1 from the speed on
    np.testing.assert_allclose(move_rewards(up, np.array([0.0, 2.5, 6.0]), RUN_SPEED_MPS), [0.5, 0.75, 1.0])
    # upright is (1 + up_z) / 2: nothing on its back, half on its side
    np.testing.assert_allclose(move_rewards(np.array([-1.0, 0.0]), np.full(2, 1.0), WALK_SPEED_MPS), [0.0, 0.5])
    assert episode_return(np.ones(7)) == MAX_RETURN and episode_return(np.zeros(7)) == 0.0
    with pytest.raises(ValueError, match="speed_mps"):
        move_rewards(up, up, 0.0)
    with pytest.raises(ValueError, match="one shape"):
        move_rewards(up, np.ones(2), WALK_SPEED_MPS)


def test_a_judged_dm_quadruped_episode_rights_itself_and_earns_the_walk_reward():
    result = judged_walk("dm-quadruped", 0, seconds=6.0)  # seed 0 lands on its back and is righted
    assert result["righted_s"] is not None and result["righted_s"] < 3.0
    assert 0.0 <= result["run"] <= result["walk"] <= MAX_RETURN
    assert result["walk"] > 600.0  # on its back for ~2 s of 6 (reward 0 to 0.5), walking at > 0.5 m/s after (1)


def test_the_ant_cpg_walks_gymnasiums_own_ant_further_and_earns_more_than_standing_still():
    walked, stood = gymnasium_ant_return(0), gymnasium_ant_return(0, "zero")
    assert walked["steps"] == stood["steps"] == 1000  # neither episode ends unhealthy
    assert walked["x_m"] > 20.0 and abs(stood["x_m"]) < 1.0
    assert walked["return"] > stood["return"] + 300.0
    with pytest.raises(ValueError, match="policy"):
        gymnasium_ant_return(0, "random")
