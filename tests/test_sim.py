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


def test_short_wind_both_hold_altitude():
    """In our wind CCA saturates little, so both hold altitude alike (the paper's 100× is
    not reproduced; see the report). Asserted: neither crashes, both within 5 cm."""
    results = {a: sim.run_scenario("wind", a, duration=8.0) for a in ("wca", "cca")}
    for r in results.values():
        assert not r.metrics["crashed"]
        assert r.metrics["altitude_rmse"] < 0.05
    wca, cca = (results[a].metrics["altitude_rmse"] for a in ("wca", "cca"))
    assert wca == pytest.approx(cca, rel=0.2)


def test_short_yaw_steps_wca_keeps_altitude():
    results = {a: sim.run_scenario("yaw-tuned", a, duration=8.0) for a in ("wca", "cca")}
    wca, cca = (results[a].metrics for a in ("wca", "cca"))
    assert wca["altitude_rmse"] < 0.01 < cca["altitude_rmse"]
    assert wca["altitude_rmse"] * 100 < cca["altitude_rmse"]
    assert wca["yaw_rmse"] > cca["yaw_rmse"]  # the price of the small yaw reserve


def test_short_failure_1_4():
    """Motors 1 and 4 (opposite) fail at 5 s: both allocators survive in our simulation
    (the paper reports a CCA crash)."""
    for a in ("wca", "cca"):
        r = sim.run_scenario("failure-1-4", a, duration=10.0)
        assert not r.metrics["crashed"], a
        assert r.metrics["altitude_rmse"] < 1.0


def test_failure_1_3_crashes_both():
    for a in ("wca", "cca"):
        assert sim.run_scenario("failure-1-3", a, duration=10.0).metrics["crashed"]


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


def test_reproduce_quick(tmp_path):
    from alloc.__main__ import main

    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 0
    report = (tmp_path / "report.md").read_text()
    assert "## Claims" in report and "| wind | wca |" in report and "tilt-pose" in report
    for png in ("wind.png", "yaw.png", "failures.png", "tilt_pose.png", "hexagons.png"):
        assert (tmp_path / png).stat().st_size > 10_000
