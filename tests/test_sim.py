"""The flight simulator: physics sanity, deterministic short scenarios, reproduce --quick."""

import math

import numpy as np
import pytest

import alloc
from alloc import sim
from alloc.sim.rigid_body import (
    QUAT,
    attitude_error,
    euler_to_quaternion,
    quaternion_to_euler,
    rigid_body_derivative,
    rk4_step,
)


def test_free_rigid_body_conserves_energy_and_momentum():
    inertia = (0.08, 0.09, 0.13)
    s = [0.0] * 3 + [1.0, -2.0, 0.5] + [1.0, 0.0, 0.0, 0.0] + [3.0, -1.0, 2.0]

    def f(t, x):
        return rigid_body_derivative(
            x, 2.0, inertia, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        )

    def invariants(x):
        w = x[10:13]
        energy = 0.5 * sum(j * v * v for j, v in zip(inertia, w))
        # |L| is the same in body and world axes.
        momentum = math.sqrt(sum((j * v) ** 2 for j, v in zip(inertia, w)))
        return energy, momentum

    e0, l0 = invariants(s)
    for k in range(5000):
        s = rk4_step(f, k * 1e-3, s, 1e-3)
    e1, l1 = invariants(s)
    assert e1 == pytest.approx(e0, rel=1e-8)
    assert l1 == pytest.approx(l0, rel=1e-8)
    np.testing.assert_allclose(s[0:3], [5.0, -10.0, 2.5], rtol=1e-12)  # uniform motion
    assert math.sqrt(sum(q * q for q in s[QUAT : QUAT + 4])) == pytest.approx(1.0, abs=1e-12)


def test_euler_round_trip_and_attitude_error():
    for angles in [(0.1, -0.2, 0.3), (-0.5, 0.4, 2.5), (0.0, 0.0, -3.0)]:
        q = euler_to_quaternion(*angles)
        np.testing.assert_allclose(quaternion_to_euler(q), angles, atol=1e-12)
        np.testing.assert_allclose(attitude_error(q, q), 0.0, atol=1e-12)
    e = attitude_error(euler_to_quaternion(0, 0, 0), euler_to_quaternion(0, 0, 0.4))
    np.testing.assert_allclose(e, (0, 0, 0.4), atol=1e-12)


@pytest.mark.parametrize("allocator", ["wca", "cca"])
def test_undisturbed_hover_stays_put(allocator):
    r = sim.run_scenario("wind", allocator, duration=5.0, wind=sim.scenarios.CALM)
    assert not r.metrics["crashed"]
    assert np.abs(r.position - r.position_ref).max() < 1e-3
    assert np.abs(r.attitude).max() < 1e-4


def test_tilt_vehicle_hovers():
    r = sim.run_scenario("tilt-pose", "proposed", duration=3.0)
    assert not r.metrics["crashed"] and r.metrics["violations"] == 0
    # It moves towards the target without leaving the rotor limits.
    assert np.all(np.diff(r.position[:, 0])[-50:] > 0)


def test_hover_thrust_equals_weight():
    """Trimmed hover: the command, what the rotors produce and their speeds all carry the
    weight m g, for any mass the rotors can lift."""
    hexa = alloc.Hexacopter.ducard_hua_2023()
    for mass in (2.0, 3.4):
        r = sim.run_scenario("wind", "cca", duration=1.0, wind=sim.scenarios.CALM, mass=mass)
        np.testing.assert_allclose(r.command[:, 0], mass * 9.81, rtol=1e-6)
        np.testing.assert_allclose(r.achieved[:, 0], mass * 9.81, rtol=1e-6)
        np.testing.assert_allclose(r.rotor_speed, math.sqrt(mass * 9.81 / (6 * hexa.mu)), rtol=1e-6)


