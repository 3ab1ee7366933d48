"""Quadruped gaits as data: per-leg phase offsets in fractions of a cycle.

Offsets are in :data:`spinalcpg.conventions.LEGS` order (FL, FR, RL, RR). Each
leg's phase is ``2 pi (f t + offset)``: a larger offset puts the leg that
fraction of a cycle ahead. Only the differences between legs matter.

====== ====================== ===========================================
name   FL, FR, RL, RR         pattern
====== ====================== ===========================================
walk   0, 0.5, 0.75, 0.25     lateral-sequence walk (the spec's default)
trot   0, 0.5, 0.5, 0         diagonal pairs (FL+RR, FR+RL) in phase
pace   0, 0.5, 0, 0.5         lateral pairs (FL+RL, FR+RR) in phase
bound  0, 0, 0.5, 0.5         front pair, then rear pair
pronk  0, 0, 0, 0             all four together
gallop 0, 0.1, 0.6, 0.5       transverse gallop (rear pair, then front pair)
====== ====================== ===========================================
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from spinalcpg.conventions import N_LEGS

GAITS: dict[str, tuple[float, float, float, float]] = {
    "walk": (0.0, 0.5, 0.75, 0.25),
    "trot": (0.0, 0.5, 0.5, 0.0),
    "pace": (0.0, 0.5, 0.0, 0.5),
    "bound": (0.0, 0.0, 0.5, 0.5),
    "pronk": (0.0, 0.0, 0.0, 0.0),
    "gallop": (0.0, 0.1, 0.6, 0.5),
}

#: Time a gait change takes by default (s): two to four strides of the shipped gaits (animals
#: change gait within a few strides). Measured on the sequence walk -> trot -> pace -> bound ->
#: gallop -> trot (``benchmarks/bench_gait_changes.py``, seeds 0-29, 2026-12-18): 0.8 s changed
#: without a fall on the Go2 and the dm quadruped; 0.6 s threw the Go2 in every run and 1.0 s the
#: dm quadruped in 1 of 10.
GAIT_TRANSITION_S: float = 0.8


def transition_progress(elapsed_s: float, duration_s: float) -> float:
    """How far a gait change of ``duration_s`` (s, >= 0) is after ``elapsed_s`` (s): the raised cosine
    ``(1 - cos(pi t / T)) / 2`` in [0, 1], smooth at both ends; 1 for a change of no duration."""
    if duration_s <= 0.0 or elapsed_s >= duration_s:
        return 1.0
    return 0.5 - 0.5 * math.cos(math.pi * max(elapsed_s, 0.0) / duration_s)


def gait_offsets(gait: str | Sequence[float]) -> np.ndarray:
    """Phase offsets (fractions of a cycle, shape (4,), in [0, 1)) for a gait.

    Args:
        gait: a name from :data:`GAITS` or four offsets in FL, FR, RL, RR order.
            Offsets outside [0, 1) are wrapped into it.

    Raises:
        ValueError: for an unknown name, or offsets that are not four finite numbers.
    """
    if isinstance(gait, str):
        if gait not in GAITS:
            raise ValueError(f"gait must be one of {sorted(GAITS)}, got {gait!r}")
        return np.array(GAITS[gait], dtype=float)
    try:
        offsets = np.asarray(gait, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"gait offsets must be {N_LEGS} numbers, got {gait!r}") from None
    if offsets.shape != (N_LEGS,) or not np.all(np.isfinite(offsets)):
        raise ValueError(f"gait offsets must be {N_LEGS} finite numbers, got {gait!r}")
    return np.mod(offsets, 1.0)


def gait_name(offsets: Sequence[float], tol: float = 1e-9) -> str | None:
    """The name of the gait whose offsets equal ``offsets`` up to a common shift, else None."""
    rel = np.mod(np.asarray(offsets, dtype=float) - offsets[0], 1.0)
    for name, ref in GAITS.items():
        ref_rel = np.mod(np.asarray(ref) - ref[0], 1.0)
        diff = np.abs(np.mod(rel - ref_rel + 0.5, 1.0) - 0.5)
        if np.all(diff < tol):
            return name
    return None
