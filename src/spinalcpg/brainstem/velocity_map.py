"""The calibrated velocity map of a config: from a commanded speed and yaw rate to the CPG's drive.

A config's map is measured on its robot (:mod:`spinalcpg.sim.velocity_calibration`,
``spinalcpg calibrate``) and stored with it, in the config file's
``metadata.velocity_map`` (:meth:`VelocityMap.to_dict`)::

    {"version": 1,
     "speed": {"speed_mps": [...], "freq_scale": [...], "amp_scale": [...]},
     "turn": {"speed_mps": [...], "steering": [...], "yaw_rate_dps": [[...], ...], "max_steering": [...]},
     "grid": {...the raw measurements...},
     "provenance": {"command": ..., "seeds": [...], "seconds": ..., "date": ..., "machine": ..., "method": ...}}

**Speed.** ``speed`` is a path through the (freq_scale, amp_scale) grid: nodes whose
measured forward speed (m/s) rises strictly from node to node; a speed between two
nodes gets the drive interpolated linearly between them, a speed below the slowest
node the slowest node's frequency with its amplitude scaled down toward 0 (0 m/s:
amplitude 0, the robot stands), a speed above the fastest the fastest node's drive.
:func:`fit_speed_path` chooses the path from a measured grid.

**Turning.** ``turn`` holds, at a few speeds (levels, m/s, increasing), the steady yaw
rate (deg/s, + counter-clockwise, :data:`spinalcpg.conventions.YAW_RATE_SIGN`) at each
steering (increasing, in [-1, 1]); per level it never rises with steering (+ steering
turns right: :data:`~spinalcpg.conventions.STEERING_YAW_SIGN`), and ``max_steering`` is
the largest ``|steering|`` that did not fall there. Between levels the curves are
interpolated linearly in speed (held beyond the ends); a yaw rate is turned into
steering by inverting the curve, clipped to what it reaches. :func:`fit_turn_table`
makes a measured table monotonic.

Every bad field raises ``ValueError`` naming it (``velocity_map.speed.freq_scale``, ...).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from spinalcpg.conventions import STEERING_YAW_SIGN
from spinalcpg.cpg.network import AMP_SCALE_RANGE, FREQ_SCALE_RANGE, STEERING_RANGE

#: The map format's version.
MAP_VERSION = 1
#: Largest speed a map may hold (m/s).
MAX_MAP_SPEED_MPS = 20.0
#: Largest yaw rate a map may hold (deg/s).
MAX_MAP_YAW_RATE_DPS = 1000.0


@dataclass(frozen=True)
class VelocityMap:
    """A config's calibrated map (see the module docstring); build it with :meth:`from_dict`.

    Attributes:
        speed_mps, freq_scale, amp_scale: ``(P,)`` the speed path's nodes.
        turn_speed_mps: ``(L,)`` the turning levels' speeds (m/s).
        steering: ``(S,)`` the steering values measured at each level.
        yaw_rate_dps: ``(L, S)`` steady yaw rates (deg/s, + counter-clockwise).
        max_steering: ``(L,)`` the largest usable ``|steering|`` per level.
        provenance: how it was made (command, seeds, date, machine, method).
        grid: the raw measurements it was fitted to (free-form JSON).
    """

    speed_mps: np.ndarray
    freq_scale: np.ndarray
    amp_scale: np.ndarray
    turn_speed_mps: np.ndarray
    steering: np.ndarray
    yaw_rate_dps: np.ndarray
    max_steering: np.ndarray
    provenance: dict = field(default_factory=dict)
    grid: dict = field(default_factory=dict)

    @property
    def top_speed_mps(self) -> float:
        """The fastest node's speed (m/s): the largest speed the map commands."""
        return float(self.speed_mps[-1])

    # -- the map ---------------------------------------------------------------------
    def drive_for(self, speed_mps: float) -> tuple[float, float]:
        """``(freq_scale, amp_scale)`` for a forward speed (m/s; clipped to [0, top speed])."""
        v = min(max(float(speed_mps), 0.0), self.top_speed_mps)
        if v < self.speed_mps[0]:
            return float(self.freq_scale[0]), float(self.amp_scale[0] * v / self.speed_mps[0])
        return (float(np.interp(v, self.speed_mps, self.freq_scale)),
                float(np.interp(v, self.speed_mps, self.amp_scale)))

    def turn_curve(self, speed_mps: float) -> tuple[np.ndarray, np.ndarray]:
        """``(steering, yaw rate in deg/s)`` at a speed (m/s): the levels interpolated, cut to the usable steering."""
        levels = self.turn_speed_mps
        v = min(max(float(speed_mps), levels[0]), levels[-1])
        k = int(np.clip(np.searchsorted(levels, v) - 1, 0, max(len(levels) - 2, 0)))
        if len(levels) == 1:
            yaw, usable = self.yaw_rate_dps[0], self.max_steering[0]
        else:
            w = (v - levels[k]) / (levels[k + 1] - levels[k])
            yaw = (1 - w) * self.yaw_rate_dps[k] + w * self.yaw_rate_dps[k + 1]
            usable = min(self.max_steering[k], self.max_steering[k + 1])
        keep = np.abs(self.steering) <= usable + 1e-12
        return self.steering[keep], yaw[keep]

    def yaw_range_dps(self, speed_mps: float) -> tuple[float, float]:
        """The smallest and largest steady yaw rate (deg/s) the map reaches at a speed (m/s)."""
        _, yaw = self.turn_curve(speed_mps)
        return float(yaw.min()), float(yaw.max())

    def steering_for(self, yaw_rate_dps: float, speed_mps: float) -> float:
        """The steering in [-1, 1] for a yaw rate (deg/s, + counter-clockwise) at a speed (m/s),
        clipped to the usable steering there.

        A yaw rate beyond the curve's reach is clipped to its nearest end; where the curve is flat
        (a run of steering values that all turn alike, e.g. no turning at all at the slowest speed),
        the steering nearest 0 of that run.
        """
        steering, yaw = self.turn_curve(speed_mps)
        # yaw falls with steering (STEERING_YAW_SIGN < 0): work on its negative, which rises
        rising = STEERING_YAW_SIGN * yaw
        target = min(max(STEERING_YAW_SIGN * yaw_rate_dps, float(rising[0])), float(rising[-1]))
        first = int(np.searchsorted(rising, target, side="left"))
        last = int(np.searchsorted(rising, target, side="right")) - 1
        if first <= last:  # the target is reached exactly, over steering[first] .. steering[last]
            return float(min(max(0.0, steering[first]), steering[last]))
        return float(np.interp(target, rising[last:first + 1], steering[last:first + 1]))

    # -- files -----------------------------------------------------------------------
    def to_dict(self) -> dict:
        """The JSON form stored as a config's ``metadata.velocity_map``."""
        return {
            "version": MAP_VERSION,
            "speed": {"speed_mps": _floats(self.speed_mps), "freq_scale": _floats(self.freq_scale),
                      "amp_scale": _floats(self.amp_scale)},
            "turn": {"speed_mps": _floats(self.turn_speed_mps), "steering": _floats(self.steering),
                     "yaw_rate_dps": [_floats(row) for row in self.yaw_rate_dps],
                     "max_steering": _floats(self.max_steering)},
            "grid": self.grid,
            "provenance": self.provenance,
        }

    @classmethod
    def from_dict(cls, doc: object, where: str = "velocity_map") -> VelocityMap:
        """Check and read :meth:`to_dict`'s form; ValueError naming the field (``where.speed.freq_scale``)."""
        _object(doc, where)
        if doc.get("version") != MAP_VERSION:
            raise ValueError(f"field '{where}.version' must be {MAP_VERSION}, got {doc.get('version')!r}")
        unknown = set(doc) - {"version", "speed", "turn", "grid", "provenance"}
        if unknown:
            raise ValueError(f"unknown field '{where}.{sorted(unknown)[0]}'")
        speed, turn = _object(doc.get("speed"), f"{where}.speed"), _object(doc.get("turn"), f"{where}.turn")
        nodes = {name: _vector(speed, name, f"{where}.speed", low, high)
                 for name, (low, high) in (("speed_mps", (0.0, MAX_MAP_SPEED_MPS)),
                                           ("freq_scale", FREQ_SCALE_RANGE), ("amp_scale", AMP_SCALE_RANGE))}
        if len({len(v) for v in nodes.values()}) != 1:
            raise ValueError(f"fields '{where}.speed.*' must have the same length, got "
                             f"{ {k: len(v) for k, v in nodes.items()} }")
        _rising(nodes["speed_mps"], f"{where}.speed.speed_mps", above_zero=True)
        levels = _vector(turn, "speed_mps", f"{where}.turn", 0.0, MAX_MAP_SPEED_MPS)
        _rising(levels, f"{where}.turn.speed_mps")
        steering = _vector(turn, "steering", f"{where}.turn", *STEERING_RANGE)
        _rising(steering, f"{where}.turn.steering")
        usable = _vector(turn, "max_steering", f"{where}.turn", 0.0, 1.0)
        rows = turn.get("yaw_rate_dps")
        name = f"{where}.turn.yaw_rate_dps"
        if not isinstance(rows, list) or len(rows) != len(levels) or len(usable) != len(levels):
            raise ValueError(f"fields '{name}' and '{where}.turn.max_steering' must have one entry per "
                             f"level ({len(levels)})")
        yaw = np.array([_vector({"row": r}, "row", name, -MAX_MAP_YAW_RATE_DPS, MAX_MAP_YAW_RATE_DPS)
                        for r in rows]) if rows else np.zeros((0, len(steering)))
        if yaw.shape != (len(levels), len(steering)):
            raise ValueError(f"field '{name}' must be {len(levels)} rows of {len(steering)} numbers")
        if np.any(STEERING_YAW_SIGN * np.diff(yaw, axis=1) < 0):
            raise ValueError(f"field '{name}': the yaw rate must not rise with steering (+ turns right)")
        if 0.0 not in steering.tolist():
            raise ValueError(f"field '{where}.turn.steering' must include 0")
        for key in ("grid", "provenance"):
            _object(doc.get(key, {}), f"{where}.{key}")
        return cls(nodes["speed_mps"], nodes["freq_scale"], nodes["amp_scale"], levels, steering, yaw, usable,
                   dict(doc.get("provenance", {})), dict(doc.get("grid", {})))


