"""The robustness figure: success rate per condition, one bar per reflex set."""

from __future__ import annotations

import numpy as np

from spinalcpg.atomic import save_figure

#: Figure size (inches) and resolution.
FIGURE_SIZE_IN: tuple[float, float] = (13.0, 5.5)
DPI: int = 90


def plot_robustness(table: list[dict], path: str, title: str = "") -> None:
    """Bars of ``success_rate`` (rows of :func:`spinalcpg.tasks.robustness.robustness_table`) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conditions = list(dict.fromkeys(r["condition"] for r in table))
    sets = list(dict.fromkeys(r["reflexes"] for r in table))
    rate = {(r["condition"], r["reflexes"]): r["success_rate"] for r in table}
    fig, ax = plt.subplots(figsize=FIGURE_SIZE_IN)
    width = 0.8 / len(sets)
    x = np.arange(len(conditions))
    for i, label in enumerate(sets):
        ax.bar(x + (i - (len(sets) - 1) / 2) * width, [100 * rate.get((c, label), np.nan) for c in conditions],
               width, label=f"reflexes {label}")
    ax.set_xticks(x, conditions, rotation=30, ha="right")
    ax.set_ylabel("success (%)")
    ax.set_ylim(0, 105)
    ax.axhline(95, color="0.5", lw=0.8, ls="--")
    ax.legend(fontsize=8, ncol=min(len(sets), 4))
    ax.set_title(title)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)
    plt.close(fig)
