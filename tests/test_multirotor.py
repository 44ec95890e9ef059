"""General multirotors from Python: vehicles, the generic allocator interface of every
method, per-call bounds, faults and rank loss, batches, pickling and bad input."""

import pickle
from typing import Any, Callable

import numpy as np
import pytest

import alloc

LIMITS = {"arm": 0.25, "kf": 1e-5, "km": 2e-7, "omega_min": 100.0, "omega_max": 900.0}
PRESETS = ["quad_x", "quad_plus", "hex_x", "hex_plus", "octo_x", "coaxial_x8"]
Maker = Callable[[alloc.Multirotor], Any]
METHODS: list[Maker] = [
    lambda v: alloc.PseudoInverse(v),
    lambda v: alloc.SequentialDesaturation(v),
    lambda v: alloc.SequentialDesaturation(v, "roll-pitch"),
    lambda v: alloc.SequentialDesaturation(v, airmode="roll-pitch-yaw"),
    lambda v: alloc.PriorityMixer(v),
    lambda v: alloc.PriorityMixer(v, yaw_headroom=0.0, throttle_avg_max=0.7),
]


def preset(name: str, **changes: float) -> alloc.Multirotor:
    return getattr(alloc.Multirotor, name)(**{**LIMITS, **changes})


def reach(veh: alloc.Multirotor) -> np.ndarray:
    return np.abs(veh.effectiveness) @ np.maximum(np.abs(veh.lower), np.abs(veh.upper))


def commands(veh: alloc.Multirotor, rng: np.random.Generator, k: int) -> np.ndarray:
    r = reach(veh)
    return np.column_stack(
        [
            rng.uniform(-0.1, 1.1, k) * r[0],
            rng.uniform(-0.5, 0.5, k) * r[1],
            rng.uniform(-0.5, 0.5, k) * r[2],
            rng.uniform(-0.5, 0.5, k) * r[3],
        ]
    )


def test_from_rotors_builds_the_columns_of_the_conventions() -> None:
    positions = np.array([[0.2, 0.1, 0.0], [-0.2, -0.1, 0.05], [0.1, -0.3, 0], [-0.1, 0.3, 0]])
    spins = [1, 1, -1, -1]
    veh = alloc.Multirotor.from_rotors(positions, spins, 1e-5, 2e-7, 50.0, 800.0)
    a = veh.effectiveness
    np.testing.assert_array_equal(a[0], 1e-5)
    np.testing.assert_allclose(a[1], -1e-5 * positions[:, 1], rtol=1e-15)
    np.testing.assert_allclose(a[2], 1e-5 * positions[:, 0], rtol=1e-15)
    np.testing.assert_array_equal(a[3], 2e-7 * np.array(spins))
    np.testing.assert_array_equal(veh.lower, 50.0**2)
    np.testing.assert_array_equal(veh.upper, 800.0**2)
    assert veh.squared_speeds


def test_quad_x_preset_is_px4_numbering() -> None:
    a = preset("quad_x").effectiveness
    h = 0.25 / np.sqrt(2)
    # PX4 4x: 1 front right CCW, 2 rear left CCW, 3 front left CW, 4 rear right CW.
    x = np.array([h, -h, h, -h])
    y = np.array([h, -h, -h, h])
    np.testing.assert_allclose(a[1], -1e-5 * y, rtol=1e-15)
    np.testing.assert_allclose(a[2], 1e-5 * x, rtol=1e-15)
    np.testing.assert_array_equal(np.sign(a[3]), [1, 1, -1, -1])


def test_from_hexacopter_is_the_hexacopters_matrix() -> None:
    hexa = alloc.Hexacopter.ducard_hua_2023()
    veh = alloc.Multirotor.from_hexacopter(hexa)
    np.testing.assert_array_equal(veh.effectiveness, hexa.allocation_matrix)
    np.testing.assert_array_equal(veh.lower, hexa.omega_min**2)
    np.testing.assert_array_equal(veh.upper, hexa.omega_max**2)
    # CCA is the pseudo-inverse allocator on it.
    v = np.array([[30.0, 0.3, -0.2, 0.05], [60.0, 3.0, 1.0, 0.3], [5.0, -1.0, 0.0, -0.4]])
    np.testing.assert_allclose(
        alloc.PseudoInverse(veh).allocate_batch(v).u,
        alloc.CCA(hexa).allocate_batch(v).omega_sq,
        rtol=1e-9,
    )


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("make", METHODS)
def test_every_method_stays_within_the_per_call_bounds(name: str, make: Maker) -> None:
    veh = preset(name)
    a = make(veh)
    rng = np.random.default_rng(1)
    v = commands(veh, rng, 50)
    lower = veh.lower + 0.2 * (veh.upper - veh.lower) * rng.random((50, veh.n))
    upper = lower + 0.5 * (veh.upper - lower) * rng.random((50, veh.n))
    b = a.allocate_batch(v, lower=lower, upper=upper)
    assert np.all(b.u >= lower) and np.all(b.u <= upper)
    assert np.all(np.abs(b.achieved - b.u @ veh.effectiveness.T) <= 1e-12 * reach(veh))
    np.testing.assert_allclose(b.omega, np.sqrt(b.u))
    for k in range(0, 50, 7):
        r = a.allocate(v[k], lower=lower[k], upper=upper[k])
        np.testing.assert_array_equal(r.u, b.u[k])
        assert r.saturated == b.saturated[k]
        assert r.yaw_limited == b.yaw_limited[k]


