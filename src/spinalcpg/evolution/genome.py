"""The genome that CMA-ES searches: CPG parameters (and body-profile fields) with bounds.

A genome vector ``x`` has one entry per :class:`Gene`, each normalised to
[0, 1] (0 = the gene's lower bound, 1 = its upper bound), so that CMA-ES's
single step size means the same for every parameter. :meth:`Genome.decode`
maps ``x`` back to a validated :class:`~spinalcpg.cpg.config.SpinalCPGConfig` and a
body-profile dict (the profile dataclass's field names, what
``metadata["body_profile"]`` and ``make_body(robot, profile=...)`` take).

Everything not in the genome (coupling, steering gains, the CPG weight
schedule, ...) is copied from the base config unchanged.

Gene targets
    ``config``: a SpinalCPGConfig field of the same name.
    ``offset``: the phase offset of one leg (FR, RL or RR; FL stays the
        reference), as a shift (cycles) of the base config's offset.
    ``profile``: a body-profile field; ``profile_index`` picks one entry of a
        per-joint triple (Go2 ``kp``/``kd``/``joint_scale``: abd, hip, knee), or
        None for a scalar field -- or, for a triple, all three entries at once.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from spinalcpg.bodies.registry import get_robot
from spinalcpg.conventions import LEGS
from spinalcpg.cpg.config import SpinalCPGConfig

#: Largest shift of a leg's phase offset from the base gait's (cycles).
OFFSET_SHIFT_CYCLES = 0.15


@dataclass(frozen=True)
class Gene:
    """One searched parameter.

    Attributes:
        name: the field name (config or profile field), or ``offset_<leg>``.
        low: lower bound (the field's unit).
        high: upper bound (> low).
        target: ``"config"``, ``"offset"`` or ``"profile"``.
        profile_index: for a profile triple, which entry (0 abd, 1 hip, 2 knee);
            None sets a scalar field or all three entries of a triple.
    """

    name: str
    low: float
    high: float
    target: str = "config"
    profile_index: int | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ValueError(f"gene {self.name!r}: bounds must be finite with low < high, got "
                             f"[{self.low!r}, {self.high!r}]")
        if self.target not in ("config", "offset", "profile"):
            raise ValueError(f"gene {self.name!r}: target must be config, offset or profile, got {self.target!r}")

    @property
    def label(self) -> str:
        """Unique name of the gene, e.g. ``joint_scale[2]``."""
        return self.name if self.profile_index is None else f"{self.name}[{self.profile_index}]"


#: CPG genes, shared by every robot (bounds inside SpinalCPGConfig's ranges).
CPG_GENES: tuple[Gene, ...] = (
    Gene("frequency", 1.0, 5.0),
    Gene("duty_factor", 0.3, 0.7),
    Gene("abd_amplitude", 0.0, 0.3),
    Gene("hip_amplitude", 0.2, 1.6),
    Gene("knee_amplitude", 0.1, 1.6),
    Gene("knee_offset", -math.pi, 0.0),
    Gene("stance_power", 0.5, 2.0),
    Gene("swing_power", 0.5, 2.0),
    Gene("knee_swing_mult", 0.2, 2.0),
    Gene("knee_stance_mult", 0.0, 1.5),
    Gene("base_amplitude", 0.1, 1.0),
)

#: Gait-offset genes (``--offsets``): FR, RL, RR shifted relative to FL.
OFFSET_GENES: tuple[Gene, ...] = tuple(
    Gene(f"offset_{leg}", -OFFSET_SHIFT_CYCLES, OFFSET_SHIFT_CYCLES, "offset") for leg in LEGS[1:]
)

def robot_genes(specs) -> tuple[Gene, ...]:
    """Profile genes from a registry entry's plain ``(field, low, high[, index])`` tuples
    (``Robot.profile_genes``, ``Robot.scale_genes``)."""
    return tuple(Gene(name, low, high, "profile", *index) for name, low, high, *index in specs)


@dataclass(frozen=True)
class Genome:
    """Genes plus the base config and profile they modify.

    Args:
        genes: the searched parameters (labels must be unique).
        base_config: the config whose other fields are kept.
        base_profile: the body profile's fields (dict, JSON-ready) whose other fields are kept.
    """

    genes: tuple[Gene, ...]
    base_config: SpinalCPGConfig
    base_profile: dict

    def __post_init__(self) -> None:
        labels = [g.label for g in self.genes]
        if not labels or len(set(labels)) != len(labels):
            raise ValueError(f"genes must be a non-empty list of distinct genes, got {labels}")

    @property
    def size(self) -> int:
        return len(self.genes)

    @property
    def searches_profile(self) -> bool:
        """Whether any gene changes the body profile (PD gains, joint scales)."""
        return any(g.target == "profile" for g in self.genes)

    def initial(self) -> np.ndarray:
        """The base config and profile as a normalised vector (clipped into the bounds)."""
        values = []
        for g in self.genes:
            if g.target == "config":
                v = getattr(self.base_config, g.name)
            elif g.target == "offset":
                v = 0.0
            else:
                v = self.base_profile[g.name]
                if not np.isscalar(v):
                    v = v[g.profile_index if g.profile_index is not None else 0]
            values.append((float(v) - g.low) / (g.high - g.low))
        return np.clip(np.array(values), 0.0, 1.0)

    def values(self, x: np.ndarray) -> dict[str, float]:
        """Gene label -> value in the gene's unit for normalised ``x`` (clipped to [0, 1])."""
        x = np.asarray(x, dtype=float)
        if x.shape != (self.size,) or not np.all(np.isfinite(x)):
            raise ValueError(f"x must be {self.size} finite numbers, got {x!r}")
        x = np.clip(x, 0.0, 1.0)
        return {g.label: g.low + float(xi) * (g.high - g.low) for g, xi in zip(self.genes, x, strict=True)}

    def decode(self, x: np.ndarray) -> tuple[SpinalCPGConfig, dict]:
        """``(config, profile dict)`` for normalised ``x``.

        ``base_amplitude`` is capped at the base config's ``max_amplitude``
        (the config requires base <= max).

        Raises:
            ValueError: if ``x`` is not a finite vector of the genome's size.
        """
        config_kw: dict[str, object] = {}
        offsets = list(self.base_config.phase_offsets)
        profile = {k: (list(v) if isinstance(v, (list, tuple)) else v) for k, v in self.base_profile.items()}
        for g, v in zip(self.genes, self.values(x).values(), strict=True):
            if g.target == "config":
                config_kw[g.name] = v
            elif g.target == "offset":
                leg = LEGS.index(g.name.removeprefix("offset_"))
                offsets[leg] = (offsets[leg] + v) % 1.0
            elif g.profile_index is not None:
                profile[g.name][g.profile_index] = v
            elif isinstance(profile[g.name], list):
                profile[g.name] = [v] * len(profile[g.name])
            else:
                profile[g.name] = v
        if "base_amplitude" in config_kw:
            config_kw["base_amplitude"] = min(config_kw["base_amplitude"], self.base_config.max_amplitude)
        config = dataclasses.replace(self.base_config, phase_offsets=tuple(offsets), **config_kw)
        return config, profile


def make_genome(robot: str, base_config: SpinalCPGConfig, base_profile: dict, *,
                profile_genes: bool = True, joint_scales: bool = False, offsets: bool = False) -> Genome:
    """The genome for ``robot``: the CPG genes, plus optional profile, joint-scale and offset genes.

    The profile genes are the registered robot's (:attr:`spinalcpg.bodies.registry.Robot.profile_genes`:
    e.g. the Go2's PD gains, the dm quadruped's posture and yaw mix; its ``scale_genes`` with
    ``joint_scales``). Combinations a profile refuses score as invalid (fitness.INVALID_SCORE).
    """
    entry = get_robot(robot)
    genes = CPG_GENES
    if profile_genes:
        genes += robot_genes(entry.profile_genes)
    if joint_scales:
        genes += robot_genes(entry.scale_genes)
    if offsets:
        genes += OFFSET_GENES
    return Genome(genes, base_config, base_profile)


def profile_dict(profile: object) -> dict:
    """A profile dataclass as a JSON-ready dict (tuples become lists)."""
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in dataclasses.asdict(profile).items()}
