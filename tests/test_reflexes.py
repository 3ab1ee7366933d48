"""Each reflex answers its stimulus with the right sign; --reflexes none is the open loop exactly."""

import math

import numpy as np
import pytest

from spinalcpg.bodies import ROBOTS, make_body
from spinalcpg.bodies.base import BodyState
from spinalcpg.conventions import LEG_SIDE
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.reflexes import DEFAULT_REFLEXES, REFLEXES, SensoryDelay, Walker, make_reflexes, reflex_names
from spinalcpg.reflexes.base import GaitGated, HillRelief
from spinalcpg.reflexes.load import LoadFeedback
from spinalcpg.reflexes.posture import Posture, PostureGains
from spinalcpg.reflexes.righting import Righting, RightingGains, RightingPose
from spinalcpg.reflexes.stumble import Stumble
from spinalcpg.reflexes.support import Support, SupportGains
from spinalcpg.reflexes.sway import Sway, SwayGains
from spinalcpg.sim.loop import Signals

WEIGHT_N = 150.0
LEFT, RIGHT = LEG_SIDE > 0, LEG_SIDE < 0
FRONT, REAR = np.array([True, True, False, False]), np.array([False, False, True, True])


def _walker(phases=(0.0, 0.0, 0.0, 0.0), abd_roll_axis=None) -> Walker:
    cpg = SpinalCPG(12, 3, SpinalCPGConfig(duty_factor=0.5))
    cpg.reset(list(phases))
    return Walker(dt=0.01, n_commands=12, per_leg=3, length_slot=2, swing_slot=1, abd_slot=0,
                  weight_n=WEIGHT_N, cpg=cpg, height_m=0.3, abd_roll_axis=abd_roll_axis)


def _signals(**state) -> Signals:
    z3 = np.zeros(3)
    fields = dict(time=0.0, position=z3, yaw=0.0, up_z=1.0, height=0.3, linear_velocity=z3, yaw_rate=0.0,
                  joint_positions=np.zeros(12), joint_velocities=np.zeros(12), foot_contacts=np.zeros(4, bool))
    fields.update(state)
    if "foot_forces" in state:
        fields["foot_contacts"] = state["foot_forces"] > 0
    command = np.zeros(12)
    return Signals(BodyState(**fields), Drive(), None, command, command)


def _legs(command: np.ndarray, slot: int) -> np.ndarray:
    return command.reshape(4, 3)[:, slot]


def test_an_adapting_posture_reflex_answers_a_tilt_but_lets_a_held_one_go():
    reflex = Posture(_walker(), PostureGains(adapt_s=1.0))
    corrections = []
    for _ in range(400):  # 4 s held at 0.2 rad of pitch (a hill)
        signals = _signals(pitch=0.2)
        reflex(signals)
        corrections.append(np.abs(signals.command).max())
    assert corrections[0] > 0.1 and corrections[-1] == 0.0  # inside the deadband once adapted
    reflex.reset()  # a reset forgets the reference
    fresh = _signals(pitch=0.2)
    reflex(fresh)
    assert np.abs(fresh.command).max() == pytest.approx(corrections[0])
    level = Posture(_walker())  # adapt_s 0: levels against gravity however long the tilt lasts
    held = [_signals(pitch=0.2) for _ in range(400)]
    for signals in held:
        level(signals)
    assert np.abs(held[-1].command).max() == pytest.approx(corrections[0], rel=0.05)


def test_a_climb_turns_posture_and_sway_down_and_a_descent_does_not():
    def held(reflex, seconds: float, **state) -> list[float]:
        out = []
        for _ in range(round(seconds / 0.01)):
            signals = _signals(**state)
            reflex(signals)
            out.append(float(np.abs(signals.command).max()))
        return out

    climb = held(Posture(_walker()), 4.0, pitch=-0.2)  # nose up, held: a 11 deg climb
    assert climb[0] > 0.1 and climb[-1] == 0.0  # corrected at once, off once the pitch is sustained
    assert held(Posture(_walker()), 0.2, pitch=-0.2)[-1] > 0.1  # a brief nose-up is still a disturbance
    assert held(Posture(_walker()), 4.0, pitch=0.2)[-1] > 0.1  # downhill: whole
    assert held(Posture(_walker(), PostureGains(hill_off_rad=0.0)), 4.0, pitch=-0.2)[-1] > 0.1  # relief off
    rocking = {"pitch": -0.2, "angular_velocity": np.array([3.0, 0.0, 0.0])}
    assert held(_sway(), 4.0, **rocking)[-1] == 0.0  # on a climb the trot's rocking is no push
    assert held(_sway(), 0.2, **rocking)[-1] > 0.0
    relief = HillRelief(0.01, 0.15)
    assert relief(-0.05) == 1.0 and relief.pitch == pytest.approx(-0.05 * (1 - np.exp(-0.01)))


