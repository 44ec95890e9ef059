"""Tilt results that explain themselves: wrench_error, limit flags, rotors on a bound; and
the allocators' readable settings, reset() and allocate_batch(out=)."""

import numpy as np
import pytest

import alloc

VEH = alloc.TiltRotorVehicle.nery_bezerra_santos()
HOVER = [0.0, 0.0, 4.905, 0.0, 0.0, 0.0]
FLAGS = ("thrust_limited", "torque_limited", "yaw_limited", "saturated")
MAKERS = {
    "proposed": lambda: alloc.TiltAllocator(VEH),
    "polytope": lambda: alloc.TiltAllocator(VEH, "polytope", 12),
    "relaxed": lambda: alloc.TiltRelaxed(VEH),
    "pseudo-inverse": lambda: alloc.TiltPseudoInverse(VEH),
}


def flags(r):
    return tuple(bool(getattr(r, f)) for f in FLAGS)


def commands(k, seed=3):
    rng = np.random.default_rng(seed)
    u = np.tile(HOVER, (k, 1)) + rng.normal(0, [0.5, 0.5, 1.0, 0.05, 0.05, 0.05], (k, 6))
    u[::5, 2] = 200.0  # thrust far beyond reach
    u[2::7, 5] = 30.0  # yaw far beyond reach
    return u


@pytest.mark.parametrize("name", MAKERS)
def test_a_producible_command_sets_no_flag(name):
    r = MAKERS[name]().allocate(HOVER)
    assert flags(r) == (False,) * 4
    assert not r.speed_bound.any() and not r.tilt_bound.any()
    assert r.wrench_error < 1e-6


@pytest.mark.parametrize("name", MAKERS)
def test_thrust_beyond_reach_sets_thrust_limited_only(name):
    r = MAKERS[name]().allocate([0, 0, 200, 0, 0, 0])
    assert flags(r) == (True, False, False, True)
    # Every rotor gives all it can, upright: on its speed bound, not on its tilt bound.
    assert r.speed_bound.all() and not r.tilt_bound.any()


@pytest.mark.parametrize("name", MAKERS)
def test_a_large_yaw_command_sets_yaw_limited(name):
    r = MAKERS[name]().allocate([0, 0, 4.905, 0, 0, 30.0])
    assert r.yaw_limited and r.saturated


@pytest.mark.parametrize("name", MAKERS)
def test_wrench_error_is_the_weighted_residual(name):
    a = MAKERS[name]()
    gamma = VEH.effectiveness_matrix
    for u in commands(12):
        r = a.allocate(u)
        residual = gamma @ r.thrust.ravel() - u
        expected = np.linalg.norm(a.wrench_weights * residual)
        assert r.wrench_error == pytest.approx(expected, rel=1e-9, abs=1e-12)
        # The flags from their definition: a part missed beyond tolerance × reach.
        missed = np.abs(r.achieved - u) > a.limit_tolerance * VEH.max_wrench
        assert flags(r) == (
            missed[:3].any(),
            missed[3:5].any(),
            bool(missed[5]),
            missed.any(),
        )


@pytest.mark.parametrize("name", MAKERS)
def test_batch_equals_single_calls_row_by_row(name):
    u = commands(25)
    batch = MAKERS[name]().allocate_batch(u)
    single = MAKERS[name]()
    for i, row in enumerate(u):
        r = single.allocate(row)
        assert tuple(bool(getattr(batch, f)[i]) for f in FLAGS) == flags(r)
        assert batch.wrench_error[i] == r.wrench_error
        np.testing.assert_array_equal(batch.speed_bound[i], r.speed_bound)
        np.testing.assert_array_equal(batch.tilt_bound[i], r.tilt_bound)
    assert batch.saturated.any() and not batch.saturated.all()
    assert batch.speed_bound.shape == batch.tilt_bound.shape == (25, VEH.n)


def test_cost_differs_by_method_but_wrench_error_does_not():
    u = [0.2, -0.1, 5.0, 0.01, 0.0, 0.0]
    results = [make().allocate(u) for make in MAKERS.values()]
    # Producible: every method meets it, whatever its objective's value.
    assert all(r.wrench_error < 1e-6 for r in results)
    assert len({round(r.cost, 6) for r in results}) > 1


