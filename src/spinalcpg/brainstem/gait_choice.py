"""Choosing the gait: by the commanded speed, as animals do, or by a schedule.

Quadrupeds of every size change gait at about the same Froude number
``Fr = v^2 / (g h)`` (``h`` the hip height): walk to trot near 0.5, trot to gallop
between 2 and 3 (Alexander & Jayes 1983, J. Zool. 201:135; Alexander 1989,
Physiol. Rev. 69:1199), at the speeds where the next gait's cost of transport drops
below the current one's (Hoyt & Taylor 1981, Nature 292:239), and they change back at
a lower speed than up (hysteresis). :class:`GaitLadder` holds the gaits slowest first
with the speeds between them; :class:`AutoGaitController` walks at a commanded speed
in the ladder's gait for it, each gait's drive from its own calibrated velocity map,
and blends the drive over the CPG's gait change; :class:`GaitSchedule` names the gait
by time (a scripted sequence). Each is a ``descending`` function (``state -> Drive``)
whose drive names the gait (``Drive.gait``): the loop's CPG stage morphs into it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from spinalcpg.bodies.base import BodyState
from spinalcpg.brainstem.velocity import VelocityController, VelocityGains
from spinalcpg.brainstem.velocity_map import VelocityMap
from spinalcpg.conventions import GRAVITY_MPS2
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.drive import Drive, descending_drive, reset_descending
from spinalcpg.cpg.gaits import GAIT_TRANSITION_S, GAITS, transition_progress
from spinalcpg.params import check_number

#: Froude numbers of the walk -> trot and the trot -> gallop changes (Alexander & Jayes 1983).
FROUDE_WALK_TROT = 0.5
FROUDE_TROT_GALLOP = 2.5
#: Default hysteresis: a change up happens at ``(1 + h/2)`` of the ladder's speed, back down at ``(1 - h/2)``.
HYSTERESIS = 0.2


def froude_speed(froude: float, hip_height_m: float) -> float:
    """The speed (m/s) of Froude number ``froude`` for a hip height (m): ``sqrt(Fr g h)``."""
    check_number("froude", froude, 0.0, 100.0)
    check_number("hip_height_m", hip_height_m, 0.0, 10.0, open_low=True, unit="m")
    return math.sqrt(froude * GRAVITY_MPS2 * hip_height_m)


@dataclass(frozen=True)
class GaitLadder:
    """Gaits from slowest to fastest and the speeds at which one gives way to the next.

    Attributes:
        gaits: gait names (:data:`spinalcpg.cpg.gaits.GAITS`), slowest first, >= 1.
        change_mps: ``len(gaits) - 1`` speeds, increasing (m/s): between ``gaits[i]`` and ``gaits[i + 1]``.
        hysteresis: [-, [0, 1)]: the change up happens above ``change (1 + h/2)``, back down below
            ``change (1 - h/2)``; default :data:`HYSTERESIS`.
    """

    gaits: tuple[str, ...]
    change_mps: tuple[float, ...]
    hysteresis: float = HYSTERESIS

    def __post_init__(self) -> None:
        gaits, changes = tuple(self.gaits), tuple(float(v) for v in self.change_mps)
        if not gaits or any(g not in GAITS for g in gaits) or len(set(gaits)) != len(gaits):
            raise ValueError(f"gaits must be distinct names of {sorted(GAITS)}, got {self.gaits!r}")
        if len(changes) != len(gaits) - 1:
            raise ValueError(f"change_mps must hold {len(gaits) - 1} speeds (one per change), got {self.change_mps!r}")
        for i, v in enumerate(changes):
            check_number(f"change_mps[{i}]", v, 0.0, 20.0, open_low=True, unit="m/s")
        if any(b <= a for a, b in zip(changes, changes[1:], strict=False)):
            raise ValueError(f"change_mps must increase, got {self.change_mps!r}")
        check_number("hysteresis", self.hysteresis, 0.0, 0.999)
        object.__setattr__(self, "gaits", gaits)
        object.__setattr__(self, "change_mps", changes)

    @classmethod
    def from_froude(cls, gaits: Sequence[str], hip_height_m: float, top_mps: Mapping[str, float] | None = None,
                    froude: Sequence[float] = (FROUDE_WALK_TROT, FROUDE_TROT_GALLOP),
                    hysteresis: float = HYSTERESIS) -> GaitLadder:
        """The ladder of ``gaits`` changing at the Froude numbers ``froude`` (one per change).

        ``top_mps`` (gait -> its map's top speed): a change is moved down to where the
        slower gait can still go (its top speed over ``1 + h/2``), so the way up never asks a
        gait for more than it reaches.
        """
        if len(froude) < len(gaits) - 1:
            raise ValueError(f"froude must hold {len(gaits) - 1} numbers, got {froude!r}")
        changes = []
        for i in range(len(gaits) - 1):
            v = froude_speed(froude[i], hip_height_m)
            if top_mps is not None and gaits[i] in top_mps:
                v = min(v, top_mps[gaits[i]] / (1.0 + hysteresis / 2.0))
            changes.append(v)
        return cls(tuple(gaits), tuple(changes), hysteresis)

    def choose(self, speed_mps: float, current: str | None = None) -> str:
        """The gait for ``speed_mps`` (m/s): from ``current`` up or down past the hysteresis band,
        or (``current`` None or not on the ladder) the gait whose band holds the speed."""
        if current not in self.gaits:
            i = sum(1 for v in self.change_mps if speed_mps >= v)
            return self.gaits[i]
        i, h = self.gaits.index(current), self.hysteresis / 2.0
        while i < len(self.change_mps) and speed_mps > self.change_mps[i] * (1.0 + h):
            i += 1
        while i > 0 and speed_mps < self.change_mps[i - 1] * (1.0 - h):
            i -= 1
        return self.gaits[i]


@dataclass(frozen=True)
class Repertoire:
    """A robot's gaits for one body: the configs the CPG morphs between, their velocity maps, the ladder.

    Attributes:
        configs: gait -> :class:`~spinalcpg.cpg.config.SpinalCPGConfig` (the CPG stage's repertoire).
        maps: gait -> calibrated :class:`~spinalcpg.brainstem.velocity_map.VelocityMap` (those that have one).
        ladder: the :class:`GaitLadder` ``--gait auto`` climbs (gaits with a map).
    """

    configs: Mapping[str, SpinalCPGConfig]
    maps: Mapping[str, VelocityMap]
    ladder: GaitLadder

    def controller(self, speed_mps: float, yaw_rate_dps: float = 0.0,
                   gains: VelocityGains | None = None) -> AutoGaitController:
        """An :class:`AutoGaitController` for the command over this repertoire's maps and ladder."""
        return AutoGaitController(self.maps, self.ladder, speed_mps, yaw_rate_dps, gains)


def _blend(a: Drive, b: Drive, w: float) -> Drive:
    """The drive ``w`` of the way from ``a`` to ``b`` (b's gait)."""
    mix = {f: getattr(a, f) + (getattr(b, f) - getattr(a, f)) * w
           for f in ("steering", "amp_scale", "freq_scale", "arousal")}
    return Drive(gait=b.gait, **mix)


class AutoGaitController:
    """Walk at ``speed_mps`` and turn at ``yaw_rate_dps`` in the gait the ladder chooses for the speed.

    One :class:`~spinalcpg.brainstem.velocity.VelocityController` (its filters and integrals
    carry on through a gait change) reads the current gait's map; after a change the drive
    moves from the old gait's last drive to the new gait's over ``transition_s`` (raised
    cosine, as the CPG's morph), so the commands stay continuous.

    Args:
        maps: gait -> its config's calibrated :class:`~spinalcpg.brainstem.velocity_map.VelocityMap`;
            every gait of ``ladder`` needs one.
        ladder: the :class:`GaitLadder`.
        speed_mps, yaw_rate_dps: the command (as :class:`~spinalcpg.brainstem.velocity.VelocityController`).
        gains: the velocity feedback gains (default :class:`~spinalcpg.brainstem.velocity.VelocityGains`).
        transition_s: the gait change's duration (s, >= 0), the CPG stage's.

    Attributes:
        gait: the gait now; :attr:`changes`: ``(time s, gait)`` of every change since reset.
    """

    def __init__(self, maps: Mapping[str, VelocityMap], ladder: GaitLadder, speed_mps: float,
                 yaw_rate_dps: float = 0.0, gains: VelocityGains | None = None,
                 transition_s: float = GAIT_TRANSITION_S) -> None:
        if not isinstance(ladder, GaitLadder):
            raise ValueError(f"ladder must be a GaitLadder, got {type(ladder).__name__}")
        missing = [g for g in ladder.gaits if g not in maps]
        if missing:
            raise ValueError(f"maps: no velocity map for the ladder's gait(s) {missing}")
        check_number("transition_s", transition_s, 0.0, math.inf, unit="s")
        self.maps, self.ladder, self.transition_s = dict(maps), ladder, float(transition_s)
        self.velocity = VelocityController(self.maps[ladder.gaits[0]], speed_mps, yaw_rate_dps, gains)
        self.reset()

    def set_command(self, speed_mps: float, yaw_rate_dps: float = 0.0) -> None:
        """A new command; the gait follows it at the next step."""
        self.velocity.set_command(speed_mps, yaw_rate_dps)

    def reset(self) -> None:
        self.velocity.reset()
        self.gait: str | None = None
        self.changes: list[tuple[float, str]] = []
        self._last: Drive | None = None
        self._change: tuple[Drive, float] | None = None  # (drive at the change, time of the change)

    def __call__(self, state: BodyState) -> Drive:
        gait = self.ladder.choose(self.velocity.speed_mps, self.gait)
        if gait != self.gait:
            if self.gait is not None:
                self._change = (self._last, state.time)
            self.gait = gait
            self.changes.append((state.time, gait))
            self.velocity.map = self.maps[gait]
        drive = dataclasses.replace(self.velocity(state), gait=gait)
        if self._change is not None:
            before, since = self._change
            elapsed = state.time - since
            if elapsed >= self.transition_s:
                self._change = None
            else:
                drive = _blend(before, drive, transition_progress(elapsed, self.transition_s))
        self._last = drive
        return drive


class GaitSchedule:
    """Name the gait by time: ``[(t0, gait0), (t1, gait1), ...]`` (s, increasing), over another drive.

    Args:
        schedule: ``(time s, gait)`` pairs; from ``t_i`` on the drive names ``gait_i``
            (before the first time it names none).
        descending: the drive it adds the gait to: a fixed :class:`Drive` or a ``descending``
            function (a heading hold); its ``reset()`` is called with this one's.
    """

    def __init__(self, schedule: Sequence[tuple[float, str]],
                 descending: Drive | Callable[[BodyState], Drive] = Drive()) -> None:  # noqa: B008 -- frozen
        times = [float(t) for t, _ in schedule]
        increasing = all(b > a for a, b in zip(times, times[1:], strict=False))
        if not schedule or any(g not in GAITS for _, g in schedule) or not increasing:
            raise ValueError(f"schedule must be (time, gait) pairs with increasing times and gaits of "
                             f"{sorted(GAITS)}, got {schedule!r}")
        for i, t in enumerate(times):
            check_number(f"schedule[{i}] time", t, 0.0, math.inf, unit="s")
        self.schedule = [(t, g) for t, (_, g) in zip(times, schedule, strict=True)]
        self.descending = descending

    def reset(self) -> None:
        reset_descending(self.descending)

    def __call__(self, state: BodyState) -> Drive:
        drive = descending_drive(self.descending, state)
        gait = None
        for t, g in self.schedule:
            if state.time >= t:
                gait = g
        return drive if gait is None else dataclasses.replace(drive, gait=gait)
