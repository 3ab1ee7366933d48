"""Closed-loop throughput versus raw ``mj_step`` on the same model and the same motion.

1. Closed loop: the control loop (:mod:`spinalcpg.sim.loop`: brainstem, CPG,
   the ``--reflexes``, the body's PD target mapping, physics, actuator-work
   bookkeeping and the sensory state read every step) for ``--seconds`` of
   simulated trot; the controls sent at each control step are recorded.
2. Raw: the same model from the same start, stepping ``mujoco.mj_step`` with the
   recorded controls replayed, so that both runs do the same contact and solver
   work (a standing robot steps about 2.5x faster than a trotting one).
3. Full rollout: ``run_rollout`` (adds state read-out, fall checks and metrics).

Prints physics steps per second of each (CPU time of this process, so that other
processes on the machine count less) and the median ratio over repeats run back to
back. The target (issue #11) is closed loop >= 0.7 x raw.

4. With reflexes, each one's call timed alone (best of 7 x 20,000 calls) on the state and
   command the trot has after 2 s of walking, less the cost of making the step's signals:
   the target (issue #12) is at most 5 us for them together.

    python benchmarks/bench_throughput.py --robot go2 --seconds 10 [--variant handtuned] [--reflexes default]
"""

from __future__ import annotations

import argparse
import time
import timeit

import mujoco
import numpy as np

from spinalcpg.bodies import ROBOTS, make_body
from spinalcpg.cpg.drive import Drive
from spinalcpg.cpg.network import SpinalCPG
from spinalcpg.presets import default_config
from spinalcpg.reflexes import make_reflexes
from spinalcpg.sim.loop import ControlLoop, Signals, standard_stages
from spinalcpg.sim.rollout import run_rollout


def closed_loop(loop, n_control):
    loop.reset()
    body = loop.body
    ctrls = np.empty((n_control, body.model.nu))
    t0 = time.process_time()
    for k in range(n_control):
        loop.step()
        ctrls[k] = body.data.ctrl
    return time.process_time() - t0, ctrls


def raw(body, ctrls):
    body.reset()
    m, d = body.model, body.data
    n_sub = body.n_substeps
    t0 = time.process_time()
    for ctrl in ctrls:
        d.ctrl[:] = ctrl
        for _ in range(n_sub):
            mujoco.mj_step(m, d)
    return time.process_time() - t0


def reflex_call_us(body, cpg, reflexes, calls: int = 20_000, repeats: int = 7) -> dict[str, float]:
    """Each reflex's call (us), alone, on the trot's state after 2 s of walking (see the module doc)."""
    run_rollout(body, cpg, 2.0, reflexes=reflexes)
    state, command = body.state(), cpg.compute(body.control_dt)

    def signals() -> Signals:
        return Signals(state, Drive(), None, command, command)

    def best_us(fn) -> float:
        return min(timeit.repeat(fn, number=calls, repeat=repeats)) / calls * 1e6

    base = best_us(signals)
    return {reflex.name: best_us(lambda r=reflex: r(signals())) - base for reflex in reflexes}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="go2", choices=ROBOTS)
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per measurement")
    parser.add_argument("--repeats", type=int, default=7, help="repeats (default 7)")
    parser.add_argument("--variant", default=None, help="shipped config variant, e.g. handtuned (default: the default)")
    parser.add_argument("--reflexes", default="none", help="reflexes in the loop: none (default), default, all, names")
    args = parser.parse_args()

    config, meta = default_config(args.robot, "trot", args.variant)
    body = make_body(args.robot, profile=meta.get("body_profile"))
    cpg = SpinalCPG(body.n_commands, body.joints_per_leg, config)
    reflexes = make_reflexes(args.reflexes, body, cpg)
    loop = ControlLoop(body, standard_stages(body, cpg, reflexes=reflexes))
    n_control = int(round(args.seconds / body.control_dt))
    n_physics = n_control * body.n_substeps
    loop_s, raw_s, rollout_s = [], [], []
    for _ in range(args.repeats):  # each repeat back to back, so that a busy machine slows all three alike
        seconds, ctrls = closed_loop(loop, n_control)
        loop_s.append(seconds)
        raw_s.append(raw(body, ctrls))
        t0 = time.process_time()
        run_rollout(body, cpg, args.seconds, reflexes=reflexes)
        rollout_s.append(time.process_time() - t0)
    raw_rate = n_physics / np.array(raw_s)
    print(f"{args.robot}: {n_physics} physics steps ({body.model.opt.timestep * 1000:g} ms), "
          f"control every {body.n_substeps} steps, reflexes {args.reflexes}, {args.repeats} repeats "
          f"(CPU time of this process; ratio: the median of the repeats' ratios)")
    for name, seconds in (("raw mj_step", raw_s), ("closed loop", loop_s), ("full rollout", rollout_s)):
        rate = n_physics / np.array(seconds)
        print(f"  {name:<14s}{np.median(rate):>10,.0f} steps/s   ratio to raw {np.median(rate / raw_rate):.2f}")
    if reflexes:
        costs = reflex_call_us(body, cpg, reflexes)
        print("  reflex calls, each alone: " + ", ".join(f"{name} {us:.2f} us" for name, us in costs.items())
              + f"; together {sum(costs.values()):.2f} us")


if __name__ == "__main__":
    main()
