"""The public Python API: inputs accepted, batch vs single calls, attributes."""

import numpy as np
import pytest

import alloc
from conftest import wild_commands


@pytest.mark.parametrize("make", [lambda h: alloc.WCA(h, yaw_reserve=0.05), lambda h: alloc.CCA(h)])
def test_batch_equals_single_calls(hexa, make):
    allocator = make(hexa)
    V = wild_commands(np.random.default_rng(2), 500)
    b = allocator.allocate_batch(V)
    assert len(b) == 500
    assert b.omega.shape == b.omega_sq.shape == (500, 6)
    assert (
        b.achieved.shape == (500, 4) and b.weights.shape == (500, 3) and b.saturated.shape == (500,)
    )
    assert b.saturated.dtype == np.bool_
    for i in range(0, 500, 7):
        r = allocator.allocate(V[i])
        for name in ("omega", "omega_sq", "achieved", "weights"):
            np.testing.assert_array_equal(getattr(b, name)[i], getattr(r, name))
        assert b.saturated[i] == r.saturated


def test_inputs_of_any_kind(hexa):
    wca = alloc.WCA(hexa)
    expected = wca.allocate(np.array([30.0, 1.0, -1.0, 0.0])).omega
    for v in (
        [30, 1, -1, 0],
        (30.0, 1.0, -1.0, 0.0),
        np.array([30, 1, -1, 0], dtype=np.float32),
        np.array([30, 1, -1, 0]),
        np.array([[30.0, 9], [1, 9], [-1, 9], [0, 9]])[:, 0],
    ):
        np.testing.assert_array_equal(wca.allocate(v).omega, expected)
    V = np.tile([30.0, 1.0, -1.0, 0.0], (6, 1))
    for batch in (
        V.tolist(),
        V.astype(np.float32),
        np.asfortranarray(V),
        np.repeat(V, 2, axis=1)[:, ::2],
    ):
        np.testing.assert_array_equal(wca.allocate_batch(batch).omega, np.tile(expected, (6, 1)))
    assert len(wca.allocate_batch(np.zeros((0, 4)))) == 0


def test_attributes(hexa):
    wca = alloc.WCA(hexa, yaw_reserve=0.05, mode="edge")
    assert wca.mode == "edge" and wca.yaw_reserve == 0.05 and wca.vehicle == hexa
    assert alloc.WCA(hexa).mode == "interpolated"
    t_n = hexa.mu / hexa.kappa * 0.05
    assert wca.thrust_min == pytest.approx(hexa.thrust_min + t_n)
    assert wca.thrust_max == pytest.approx(hexa.thrust_max - t_n)
    assert (
        "Hexacopter(mu=" in repr(hexa) and "WCA(" in repr(wca) and "CCA(" in repr(alloc.CCA(hexa))
    )
    h2 = alloc.Hexacopter(
        mu=hexa.mu,
        kappa=hexa.kappa,
        arm=hexa.arm,
        omega_min=hexa.omega_min,
        omega_max=hexa.omega_max,
    )
    assert h2 == hexa
    r = alloc.reachable(hexa, 30.0)
    assert r.wca_vertices.shape == r.cca_vertices.shape == (6, 2)
    assert r.wca_l_max > r.cca_l_max > 0 and r.thrust == 30.0


def test_large_batches_split_over_threads_give_the_same_rows(hexa):
    wca = alloc.WCA(hexa, yaw_reserve=0.05)
    V = wild_commands(np.random.default_rng(21), 50_000)  # above the parallel threshold (16384)
    b = wca.allocate_batch(V)
    parts = [wca.allocate_batch(V[i : i + 10_000]) for i in range(0, 50_000, 10_000)]
    for name in ("omega", "omega_sq", "achieved", "weights", "saturated"):
        joined = np.concatenate([getattr(p, name) for p in parts])
        np.testing.assert_array_equal(getattr(b, name), joined)
    V[45_000, 1] = np.nan
    with pytest.raises(alloc.NonFiniteInputError, match="row 45000, component 1"):
        wca.allocate_batch(V)


def test_batch_into_a_previous_result(hexa):
    wca = alloc.WCA(hexa, yaw_reserve=0.05)
    rng = np.random.default_rng(4)
    first = wild_commands(rng, 300)
    second = wild_commands(rng, 300)
    out = wca.allocate_batch(first)
    again = wca.allocate_batch(second, out=out)
    assert again is out
    fresh = wca.allocate_batch(second)
    for name in ("omega", "omega_sq", "achieved", "weights", "saturated"):
        np.testing.assert_array_equal(getattr(out, name), getattr(fresh, name))
    with pytest.raises(alloc.InvalidInputError, match="300 rows"):
        wca.allocate_batch(second[:10], out=out)
    with pytest.raises(alloc.InvalidInputError, match="BatchAllocation"):
        wca.allocate_batch(second, out=np.zeros((300, 6)))
    with pytest.raises(alloc.InvalidInputError, match="share memory"):
        wca.allocate_batch(out.achieved, out=out)
