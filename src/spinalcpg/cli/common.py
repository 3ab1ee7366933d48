"""Options and output shared by the CLI commands."""

from __future__ import annotations

import argparse
import math

import numpy as np

from spinalcpg.atomic import check_output_path, write_json_atomic
from spinalcpg.bodies import ROBOTS
from spinalcpg.bodies.base import STARTS
from spinalcpg.cpg.gaits import GAITS
from spinalcpg.presets import maneuvering_variant
from spinalcpg.sim.metrics import RolloutResult


def add_robot_options(parser: argparse.ArgumentParser, seconds: float, auto_gait: bool = False) -> None:
    """--robot, --gait, --config, --seconds, --seed, --perturbation, --json (``auto_gait``: --gait auto too)."""
    parser.add_argument("--robot", default="go2", help=f"one of {', '.join(ROBOTS)} (default go2)")
    parser.add_argument(
        "--gait", default=None,
        help=f"one of {', '.join(GAITS)}{', or auto (the speed chooses; needs --speed)' if auto_gait else ''} "
             f"(default: the config's; trot for shipped configs)",
    )
    parser.add_argument("--config", default=None, metavar="FILE",
                        help="cpg_config.json to use instead of the shipped one for the robot and gait")
    parser.add_argument("--variant", default=None, metavar="NAME",
                        help="a shipped variant of the robot's config, e.g. 'handtuned' (default: the evolved one)")
    parser.add_argument("--seconds", type=float, default=seconds, help=f"simulated time (s, default {seconds:g})")
    parser.add_argument("--seed", type=int, default=0, help="seed of the start perturbation (default 0)")
    parser.add_argument("--perturbation", type=float, default=0.5,
                        help="start perturbation scale 0..1 (default 0.5; see MujocoBody.reset)")
    parser.add_argument("--json", default=None, metavar="FILE", help="write the result as JSON")


def add_condition_options(parser: argparse.ArgumentParser) -> None:
    """--terrain, --kick, --friction, --payload, --start, --feedback-delay, --reflexes, --caution
    (sim.conditions.Conditions)."""
    parser.add_argument("--terrain", default="flat",
                        help="flat, boxes:H, rough:H, slope:DEG or stairs:H (H in m; default flat)")
    parser.add_argument("--kick", type=float, default=0.0, metavar="MPS",
                        help="lateral velocity kicks of MPS m/s every 3 s, alternating sides (default 0: none)")
    parser.add_argument("--friction", type=float, default=None, metavar="MU",
                        help="ground sliding friction 0.05..3 (default: the model's)")
    parser.add_argument("--payload", type=float, default=0.0, metavar="KG", help="mass on the trunk (kg, default 0)")
    parser.add_argument("--start", default="upright", choices=STARTS,
                        help="start standing, in a random orientation as dm_control's tasks, or on its back "
                             "(default upright)")
    parser.add_argument("--feedback-delay", type=float, default=0.0, metavar="S",
                        help="sensory delay of every control stage (s, 0..1, default 0)")
    parser.add_argument("--hold-heading", action=argparse.BooleanOptionalAction, default=None,
                        help="the brainstem holds the start heading by steering (excludes --steering); default: "
                             "the robot's, held on the dm quadruped where no steering or speed is commanded")
    parser.add_argument("--reflexes", default="default", metavar="LIST",
                        help="all, none, default or names: load, stumble, posture, sway, support, righting, "
                             "joined by commas, default among them (e.g. default,support); default: default, the "
                             "robot's (posture,sway,righting; support too on the dm quadruped)")
    parser.add_argument("--caution", default="on", choices=("on", "off"),
                        help="terrain caution: start in the careful trot, walk fast once the ground is calm, "
                             "back to care when it shakes or tilts the trunk, the support reflex on while careful "
                             "(for the default trot of a robot that ships a careful one, the Go2; not with --speed, "
                             "--gait auto or --gait-sequence; default on)")


