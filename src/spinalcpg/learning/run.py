"""Online learning behind the competence gate: the loop of ``spinalcpg learn`` and its benchmark.

The robot walks for ``steps`` control steps in ``rows`` rollouts of equal length
(:func:`~spinalcpg.sim.rollout.run_rollout` with ``auto_reset``: a fall
resets the robot and the CPG and the run goes on), with the heading held by
the brainstem (:class:`~spinalcpg.brainstem.heading.HeadingController` steers
the CPG; the actor sees the heading error and learns the steered command from
the efference copy like the rest); one :class:`GatedMotor`
lives through all of them, so the actor's weights, its competence and the CPG
weight carry over. Each rollout gives one row of the table (its
:class:`~spinalcpg.sim.metrics.RolloutResult` plus competence and weight
at its end); the per-window history (1 s) gives the curve.

The final figures cover the last ``final_steps`` control steps (50k, or the
last third of shorter runs): the CPG weight at the end, falls, and the mean
trunk velocity along its heading as a fraction of the CPG-only speed measured
the same way (:func:`~spinalcpg.sim.calibration.cpg_only_speed`: 10 s of the CPG alone
from each row's start, its seed), averaged over the rows.

Two rules set the actor's competence (``gate``): ``"probe"`` (default,
:class:`~spinalcpg.gating.probe.ProbeGate`: the actor's walking in guarded probes of
control, each row's against the CPG-only speed from that row's start) and ``"agreement"`` (the earlier rule,
:class:`~spinalcpg.gating.actor_gate.ActorGate`: how well the actor's command predicts
the command sent). Actors: :data:`ACTORS`, or ``"gait:FILE"``, a second CPG running the
config ``FILE`` (:class:`~spinalcpg.actors.gait.GaitActor`, steered by its own
heading controller).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from spinalcpg.actors.base import Actor
from spinalcpg.actors.gait import GaitActor
from spinalcpg.actors.simple import CPGCopyActor, RandomActor, ZeroActor
from spinalcpg.actors.snn import SpikingActor
from spinalcpg.atomic import save_figure
from spinalcpg.bodies.base import MujocoBody
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.gating.actor_gate import GatedMotor, WindowRecord
from spinalcpg.gating.competence import CompetenceEstimator
from spinalcpg.gating.probe import ProbeGate
from spinalcpg.gating.rules import GATES, make_gate
from spinalcpg.presets import build, make_cpg, resolve_config
from spinalcpg.progress import progress_bar
from spinalcpg.reflexes import make_reflexes
from spinalcpg.sim.calibration import cpg_only_speed
from spinalcpg.sim.metrics import RolloutResult
from spinalcpg.sim.rollout import run_rollout

#: Actor names the tools accept (and ``"gait:FILE"``, see :data:`GAIT_PREFIX`).
ACTORS: tuple[str, ...] = ("snn", "zero", "random", "cpg-copy")
#: ``"gait:FILE"``: a second CPG running the config in FILE as the actor.
GAIT_PREFIX = "gait:"
#: The final span the figures cover, at most (control steps).
FINAL_STEPS = 50_000
#: Windows (1 s) in the curve's trailing speed mean.
SMOOTH_WINDOWS = 10
#: Steps between progress-bar updates.
PROGRESS_EVERY = 100


def make_actor(name: str, n_commands: int, control_dt: float, seed: int = 0, body: MujocoBody | None = None) -> Actor:
    """The actor called ``name`` (one of :data:`ACTORS`, or ``"gait:FILE"``, which needs
    ``body``); ValueError for another name or a bad file."""
    if isinstance(name, str) and name.startswith(GAIT_PREFIX):
        if body is None:
            raise ValueError(f"actor {name!r} needs the body it drives")
        return gait_actor(name[len(GAIT_PREFIX):], body)
    if name == "snn":
        from spinalcpg.actors.snn import SpikingActorConfig

        return SpikingActor(n_commands, control_dt, SpikingActorConfig(seed=seed))
    if name == "zero":
        return ZeroActor(n_commands)
    if name == "random":
        return RandomActor(n_commands, seed=seed)
    if name == "cpg-copy":
        return CPGCopyActor(n_commands)
    raise ValueError(f"actor must be one of {list(ACTORS)} or {GAIT_PREFIX}FILE, got {name!r}")


def gait_actor(path: str, body: MujocoBody) -> GaitActor:
    """A :class:`GaitActor` running the config file at ``path`` on ``body``, steered by a
    heading controller of its own, at its own rhythm; its command is rescaled from the joint scales of the
    file's ``metadata.body_profile`` (where it has them, on a body that has them) to the body's."""
    if not path:
        raise ValueError(f"actor {GAIT_PREFIX}FILE needs a config file, got {GAIT_PREFIX!r}")
    config, meta, _ = resolve_config(body.name, None, path)
    scale = None
    own = getattr(getattr(body, "profile", None), "joint_scale", None)
    theirs = (meta.get("body_profile") or {}).get("joint_scale")
    if own is not None and theirs is not None and body.layout == "joints":
        scale = np.tile(np.asarray(theirs, dtype=float) / np.asarray(own, dtype=float), 4)
    return GaitActor(make_cpg(body, config), body.control_dt, body.layout == "tendons", scale, HeadingController())


@dataclass
class LearningResult:
    """What a learning run measured (see the module docstring)."""

    robot: str
    actor: str
    gate: str
    seed: int
    steps: int
    control_dt: float
    cpg_speed_mps: float
    rows: list[dict]
    history: list[WindowRecord]
    final_steps: int
    final_cpg_weight: float
    final_competence: float
    final_falls: int
    final_speed_mps: float
    falls: int
    wall_s: float
    #: Probes begun, probes the guard ended, guard trips, falls in a probe or its recovery
    #: (all 0 for the agreement rule).
    probes: int = 0
    failed_probes: int = 0
    trips: int = 0
    probe_falls: int = 0
    #: The last rollout (the last table row), with its trace, the gate weight included.
    last_rollout: RolloutResult | None = field(default=None, compare=False, repr=False)

    @property
    def final_speed_fraction(self) -> float:
        return self.final_speed_mps / self.cpg_speed_mps

    def first_step_at_or_below(self, weight: float) -> int | None:
        """The first window's end step at which w <= ``weight``, or None."""
        return next((h.step for h in self.history if h.cpg_weight <= weight), None)

    def to_dict(self) -> dict:
        out = asdict(self)
        out.pop("last_rollout")
        out["final_speed_fraction"] = self.final_speed_fraction
        out["history"] = {key: [getattr(h, key) for h in self.history] for key in WindowRecord.__dataclass_fields__}
        return out


