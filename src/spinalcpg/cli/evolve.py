"""``spinalcpg evolve``: evolve a gait with CMA-ES and write the cpg_config.json that ``from_evolved`` loads.

Starts from the shipped config of the robot and gait (or ``--config``) and
searches the CPG's frequency, amplitudes, knee offset, stance/swing asymmetry
and base amplitude, plus (unless ``--no-profile``) the body's PD gains, and
with ``--joint-scales`` / ``--offsets`` the joint scales and the gait's phase
offsets. Steering gains and everything else stay the base config's.

Fitness per rollout: forward speed - fall, drift, heading and CoT penalties
(see ``spinalcpg.evolution.fitness``), averaged over ``--seeds`` perturbed
starts, each run under every ``--conditions`` spec (default flat ground) with
``--reflexes`` (default none): ``--conditions flat boxes:0.06 kick:1.5
friction:0.3 --reflexes default`` evolves a robust gait. The best config is written to ``--out`` and the checkpoint to
``--checkpoint`` after every generation; ``--resume`` continues a run, Ctrl-C
keeps the best so far.

Example: ``spinalcpg evolve --robot go2 --generations 40 --workers 2 --out go2_trot.json``
"""

from __future__ import annotations

import argparse
import sys

from spinalcpg.bodies import ROBOTS, make_body
from spinalcpg.cli.common import check_outputs
from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import gait_offsets
from spinalcpg.evolution import (
    TERRAIN_LAYOUTS,
    Budget,
    EvolutionSettings,
    FitnessWeights,
    evolve,
    make_backend,
    make_genome,
    profile_dict,
)
from spinalcpg.parallel import BACKENDS
from spinalcpg.presets import resolve_config


def add_parser(sub) -> None:
    p = sub.add_parser("evolve", help="evolve a gait with CMA-ES, write a cpg_config.json",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="go2", help=f"one of {', '.join(ROBOTS)} (default go2)")
    p.add_argument("--gait", default=None, help="gait of the base config (default trot)")
    p.add_argument("--config", default=None, metavar="FILE", help="base cpg_config.json (default: the shipped one)")
    p.add_argument("--from-defaults", action="store_true",
                   help="start from SpinalCPGConfig() (the spec's defaults) with the gait's offsets and the "
                        "profile's defaults, instead of the shipped config")
    p.add_argument("--out", default="cpg_config.json", metavar="FILE", help="output (default cpg_config.json)")
    p.add_argument("--checkpoint", default=None, metavar="FILE", help="checkpoint (default OUT.checkpoint.json)")
    p.add_argument("--resume", action="store_true", help="continue the run saved in the checkpoint")
    g = p.add_argument_group("budget")
    g.add_argument("--generations", type=int, default=30, help="generations in total (default 30)")
    g.add_argument("--minutes", type=float, default=None, help="wall-clock budget (min, default none)")
    g.add_argument("--popsize", type=int, default=10, help="CMA-ES population size (default 10)")
    g.add_argument("--sigma", type=float, default=0.2, help="initial step size, normalised (default 0.2)")
    g.add_argument("--seed", type=int, default=1, help="seed of cma and the rollout starts, >= 1 (default 1)")
    e = p.add_argument_group("evaluation")
    e.add_argument("--seconds", type=float, default=8.0, help="rollout length (s, default 8)")
    e.add_argument("--seeds", type=int, default=3, help="perturbed starts per genome (default 3)")
    e.add_argument("--perturbation", type=float, default=0.5, help="start perturbation 0..1 (default 0.5)")
    e.add_argument("--no-profile", action="store_true", help="do not search the body profile's gains")
    e.add_argument("--joint-scales", action="store_true", help="also search the profile's joint scales")
    e.add_argument("--offsets", action="store_true", help="also search the gait's phase offsets")
    e.add_argument("--conditions", nargs="+", default=["flat"], metavar="SPEC",
                   help="every seed runs under each: flat, boxes:H, rough:H, slope:DEG, stairs:H, kick:MPS, "
                        "friction:MU, payload:KG, delay:S, steering:X, joined by + (default: flat)")
    e.add_argument("--reflexes", default="none", metavar="LIST",
                   help="reflexes of every rollout: none (default), default, all, or names")
    e.add_argument("--careful-of", default=None, metavar="FILE",
                   help="evolve the careful gait of terrain caution for the gait in FILE (e.g. the shipped "
                        "go2_trot.json): every rollout walks FILE with caution and the genome as its careful gait, "
                        "as spinalcpg walk does; needs --no-profile (the base: --config, e.g. go2_trot-careful.json)")
    e.add_argument("--layouts", type=int, default=TERRAIN_LAYOUTS,
                   help=f"random terrains are laid out in this many ways, picked by each rollout's seed "
                        f"(default {TERRAIN_LAYOUTS}; more fit fewer layouts' quirks, each new one costs a compile)")
    w = p.add_argument_group("fitness weights (per rollout, in m/s units)")
    w.add_argument("--w-fall", type=float, default=1.0, help="per fall (default 1)")
    w.add_argument("--w-drift", type=float, default=1.0, help="per m/s of lateral drift (default 1)")
    w.add_argument("--w-heading", type=float, default=1.0, help="per rad/s of heading change (default 1)")
    w.add_argument("--w-cot", type=float, default=0.0, help="per unit of CoT above --cot-target (default 0)")
    w.add_argument("--cot-target", type=float, default=0.0, help="CoT that is free (default 0)")
    w.add_argument("--w-gait", type=float, default=0.0,
                   help="per cycle of footfall lag error against the gait's offsets (default 0)")
    x = p.add_argument_group("parallel evaluation")
    x.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    x.add_argument("--backend", default="local", choices=BACKENDS, help="local (default) or ray")
    x.add_argument("--address", default=None, help="Ray cluster address (default: start a local Ray)")
    p.set_defaults(run=run)