# -- fitting a measured grid (pure functions: the measurements come from sim.velocity_calibration) --
def fit_speed_path(speed: np.ndarray, usable: np.ndarray, cost: np.ndarray) -> list[tuple[int, int]]:
    """The speed path through a measured ``(F, A)`` grid: a list of ``(i, j)`` grid indices.

    Args:
        speed: ``(F, A)`` measured forward speed (m/s) at freq_scale ``i`` (increasing) and
            amp_scale ``j`` (increasing).
        usable: ``(F, A)`` bool, the points that did not fall (and walked forward).
        cost: ``(F, A)`` cost of transport (lower is better), finite where usable.

    Returns:
        The path: each step moves to a neighbour with neither index smaller (``(i, j+1)``,
        ``(i+1, j)`` or ``(i+1, j+1)``), onto a usable point, with a strictly higher speed, so the
        speeds along it rise strictly. Of all such paths, the one spanning the widest speed
        range (fastest end, then slowest start), then of the lowest summed cost.

    Raises:
        ValueError: if no grid point is usable.
    """
    speed, usable, cost = np.asarray(speed, float), np.asarray(usable, bool), np.asarray(cost, float)
    if not usable.any():
        raise ValueError("no grid point walked without a fall: no speed path")
    n_f, n_a = speed.shape
    best: dict[tuple[int, int], tuple[float, float, list]] = {}  # node -> (start speed, cost, path)
    for total in range(n_f + n_a - 1):  # nodes in an order where every predecessor comes first
        for i in range(max(0, total - n_a + 1), min(n_f, total + 1)):
            j = total - i
            if not usable[i, j]:
                continue
            candidate = (speed[i, j], cost[i, j], [(i, j)])  # a path of its own
            for di, dj in ((0, 1), (1, 0), (1, 1)):
                prev = (i - di, j - dj)
                if prev in best and speed[prev] < speed[i, j]:
                    start, summed, path = best[prev]
                    if (start, summed + cost[i, j]) < candidate[:2]:
                        candidate = (start, summed + cost[i, j], [*path, (i, j)])
            best[(i, j)] = candidate
    end = max(best, key=lambda node: (speed[node] - best[node][0], -best[node][1]))
    return best[end][2]