def run_learning(robot: str = "go2", actor: str | Actor = "snn", steps: int = 150_000, seed: int = 0, *,
                 gate: str = "probe", perturbation: float = 0.5, gait: str | None = None,
                 config_path: str | None = None, variant: str | None = None, reflexes="none",
                 rows: int = 10, progress: bool = True, on_row=None) -> LearningResult:
    """Run ``actor`` online behind the competence gate for ``steps`` control steps.

    Args:
        robot: ``"go2"``, ``"dm-quadruped"`` or ``"ant"``.
        actor: a name from :data:`ACTORS`, ``"gait:FILE"``, or an :class:`Actor`.
        steps: control steps, >= rows and >= one evidence window of the gate (1 s of control
            steps; rounded down to a multiple of ``rows``).
        seed: seeds the rollouts (row ``i`` uses ``seed + i``, as does its CPG-only speed
            measurement) and the actor.
        gate: the competence rule, one of :data:`GATES` (default ``"probe"``).
        perturbation: start perturbation 0..1 of every (re)start.
        gait, config_path, variant: the CPG configuration (see ``spinalcpg walk``).
        reflexes: the reflexes in the loop, as ``spinalcpg walk --reflexes`` takes them (``"none"``,
            the default: the CPG's command alone; ``"default"``; names), also while the CPG-only
            speed is measured.
        rows: table rows (rollouts), >= 1.
        progress: show one progress bar for the whole run.
        on_row: optional ``on_row(row_dict)`` called after each rollout.

    Raises:
        ValueError: bad ``steps``/``rows``/``actor``/``gate``, or a CPG that does not walk.
    """
    import time

    if isinstance(rows, bool) or not isinstance(rows, int) or rows < 1:
        raise ValueError(f"rows must be an integer >= 1, got {rows!r}")
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < rows:
        raise ValueError(f"steps must be an integer >= rows ({rows}), got {steps!r}")
    body, cpg, _ = build(robot, gait, config_path, variant)
    window = math.ceil(CompetenceEstimator.window_s / body.control_dt - 1e-9)
    if steps < window:
        raise ValueError(f"steps must cover at least one evidence window of the competence gate "
                         f"({window} control steps of {body.control_dt:g} s on {body.name}), got {steps!r}")
    if gate not in GATES:
        raise ValueError(f"gate must be one of {list(GATES)}, got {gate!r}")
    agent = make_actor(actor, body.n_commands, body.control_dt, seed, body) if isinstance(actor, str) else actor
    name = actor if isinstance(actor, str) else type(actor).__name__
    stages = make_reflexes(reflexes, body, cpg)
    per_row = int(steps) // rows
    row_seconds = per_row * body.control_dt
    # the CPG alone from each row's start: the probes' reference in that row
    cpg_speeds = [cpg_only_speed(body, cpg, seed + i, perturbation, reflexes=stages) for i in range(rows)]
    rule = gate
    gate = make_gate(rule, cpg_speeds[0], body)
    gated = GatedMotor(agent, cpg, body, gate)
    bar = progress_bar(total=per_row * rows, desc=f"{body.name} learn ({name})", unit="step") if progress else None
    motor = _ProgressMotor(gated, gate, bar)

    table: list[dict] = []
    wall0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    for i in range(rows):
        if rule == "probe":
            gate.set_reference_speed(cpg_speeds[i])
        gated.new_episode(rng)
        result = run_rollout(body, cpg, row_seconds, seed + i, motor=motor,
                             descending=HeadingController(), reflexes=stages, perturbation=perturbation,
                             auto_reset=True, record=i == rows - 1)
        table.append(_row(i, per_row, result, gate))
        if on_row is not None:
            on_row(table[-1])
    if bar is not None:
        bar.close()
    total = per_row * rows
    final_steps = min(FINAL_STEPS, total // 3) if total >= 3 else total
    final_steps = max(final_steps, 1)
    history = list(gate.history)
    final = [h for h in history if h.step > total - final_steps]
    falls_before = next((h.falls for h in reversed(history) if h.step <= total - final_steps), 0)
    return LearningResult(
        robot=body.name, actor=name, gate=rule, seed=int(seed), steps=total, control_dt=body.control_dt,
        cpg_speed_mps=float(np.mean(cpg_speeds)), rows=table, history=history, final_steps=final_steps,
        final_cpg_weight=gate.cpg_weight, final_competence=gate.competence,
        final_falls=gate.falls - falls_before,
        final_speed_mps=float(np.mean([h.speed_mps for h in final])) if final else float("nan"),
        falls=gate.falls, wall_s=time.perf_counter() - wall0, last_rollout=result,
        **({"probes": gate.probes, "failed_probes": gate.failed, "trips": gate.trips, "probe_falls": gate.probe_falls}
           if isinstance(gate, ProbeGate) else {}),
    )


class _ProgressMotor:
    """The gated motor, advancing the progress bar; exposes ``cpg_weight`` for the rollout's trace."""

    def __init__(self, gated: GatedMotor, gate, bar) -> None:
        self.gated, self.gate, self.bar, self.calls = gated, gate, bar, 0

    @property
    def cpg_weight(self) -> float:
        return self.gated.cpg_weight

    def reset(self) -> None:
        self.gated.reset()

    def on_fall(self) -> None:
        self.gated.on_fall()

    def __call__(self, state, cpg_command):
        self.calls += 1
        if self.bar is not None and self.calls % PROGRESS_EVERY == 0:
            self.bar.update(PROGRESS_EVERY)
            self.bar.set_postfix(w=f"{self.gate.cpg_weight:.3f}", c=f"{self.gate.competence:.3f}", refresh=False)
        return self.gated(state, cpg_command)


def _row(i: int, per_row: int, result: RolloutResult, gate) -> dict:
    recent = gate.history[-max(1, len(gate.history) // (i + 1)):]
    return {
        "step": (i + 1) * per_row, "time_s": (i + 1) * per_row * result.duration_s / max(result.control_steps, 1),
        "competence": gate.competence, "cpg_weight": gate.cpg_weight,
        "agreement": float(np.mean([h.agreement for h in recent])),
        "speed_mps": result.mean_forward_speed_mps, "falls": result.falls,
        "cost_of_transport": result.cost_of_transport, "probes": recent[-1].probes if recent else 0,
        "trips": recent[-1].trips if recent else 0,
    }


ROW_HEADER = (f"{'step':>8s} {'time s':>8s} {'competence':>10s} {'CPG w':>6s} {'agree':>6s} "
              f"{'speed m/s':>9s} {'falls':>5s} {'probes':>6s} {'trips':>5s}")


def format_row(row: dict) -> str:
    """One table line of a row dict (``ROW_HEADER`` names the columns)."""
    return (f"{row['step']:>8d} {row['time_s']:>8.0f} {row['competence']:>10.3f} {row['cpg_weight']:>6.3f} "
            f"{row['agreement']:>6.3f} {row['speed_mps']:>9.3f} {row['falls']:>5d} {row['probes']:>6d} "
            f"{row['trips']:>5d}")


def plot_learning_curve(result: LearningResult, path: str, title: str | None = None) -> None:
    """Competence, CPG weight, the probes' blend weight, agreement and speed against control steps, as a
    PNG at ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = result.history
    steps = np.array([r.step for r in h])
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    top.plot(steps, [r.competence for r in h], label=f"competence ({result.gate} rule)")
    top.plot(steps, [r.cpg_weight for r in h], label="CPG weight w")
    if result.probes:
        top.plot(steps, [r.blend_min for r in h], color="C3", alpha=0.35, lw=0.6,
                 label=f"lowest blend weight per 1 s (probes: {result.probes}, guard trips: {result.trips})")
    top.plot(steps, [r.agreement for r in h], color="C4", alpha=0.4, lw=0.8, label="agreement (R^2, per 1 s)")
    top.axhline(0.45, color="grey", ls=":", lw=1)
    top.set_ylim(-0.02, 1.02)
    top.set_ylabel("-")
    top.legend(loc="center right", fontsize=8)
    speed = np.array([r.speed_mps for r in h])
    span = min(SMOOTH_WINDOWS, len(speed))
    smooth = np.convolve(speed, np.ones(span) / span, mode="valid")
    bottom.plot(steps, speed, alpha=0.3, lw=0.6, color="C2")
    bottom.plot(steps[span - 1:], smooth, color="C2", label=f"forward speed ({span} s trailing mean)")
    bottom.axhline(result.cpg_speed_mps, color="k", ls="--", lw=1, label="CPG only")
    bottom.axhline(0.8 * result.cpg_speed_mps, color="grey", ls=":", lw=1, label="80 % of CPG only")
    falls = np.flatnonzero(np.diff([0] + [r.falls for r in h]))
    if falls.size:
        bottom.plot(steps[falls], speed[falls], "rx", label="fall")
    bottom.set_xlabel("control step")
    bottom.set_ylabel("m/s")
    bottom.legend(loc="lower right", fontsize=8)
    fig.suptitle(title or f"{result.robot}: {result.actor} actor behind the {result.gate} gate (seed {result.seed})")
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)
