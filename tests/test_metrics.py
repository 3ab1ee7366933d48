import numpy as np
import pytest

from spinalcpg.bodies.base import BodyState
from spinalcpg.bodies.falls import FALL_HEIGHT_FRACTION, FALL_UP_Z, is_fallen
from spinalcpg.conventions import GRAVITY_MPS2
from spinalcpg.sim.metrics import SegmentTracker


def _state(height=0.27, up_z=1.0):
    z = np.zeros(3)
    return BodyState(0.0, z, 0.0, up_z, height, z, 0.0, np.zeros(12), np.zeros(12), np.zeros(4, bool))


def test_fall_definition():
    assert not is_fallen(_state(), 0.27)
    assert is_fallen(_state(height=FALL_HEIGHT_FRACTION * 0.27 - 1e-6), 0.27)
    assert is_fallen(_state(up_z=FALL_UP_Z - 1e-6), 0.27)
    assert not is_fallen(_state(up_z=FALL_UP_Z + 1e-6), 0.27)


def test_tracker_measures_in_the_initial_heading_frame():
    heading = np.radians(30.0)
    forward = np.array([np.cos(heading), np.sin(heading), 0.0])
    left = np.array([-np.sin(heading), np.cos(heading), 0.0])
    start = np.array([1.0, 2.0, 0.3])
    t = SegmentTracker()
    t.start_segment(start, heading)
    for k in range(1, 101):
        t.step(start + 0.05 * k * forward + 0.001 * k * left, heading, np.array([1, 0, 1, 0], bool))
    t.end_segment(start + 5.0 * forward + 0.1 * left)
    r = t.result("x", 0, 10.0, energy_j=50.0, mass_kg=10.0, physics_steps=500, wall_s=1.0, trace=None)
    assert r.distance_m == pytest.approx(5.0)
    assert r.lateral_drift_m == pytest.approx(0.1)
    assert r.mean_forward_speed_mps == pytest.approx(0.5)
    assert r.max_distance_m == pytest.approx(np.hypot(5.0, 0.1))
    assert r.path_length_m == pytest.approx(np.hypot(5.0, 0.1), rel=1e-6)
    assert r.cost_of_transport == pytest.approx(50.0 / (10.0 * GRAVITY_MPS2 * r.path_length_m))
    assert r.duty_factor == {"FL": 1.0, "FR": 0.0, "RL": 1.0, "RR": 0.0}
    assert r.steps_per_second == pytest.approx(500.0)


def test_heading_change_is_unwrapped_through_pi():
    t = SegmentTracker()
    p = np.zeros(3)
    t.start_segment(p, 3.0)
    yaws = np.linspace(3.0, 3.0 + 1.0, 50)  # crosses +pi: wrapped values jump to -pi
    for yaw in np.angle(np.exp(1j * yaws)):
        t.step(p, float(yaw), np.zeros(4, bool))
    t.end_segment(p)
    r = t.result("x", 0, 1.0, 0.0, 1.0, 1, 1.0, None)
    assert r.heading_change_deg == pytest.approx(np.degrees(1.0), rel=1e-6)
    assert r.cost_of_transport is None  # did not move


def test_segments_add_up_and_falls_are_counted():
    t = SegmentTracker()
    t.start_segment(np.zeros(3), 0.0)
    t.step(np.array([2.0, 0.0, 0.0]), 0.0, np.zeros(4, bool))
    t.fell(1.5)
    t.end_segment(np.array([2.0, 0.0, 0.0]))
    t.start_segment(np.zeros(3), 0.0)
    t.step(np.array([1.0, 0.0, 0.0]), 0.0, np.zeros(4, bool))
    t.end_segment(np.array([1.0, 0.0, 0.0]))
    r = t.result("x", 0, 4.0, 0.0, 1.0, 2, 1.0, None)
    assert r.distance_m == pytest.approx(3.0)
    assert r.falls == 1 and r.time_to_first_fall_s == 1.5
