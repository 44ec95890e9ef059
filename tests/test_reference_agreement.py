"""The Rust core against the NumPy reference, 10^5 random commands per configuration."""

import numpy as np
import pytest

import alloc
from alloc import reference
from conftest import wild_commands

K = 100_000


def compare(fast, slow, hexa):
    scale_omega = hexa.omega_max
    np.testing.assert_allclose(fast.omega, slow["omega"], rtol=0, atol=1e-12 * scale_omega * 10)
    np.testing.assert_allclose(fast.weights, slow["weights"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        fast.achieved, slow["achieved"], rtol=1e-12, atol=1e-12 * hexa.thrust_max
    )
    for flag in ("thrust_limited", "torque_limited", "yaw_limited", "saturated"):
        assert np.array_equal(getattr(fast, flag), slow[flag]), flag


def test_reference_reach_and_tolerance(hexa, veh):
    assert reference.LIMIT_TOLERANCE == alloc.LIMIT_TOLERANCE
    np.testing.assert_allclose(reference.axis_reach(veh), hexa.axis_reach, rtol=1e-14)


@pytest.mark.parametrize("yaw_reserve", [0.0, 0.1])
@pytest.mark.parametrize("mode", ["interpolated", "edge"])
def test_wca_matches_reference(hexa, veh, mode, yaw_reserve):
    V = wild_commands(np.random.default_rng(11), K)
    fast = alloc.WCA(hexa, yaw_reserve=yaw_reserve, mode=mode).allocate_batch(V)
    slow = reference.batch(reference.wca, veh, V, yaw_reserve=yaw_reserve, mode=mode)
    compare(fast, slow, hexa)


def test_cca_matches_reference(hexa, veh):
    V = wild_commands(np.random.default_rng(12), K)
    compare(alloc.CCA(hexa).allocate_batch(V), reference.batch(reference.cca, veh, V), hexa)
