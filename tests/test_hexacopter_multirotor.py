"""WCA, CCA, ClampedCCA and `reachable` take a `Multirotor.from_hexacopter` vehicle as its
Hexacopter (identical results) and refuse every other Multirotor; such a vehicle remembers
its Hexacopter through faults of effectiveness 1 and through pickling."""

import copy
import pickle
from typing import Any, Callable

import numpy as np
import pytest

import alloc

HEXA = alloc.Hexacopter(mu=1.2e-5, kappa=2.1e-7, arm=0.3, omega_min=150.0, omega_max=900.0)
MAKERS: list[Callable[[Any], Any]] = [
    lambda v: alloc.WCA(v),
    lambda v: alloc.WCA(v, yaw_reserve=0.02, mode="edge"),
    lambda v: alloc.CCA(v),
    lambda v: alloc.ClampedCCA(v, yaw_reserve=0.03),
]
FIELDS = ["omega", "omega_sq", "achieved", "weights", "saturated", "thrust_limited"]


def commands(k: int) -> np.ndarray:
    rng = np.random.default_rng(7)
    t_max = HEXA.thrust_max
    return np.column_stack(
        [
            rng.uniform(-0.1, 1.1, k) * t_max,
            rng.uniform(-0.3, 0.3, k) * t_max * HEXA.arm,
            rng.uniform(-0.3, 0.3, k) * t_max * HEXA.arm,
            rng.uniform(-1.5, 1.5, k) * HEXA.yaw_torque_max,
        ]
    )


@pytest.mark.parametrize("make", MAKERS)
def test_a_from_hexacopter_vehicle_allocates_as_its_hexacopter(make: Callable) -> None:
    veh = alloc.Multirotor.from_hexacopter(HEXA)
    assert veh.hexacopter == HEXA
    mine, theirs = make(veh), make(HEXA)
    assert mine.vehicle == HEXA and repr(mine) == repr(theirs)
    v = commands(200)
    got, want = mine.allocate_batch(v), theirs.allocate_batch(v)
    assert want.saturated.any() and not want.saturated.all()
    for field in FIELDS:
        np.testing.assert_array_equal(getattr(got, field), getattr(want, field))
    np.testing.assert_array_equal(mine.allocate(v[3]).omega, theirs.allocate(v[3]).omega)


def test_reachable_takes_it_too() -> None:
    veh = alloc.Multirotor.from_hexacopter(HEXA)
    for thrust in (5.0, 20.0, 40.0):
        got, want = alloc.reachable(veh, thrust), alloc.reachable(HEXA, thrust, None)
        np.testing.assert_array_equal(got.wca_vertices, want.wca_vertices)
        assert (got.alpha, got.beta) == (want.alpha, want.beta)


def test_a_unit_fault_keeps_the_hexacopter_a_real_one_drops_it() -> None:
    veh = alloc.Multirotor.from_hexacopter(HEXA)
    assert veh.with_effectiveness(np.ones(6)).hexacopter == HEXA
    assert veh.with_effectiveness([1, 1, 1, 1, 1, 0.99]).hexacopter is None
    assert (
        alloc.Multirotor.hex_x(arm=0.3, kf=1e-5, km=2e-7, omega_min=1, omega_max=9).hexacopter
        is None
    )


def other_multirotors() -> list[alloc.Multirotor]:
    veh = alloc.Multirotor.from_hexacopter(HEXA)
    return [
        # The same matrix and bounds, built by hand: not known to be a Table 1 layout.
        alloc.Multirotor(veh.effectiveness, veh.lower, veh.upper, squared_speeds=True),
        veh.with_effectiveness([1, 0, 1, 1, 1, 1]),
        alloc.Multirotor.quad_x(arm=0.25, kf=1e-5, km=2e-7, omega_min=100, omega_max=900),
    ]


@pytest.mark.parametrize("make", [*MAKERS, lambda v: alloc.reachable(v, 20.0)])
@pytest.mark.parametrize("veh", other_multirotors())
def test_any_other_multirotor_is_refused_naming_the_vehicle(
    make: Callable, veh: alloc.Multirotor
) -> None:
    with pytest.raises(
        alloc.InvalidParameterError,
        match=r"vehicle must be a Hexacopter or a Multirotor made by Multirotor\.from_hexacopter, "
        r"got Multirotor",
    ) as e:
        make(veh)
    assert "PseudoInverse" in str(e.value)
    with pytest.raises(alloc.InvalidParameterError, match=r"vehicle must be .*got str"):
        make("hexacopter")


@pytest.mark.parametrize(
    "again",
    [
        lambda x: pickle.loads(pickle.dumps(x)),
        lambda x: pickle.loads(pickle.dumps(x, 2)),
        copy.deepcopy,
    ],
)
def test_multirotors_round_trip_with_or_without_a_hexacopter(again: Callable) -> None:
    veh = alloc.Multirotor.from_hexacopter(HEXA)
    back = again(veh)
    assert back == veh and back.hexacopter == HEXA
    np.testing.assert_array_equal(back.effectiveness, veh.effectiveness)
    np.testing.assert_array_equal(
        alloc.WCA(back).allocate_batch(commands(20)).omega,
        alloc.WCA(HEXA).allocate_batch(commands(20)).omega,
    )
    for plain in other_multirotors():
        back = again(plain)
        assert back == plain and back.hexacopter is None
        assert back.squared_speeds == plain.squared_speeds
        np.testing.assert_array_equal(back.upper, plain.upper)
    a = alloc.PseudoInverse(veh)
    b = again(a)
    assert b.vehicle.hexacopter == HEXA
    np.testing.assert_array_equal(
        b.allocate_batch(commands(20)).u, a.allocate_batch(commands(20)).u
    )
