"""A one-page picture of a rollout: gait diagram, CPG phases and commands, speed, heading, path, gate.

:func:`plot_rollout` draws the :class:`~spinalcpg.sim.rollout.Trace` of a
rollout run with ``record=True``. The left column zooms on the last
``window_s`` seconds (the steady gait): the gait diagram, the CPG phases and the
CPG's commands. The right column covers the whole run: forward speed, heading,
the trunk's path seen from above and, when there is one, the descending
modulation (steering, amplitude scale) and the gate's CPG weight.

Figures are made with :class:`matplotlib.figure.Figure` (Agg canvas): no
display and no pyplot global state.
"""

from __future__ import annotations

import os

import numpy as np
from matplotlib.figure import Figure

from spinalcpg.atomic import save_figure
from spinalcpg.bodies.registry import get_robot
from spinalcpg.conventions import LEGS, TENDON_CHANNELS, joint_names
from spinalcpg.sim.metrics import RolloutResult
from spinalcpg.viz.gait_diagram import draw_gait_diagram

#: Default length of the zoomed window of the left column (s).
WINDOW_S: float = 2.0
#: Length of the moving average drawn over the forward speed (s).
SPEED_SMOOTHING_S: float = 0.5
#: Figure size (inches) and resolution (dots per inch) of the saved file.
FIGURE_SIZE_IN: tuple[float, float] = (13.0, 8.0)
DPI: int = 90
#: One colour per leg, FL, FR, RL, RR (matplotlib's tab10).
LEG_COLORS: tuple[str, ...] = ("tab:blue", "tab:orange", "tab:green", "tab:red")
#: Line style per leg in the phase panel: front legs wide, rear legs dashed on top, so that
#: legs in phase (a trot's diagonals, a pronk's four) stay visible.
PHASE_LINE_STYLES: tuple[dict, ...] = (
    {"lw": 3.5, "alpha": 0.6}, {"lw": 3.5, "alpha": 0.6}, {"lw": 1.5, "ls": "--"}, {"lw": 1.5, "ls": "--"},
)

#: Panel titles, in drawing order (the tests look for them).
PANEL_TITLES: dict[str, str] = {
    "gait": "Gait diagram (stance from foot contacts)",
    "phases": "CPG phases",
    "commands": "CPG commands",
    "speed": "Forward speed",
    "heading": "Heading",
    "path": "Trunk path (top view)",
    "modulation": "Drive modulation",
    "gate": "Gate weight and descending modulation",
}


