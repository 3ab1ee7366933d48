import math

import numpy as np
import pytest

from spinalcpg.brainstem import proximity_brake
from spinalcpg.gating import CompetenceGate


def test_gate_gives_the_specs_figure():
    gate = CompetenceGate()
    assert gate.weight(0.0) == pytest.approx(0.9)
    assert round(gate.weight(0.939), 2) == 0.43  # 0.9 - 0.5 x 0.939 = 0.4305: "43 %"
    assert gate.weight(1.0) == pytest.approx(0.4)


def test_gate_blend_and_validation():
    cpg = np.array([1.0, -1.0, 0.5])
    actor = np.array([0.0, 1.0, 0.5])
    np.testing.assert_allclose(CompetenceGate.blend(cpg, actor, 0.75), [0.75, -0.5, 0.5])
    with pytest.raises(ValueError, match="competence"):
        CompetenceGate().weight(1.5)
    with pytest.raises(ValueError, match="competence"):
        CompetenceGate().weight(math.nan)
    with pytest.raises(ValueError, match="actor_command"):
        CompetenceGate.blend(cpg, np.array([0.0, math.nan, 0.0]), 0.5)
    with pytest.raises(ValueError, match="actor_command"):
        CompetenceGate.blend(cpg, np.zeros(2), 0.5)
    with pytest.raises(ValueError, match="weight"):
        CompetenceGate.blend(cpg, actor, 1.2)
    with pytest.raises(ValueError, match="w_floor"):
        CompetenceGate(w_floor=0.95)


def test_brake_follows_the_formula():
    assert proximity_brake(1.0) == pytest.approx(1.0)
    assert proximity_brake(2.5) == pytest.approx(1.0)
    assert proximity_brake(0.3) == pytest.approx(0.51)
    assert proximity_brake(0.0) == pytest.approx(0.30)
    np.testing.assert_allclose(proximity_brake(np.array([0.0, 0.5, 3.0])), [0.3, 0.65, 1.0])


def test_brake_parameters_that_give_the_specs_table():
    table = {1.0: 1.0, 0.3: 0.3, 0.0: 0.1}
    for d, expected in table.items():
        assert proximity_brake(d, intercept=0.0, slope=1.0) == pytest.approx(expected)


def test_brake_validation():
    for bad in (-0.1, math.nan, math.inf):
        with pytest.raises(ValueError, match="distance_m"):
            proximity_brake(bad)
    with pytest.raises(ValueError, match="radius_m"):
        proximity_brake(0.5, radius_m=0.0)
    with pytest.raises(ValueError, match="floor"):
        proximity_brake(0.5, floor=1.5)
