"""``SpinalCPGConfig``: every parameter of the CPG, with units, defaults and ranges.

The defaults are the specification's (``../shared/seed/spinal_cpg_spec.txt``):
1.0 Hz, the walk offsets [0, 0.5, 0.75, 0.25], hip 0.35, knee 0.25, base 0.30,
max 0.70, CPG weight 0.8 -> 0.2; the parameters the spec's formulas need but do
not give a value for default so that its formulas hold exactly (stance/swing
powers and knee multipliers 1, duty factor 0.5, coupling that only holds the
gait the offsets already are).

Construction validates every field and raises ``ValueError`` naming the field
and the value. The config is frozen: derive a changed one with
``dataclasses.replace(config, field=value)``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from spinalcpg.conventions import N_LEGS
from spinalcpg.params import check_fields, param, param_table


@dataclass(frozen=True)
class SpinalCPGConfig:
    """Parameters of the spinal CPG (units and valid ranges in brackets).

    Timing
        frequency: oscillation frequency at ``freq_scale`` 1 [Hz, (0, 10]]; default 1.0.
        phase_offsets: per-leg offsets, FL, FR, RL, RR [cycles, each in [0, 1)];
            default the spec's walk (0, 0.5, 0.75, 0.25).
        coupling_strength: pull of the relative phases toward the offsets
            [1/s, [0, 100]]; 0 gives the spec's uncoupled update. Default 4.0
            (phase errors decay like exp(-16 t)).
        duty_factor: fraction of the cycle spent in stance (the hip-retraction
            half of the waveform) [-, [0.2, 0.8]]; 0.5 leaves the sine unwarped.

    Per-joint amplitudes (fractions of the joint's command range, multiplied by
    the amplitude pipeline below)
        abd_amplitude: abduction [-, [0, 2]]; default 0.05.
        hip_amplitude: hip swing [-, [0, 2]]; default 0.35.
        knee_amplitude: knee flexion [-, [0, 2]]; default 0.25.
        ankle_amplitude: ankle (4-joint legs only) [-, [0, 2]]; default 0.15.

    Waveform shape
        knee_offset: knee phase lead over the hip [rad, [-2 pi, 2 pi]]; default
            -pi/2, which puts peak knee flexion mid-swing with the package's
            signs (hip + = foot rearward, knee + = flexion).
        ankle_offset: ankle phase lead over the hip [rad, [-2 pi, 2 pi]]; default -pi/2.
        stance_power: hip gain on the half-cycle where sin(phase) > 0 [-, [0, 3]]; default 1.
        swing_power: hip gain on the half-cycle where sin(phase) < 0 [-, [0, 3]]; default 1.
        knee_swing_mult: knee gain while the knee term is positive (flexing)
            [-, [0, 3]]; default 1.
        knee_stance_mult: knee gain while the knee term is negative (extending)
            [-, [0, 3]]; default 1.

    Amplitude pipeline: ``a = (base + (max - base) m) (0.7 + 0.6 arousal) amp_scale (1 - relief |steering|)``
        base_amplitude: amplitude at birth [-, [0, 2]]; default 0.30.
        max_amplitude: amplitude when mature, >= base_amplitude [-, [0, 2]]; default 0.70.
        maturation_steps: steps over which m ramps 0 -> 1 [steps, >= 0]; default 5000.

    Steering (reticulospinal model), + turns right
        steering_stride_gain: relative change of the hip amplitude per unit
            steering, longer on the outer side, shorter on the inner [-, [0, 1]];
            default 0.3.
        steering_abd_gain: amplitude of the stance-phase lateral foot sweep that
            yaws the trunk, per unit steering [-, [0, 1]]; default 0.3.
        steering_abd_lag: phase lag of that sweep behind the hip's wave [rad, [-pi/2, pi/2]];
            default 0. The sweep is ``cos(lag) S_hip - sin(lag) cos(phase)`` (``sin(phase - lag)``
            at duty factor 0.5): the servos track their targets late, and more so the faster the
            stride, so a sweep timed to the hip's target ends after its foot has lifted
            (:mod:`spinalcpg.cpg.patterns`).
        steering_amp_relief: the amplitude is multiplied by ``1 - relief x |steering|``:
            a turn shortens every stride, as animals slow into a tight turn [-, [0, 0.9]];
            default 0 (none; the evolved Go2 trot ships 0.15: without it that fast trot falls in
            held turns).
        (0.3 and 0.3 turn both robots, walking and trotting, with a yaw rate that
        falls strictly from steering -1 to +1 and no falls; measured by
        ``benchmarks/bench_steering.py``.)

    CPG weight schedule (``get_cpg_weight``)
        cpg_weight_start: weight at step 0 [-, [0, 1]]; default 0.8.
        cpg_weight_end: weight after the fade [-, [0, 1]]; default 0.2.
        cpg_weight_fade_steps: steps of the linear fade [steps, >= 0]; default 200000.
    """

    frequency: float = param(1.0, "Hz", 1e-6, 10.0, "oscillation frequency")
    phase_offsets: tuple[float, ...] = (0.0, 0.5, 0.75, 0.25)
    coupling_strength: float = param(4.0, "1/s", 0.0, 100.0, "phase coupling strength")
    duty_factor: float = param(0.5, "-", 0.2, 0.8, "stance fraction of the cycle")
    abd_amplitude: float = param(0.05, "-", 0.0, 2.0, "abduction amplitude")
    hip_amplitude: float = param(0.35, "-", 0.0, 2.0, "hip amplitude")
    knee_amplitude: float = param(0.25, "-", 0.0, 2.0, "knee amplitude")
    ankle_amplitude: float = param(0.15, "-", 0.0, 2.0, "ankle amplitude")
    knee_offset: float = param(-math.pi / 2, "rad", -2 * math.pi, 2 * math.pi, "knee phase lead")
    ankle_offset: float = param(-math.pi / 2, "rad", -2 * math.pi, 2 * math.pi, "ankle phase lead")
    stance_power: float = param(1.0, "-", 0.0, 3.0, "hip gain, sin > 0 half")
    swing_power: float = param(1.0, "-", 0.0, 3.0, "hip gain, sin < 0 half")
    knee_swing_mult: float = param(1.0, "-", 0.0, 3.0, "knee gain while flexing")
    knee_stance_mult: float = param(1.0, "-", 0.0, 3.0, "knee gain while extending")
    base_amplitude: float = param(0.30, "-", 0.0, 2.0, "amplitude at birth")
    max_amplitude: float = param(0.70, "-", 0.0, 2.0, "mature amplitude")
    maturation_steps: int = param(5000, "steps", 0, 10**12, "maturation ramp", integer=True)
    steering_stride_gain: float = param(0.3, "-", 0.0, 1.0, "stride asymmetry per steering")
    steering_abd_gain: float = param(0.3, "-", 0.0, 1.0, "lateral sweep per steering")
    steering_abd_lag: float = param(0.0, "rad", -math.pi / 2, math.pi / 2, "lag of the lateral sweep")
    steering_amp_relief: float = param(0.0, "-", 0.0, 0.9, "amplitude shortened per unit |steering|")
    cpg_weight_start: float = param(0.8, "-", 0.0, 1.0, "CPG weight at step 0")
    cpg_weight_end: float = param(0.2, "-", 0.0, 1.0, "CPG weight after the fade")
    cpg_weight_fade_steps: int = param(200000, "steps", 0, 10**12, "CPG weight fade", integer=True)

    def __post_init__(self) -> None:
        check_fields(self)
        self._check_offsets()
        if self.max_amplitude < self.base_amplitude:
            raise ValueError(
                f"max_amplitude must be >= base_amplitude ({self.base_amplitude}), "
                f"got {self.max_amplitude!r}"
            )

    def _check_offsets(self) -> None:
        offsets = self.phase_offsets
        try:
            values = tuple(float(v) for v in offsets)
        except (TypeError, ValueError):
            raise ValueError(f"phase_offsets must be {N_LEGS} numbers, got {offsets!r}") from None
        if any(isinstance(v, bool) for v in offsets) or len(values) != N_LEGS:
            raise ValueError(f"phase_offsets must be {N_LEGS} numbers, got {offsets!r}")
        for v in values:
            if not (math.isfinite(v) and 0.0 <= v < 1.0):
                raise ValueError(f"phase_offsets must each be in [0, 1) cycles, got {offsets!r}")
        object.__setattr__(self, "phase_offsets", values)

    def amplitude(self, step: int) -> float:
        """Matured amplitude ``base + (max - base) m`` after ``step`` steps (before arousal)."""
        if step >= self.maturation_steps:
            return self.max_amplitude
        return self.base_amplitude + (self.max_amplitude - self.base_amplitude) * (step / self.maturation_steps)


def parameter_table() -> list[tuple[str, str, object, str]]:
    """``(name, unit, default, range)`` for every field, for docs and CLIs."""
    rows = [(name, unit, default, bounds) for name, unit, default, bounds, _ in param_table(SpinalCPGConfig)]
    rows.insert(1, ("phase_offsets", "cycles", SpinalCPGConfig.phase_offsets, "each in [0, 1)"))  # field order
    return rows


def blend_configs(start: SpinalCPGConfig, target: SpinalCPGConfig, progress: float,
                  phase_offsets: tuple[float, ...] | None = None) -> SpinalCPGConfig:
    """The config ``progress`` of the way from ``start`` to ``target`` (a gait morph's midpoint).

    Every numeric field moves linearly (integer fields rounded); ``phase_offsets`` are not
    interpolated here (an offset moves the shortest way round the circle, which the CPG's
    :meth:`~spinalcpg.cpg.network.BatchedSpinalCPG.set_config` does): the result takes
    ``phase_offsets`` if given, else ``target``'s from ``progress`` 1 and ``start``'s before.

    Args:
        start, target: the two configs.
        progress: [0, 1]; 0 gives ``start``'s fields, 1 ``target``'s.
        phase_offsets: the offsets of the result (cycles), or None.

    Raises:
        ValueError: if ``progress`` is not a number in [0, 1].
    """
    if not (isinstance(progress, (int, float)) and 0.0 <= progress <= 1.0):
        raise ValueError(f"progress must be a number in [0, 1], got {progress!r}")
    fields = {}
    for f in dataclasses.fields(SpinalCPGConfig):
        if f.name == "phase_offsets":
            continue
        a, b = getattr(start, f.name), getattr(target, f.name)
        value = a + (b - a) * progress
        fields[f.name] = round(value) if isinstance(a, int) else value
    if phase_offsets is None:
        phase_offsets = target.phase_offsets if progress >= 1.0 else start.phase_offsets
    return SpinalCPGConfig(phase_offsets=tuple(phase_offsets), **fields)
