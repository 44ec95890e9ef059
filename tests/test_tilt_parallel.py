"""Batches split over threads: with no smoothing each row is a fresh allocator's first call,
whatever thread solves it; with smoothing the batch is the single-call sequence."""

import numpy as np
import pytest

import alloc

PAPER = alloc.TiltRotorVehicle.nery_bezerra_santos()
# Above the split threshold (512 rows), and not a multiple of its pieces.
ROWS = 700
FIELDS = ("omega", "tilt", "thrust", "achieved", "status", "cost", "wrench_error", "violations")


def wrenches(rows):
    """Producible commands near hover, every third beyond reach (saturating)."""
    rng = np.random.default_rng(7)
    mass = 1.0
    u = rng.uniform(-1, 1, (rows, 6)) * np.array([0.8, 0.8, 1.5, 0.15, 0.15, 0.1])
    u[:, 2] += 9.81 * mass
    u[2::3] *= 6.0
    return u


MAKERS = [
    pytest.param(lambda **k: alloc.TiltAllocator(PAPER, **k), id="proposed-soc"),
    pytest.param(
        lambda **k: alloc.TiltAllocator(PAPER, thrust_set="polytope", **k), id="proposed-polytope"
    ),
    pytest.param(lambda **k: alloc.TiltRelaxed(PAPER, **k), id="relaxed-soc"),
    pytest.param(
        lambda **k: alloc.TiltRelaxed(PAPER, thrust_set="polytope", **k), id="relaxed-polytope"
    ),
]


def assert_rows_equal(batch, singles):
    for field in FIELDS:
        got = getattr(batch, field)
        want = np.array([getattr(s, field) for s in singles])
        assert np.array_equal(got, want), field


@pytest.mark.parametrize("make", MAKERS)
def test_split_batch_equals_fresh_single_calls(make):
    u = wrenches(ROWS)
    singles = [make().allocate(row) for row in u]
    statuses = {s.status for s in singles}
    assert {"solved", "saturated"} <= statuses
    assert_rows_equal(make().allocate_batch(u), singles)
    # Into out=, from an allocator that has run other commands first.
    used = make()
    out = used.allocate_batch(u[::-1].copy())
    assert used.allocate_batch(u, out=out) is out
    assert_rows_equal(out, singles)


def test_split_pseudo_inverse_equals_single_calls():
    u = wrenches(ROWS)
    pinv = alloc.TiltPseudoInverse(PAPER)
    assert_rows_equal(pinv.allocate_batch(u), [pinv.allocate(row) for row in u])


@pytest.mark.parametrize("make", MAKERS)
def test_smoothing_batch_stays_the_sequence(make):
    u = wrenches(ROWS)
    one = make(smoothing=0.5)
    sequence = [one.allocate(row) for row in u]
    assert_rows_equal(make(smoothing=0.5).allocate_batch(u), sequence)