@pytest.mark.parametrize("cls", [alloc.TiltAllocator, alloc.TiltRelaxed])
def test_reset_forgets_the_previous_command(cls):
    a = cls(VEH, smoothing=2.0)
    for u in commands(6):
        a.allocate(u)
    a.reset()
    u = [0.3, 0.2, 6.0, 0.02, -0.01, 0.0]
    again, fresh = a.allocate(u), cls(VEH, smoothing=2.0).allocate(u)
    np.testing.assert_array_equal(again.thrust, fresh.thrust)
    assert again.cost == fresh.cost
    # Without the reset the smoothing pulls towards the last command: a different answer.
    assert not np.array_equal(cls(VEH, smoothing=2.0).allocate(HOVER).thrust, fresh.thrust)


def test_settings_are_readable_and_shown():
    qp = alloc.TiltAllocator(
        VEH,
        "polytope",
        6,
        rotor_weights=[1, 2, 1, 2, 1, 2],
        smoothing=0.5,
        wrench_weights=[1, 1, 1, 5, 5, 5],
        max_iter=40,
        time_limit=0.5,
        shortcut=False,
    )
    assert (qp.thrust_set, qp.facets, qp.smoothing, qp.max_iter) == ("polytope", 6, 0.5, 40)
    np.testing.assert_array_equal(qp.rotor_weights, [1, 2, 1, 2, 1, 2])
    np.testing.assert_array_equal(qp.wrench_weights, [1, 1, 1, 5, 5, 5])
    assert (qp.time_limit, qp.shortcut, qp.refinement) == (0.5, False, False)
    text = repr(qp)
    for shown in ("facets=6", "smoothing=0.5", "max_iter=40", "shortcut=False"):
        assert shown in text
    default = alloc.TiltRelaxed(VEH)
    assert default.facets is None and default.time_limit is None
    np.testing.assert_array_equal(default.rotor_weights, np.ones(VEH.n))
    assert default.limit_tolerance == max(1e-6, 100 * default.tolerance)
    pinv = alloc.TiltPseudoInverse(VEH)
    np.testing.assert_array_equal(pinv.wrench_weights, default.wrench_weights)


@pytest.mark.parametrize("cls", [alloc.TiltAllocator, alloc.TiltRelaxed])
def test_facets_with_the_cone_are_refused(cls):
    with pytest.raises(alloc.InvalidParameterError, match=r"facets = 4 applies to"):
        cls(VEH, facets=4)
    with pytest.raises(alloc.InvalidParameterError, match="facets"):
        cls(VEH, "soc", 4)
    assert cls(VEH, "polytope").facets == 8


@pytest.mark.parametrize("name", MAKERS)
def test_batch_out_writes_in_place(name):
    u = commands(10)
    first = MAKERS[name]().allocate_batch(u[::-1].copy())
    again = MAKERS[name]().allocate_batch(u, out=first)
    fresh = MAKERS[name]().allocate_batch(u)
    assert again is first
    for field in dir(fresh):
        if not field.startswith("_"):
            np.testing.assert_array_equal(getattr(again, field), getattr(fresh, field))


def test_batch_out_is_checked_before_any_solve():
    qp = alloc.TiltAllocator(VEH, smoothing=1.0)
    u = commands(4)
    out = qp.allocate_batch(u)
    before = out.thrust.copy()
    qp.reset()
    with pytest.raises(alloc.InvalidInputError, match="out holds 4 rows"):
        qp.allocate_batch(u[:3], out=out)
    np.testing.assert_array_equal(out.thrust, before)  # untouched
    with pytest.raises(alloc.InvalidInputError, match="out must be a TiltBatchAllocation"):
        qp.allocate_batch(u, out=alloc.TiltPseudoInverse(VEH).allocate(HOVER))
    other = alloc.TiltPseudoInverse(VEH).allocate_batch(u)
    other.omega.flags.writeable = False
    with pytest.raises(alloc.InvalidInputError, match=r"out\.omega"):
        qp.allocate_batch(u, out=other)
    # Nothing was solved: the next call is a fresh allocator's first.
    np.testing.assert_array_equal(
        qp.allocate(u[0]).thrust, alloc.TiltAllocator(VEH, smoothing=1.0).allocate(u[0]).thrust
    )
