import json
import subprocess
import sys

import pytest

pytest.importorskip("mujoco_menagerie")

from spinalcpg.cli import COMMANDS, main  # noqa: E402

WALK_KEYS = {
    "mean_forward_speed_mps", "distance_m", "falls", "lateral_drift_m", "heading_change_deg",
    "cost_of_transport", "steps_per_second", "max_distance_m", "path_length_m", "duty_factor",
    "time_to_first_fall_s", "duration_s", "seed", "robot",
}


def test_walk_json_has_the_documented_keys(tmp_path, capsys):
    out = tmp_path / "walk.json"
    assert main(["walk", "--seconds", "2", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert WALK_KEYS <= set(doc)
    assert doc["robot"] == "go2" and doc["falls"] == 0 and doc["mean_forward_speed_mps"] > 0.5
    printed = capsys.readouterr().out
    assert "mean forward speed" in printed and "falls" in printed


def test_walk_reports_terrain_caution_and_can_switch_it_off(tmp_path, capsys):
    out = tmp_path / "walk.json"
    assert main(["walk", "--seconds", "4", "--json", str(out)]) == 0
    assert json.loads(out.read_text())["gaits"] == ["careful", "trot"]  # careful at the start, fast once calm
    assert "careful from 0.0 s, trot from" in capsys.readouterr().out
    assert main(["walk", "--seconds", "1", "--caution", "off", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["gaits"] == ["trot"] and "no caution" in doc["conditions"]
    assert "terrain caution" not in capsys.readouterr().out


def test_walk_several_seeds(tmp_path, capsys):
    assert main(["walk", "--seconds", "1", "--seeds", "2"]) == 0
    assert "0 in 2 runs" in capsys.readouterr().out


def test_walk_from_its_back(tmp_path, capsys):
    out = tmp_path / "back.json"
    assert main(["walk", "--robot", "dm-quadruped", "--start", "back", "--seconds", "3", "--json", str(out)]) == 0
    assert "back start" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["walk", "--robot", "hexapod"], "robot must be one of"),
        (["walk", "--gait", "canter"], "gait must be one of"),
        (["walk", "--config", "/nonexistent/cfg.json"], "cannot read"),
        (["walk", "--seconds", "-1"], "seconds"),
        (["righting", "--robot", "dm-quadruped", "--from", "/nonexistent.json", "--out", "r.json"], "--from must be"),
    ],
)
def test_errors_are_one_line_and_exit_2(args, message):
    proc = subprocess.run([sys.executable, "-m", "spinalcpg", *args], capture_output=True, text=True)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_bad_config_file_names_the_field(tmp_path):
    bad = tmp_path / "cfg.json"
    bad.write_text(json.dumps({"base_frequency": "fast"}))
    proc = subprocess.run([sys.executable, "-m", "spinalcpg", "walk", "--config", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "base_frequency" in proc.stderr


def test_protocol_runs_and_prints_the_reference(capsys):
    assert main(["protocol", "--seconds", "1", "--seeds", "2"]) == 0
    out = capsys.readouterr().out
    assert "40.73" in out and "45.15" in out


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_prints_its_help(command, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main([command, "--help"])
    assert exit_info.value.code == 0
    assert command in capsys.readouterr().out


def test_learn_runs_a_gait_actor_behind_either_gate(tmp_path, capsys):
    out, png = tmp_path / "learn.json", tmp_path / "learn.png"
    actor = "gait:src/spinalcpg/presets/data/go2_trot.json"
    assert main(["learn", "--actor", actor, "--steps", "600", "--json", str(out), "--plot", str(png)]) == 0
    doc = json.loads(out.read_text())
    assert doc["gate"] == "probe" and doc["actor"] == actor and doc["steps"] == 600
    assert {"probes", "trips", "probe_falls", "history"} <= set(doc) and png.stat().st_size > 0
    assert "probes" in capsys.readouterr().out
    assert main(["learn", "--actor", "zero", "--gate", "agreement", "--steps", "300"]) == 0
    assert "agreement gate" in capsys.readouterr().out
    assert main(["learn", "--actor", "gait:"]) == 2
    assert main(["learn", "--actor", "zero", "--steps", "300", "--reflexes", "default"]) == 0
    assert "reflexes default" in capsys.readouterr().out
    assert main(["learn", "--actor", "zero", "--steps", "300", "--reflexes", "bogus"]) == 2
    assert "bogus" in capsys.readouterr().err
