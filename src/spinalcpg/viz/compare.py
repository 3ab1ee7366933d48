"""One figure comparing gaits: speed, cost of transport, duty factor and footfall pattern of each.

:func:`plot_gait_comparison` takes one recorded rollout per gait (as
``spinalcpg gaits`` runs them) and draws three bar charts over the gaits and a
small gait diagram of each (the last ``window_s`` seconds of its run).
"""

from __future__ import annotations

import os

import numpy as np
from matplotlib.figure import Figure

from spinalcpg.atomic import save_figure
from spinalcpg.conventions import LEGS
from spinalcpg.sim.metrics import RolloutResult
from spinalcpg.viz.gait_diagram import draw_gait_diagram
from spinalcpg.viz.plots import DPI, LEG_COLORS

#: Default length of each footfall window (s).
FOOTFALL_WINDOW_S: float = 1.5
#: Columns of the grid of footfall diagrams.
FOOTFALL_COLUMNS: int = 3
FIGURE_SIZE_IN: tuple[float, float] = (13.0, 8.5)
#: Panel titles of the bar charts (the tests look for them).
BAR_TITLES: dict[str, str] = {
    "speed": "Mean forward speed",
    "cot": "Cost of transport",
    "duty": "Duty factor",
}


def plot_gait_comparison(results: dict[str, RolloutResult], path: str | os.PathLike | None,
                         title: str | None = None, *, window_s: float = FOOTFALL_WINDOW_S) -> Figure:
    """Draw the gaits of ``results`` side by side and save the figure to ``path``.

    Args:
        results: gait name -> its rollout, run with ``record=True``.
        path: image file to write (format from the suffix); None draws without saving.
        title: the figure's title (default "Gaits compared").
        window_s: length (s) of each footfall diagram, at the end of its run, > 0. Default 1.5.

    Returns:
        The matplotlib Figure.

    Raises:
        ValueError: no results, a result without a trace, or a bad ``window_s``.
    """
    if not results:
        raise ValueError("results must name at least one gait")
    if not (np.isfinite(window_s) and window_s > 0):
        raise ValueError(f"window_s must be > 0 s, got {window_s!r}")
    for gait, result in results.items():
        if result.trace is None or len(result.trace.time_s) == 0:
            raise ValueError(f"the {gait} rollout has no recorded trace: run_rollout(..., record=True)")
    gaits = list(results)
    x = np.arange(len(gaits))
    n_rows = -(-len(gaits) // FOOTFALL_COLUMNS)

    fig = Figure(figsize=FIGURE_SIZE_IN, dpi=DPI, layout="constrained")
    grid = fig.add_gridspec(1 + n_rows, FOOTFALL_COLUMNS, height_ratios=(1.4,) + (1.0,) * n_rows)

    ax = fig.add_subplot(grid[0, 0])
    speeds = [results[g].mean_forward_speed_mps for g in gaits]
    bars = ax.bar(x, speeds, color="0.35")
    ax.bar_label(bars, labels=[_falls_label(results[g]) for g in gaits], fontsize=8, color="tab:red")
    ax.set(title=BAR_TITLES["speed"], ylabel="speed (m/s)")
    _gait_ticks(ax, x, gaits)

    ax = fig.add_subplot(grid[0, 1])
    cot = [np.nan if results[g].cost_of_transport is None else results[g].cost_of_transport for g in gaits]
    ax.bar(x, cot, color="0.35")
    ax.set(title=BAR_TITLES["cot"], ylabel="mechanical CoT (-), lower is better")
    _gait_ticks(ax, x, gaits)

    ax = fig.add_subplot(grid[0, 2])
    width = 0.8 / len(LEGS)
    for i, leg in enumerate(LEGS):
        ax.bar(x + (i - (len(LEGS) - 1) / 2) * width, [results[g].duty_factor[leg] for g in gaits], width,
               color=LEG_COLORS[i], label=leg)
    ax.set(title=BAR_TITLES["duty"], ylabel="fraction of time in stance", ylim=(0, 1))
    ax.legend(fontsize=8, frameon=False, ncol=len(LEGS), loc="upper center")
    _gait_ticks(ax, x, gaits)

    for k, gait in enumerate(gaits):
        ax = fig.add_subplot(grid[1 + k // FOOTFALL_COLUMNS, k % FOOTFALL_COLUMNS])
        trace = results[gait].trace
        t1 = float(trace.time_s[-1])
        draw_gait_diagram(ax, trace.time_s, trace.foot_contacts, window=(max(t1 - window_s, 0.0), t1),
                          duty=results[gait].duty_factor)
        ax.set_title(f"{gait}: footfalls, last {min(window_s, t1):.1f} s", fontsize=10)

    r0 = results[gaits[0]]
    fig.suptitle(f"{title or 'Gaits compared'}\n{r0.robot}, {r0.duration_s:g} s per gait, seed {r0.seed}",
                 fontsize=12)
    if path is not None:
        save_figure(fig, path)
    return fig


def _falls_label(result: RolloutResult) -> str:
    return "" if result.falls == 0 else f"{result.falls} fall{'s' if result.falls > 1 else ''}"


def _gait_ticks(ax, x: np.ndarray, gaits: list[str]) -> None:
    ax.set_xticks(x, gaits)
    ax.grid(axis="y", alpha=0.3)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
