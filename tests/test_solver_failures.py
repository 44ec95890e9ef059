"""Every solver failure status, forced: the previous command is kept (it respects every
bound), the cost is the program's objective there (never NaN), and the next call works."""

import math

import numpy as np
import pytest

import alloc

VEH = alloc.TiltRotorVehicle.nery_bezerra_santos()
HOVER = np.array([0.0, 0.0, 4.905, 0.0, 0.0, 0.0])
HARD = np.array([0.8, -0.6, 7.0, 0.08, -0.05, 0.02])  # producible, needs a full solve
SATURATING = np.array([0.0, 0.0, 60.0, 1.0, 1.0, 1.0])


@pytest.mark.parametrize("cls", [alloc.TiltAllocator, alloc.TiltRelaxed])
@pytest.mark.parametrize(
    ("limits", "status"),
    [({"max_iter": 1}, "max_iterations"), ({"time_limit": 1e-12}, "max_time")],
)
@pytest.mark.parametrize("command", [HARD, SATURATING])
def test_a_failed_solve_keeps_the_previous_command(cls, limits, status, command):
    good = cls(VEH, shortcut=False)
    assert good.allocate(HOVER).status == "solved"
    # Clarabel alone: its limits do not bind the active set (the cone's cuts included).
    limited = cls(VEH, shortcut=False, active_set=False, **limits)
    # Whatever its own first call gave (a failure keeps the upright start) is the previous
    # command the failed second call must return.
    limited_first = limited.allocate(HOVER)
    r = limited.allocate(command)
    assert r.status == status
    np.testing.assert_array_equal(r.thrust, limited_first.thrust)
    np.testing.assert_array_equal(r.omega, limited_first.omega)
    assert math.isfinite(r.cost)
    assert np.all((r.omega >= 100.0) & (r.omega <= 500.0))
    assert np.all(np.abs(r.tilt) <= math.pi / 3)
    # Usable afterwards, with its state intact.
    again = limited.allocate(command)
    assert again.status == status
    np.testing.assert_array_equal(again.thrust, limited_first.thrust)
    assert good.allocate(command).status in ("solved", "saturated")


def test_cost_is_the_objective_of_the_program_that_ran():
    """Problem 2's objective is Σ w_i|f_i|² (no smoothing): the cost of a solved command
    equals it at the returned thrusts, for the program and for the shortcut alike."""
    for shortcut in (True, False):
        r = alloc.TiltAllocator(VEH, shortcut=shortcut).allocate(HARD)
        assert r.status == "solved"
        assert r.cost == pytest.approx(float(np.sum(r.thrust**2)), rel=1e-6)
