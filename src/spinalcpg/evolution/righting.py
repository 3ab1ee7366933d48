"""Search for a robot's righting program (:mod:`spinalcpg.reflexes.righting`) with CMA-ES.

A program's genes are its period and four poses of 12 numbers, 49 numbers, at a fixed
``reach`` (:meth:`~spinalcpg.reflexes.righting.RightingGains.from_program`: the
registry's :attr:`~spinalcpg.bodies.registry.Robot.righting` prepends the reach).
The search starts from the robot's program in the registry (or the reflex's
defaults). Its fitness is measured from random starts (a uniformly random
orientation, dropped, as dm_control's tasks start; :meth:`MujocoBody.reset`) on
the robot's shipped trot with the default reflexes and this program: the
fraction of starts *righted* (upright within the deadline and not fallen after,
the robustness table's rule, :func:`spinalcpg.bodies.falls.righted`, by default with the table's
3 s deadline; a shorter ``deadline_s`` selects programs that right the robot with time to spare, for
starts the search never saw) plus
``UP_WEIGHT`` x the mean up-axis z over each run's second half (a gradient
where no start is righted yet). The starts use seeds ``seed .. seed + starts - 1``:
choose ones the figures you report do not use (the table uses 0..49).

The best program so far is written atomically after every generation, so an
interrupted search keeps it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import cma
import numpy as np

from spinalcpg.atomic import write_json_atomic
from spinalcpg.bodies.falls import RIGHTING_DEADLINE_S, righted
from spinalcpg.params import check_fields, param
from spinalcpg.presets import build
from spinalcpg.progress import progress_bar
from spinalcpg.reflexes.righting import MAX_REACH, Righting, RightingGains
from spinalcpg.sim.conditions import Conditions, run_walk

#: Weight of the mean up-axis z (in [-1, 1]) beside the righted fraction (in [0, 1]).
UP_WEIGHT: float = 0.25
#: The starts a search may use (:attr:`RightingSearch.start`).
SEARCH_STARTS: tuple[str, ...] = ("random", "back")
#: Bounds of the program's period (s).
PERIOD_BOUNDS: tuple[float, float] = (0.3, 2.5)


@dataclass(frozen=True)
class RightingSearch:
    """Settings of a search.

    Attributes:
        reach: the program's largest ``|command|`` [-, [1, MAX_REACH]]; the poses' genes lie in
            ``[-reach, reach]``. Default 4.5 (on the Go2: the abduction's whole range, and the thighs swung
            round over the back).
        starts: random starts per evaluation [-, [1, 1000]]; default 16.
        seed: the first start's seed [-, [0, 1e9]]; default 1000 (away from the table's 0..49).
        seconds: each start's run [s, (RIGHTING_DEADLINE_S, 60]]; default 4.
        deadline_s: a start counts as righted if upright within this long [s, (0, seconds]]; default
            :data:`~spinalcpg.bodies.falls.RIGHTING_DEADLINE_S` (3, the figures' rule).
        generations: CMA-ES generations [-, [1, 10000]]; default 30.
        popsize: CMA-ES population [-, [4, 1000]]; default 10.
        sigma: CMA-ES initial step, as a fraction of ``reach`` [-, (0, 2]]; default 0.5.
        start: ``"random"`` (default: a random orientation) or ``"back"`` (on its back, rolled up to
            +-0.3 rad; :meth:`~spinalcpg.bodies.base.MujocoBody.reset`): the hardest starts, to find a
            program that rolls the robot off its back before refining it on random starts.
    """

    reach: float = param(4.5, "-", 1.0, MAX_REACH, "largest |command| of the program")
    starts: int = param(16, "-", 1, 1000, "random starts per evaluation", integer=True)
    seed: int = param(1000, "-", 0, 10 ** 9, "first start's seed", integer=True)
    seconds: float = param(4.0, "s", RIGHTING_DEADLINE_S, 60.0, "length of each start's run", open_low=True)
    deadline_s: float = param(RIGHTING_DEADLINE_S, "s", 0.0, 60.0, "upright within this long counts", open_low=True)
    generations: int = param(30, "-", 1, 10_000, "CMA-ES generations", integer=True)
    popsize: int = param(10, "-", 4, 1000, "CMA-ES population", integer=True)
    sigma: float = param(0.5, "-", 0.0, 2.0, "initial step / reach", open_low=True)
    start: str = "random"

    def __post_init__(self) -> None:
        check_fields(self)
        if self.deadline_s > self.seconds:
            raise ValueError(f"deadline_s must be <= seconds ({self.seconds:g}), got {self.deadline_s!r}")
        if self.start not in SEARCH_STARTS:
            raise ValueError(f"start must be one of {SEARCH_STARTS}, got {self.start!r}")


def program_gains(genes, reach: float) -> RightingGains:
    """The :class:`RightingGains` of the genes ``(period_s, back, side, rock, rock_cos x 12 each)`` at ``reach``."""
    return RightingGains.from_program((reach, *genes))


def start_score(robot: str, genes, reach: float, seed: int, seconds: float,
                start: str = "random", deadline_s: float = RIGHTING_DEADLINE_S) -> tuple[bool, float]:
    """One ``start`` (random or on its back) with the program: ``(righted within deadline_s, mean up-axis z
    over the run's second half)`` (pure)."""
    conditions = Conditions(start=start, reflexes=("default", Righting.name))
    body, cpg, _ = build(robot, scene=conditions.scene(seed))
    result = run_walk(body, cpg, conditions, seconds, seed, record=True,
                      reflex_gains={Righting.name: program_gains(genes, reach)})
    trace = result.trace
    success = righted(trace.time_s, trace.up_z, trace.position[:, 2], body.standing_height, deadline_s)
    return success, float(np.mean(trace.up_z[len(trace.up_z) // 2:]))


def search_righting(robot: str, settings: RightingSearch, backend, out: str | Path,
                    start_from: RightingGains | None = None) -> dict:
    """Run the search; writes ``{"robot", "righting": [reach, period, ...], "righted", ...}`` to ``out``
    after every generation (atomically) and returns the last record written.

    ``start_from``: the program the search starts from; None for the robot's own (its registry entry's,
    or the reflex's defaults where it has none)."""
    reach = settings.reach
    n_genes = len(RightingGains().program()) - 2  # the poses' numbers
    low = np.array([PERIOD_BOUNDS[0]] + [-reach] * n_genes)
    high = np.array([PERIOD_BOUNDS[1]] + [reach] * n_genes)
    first = RightingGains.for_robot(robot) if start_from is None else start_from
    x0 = np.clip(first.program()[1:], low, high)
    es = cma.CMAEvolutionStrategy(x0, settings.sigma * reach, {
        "popsize": settings.popsize, "bounds": [list(low), list(high)], "seed": settings.seed + 1, "verbose": -9})
    seeds = range(settings.seed, settings.seed + settings.starts)
    best: dict = {}
    started = time.time()
    bar = progress_bar(total=settings.generations, desc=f"righting {robot}", unit="gen")
    for generation in range(settings.generations):
        population = es.ask()
        work = [(robot, tuple(x), reach, s, settings.seconds, settings.start, settings.deadline_s)
                for x in population for s in seeds]
        scores = iter(backend.map(start_score, work))
        fitness = []
        for x in population:
            runs = [next(scores) for _ in seeds]
            successes = sum(ok for ok, _ in runs)
            value = successes / len(runs) + UP_WEIGHT * float(np.mean([up for _, up in runs]))
            fitness.append(-value)
            if not best or value > best["fitness"]:
                best = {"robot": robot, "righting": [reach, *map(float, x)], "fitness": value,
                        "righted": successes, "starts": len(runs), "start": settings.start,
                        "deadline_s": settings.deadline_s,
                        "start_seeds": [seeds[0], seeds[-1]]}
        es.tell(population, fitness)
        best.update(generations=generation + 1, evaluations=(generation + 1) * settings.popsize,
                    wall_s=round(time.time() - started, 1))
        write_json_atomic(out, best)
        bar.update(1)
        bar.set_postfix(best=f"{best['righted']}/{best['starts']}")
    bar.close()
    return best
