"""Terrain caution: the careful gait while the trunk shakes or tilts, the fast one once the ground is calm."""

from __future__ import annotations

import numpy as np
import pytest

from spinalcpg.bodies.base import BodyState
from spinalcpg.brainstem.caution import (
    CARE_REFLEXES,
    CAREFUL_ENTRY_S,
    CAREFUL_GAIT,
    CautionGains,
    TerrainCaution,
)
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.gaits import GAIT_TRANSITION_S, GAITS
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.presets import careful_config
from spinalcpg.sim.loop import CPGStage, Signals

DT = 0.01
Z3 = np.zeros(3)


def _state(t: float, roll_rate: float = 0.0, pitch: float = 0.0, feet: int = 4) -> BodyState:
    return BodyState(time=t, position=Z3, yaw=0.0, up_z=1.0, height=0.3, linear_velocity=Z3, yaw_rate=0.0,
                     joint_positions=np.zeros(12), joint_velocities=np.zeros(12),
                     foot_contacts=np.arange(4) < feet, pitch=pitch, angular_velocity=np.array([roll_rate, 0.0, 0.0]))


def _run(caution: TerrainCaution, t0: float, seconds: float, **state) -> list[str | None]:
    return [caution(_state(t0 + i * DT, **state)).gait for i in range(round(seconds / DT))]


def test_a_walk_starts_careful_and_goes_fast_after_the_calm_time():
    caution = TerrainCaution("trot", DT, gains=CautionGains(calm_s=1.0))
    gaits = _run(caution, 0.0, 1.5)
    assert gaits[0] == CAREFUL_GAIT
    first_fast = gaits.index("trot")
    assert first_fast * DT == pytest.approx(1.0, abs=2 * DT)
    assert set(gaits[first_fast:]) == {"trot"}


def test_a_shaking_or_tilted_trunk_brings_care_back_and_each_return_waits_longer():
    gains = CautionGains(calm_s=0.5, backoff=3.0, settle_s=0.0)
    caution = TerrainCaution("trot", DT, gains=gains)
    _run(caution, 0.0, 1.0)
    assert not caution.careful
    assert _run(caution, 1.0, 0.3, roll_rate=3.0)[-1] == CAREFUL_GAIT  # shaken
    assert caution.calm_needed_s == pytest.approx(1.5)
    gaits = _run(caution, 1.3, 2.5)  # calm again: back after 1.5 s (plus the filter's decay)
    first_fast = gaits.index("trot")
    assert 1.5 + 0.5 <= first_fast * DT < 1.5 + 0.8  # the shake's filter decays below 0.78 rad/s in 0.67 s
    assert _run(caution, 3.8, 0.5, pitch=0.3)[-1] == CAREFUL_GAIT  # tilted (a slope)
    assert caution.calm_needed_s == pytest.approx(4.5)
    caution.reset()
    assert caution.careful and caution.calm_needed_s == gains.calm_s


def test_too_few_loaded_feet_give_up_the_fast_gait():
    """The support cue: the low-passed count of feet in contact falls below support_feet (ice: the feet skate)."""
    gains = CautionGains(calm_s=0.5, settle_s=0.0)
    caution = TerrainCaution("trot", DT, gains=gains)
    _run(caution, 0.0, 3.0, feet=2)  # a trot: two feet down, calm
    assert not caution.careful and caution.support == pytest.approx(2.0, abs=0.01)
    gaits = _run(caution, 3.0, 1.0, feet=1)  # one foot down from here
    first_careful = gaits.index(CAREFUL_GAIT)
    # 2 -> 1 feet with tau 0.5 s: below 1.45 after 0.5 ln(1 / 0.45) = 0.40 s
    assert first_careful * DT == pytest.approx(0.5 * np.log(1 / 0.45), abs=2 * DT)
    assert caution.calm_needed_s == pytest.approx(gains.calm_s * gains.backoff)
    off = TerrainCaution("trot", DT, gains=CautionGains(calm_s=0.5, settle_s=0.0, support_feet=0.0))
    _run(off, 0.0, 3.0, feet=2)
    assert set(_run(off, 3.0, 2.0, feet=0)) == {"trot"}  # 0: no support cue


