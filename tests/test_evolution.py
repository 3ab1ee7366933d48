"""CMA-ES evolution: the genome's mapping, the fitness, tiny runs (files, resume, determinism, Ray)."""

import dataclasses
import json
import math

import numpy as np
import pytest

pytest.importorskip("mujoco_menagerie")
pytest.importorskip("cma")

from spinalcpg.cli import main  # noqa: E402
from spinalcpg.cpg.config import SpinalCPGConfig  # noqa: E402
from spinalcpg.cpg.network import SpinalCPG  # noqa: E402
from spinalcpg.evolution import (  # noqa: E402
    Budget,
    EvolutionSettings,
    FitnessWeights,
    evolve,
    make_backend,
    make_genome,
)
from spinalcpg.evolution.search import generation_seeds  # noqa: E402
from spinalcpg.parallel import SerialBackend  # noqa: E402
from spinalcpg.presets import default_config  # noqa: E402

GO2_PROFILE = {"kp": [150.0] * 3, "kd": [2.5] * 3, "control_dt": 0.01, "joint_scale": [0.3, 0.6, 0.6]}
TINY = dict(seconds=1.0, seeds=1, popsize=4)
TINY_ARGS = ["evolve", "--generations", "2", "--popsize", "4", "--seconds", "1", "--seeds", "1", "--workers", "1"]


@pytest.fixture(scope="module")
def genome():
    config, _ = default_config("go2", "trot")
    return make_genome("go2", config, GO2_PROFILE, joint_scales=True, offsets=True)


def test_decode_of_the_initial_vector_is_the_base(genome):
    config, profile = genome.decode(genome.initial())
    base = genome.base_config
    for g in genome.genes:
        if g.target == "config":
            assert getattr(config, g.name) == pytest.approx(getattr(base, g.name))
    assert config.phase_offsets == pytest.approx(base.phase_offsets)
    for key, value in GO2_PROFILE.items():
        assert np.allclose(profile[key], value), key
    # fields outside the genome (the steering gains) are the base's, whatever x is
    other, _ = genome.decode(np.full(genome.size, 0.9))
    assert other.steering_stride_gain == base.steering_stride_gain
    assert other.steering_abd_gain == base.steering_abd_gain


@pytest.mark.parametrize("fill", [0.0, 1.0, -5.0, 7.0])
def test_every_vector_decodes_to_a_valid_config_within_the_bounds(genome, fill):
    config, profile = genome.decode(np.full(genome.size, fill))
    assert isinstance(config, SpinalCPGConfig)
    edge = 0.0 if fill <= 0 else 1.0
    for g in genome.genes:
        if g.target == "config" and g.name != "base_amplitude":
            assert getattr(config, g.name) == pytest.approx(g.low + edge * (g.high - g.low))
    assert config.base_amplitude <= config.max_amplitude
    assert profile["kp"] == [pytest.approx(20.0 + edge * 180.0)] * 3


def test_decode_rejects_a_bad_vector(genome):
    with pytest.raises(ValueError, match="x must be"):
        genome.decode(np.zeros(genome.size - 1))
    with pytest.raises(ValueError, match="x must be"):
        genome.decode(np.full(genome.size, np.nan))


def test_score_penalises_falls_drift_heading_cot_and_footfalls():
    w = FitnessWeights(fall=1.0, drift=2.0, heading=1.0, cot=0.5, cot_target=1.0, gait=2.0)
    base = {"duration_s": 10.0, "mean_forward_speed_mps": 1.5, "falls": 0, "lateral_drift_m": 0.0,
            "heading_change_deg": 0.0, "cost_of_transport": 0.8}
    assert w.score(base) == pytest.approx(1.5)
    assert w.score({**base, "falls": 1}) == pytest.approx(0.5)
    assert w.score({**base, "lateral_drift_m": 1.0}) == pytest.approx(1.3)
    assert w.score({**base, "heading_change_deg": math.degrees(-2.0)}) == pytest.approx(1.3)
    assert w.score({**base, "cost_of_transport": 2.0}) == pytest.approx(1.0)
    assert w.score({**base, "cost_of_transport": None}) < w.score({**base, "cost_of_transport": 2.0})
    assert w.score({**base, "footfall_lag_error": 0.25}) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="drift"):
        FitnessWeights(drift=-1.0)


def test_generation_seeds_are_shared_by_a_generation_and_new_each_generation():
    assert generation_seeds(1, 0, 3) == generation_seeds(1, 0, 3)
    assert generation_seeds(1, 0, 3) != generation_seeds(1, 1, 3)
    assert generation_seeds(1, 0, 3) != generation_seeds(2, 0, 3)


@pytest.mark.parametrize(("field", "value"), [("seeds", 0), ("popsize", 1), ("seed", 0), ("seconds", -1.0),
                                             ("layouts", 0)])
def test_bad_settings_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        EvolutionSettings("go2", "trot", **{field: value})


def _tiny(genome, tmp_path, name, generations=2, resume=False, backend=None):
    out, ckpt = tmp_path / f"{name}.json", tmp_path / f"{name}.ckpt.json"
    state = evolve(EvolutionSettings("go2", "trot", **TINY), genome, backend or SerialBackend(), out, ckpt,
                   budget=Budget(generations), resume=resume, progress=False)
    return state, out, ckpt


