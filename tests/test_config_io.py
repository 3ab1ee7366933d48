import json
import math
import os
from pathlib import Path

import pytest

from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import gait_name
from spinalcpg.cpg.io import load_cpg_config, save_cpg_config
from spinalcpg.cpg.network import SpinalCPG

REFERENCE_GO2 = Path(__file__).parent / "data" / "reference_go2_cpg_config.json"


def test_reference_go2_file_loads_with_every_field_used():
    config, meta = load_cpg_config(REFERENCE_GO2)
    assert config.frequency == 2.0
    assert config.base_amplitude == 0.5 and config.max_amplitude == 1.0
    assert (config.hip_amplitude, config.knee_amplitude, config.ankle_amplitude) == (0.8, 1.2, 0.0)
    assert config.abd_amplitude == 0.1
    assert (config.stance_power, config.swing_power) == (1.5, 1.2)
    assert config.knee_offset == pytest.approx(2 * math.pi * 0.1)
    assert (config.knee_swing_mult, config.knee_stance_mult) == (1.5, 0.8)  # not ignored
    assert gait_name(config.phase_offsets) == "pace"  # its "trot" is a pace in FL, FR, RL, RR
    assert meta["generation"] == 0 and meta["skill_weights"] == {"walk": 1.0}
    cpg = SpinalCPG.from_evolved(REFERENCE_GO2, 12, 3)
    assert cpg.config == config


def test_write_then_read_is_exact(tmp_path):
    config = SpinalCPGConfig(frequency=2.123456789012345, phase_offsets=(0.0, 0.5, 0.5, 0.0),
                             knee_offset=-1.234567890123, maturation_steps=17)
    path = tmp_path / "cfg.json"
    save_cpg_config(path, config, {"fitness": 1.5, "provenance": {"robot": "go2"}})
    loaded, meta = load_cpg_config(path)
    assert loaded == config
    assert meta == {"fitness": 1.5, "provenance": {"robot": "go2"}}
    SpinalCPG(12, 3, config).save(tmp_path / "again.json")
    assert load_cpg_config(tmp_path / "again.json")[0] == config


def test_write_is_atomic(tmp_path, monkeypatch):
    path = tmp_path / "cfg.json"
    save_cpg_config(path, SpinalCPGConfig(frequency=1.5))
    before = path.read_text()

    def crash(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", crash)
    with pytest.raises(OSError):
        save_cpg_config(path, SpinalCPGConfig(frequency=2.5))
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["cfg.json"]  # no temporary left behind


def _write(tmp_path, doc, name="bad.json"):
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return path


def _reference(**changes):
    doc = json.loads(REFERENCE_GO2.read_text())
    for key, value in changes.items():
        if value is None:
            del doc[key]
        else:
            doc[key] = value
    return doc


def _ours(tmp_path):
    save_cpg_config(tmp_path / "ours.json", SpinalCPGConfig())
    return json.loads((tmp_path / "ours.json").read_text())


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ("{not json", "not valid JSON"),
        ("[1, 2]", "JSON object"),
        ({"hello": 1}, "'format'"),
        (_reference(base_frequency="fast"), "'base_frequency' must be a number"),
        (_reference(base_frequency=-2.0), "'base_frequency'"),
        (_reference(shoulder_hip_amp=5.0), "'shoulder_hip_amp'"),
        (_reference(phase_offsets=[0.0, 0.5]), "'phase_offsets'"),
        (_reference(knee_stance_mult=None), "'knee_stance_mult' is missing"),
        (_reference(gait_speed=3.0), "unknown field 'gait_speed'"),
        (_reference(generation=1.5), "'generation' must be an integer"),
        (_reference(skill_weights={"walk": 1.0, "run": 0.5}), "'skill_weights' is refused"),
    ],
)
def test_bad_reference_files_are_refused_naming_file_and_field(tmp_path, doc, message):
    path = _write(tmp_path, doc)
    with pytest.raises(ValueError, match=message) as info:
        load_cpg_config(path)
    assert str(path) in str(info.value)


def test_bad_files_in_our_format(tmp_path):
    doc = _ours(tmp_path)
    doc["config"]["frequency"] = 99.0
    with pytest.raises(ValueError, match="config.frequency"):
        load_cpg_config(_write(tmp_path, doc))
    doc = _ours(tmp_path)
    doc["config"]["spin"] = 1
    with pytest.raises(ValueError, match="unknown field 'config.spin'"):
        load_cpg_config(_write(tmp_path, doc))
    doc = _ours(tmp_path)
    del doc["config"]["coupling_strength"]
    with pytest.raises(ValueError, match="config.coupling_strength' is missing"):
        load_cpg_config(_write(tmp_path, doc))
    doc = _ours(tmp_path)
    doc["config"]["maturation_steps"] = 10.5
    with pytest.raises(ValueError, match="must be an integer"):
        load_cpg_config(_write(tmp_path, doc))
    doc = _ours(tmp_path)
    doc["version"] = 7
    with pytest.raises(ValueError, match="'version'"):
        load_cpg_config(_write(tmp_path, doc))


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="cannot read") as info:
        load_cpg_config(tmp_path / "nope.json")
    assert "nope.json" in str(info.value)


@pytest.mark.parametrize(("name", "value", "bad"), [("steering_amp_relief", 0.3, 1.5), ("steering_abd_lag", 0.5, 2.0)])
def test_a_file_written_before_a_later_field_loads_it_at_its_neutral_default(tmp_path, name, value, bad):
    path = tmp_path / "old.json"
    save_cpg_config(path, SpinalCPGConfig(**{name: value}))
    doc = json.loads(path.read_text())
    del doc["config"][name]  # as files written before the field existed
    path.write_text(json.dumps(doc))
    config, _ = load_cpg_config(path)
    assert getattr(config, name) == 0.0
    doc["config"][name] = bad
    path.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match=name):
        load_cpg_config(path)
