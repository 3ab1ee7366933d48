"""The evolve checkpoint: plain numbers, an exact resume, every field checked, nothing run from a file.

The search runs on a fake backend whose fitness is a cheap function of the
genome (no rollouts), so a run of several generations takes milliseconds.
"""

import json
import pickle

import numpy as np
import pytest

pytest.importorskip("cma")

from spinalcpg.cpg.config import SpinalCPGConfig  # noqa: E402
from spinalcpg.evolution import Budget, EvolutionSettings, evolve, make_genome  # noqa: E402

GO2_PROFILE = {"kp": [150.0] * 3, "kd": [2.5] * 3, "control_dt": 0.01, "joint_scale": [0.3, 0.6, 0.6]}


class CheapBackend:
    """Scores a genome by a fixed smooth function of it instead of rollouts (metrics: none)."""

    workers = 1

    def map(self, fn, args_list):
        out = []
        for _task, x, seeds in args_list:
            score = float(-np.sum((np.asarray(x) - 0.3) ** 2) + 0.1 * np.sum(np.cos(7 * np.asarray(x))))
            out.append([(score, None)] * len(seeds))
        return out

    def close(self):
        pass


@pytest.fixture(scope="module")
def genome():
    return make_genome("go2", SpinalCPGConfig(), GO2_PROFILE, joint_scales=True, offsets=True)


def run(genome, tmp_path, name, generations, resume=False, popsize=4, seed=3):
    out, ckpt = tmp_path / f"{name}.json", tmp_path / f"{name}.ckpt.json"
    settings = EvolutionSettings("go2", "trot", seconds=1.0, seeds=1, popsize=popsize, seed=seed)
    state = evolve(settings, genome, CheapBackend(), out, ckpt, budget=Budget(generations), resume=resume,
                   progress=False)
    return state, out, ckpt


@pytest.mark.parametrize(("popsize", "cut"), [(4, 2), (7, 1), (12, 3)])
def test_a_resumed_run_equals_an_uninterrupted_one(genome, tmp_path, popsize, cut):
    full, _, full_ckpt = run(genome, tmp_path, "full", 2 * cut, popsize=popsize)
    first, _, ckpt = run(genome, tmp_path, "part", cut, popsize=popsize)
    assert first.generation == cut
    resumed, _, ckpt = run(genome, tmp_path, "part", 2 * cut, resume=True, popsize=popsize)
    def without_time(history):
        return [{k: v for k, v in h.items() if k != "elapsed_s"} for h in history]

    assert without_time(resumed.history) == without_time(full.history)
    assert resumed.best_x == full.best_x and resumed.best_fitness == full.best_fitness
    a, b = json.loads(full_ckpt.read_text()), json.loads(ckpt.read_text())
    assert a["cma"] == b["cma"] and a["random_state"] == b["random_state"]


def test_the_checkpoint_is_plain_json_numbers(genome, tmp_path):
    _, _, ckpt = run(genome, tmp_path, "plain", 1)
    doc = json.loads(ckpt.read_text())
    assert doc["version"] == 2 and "pickle" not in ckpt.read_text()

    def leaves(v):
        if isinstance(v, dict):
            return [x for k in v.values() for x in leaves(k)]
        if isinstance(v, list):
            return [x for k in v for x in leaves(k)]
        return [v]

    assert all(v is None or isinstance(v, (int, float)) for v in leaves(doc["cma"]) + leaves(doc["random_state"]))
    assert len(doc["cma"]["covariance"]) == genome.size and len(doc["random_state"]["key"]) == 624


class _Hostile:
    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, "w"))


@pytest.mark.parametrize("version", [1, 2])
def test_a_hostile_pickle_checkpoint_is_refused_and_runs_nothing(genome, tmp_path, version):
    import base64

    _, out, ckpt = run(genome, tmp_path, "h", 1)
    victim = tmp_path / "created_by_the_pickle"
    doc = json.loads(ckpt.read_text())
    doc["version"] = version
    doc["cma"] = base64.b64encode(pickle.dumps(_Hostile(victim))).decode("ascii")
    ckpt.write_text(json.dumps(doc))
    before = (ckpt.read_bytes(), out.read_bytes())
    with pytest.raises(ValueError, match=f"{ckpt.name}: field '(version|cma)'"):
        run(genome, tmp_path, "h", 2, resume=True)
    assert not victim.exists()
    assert (ckpt.read_bytes(), out.read_bytes()) == before


@pytest.mark.parametrize(("mutate", "field"), [
    (lambda d: [d], "top level"),
    (lambda d: {k: v for k, v in d.items() if k != "cma"}, "'cma' is missing"),
    (lambda d: {**d, "state": None}, "'state' must be an object"),
    (lambda d: {**d, "state": {**d["state"], "generation": "abc"}}, "'state.generation'"),
    (lambda d: {**d, "state": {**d["state"], "best_x": d["state"]["best_x"][:-1]}}, "'state.best_x'"),
    (lambda d: {**d, "cma": {**d["cma"], "sigma": -1.0}}, "'cma.sigma'"),
    (lambda d: {**d, "cma": {**d["cma"], "covariance": [[0.0] * len(r) for r in d["cma"]["covariance"]]}},
     "'cma.covariance'"),
    (lambda d: {**d, "cma": {**d["cma"], "mean": d["cma"]["mean"] + [0.5]}}, "'cma.mean'"),
    (lambda d: {**d, "cma": {**d["cma"], "iterations": 5}}, "'cma.iterations'"),
    (lambda d: {**d, "random_state": {**d["random_state"], "key": [0] * 624}}, "'random_state.key'"),
    (lambda d: {**d, "extra": 1}, "unknown field 'extra'"),
    (lambda d: {**d, "cma_version": "0.1"}, "'cma_version'"),
])
def test_a_damaged_checkpoint_is_refused_naming_file_and_field_and_left_untouched(genome, tmp_path, mutate,
                                                                                   field):
    _, out, ckpt = run(genome, tmp_path, "d", 1)
    ckpt.write_text(json.dumps(mutate(json.loads(ckpt.read_text()))))
    before = (ckpt.read_bytes(), out.read_bytes())
    with pytest.raises(ValueError, match=str(ckpt.name)) as info:
        run(genome, tmp_path, "d", 2, resume=True)
    assert field in str(info.value) and "\n" not in str(info.value)
    assert (ckpt.read_bytes(), out.read_bytes()) == before


def test_a_binary_checkpoint_is_refused_in_one_line(genome, tmp_path):
    _, _, ckpt = run(genome, tmp_path, "b", 1)
    ckpt.write_bytes(b"\x80\x04\x95\xab\x00binary")
    with pytest.raises(ValueError, match="not UTF-8"):
        run(genome, tmp_path, "b", 2, resume=True)
