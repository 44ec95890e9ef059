"""One argument layer: anything but a real number, of the right kind and shape, is an
`InvalidParameterError` (parameters) or `InvalidInputError` (commands) that names the
argument and what was given; never TypeError, OverflowError or a number read from bytes."""

import datetime
import math
from fractions import Fraction

import numpy as np
import pytest

import alloc

TILT = {"kf": 2.5e-5, "kt": 5e-7, "omega_min": 100.0, "omega_max": 500.0, "tilt_max": math.pi / 3}
HEXA = {"mu": 1e-5, "kappa": 1e-7, "arm": 0.25, "omega_min": 100.0, "omega_max": 800.0}


@pytest.fixture(scope="module")
def tilt_vehicle():
    return alloc.TiltRotorVehicle.nery_bezerra_santos()


def hexa_allocators():
    hexa = alloc.Hexacopter.ducard_hua_2023()
    return [alloc.WCA(hexa), alloc.WCA(hexa, mode="edge"), alloc.CCA(hexa)]


NOT_REAL_COMMANDS = [
    (b"abcd", "bytes"),
    (bytearray(b"abcd"), "bytes"),
    (memoryview(b"abcd"), "bytes"),
    ("abcd", "text"),
    (["45", "1", "1", "0"], "text"),
    (np.array([45, 1, 1, 0], dtype=complex), "complex128"),
    ([45 + 0j, 1, 1, 0], "complex128"),
    (np.array(["2020-01-01"] * 4, dtype="datetime64[D]"), "datetime64"),
    (np.array([1, 2, 3, 4], dtype="timedelta64[s]"), "timedelta64"),
    ([45, None, 1, 0], "object"),
    ([Fraction(45), 1, 1, 0], "object"),
    ({1, 2, 3, 4}, "set"),
    (None, "None"),
]


@pytest.mark.parametrize("allocator", hexa_allocators(), ids=["wca", "wca-edge", "cca"])
@pytest.mark.parametrize(("command", "shown"), NOT_REAL_COMMANDS)
def test_hexa_commands_must_be_real_numbers(allocator, command, shown):
    with pytest.raises(alloc.InvalidInputError, match="command") as err:
        allocator.allocate(command)
    assert shown in str(err.value)
    with pytest.raises(alloc.InvalidInputError, match="commands"):
        allocator.allocate_batch([command, command])


@pytest.mark.parametrize(("command", "shown"), NOT_REAL_COMMANDS)
def test_tilt_commands_must_be_real_numbers(tilt_vehicle, command, shown):
    six = (
        np.concatenate([command, command[:2]])
        if isinstance(command, np.ndarray)
        else command * 2
        if isinstance(command, list)
        else command
    )
    for allocator in (alloc.TiltAllocator(tilt_vehicle), alloc.TiltPseudoInverse(tilt_vehicle)):
        with pytest.raises(alloc.InvalidInputError, match="command"):
            allocator.allocate(six)


def test_real_commands_of_every_real_kind_are_accepted():
    wca = alloc.WCA(alloc.Hexacopter.ducard_hua_2023())
    expected = wca.allocate([30.0, 1.0, 0.0, 0.0]).omega
    for v in (
        [30, 1, 0, 0],
        [30, True, False, 0],
        (np.float32(30), np.int8(1), np.uint16(0), 0.0),
        np.array([30, 1, 0, 0], dtype=np.int64),
        np.array([30, 1, 0, 0], dtype=np.float16),
        np.array([30, 1, 0, 0], dtype=">f8"),
        np.array([30.0, 1.0, 0.0, 0.0, 9.0])[:4],
    ):
        np.testing.assert_array_equal(wca.allocate(v).omega, expected)


@pytest.mark.parametrize("value", [True, "1e-5", b"1", 1j, None, [1e-5], np.array([1e-5])])
@pytest.mark.parametrize("name", sorted(HEXA))
def test_hexa_parameters_must_be_real_numbers(name, value):
    with pytest.raises(alloc.InvalidParameterError, match=name):
        alloc.Hexacopter(**{**HEXA, name: value})


def test_numpy_scalars_are_real_parameters():
    hexa = alloc.Hexacopter(**{k: np.float32(v) for k, v in HEXA.items()})
    assert hexa.arm == pytest.approx(0.25)
    assert alloc.Hexacopter(**{**HEXA, "omega_max": np.int64(800)}) == alloc.Hexacopter(**HEXA)


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"thrust_set": "box"}, "thrust_set"),
        ({"thrust_set": 3}, "thrust_set"),
        ({"thrust_set": "polytope", "facets": -1}, "facets"),
        ({"thrust_set": "polytope", "facets": 8.0}, "facets"),
        ({"thrust_set": "polytope", "facets": 2**70}, "facets"),
        ({"thrust_set": "polytope", "facets": True}, "facets"),
        ({"max_iter": -1}, "max_iter"),
        ({"max_iter": 1.5}, "max_iter"),
        ({"max_iter": 2**40}, "max_iter"),
        ({"wrench_weights": [1, 1, 1, 1, 1]}, "wrench_weights"),
        ({"wrench_weights": "heavy"}, "wrench_weights"),
        ({"rotor_weights": [[1, 2], [3, 4]]}, "rotor_weights"),
        ({"rotor_weights": [1, 2]}, "rotor_weights"),
        ({"smoothing": "a lot"}, "smoothing"),
        ({"smoothing": -1.0}, "smoothing"),
        ({"tolerance": 0.0}, "tolerance"),
        ({"time_limit": -1.0}, "time_limit"),
        ({"shortcut": 1}, "shortcut"),
        ({"refinement": "yes"}, "refinement"),
        ({"active_set": "yes"}, "active_set"),
    ],
)
@pytest.mark.parametrize("cls", [alloc.TiltAllocator, alloc.TiltRelaxed])
def test_tilt_settings_errors_name_parameter_and_value(tilt_vehicle, cls, kwargs, named):
    with pytest.raises(alloc.InvalidParameterError, match=named):
        cls(tilt_vehicle, **kwargs)


