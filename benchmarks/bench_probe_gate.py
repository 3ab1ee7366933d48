"""The probe gate's figures (issue #14): who takes over when competence is earned by walking.

On the Go2 with the hand-tuned trot (what ``spinalcpg learn`` runs; ``--default-config``: the
evolved default trot), each case is one :func:`~spinalcpg.learning.run.run_learning` per seed;
the figures it checks:

* ``zero``, ``random`` (50k steps): w >= 0.85 throughout, 0 falls;
* ``cpg-copy`` (20k steps): w at its floor (within 0.005 of 0.4) by the end, 0 falls;
* ``gait`` (50k steps; the actor a second CPG running the evolved trot ``go2_trot.json`` at its
  own rhythm, 4.4 Hz against the CPG's 3.5): w <= 0.45 with the probe gate, while the agreement
  rule keeps w >= 0.85 (both are run); ``--gait-config NAME`` runs another shipped config as the
  actor (e.g. ``go2_trot-robust.json``, 5.0 Hz; ``go2_walk.json``, another phase pattern);
* ``snn`` (150k steps): w <= 0.45 at the end of the run, >= 90 % of the CPG-only speed over the last
  50k steps, 0 falls (the issue asks w <= 0.45 within the run: each line says whether that holds too);
* every case: no fall in a probe or its recovery.

Prints one line per run and the verdict per case; writes OUT_CASE.json (every run, with
its curve data) and the curves of every run as docs-style PNG ``OUT_CASE.png``.

``--blend-sweep`` measures instead what the probes see: the gait actor at fixed blend weights
(12 s, seed 0 and on) with the CPG's rhythm follower (:mod:`spinalcpg.gating.follow`) at each of
``--follow-gains``: forward speed, falls, and how well the two rhythms lock (the mean resultant
length R of their phase difference over the last half, 1 = locked, about 0 = beating).

    python benchmarks/bench_probe_gate.py --case zero --seeds 0 1 2 --out docs/images/probe
    python benchmarks/bench_probe_gate.py --blend-sweep --follow-gains 0 20 40 --seeds 0 1
"""

from __future__ import annotations

import argparse
from importlib import resources

import numpy as np

from spinalcpg.atomic import save_figure
from spinalcpg.brainstem.heading import HeadingController
from spinalcpg.cli.common import write_json
from spinalcpg.gating.actor_gate import GatedMotor
from spinalcpg.gating.follow import RhythmFollower
from spinalcpg.gating.gate import CompetenceGate
from spinalcpg.gating.probe import ProbeConfig
from spinalcpg.learning.run import GAIT_PREFIX, make_actor, run_learning
from spinalcpg.parallel import make_backend
from spinalcpg.presets import build, maneuvering_variant
from spinalcpg.sim.rollout import run_rollout

#: The shipped configs (``--gait-config NAME`` picks the ``gait`` case's actor among them).
PRESETS = resources.files("spinalcpg.presets") / "data"
GAIT_CONFIG = "go2_trot.json"
#: case -> (actor, steps, gates)
CASES: dict[str, tuple[str, int, tuple[str, ...]]] = {
    "zero": ("zero", 50_000, ("probe",)),
    "random": ("random", 50_000, ("probe",)),
    "cpg-copy": ("cpg-copy", 20_000, ("probe",)),
    "gait": (GAIT_PREFIX, 50_000, ("probe", "agreement")),  # + the config file
    "snn": ("snn", 150_000, ("probe",)),
}
UNEARNED_WEIGHT = 0.85
TAKEN_OVER_WEIGHT = 0.45
FLOOR_TOLERANCE = 0.005
MIN_SPEED_FRACTION = 0.9
#: The blend sweep's fixed CPG weights and its rollouts' length (s).
SWEEP_WEIGHTS = (0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1)
SWEEP_SECONDS = 12.0