@pytest.mark.parametrize("make", METHODS)
def test_producible_central_commands_are_exact(make: Maker) -> None:
    veh = preset("hex_x")
    rng = np.random.default_rng(2)
    mid = 0.5 * (veh.lower + veh.upper)
    u = mid + 0.05 * (veh.upper - veh.lower) * rng.uniform(-1, 1, (40, veh.n))
    v = u @ veh.effectiveness.T
    b = make(veh).allocate_batch(v)
    assert not b.saturated.any()
    np.testing.assert_allclose(b.achieved, v, rtol=0, atol=1e-9 * reach(veh).max())


@pytest.mark.parametrize("make", METHODS)
def test_a_failed_rotor_reports_the_lost_yaw_and_keeps_thrust(make: Maker) -> None:
    veh = preset("quad_x", omega_min=0.0)
    a = make(veh)
    a.set_effectiveness([1, 1, 1, 0])
    assert a.effectiveness == [1.0, 1.0, 1.0, 0.0]
    assert a.current_vehicle.lost_axes() == ("N",)
    hover = [0.3 * reach(veh)[0], 0.0, 0.0, 0.0]
    r = a.allocate(hover)
    assert r.lost_axes == ("N",)
    assert r.achieved[0] == pytest.approx(hover[0], rel=1e-9)
    assert np.all(np.isfinite(r.u))
    # The fault survives pickling.
    b = pickle.loads(pickle.dumps(a))
    np.testing.assert_array_equal(b.allocate(hover).u, r.u)


def test_two_opposite_hexacopter_rotors_lose_yaw() -> None:
    veh = alloc.Multirotor.from_hexacopter(alloc.Hexacopter.ducard_hua_2023())
    assert veh.with_effectiveness([0, 1, 1, 0, 1, 1]).lost_axes() == ("N",)
    assert veh.with_effectiveness([0.5, 1, 1, 1, 1, 1]).lost_axes() == ()


def test_rate_bounds_intersect_and_pin_to_the_box() -> None:
    lo, hi = alloc.rate_bounds([5.0, 0.0, 20.0, -3.0], 10.0, 0.1, 0.0, 10.0)
    np.testing.assert_array_equal(lo, [4.0, 0.0, 10.0, 0.0])
    np.testing.assert_array_equal(hi, [6.0, 1.0, 10.0, 0.0])
    with pytest.raises(alloc.InvalidParameterError, match="dt"):
        alloc.rate_bounds([1.0], 1.0, 0.0, 0.0, 2.0)


def test_out_reuses_the_arrays() -> None:
    veh = preset("octo_x")
    a = alloc.SequentialDesaturation(veh)
    rng = np.random.default_rng(3)
    first = a.allocate_batch(commands(veh, rng, 30))
    u = first.u
    v = commands(veh, rng, 30)
    again = a.allocate_batch(v, out=first)
    assert again is first and again.u is u
    np.testing.assert_array_equal(again.u, a.allocate_batch(v).u)
    with pytest.raises(alloc.InvalidInputError, match="out"):
        a.allocate_batch(v[:5], out=first)


def test_pickling_round_trips() -> None:
    veh = preset("coaxial_x8")
    assert pickle.loads(pickle.dumps(veh)) == veh
    for make in METHODS:
        a = make(veh)
        b = pickle.loads(pickle.dumps(a))
        assert repr(b) == repr(a)
        v = [0.5 * reach(veh)[0], 0.1, -0.1, 0.01]
        np.testing.assert_array_equal(b.allocate(v).u, a.allocate(v).u)
        r = a.allocate(v)
        s = pickle.loads(pickle.dumps(r))
        np.testing.assert_array_equal(s.u, r.u)
        assert s.lost_axes == r.lost_axes and s.saturated == r.saturated
        batch = a.allocate_batch([v, v])
        copy = pickle.loads(pickle.dumps(batch))
        np.testing.assert_array_equal(copy.u, batch.u)
        assert len(copy) == 2


def test_bad_input_is_refused_naming_the_parameter() -> None:
    veh = preset("quad_x")
    a = alloc.PseudoInverse(veh)
    cases = [
        (lambda: alloc.Multirotor(np.ones((3, 4)), 0, 1), "effectiveness"),
        (lambda: alloc.Multirotor(np.ones((4, 4)), [0, 0, 2, 0], 1), r"upper\[2\]"),
        (lambda: alloc.Multirotor(np.ones((4, 3)), 0, 1), "3 rotors"),
        (lambda: veh.with_effectiveness([1, 1.5, 1, 1]), r"eta\[1\]"),
        (lambda: a.allocate([1, 0, 0, 0], lower=[0, 0, 0, 0]), r"lower\[0\]"),
        (lambda: a.allocate([1, 0, 0, 0], upper=np.ones(3)), "upper"),
        (lambda: a.set_effectiveness([1, 1, -1, 1]), r"eta\[2\]"),
        (lambda: alloc.SequentialDesaturation(veh, airmode="on"), "airmode"),
        (lambda: alloc.PriorityMixer(veh, yaw_headroom=2.0), "yaw_headroom"),
        (lambda: alloc.PriorityMixer(veh, headroom=0.1), "headroom"),
        (lambda: alloc.PseudoInverse(alloc.Hexacopter.ducard_hua_2023()), "vehicle"),
    ]
    for call, name in cases:
        with pytest.raises(alloc.InvalidParameterError, match=name):
            call()
    with pytest.raises(alloc.NonFiniteInputError, match="component 3"):
        a.allocate([1.0, 0.0, 0.0, float("nan")])
    with pytest.raises(alloc.NonFiniteInputError, match="row 1"):
        a.allocate_batch([[1.0, 0, 0, 0], [np.inf, 0, 0, 0]])
    # Nothing changed.
    assert a.effectiveness == [1.0] * 4
