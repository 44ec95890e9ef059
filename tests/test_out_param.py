"""`allocate_batch(V, out=b)` re-checks `b`'s arrays every time: Python may have re-typed,
resized, re-strided or locked them, or made them alias the commands. Such an `out` is
refused with `InvalidInputError` and never written."""

import numpy as np
import pytest

import alloc
from conftest import wild_commands

FIELDS = ("omega", "omega_sq", "achieved", "weights", "saturated")


def allocators():
    hexa = alloc.Hexacopter.ducard_hua_2023()
    return [
        alloc.WCA(hexa),
        alloc.WCA(hexa, yaw_reserve=0.05, mode="edge"),
        alloc.WCA(hexa, yaw_reserve=0.05),
        alloc.CCA(hexa),
    ]


IDS = ["wca", "wca-edge-yaw", "wca-yaw", "cca"]


def snapshot(b):
    return {name: np.array(getattr(b, name), copy=True) for name in FIELDS}


def assert_unchanged(b, before):
    for name in FIELDS:
        array = getattr(b, name)
        if array.dtype == before[name].dtype and array.shape == before[name].shape:
            np.testing.assert_array_equal(array, before[name])


def retype_int8(b):
    b.omega.dtype = np.int8
    b.omega.resize((len(b), 6), refcheck=False)


def resize_smaller(b):
    b.achieved.resize((len(b) // 2, 4), refcheck=False)


def byte_swap(b):
    b.weights.dtype = ">f8"


def saturated_as_int(b):
    b.saturated.dtype = np.int8


def read_only(b):
    b.omega_sq.setflags(write=False)


def strided(b):
    # A view with negative strides cannot be made by assignment, but shape can change.
    b.omega.shape = (6, len(b))


# Re-typing and re-shaping in place is what NumPy 2.5 deprecates; it is how a kept result
# gets damaged, so the warning is expected here.
@pytest.mark.filterwarnings("ignore:Setting the (dtype|shape):DeprecationWarning")
@pytest.mark.parametrize("allocator", allocators(), ids=IDS)
@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (retype_int8, "out.omega"),
        (resize_smaller, "out.achieved"),
        (byte_swap, "out.weights"),
        (saturated_as_int, "out.saturated"),
        (read_only, "read-only"),
        (strided, "out.omega"),
    ],
)
def test_a_damaged_out_is_refused_and_not_written(allocator, damage, message):
    V = wild_commands(np.random.default_rng(5), 64)
    b = allocator.allocate_batch(V)
    damage(b)
    before = snapshot(b)
    with pytest.raises(alloc.InvalidInputError, match=message):
        allocator.allocate_batch(V[::-1].copy(), out=b)
    assert_unchanged(b, before)


@pytest.mark.parametrize("allocator", allocators(), ids=IDS)
def test_out_aliasing_the_commands_is_refused(allocator):
    V = wild_commands(np.random.default_rng(6), 32)
    b = allocator.allocate_batch(V)
    aliases = [
        b.achieved,  # (k, 4): the same memory as out.achieved
        b.achieved[:],  # a view
        np.frombuffer(memoryview(b.achieved), dtype=np.float64).reshape(-1, 4),
        np.asarray(memoryview(b.omega)).reshape(-1, 6)[:, :4].copy(),  # a copy: fine
        b.omega.reshape(-1, 4)[: len(b)],  # another array's memory, seen as commands
    ]
    for i, commands in enumerate(aliases):
        if i == 3:
            allocator.allocate_batch(commands, out=b)
            continue
        before = snapshot(b)
        with pytest.raises(alloc.InvalidInputError, match="share memory"):
            allocator.allocate_batch(commands, out=b)
        assert_unchanged(b, before)


def test_a_valid_out_is_written_like_a_fresh_result():
    wca = alloc.WCA(alloc.Hexacopter.ducard_hua_2023(), yaw_reserve=0.05)
    rng = np.random.default_rng(7)
    b = wca.allocate_batch(wild_commands(rng, 100))
    V = wild_commands(rng, 100)
    assert wca.allocate_batch(V, out=b) is b
    fresh = wca.allocate_batch(V)
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(b, name), getattr(fresh, name))


@pytest.mark.parametrize("out", [np.zeros((3, 6)), "out", 3, None.__class__])
def test_out_must_be_a_batch_allocation(out):
    wca = alloc.WCA(alloc.Hexacopter.ducard_hua_2023())
    with pytest.raises(alloc.InvalidInputError, match="BatchAllocation"):
        wca.allocate_batch(np.zeros((3, 4)), out=out)


@pytest.mark.parametrize("allocator", allocators(), ids=IDS)
def test_fields_compute_only_what_is_asked(allocator):
    V = wild_commands(np.random.default_rng(8), 1003)  # lanes and remainder rows
    full = allocator.allocate_batch(V)
    for fields in (("omega",), ("saturated", "weights"), ("achieved", "omega_sq", "omega")):
        part = allocator.allocate_batch(V, fields=fields)
        for name in FIELDS:
            if name in fields:
                np.testing.assert_array_equal(getattr(part, name), getattr(full, name))
            else:
                assert getattr(part, name) is None
        again = allocator.allocate_batch(V[::-1].copy(), out=part)
        assert again is part
        np.testing.assert_array_equal(
            getattr(part, fields[0]), getattr(allocator.allocate_batch(V[::-1].copy()), fields[0])
        )
        with pytest.raises(alloc.InvalidInputError, match="fields"):
            allocator.allocate_batch(V, out=part, fields=FIELDS)


@pytest.mark.parametrize("fields", [(), ("omega", "speed"), "omega", 3, [None]])
def test_bad_fields_are_parameter_errors(fields):
    wca = alloc.WCA(alloc.Hexacopter.ducard_hua_2023())
    with pytest.raises(alloc.InvalidParameterError, match="fields"):
        wca.allocate_batch(np.zeros((3, 4)), fields=fields)