def conditions_from(args: argparse.Namespace, steering: float = 0.0, speed_mps: float | None = None,
                    yaw_rate_dps: float = 0.0):
    """The :class:`~spinalcpg.sim.conditions.Conditions` the options ask for (ValueError naming a bad one)."""
    from spinalcpg.sim.conditions import Conditions

    try:
        return Conditions(terrain=args.terrain, kick_mps=args.kick, friction=args.friction, payload_kg=args.payload,
                          start=args.start, feedback_delay_s=args.feedback_delay, reflexes=args.reflexes,
                          steering=steering, hold_heading=args.hold_heading, speed_mps=speed_mps,
                          yaw_rate_dps=yaw_rate_dps, caution=args.caution == "on")
    except ValueError as exc:
        raise ValueError(f"bad condition option: {exc}") from None


def check_outputs(args: argparse.Namespace, **suffixes: tuple[str, ...]) -> None:
    """Refuse, before anything runs, each given output option ``args.<name>`` that cannot be written.

    ``suffixes`` maps an attribute of ``args`` to the suffixes its file may have (empty: any);
    an option left at None is skipped. ValueError names the option (``--name``).
    """
    for name, allowed in suffixes.items():
        value = getattr(args, name)
        if value is not None:
            check_output_path(f"--{name.replace('_', '-')}", value, allowed)


def maneuvering_variant_for(args) -> str | None:
    """``--variant``, or, without ``--variant`` and ``--config``, the robot's maneuvering variant
    (:func:`spinalcpg.presets.maneuvering_variant`): what ``learn`` runs by default."""
    if args.variant is not None or args.config is not None:
        return args.variant
    return maneuvering_variant(args.robot, args.gait or "trot")


#: Suffixes of image files (--plot, gaits --out).
IMAGE_SUFFIXES: tuple[str, ...] = (".png", ".pdf", ".svg")

#: (key in RolloutResult.to_dict(), key in the JSON output, label, format)
SUMMARY_ROWS = [
    ("duration_s", "duration_s", "simulated time", "{:.1f} s"),
    ("mean_forward_speed_mps", "mean_forward_speed_mps", "mean forward speed", "{:.3f} m/s"),
    ("distance_m", "distance_m", "net forward distance", "{:.2f} m"),
    ("max_distance_m", "max_distance_m", "largest distance from start", "{:.2f} m"),
    ("path_length_m", "path_length_m", "path length", "{:.2f} m"),
    ("lateral_drift_m", "lateral_drift_m", "lateral drift", "{:.3f} m"),
    ("heading_change_deg", "heading_change_deg", "heading change", "{:+.2f} deg"),
    ("falls", "falls", "falls", "{:d}"),
    ("time_to_first_fall_s", "time_to_first_fall_s", "time to first fall", "{:.2f} s"),
    ("cost_of_transport", "cost_of_transport", "mechanical cost of transport", "{:.3f}"),
    ("steps_per_second", "steps_per_second", "physics steps per second", "{:,.0f}"),
]


def result_json(result: RolloutResult, **extra) -> dict:
    """The JSON document of a rollout: metrics with units in their keys, plus ``extra``."""
    doc = result.to_dict()
    doc["lateral_drift_percent"] = 100.0 * result.lateral_drift_m / max(abs(result.distance_m), 1e-9)
    doc.update(extra)
    return doc


def print_summary(title: str, results: list[RolloutResult]) -> None:
    """A table of the metrics; mean +- sd over seeds when there are several."""
    print(title)
    width = max(len(label) for _, _, label, _ in SUMMARY_ROWS) + 2
    for key, _, label, fmt in SUMMARY_ROWS:
        values = [r.to_dict()[key] for r in results]
        if all(v is None for v in values):
            text = "none"
        elif len(values) == 1:
            text = fmt.format(values[0])
        else:
            nums = np.array([np.nan if v is None else v for v in values], dtype=float)
            if key == "falls":
                text = f"{int(nums.sum())} in {len(values)} runs"
            else:
                text = f"{fmt.format(float(np.nanmean(nums)))} +- {np.nanstd(nums):.3g}"
        print(f"  {label:<{width}}{text}")
    duty = results[0].duty_factor if len(results) == 1 else {
        leg: float(np.mean([r.duty_factor[leg] for r in results])) for leg in results[0].duty_factor
    }
    print(f"  {'duty factor':<{width}}" + "  ".join(f"{leg} {d:.2f}" for leg, d in duty.items()))


def write_json(path: str, doc: dict) -> None:
    write_json_atomic(path, _jsonable(doc))


def _jsonable(value):
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return None if not math.isfinite(float(value)) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value