def run(args) -> int:
    gait = args.gait or "trot"
    args.checkpoint = args.checkpoint or f"{args.out}.checkpoint.json"
    check_outputs(args, out=(), checkpoint=())
    if args.from_defaults:
        if args.config is not None:
            raise ValueError("--from-defaults and --config exclude each other")
        base_config = SpinalCPGConfig(phase_offsets=tuple(gait_offsets(gait).tolist()))
        meta, source = {}, f"SpinalCPGConfig() defaults with {gait} offsets"
    else:
        base_config, meta, source = resolve_config(args.robot, args.gait, args.config)
    base_profile = profile_dict(make_body(args.robot, profile=meta.get("body_profile")).profile)
    genome = make_genome(args.robot, base_config, base_profile, profile_genes=not args.no_profile,
                         joint_scales=args.joint_scales, offsets=args.offsets)
    weights = FitnessWeights(args.w_fall, args.w_drift, args.w_heading, args.w_cot, args.cot_target, args.w_gait)
    settings = EvolutionSettings(args.robot, gait, args.seconds, args.seeds, args.popsize, args.sigma, args.seed,
                                 args.perturbation, weights, tuple(args.conditions), args.reflexes, args.layouts,
                                 args.careful_of)
    budget = Budget(args.generations, args.minutes)
    checkpoint = args.checkpoint
    backend = make_backend(args.backend, args.workers, args.address)
    print(f"spinalcpg evolve: {args.robot} {gait} from {source}; {genome.size} genes, popsize {args.popsize}, "
          f"{args.seeds} seeds x {len(args.conditions)} conditions x {args.seconds:g} s rollouts per genome "
          f"(reflexes {args.reflexes}), {args.backend} backend, "
          f"{backend.workers} worker(s)")
    try:
        state = evolve(settings, genome, backend, args.out, checkpoint, budget=budget, resume=args.resume,
                       provenance={"base_config": source, "backend": args.backend, "workers": backend.workers,
                                   "options": {k: v for k, v in vars(args).items() if k != "run"}})
    except KeyboardInterrupt:
        print(f"interrupted: the best so far is in {args.out}, resume with --resume", file=sys.stderr)
        raise
    finally:
        backend.close()
    m = state.best_metrics or {}
    print(f"best fitness {state.best_fitness:.3f} (generation {state.best_generation} of {state.generation}; "
          f"{state.genomes} genomes, {state.rollouts} rollouts, {state.elapsed_s:.0f} s); stop: {state.stop}")
    if m:
        cot = m["cost_of_transport"]
        print(f"  speed {m['mean_forward_speed_mps']:.3f} m/s, falls {m['falls']}, drift "
              f"{m['lateral_drift_percent']:.1f} %, CoT {'n/a' if cot is None else f'{cot:.3f}'}")
    print(f"  written to {args.out} (checkpoint {checkpoint})")
    return 0
