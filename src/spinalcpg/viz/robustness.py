"""The robustness figure: a success-rate map, one row per condition, one column per reflex set."""

from __future__ import annotations

import numpy as np

from spinalcpg.atomic import save_figure

#: Figure width (inches) and height per condition row; resolution.
FIGURE_WIDTH_IN: float = 12.0
ROW_HEIGHT_IN: float = 0.38
DPI: int = 90


def plot_robustness(table: list[dict], path: str, title: str = "") -> None:
    """``success_rate`` of the rows of :func:`spinalcpg.tasks.robustness.robustness_table` as a
    colour map with the counts written in, to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conditions = list(dict.fromkeys(r["condition"] for r in table))
    sets = list(dict.fromkeys(r["reflexes"] for r in table))
    cell = {(r["condition"], r["reflexes"]): r for r in table}
    rate = np.full((len(conditions), len(sets)), np.nan)
    for i, c in enumerate(conditions):
        for j, s in enumerate(sets):
            if (c, s) in cell:
                rate[i, j] = 100.0 * cell[c, s]["success_rate"]
    fig, ax = plt.subplots(figsize=(FIGURE_WIDTH_IN, 1.6 + ROW_HEIGHT_IN * len(conditions)))
    image = ax.imshow(rate, cmap="RdYlGn", vmin=0, vmax=100, aspect="auto")
    for (i, j), value in np.ndenumerate(rate):
        if not np.isnan(value):
            r = cell[conditions[i], sets[j]]
            ax.text(j, i, f"{r['successes']}/{r['runs']}\n{r['mean_speed_mps']:.2f}", ha="center", va="center",
                    fontsize=7)
    ax.set_xticks(range(len(sets)), [f"reflexes {s}" for s in sets], rotation=35, ha="right", fontsize=8)
    ax.set_yticks(range(len(conditions)), conditions, fontsize=8)
    fig.colorbar(image, ax=ax, label="success (%)  [cells: successes/runs, mean speed m/s]")
    ax.set_title(title)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)
    plt.close(fig)
