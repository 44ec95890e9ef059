"""The vectoring-rotor vehicle model: Γ, layouts, rank and parameter checks."""

import math

import numpy as np
import pytest

import alloc

PAPER = {"kf": 2.5e-5, "kt": 5e-7, "omega_min": 100.0, "omega_max": 500.0, "tilt_max": math.pi / 3}


def rotor_frame(psi):
    """Conventions: x_r towards the centre, z_r = z_b, y_r = z_r × x_r."""
    x = -np.array([math.cos(psi), math.sin(psi), 0.0])
    z = np.array([0.0, 0.0, 1.0])
    return np.array([x, np.cross(z, x), z])


def test_gamma_against_the_definition():
    n, arm = 6, 0.25
    veh = alloc.TiltRotorVehicle.regular(n=n, arm=arm, **PAPER)
    gamma = veh.effectiveness_matrix
    assert gamma.shape == (6, 2 * n)
    k = PAPER["kt"] / PAPER["kf"]
    rng = np.random.default_rng(0)
    for i in range(n):
        psi = 2 * math.pi * i / n
        p = arm * np.array([math.cos(psi), math.sin(psi), 0.0])
        frame = rotor_frame(psi)
        spin = (-1) ** i  # (−1)^(i+1) with 1-based i
        for tilt in (0.0, 0.5, -1.0):
            f = rng.uniform(1, 5)
            force = f * frame.T @ np.array([0.0, -math.sin(tilt), math.cos(tilt)])
            torque = np.cross(p, force) + spin * k * force
            x = np.zeros(2 * n)
            x[2 * i : 2 * i + 2] = f * np.array([-math.sin(tilt), math.cos(tilt)])
            np.testing.assert_allclose(gamma @ x, np.concatenate([force, torque]), atol=1e-14)


def test_regular_equals_the_same_rotors_listed():
    regular = alloc.TiltRotorVehicle.regular(n=6, arm=0.25, **PAPER)
    rotors = [
        alloc.Rotor(
            [0.25 * math.cos(2 * math.pi * i / 6), 0.25 * math.sin(2 * math.pi * i / 6), 0.0],
            spin=(-1) ** i,
            orientation=rotor_frame(2 * math.pi * i / 6),
            **PAPER,
        )
        for i in range(6)
    ]
    listed = alloc.TiltRotorVehicle(rotors)
    np.testing.assert_allclose(
        listed.effectiveness_matrix, regular.effectiveness_matrix, atol=1e-15
    )
    paper = alloc.TiltRotorVehicle.nery_bezerra_santos()
    np.testing.assert_array_equal(paper.effectiveness_matrix, regular.effectiveness_matrix)
    assert len(paper) == paper.n == 6 and paper.rotors[0].tilt_max == pytest.approx(math.pi / 3)


def test_rank_deficient_layouts_are_rejected():
    with pytest.raises(alloc.InvalidParameterError, match="rank"):
        alloc.TiltRotorVehicle.regular(n=2, arm=0.25, **PAPER)
    # Every rotor tilting about the same axis cannot produce the full wrench.
    parallel = [
        alloc.Rotor([0.1 * i, 0.0, 0.0], spin=1, orientation=np.eye(3), **PAPER) for i in range(4)
    ]
    with pytest.raises(alloc.InvalidParameterError, match="rank"):
        alloc.TiltRotorVehicle(parallel)


@pytest.mark.parametrize(
    "change",
    [
        {"kf": -1.0},
        {"kf": math.nan},
        {"kt": -1e-7},
        {"omega_min": 600.0},
        {"omega_max": math.inf},
        {"tilt_max": 2.0},
        {"tilt_max": "wide"},
    ],
)
def test_invalid_rotor_parameters(change):
    with pytest.raises(alloc.InvalidParameterError):
        alloc.TiltRotorVehicle.regular(n=6, arm=0.25, **{**PAPER, **change})


def test_invalid_rotor_descriptions():
    with pytest.raises(alloc.InvalidParameterError, match="orientation"):
        alloc.TiltRotorVehicle(
            [alloc.Rotor([1, 0, 0], spin=1, orientation=2 * np.eye(3), **PAPER)] * 6
        )
    with pytest.raises(alloc.InvalidParameterError, match="spin"):
        alloc.TiltRotorVehicle([alloc.Rotor([1, 0, 0], spin=0.5, **PAPER)] * 6)
    with pytest.raises(alloc.InvalidParameterError, match="z axis"):
        alloc.Rotor([0, 0, 1], spin=1, **PAPER)
    with pytest.raises(alloc.InvalidParameterError, match="position"):
        alloc.Rotor([0, 1], spin=1, **PAPER)
    with pytest.raises(alloc.InvalidParameterError, match="rotors = 1: must be from 2"):
        alloc.TiltRotorVehicle([alloc.Rotor([1, 0, 0], spin=1, **PAPER)])
