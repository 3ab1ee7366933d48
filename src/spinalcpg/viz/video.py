"""Offscreen video of a rollout, with a camera that follows the robot.

A :class:`VideoRecorder` is fed by :func:`spinalcpg.sim.rollout.run_rollout`
through its ``on_step`` hook: after every control step it is called with the
body, keeps its own clock of simulated time (control steps x ``control_dt``, so
resets after a fall do not disturb it) and renders a frame whenever a frame
period ``1 / fps`` has elapsed. The physics rate is therefore independent of the
frame rate, and a video of ``T`` s has ``floor(T fps) + 1`` frames played back
in real time.

Rendering uses MuJoCo's offscreen renderer (``MUJOCO_GL=egl`` or ``osmesa``
selects the OpenGL backend); ``.mp4`` is written through imageio's ffmpeg
(``imageio-ffmpeg``), ``.gif`` through Pillow. A missing backend is a
RuntimeError naming what is missing, raised when the recorder is made, before
any simulation is spent.

Example::

    with VideoRecorder(body, "walk.mp4", fps=30, width=640, height=480) as video:
        run_rollout(body, cpg, 10.0, seed=0, on_step=video)
"""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from spinalcpg.atomic import atomic_output
from spinalcpg.bodies.base import MujocoBody
from spinalcpg.progress import progress_bar

#: Video formats, by file suffix.
VIDEO_SUFFIXES: tuple[str, ...] = (".mp4", ".gif")
#: Allowed frame rates (frames per second of simulated time).
FPS_RANGE: tuple[int, int] = (1, 120)
#: Allowed frame width and height (pixels).
SIZE_RANGE: tuple[int, int] = (16, 4096)
#: Camera distance from the trunk, in standing heights of the robot.
CAMERA_DISTANCE_HEIGHTS: float = 4.5
#: Camera azimuth (deg): the direction it looks in, about +z from world +x. 110 looks at
#: the right side of a robot heading +x, a little from the front.
CAMERA_AZIMUTH_DEG: float = 110.0
#: Camera elevation (deg, negative looks down).
CAMERA_ELEVATION_DEG: float = -15.0
#: libx264 quality for imageio (0..10, 10 best).
MP4_QUALITY: int = 7


def parse_resolution(text: str) -> tuple[int, int]:
    """``"640x480"`` -> ``(640, 480)`` (width, height in pixels).

    Raises:
        ValueError: naming ``resolution`` unless it is ``WxH`` with both in :data:`SIZE_RANGE`.
    """
    parts = str(text).lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise ValueError(f"resolution must be WIDTHxHEIGHT in pixels, e.g. 640x480, got {text!r}") from None
    for name, value in (("width", width), ("height", height)):
        if not SIZE_RANGE[0] <= value <= SIZE_RANGE[1]:
            raise ValueError(f"resolution {name} must be in [{SIZE_RANGE[0]}, {SIZE_RANGE[1]}], got {text!r}")
    return width, height