def monotone_decreasing(values: np.ndarray) -> np.ndarray:
    """The least-squares non-increasing sequence closest to ``values`` (pool adjacent violators)."""
    blocks: list[list[float]] = []  # [mean, count]
    for v in np.asarray(values, float):
        blocks.append([v, 1.0])
        while len(blocks) > 1 and blocks[-2][0] < blocks[-1][0]:
            mean, count = blocks.pop()
            blocks[-1] = [(blocks[-1][0] * blocks[-1][1] + mean * count) / (blocks[-1][1] + count),
                          blocks[-1][1] + count]
    return np.concatenate([np.full(int(count), mean) for mean, count in blocks])


def fit_turn_table(steering: np.ndarray, yaw_rate_dps: np.ndarray, fell: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Monotonic yaw-rate curves and usable steering from a measured turning table.

    Args:
        steering: ``(S,)`` increasing, including 0.
        yaw_rate_dps: ``(L, S)`` measured steady yaw rates (deg/s, + counter-clockwise).
        fell: ``(L, S)`` bool, where some run fell.

    Returns:
        ``(yaw, max_steering)``: ``(L, S)`` each row made non-increasing in steering
        (:func:`monotone_decreasing`, fitted to the points that did not fall; the others take
        their neighbour's value), and ``(L,)`` the largest ``|steering|`` up to which no run fell
        on either side.
    """
    steering = np.asarray(steering, float)
    out = np.empty_like(np.asarray(yaw_rate_dps, float))
    usable = np.empty(len(out))
    for level, (row, down) in enumerate(zip(np.asarray(yaw_rate_dps, float), np.asarray(fell, bool), strict=True)):
        fallen_at = np.abs(steering[down])
        limit = float(np.max(np.abs(steering)))
        if fallen_at.size:
            below = np.abs(steering)[np.abs(steering) < fallen_at.min()]
            limit = float(below.max()) if below.size else 0.0
        keep = np.abs(steering) <= limit
        fitted = monotone_decreasing(STEERING_YAW_SIGN * -row[keep]) * -STEERING_YAW_SIGN
        out[level] = np.interp(steering, steering[keep], fitted)
        usable[level] = limit
    return out, usable


def _floats(values) -> list[float]:
    return [float(v) for v in values]


def _object(value: object, name: str) -> dict:
    if not isinstance(value, dict):
        raise ValueError(f"field '{name}' must be an object, got {type(value).__name__}")
    return value


def _vector(doc: dict, key: str, where: str, low: float, high: float) -> np.ndarray:
    name = f"{where}.{key}" if key != "row" else where
    value = doc.get(key)
    if not isinstance(value, list) or not value:
        raise ValueError(f"field '{name}' must be a non-empty list of numbers, got {value!r}")
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not low <= v <= high:
            raise ValueError(f"field '{name}' must hold numbers in [{low:g}, {high:g}], got {v!r}")
    return np.array(value, dtype=float)


def _rising(values: np.ndarray, name: str, above_zero: bool = False) -> None:
    if np.any(np.diff(values) <= 0) or (above_zero and values[0] <= 0):
        raise ValueError(f"field '{name}' must rise strictly{' from above 0' if above_zero else ''}, "
                         f"got {values.tolist()}")
