"""Terrains: one module each, one entry in :data:`TERRAINS`.

A terrain is named on the command line as ``NAME`` or ``NAME:VALUE``
(:func:`parse_terrain`): ``flat``, ``boxes:H``, ``rough:H``, ``slope:DEG``,
``stairs:H`` (H in metres). Each gives a height grid for a seed
(:mod:`~spinalcpg.scenes.terrains.grid`), or None for the model's own floor.
"""

from __future__ import annotations

from spinalcpg.scenes.terrains.boxes import Boxes
from spinalcpg.scenes.terrains.flat import Flat
from spinalcpg.scenes.terrains.grid import HeightGrid
from spinalcpg.scenes.terrains.rough import Rough
from spinalcpg.scenes.terrains.slope import Slope
from spinalcpg.scenes.terrains.stairs import Stairs

#: Terrain name -> class (constructed with the number after the colon, or nothing).
TERRAINS: dict[str, type] = {"flat": Flat, "boxes": Boxes, "rough": Rough, "slope": Slope, "stairs": Stairs}


def parse_terrain(text: str):
    """The terrain named by ``text`` (``"flat"``, ``"boxes:0.06"``, ``"slope:-10"``, ...).

    Raises:
        ValueError: naming ``text`` and the accepted forms when it names no terrain or its value is bad.
    """
    forms = "flat, boxes:H, rough:H, slope:DEG, stairs:H"
    if not isinstance(text, str):
        raise ValueError(f"terrain must be a string ({forms}), got {text!r}")
    name, sep, value = text.strip().partition(":")
    kind = TERRAINS.get(name)
    if kind is None:
        raise ValueError(f"terrain must be one of {forms}, got {text!r}")
    if kind is Flat:
        if sep:
            raise ValueError(f"terrain flat takes no value, got {text!r}")
        return Flat()
    try:
        number = float(value)
    except ValueError:
        raise ValueError(f"terrain {name} needs a number after the colon ({forms}), got {text!r}") from None
    return kind(number)


__all__ = ["TERRAINS", "Boxes", "Flat", "HeightGrid", "Rough", "Slope", "Stairs", "parse_terrain"]