def test_the_start_wobble_is_no_terrain_and_the_wrapped_gait_is_kept():
    inner = Drive(steering=0.4, gait="walk")
    caution = TerrainCaution("trot", DT, inner, CautionGains(calm_s=0.0, settle_s=0.5))
    assert caution(_state(0.0)).gait == "walk"  # no calm needed: fast at once, in the wrapped drive's gait
    assert caution(_state(0.2, roll_rate=5.0)) is inner  # shaken within settle_s: ignored
    drive = _run(caution, 0.6, 0.3, roll_rate=5.0)
    assert drive[-1] == CAREFUL_GAIT


def test_a_turn_raises_the_thresholds():
    gains = CautionGains(calm_s=0.0, settle_s=0.0)
    straight = TerrainCaution("trot", DT, Drive(), gains)
    turning = TerrainCaution("trot", DT, Drive(steering=-1.0), gains)
    for caution in (straight, turning):
        _run(caution, 0.0, 0.1)
    assert _run(straight, 0.1, 1.0, roll_rate=2.0)[-1] == CAREFUL_GAIT
    assert _run(turning, 0.1, 1.0, roll_rate=2.0)[-1] == "trot"  # 2 rad/s < 1.5 x (1 + 1.5)
    assert _run(turning, 1.1, 1.0, roll_rate=4.0)[-1] == CAREFUL_GAIT


def test_a_descent_slows_the_stride_a_climb_quickens_it_and_level_ground_leaves_it():
    def last_drive(pitch: float, **gains) -> Drive:
        caution = TerrainCaution("trot", DT, Drive(freq_scale=1.2), CautionGains(calm_s=0.0, settle_s=0.0, **gains))
        return [caution(_state(i * DT, pitch=pitch)) for i in range(100)][-1]
    defaults = CautionGains()
    assert last_drive(0.2).freq_scale == pytest.approx(1.2 * defaults.descent_cadence)  # nose down (+): a descent
    assert last_drive(-0.2).freq_scale == pytest.approx(1.2 * defaults.climb_cadence)  # nose up (-): a climb
    assert defaults.descent_cadence < 1.0 < defaults.climb_cadence
    assert last_drive(0.0).freq_scale == 1.2
    assert last_drive(0.1).freq_scale == 1.2 and last_drive(-0.1).freq_scale == 1.2  # below the 0.12 rad thresholds
    assert last_drive(0.2, descent_cadence=1.0).freq_scale == 1.2  # the brake off
    assert last_drive(-0.2, climb_cadence=1.0).freq_scale == 1.2  # the climb cadence off


def test_the_wrapped_controller_is_reset_and_called():
    class Counting:
        resets = calls = 0

        def reset(self):
            self.resets += 1

        def __call__(self, state):
            self.calls += 1
            return Drive(steering=-0.2)

    inner = Counting()
    caution = TerrainCaution("trot", DT, inner)
    drive = caution(_state(0.0))
    assert drive.steering == -0.2 and drive.gait == CAREFUL_GAIT and inner.calls == 1
    caution.reset()
    assert inner.resets == 2  # at construction and now


@pytest.mark.parametrize("field, value", [("shake_rps", 0.0), ("tilt_rad", -0.1), ("release", 1.5),
                                          ("backoff", 0.5), ("tau_s", 0.0), ("calm_s", float("nan"))])
def test_bad_gains_are_refused_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        CautionGains(**{field: value})


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="home_gait"):
        TerrainCaution("", DT)
    with pytest.raises(ValueError, match="dt"):
        TerrainCaution("trot", 0.0)
    with pytest.raises(ValueError, match="entry_s"):
        CPGStage(SpinalCPG(12, 3), DT, False, entry_s={"careful": -1.0})