def test_a_gait_gated_reflex_acts_only_in_its_gaits_and_keeps_following_the_senses():
    gated = GaitGated(Support(_walker()), {"careful"})
    assert gated.name == "support"
    loaded = dict(foot_forces=np.full(4, WEIGHT_N))  # twice the robot's weight on the feet: a payload
    for _ in range(100):  # 1 s in the fast gait: no correction, but the load filter follows
        signals = _signals(**loaded)
        gated(signals)
        assert signals.command is signals.cpg_command
    assert gated.reflex.load_ratio > 1.8
    careful = _signals(**loaded)
    careful.drive = Drive(gait="careful")
    gated(careful)
    assert np.all(_legs(careful.command, 2) < 0)  # at once: every leg longer under the load
    gated.reset()
    assert gated.reflex.load_ratio == 1.0
    feeding = GaitGated(LoadFeedback(_walker()), {"careful"})
    touch = _signals(foot_forces=np.array([60.0, 0.0, 0.0, 0.0]))
    assert feeding.phase_shift(touch) is None
    assert feeding.feeds and not gated.feeds  # the loop feeds the oscillators only from those that do


def test_posture_lengthens_the_sinking_side_and_end_and_steps_toward_the_fall():
    reflex = Posture(_walker())
    rolled = _signals(roll=0.2)  # right side down
    reflex(rolled)
    length, abd = _legs(rolled.command, 2), _legs(rolled.command, 0)
    assert np.all(length[RIGHT] < 0) and np.all(length[LEFT] > 0)  # right legs longer (knee extends)
    assert np.all(abd[RIGHT] > 0) and np.all(abd[LEFT] < 0)  # feet toward the fall (right)
    pitched = _signals(pitch=0.2)  # nose down
    reflex(pitched)
    length = _legs(pitched.command, 2)
    assert np.all(length[FRONT] < 0) and np.all(length[REAR] > 0)
    spinning = _signals(angular_velocity=np.array([1.0, 0.0, 0.0]))  # rolling right-side down
    reflex(spinning)
    assert np.all(_legs(spinning.command, 2)[RIGHT] < 0)
    assert np.abs(rolled.cpg_command).max() == 0.0  # the CPG's own command untouched
    for steering in (0.25, -0.5, 1.0):  # a turn's lean is wanted: off from |steering| 0.25 (relief 4)
        turning = _signals(roll=0.2)
        turning.drive = Drive(steering=steering)
        reflex(turning)
        assert turning.command is turning.cpg_command
    gentle = _signals(roll=0.2)
    gentle.drive = Drive(steering=0.1)  # turned down by 1 - 4 x 0.1, not off
    reflex(gentle)
    assert 0.0 < np.abs(gentle.command).max() < np.abs(rolled.command).max()


def test_load_feedback_advances_an_early_touchdown_and_holds_a_loaded_late_stance():
    # stance centre is phase 0 for duty factor 0.5; late swing is just before -pi/2
    walker = _walker(phases=(-1.9, 1.2, 0.0, 3.0))
    reflex = LoadFeedback(walker)
    loaded = np.array([0.5, 0.5, 0.5, 0.0]) * WEIGHT_N
    shift = reflex.phase_shift(_signals(foot_forces=loaded))
    assert shift[0] > 0  # FL touched down in late swing: advanced into stance
    assert shift[1] < 0  # FR loaded late in stance: held back
    assert shift[2] == pytest.approx(0.0, abs=1e-12)  # RL mid-stance: no change
    assert shift[3] == 0.0  # RR unloaded: no change
    assert reflex.phase_shift(_signals()) is None


