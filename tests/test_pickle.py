"""Vehicles, allocators and results pickle, copy and deepcopy; vehicles and rotors compare
equal and hash; an unpickled allocator allocates exactly as the original, so
`multiprocessing` and `concurrent.futures` work."""

import copy
import math
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import alloc

HEXA = alloc.Hexacopter.ducard_hua_2023()
VEH = alloc.TiltRotorVehicle.nery_bezerra_santos()
V = np.array([[45.0, 4.0, 1.0, 0.65], [30.0, 0.1, -0.2, 0.0], [80.0, 9.0, 9.0, 1.0]])
U = np.array(
    [[0.0, 0.0, 4.905, 0.0, 0.0, 0.0], [0.5, -0.3, 6.0, 0.05, 0.0, 0.01], [0, 0, 60, 1, 1, 1]]
)

ROTOR_LIMITS = {
    "kf": 2.5e-5,
    "kt": 5e-7,
    "omega_min": 100.0,
    "omega_max": 500.0,
    "tilt_max": math.pi / 3,
    "spin": -1,
}
ROTOR = alloc.Rotor([0.25, 0.0, 0.0], **ROTOR_LIMITS)

ALLOCATORS = [
    lambda: alloc.WCA(HEXA, yaw_reserve=0.05, mode="edge"),
    lambda: alloc.CCA(HEXA),
    lambda: alloc.ClampedCCA(HEXA, yaw_reserve=0.05),
    lambda: alloc.TiltAllocator(
        VEH,
        "polytope",
        6,
        smoothing=0.5,
        rotor_weights=[1, 2, 1, 2, 1, 2],
        max_iter=50,
        time_limit=1.0,
        shortcut=False,
        refinement=True,
        active_set=False,
    ),
    lambda: alloc.TiltRelaxed(VEH, wrench_weights=[1, 1, 1, 5, 5, 5]),
    lambda: alloc.TiltPseudoInverse(VEH),
]

ROUND_TRIPS = [
    lambda x: pickle.loads(pickle.dumps(x)),
    lambda x: pickle.loads(pickle.dumps(x, protocol=2)),
    copy.copy,
    copy.deepcopy,
]


def commands_for(allocator):
    return (
        U
        if isinstance(allocator, (alloc.TiltAllocator, alloc.TiltRelaxed, alloc.TiltPseudoInverse))
        else V
    )


def same_results(a, b):
    for x in ("omega", "achieved"):
        np.testing.assert_array_equal(getattr(a, x), getattr(b, x))


@pytest.mark.parametrize("trip", ROUND_TRIPS)
def test_values_round_trip_equal_and_hash(trip):
    for value in (HEXA, ROTOR):
        again = trip(value)
        assert again == value and hash(again) == hash(value) and repr(again) == repr(value)
    veh = trip(VEH)
    assert veh == VEH
    np.testing.assert_array_equal(veh.effectiveness_matrix, VEH.effectiveness_matrix)
    assert len({HEXA, trip(HEXA)}) == 1


def test_equal_values_hash_equally():
    zero = alloc.Rotor([0.25, 0.0, -0.0], **ROTOR_LIMITS)  # -0.0 == 0.0
    assert zero == ROTOR and hash(zero) == hash(ROTOR)
    other = alloc.Hexacopter(
        mu=HEXA.mu, kappa=HEXA.kappa, arm=0.3, omega_min=HEXA.omega_min, omega_max=HEXA.omega_max
    )
    assert other != HEXA


@pytest.mark.parametrize("make", ALLOCATORS)
@pytest.mark.parametrize("trip", ROUND_TRIPS)
def test_allocators_round_trip_as_their_configuration(make, trip):
    original = make()
    again = trip(original)
    assert type(again) is type(original) and repr(again) == repr(original)
    fresh = make()
    for v in commands_for(original):
        same_results(again.allocate(v), fresh.allocate(v))


@pytest.mark.parametrize("make", ALLOCATORS)
@pytest.mark.parametrize("trip", ROUND_TRIPS)
def test_results_round_trip(make, trip):
    allocator = make()
    commands = commands_for(allocator)
    one = allocator.allocate(commands[0])
    again = trip(one)
    assert repr(again) == repr(one)
    for name in dir(one):
        if not name.startswith("_"):
            np.testing.assert_array_equal(getattr(again, name), getattr(one, name))
    batch = allocator.allocate_batch(commands)
    again = trip(batch)
    assert len(again) == len(batch)
    for name in dir(batch):
        if not name.startswith("_"):
            np.testing.assert_array_equal(getattr(again, name), getattr(batch, name))


def _allocate_rows(allocator, rows):
    return [allocator.allocate(r).omega for r in rows]


def test_allocators_cross_process_boundaries():
    with ProcessPoolExecutor(max_workers=2) as pool:
        for make in ALLOCATORS:
            allocator = make()
            rows = commands_for(allocator)
            remote = pool.submit(_allocate_rows, allocator, rows).result(timeout=120)
            for got, expected in zip(remote, _allocate_rows(make(), rows)):
                np.testing.assert_array_equal(got, expected)


def test_protocol_5_with_out_of_band_buffers():
    """Arrays pickled out of band come back read-only; the result still unpickles, and is
    refused only if then passed as out= (which needs writeable arrays)."""
    wca = alloc.WCA(HEXA, yaw_reserve=0.05)
    batch = wca.allocate_batch(V, fields=("omega", "saturated"))
    buffers = []
    data = pickle.dumps(batch, protocol=5, buffer_callback=buffers.append)
    assert buffers, "NumPy arrays pickle out of band under protocol 5"
    again = pickle.loads(data, buffers=[bytes(b.raw()) for b in buffers])  # read-only copies
    np.testing.assert_array_equal(again.omega, batch.omega)
    assert again.weights is None
    with pytest.raises(alloc.InvalidInputError, match="read-only"):
        wca.allocate_batch(V, out=again)