def verdict(case: str, gate: str, r) -> tuple[bool, str]:
    """Whether run ``r`` of ``case`` under ``gate`` meets its figure, and the line that says so."""
    lowest = min(h.cpg_weight for h in r.history)
    first = r.first_step_at_or_below(TAKEN_OVER_WEIGHT)
    safe = r.falls == 0 and r.probe_falls == 0
    if case in ("zero", "random"):
        ok, want = lowest >= UNEARNED_WEIGHT and safe, f"w >= {UNEARNED_WEIGHT} throughout, 0 falls"
    elif case == "cpg-copy":
        ok, want = r.final_cpg_weight <= 0.4 + FLOOR_TOLERANCE and safe, "w at the floor, 0 falls"
    elif case == "gait" and gate == "agreement":
        ok, want = lowest >= UNEARNED_WEIGHT, f"w >= {UNEARNED_WEIGHT} throughout (agreement rule)"
    elif case == "gait":
        ok, want = first is not None and r.probe_falls == 0, f"w <= {TAKEN_OVER_WEIGHT}, no probe falls"
    else:  # the verdict asks w <= 0.45 at the end; the wording, within the run, is printed beside it
        within = first is not None and r.final_speed_fraction >= MIN_SPEED_FRACTION and safe
        ok = within and r.final_cpg_weight <= TAKEN_OVER_WEIGHT
        want = (f"w <= {TAKEN_OVER_WEIGHT} within the run: {'PASS' if within else 'FAIL'}; "
                f"w <= {TAKEN_OVER_WEIGHT} at the end, >= {100 * MIN_SPEED_FRACTION:.0f} % speed, 0 falls")
    line = (f"{case:>8s} {gate:>9s} seed {r.seed}: lowest w {lowest:.3f}, final w {r.final_cpg_weight:.3f}, "
            f"competence {r.final_competence:.3f}, w <= {TAKEN_OVER_WEIGHT} first at "
            f"{first if first is not None else 'never'}, final speed {r.final_speed_mps:.3f} m/s "
            f"({100 * r.final_speed_fraction:.1f} % of {r.cpg_speed_mps:.3f}), falls {r.falls}, probes {r.probes} "
            f"({r.failed_probes} ended by the guard), trips {r.trips}, probe falls {r.probe_falls}, "
            f"wall {r.wall_s:.0f} s  [{want}: {'PASS' if ok else 'FAIL'}]")
    return ok, line


def learning_cell(actor: str, steps: int, seed: int, gate: str, variant: str | None, reflexes: str,
                  progress: bool):
    """One learning run (for the backend's workers), without its last rollout's trace."""
    r = run_learning("go2", actor, steps, seed, gate=gate, variant=variant, reflexes=reflexes, progress=progress)
    r.last_rollout = None
    return r