def test_stumble_lifts_a_blocked_swing_foot_higher_and_slows_its_swing():
    walker = _walker(phases=(2.5, 0.0, 0.0, 0.0))  # FL mid-swing (stance is |phase| <= pi/2)
    reflex = Stumble(walker)
    blocked = _signals(foot_forces=np.array([30.0, 0.0, 0.0, 0.0]))
    shift = reflex.phase_shift(blocked)
    reflex(blocked)
    assert reflex.fired == 1 and shift[0] < 0 and np.all(shift[1:] == 0)
    assert _legs(blocked.command, 2)[0] > 0.3 and np.all(_legs(blocked.command, 2)[1:] == 0)
    stance = Stumble(_walker(phases=(0.3, 0.0, 0.0, 0.0)))  # the same contact in stance is just support
    assert stance.phase_shift(_signals(foot_forces=np.array([30.0, 0.0, 0.0, 0.0]))) is None


def test_righting_runs_only_when_tipped_over_and_takes_its_pose_from_the_attitude():
    back = RightingPose.from_values((0.0, 3.0, 0.0, 4.0, 0.0, -1.0))  # front and rear legs alike
    side = RightingPose.from_values((1.0, -1.0, 0.0, 0.0, -0.5, 0.5))
    gains = RightingGains(reach=4.0, back=back, side=side, rock=RightingPose())
    reflex = Righting(_walker(), gains)
    upright = _signals()
    reflex(upright)
    assert not reflex.active and upright.command is upright.cpg_command and upright.command_limit == 1.0
    on_right_side = _signals(up_z=0.299, roll=math.pi / 2)  # roll +: the right side is the lower one
    reflex(on_right_side)
    assert reflex.active and on_right_side.command_limit == 4.0
    length, abd = _legs(on_right_side.command, 2), _legs(on_right_side.command, 0)
    # the side pose (to 1e-3: up_z just below on_up_z), the lower legs long and wide
    np.testing.assert_allclose(length, np.where(RIGHT, -0.5, 0.5), atol=2e-3)
    np.testing.assert_allclose(abd, np.where(RIGHT, 1.0, -1.0), atol=4e-3)
    on_its_back = _signals(up_z=-1.0, roll=math.pi / 2)  # the lower side was fixed when it started
    reflex(on_its_back)
    assert np.all(_legs(on_its_back.command, 1)[LEFT] == 4.0) and np.all(_legs(on_its_back.command, 1)[RIGHT] == 0)
    reflex(_signals(up_z=0.95))
    assert not reflex.active
    reflex.reset()
    on_left_side = _signals(up_z=0.0, roll=-math.pi / 2)
    reflex(on_left_side)
    assert np.all(_legs(on_left_side.command, 0)[LEFT] > 0) and np.all(_legs(on_left_side.command, 0)[RIGHT] < 0)


def test_a_righting_pose_sets_front_and_rear_legs_apart_and_six_numbers_set_both():
    pose = RightingPose(swing_lower=1.0, swing_lower_rear=-2.0, length_upper_rear=0.5)
    reflex = Righting(_walker(), RightingGains(reach=3.0, back=pose, side=pose, rock=RightingPose()))
    tipped = _signals(up_z=-1.0, roll=math.pi / 2)  # the right side is the lower one
    reflex(tipped)
    swing, length = _legs(tipped.command, 1), _legs(tipped.command, 2)
    np.testing.assert_allclose(swing, np.where(RIGHT, np.where(FRONT, 1.0, -2.0), 0.0))
    np.testing.assert_allclose(length, np.where(LEFT & REAR, 0.5, 0.0))
    both = RightingPose.from_values((0.1, 0.2, 0.3, 0.4, 0.5, 0.6))
    assert both.values() == (0.1, 0.2, 0.3, 0.4, 0.5, 0.6) * 2
    with pytest.raises(ValueError, match="12 numbers"):
        RightingPose.from_values((1.0, 2.0))


