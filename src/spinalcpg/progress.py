"""Progress bars: drawn on a terminal only, unless asked for everywhere (``--progress``).

Every bar of the package comes from :func:`progress_bar`. By default a bar is
drawn only when standard error is a terminal, so ``spinalcpg protocol > log 2>&1``
writes the results and no bar updates; :func:`draw_always` (the CLI's
``--progress``) draws them into any stream.
"""

from __future__ import annotations

_ALWAYS = {"on": False}


def draw_always(on: bool = True) -> None:
    """Draw bars even when standard error is not a terminal (``on``), or only on one (not ``on``)."""
    _ALWAYS["on"] = bool(on)


def progress_bar(iterable=None, *, total: int | None = None, desc: str = "", unit: str = "it",
                 smoothing: float = 0.1, initial: int = 0):
    """A ``tqdm`` bar over ``iterable`` or of ``total`` units, shown as the module docstring says."""
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc=desc, unit=unit, smoothing=smoothing, initial=initial,
                disable=False if _ALWAYS["on"] else None)