def plot_runs(runs, path: str, title: str) -> None:
    """w, the lowest blend weight, competence and the speed's 10 s mean of every run against steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    for i, (gate, r) in enumerate(runs):
        steps = np.array([h.step for h in r.history])
        colour = f"C{i % 10}"
        label = f"{gate}, seed {r.seed}"
        top.plot(steps, [h.cpg_weight for h in r.history], color=colour, lw=1.4, label=f"w ({label})")
        top.plot(steps, [h.competence for h in r.history], color=colour, lw=0.8, ls="--")
        if r.probes:
            top.plot(steps, [h.blend_min for h in r.history], color=colour, lw=0.4, alpha=0.35)
        speed = np.array([h.speed_mps for h in r.history])
        span = min(10, len(speed))
        bottom.plot(steps[span - 1:], np.convolve(speed, np.ones(span) / span, mode="valid"), color=colour,
                    lw=1.0, label=f"{label}: {r.probes} probes, {r.trips} trips, {r.falls} falls")
        bottom.axhline(r.cpg_speed_mps, color=colour, ls=":", lw=0.8)
    top.axhline(TAKEN_OVER_WEIGHT, color="grey", ls=":", lw=1)
    top.axhline(UNEARNED_WEIGHT, color="grey", ls=":", lw=1)
    top.set_ylim(-0.02, 1.02)
    top.set_ylabel("w (solid), competence (dashed),\nlowest blend weight per s (faint)", fontsize=8)
    top.legend(loc="lower left", fontsize=7)
    bottom.set_ylabel("forward speed, 10 s mean (m/s);\ndotted: CPG only", fontsize=8)
    bottom.set_xlabel("control step (10 ms)")
    bottom.legend(loc="lower right", fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)


class FixedBlend:
    """A gate that holds the CPG's blend weight at ``weight`` and follows the command sent with
    ``follower``; records the phase difference of the actor's rhythm from the CPG's each step."""

    target_speed_mps = 1.0
    competence = 0.0

    def __init__(self, weight: float, follower: RhythmFollower, actor) -> None:
        self.blend_weight = self.cpg_weight = weight
        self.follower, self.actor, self.falls = follower, actor, 0
        self.gaps: list[float] = []

    def restart(self) -> None:
        self.follower.reset()

    def fall(self) -> None:
        self.falls += 1

    def step(self, state, speed, cpg_command, actor_command):
        return CompetenceGate.blend(cpg_command, actor_command, self.blend_weight)

    def follow(self, cpg, cpg_command, motor_command) -> float:
        shift = self.follower(cpg, cpg_command, motor_command)
        self.gaps.append(float(self.actor.cpg.phases[0] - cpg.phases[0]))
        return shift


def gait_actor_name(config: str) -> str:
    """The actor name of a CPG running the shipped config file ``config`` (e.g. ``go2_trot.json``)."""
    path = PRESETS / config
    if not path.is_file():
        raise SystemExit(f"--gait-config must name a shipped config in {PRESETS}, got {config!r}")
    return GAIT_PREFIX + str(path)


def sweep_cell(weight: float, gain: float, seed: int, variant: str | None, actor_name: str) -> tuple:
    """(weight, gain, seed, speed m/s, falls, lock R) of the gait actor at a fixed blend weight."""
    body, cpg, _ = build("go2", None, None, variant)
    actor = make_actor(actor_name, body.n_commands, body.control_dt, seed, body)
    gate = FixedBlend(weight, RhythmFollower(body.control_dt, gain, ProbeConfig().follow_tau_s), actor)
    motor = GatedMotor(actor, cpg, body, gate, learn=False)
    r = run_rollout(body, cpg, SWEEP_SECONDS, seed, motor=motor, descending=HeadingController(), perturbation=0.5)
    late = np.array(gate.gaps[len(gate.gaps) // 2:])
    return weight, gain, seed, r.mean_forward_speed_mps, r.falls, float(abs(np.exp(1j * late).mean()))


def blend_sweep(gains, seeds, variant, backend, config: str) -> None:
    cells = [(w, g, s, variant, gait_actor_name(config)) for g in gains for w in SWEEP_WEIGHTS for s in seeds]
    rows = backend.map(sweep_cell, cells)
    print(f"{config} as the actor at fixed CPG weights, {SWEEP_SECONDS:g} s, seeds "
          f"{', '.join(map(str, seeds))}: mean speed (m/s), falls, lock R (mean over the seeds)")
    print(f"{'follow gain':>11s} " + " ".join(f"{'w ' + format(w, '.1f'):>17s}" for w in SWEEP_WEIGHTS))
    for g in gains:
        cells_g = []
        for w in SWEEP_WEIGHTS:
            mine = [r for r in rows if r[0] == w and r[1] == g]
            cells_g.append(f"{np.mean([r[3] for r in mine]):5.2f} {sum(r[4] for r in mine):2d}f "
                           f"R {np.mean([r[5] for r in mine]):4.2f}")
        print(f"{g:>11g} " + " ".join(f"{c:>17s}" for c in cells_g))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--case", choices=sorted(CASES), help="the case to run (or --blend-sweep)")
    p.add_argument("--blend-sweep", action="store_true", help="the gait actor at fixed blend weights instead")
    p.add_argument("--follow-gains", type=float, nargs="+", default=[0.0, ProbeConfig().follow_gain],
                   help="the follower gains of the blend sweep (1/s; default 0 and the probe gate's)")
    p.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument("--reflexes", default="none", help="reflexes in the learning loop (default none; e.g. default)")
    p.add_argument("--gait-config", default=GAIT_CONFIG, metavar="NAME",
                   help=f"the shipped config the gait actor runs (case gait, --blend-sweep; default {GAIT_CONFIG})")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--steps", type=int, default=None, help="override the case's steps")
    p.add_argument("--out", default="probe", help="output prefix: OUT_CASE.png and OUT_CASE.json")
    p.add_argument("--default-config", action="store_true",
                   help="the CPG runs the default (evolved) trot instead of the hand-tuned one learn runs")
    args = p.parse_args()
    if (args.case is None) == (not args.blend_sweep):
        p.error("give one of --case or --blend-sweep")
    variant = None if args.default_config else maneuvering_variant("go2")
    backend = make_backend("local", args.workers)
    try:
        if args.blend_sweep:
            blend_sweep(args.follow_gains, args.seeds, variant, backend, args.gait_config)
            return 0
        actor, steps, gates = CASES[args.case]
        if args.case == "gait":
            actor = gait_actor_name(args.gait_config)
        steps = args.steps or steps
        cells = [(gate, seed) for gate in gates for seed in args.seeds]
        serial = backend.workers == 1  # a progress bar per run where they run here
        results = backend.map(learning_cell, [(actor, steps, seed, gate, variant, args.reflexes, serial)
                                              for gate, seed in cells])
    finally:
        backend.close()
    trot = "evolved" if variant is None else "hand-tuned"
    reflex_note = "" if args.reflexes == "none" else f" + reflexes {args.reflexes}"
    runs, lines, passed = [], [], True
    for (gate, _), r in zip(cells, results, strict=True):
        ok, line = verdict(args.case, gate, r)
        print(line, flush=True)
        runs.append((gate, r))
        lines.append(line)
        passed &= ok
    name = f"{args.gait_config} as the actor" if args.case == "gait" else f"{args.case} actor"
    tag = args.case if args.case != "gait" or args.gait_config == GAIT_CONFIG else f"gait-{args.gait_config[:-5]}"
    plot_runs(runs, f"{args.out}_{tag}.png",
              f"Go2, {trot} trot CPG{reflex_note}, {name}: {steps} steps, seeds {', '.join(map(str, args.seeds))}")
    write_json(f"{args.out}_{tag}.json",
               {"case": args.case, "lines": lines, "runs": [{"gate": g, **r.to_dict()} for g, r in runs]})
    print(f"{tag}: {'PASS' if passed else 'FAIL'}; curves {args.out}_{tag}.png, data {args.out}_{tag}.json")
    return 0 if passed else 1


if __name__ == "__main__":
    raise SystemExit(main())