def test_a_tilted_robot_holds_its_standing_pose_until_it_is_level_enough_to_step():
    for up_z, stands in ((0.5, True), (0.79, True), (0.81, False), (1.0, False)):
        reflex = Righting(_walker(), RightingGains(on_up_z=0.3, stand_up_z=0.8))  # a new run: walking at once
        signals = _signals(up_z=up_z)
        signals.command = np.full(12, 0.5)
        reflex(signals)
        assert not reflex.active
        assert np.all(signals.command == 0.0) if stands else np.all(signals.command == 0.5)
    off = Righting(_walker(), RightingGains(on_up_z=0.3, stand_up_z=0.3))  # the stand turned off
    signals = _signals(up_z=0.5)
    off(signals)
    assert signals.command is signals.cpg_command
    with pytest.raises(ValueError, match="stand_up_z"):
        RightingGains(on_up_z=0.3, stand_up_z=0.2)


def test_after_a_stand_the_gait_comes_back_in_over_resume_s():
    walker = _walker()
    reflex = Righting(walker, RightingGains(stand_up_z=0.8, resume_s=0.05))  # 5 control steps of 0.01 s
    tilted = _signals(up_z=0.5)
    tilted.command = np.full(12, 0.5)
    reflex(tilted)
    assert np.all(tilted.command == 0.0) and reflex.resume == 0.0
    shares = []
    for _ in range(7):
        level = _signals(up_z=0.95)
        level.command = np.full(12, 0.5)
        reflex(level)
        shares.append(float(level.command[0]) / 0.5)
    np.testing.assert_allclose(shares, [0.2, 0.4, 0.6, 0.8, 1.0, 1.0, 1.0])
    fresh = Righting(walker, RightingGains())  # a run that starts level steps at once
    level = _signals(up_z=1.0)
    fresh(level)
    assert level.command is level.cpg_command


def test_a_stand_that_does_not_level_the_trunk_ends_in_the_program():
    walker = _walker()
    reflex = Righting(walker, RightingGains(stand_up_z=0.8, stand_max_s=0.05, reach=2.0))
    limits = []
    for _ in range(8):
        resting = _signals(up_z=0.64, roll=1.0)  # resting on its side in the standing pose
        reflex(resting)
        limits.append(resting.command_limit)
    assert limits[:5] == [1.0] * 5 and reflex.active and limits[-1] == 2.0  # the program after 0.05 s
    with pytest.raises(ValueError, match="stand_max_s"):
        RightingGains(stand_max_s=0.0)


def test_the_righting_rock_has_a_quadrature_part_a_quarter_period_ahead():
    period = 0.8
    gains = RightingGains(period_s=period, back=RightingPose(), side=RightingPose(),
                          rock=RightingPose(swing_lower=1.0, swing_lower_rear=1.0),
                          rock_cos=RightingPose(swing_upper=1.0, swing_upper_rear=1.0))
    walker = _walker()
    reflex = Righting(walker, gains)
    swings = []
    for _ in range(int(round(0.25 * period / walker.dt)) + 1):  # from the start to a quarter period
        tipped = _signals(up_z=-1.0, roll=math.pi / 2)  # the right side is the lower one
        reflex(tipped)
        swings.append(_legs(tipped.command, 1))
    first, quarter = swings[0], swings[-1]
    np.testing.assert_allclose(first[RIGHT], 0.0, atol=1e-12)  # sin(0): the lower legs' rock at 0
    np.testing.assert_allclose(first[LEFT], 1.0)  # cos(0): the upper legs' quadrature rock at its peak
    np.testing.assert_allclose(quarter[RIGHT], 1.0, atol=1e-9)
    np.testing.assert_allclose(quarter[LEFT], 0.0, atol=1e-9)


def test_a_righting_program_is_checked_and_every_robot_has_a_valid_one():
    gains = RightingGains(reach=3.0, period_s=1.5, rock_cos=RightingPose(swing_lower=0.25))
    assert len(gains.program()) == 50 and RightingGains.from_program(gains.program()) == gains
    # the older form: 6 numbers a pose (front and rear legs alike), no rock_cos
    older = (3.0, 1.5, *(v for name in ("back", "side", "rock") for v in getattr(gains, name).values()[:6]))
    legacy = RightingGains.from_program(older)
    assert legacy.rock == gains.rock and legacy.back == gains.back and legacy.rock_cos == RightingPose()
    with pytest.raises(ValueError, match="50 numbers"):
        RightingGains.from_program((1.0, 2.0))
    with pytest.raises(ValueError, match="reach"):
        RightingGains(reach=0.5)
    with pytest.raises(ValueError, match="abd_lower"):
        RightingPose(abd_lower=float("nan"))
    for robot in ROBOTS:
        assert RightingGains.for_robot(robot).reach >= 1.0