class VideoRecorder:
    """Renders a body offscreen every ``1 / fps`` s of simulated time and writes a video.

    Args:
        body: the body to film (its model and data are read, never changed,
            except the model's offscreen buffer size, enlarged to fit the frame).
        path: output file, ``.mp4`` (H.264 via ffmpeg, streamed) or ``.gif`` (Pillow; the
            frames stay in memory until :meth:`close`: keep GIFs short or small).
        fps: frames per second of simulated time, int in [1, 120] and at most the
            control rate ``1 / body.control_dt``. Default 30.
        width: frame width (pixels), [16, 4096], even for .mp4. Default 640.
        height: frame height (pixels), [16, 4096], even for .mp4. Default 480.
        distance: camera distance from the trunk (m), > 0. Default
            :data:`CAMERA_DISTANCE_HEIGHTS` x the body's standing height.
        azimuth: camera azimuth (deg). Default :data:`CAMERA_AZIMUTH_DEG`.
        elevation: camera elevation (deg), in [-90, 90]. Default :data:`CAMERA_ELEVATION_DEG`.
        shadows: render shadows. Default False: with software OpenGL (EGL on a CPU)
            they double the time per frame and show little from this camera.
            Floor reflections are always off (costly, and they add little).
        duration_s: expected simulated duration (s), for a progress bar of the
            frames; None (default) shows none.

    Raises:
        ValueError: bad path suffix, fps, size or camera setting.
        RuntimeError: no video writer (imageio-ffmpeg for .mp4) or no OpenGL
            context for offscreen rendering (see ``MUJOCO_GL``).
    """

    def __init__(self, body: MujocoBody, path: str | os.PathLike, *, fps: int = 30, width: int = 640,
                 height: int = 480, distance: float | None = None, azimuth: float = CAMERA_AZIMUTH_DEG,
                 elevation: float = CAMERA_ELEVATION_DEG, shadows: bool = False,
                 duration_s: float | None = None) -> None:
        self.path = Path(path)
        suffix = self.path.suffix.lower()
        if suffix not in VIDEO_SUFFIXES:
            raise ValueError(f"video path must end in one of {VIDEO_SUFFIXES}, got {str(path)!r}")
        if isinstance(fps, bool) or not isinstance(fps, (int, np.integer)) or not FPS_RANGE[0] <= fps <= FPS_RANGE[1]:
            raise ValueError(f"fps must be an integer in [{FPS_RANGE[0]}, {FPS_RANGE[1]}], got {fps!r}")
        for name, value in (("width", width), ("height", height)):
            if not SIZE_RANGE[0] <= value <= SIZE_RANGE[1]:
                raise ValueError(f"{name} must be in [{SIZE_RANGE[0]}, {SIZE_RANGE[1]}] pixels, got {value!r}")
            if suffix == ".mp4" and value % 2:
                raise ValueError(f"{name} must be even for .mp4 (H.264 4:2:0), got {value!r}")
        distance = CAMERA_DISTANCE_HEIGHTS * body.standing_height if distance is None else distance
        if not (np.isfinite(distance) and distance > 0):
            raise ValueError(f"distance must be > 0 m, got {distance!r}")
        if not (np.isfinite(elevation) and -90.0 <= elevation <= 90.0):
            raise ValueError(f"elevation must be in [-90, 90] deg, got {elevation!r}")
        if fps * body.control_dt > 1.0 + 1e-9:
            raise ValueError(f"fps must be at most the control rate {1.0 / body.control_dt:g} Hz, got {fps!r}")
        self.fps = int(fps)
        self.frames = 0
        self._control_dt = body.control_dt
        self._steps = 0
        _check_writer(suffix)
        self._output = atomic_output(self.path)  # the video is renamed over path when complete
        tmp = self._output.__enter__()
        try:
            self._renderer = _make_renderer(body.model, width, height)
        except BaseException as exc:
            self._output.__exit__(type(exc), exc, exc.__traceback__)
            raise
        try:
            self._writer = _open_writer(tmp, self.fps)
        except BaseException as exc:
            self._renderer.close()
            self._output.__exit__(type(exc), exc, exc.__traceback__)
            raise
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = int(bool(shadows))
        self._renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        self.camera.trackbodyid = mujoco.mj_name2id(body.model, mujoco.mjtObj.mjOBJ_BODY, body.trunk_body)
        self.camera.distance = float(distance)
        self.camera.azimuth = float(azimuth)
        self.camera.elevation = float(elevation)
        self._bar = None
        if duration_s is not None:
            self._bar = progress_bar(total=int(duration_s * self.fps) + 1, desc=f"rendering {self.path.name}",
                                     unit="frame")

    def __call__(self, body: MujocoBody) -> None:
        """Called after every control step: render a frame if one is due."""
        self._steps += 1
        t = self._steps * self._control_dt  # simulated time since the start, resets included
        if t + 1e-9 >= self.frames / self.fps:
            self._writer.append_data(self.render(body))
            self.frames += 1
            if self._bar is not None:
                self._bar.update(1)

    def render(self, body: MujocoBody) -> np.ndarray:
        """The current frame, (height, width, 3) uint8 RGB."""
        self._renderer.update_scene(body.data, camera=self.camera)
        return self._renderer.render()

    def close(self, exc: BaseException | None = None) -> None:
        """Finish the file and free the renderer (idempotent).

        Without ``exc`` the finished video replaces the file at ``path``; with the
        exception that interrupted the recording (Ctrl-C, an error) the partial
        video is discarded and an existing file at ``path`` is left as it was.
        """
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        if self._writer is not None:
            writer, self._writer = self._writer, None
            try:
                writer.close()
            except BaseException as err:
                exc = exc or err
                raise
            finally:
                self._renderer.close()
                self._output.__exit__(None if exc is None else type(exc), exc, None)

    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close(exc)


def _check_writer(suffix: str) -> None:
    """RuntimeError naming the missing package unless a ``suffix`` video can be written."""
    if suffix == ".gif":
        try:
            import PIL  # noqa: F401  (imageio writes GIFs with Pillow)
        except ImportError:
            raise RuntimeError("writing .gif needs Pillow (pip install pillow)") from None
        return
    try:
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError) as exc:
        raise RuntimeError(
            f"writing .mp4 needs ffmpeg through imageio-ffmpeg (pip install imageio-ffmpeg): {exc}"
        ) from None


def _open_writer(path: Path, fps: int):
    """An imageio writer for ``path`` (.gif: Pillow, frames kept until close; .mp4: ffmpeg, streamed)."""
    import imageio.v2 as imageio

    if path.suffix.lower() == ".gif":
        return imageio.get_writer(path, mode="I", duration=1000.0 / fps, loop=0)
    return imageio.get_writer(path, fps=fps, codec="libx264", quality=MP4_QUALITY, macro_block_size=2,
                              ffmpeg_log_level="error")


def _make_renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    """An offscreen renderer; RuntimeError naming MUJOCO_GL when there is no OpenGL context."""
    vis = model.vis.global_
    vis.offwidth = max(int(vis.offwidth), width)
    vis.offheight = max(int(vis.offheight), height)
    try:
        return mujoco.Renderer(model, height=height, width=width)
    except Exception as exc:  # the GL backends raise a variety of types
        backend = os.environ.get("MUJOCO_GL", "(unset)")
        raise RuntimeError(
            f"offscreen rendering is unavailable (MUJOCO_GL={backend}): {type(exc).__name__}: {exc}; "
            "set MUJOCO_GL=egl or MUJOCO_GL=osmesa with the matching OpenGL library installed"
        ) from None