def test_the_cpg_stage_enters_a_gait_in_its_own_time():
    trot = SpinalCPGConfig(phase_offsets=GAITS["trot"], frequency=2.0)
    careful = SpinalCPGConfig(phase_offsets=GAITS["trot"], frequency=3.0)
    cpg = SpinalCPG(12, 3, trot)
    stage = CPGStage(cpg, DT, False, {"trot": trot, CAREFUL_GAIT: careful}, entry_s={CAREFUL_GAIT: CAREFUL_ENTRY_S})
    signals = Signals(_state(0.0), Drive(gait=CAREFUL_GAIT), None, np.zeros(12), np.zeros(12))
    stage.reset()
    for _ in range(round(CAREFUL_ENTRY_S / DT) + 1):
        stage(signals)
    assert cpg.config.frequency == pytest.approx(3.0)  # there in CAREFUL_ENTRY_S
    signals.drive = Drive(gait="trot")
    for _ in range(round(CAREFUL_ENTRY_S / DT) + 1):
        stage(signals)
    assert 2.7 < cpg.config.frequency < 3.0  # back at the usual pace
    for _ in range(round(GAIT_TRANSITION_S / DT)):
        stage(signals)
    assert cpg.config.frequency == pytest.approx(trot.frequency)


def test_the_care_reflexes_are_registered_reflexes_off_by_default():
    from spinalcpg.reflexes import DEFAULT_REFLEXES, reflex_names

    assert reflex_names(CARE_REFLEXES) == CARE_REFLEXES and not set(CARE_REFLEXES) & set(DEFAULT_REFLEXES)


def test_the_go2_ships_a_careful_trot_for_its_default_trot_only():
    careful = careful_config("go2")
    assert careful is not None and careful.phase_offsets == tuple(GAITS["trot"])
    assert careful_config("go2", "walk") is None  # thresholds of the trot's own rocking
    assert careful_config("go2", variant="handtuned") is None  # another body
    assert careful_config("go2", config_path="my.json") is None  # a user's config: its own body
    assert careful_config("dm-quadruped") is None


@pytest.mark.usefixtures("go2_model")
def test_the_go2_walks_careful_on_rough_ground_and_fast_on_flat_ground():
    from spinalcpg.sim.conditions import Conditions, run_walk
    from spinalcpg.tasks.walk import walker_for

    runs = {}
    for terrain in ("flat", "rough:0.04"):
        conditions = Conditions(terrain=terrain)
        body, cpg, _ = walker_for("go2", conditions, 1)
        result = run_walk(body, cpg, conditions, 6.0, 1, careful=careful_config("go2"), record=True)
        runs[terrain] = result
        assert result.falls == 0
    flat, rough = runs["flat"].trace, runs["rough:0.04"].trace
    assert flat.gait_sequence() == [CAREFUL_GAIT, "trot"]  # the drive's named gait
    (t_careful, careful), (t_fast, fast) = flat.gait_changes()  # where each began: the calm time after settling
    assert (careful, fast) == (CAREFUL_GAIT, "trot") and t_careful < 0.05 and 2.0 < t_fast < 5.0
    assert rough.gait[-1] == CAREFUL_GAIT and "trot" not in rough.gait[100:]
    off = Conditions(caution=False)
    body, cpg, _ = walker_for("go2", off, 1)
    plain = run_walk(body, cpg, off, 6.0, 1, careful=careful_config("go2"), record=True)
    assert plain.trace.gait_sequence() == []  # nothing names a gait: the trot throughout


def test_a_cpg_walked_again_after_a_rollout_that_ended_careful_still_walks_its_fast_gait():
    # `spinalcpg walk --seeds N` walks one body and CPG seed after seed; a kick of 2 m/s throws the Go2
    # on seeds 100 and 101 alike (the fast trot, 3.55 s), and caution ends the first rollout careful
    from spinalcpg.sim.conditions import Conditions, run_walk
    from spinalcpg.tasks.walk import walker_for

    conditions = Conditions(kick_mps=2.0)
    alone = {}
    for seed in (100, 101):
        body, cpg, _ = walker_for("go2", conditions, seed)
        alone[seed] = run_walk(body, cpg, conditions, 5.0, seed, careful=careful_config("go2"))
    body, cpg, _ = walker_for("go2", conditions, 100)
    run_walk(body, cpg, conditions, 5.0, 100, careful=careful_config("go2"))
    assert cpg.config is not cpg.home_config  # it ended in the careful gait
    again = run_walk(body, cpg, conditions, 5.0, 101, careful=careful_config("go2"))
    assert alone[101].falls == 1  # the fast trot falls to this kick
    assert (again.falls, again.time_to_first_fall_s) == (alone[101].falls, alone[101].time_to_first_fall_s)
    assert again.mean_forward_speed_mps == pytest.approx(alone[101].mean_forward_speed_mps, abs=1e-9)