def test_make_reflexes_takes_gains_by_name_and_refuses_an_unknown_name():
    body = make_body("dm-quadruped")
    cpg = SpinalCPG(body.n_commands, 3)
    gains = RightingGains(reach=2.0)
    (reflex,) = make_reflexes("righting", body, cpg, {"righting": gains})
    assert reflex.gains is gains
    with pytest.raises(ValueError, match="'rightng' is not a reflex"):
        make_reflexes("righting", body, cpg, {"rightng": gains})


def test_support_lengthens_the_legs_under_load_and_leans_into_a_slope():
    reflex = Support(_walker())
    heavy = _signals(foot_forces=np.full(4, WEIGHT_N / 2))  # twice the robot's weight on the feet
    for _ in range(300):
        reflex(heavy)
    assert np.all(_legs(heavy.command, 2) < -0.15)
    reflex.reset()
    uphill = _signals(pitch=-0.25)
    for _ in range(300):
        reflex(uphill)
    assert np.all(_legs(uphill.command, 1) > 0.1)  # feet rearward: the trunk leans forward


def test_support_leans_further_in_only_beyond_the_climb_pitch():
    def lean(pitch: float, **gains) -> np.ndarray:
        reflex = Support(_walker(), SupportGains(**gains))
        for _ in range(300):  # the low-passed pitch settles; a fresh command each step
            signals = _signals(pitch=pitch)
            reflex(signals)
        return _legs(signals.command, 1)
    steep, gentle = -0.3, -0.1
    # gentle: below climb_pitch_rad (0.12) the climb lean adds nothing
    np.testing.assert_allclose(lean(gentle), lean(gentle, climb_lean_gain=0.0))
    extra = lean(steep) - lean(steep, climb_lean_gain=0.0)  # steep: 1.7 x (0.3 - 0.12) further rearward
    np.testing.assert_allclose(extra, SupportGains().climb_lean_gain * (0.3 - 0.12), rtol=0.05)
    assert np.all(lean(0.3) == lean(0.3, climb_lean_gain=0.0))  # a descent: no climb lean


def _sway(**gains) -> Sway:
    # FL and RR in stance (|phase| <= pi/2 at duty factor 0.5), FR and RL in mid-swing
    return Sway(_walker(phases=(0.0, 3.0, 3.0, 0.0), abd_roll_axis=np.ones(4)), SwayGains(**gains))


def test_sway_answers_a_fast_roll_with_the_hips_against_it_and_lifts_the_leading_swing_feet():
    reflex = _sway()
    stance = np.array([True, False, False, True])
    # pushed to the left: the trunk rolls left (w < 0) over the stance feet FL and RR, which stand still
    pushed = _signals(angular_velocity=np.array([-3.0, 0.0, 0.0]), foot_forces=np.where(stance, 80.0, 0.0))
    reflex(pushed)
    assert reflex.lateral_velocity == pytest.approx(0.3 * 3.0)  # -h (qd + w): moving left at 0.9 m/s
    abd, length = _legs(pushed.command, 0), _legs(pushed.command, 2)
    assert np.all(abd[LEFT] < 0) and np.all(abd[RIGHT] > 0)  # every foot to the right: the hips roll it back
    assert length[0] < 0 and length[3] > 0  # stance: the sinking (left) side extends, the right one shortens
    assert length[2] > 0 and length[1] < 0  # swing: the left foot (toward the motion) lifts, the right lowers
    assert np.abs(pushed.cpg_command).max() == 0.0  # the CPG's own command untouched
    mirrored = _sway()
    other = _signals(angular_velocity=np.array([3.0, 0.0, 0.0]), foot_forces=np.where(stance, 80.0, 0.0))
    mirrored(other)
    np.testing.assert_allclose(_legs(other.command, 0), -abd)