def test_messages_name_the_value():
    hexa = alloc.Hexacopter.ducard_hua_2023()
    with pytest.raises(alloc.NonFiniteInputError, match=r"thrust = NaN"):
        alloc.reachable(hexa, math.nan)
    with pytest.raises(alloc.InvalidParameterError, match=r"yaw_reserve = -0\.1"):
        alloc.WCA(hexa, yaw_reserve=-0.1)
    with pytest.raises(alloc.InvalidParameterError, match="'fancy'"):
        alloc.WCA(hexa, mode="fancy")
    with pytest.raises(alloc.InvalidParameterError, match=r"n must be an integer.*8\.0"):
        alloc.TiltRotorVehicle.regular(8.0, 0.25, **TILT)
    with pytest.raises(alloc.InvalidParameterError, match="vehicle must be a Hexacopter"):
        alloc.WCA("hexa")
    with pytest.raises(alloc.InvalidParameterError, match="vehicle must be a TiltRotorVehicle"):
        alloc.TiltAllocator(hexa)


def test_far_rotors_get_their_radial_frame():
    """A rotor far out is not 'on the z axis': the radial direction is scaled like hypot."""
    for x in (1e300, 1e-300, 5e-324):
        rotor = alloc.Rotor([x, 0.0, 0.0], spin=1, **TILT)
        np.testing.assert_array_equal(rotor.orientation[0], [-1.0, 0.0, 0.0])
    with pytest.raises(alloc.InvalidParameterError, match="z axis"):
        alloc.Rotor([0.0, 0.0, 1.0], spin=1, **TILT)
    with pytest.raises(alloc.InvalidParameterError, match="position"):
        alloc.Rotor([math.inf, 0.0, 0.0], spin=1, **TILT)


def test_an_empty_polytope_is_refused():
    veh = alloc.TiltRotorVehicle.regular(6, 0.25, **{**TILT, "tilt_max": 1.55})
    with pytest.raises(alloc.InvalidParameterError, match="facets"):
        alloc.TiltAllocator(veh, "polytope", facets=1)
    assert alloc.TiltAllocator(veh, "polytope", facets=16).allocate([0, 0, 3, 0, 0, 0])


def test_dates_are_not_thrusts():
    hexa = alloc.Hexacopter.ducard_hua_2023()
    with pytest.raises(alloc.InvalidParameterError, match="thrust"):
        alloc.reachable(hexa, datetime.datetime(2020, 1, 1))
    with pytest.raises(alloc.InvalidParameterError, match="thrust"):
        alloc.reachable(hexa, np.datetime64("2020-01-01"))


def misaligned(rows, columns):
    """A C-contiguous float64 array whose data starts one byte off alignment."""
    raw = np.zeros(rows * columns * 8 + 1, dtype=np.uint8)
    a = np.frombuffer(raw.data, dtype=np.float64, count=rows * columns, offset=1)
    a = a.reshape(rows, columns)
    assert a.flags.c_contiguous and not a.flags.aligned
    return a


def test_misaligned_arrays_are_read_like_any_other():
    wca = alloc.WCA(alloc.Hexacopter.ducard_hua_2023(), yaw_reserve=0.05)
    V = misaligned(10, 4)
    V[:] = [30.0, 1.0, -0.5, 0.01]
    expected = wca.allocate([30.0, 1.0, -0.5, 0.01]).omega
    np.testing.assert_array_equal(wca.allocate_batch(V).omega, np.tile(expected, (10, 1)))
    np.testing.assert_array_equal(wca.allocate(V[0]).omega, expected)
    veh = alloc.TiltRotorVehicle.nery_bezerra_santos()
    U = misaligned(3, 6)
    U[:] = [0.0, 0.0, 4.905, 0.0, 0.0, 0.0]
    pinv = alloc.TiltPseudoInverse(veh)
    assert list(pinv.allocate_batch(U).status) == ["solved"] * 3
    assert pinv.allocate(U[0]).status == "solved"
    W = misaligned(1, 6)
    W[:] = 1.0
    assert alloc.TiltAllocator(veh, wrench_weights=W[0]).allocate(U[0]).status == "solved"
