"""Pictures of runs: gait diagrams, rollout plots, offscreen video, the gait comparison.

Rendering needs an OpenGL backend for MuJoCo (``MUJOCO_GL=egl`` on these CPUs); the
video tests skip when rendering fails and MUJOCO_GL is unset, and fail when it is set.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("mujoco_menagerie")
pytest.importorskip("matplotlib")
imageio = pytest.importorskip("imageio.v3")

from spinalcpg.bodies.go2 import Go2Body  # noqa: E402
from spinalcpg.cli import main  # noqa: E402
from spinalcpg.cpg.drive import Drive  # noqa: E402
from spinalcpg.cpg.gaits import GAITS  # noqa: E402
from spinalcpg.cpg.network import SpinalCPG  # noqa: E402
from spinalcpg.presets import default_config  # noqa: E402
from spinalcpg.sim.rollout import run_rollout  # noqa: E402
from spinalcpg.viz import video as video_module  # noqa: E402
from spinalcpg.viz.gait_diagram import stance_intervals  # noqa: E402
from spinalcpg.viz.plots import PANEL_TITLES, plot_rollout  # noqa: E402
from spinalcpg.viz.video import VideoRecorder, parse_resolution  # noqa: E402

SMALL = {"width": 96, "height": 72, "shadows": False}  # fast frames for the tests


@pytest.fixture
def body(go2_model):
    return Go2Body(model=go2_model)


def trot_cpg() -> SpinalCPG:
    return SpinalCPG(12, 3, default_config("go2", "trot")[0])


def recorder(body, path, **kwargs) -> VideoRecorder:
    try:
        return VideoRecorder(body, path, **{**SMALL, **kwargs})
    except RuntimeError as exc:
        if "MUJOCO_GL" in str(exc) and not os.environ.get("MUJOCO_GL"):
            pytest.skip(f"no offscreen OpenGL (set MUJOCO_GL=egl): {exc}")
        raise


# -- gait diagram ---------------------------------------------------------------------
def test_stance_intervals_cover_each_contact_run():
    t = np.arange(1, 11) * 0.01  # samples stand for (t - 0.01, t]
    contact = np.array([1, 1, 0, 0, 1, 1, 1, 0, 0, 1], dtype=bool)
    got = stance_intervals(t, contact)
    np.testing.assert_allclose(got, [(0.0, 0.02), (0.04, 0.03), (0.09, 0.01)], atol=1e-12)
    assert stance_intervals(t, np.zeros(10, dtype=bool)) == []
    with pytest.raises(ValueError, match="one length"):
        stance_intervals(t, contact[:5])


# -- rollout plot ---------------------------------------------------------------------
def test_plot_rollout_writes_a_png_with_every_panel(body, tmp_path):
    result = run_rollout(body, trot_cpg(), 1.5, seed=0, perturbation=0.5, record=True)
    path = tmp_path / "walk.png"
    fig = plot_rollout(result, path, title="go2 trot")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 20_000
    titles = [ax.get_title() for ax in fig.axes]
    for key in ("gait", "phases", "commands", "speed", "heading", "path"):
        assert any(t.startswith(PANEL_TITLES[key]) for t in titles), (key, titles)
    assert not any(t.startswith(PANEL_TITLES["gate"]) for t in titles)  # no gate in this run
    gait_ax = next(ax for ax in fig.axes if ax.get_title().startswith(PANEL_TITLES["gait"]))
    assert [lbl.get_text() for lbl in gait_ax.get_yticklabels()] == ["RR", "RL", "FR", "FL"]
    assert len(gait_ax.collections) == 4  # one row of stance bars per leg
    assert "go2 trot" in fig._suptitle.get_text()


def test_plot_rollout_shows_the_gate_weight_when_there_is_a_gate(body):
    class HalfGate:
        cpg_weight = 0.7

        def __call__(self, state, cpg_command):
            return self.cpg_weight * cpg_command

    result = run_rollout(body, trot_cpg(), 0.3, seed=0, motor=HalfGate(), record=True,
                         descending=Drive(steering=0.3))
    fig = plot_rollout(result, None)
    gate_ax = next(ax for ax in fig.axes if ax.get_title() == PANEL_TITLES["gate"])
    weights = [line for line in gate_ax.get_lines() if "CPG weight" in line.get_label()]
    np.testing.assert_allclose(weights[0].get_ydata(), 0.7)


def test_plot_rollout_needs_a_trace(body):
    result = run_rollout(body, trot_cpg(), 0.1, seed=0)
    with pytest.raises(ValueError, match="record=True"):
        plot_rollout(result, None)
    with pytest.raises(ValueError, match="window_s"):
        plot_rollout(run_rollout(body, trot_cpg(), 0.1, seed=0, record=True), None, window_s=0.0)


# -- video ----------------------------------------------------------------------------
def test_rendered_frames_are_not_blank_and_change_as_the_robot_walks(body, tmp_path):
    with recorder(body, tmp_path / "v.mp4") as video:
        body.reset()
        first = video.render(body)
        run_rollout(body, trot_cpg(), 0.6, seed=0)
        later = video.render(body)
    assert first.shape == (72, 96, 3) and first.dtype == np.uint8
    for frame in (first, later):
        assert frame.std() > 10.0  # not a flat colour
        assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 50
    assert np.abs(first.astype(int) - later.astype(int)).mean() > 2.0  # the legs and the floor moved


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_frame_rate_is_independent_of_the_control_rate(body, tmp_path, suffix):
    path = tmp_path / f"walk{suffix}"
    fps, seconds = 20, 0.5  # control at 100 Hz: a frame every 5 control steps
    with recorder(body, path, fps=fps) as video:
        run_rollout(body, trot_cpg(), seconds, seed=0, on_step=video)
    expected = int(seconds * fps) + 1
    assert video.frames == expected
    frames = imageio.imread(path, index=None, plugin="FFMPEG" if suffix == ".mp4" else None)
    assert frames.shape[0] == expected and frames.shape[1:3] == (72, 96)
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 2.0


def test_missing_ffmpeg_is_a_clear_error(body, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails
    with pytest.raises(RuntimeError, match="imageio-ffmpeg"):
        VideoRecorder(body, tmp_path / "v.mp4", **SMALL)
    assert not (tmp_path / "v.mp4").exists()


def test_missing_opengl_is_a_clear_error(body, tmp_path, monkeypatch):
    def no_gl(*args, **kwargs):
        raise mujoco.FatalError("gladLoadGL error")

    monkeypatch.setattr(video_module.mujoco, "Renderer", no_gl)
    with pytest.raises(RuntimeError, match="offscreen rendering is unavailable.*MUJOCO_GL"):
        VideoRecorder(body, tmp_path / "v.gif", **SMALL)


def test_walk_video_without_backend_exits_with_one_line(tmp_path, monkeypatch, capsys, go2_model):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    code = main(["walk", "--seconds", "0.1", "--video", str(tmp_path / "v.mp4")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "imageio-ffmpeg" in err


def test_bad_video_options_name_the_argument(body, tmp_path):
    with pytest.raises(ValueError, match="resolution"):
        parse_resolution("640by480")
    with pytest.raises(ValueError, match="resolution width"):
        parse_resolution("8x480")
    assert parse_resolution("320X240") == (320, 240)
    with pytest.raises(ValueError, match="video path"):
        VideoRecorder(body, tmp_path / "v.avi")
    with pytest.raises(ValueError, match="fps"):
        VideoRecorder(body, tmp_path / "v.mp4", fps=200)  # above the 100 Hz control rate
    with pytest.raises(ValueError, match="even"):
        VideoRecorder(body, tmp_path / "v.mp4", width=97, height=72)


# -- the gaits command ----------------------------------------------------------------
def test_gaits_command_compares_every_gait(tmp_path, go2_model, capsys):
    out, doc = tmp_path / "gaits.png", tmp_path / "gaits.json"
    assert main(["gaits", "--seconds", "0.5", "--out", str(out), "--json", str(doc)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    data = json.loads(doc.read_text())
    assert list(data["gaits"]) == list(GAITS)
    for gait, run in data["gaits"].items():
        assert run["gait"] == gait and run["duration_s"] == pytest.approx(0.5)
        assert set(run["duty_factor"]) == {"FL", "FR", "RL", "RR"}
    printed = capsys.readouterr().out
    assert all(gait in printed for gait in GAITS)
