"""Bad input raises typed errors naming the problem; valid objects are left intact."""

import math

import numpy as np
import pytest

import alloc

GOOD = {"mu": 1e-5, "kappa": 1e-7, "arm": 0.25, "omega_min": 100.0, "omega_max": 800.0}


def test_hierarchy():
    assert issubclass(alloc.AllocError, ValueError)
    for cls in (alloc.InvalidParameterError, alloc.InvalidInputError, alloc.NonFiniteInputError):
        assert issubclass(cls, alloc.AllocError)
    assert issubclass(alloc.NonFiniteInputError, alloc.InvalidInputError)


@pytest.mark.parametrize("name", sorted(GOOD))
@pytest.mark.parametrize("value", [math.nan, math.inf, -1.0, 0.0, "fast"])
def test_invalid_vehicle_parameters(name, value):
    with pytest.raises(alloc.InvalidParameterError, match=name):
        alloc.Hexacopter(**{**GOOD, name: value})


def test_speed_order():
    with pytest.raises(alloc.InvalidParameterError, match="omega_max"):
        alloc.Hexacopter(**{**GOOD, "omega_min": 900.0})


def test_allocator_parameters(hexa):
    with pytest.raises(alloc.InvalidParameterError, match="mode"):
        alloc.WCA(hexa, mode="fancy")
    with pytest.raises(alloc.InvalidParameterError, match="mode"):
        alloc.WCA(hexa, mode=3)
    with pytest.raises(alloc.InvalidParameterError, match="yaw_reserve"):
        alloc.WCA(hexa, yaw_reserve=-0.1)
    with pytest.raises(alloc.InvalidParameterError, match="yaw_reserve"):
        alloc.WCA(hexa, yaw_reserve=math.nan)
    with pytest.raises(alloc.InvalidParameterError, match="no thrust range"):
        alloc.WCA(hexa, yaw_reserve=hexa.yaw_torque_max)
    with pytest.raises(alloc.InvalidParameterError, match="thrust"):
        alloc.reachable(hexa, "heavy")
    with pytest.raises(alloc.NonFiniteInputError):
        alloc.reachable(hexa, math.nan)


@pytest.mark.parametrize("make", [lambda h: alloc.WCA(h), lambda h: alloc.CCA(h)])
def test_bad_commands(hexa, make):
    allocator = make(hexa)
    for v in ([30, math.nan, 0, 0], np.array([30, 0, 0, math.inf])):
        with pytest.raises(alloc.NonFiniteInputError, match="component"):
            allocator.allocate(v)
    for v in ([30, 0, 0], np.zeros(5), np.zeros((2, 4)), 3.0):
        with pytest.raises(alloc.InvalidInputError, match=r"shape \(4,\)"):
            allocator.allocate(v)
    with pytest.raises(alloc.InvalidInputError, match="real numbers"):
        allocator.allocate(["a", "b", "c", "d"])
    V = np.zeros((5, 4))
    V[3, 2] = math.nan
    with pytest.raises(alloc.NonFiniteInputError, match="row 3, component 2"):
        allocator.allocate_batch(V)
    for V in (np.zeros((5, 3)), np.zeros(4), np.zeros((2, 4, 1))):
        with pytest.raises(alloc.InvalidInputError, match=r"shape \(k, 4\)"):
            allocator.allocate_batch(V)
    with pytest.raises(alloc.InvalidInputError, match="real numbers"):
        allocator.allocate_batch([["a"] * 4])


@pytest.mark.parametrize("make", [lambda h: alloc.WCA(h), lambda h: alloc.CCA(h)])
def test_hexa_allocators_are_immutable(hexa, make):
    """They hold no state a failed call could corrupt: nothing can be assigned."""
    allocator = make(hexa)
    with pytest.raises(AttributeError):
        allocator.vehicle = alloc.Hexacopter(**GOOD)
    with pytest.raises(AttributeError):
        hexa.mu = 1.0