def test_sway_waits_for_a_push_holds_then_lets_go_and_yields_to_steering():
    reflex = _sway(hold_s=0.05)
    sway = _signals(angular_velocity=np.array([1.0, 0.0, 0.0]))  # the gait's own roll: below the trigger
    reflex(sway)
    assert sway.command is sway.cpg_command
    reflex(_signals(angular_velocity=np.array([2.0, 0.0, 0.0])))  # a push
    after = []
    for _ in range(8):
        signals = _signals(angular_velocity=np.array([0.5, 0.0, 0.0]))
        reflex(signals)
        after.append(signals.command is not signals.cpg_command)
    assert after == [True] * 4 + [False] * 4  # on for hold_s (5 steps of 10 ms, the trigger's own included)
    turning = _signals(angular_velocity=np.array([3.0, 0.0, 0.0]))
    turning.drive = Drive(steering=0.25)  # a turn's roll is wanted: off from |steering| 0.25
    reflex(turning)
    assert turning.command is turning.cpg_command
    # legs without an abduction hinge along the roll axis (the Ant, tendons): nothing to act with
    flat_hips = Sway(_walker())
    rolled = _signals(angular_velocity=np.array([3.0, 0.0, 0.0]))
    flat_hips(rolled)
    assert rolled.command is rolled.cpg_command
    with pytest.raises(ValueError, match="trigger"):
        SwayGains(trigger=0.0)


def test_a_braked_drive_turns_sway_down_in_proportion_and_a_halt_turns_it_off():
    pushed = np.array([-3.0, 0.0, 0.0])
    corrections = {}
    for amp in (1.0, 0.5, 0.0):
        signals = _signals(angular_velocity=pushed, foot_forces=np.full(4, 80.0))
        signals.drive = Drive(amp_scale=amp)
        _sway()(signals)
        corrections[amp] = signals.command - signals.cpg_command
    assert np.abs(corrections[1.0]).max() > 0.5
    np.testing.assert_allclose(corrections[0.5], 0.5 * corrections[1.0])  # the brake's 0.5: half the answer
    assert np.abs(corrections[0.0]).max() == 0.0  # standing still: the reflex does not step for the robot


def test_sway_leaves_a_righting_roll_alone_until_the_trunk_has_been_upright_a_while():
    reflex = _sway(upright_settle_s=0.05)
    rolling = np.array([-3.0, 0.0, 0.0])
    answered = []
    for up_z in (0.2, 0.9, 0.9, 0.9, 0.9, 0.9, 0.9):  # down, rolled over onto its feet, upright (steps of 10 ms)
        signals = _signals(angular_velocity=rolling, up_z=up_z, foot_forces=np.full(4, 80.0))
        reflex(signals)
        answered.append(signals.command is not signals.cpg_command)
    assert answered == [False] * 6 + [True]  # the roll's own rate is no push until 0.05 s upright have passed
    standing = _sway()  # a walk that starts upright answers at once, and a tilt short of a fall too
    for up_z in (1.0, 0.5):
        pushed = _signals(angular_velocity=rolling, up_z=up_z, foot_forces=np.full(4, 80.0))
        standing(pushed)
        assert pushed.command is not pushed.cpg_command
    with pytest.raises(ValueError, match="upright_up_z"):
        SwayGains(upright_up_z=0.2)


def test_sensory_delay_shows_the_state_of_whole_steps_ago():
    delay = SensoryDelay(0.04, 0.01)
    seen = []
    for k in range(8):
        signals = _signals(time=0.01 * k)
        delay(signals)
        seen.append(signals.state.time)
    assert seen[:4] == [0.0] * 4 and seen[4:] == pytest.approx([0.0, 0.01, 0.02, 0.03])


def test_reflex_names_parse_and_refuse_unknown_names():
    assert reflex_names("none") == () and reflex_names("all") == tuple(REFLEXES)
    assert reflex_names("posture, load") == ("load", "posture")  # the registry's order
    assert reflex_names("default") == DEFAULT_REFLEXES
    assert reflex_names("default,support") == tuple(n for n in REFLEXES if n in (*DEFAULT_REFLEXES, "support"))
    assert reflex_names(["sway", "default"]) == DEFAULT_REFLEXES  # each once
    with pytest.raises(ValueError, match="reflexes must be"):
        reflex_names("posture,wings")


