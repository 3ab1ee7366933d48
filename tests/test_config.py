import dataclasses
import math

import pytest

from spinalcpg.cpg.config import SpinalCPGConfig, parameter_table


def test_defaults_are_the_specs():
    c = SpinalCPGConfig()
    assert c.frequency == 1.0
    assert c.phase_offsets == (0.0, 0.5, 0.75, 0.25)
    assert (c.hip_amplitude, c.knee_amplitude) == (0.35, 0.25)
    assert (c.base_amplitude, c.max_amplitude) == (0.30, 0.70)
    assert (c.cpg_weight_start, c.cpg_weight_end) == (0.8, 0.2)
    assert c.knee_offset == pytest.approx(-math.pi / 2)


BAD_VALUES = {
    "frequency": [0.0, -1.0, 11.0, math.nan, math.inf, "2"],
    "coupling_strength": [-0.1, math.nan],
    "duty_factor": [0.1, 0.9],
    "hip_amplitude": [-0.1, 2.5],
    "knee_offset": [7.0],
    "stance_power": [-1.0, 3.5],
    "maturation_steps": [-1, 1.5, True],
    "cpg_weight_start": [1.1, -0.1],
    "cpg_weight_fade_steps": [-5],
    "steering_stride_gain": [1.5],
}


@pytest.mark.parametrize(
    ("name", "value"), [(n, v) for n, vs in BAD_VALUES.items() for v in vs]
)
def test_each_bad_field_is_refused_by_name(name, value):
    with pytest.raises(ValueError, match=name):
        SpinalCPGConfig(**{name: value})


@pytest.mark.parametrize("offsets", [(0.0, 0.5, 0.5), (0.0, 0.5, 0.5, 1.0), (0, 0.5, math.nan, 0), "trot"])
def test_bad_offsets(offsets):
    with pytest.raises(ValueError, match="phase_offsets"):
        SpinalCPGConfig(phase_offsets=offsets)


def test_max_below_base_is_refused():
    with pytest.raises(ValueError, match="max_amplitude"):
        SpinalCPGConfig(base_amplitude=0.5, max_amplitude=0.4)


def test_frozen_and_replace_validates():
    c = SpinalCPGConfig()
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.frequency = 2.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="frequency"):
        dataclasses.replace(c, frequency=-2.0)


def test_maturation_ramp():
    c = SpinalCPGConfig(maturation_steps=100)
    assert c.amplitude(0) == pytest.approx(0.30)
    assert c.amplitude(50) == pytest.approx(0.50)
    assert c.amplitude(1000) == pytest.approx(0.70)
    assert SpinalCPGConfig(maturation_steps=0).amplitude(0) == pytest.approx(0.70)


def test_parameter_table_lists_every_field():
    names = [row[0] for row in parameter_table()]
    assert names == [f.name for f in dataclasses.fields(SpinalCPGConfig)]