@pytest.mark.parametrize("allocator", ["wca", "cca"])
@pytest.mark.parametrize(
    ("name", "overrides"),
    [("yaw-detuned", {}), ("failure-1-4", {"failure_time": 0.5}), ("payload-3.6", {})],
)
def test_rotor_speeds_never_leave_their_limits(name, allocator, overrides):
    hexa = alloc.Hexacopter.ducard_hua_2023()
    r = sim.run_scenario(name, allocator, duration=6.0, dt=2e-3, record_every=1, **overrides)
    assert hexa.omega_min * (1 - 1e-12) <= r.rotor_speed.min()
    assert r.rotor_speed.max() <= hexa.omega_max * (1 + 1e-12)


def test_the_controller_stabilises_the_unsaturated_vehicle():
    """A 1 s gust of 2 m/s: the position error it causes decays once it is over, without a
    saturated allocation."""
    gust = {"gust_velocity": (2.0, 1.0, 0.0), "gust_start": 0.5, "gust_duration": 1.0}
    for allocator in ("wca", "cca"):
        r = sim.run_scenario("failure-1", allocator, duration=8.0, dt=2e-3, failures=(), **gust)
        error = np.linalg.norm(r.position - r.position_ref, axis=1)
        assert r.metrics["saturated_fraction"] == 0.0 and not r.metrics["crashed"]
        assert error.max() > 0.05  # the gust did push it
        assert error[-1] < error.max() / 10
        assert np.abs(r.attitude[-50:]).max() < 0.01


def test_without_rotors_it_falls_freely_and_the_crash_is_detected():
    fall = {"failures": (1, 2, 3, 4, 5, 6), "failure_time": 0.0}
    r = sim.run_scenario(
        "wind", duration=3.0, dt=5e-3, record_every=1, drag_linear=0.0, drag_quadratic=0.0, **fall
    )
    assert r.metrics["crash_reason"] == "ground contact"
    assert 0 <= r.metrics["crash_time"] - math.sqrt(2 * 10 / 9.81) < 5e-3 + 1e-9
    # The altitude lost follows g t²/2 until then.
    np.testing.assert_allclose(r.position[:, 2] + 10, 9.81 * r.time**2 / 2, atol=1e-6)


def test_deterministic_and_pluggable():
    a = sim.run_scenario("yaw-slow", "wca", duration=2.0)
    b = sim.run_scenario(
        "yaw-slow",
        alloc.WCA(
            alloc.Hexacopter.ducard_hua_2023(),
            yaw_reserve=sim.wca_yaw_reserve(alloc.Hexacopter.ducard_hua_2023()),
        ),
        duration=2.0,
    )
    np.testing.assert_array_equal(a.position, b.position)
    with pytest.raises(alloc.InvalidParameterError, match="unknown scenario"):
        sim.run_scenario("loop-the-loop")
    with pytest.raises(alloc.InvalidParameterError):
        sim.run_scenario("wind", "magic")
    with pytest.raises(alloc.InvalidParameterError, match="dt"):
        sim.run_scenario("wind", duration=0.0)


def test_reproduce_quick(tmp_path, monkeypatch):
    from alloc.__main__ import main
    from alloc.sim import map_report

    # What the map finds is tested in test_reproduction_map.py; here, that `reproduce`
    # writes its section: two points of short flights instead of the quick map's minutes.
    monkeypatch.setitem(map_report.QUICK_MAP, "n", 2)
    monkeypatch.setitem(
        map_report.QUICK_MAP, "durations", {"wind": 0.4, "yaw-tuned": 0.4, "failure-1": 0.4}
    )
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 0
    report = (tmp_path / "report.md").read_text()
    assert "## Claims" in report and "| wind | wca |" in report and "tilt-pose" in report
    assert "## Reproduction map" in report and "## The wind claim in RotorPy" in report
    assert (tmp_path / "reproduction_map.png").stat().st_size > 1000
    for png in ("wind.png", "yaw.png", "failures.png", "tilt_pose.png", "hexagons.png"):
        assert (tmp_path / png).stat().st_size > 10_000
