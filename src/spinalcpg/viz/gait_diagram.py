"""Gait diagrams: one row per leg, a bar wherever its foot is on the floor (stance).

The classic footfall diagram of the locomotion literature (Hildebrand's gait
graphs): legs in :data:`spinalcpg.conventions.LEGS` order from the top, time
along x, stance black, swing blank.
"""

from __future__ import annotations

import numpy as np

from spinalcpg.conventions import LEGS

#: Height of a stance bar, as a fraction of a leg's row.
BAR_HEIGHT: float = 0.7
STANCE_COLOR: str = "0.15"


def stance_intervals(time_s: np.ndarray, contact: np.ndarray, dt: float | None = None) -> list[tuple[float, float]]:
    """The stance periods of one leg as ``(start_s, duration_s)`` pairs.

    Args:
        time_s: (T,) sample times (s), increasing; sample ``k`` stands for
            ``(time_s[k] - dt, time_s[k]]``.
        contact: (T,) bool, foot on the floor at each sample.
        dt: sample period (s); the median step of ``time_s`` when None.
    """
    time_s = np.asarray(time_s, dtype=float)
    contact = np.asarray(contact, dtype=bool)
    if time_s.shape != contact.shape or time_s.ndim != 1:
        raise ValueError(f"time_s and contact must be 1-d of one length, got {time_s.shape} and {contact.shape}")
    if len(time_s) == 0:
        return []
    if dt is None:
        dt = _step(time_s)
    edges = np.diff(np.concatenate([[0], contact.astype(np.int8), [0]]))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)  # one past the last stance sample
    return [(float(time_s[a] - dt), float(time_s[b - 1] - time_s[a] + dt)) for a, b in zip(starts, ends, strict=True)]


def draw_gait_diagram(ax, time_s: np.ndarray, foot_contacts: np.ndarray, *, window: tuple[float, float] | None = None,
                      duty: dict[str, float] | None = None) -> None:
    """Draw a gait diagram of ``foot_contacts`` (T, 4) on the matplotlib axes ``ax``.

    Args:
        ax: matplotlib Axes.
        time_s: (T,) sample times (s).
        foot_contacts: (T, 4) bool, legs FL, FR, RL, RR.
        window: ``(t0, t1)`` (s) to show; the whole record when None.
        duty: duty factor per leg, written at the right of each row when given.
    """
    time_s = np.asarray(time_s, dtype=float)
    foot_contacts = np.asarray(foot_contacts, dtype=bool)
    if foot_contacts.shape != (len(time_s), len(LEGS)):
        raise ValueError(f"foot_contacts must have shape ({len(time_s)}, {len(LEGS)}), got {foot_contacts.shape}")
    if window is None:
        window = (float(time_s[0]) - _step(time_s), float(time_s[-1])) if len(time_s) else (0.0, 1.0)
    n = len(LEGS)
    for i in range(n):
        row = n - 1 - i  # FL on top
        bars = stance_intervals(time_s, foot_contacts[:, i])
        ax.broken_barh(bars, (row - BAR_HEIGHT / 2, BAR_HEIGHT), facecolors=STANCE_COLOR, edgecolors="none")
    ax.set_xlim(*window)
    ax.set_ylim(-0.6, n - 0.4)
    ax.set_yticks(range(n))
    ax.set_yticklabels(LEGS[::-1])
    ax.tick_params(axis="y", length=0)
    if duty is not None:
        right = ax.secondary_yaxis("right")
        right.set_yticks(range(n))
        right.set_yticklabels([f"{duty[leg]:.2f}" for leg in LEGS[::-1]])
        right.tick_params(length=0)
        right.set_ylabel("duty factor (run)")
    ax.set_xlabel("time (s)")
    for side in ("top", "right", "left"):
        ax.spines[side].set_visible(False)


def _step(time_s: np.ndarray) -> float:
    return float(np.median(np.diff(time_s))) if len(time_s) > 1 else 0.0
