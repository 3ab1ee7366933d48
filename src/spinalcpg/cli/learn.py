"""``spinalcpg learn``: an actor learns online behind the competence gate.

The spiking actor (default; or a zero, random or CPG-copy actor for
comparison, or ``gait:FILE``, a second CPG running another config) proposes
commands, the gate blends them with the CPG's, and the actor's own competence
sets the CPG weight w. ``--gate probe`` (default) earns competence by walking in
guarded probes of control; ``--gate agreement`` by predicting the command sent.
Prints competence, w, agreement, speed, probes and guard trips every N/10 steps,
then the final figures over the last 50k steps (or the last third of shorter runs).
"""

from __future__ import annotations

import argparse

from tqdm import tqdm

from spinalcpg.bodies import ROBOTS
from spinalcpg.cli.common import IMAGE_SUFFIXES, check_outputs, maneuvering_variant_for, write_json
from spinalcpg.learning.run import ACTORS, GAIT_PREFIX, GATES, ROW_HEADER, format_row, plot_learning_curve, run_learning


def add_parser(sub) -> None:
    p = sub.add_parser("learn", help="an actor (spiking by default) learns online behind the competence gate",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="go2", help=f"one of {', '.join(ROBOTS)} (default go2)")
    p.add_argument("--actor", default="snn", metavar="ACTOR",
                   help=f"the actor: one of {', '.join(ACTORS)}, or {GAIT_PREFIX}FILE (a CPG running the config "
                        "FILE) (default snn)")
    p.add_argument("--gate", default="probe", choices=GATES,
                   help="the competence rule: guarded probes, or agreement with the command sent (default probe)")
    p.add_argument("--steps", type=int, default=150_000, help="control steps (default 150000)")
    p.add_argument("--seed", type=int, default=0, help="seed of rollouts and actor (default 0)")
    p.add_argument("--perturbation", type=float, default=0.5, help="start perturbation 0..1 (default 0.5)")
    p.add_argument("--gait", default=None, help="CPG gait (default the config's)")
    p.add_argument("--config", default=None, metavar="FILE", help="cpg_config.json (default: shipped)")
    p.add_argument("--variant", default=None, metavar="NAME",
                   help="shipped config variant (default: 'handtuned' where shipped, the trot the actor learns best)")
    p.add_argument("--reflexes", default="none", metavar="LIST",
                   help="reflexes in the loop: none (default), default, all or names (see spinalcpg walk)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the result (and curve data) as JSON")
    p.add_argument("--plot", default=None, metavar="FILE.png",
                   help="learning curve; the last row's gait diagram, traces and gate weight go to FILE_gait.png")
    p.set_defaults(run=run)


def run(args) -> int:
    check_outputs(args, json=(), plot=IMAGE_SUFFIXES)
    variant = maneuvering_variant_for(args)  # the trot the spiking actor learns (issue #14's figures)
    if args.seed < 0:
        raise ValueError(f"--seed must be >= 0, got {args.seed}")
    if args.actor not in ACTORS and not (args.actor.startswith(GAIT_PREFIX) and len(args.actor) > len(GAIT_PREFIX)):
        raise ValueError(f"--actor must be one of {', '.join(ACTORS)} or {GAIT_PREFIX}FILE, got {args.actor!r}")
    print(f"spinalcpg learn: {args.robot}, {args.actor} actor, {args.gate} gate, {args.steps} control steps, "
          f"seed {args.seed}, reflexes {args.reflexes}")
    print(ROW_HEADER)
    result = run_learning(args.robot, args.actor, args.steps, args.seed, gate=args.gate, perturbation=args.perturbation,
                          gait=args.gait, config_path=args.config, variant=variant, reflexes=args.reflexes,
                          on_row=lambda row: tqdm.write(format_row(row)))
    print_final(result)
    if args.plot is not None:
        from pathlib import Path

        from spinalcpg.viz.plots import plot_rollout

        plot_learning_curve(result, args.plot)
        gait_plot = Path(args.plot).with_name(Path(args.plot).stem + "_gait.png")
        plot_rollout(result.last_rollout, gait_plot, title=f"{result.robot} learning ({result.actor}): last row")
        print(f"  curve written to {args.plot}; gait diagram and gate weight of the last row to {gait_plot}")
    if args.json is not None:
        write_json(args.json, result.to_dict())
    return 0


def print_final(result) -> None:
    """The final figures of a :class:`~spinalcpg.learning.run.LearningResult`."""
    print(f"final {result.final_steps} steps ({result.final_steps * result.control_dt:g} s):")
    print(f"  CPG weight at the end      {result.final_cpg_weight:.3f}")
    print(f"  competence at the end      {result.final_competence:.3f}")
    print(f"  forward speed              {result.final_speed_mps:.3f} m/s = {100 * result.final_speed_fraction:.1f} % "
          f"of CPG only ({result.cpg_speed_mps:.3f} m/s)")
    print(f"  falls                      {result.final_falls} (whole run {result.falls})")
    if result.gate == "probe":
        print(f"  probes                     {result.probes}, {result.failed_probes} ended by the guard; "
              f"{result.trips} guard trips in all; falls in a probe or its recovery {result.probe_falls}")
    first = result.first_step_at_or_below(0.45)
    print(f"  w <= 0.45 first at step    {first if first is not None else 'never'}; lowest w "
          f"{min((h.cpg_weight for h in result.history), default=float('nan')):.3f}")
    print(f"  wall time                  {result.wall_s:.0f} s")
