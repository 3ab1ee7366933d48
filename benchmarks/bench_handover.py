"""The competence gate's handover: an actor learns online on the Go2 for 150k control steps.

By default under the agreement rule (``--gate agreement``), the figures below; the probe
gate's figures are ``benchmarks/bench_probe_gate.py``'s.

Reproduces the issue's figures and writes the learning curve (PNG) and the data (JSON):

* ``--actor snn`` (default): at the end w <= 0.45, and over the last 50k steps
  >= 80 % of the CPG-only speed and 0 falls;
* ``--actor zero`` / ``--actor random`` (``--steps 50000``): w >= 0.85 throughout;
* ``--actor cpg-copy``: w reaches its floor (0.4) without falls.

``--actor-speed`` instead measures the spiking actor's act + learn rate on one core
(CPU time, no physics). ``--imitation`` measures how well the spiking actor learns the command
with the CPG in control (it acts on nothing; the heading held, ``--reflexes`` in the loop,
``--steps`` control steps, auto-reset): the R^2 of its command against the CPG's over each
5k-step window (1 = a perfect copy; it can be negative), and per command of the front-left leg
over the last one.

    python benchmarks/bench_handover.py --steps 150000 --seed 0 --out /tmp/handover
    python benchmarks/bench_handover.py --imitation --default-config --reflexes default --steps 40000
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from tqdm import tqdm

from spinalcpg.cli.common import write_json
from spinalcpg.cli.learn import print_final
from spinalcpg.learning.run import ACTORS, GATES, ROW_HEADER, format_row, plot_learning_curve, run_learning
from spinalcpg.presets import maneuvering_variant

#: Figures the issue asks for.
MAX_FINAL_WEIGHT = 0.45
MIN_SPEED_FRACTION = 0.8
MIN_UNEARNED_WEIGHT = 0.85


def actor_speed(steps: int) -> float:
    """Spiking actor act + learn calls per CPU second on recorded Go2 observations."""
    from spinalcpg.actors.base import ActorObservation
    from spinalcpg.actors.snn import SpikingActor
    from spinalcpg.presets import build
    from spinalcpg.sim.rollout import run_rollout

    body, cpg, _ = build("go2", None, None)
    trace = run_rollout(body, cpg, 2.0, 0, record=True).trace
    state = body.state()
    actor = SpikingActor(body.n_commands, body.control_dt)
    obs = [ActorObservation(state, trace.phases[k], trace.cpg_commands[k], 0.9, body.standing_height, 0.0)
           for k in range(len(trace.phases))]
    t0 = time.process_time()
    for k in range(steps):
        o = obs[k % len(obs)]
        actor.act(o)
        actor.learn(1.0, o.cpg_command)
    rate = steps / (time.process_time() - t0)
    print(f"spiking actor: {actor.n_neurons} neurons ({actor.n_inputs} input, {actor.n_outputs} output), "
          f"{actor.weights.size} plastic synapses, {actor.substeps} updates per control step")
    print(f"  act + learn: {rate:,.0f} control steps per CPU second (one core)")
    return rate


#: The imitation measurement's window (control steps).
IMITATION_WINDOW = 5_000


def imitation(robot: str, steps: int, seed: int, variant: str | None, reflexes: str) -> list[float]:
    """The spiking actor learning the CPG's command with the CPG in control
    (:mod:`spinalcpg.learning.imitation`): prints and returns the R^2 of each window."""
    from spinalcpg.actors.snn import SpikingActor, SpikingActorConfig
    from spinalcpg.conventions import N_LEGS
    from spinalcpg.learning.imitation import imitation_run, r_squared
    from spinalcpg.presets import build

    body, cpg, _ = build(robot, None, None, variant)
    actor = SpikingActor(body.n_commands, body.control_dt, SpikingActorConfig(seed=seed))
    acts, commands = imitation_run(actor, body, cpg, steps, seed, reflexes)
    windows = [float(r_squared(acts[k:k + IMITATION_WINDOW], commands[k:k + IMITATION_WINDOW]))
               for k in range(0, len(acts) - IMITATION_WINDOW + 1, IMITATION_WINDOW)]
    print(f"imitation: {robot} {variant or 'default'} config, reflexes {reflexes}, seed {seed}, {steps} steps")
    print("  R^2 per 5k-step window: " + " ".join(f"{x:.3f}" for x in windows))
    last, front_left = slice(-IMITATION_WINDOW, None), slice(0, body.n_commands // N_LEGS)
    print("  last window, front-left leg's commands: "
          + " ".join(f"{x:.2f}" for x in r_squared(acts[last, front_left], commands[last, front_left], axis=0)))
    return windows


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--actor", default="snn", choices=ACTORS)
    p.add_argument("--robot", default="go2")
    p.add_argument("--steps", type=int, default=150_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--gate", default="agreement", choices=GATES, help="the competence rule (default agreement)")
    p.add_argument("--config", default=None, metavar="FILE",
                   help="cpg_config.json (default: the shipped config `spinalcpg learn` uses, the 'handtuned' trot)")
    p.add_argument("--out", default="handover", help="output prefix: OUT.png and OUT.json (default handover)")
    p.add_argument("--actor-speed", action="store_true", help="only measure the spiking actor's speed")
    p.add_argument("--imitation", action="store_true",
                   help="only measure the spiking actor's imitation of the CPG in control (R^2)")
    p.add_argument("--default-config", action="store_true",
                   help="with --imitation: the robot's default config (default: the variant `learn` runs)")
    p.add_argument("--reflexes", default="none", help="with --imitation: the reflexes in the loop (default none)")
    args = p.parse_args()
    if args.actor_speed:
        actor_speed(20_000)
        return 0
    if args.imitation:
        imitation(args.robot, args.steps, args.seed,
                  None if args.default_config else maneuvering_variant(args.robot), args.reflexes)
        return 0
    print(f"bench_handover: {args.robot}, {args.actor}, {args.gate} gate, {args.steps} steps, seed {args.seed}, "
          f"config {args.config or 'shipped'}")
    print(ROW_HEADER)
    variant = None if args.config else maneuvering_variant(args.robot)
    result = run_learning(args.robot, args.actor, args.steps, args.seed, gate=args.gate, config_path=args.config,
                          variant=variant,
                          on_row=lambda r: tqdm.write(format_row(r)))
    print_final(result)
    weights = np.array([h.cpg_weight for h in result.history])
    if args.actor in ("zero", "random"):
        ok = bool(weights.min() >= MIN_UNEARNED_WEIGHT)
        print(f"  lowest w {weights.min():.3f} (must stay >= {MIN_UNEARNED_WEIGHT}): {'PASS' if ok else 'FAIL'}")
    elif args.actor == "cpg-copy":
        ok = result.final_cpg_weight <= 0.4 + 1e-3 and result.falls == 0
        print(f"  w at the end {result.final_cpg_weight:.4f} (floor 0.4), falls {result.falls}: "
              f"{'PASS' if ok else 'FAIL'}")
    else:
        ok = (result.final_cpg_weight <= MAX_FINAL_WEIGHT and result.final_speed_fraction >= MIN_SPEED_FRACTION
              and result.final_falls == 0)
        print(f"  w <= {MAX_FINAL_WEIGHT}, speed >= {100 * MIN_SPEED_FRACTION:.0f} % of CPG only, 0 falls "
              f"in the last {result.final_steps} steps: {'PASS' if ok else 'FAIL'}")
    plot_learning_curve(result, f"{args.out}.png")
    write_json(f"{args.out}.json", result.to_dict())
    print(f"  curve {args.out}.png, data {args.out}.json")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
