"""Parameters: one way to declare and check a user-given number (unit, range, default) for every config class.

Declare a field with :func:`param` and call :func:`check_fields` in ``__post_init__``::

    @dataclass(frozen=True)
    class Gains:
        kp: float = param(1.0, "1/rad", 0.0, 10.0, "roll gain")

        def __post_init__(self):
            check_fields(self)

Each value must be a number (never a bool), finite, within its range (closed,
or open below with ``open_low``); integer fields must be integers. It is stored
as a Python float (or int). A bad value raises ``ValueError`` naming the field,
the range with its unit, and the value.
"""

from __future__ import annotations

import math
from dataclasses import field, fields

import numpy as np


def param(default, unit: str, low: float, high: float, doc: str, *, integer: bool = False,
          open_low: bool = False):
    """A dataclass field with its unit, range ``[low, high]`` (``(low, high]`` with ``open_low``) and doc."""
    return field(default=default, metadata={"unit": unit, "range": (low, high), "doc": doc, "integer": integer,
                                            "open_low": open_low})


def check_fields(obj) -> None:
    """Check and coerce every :func:`param` field of the frozen dataclass instance ``obj`` (see the module doc)."""
    for f in fields(obj):
        meta = f.metadata
        if "range" not in meta:
            continue
        value = getattr(obj, f.name)
        low, high = meta["range"]
        if meta["integer"]:
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ValueError(f"{f.name} must be an integer, got {value!r}")
            value = int(value)
            if not low <= value <= high:
                raise ValueError(f"{f.name} must be in [{low}, {high}] {meta['unit']}, got {value!r}")
        else:
            check_number(f.name, value, low, high, meta["open_low"], meta["unit"])
            value = float(value)
        object.__setattr__(obj, f.name, value)


def param_table(cls) -> list[tuple[str, str, object, str, str]]:
    """``(name, unit, default, range, doc)`` of every :func:`param` field of ``cls``, for docs and CLIs."""
    rows = []
    for f in fields(cls):
        if "range" in f.metadata:
            low, high = f.metadata["range"]
            bracket = "(" if f.metadata["open_low"] else "["
            rows.append((f.name, f.metadata["unit"], f.default, f"{bracket}{low}, {high}]", f.metadata["doc"]))
    return rows


def check_number(name: str, value: object, low: float, high: float, open_low: bool = False, unit: str = "") -> None:
    """Raise ``ValueError`` naming ``name`` and ``value`` unless ``value`` is a finite number
    (not a bool) in ``[low, high]``, or in ``(low, high]`` with ``open_low``."""
    ok = (not isinstance(value, bool) and isinstance(value, (int, float, np.floating, np.integer))
          and math.isfinite(value) and (value > low if open_low else value >= low) and value <= high)
    if not ok:
        bracket = "(" if open_low else "["
        suffix = f" {unit}" if unit and unit != "-" else ""
        raise ValueError(f"{name} must be a number in {bracket}{low:g}, {high:g}]{suffix}, got {value!r}")