def plot_rollout(result: RolloutResult, path: str | os.PathLike | None, title: str | None = None, *,
                 window_s: float = WINDOW_S, command_labels: list[str] | None = None) -> Figure:
    """Draw a rollout's trace on one page and save it to ``path``.

    Args:
        result: a rollout run with ``record=True`` (``result.trace`` set).
        path: image file to write (format from the suffix: .png, .pdf, .svg);
            None draws without saving.
        title: first line of the figure's title (a summary line follows); the
            robot's name when None.
        window_s: length (s) of the zoomed window at the end of the run for the
            gait diagram, phases and commands, > 0. Default 2.0; the whole run
            if it is shorter.
        command_labels: a name per command channel (``n_commands`` of them);
            default ``"<leg> <joint or channel>"`` for the robot's layout.

    Returns:
        The matplotlib Figure (its axes titles name the panels, see :data:`PANEL_TITLES`).

    Raises:
        ValueError: no trace, an empty trace, a bad ``window_s`` or wrong ``command_labels``.
    """
    trace = result.trace
    if trace is None:
        raise ValueError("plot_rollout needs a recorded trace: run_rollout(..., record=True)")
    if len(trace.time_s) == 0:
        raise ValueError("the rollout's trace is empty")
    if not (np.isfinite(window_s) and window_s > 0):
        raise ValueError(f"window_s must be > 0 s, got {window_s!r}")
    n_commands = trace.cpg_commands.shape[1]
    if command_labels is None:
        command_labels = _command_labels(result.robot, n_commands)
    if len(command_labels) != n_commands:
        raise ValueError(f"command_labels must have {n_commands} names, got {len(command_labels)}")

    t = trace.time_s
    dt = float(np.median(np.diff(t))) if len(t) > 1 else float(t[0])
    window = (max(float(t[-1]) - window_s, float(t[0]) - dt), float(t[-1]))
    in_window = t > window[0] - 1e-9
    has_gate = bool(np.isfinite(trace.cpg_weight).any())
    has_modulation = has_gate or bool(np.any(trace.steering != 0.0) or np.any(trace.amp_scale != 1.0))
    n_rows = 4 if has_modulation else 3

    fig = Figure(figsize=FIGURE_SIZE_IN, dpi=DPI, layout="constrained")
    grid = fig.add_gridspec(n_rows, 2, width_ratios=(1.15, 1.0))
    ax_gait = fig.add_subplot(grid[0, 0])
    ax_phase = fig.add_subplot(grid[1, 0], sharex=ax_gait)
    ax_cmd = fig.add_subplot(grid[2:, 0], sharex=ax_gait)
    ax_speed = fig.add_subplot(grid[0, 1])
    ax_head = fig.add_subplot(grid[1, 1], sharex=ax_speed)
    ax_path = fig.add_subplot(grid[2, 1])

    draw_gait_diagram(ax_gait, t, trace.foot_contacts, window=window, duty=result.duty_factor)
    ax_gait.set_title(f"{PANEL_TITLES['gait']}, last {window[1] - window[0]:.1f} s")
    _draw_phases(ax_phase, t[in_window], trace.phases[in_window])
    _draw_commands(fig, ax_cmd, t[in_window], trace.cpg_commands[in_window], command_labels, dt)
    _draw_speed(ax_speed, t, trace.forward_speed, result.mean_forward_speed_mps, dt)
    ax_head.plot(t, np.degrees(np.unwrap(trace.yaw)), color="k", lw=1.0)
    ax_head.set(title=f"{PANEL_TITLES['heading']} (+ = left)", ylabel="heading (deg)", xlabel="time (s)")
    _draw_path(ax_path, trace.position)
    time_axes = [ax_speed, ax_head]
    if has_modulation:
        ax_mod = fig.add_subplot(grid[3, 1], sharex=ax_speed)
        _draw_modulation(ax_mod, t, trace, has_gate)
        time_axes.append(ax_mod)
    for ax in time_axes:
        ax.axvspan(*window, color="0.9", zorder=0, lw=0)
        ax.set_xlim(t[0] - dt, t[-1])
        if result.time_to_first_fall_s is not None:
            ax.axvline(result.time_to_first_fall_s, color="tab:red", ls="--", lw=1.0)
        ax.grid(alpha=0.3)
    ax_speed.tick_params(labelbottom=False)
    ax_speed.set_xlabel("")
    if has_modulation:
        ax_head.tick_params(labelbottom=False)
        ax_head.set_xlabel("")

    fig.suptitle(f"{title or result.robot}\n{_summary(result)}", fontsize=12)
    if path is not None:
        save_figure(fig, path)
    return fig


def _command_labels(robot: str, n_commands: int) -> list[str]:
    per_leg = n_commands // len(LEGS)
    if per_leg * len(LEGS) != n_commands:
        return [f"command {i}" for i in range(n_commands)]
    tendons = get_robot(robot).body_type.layout == "tendons"
    names = TENDON_CHANNELS if tendons else joint_names(per_leg)
    return [f"{leg} {name}" for leg in LEGS for name in names]


def _summary(result: RolloutResult) -> str:
    cot = "n/a" if result.cost_of_transport is None else f"{result.cost_of_transport:.2f}"
    falls = f"{result.falls}" + (f" (first at {result.time_to_first_fall_s:.1f} s)" if result.falls else "")
    return (f"{result.duration_s:g} s, seed {result.seed}: mean forward speed {result.mean_forward_speed_mps:.2f} m/s, "
            f"cost of transport {cot}, lateral drift {result.lateral_drift_m:.2f} m, falls {falls}")


