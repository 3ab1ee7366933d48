"""``spinalcpg righting``: search a robot's roll-over program for the righting reflex (CMA-ES).

From random starts (a uniformly random orientation, dropped, as dm_control's tasks
start; or, with ``--start back``, from its back) on the robot's shipped trot with the default
reflexes, CMA-ES searches the program of :mod:`spinalcpg.reflexes.righting` (a period and four
poses) that rights the most starts within 3 s (:mod:`spinalcpg.evolution.righting`), starting
from the robot's registry program, the reflex's defaults or an earlier search's output (``--from``). The best program
so far is written to ``--out`` after every generation; put its ``righting`` numbers
into the robot's registry entry (``spinalcpg/bodies/registry.py``) to make it the
robot's own.

Example: ``spinalcpg righting --robot go2 --generations 30 --starts 16 --workers 2 --out go2_righting.json``
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from spinalcpg.bodies import ROBOTS, get_robot
from spinalcpg.cli.common import check_outputs
from spinalcpg.evolution.righting import SEARCH_STARTS, RightingSearch, search_righting
from spinalcpg.parallel import BACKENDS, make_backend
from spinalcpg.reflexes.righting import RightingGains


def add_parser(sub) -> None:
    d = RightingSearch()
    p = sub.add_parser("righting", help="search a robot's roll-over program for the righting reflex",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="go2", help=f"one of {', '.join(ROBOTS)} (default go2)")
    p.add_argument("--reach", type=float, default=d.reach,
                   help=f"largest |command| of the program (default {d.reach:g}; 1 is the gait's reach)")
    p.add_argument("--starts", type=int, default=d.starts, help=f"random starts per evaluation (default {d.starts})")
    p.add_argument("--seed", type=int, default=d.seed, help=f"seed of the first start (default {d.seed})")
    p.add_argument("--seconds", type=float, default=d.seconds, help=f"each start's run (s, default {d.seconds:g})")
    p.add_argument("--deadline", type=float, default=d.deadline_s,
                   help=f"a start counts as righted if upright within this long (s, default {d.deadline_s:g}, the "
                        f"figures' rule; shorter selects programs with time to spare on unseen starts)")
    p.add_argument("--generations", type=int, default=d.generations, help=f"default {d.generations}")
    p.add_argument("--popsize", type=int, default=d.popsize, help=f"default {d.popsize}")
    p.add_argument("--sigma", type=float, default=d.sigma,
                   help=f"CMA-ES initial step as a fraction of --reach (default {d.sigma:g}; smaller to refine "
                        f"the registry's program)")
    p.add_argument("--start", default=d.start, choices=SEARCH_STARTS,
                   help="the starts: random orientations (default), or on its back (rolled up to 0.3 rad), the "
                        "hardest, to find a first program")
    p.add_argument("--from", dest="start_from", default="registry", metavar="registry|defaults|FILE.json",
                   help="the program to start from: the robot's registry entry (default), the reflex's "
                        "defaults, or a search's output")
    p.add_argument("--workers", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument("--backend", default="local", choices=BACKENDS, help="local processes or ray (default local)")
    p.add_argument("--address", default=None, help="Ray cluster address (with --backend ray)")
    p.add_argument("--out", required=True, metavar="FILE.json", help="the best program, rewritten every generation")
    p.set_defaults(run=run)


def run(args) -> int:
    settings = RightingSearch(reach=args.reach, starts=args.starts, seed=args.seed, seconds=args.seconds,
                              generations=args.generations, popsize=args.popsize, sigma=args.sigma,
                              start=args.start, deadline_s=args.deadline)
    get_robot(args.robot)  # an unknown robot is refused, naming the registered ones, before anything runs
    check_outputs(args, out=(".json",))
    start_from = _start_program(args.start_from)
    backend = make_backend(args.backend, args.workers, args.address)
    try:
        best = search_righting(args.robot, settings, backend, args.out, start_from)
    finally:
        backend.close()
    print(f"spinalcpg righting: {args.robot}, best program rights {best['righted']}/{best['starts']} "
          f"{best['start']} starts "
          f"(seeds {best['start_seeds'][0]}..{best['start_seeds'][1]}), {best['generations']} generations, "
          f"{best['wall_s']:g} s; written to {args.out}")
    print(f"  righting={tuple(round(v, 3) for v in best['righting'])}")
    return 0


def _start_program(choice: str) -> RightingGains | None:
    """``--from``: None for the registry's program, the defaults, or the program in a search's output file."""
    if choice == "registry":
        return None
    if choice == "defaults":
        return RightingGains()
    try:
        record = json.loads(Path(choice).read_text(encoding="utf-8"))
        return RightingGains.from_program(record["righting"])
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise ValueError(f"--from must be registry, defaults or a righting search's output JSON, "
                         f"got {choice!r} ({error})") from None
