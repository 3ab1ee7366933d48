"""The robustness table: success rate against difficulty, with the reflexes on, off, and each off in turn.

Terrain caution (:mod:`spinalcpg.brainstem.caution`, the careful gait where the robot ships one)
is on in every reflex set but ``none`` (open loop: nothing feels the ground); the row
``default, no caution`` shows what it buys.

Each condition of :data:`CONDITIONS` is a :class:`~spinalcpg.sim.conditions.Conditions`
plus its success rule, run for ``seeds`` seeds (a random terrain and start per
seed) with each reflex set:

* ``survive``: no fall in the whole run (the shared fall definition);
* ``survive_clean``: no fall and no robot part but the feet on the ground (held steering);
* ``righted``: from a random orientation, upright within the deadline and never
  fallen again until the end (:func:`spinalcpg.bodies.falls.righted`).

:func:`robustness_table` spreads the rollouts over a :mod:`spinalcpg.parallel`
backend (every work item is the pure function :func:`evaluate`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

import numpy as np

from spinalcpg.bodies.falls import righted
from spinalcpg.presets import careful_config
from spinalcpg.reflexes import REFLEXES, default_reflexes
from spinalcpg.sim.conditions import Conditions, run_walk
from spinalcpg.tasks.walk import walker_for


@dataclass(frozen=True)
class Condition:
    """One row of the table: a name, its conditions, its success rule, and whether the payload scales with mass."""

    name: str
    conditions: Conditions
    rule: str = "survive"
    payload_fraction: float = 0.0


#: The table's rows (the issue's figures), in order.
CONDITIONS: tuple[Condition, ...] = (
    Condition("flat", Conditions()),
    Condition("boxes 6 cm", Conditions(terrain="boxes:0.06")),
    Condition("boxes 10 cm", Conditions(terrain="boxes:0.1")),
    Condition("rough +-4 cm", Conditions(terrain="rough:0.04")),
    Condition("kicks 1.5 m/s", Conditions(kick_mps=1.5)),
    Condition("slope +15 deg", Conditions(terrain="slope:15")),
    Condition("slope -15 deg", Conditions(terrain="slope:-15")),
    Condition("friction 0.3", Conditions(friction=0.3)),
    Condition("friction 1.5", Conditions(friction=1.5)),
    Condition("payload +100 %", Conditions(), payload_fraction=1.0),
    Condition("steering -1", Conditions(steering=-1.0), "survive_clean"),
    Condition("steering -0.5", Conditions(steering=-0.5), "survive_clean"),
    Condition("steering +0.5", Conditions(steering=0.5), "survive_clean"),
    Condition("steering +1", Conditions(steering=1.0), "survive_clean"),
    Condition("random start", Conditions(start="random"), "righted"),
    Condition("boxes 6 cm, 40 ms delay", Conditions(terrain="boxes:0.06", feedback_delay_s=0.04)),
)
CONDITION_NAMES: tuple[str, ...] = tuple(c.name for c in CONDITIONS)


def reflex_sets(ablation: bool, robot: str | None = None) -> list[tuple[str, tuple[str, ...], bool]]:
    """``(label, reflex names, caution)``: ``robot``'s defaults (:func:`~spinalcpg.reflexes.default_reflexes`),
    none (and no caution), all, the defaults without caution; with ``ablation`` also each reflex alone
    (``only:NAME``) and all but each one (``-NAME``): what each buys, and what the others lose without it."""
    defaults = default_reflexes(robot)
    sets = [("default", defaults, True), ("none", (), False), ("all", tuple(REFLEXES), True),
            ("default, no caution", defaults, False)]
    if ablation:
        sets += [(f"only:{name}", (name,), True) for name in REFLEXES]
        sets += [(f"-{name}", tuple(n for n in REFLEXES if n != name), True) for name in REFLEXES]
    return sets


def evaluate(robot: str, condition_name: str, reflexes: tuple[str, ...], seed: int, seconds: float,
             config_path: str | None = None, variant: str | None = None, caution: bool = True) -> dict:
    """One rollout of a table cell: ``{"success": bool, "speed_mps": float, "falls": int}`` (pure, for backends).

    ``caution``: terrain caution with the robot's careful gait, where it ships one for the config."""
    return evaluate_row(robot, CONDITIONS[CONDITION_NAMES.index(condition_name)], reflexes, seed, seconds,
                        config_path, variant, caution)


def evaluate_row(robot: str, row: Condition, reflexes: tuple[str, ...], seed: int, seconds: float,
                 config_path: str | None = None, variant: str | None = None, caution: bool = True) -> dict:
    """:func:`evaluate` for any row, one of the table's or another (e.g. a harder terrain)."""
    conditions = replace(row.conditions, reflexes=reflexes, caution=caution)
    if row.payload_fraction:
        conditions = replace(conditions, payload_kg=row.payload_fraction * _robot_mass(robot, config_path, variant))
    body, cpg, _ = walker_for(robot, conditions, seed, config_path=config_path, variant=variant)
    other_contact = [0]

    def count_other_contact(b) -> None:
        other_contact[0] += b.other_ground_contact()

    righting = row.rule == "righted"
    careful = careful_config(robot, None, config_path, variant) if caution else None
    result = run_walk(body, cpg, conditions, seconds, seed, record=righting, stop_on_fall=not righting, careful=careful,
                      on_step=count_other_contact if row.rule == "survive_clean" else None)
    if righting:
        trace = result.trace
        success = righted(trace.time_s, trace.up_z, trace.position[:, 2], body.standing_height)
    else:
        success = result.falls == 0 and (row.rule == "survive" or other_contact[0] == 0)
    return {"success": bool(success), "speed_mps": result.mean_forward_speed_mps, "falls": result.falls,
            "other_contact_steps": other_contact[0]}


@functools.cache
def _robot_mass(robot: str, config_path: str | None, variant: str | None) -> float:
    """The robot's own mass (kg) with the config's body profile (built once per process)."""
    body, _, _ = walker_for(robot, Conditions(), 0, config_path=config_path, variant=variant)
    return body.mass


def robustness_table(robot: str, backend, *, seeds: int = 10, seconds: float = 20.0, ablation: bool = False,
                     only: tuple[str, ...] | None = None, config_path: str | None = None,
                     variant: str | None = None) -> list[dict]:
    """Every (condition, reflex set) cell for ``robot``: rows with the success rate and mean speed.

    Random starts run ``5 x seeds`` starts (50 for 10 seeds) of ``min(seconds, 6)`` s.
    """
    rows = [c for c in CONDITIONS if only is None or c.name in only]
    cells, work = [], []
    for row in rows:
        n = 5 * seeds if row.rule == "righted" else seeds
        length = min(seconds, 6.0) if row.rule == "righted" else seconds
        for label, names, caution in reflex_sets(ablation, robot):
            cells.append((row, label, names, n))
            work += [(robot, row.name, names, seed, length, config_path, variant, caution) for seed in range(n)]
    results = iter(backend.map(evaluate, work))
    table = []
    for row, label, names, n in cells:
        runs = [next(results) for _ in range(n)]
        table.append({"robot": robot, "condition": row.name, "reflexes": label, "reflex_names": "+".join(names),
                      "runs": n, "successes": sum(r["success"] for r in runs),
                      "success_rate": sum(r["success"] for r in runs) / n,
                      "mean_speed_mps": float(np.mean([r["speed_mps"] for r in runs])),
                      "falls": int(sum(r["falls"] for r in runs))})
    return table