def test_default_stands_for_each_robots_own_defaults():
    for name, entry in ROBOTS.items():
        # every registry entry names known reflexes, each once and in the registry's order
        assert reflex_names(entry.reflexes or "none") == entry.reflexes, name
        assert reflex_names("default", name) == (entry.reflexes or DEFAULT_REFLEXES)
    assert reflex_names("default", "go2") == DEFAULT_REFLEXES
    assert "support" in reflex_names("default", "dm-quadruped") and "support" not in reflex_names("default", "go2")
    assert reflex_names("default", "no-such-body") == DEFAULT_REFLEXES
    assert reflex_names("default,load", "dm-quadruped") == ("load", *reflex_names("default", "dm-quadruped"))


def test_conditions_keep_default_until_a_robot_resolves_it():
    from spinalcpg.sim.conditions import Conditions

    conditions = Conditions()
    assert conditions.reflexes == ("default",)
    assert conditions.reflex_names("dm-quadruped") == reflex_names("default", "dm-quadruped")
    assert "reflexes posture+sway+support+righting" in conditions.label("dm-quadruped")
    assert "reflexes posture+sway+righting" in conditions.label("go2")
    with pytest.raises(ValueError, match="wings"):
        Conditions(reflexes="default,wings")


def test_the_dm_quadrupeds_defaults_climb_stairs_where_the_go2s_set_falls():
    # stairs of 5 cm, seed 100 (README, "Per-robot defaults"): without `support` the robot falls on the steps
    pytest.importorskip("mujoco")
    from spinalcpg.sim.conditions import Conditions, run_walk
    from spinalcpg.tasks.walk import walker_for

    walks = {}
    for spec in ("default", DEFAULT_REFLEXES):
        conditions = Conditions(terrain="stairs:0.05", reflexes=spec)
        body, cpg, _ = walker_for("dm-quadruped", conditions, 100)
        walks[spec] = run_walk(body, cpg, conditions, 10.0, 100)
    assert walks["default"].falls == 0 and walks["default"].mean_forward_speed_mps > 1.5
    assert walks[DEFAULT_REFLEXES].falls > 0


def test_make_reflexes_builds_the_bodys_own_defaults():
    pytest.importorskip("mujoco")
    from spinalcpg.presets import make_walker

    for robot in ROBOTS:
        body, cpg = make_walker(robot)
        assert tuple(r.name for r in make_reflexes("default", body, cpg)) == reflex_names("default", robot)


def test_reflexes_none_reproduces_the_open_loop_commands_exactly():
    pytest.importorskip("mujoco")
    from spinalcpg.presets import make_walker
    from spinalcpg.reflexes import make_reflexes
    from spinalcpg.sim.rollout import run_rollout

    body, cpg = make_walker("dm-quadruped", "trot")
    plain = run_rollout(body, cpg, 2.0, seed=3, perturbation=0.5, record=True).trace
    none = run_rollout(body, cpg, 2.0, seed=3, perturbation=0.5, record=True,
                       reflexes=make_reflexes("none", body, cpg)).trace
    np.testing.assert_array_equal(plain.commands, none.commands)
    np.testing.assert_array_equal(plain.position, none.position)
    with_reflexes = run_rollout(body, cpg, 2.0, seed=3, perturbation=0.5, record=True,
                                reflexes=make_reflexes("posture", body, cpg)).trace
    assert not np.array_equal(plain.commands, with_reflexes.commands)


@pytest.mark.parametrize("robot", ["dm-quadruped", "ant"])
def test_sway_leaves_robots_without_roll_axis_hips_alone(robot):
    pytest.importorskip("mujoco")
    from spinalcpg.presets import make_walker
    from spinalcpg.reflexes import make_reflexes
    from spinalcpg.sim.rollout import run_rollout

    body, cpg = make_walker(robot, "trot")
    assert Walker.of(body, cpg).abd_roll_axis is None  # tendons (a yaw hinge) or no abduction
    runs = [run_rollout(body, cpg, 1.0, seed=1, perturbation=0.5, record=True,
                        reflexes=make_reflexes(spec, body, cpg)).trace for spec in ("posture", "posture,sway")]
    np.testing.assert_array_equal(runs[0].commands, runs[1].commands)


def test_a_slots_slice_names_the_same_commands_as_its_indices():
    walker = _walker()
    commands = np.arange(walker.n_commands)
    for slot in range(walker.per_leg):
        assert commands[walker.slot_slice(slot)].tolist() == walker.slot(slot).tolist()