def test_tiny_cli_run_writes_a_config_that_from_evolved_loads(tmp_path, capsys):
    out = tmp_path / "cpg_config.json"
    assert main([*TINY_ARGS, "--out", str(out)]) == 0
    cpg = SpinalCPG.from_evolved(out, 12, 3)
    meta = json.loads(out.read_text())["metadata"]
    assert meta["generation"] in (1, 2) and math.isfinite(meta["fitness"])
    assert meta["provenance"]["method"] == "cma-es" and meta["provenance"]["budget"]["genomes_evaluated"] == 8
    assert set(meta["body_profile"]) == set(GO2_PROFILE)
    assert meta["metrics"]["mean_forward_speed_mps"] > 0
    base, _ = default_config("go2", "trot")
    assert cpg.config.steering_stride_gain == base.steering_stride_gain
    assert (tmp_path / "cpg_config.json.checkpoint.json").is_file()
    assert "best fitness" in capsys.readouterr().out


def test_same_seed_same_best_genome_and_resume_continues_exactly(genome, tmp_path):
    full, out, _ = _tiny(genome, tmp_path, "a")
    again, _, _ = _tiny(genome, tmp_path, "b")
    assert full.best_x == again.best_x and full.best_fitness == again.best_fitness
    first, _, _ = _tiny(genome, tmp_path, "c", generations=1)
    assert first.generation == 1
    resumed, _, _ = _tiny(genome, tmp_path, "c", generations=2, resume=True)
    assert resumed.generation == 2 and resumed.genomes == 8
    assert resumed.best_x == full.best_x
    assert [h["best"] for h in resumed.history] == [h["best"] for h in full.history]


def test_resume_refuses_a_checkpoint_of_other_settings(genome, tmp_path):
    _tiny(genome, tmp_path, "d", generations=1)
    other = dataclasses.replace(EvolutionSettings("go2", "trot", **TINY), seconds=2.0)
    with pytest.raises(ValueError, match="settings"):
        evolve(other, genome, SerialBackend(), tmp_path / "d.json", tmp_path / "d.ckpt.json",
               budget=Budget(2), resume=True, progress=False)
    with pytest.raises(ValueError, match="cannot read"):
        _tiny(genome, tmp_path, "missing", resume=True)


def test_ctrl_c_keeps_the_best_so_far(genome, tmp_path):
    class InterruptSecond(SerialBackend):
        calls = 0

        def map(self, fn, args_list):
            self.calls += 1
            if self.calls == 2:
                raise KeyboardInterrupt
            return super().map(fn, args_list)

    with pytest.raises(KeyboardInterrupt):
        _tiny(genome, tmp_path, "e", backend=InterruptSecond())
    meta = json.loads((tmp_path / "e.json").read_text())["metadata"]
    assert meta["generation"] == 1 and meta["provenance"]["budget"]["generations_run"] == 1
    resumed, _, _ = _tiny(genome, tmp_path, "e", resume=True)
    assert resumed.generation == 2


def test_backend_options_are_checked():
    with pytest.raises(ValueError, match="backend"):
        make_backend("slurm")
    with pytest.raises(ValueError, match="workers"):
        make_backend("local", workers=0)
    with pytest.raises(ValueError, match="address"):
        make_backend("local", workers=1, address="auto")


def test_ray_backend_gives_the_serial_result(genome, tmp_path):
    pytest.importorskip("ray")
    serial, _, _ = _tiny(genome, tmp_path, "serial")
    backend = make_backend("ray", workers=2)
    try:
        ray_state, out, _ = _tiny(genome, tmp_path, "ray", backend=backend)
    finally:
        backend.close()
    assert ray_state.best_x == serial.best_x and ray_state.best_fitness == serial.best_fitness
    SpinalCPG.from_evolved(out, 12, 3)


@pytest.mark.parametrize(("conditions", "reflexes", "match"), [
    (("lava",), "none", "lava"), (("kick:hard",), "none", "kick"), (("boxes:0.06+rough:0.04",), "none", "two terrains"),
    ((), "none", "conditions"), (("flat",), "telepathy", "telepathy")])
def test_bad_conditions_are_refused_naming_them(conditions, reflexes, match):
    with pytest.raises(ValueError, match=match):
        EvolutionSettings("go2", "trot", conditions=conditions, reflexes=reflexes)


def test_the_settings_keep_the_reflexes_a_default_stands_for_on_their_robot():
    # a checkpoint written under one meaning of `default` is not resumed under another, and the provenance
    # names what ran
    assert EvolutionSettings("go2", "trot", reflexes="default").reflexes == "posture,sway,righting"
    assert EvolutionSettings("dm-quadruped", "trot", reflexes="default").reflexes == "posture,sway,support,righting"
    assert EvolutionSettings("go2", "trot").reflexes == "none"
    assert EvolutionSettings("go2", "trot", reflexes="all").reflexes == "load,stumble,posture,sway,support,righting"
    assert EvolutionSettings("go2", "trot", reflexes="sway, posture").rollout_conditions()[0].reflexes == (
        "posture", "sway")


