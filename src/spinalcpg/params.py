"""Checks of user-given numbers: one definition for the parameter classes that share it."""

from __future__ import annotations

import math

import numpy as np


def check_number(name: str, value: object, low: float, high: float, open_low: bool = False) -> None:
    """Raise ``ValueError`` naming ``name`` and ``value`` unless ``value`` is a finite number
    (not a bool) in ``[low, high]``, or in ``(low, high]`` with ``open_low``."""
    ok = (not isinstance(value, bool) and isinstance(value, (int, float, np.floating))
          and math.isfinite(value) and (value > low if open_low else value >= low) and value <= high)
    if not ok:
        bracket = "(" if open_low else "["
        raise ValueError(f"{name} must be a number in {bracket}{low:g}, {high:g}], got {value!r}")
