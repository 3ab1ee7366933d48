"""Gait changes: the CPG's config morph, the gait ladder, the schedule, and the loop's CPG stage."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from spinalcpg.brainstem.gait_choice import GaitLadder, GaitSchedule, froude_speed
from spinalcpg.cpg.config import SpinalCPGConfig, blend_configs
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.gaits import GAIT_TRANSITION_S, GAITS
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.cpg.oscillators import phase_error
from spinalcpg.presets import gait_repertoire
from spinalcpg.sim.loop import CPGStage, Signals

DT = 0.01
TROT = SpinalCPGConfig(phase_offsets=GAITS["trot"], frequency=4.0, duty_factor=0.45, hip_amplitude=0.7,
                       knee_offset=-2.4, maturation_steps=0, max_amplitude=1.0)
PACE = dataclasses.replace(TROT, phase_offsets=GAITS["pace"], frequency=2.5, duty_factor=0.6, hip_amplitude=0.4,
                           knee_amplitude=0.5, knee_offset=-3.0, stance_power=1.5)


def _largest_step(cpg: SpinalCPG, steps: int, prev: np.ndarray, dt: float = DT) -> tuple[float, np.ndarray]:
    """The largest change of any command over ``steps`` steps of ``dt``, and the last command."""
    largest = 0.0
    for _ in range(steps):
        out = cpg.compute(dt)
        largest = max(largest, float(np.abs(out - prev).max()))
        prev = out
    return largest, prev


def test_a_config_morph_never_jumps_more_than_the_gaits_own_steps():
    own = []
    for config in (TROT, PACE):
        cpg = SpinalCPG(12, 3, config)
        first = cpg.compute(DT)
        own.append(_largest_step(cpg, 200, first)[0])
    cpg = SpinalCPG(12, 3, TROT)
    _, prev = _largest_step(cpg, 150, cpg.compute(DT))
    cpg.set_config(PACE, transition_s=1.0)
    during, prev = _largest_step(cpg, 120, prev)
    assert during <= max(own) + 1e-9
    # it ends as the target: every field but the offsets (which are the target's up to a shift)
    assert dataclasses.replace(cpg.config, phase_offsets=PACE.phase_offsets) == PACE
    assert phase_error(cpg.phases[None], np.array(GAITS["pace"]))[0] < 1e-3
    cpg.reset()
    assert cpg.config is TROT and cpg.batch.home_config is TROT


def test_blend_configs_moves_every_field_linearly_and_checks_progress():
    half = blend_configs(TROT, PACE, 0.5)
    assert half.frequency == pytest.approx(3.25) and half.duty_factor == pytest.approx(0.525)
    assert half.phase_offsets == TROT.phase_offsets
    assert blend_configs(TROT, PACE, 1.0) == PACE
    with pytest.raises(ValueError, match="progress"):
        blend_configs(TROT, PACE, 1.5)


def test_the_ladder_changes_gait_with_hysteresis():
    ladder = GaitLadder(("walk", "trot", "gallop"), (1.0, 2.5), hysteresis=0.2)
    assert ladder.choose(0.3) == "walk" and ladder.choose(1.5) == "trot" and ladder.choose(3.0) == "gallop"
    assert ladder.choose(1.05, "walk") == "walk"  # inside the band: stays
    assert ladder.choose(1.11, "walk") == "trot"
    assert ladder.choose(0.95, "trot") == "trot"
    assert ladder.choose(0.89, "trot") == "walk"
    assert ladder.choose(0.2, "gallop") == "walk"  # more than one step at once
    with pytest.raises(ValueError, match="change_mps"):
        GaitLadder(("walk", "trot"), (1.0, 2.0))
    with pytest.raises(ValueError, match="change_mps must increase"):
        GaitLadder(("walk", "trot", "gallop"), (2.0, 1.0))
    with pytest.raises(ValueError, match="gaits"):
        GaitLadder(("walk", "canter"), (1.0,))


def test_froude_speeds_and_the_top_speed_cap():
    assert froude_speed(0.5, 0.3) == pytest.approx(np.sqrt(0.5 * 9.81 * 0.3))
    ladder = GaitLadder.from_froude(("walk", "trot"), 0.3, top_mps={"walk": 0.8})
    assert ladder.change_mps[0] == pytest.approx(0.8 / 1.1)  # the walk reaches 0.8 m/s: change below it
    with pytest.raises(ValueError, match="hip_height_m"):
        froude_speed(0.5, 0.0)



def test_the_cpg_stage_morphs_into_the_gait_the_drive_names():
    cpg = SpinalCPG(12, 3, TROT)
    stage = CPGStage(cpg, DT, False, {"trot": TROT, "pace": PACE}, transition_s=0.5)
    assert stage.gait == "trot"
    signals = Signals(None, Drive(gait="pace"), None, np.zeros(12), np.zeros(12))
    for _ in range(60):
        stage(signals)
    assert stage.gait == "pace" and cpg.config.frequency == pytest.approx(PACE.frequency)
    stage.reset()
    assert stage.gait == "trot" and cpg.config is TROT
    with pytest.raises(ValueError, match="drive.gait must be one of the repertoire"):
        stage(Signals(None, Drive(gait="bound"), None, np.zeros(12), np.zeros(12)))


class _Clock:
    def __init__(self, time: float) -> None:
        self.time = time


def test_a_gait_schedule_names_the_gait_by_time():
    schedule = GaitSchedule([(0.0, "walk"), (5.0, "trot")], Drive(steering=0.2))
    assert schedule(_Clock(1.0)) == Drive(steering=0.2, gait="walk")
    assert schedule(_Clock(5.0)).gait == "trot"
    with pytest.raises(ValueError, match="schedule"):
        GaitSchedule([(1.0, "walk"), (0.5, "trot")])


SEQUENCE = ("walk", "trot", "pace", "bound", "gallop", "trot")


def test_no_change_of_the_shipped_go2_sequence_jumps_more_than_the_gaits_own_steps():
    configs = gait_repertoire("go2", 0.27).configs
    shipped = [g for g in SEQUENCE if g in configs]
    for before, after in zip(shipped, shipped[1:], strict=False):
        own = []
        for gait in (before, after):
            cpg = SpinalCPG(12, 3, configs[gait])
            _, prev = _largest_step(cpg, 200, cpg.compute(DT))
            own.append(_largest_step(cpg, 1000, prev)[0])  # 10 s: every phase of the cycle sampled
        cpg = SpinalCPG(12, 3, configs[before])
        _, prev = _largest_step(cpg, 200, cpg.compute(DT))
        cpg.set_config(configs[after], GAIT_TRANSITION_S)
        during, _ = _largest_step(cpg, int(GAIT_TRANSITION_S / DT) + 10, prev)
        # 1 %: the steady gaits' largest step is sampled at 10 ms, so its peak may fall between samples
        assert during <= max(own) * 1.01, f"{before} -> {after}: {during:.3f} > {max(own):.3f}"
