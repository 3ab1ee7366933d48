"""The CMA-ES loop: ask, evaluate in parallel, tell, checkpoint, write the best.

CMA-ES is Hansen's ``cma`` package, used as documented: the normalised genome
lives in the box [0, 1]^n (``bounds``), ``popsize`` and ``seed`` are options,
and the run stops when ``es.stop()`` reports one of cma's own termination
criteria (``maxiter`` = the generation budget, ``tolfun``, ``tolx``, ...) or
the wall-clock budget is spent. cma minimises, so it is told ``-fitness``.

Seeds. ``seed`` (>= 1; cma treats 0 as "seed from the clock") seeds cma's
sampling. The rollouts of generation ``g`` start from the perturbation seeds
``SeedSequence([seed, g]).generate_state(n_seeds)``, the same for every
individual of the generation (common random numbers: individuals are compared
on the same starts) and new every generation (no config wins by fitting a fixed
set of starts). The same seed and settings give the same run on every backend.

Files. After every generation the checkpoint (settings, cma's state, the best
so far, the history) and the output cpg_config.json (the best so far) are
written atomically, so an interrupted run (Ctrl-C, a kill) leaves both, and
``resume=True`` continues from the checkpoint exactly where the run stopped
(cma samples from numpy's global generator, whose state is saved with cma's,
so a resumed run equals an uninterrupted one). The checkpoint is plain JSON
numbers, checked field by field before a resumed run starts
(:mod:`spinalcpg.evolution.checkpoint`): no file can make it run code.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import cma
import numpy as np

from spinalcpg.atomic import write_json_atomic
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.io import load_cpg_config, save_cpg_config
from spinalcpg.evolution.checkpoint import RunState, checkpoint_doc, read_checkpoint, restore_cma
from spinalcpg.evolution.fitness import TERRAIN_LAYOUTS, FitnessWeights, RolloutTask, evaluate_genome, mean_metrics
from spinalcpg.evolution.genome import Genome
from spinalcpg.progress import progress_bar
from spinalcpg.reflexes import reflex_names
from spinalcpg.sim.conditions import Conditions, parse_conditions


@dataclass(frozen=True)
class EvolutionSettings:
    """What a run searches and how (everything that must match to resume).

    Attributes:
        robot: body name. gait: gait name (provenance; the offsets are the base config's).
        seconds: rollout length (s), > 0. Default 8.
        seeds: rollouts per genome (perturbed starts), >= 1. Default 3.
        popsize: CMA-ES population size, >= 2. Default 10.
        sigma0: initial step size in normalised units (0, 1). Default 0.2.
        seed: seeds cma and the rollout starts, >= 1. Default 1.
        perturbation: start perturbation scale [0, 1]. Default 0.5.
        weights: fitness weights.
        conditions: condition specs (:func:`~spinalcpg.sim.conditions.parse_conditions`, e.g.
            ``boxes:0.06+kick:1``); every seed runs under each. Default ``("flat",)``.
        reflexes: the reflexes of every rollout (``none``, ``default``, ``all`` or names), kept as the names they
            stand for on ``robot`` (``"posture,sway,righting"``; ``"none"``): a checkpoint or a provenance then
            says what ran, whatever a later ``default`` means. Default none.
        layouts: random terrains are laid out in this many ways, picked by each rollout's seed, >= 1.
            Default :data:`~spinalcpg.evolution.fitness.TERRAIN_LAYOUTS` (4).
        careful_of: None (default), or the path of a cpg_config.json whose careful gait is evolved: every
            rollout walks that config with terrain caution and the genome's config as its careful gait
            (:attr:`~spinalcpg.evolution.fitness.RolloutTask.fast_config`); the body profile is the
            fast gait's, so the genome must not search it.
    """

    robot: str
    gait: str
    seconds: float = 8.0
    seeds: int = 3
    popsize: int = 10
    sigma0: float = 0.2
    seed: int = 1
    perturbation: float = 0.5
    weights: FitnessWeights = field(default_factory=FitnessWeights)
    conditions: tuple[str, ...] = ("flat",)
    reflexes: str = "none"
    layouts: int = TERRAIN_LAYOUTS
    careful_of: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "conditions", tuple(self.conditions))
        if not self.conditions:
            raise ValueError("conditions must name at least one condition, e.g. ('flat',)")
        object.__setattr__(self, "reflexes", ",".join(reflex_names(self.reflexes, self.robot)) or "none")
        self.rollout_conditions()  # ValueError naming a bad spec
        checks = (
            ("seconds", math.isfinite(self.seconds) and self.seconds > 0, "a number > 0"),
            ("seeds", self.seeds >= 1, "an integer >= 1"),
            ("layouts", self.layouts >= 1, "an integer >= 1"),
            ("popsize", self.popsize >= 2, "an integer >= 2"),
            ("sigma0", 0.0 < self.sigma0 < 1.0, "in (0, 1)"),
            ("seed", self.seed >= 1, "an integer >= 1 (cma treats 0 as 'from the clock')"),
            ("perturbation", 0.0 <= self.perturbation <= 1.0, "in [0, 1]"),
        )
        for name, ok, what in checks:
            if not ok:
                raise ValueError(f"{name} must be {what}, got {getattr(self, name)!r}")

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def rollout_conditions(self) -> tuple[Conditions, ...]:
        """The :class:`~spinalcpg.sim.conditions.Conditions` of :attr:`conditions` with :attr:`reflexes`, the heading
        free on every robot (the fitness scores drift and heading, which a held heading would hide)."""
        return tuple(dataclasses.replace(parse_conditions(spec, self.reflexes), hold_heading=False)
                     for spec in self.conditions)


@dataclass(frozen=True)
class Budget:
    """When to stop (besides cma's own criteria).

    Attributes:
        generations: total generations of the run (a resumed run counts the earlier ones), >= 1.
        minutes: wall-clock budget of the whole run (min), None for none.
    """

    generations: int = 30
    minutes: float | None = None

    def __post_init__(self) -> None:
        if self.generations < 1:
            raise ValueError(f"generations must be >= 1, got {self.generations!r}")
        if self.minutes is not None and not (math.isfinite(self.minutes) and self.minutes > 0):
            raise ValueError(f"minutes must be a number > 0, got {self.minutes!r}")


def generation_seeds(seed: int, generation: int, n: int) -> tuple[int, ...]:
    """The rollout start seeds of ``generation`` (see the module docstring)."""
    return tuple(int(s) for s in np.random.SeedSequence([seed, generation]).generate_state(n))


def evolve(settings: EvolutionSettings, genome: Genome, backend, out: str | Path, checkpoint: str | Path, *,
           budget: Budget = Budget(), resume: bool = False, provenance: dict | None = None,
           progress: bool = True) -> RunState:
    """Run (or resume) CMA-ES; write the checkpoint and the best config every generation.

    Args:
        settings: the search settings.
        genome: genes, base config and base profile.
        backend: where to evaluate (:mod:`spinalcpg.parallel`).
        out: the cpg_config.json to write (the best so far).
        checkpoint: the checkpoint file (JSON).
        budget: generations and wall-clock limits.
        resume: continue from ``checkpoint`` (its settings and genes must match).
        provenance: extra provenance for the output's metadata (e.g. the base config's source).
        progress: show a progress bar per generation.

    Returns:
        The final :class:`RunState`. On KeyboardInterrupt the files of the last
        finished generation are kept, and the interrupt is re-raised.

    Raises:
        ValueError: resuming from a missing or mismatched checkpoint.
    """
    fast_config = _fast_config(settings, genome)
    task = RolloutTask(settings.robot, genome, settings.seconds, settings.perturbation, settings.weights,
                       settings.rollout_conditions(), settings.layouts, fast_config)
    identity = _identity(settings, genome, fast_config)
    if resume:  # every field is checked before the fresh strategy takes the numbers
        fields, random_state, state = read_checkpoint(Path(checkpoint), identity, genome.size, settings.popsize)
        es = _new_es(settings, genome, budget)
        restore_cma(es, fields, random_state)
    else:
        es = _new_es(settings, genome, budget)
        state = RunState()
    es.opts.set({"maxiter": budget.generations})  # a resumed run may extend the budget
    bar = _bar(budget.generations, state.generation, settings.robot) if progress else None
    started = time.perf_counter() - state.elapsed_s
    try:
        while not _should_stop(es, state, budget, started):
            _generation(es, state, task, settings, backend)
            state.elapsed_s = time.perf_counter() - started
            state.history[-1]["elapsed_s"] = round(state.elapsed_s, 1)
            _write_checkpoint(Path(checkpoint), identity, es, state)
            _write_best(Path(out), settings, genome, state, budget, provenance)
            if bar is not None:
                last = state.history[-1]
                bar.set_postfix(best=f"{state.best_fitness:.3f}", mean=f"{last['mean']:.3f}")
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return state


def _generation(es, state: RunState, task: RolloutTask, settings: EvolutionSettings, backend) -> None:
    seeds = generation_seeds(settings.seed, state.generation, settings.seeds)
    xs = es.ask()
    runs = backend.map(evaluate_genome, [(task, np.asarray(x), seeds) for x in xs])
    fitness = [float(np.mean([score for score, _ in r])) for r in runs]
    es.tell(xs, [-f for f in fitness])
    state.generation += 1
    state.genomes += len(xs)
    state.rollouts += len(xs) * len(seeds) * len(task.conditions)
    i = int(np.argmax(fitness))
    if fitness[i] > state.best_fitness:
        state.best_fitness = fitness[i]
        state.best_x = [float(v) for v in xs[i]]
        state.best_generation = state.generation
        state.best_metrics = mean_metrics([m for _, m in runs[i]])
    state.history.append({"generation": state.generation, "best": fitness[i], "mean": float(np.mean(fitness)),
                          "sigma": float(es.sigma)})


def _should_stop(es, state: RunState, budget: Budget, started: float) -> bool:
    stop = dict(es.stop())
    if budget.minutes is not None and time.perf_counter() - started >= 60.0 * budget.minutes:
        stop["minutes"] = budget.minutes
    if stop:
        state.stop = {k: (v if isinstance(v, (int, float, str)) else str(v)) for k, v in stop.items()}
    return bool(stop)


def _fast_config(settings: EvolutionSettings, genome: Genome) -> SpinalCPGConfig | None:
    """The fast gait of ``settings.careful_of`` (None without it); ValueError if the genome searches the body
    or its body profile is not the one the fast gait's file was tuned on (one body walks both gaits)."""
    if settings.careful_of is None:
        return None
    if genome.searches_profile:
        raise ValueError("careful_of: a careful gait walks the fast gait's body, so the genome must not search "
                         "the body profile (--no-profile)")
    config, meta = load_cpg_config(settings.careful_of)
    fast_profile = meta.get("body_profile") or {}
    if any(genome.base_profile.get(name) != value for name, value in fast_profile.items()):
        raise ValueError(f"careful_of: {settings.careful_of} was tuned on another body profile than the base "
                         f"config's ({fast_profile} against {genome.base_profile})")
    return config


def _identity(settings: EvolutionSettings, genome: Genome, fast_config: SpinalCPGConfig | None) -> dict:
    """What a checkpoint must match to be resumed, as JSON (the default ``layouts`` and ``careful_of`` are
    left out, so that checkpoints written before those settings existed still resume; with ``careful_of``,
    the fast gait's config itself is part of it, not only its path)."""
    fields = settings.to_dict()
    if fields["layouts"] == TERRAIN_LAYOUTS:
        del fields["layouts"]
    if fields["careful_of"] is None:
        del fields["careful_of"]
    return json.loads(json.dumps({
        "settings": fields,
        "genes": [dataclasses.asdict(g) for g in genome.genes],
        "base_config": dataclasses.asdict(genome.base_config),
        "base_profile": genome.base_profile,
        **({} if fast_config is None else {"fast_config": dataclasses.asdict(fast_config)}),
    }))


def _write_checkpoint(path: Path, identity: dict, es, state: RunState) -> None:
    write_json_atomic(path, checkpoint_doc(identity, es, state))


def _new_es(settings: EvolutionSettings, genome: Genome, budget: Budget) -> cma.CMAEvolutionStrategy:
    return cma.CMAEvolutionStrategy(genome.initial(), settings.sigma0, {
        "bounds": [0.0, 1.0], "popsize": settings.popsize, "seed": settings.seed,
        "maxiter": budget.generations, "verbose": -9, "verb_log": 0, "verb_disp": 0,
    })


def _write_best(path: Path, settings: EvolutionSettings, genome: Genome, state: RunState, budget: Budget,
                provenance: dict | None) -> None:
    from spinalcpg import __version__

    config, profile = genome.decode(np.asarray(state.best_x))
    metadata = {
        "fitness": state.best_fitness,
        "generation": state.best_generation,
        "metrics": state.best_metrics,
        "body_profile": profile,
        "genome": genome.values(np.asarray(state.best_x)),
        "provenance": {
            "method": "cma-es",
            "robot": settings.robot,
            "gait": settings.gait,
            "seed": settings.seed,
            "budget": {"generations_run": state.generation, "generations_max": budget.generations,
                       "minutes_max": budget.minutes, "popsize": settings.popsize,
                       "genomes_evaluated": state.genomes, "rollouts": state.rollouts,
                       "rollout_seconds": settings.seconds, "seeds_per_genome": settings.seeds,
                       "wall_s": round(state.elapsed_s, 1)},
            "settings": settings.to_dict(),
            "stop": state.stop,
            "package_version": __version__,
            "cma_version": cma.__version__,
            "date": datetime.date.today().isoformat(),
            **(provenance or {}),
        },
    }
    save_cpg_config(path, config, json.loads(json.dumps(metadata)))


def _bar(total: int, initial: int, robot: str):
    return progress_bar(total=total, initial=initial, desc=f"evolve {robot}", unit="gen", smoothing=0.3)
