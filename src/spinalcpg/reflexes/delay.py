"""A sensory delay: the stages after it see the body's state of ``delay_s`` seconds ago.

Real sensing and its transmission take time (tens of milliseconds in animals'
long loops and in robots' estimation pipelines). Put first in the loop, this
stage makes every later stage (brainstem, feedback, reflexes, gate) act on the
state of ``round(delay_s / dt)`` control steps earlier; the first steps after a
reset see the reset state.
"""

from __future__ import annotations

from collections import deque

from spinalcpg.params import check_number

#: Longest delay accepted (s).
MAX_DELAY_S: float = 1.0


class SensoryDelay:
    """Delays ``signals.state`` by ``delay_s`` (s, [0, 1]), whole control steps of ``dt`` (s)."""

    def __init__(self, delay_s: float, dt: float) -> None:
        check_number("feedback delay_s", delay_s, 0.0, MAX_DELAY_S)
        self.steps = int(round(delay_s / dt))
        self._states: deque = deque(maxlen=self.steps + 1)

    def reset(self) -> None:
        self._states.clear()

    def __call__(self, signals) -> None:
        self._states.append(signals.state)
        signals.state = self._states[0]
