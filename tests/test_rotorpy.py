"""`alloc` allocators flown inside RotorPy (the optional extra `rotorpy`)."""

import numpy as np
import pytest

import alloc

pytest.importorskip(
    "rotorpy", reason="RotorPy is not installed (pip install --no-deps rotorpy==3.0.0)"
)
from alloc.sim import rotorpy as rp

HEXA = alloc.Hexacopter.ducard_hua_2023()


def test_geometry_round_trips_through_rotorpy_parameters():
    params = rp.hexacopter_params(HEXA.allocation_matrix, HEXA.omega_min, HEXA.omega_max)
    rebuilt = rp.multirotor_from_params(params).effectiveness
    np.testing.assert_allclose(rebuilt, HEXA.allocation_matrix, rtol=1e-12, atol=1e-20)
    # Rotor 1 on the nose, rotor 2 60° to starboard (FLU: y < 0), spins alternating.
    pos = np.array(list(params["rotor_pos"].values()))
    np.testing.assert_allclose(pos[0], [HEXA.arm, 0, 0], atol=1e-15)
    assert pos[1, 0] > 0 and pos[1, 1] < 0
    assert list(params["rotor_directions"]) == [1, -1, 1, -1, 1, -1]


@pytest.mark.parametrize("make", [alloc.CCA, lambda h: alloc.WCA(h, yaw_reserve=0.05)])
def test_hexacopter_hovers_in_rotorpy_within_bounds(make):
    params = rp.hexacopter_params(HEXA.allocation_matrix, HEXA.omega_min, HEXA.omega_max)
    r = rp.fly(make(HEXA), params, duration=1.5, dt=0.01)
    assert not r.metrics["crashed"]
    w = r.rotor_speed
    assert (w >= HEXA.omega_min - 1e-9).all() and (w <= HEXA.omega_max + 1e-9).all()
    # Started at the hover speed on the target, in calm air it stays put.
    assert np.abs(r.position - r.position_ref).max() < 1e-3


def test_pseudo_inverse_reproduces_rotorpys_mixer_on_its_quadrotor():
    """Where nothing saturates, `fly`'s mapping (FLU -> FRD, then `PseudoInverse`) gives
    the rotor speeds RotorPy's own mixer (the inverse of its square matrix) gives."""
    params = rp.HUMMINGBIRD
    mix = rp.rotorpy_mixer(params)
    allocator = alloc.PseudoInverse(rp.multirotor_from_params(params))
    rng = np.random.default_rng(5)
    hover = params["mass"] * 9.81
    checked = 0
    for _ in range(200):
        thrust = rng.uniform(0.5, 3.0) * hover
        moment = rng.uniform(-1, 1, 3) * [0.05, 0.05, 0.01]
        theirs = mix(thrust, moment)
        if not (theirs > 0).all() or (theirs >= params["rotor_speed_max"]).any():
            continue  # saturated: RotorPy clips later, we clip here
        r = allocator.allocate(rp.FLU_TO_FRD * np.array([thrust, *moment]))
        assert not r.saturated
        np.testing.assert_allclose(r.omega, theirs, rtol=1e-9)
        checked += 1
    assert checked > 100


@pytest.mark.parametrize("name", ["PseudoInverse", "SequentialDesaturation"])
def test_quadrotor_hovers_in_wind_within_bounds(name):
    params = rp.HUMMINGBIRD
    allocator = getattr(alloc, name)(rp.multirotor_from_params(params))
    r = rp.fly(allocator, params, duration=1.0, dt=0.01, wind=rp.paper_wind(0.3))
    assert not r.metrics["crashed"]
    w = r.rotor_speed
    assert (w >= params["rotor_speed_min"]).all() and (w <= params["rotor_speed_max"]).all()
    assert np.abs(r.position - r.position_ref).max() < 0.5


def test_wind_check_report_reads_the_wind_predicate():
    from alloc.sim import claims, rotorpy_check

    params = rp.hexacopter_params(HEXA.allocation_matrix, HEXA.omega_min, HEXA.omega_max)
    runs = {
        name: rp.fly(rotorpy_check.hexa_allocator(name, HEXA), params, duration=0.3, dt=0.01)
        for name in rotorpy_check.HEXA_ALLOCATORS
    }
    text = rotorpy_check.markdown({"hexacopter": runs, "quadrotor": {}}, {"cca": 2.0, "wca": 1.0})
    verdict = claims.wind({("wind", a): r for a, r in runs.items()}, "wca")
    assert ("does not hold" in text) == (not verdict.holds)
    assert "CCA/WCA = 2" in text  # ours, from the altitude RMSEs given
    assert text.count("| hexacopter |") == 3