def test_randomised_fitness_runs_every_seed_under_every_condition():
    from spinalcpg.evolution.fitness import RolloutTask, evaluate_genome
    from spinalcpg.sim.conditions import parse_conditions

    config, meta = default_config("go2", "trot")  # the shipped trot on its own profile: it walks
    genome = make_genome("go2", config, meta["body_profile"])

    settings = EvolutionSettings("go2", "trot", seconds=4.0, conditions=("flat", "flat+kick:3"), reflexes="posture")
    assert [c.kick_mps for c in settings.rollout_conditions()] == [0.0, 3.0]
    assert parse_conditions("boxes:0.06+friction:0.3+payload:2", "posture").reflexes == ("posture",)
    task = RolloutTask("go2", genome, settings.seconds, 0.5, FitnessWeights(), settings.rollout_conditions())
    runs = evaluate_genome(task, genome.initial(), (5, 6))
    assert len(runs) == 4  # 2 seeds x 2 conditions, seed-major
    (_, flat), (_, kicked) = runs[:2]
    assert flat["falls"] == 0
    assert flat["lateral_drift_m"] < kicked["lateral_drift_m"]  # a 3 m/s kick at 3 s throws it sideways


def test_terrain_layouts_are_picked_by_the_seed_modulo_the_runs_layouts():
    from spinalcpg.evolution.fitness import TERRAIN_LAYOUTS, _scene
    from spinalcpg.sim.conditions import parse_conditions

    boxes = parse_conditions("boxes:0.06")

    def heights(seed, layouts):
        scene = _scene(seed, boxes, layouts)
        return scene.terrain.grid(scene.terrain_seed).heights

    assert np.array_equal(heights(1, TERRAIN_LAYOUTS), heights(1 + TERRAIN_LAYOUTS, TERRAIN_LAYOUTS))
    assert not np.array_equal(heights(1, 64), heights(1 + TERRAIN_LAYOUTS, 64))  # more layouts: another field
    assert np.array_equal(heights(1, 64), heights(65, 64))
    assert EvolutionSettings("go2", "trot").layouts == TERRAIN_LAYOUTS


def test_careful_of_evolves_the_careful_gait_behind_terrain_caution(tmp_path):
    from spinalcpg.evolution.fitness import RolloutTask, evaluate_genome
    from spinalcpg.presets import careful_config, preset_path

    fast, meta = default_config("go2", "trot")
    careful = careful_config("go2")
    genome = make_genome("go2", careful, meta["body_profile"], profile_genes=False)
    conditions = EvolutionSettings("go2", "trot", reflexes="default").rollout_conditions()  # flat ground
    task = RolloutTask("go2", genome, 8.0, 0.5, FitnessWeights(), conditions, fast_config=fast)
    (_, behind_caution), = evaluate_genome(task, genome.initial(), (3,))
    (_, careful_alone), = evaluate_genome(dataclasses.replace(task, fast_config=None), genome.initial(), (3,))
    fast_genome = make_genome("go2", fast, meta["body_profile"], profile_genes=False)
    (_, fast_alone), = evaluate_genome(dataclasses.replace(task, genome=fast_genome, fast_config=None),
                                       fast_genome.initial(), (3,))
    # the walk starts in the genome's (careful) gait and goes over to the fast trot on calm ground
    assert careful_alone["distance_m"] < behind_caution["distance_m"] < fast_alone["distance_m"]
    settings = EvolutionSettings("go2", "trot", careful_of=str(preset_path("go2", "trot")), seconds=2.0, seeds=1,
                                 popsize=2)
    with pytest.raises(ValueError, match="careful_of"):  # a careful gait cannot change the body
        evolve(settings, make_genome("go2", careful, meta["body_profile"]), SerialBackend(),
               tmp_path / "c.json", tmp_path / "c.ckpt", budget=Budget(1), progress=False)
    other_body = {**meta["body_profile"], "kd": [1.0, 1.0, 1.0]}  # not the body the fast trot was tuned on
    with pytest.raises(ValueError, match="another body profile"):
        evolve(settings, make_genome("go2", careful, other_body, profile_genes=False), SerialBackend(),
               tmp_path / "c.json", tmp_path / "c.ckpt", budget=Budget(1), progress=False)


def test_a_gait_weight_scores_the_footfalls_against_the_configs_offsets():
    from spinalcpg.evolution.fitness import RolloutTask, evaluate_genome

    config, meta = default_config("go2", "trot")
    genome = make_genome("go2", config, meta["body_profile"])
    runs = {w: evaluate_genome(RolloutTask("go2", genome, 6.0, 0.5, FitnessWeights(gait=w)), genome.initial(), (3,))
            for w in (0.0, 1.0)}
    [(plain, plain_metrics)], [(scored, metrics)] = runs[0.0], runs[1.0]
    assert "footfall_lag_error" not in plain_metrics  # not measured when it does not count
    assert 0.0 < metrics["footfall_lag_error"] < 0.1  # the trot lands its diagonals together
    assert scored == pytest.approx(plain - metrics["footfall_lag_error"])