def _draw_phases(ax, t: np.ndarray, phases: np.ndarray) -> None:
    for i, leg in enumerate(LEGS):
        phase = phases[:, i].astype(float).copy()
        wraps = np.flatnonzero(np.diff(phase) < -np.pi) + 1
        ax.plot(np.insert(t, wraps, np.nan), np.insert(phase, wraps, np.nan), color=LEG_COLORS[i],
                **PHASE_LINE_STYLES[i], label=leg)
    ax.set_yticks([0.0, np.pi, 2 * np.pi], ["0", "π", "2π"])
    ax.set_ylim(-0.1, 2 * np.pi + 0.1)
    ax.set(title=PANEL_TITLES["phases"], ylabel="phase (rad)")
    ax.tick_params(labelbottom=False)
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)


def _draw_commands(fig: Figure, ax, t: np.ndarray, commands: np.ndarray, labels: list[str], dt: float) -> None:
    n = commands.shape[1]
    image = ax.imshow(commands.T, aspect="auto", interpolation="nearest", cmap="RdBu_r", vmin=-1.0, vmax=1.0,
                      extent=(t[0] - dt, t[-1], n - 0.5, -0.5))
    ax.set_yticks(range(n), labels, fontsize=7)
    for boundary in np.arange(n // len(LEGS), n, n // len(LEGS)) - 0.5:
        ax.axhline(boundary, color="k", lw=0.6)
    ax.set(title=PANEL_TITLES["commands"], xlabel="time (s)")
    fig.colorbar(image, ax=ax, label="command (-1..1)", fraction=0.05, pad=0.01)


def _draw_speed(ax, t: np.ndarray, speed: np.ndarray, mean_speed: float, dt: float) -> None:
    ax.plot(t, speed, color="0.7", lw=0.6, label="per control step")
    k = max(1, int(round(SPEED_SMOOTHING_S / max(dt, 1e-12))))
    if len(speed) >= k:
        smooth = np.convolve(speed, np.ones(k) / k, mode="valid")
        ax.plot(t[k - 1:], smooth, color="k", lw=1.4, label=f"{SPEED_SMOOTHING_S:g} s mean")
    ax.axhline(mean_speed, color="tab:blue", ls="--", lw=1.0, label=f"run mean {mean_speed:.2f} m/s")
    ax.set(title=PANEL_TITLES["speed"], ylabel="speed (m/s)", xlabel="time (s)")
    ax.legend(loc="lower right", fontsize=8, frameon=False, ncol=3)


def _draw_path(ax, position: np.ndarray) -> None:
    xy = position[:, :2] - position[0, :2]
    ax.plot(xy[:, 0], xy[:, 1], color="k", lw=1.2)
    ax.plot(0.0, 0.0, "o", color="tab:green", ms=5, label="start")
    ax.plot(xy[-1, 0], xy[-1, 1], "s", color="tab:red", ms=5, label="end")
    ax.set(title=PANEL_TITLES["path"], xlabel="x (m, world)", ylabel="y (m, world)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8, frameon=False)


def _draw_modulation(ax, t: np.ndarray, trace, has_gate: bool) -> None:
    ax.plot(t, trace.steering, color="tab:purple", lw=1.0, label="steering (-1..1, + = right)")
    ax.plot(t, trace.amp_scale, color="tab:brown", lw=1.0, label="amplitude scale")
    if has_gate:
        ax.plot(t, trace.cpg_weight, color="k", lw=1.4, label="CPG weight in the gate (0..1)")
    values = np.concatenate([trace.steering, trace.amp_scale, np.nan_to_num(trace.cpg_weight, nan=0.0)])
    ax.set_ylim(min(-0.05, float(values.min()) - 0.05), max(1.05, float(values.max()) + 0.05))
    ax.set(title=PANEL_TITLES["gate" if has_gate else "modulation"], xlabel="time (s)", ylabel="(-)")
    ax.legend(loc="best", fontsize=8, frameon=False)
