"""`python -m alloc compare --quick`: the files and tables it writes, and what follows from
the methods' definitions (not the numbers of one run)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import alloc
from alloc import compare_flights, sim
from alloc.__main__ import main

STATS = {
    "exact_fraction",
    "thrust_error_mean",
    "thrust_error_max",
    "torque_magnitude_error_mean",
    "torque_magnitude_error_max",
    "direction_error_deg_mean",
    "direction_error_deg_max",
    "yaw_error_mean",
    "yaw_error_max",
    "worst_direction_command",
    "worst_thrust_command",
    "time_us_median",
    "time_us_p99",
    "time_us_max",
}


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("compare")
    assert main(["compare", "--quick", "--out", str(out)]) == 0
    return json.loads((out / "compare.json").read_text()), out


def test_files_and_table_structure(report: tuple[dict, Path]) -> None:
    data, out = report
    assert (out / "compare.md").read_text().count("| method |") == 2
    assert set(data["vehicles"]) == {"hexacopter (Table 1)", "quadrotor x"}
    for name, vehicle in data["vehicles"].items():
        slug = name.split(" ")[0]
        assert (out / f"attainable_{slug}.png").stat().st_size > 0
        assert {"PseudoInverse", "WLS", "Prioritized"} <= set(vehicle["methods"])
        for stats in vehicle["methods"].values():
            assert STATS <= set(stats)
            assert 0.0 <= stats["exact_fraction"] <= 1.0
            assert 0.0 < stats["time_us_median"] <= stats["time_us_max"]
        for level in vehicle["attainable"]:
            assert set(level["radii"]) == set(vehicle["methods"])
    hexa = data["vehicles"]["hexacopter (Table 1)"]
    assert {"WCA", "WCA (no yaw reserve)", "CCA"} <= set(hexa["methods"])
    # Rows that are not in this build are named, never silently dropped.
    every = set(hexa["methods"]) | set(hexa["skipped"])
    assert "CCA behind WCA's thrust clamp and yaw limit" in every
    assert "PriorityMixer" in every


def test_what_follows_from_the_definitions(report: tuple[dict, Path]) -> None:
    data, _ = report
    for vehicle in data["vehicles"].values():
        methods = vehicle["methods"]
        best = methods["Prioritized"]
        for name, stats in methods.items():
            # Prioritized produces every producible command: no method produces more.
            assert best["exact_fraction"] >= stats["exact_fraction"], name
            # Its thrust is the least |T − T̂| there is.
            assert best["thrust_error_max"] <= stats["thrust_error_max"] + 1e-6, name
        # It never turns the roll/pitch torque.
        assert best["direction_error_deg_max"] <= 1e-3
        for level in vehicle["attainable"]:
            limit = np.array(level["physical_radii"])
            for name, radius in level["radii"].items():
                # Nobody produces more than the vehicle physically can.
                assert np.all(np.array(radius) <= limit * (1 + 1e-6) + 1e-9), name
            # Prioritized reaches the whole physical set (bisection to 2^-12 of 1.02 r).
            assert level["area_fraction"]["Prioritized"] >= 0.995
            assert level["area_fraction"]["PseudoInverse"] <= 1.0 + 1e-6
    hexa = data["vehicles"]["hexacopter (Table 1)"]
    for level in hexa["attainable"]:
        if level["yaw_fraction"] == 0.0:
            # WCA at N̂ = 0 reaches the full attainable set (Ducard & Hua's claim).
            assert level["area_fraction"]["WCA (no yaw reserve)"] >= 0.995
            # CCA does not away from half thrust: clipping loses torque inside the set.
            if abs(level["thrust_fraction"] - 0.5) > 0.1:
                assert level["area_fraction"]["CCA"] < 0.9


def test_every_method_flies_every_scenario(report: tuple[dict, Path]) -> None:
    data, out = report
    hexa = data["vehicles"]["hexacopter (Table 1)"]
    flights = hexa["flights"]
    assert tuple(flights) == compare_flights.SCENARIOS
    assert "quadrotor x" not in data["vehicles"] or "flights" not in data["vehicles"]["quadrotor x"]
    vehicle = alloc.Hexacopter.ducard_hua_2023()
    for scenario, rows in flights.items():
        assert set(rows) == set(hexa["methods"]), scenario
        for name, f in rows.items():
            # The simulator's contract: every commanded speed within the limits, and the
            # rotors' first-order lag keeps the state between them.
            assert f["rotor_speed_min"] >= vehicle.omega_min * (1 - 1e-9), (scenario, name)
            assert f["rotor_speed_max"] <= vehicle.omega_max * (1 + 1e-9), (scenario, name)
            assert f["crashed"] == (f["crash_time"] is not None), (scenario, name)
            assert 0.0 <= f["saturated_fraction"] <= 1.0
            assert f["altitude_rmse"] >= 0.0 and f["yaw_rmse"] >= 0.0
    text = (out / "compare.md").read_text()
    assert "| method \\ scenario | " + " | ".join(compare_flights.SCENARIOS) + " |" in text


def test_equal_laws_fly_identically() -> None:
    # On `from_hexacopter`, PseudoInverse is CCA by definition (A⁺ v, then clipping).
    hexa = alloc.Hexacopter.ducard_hua_2023()
    veh = alloc.Multirotor.from_hexacopter(hexa)
    quick = {**compare_flights.QUICK_OVERRIDES, "duration": 3.0}
    cca = sim.run_scenario("failure-1-4", allocator=alloc.CCA(hexa), failure_time=1.0, **quick)
    pinv = sim.run_scenario(
        "failure-1-4", allocator=alloc.PseudoInverse(veh), failure_time=1.0, **quick
    )
    assert cca.time.shape == pinv.time.shape
    np.testing.assert_allclose(pinv.rotor_speed, cca.rotor_speed, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(pinv.position, cca.position, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(pinv.achieved, cca.achieved, rtol=1e-9, atol=1e-9)
