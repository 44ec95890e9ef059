"""Per-call speed and tilt bounds of the vectoring-rotor allocators (rate limits, Lemmas
1-2 of the tilt paper): results stay inside them, producible commands within them are
solved, the vehicle's own limits change nothing, and bad bounds are refused."""

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import alloc

PAPER = alloc.TiltRotorVehicle.nery_bezerra_santos()
N = PAPER.n
ROTOR = PAPER.rotors[0]
W_MIN, W_MAX, E_MAX = ROTOR.omega_min, ROTOR.omega_max, ROTOR.tilt_max
REACH = np.asarray(PAPER.max_wrench)
KEYS = ("speed_lower", "speed_upper", "tilt_lower", "tilt_upper")

METHODS = [
    pytest.param(lambda: alloc.TiltAllocator(PAPER), id="proposed-soc"),
    pytest.param(lambda: alloc.TiltAllocator(PAPER, thrust_set="polytope"), id="proposed-polytope"),
    pytest.param(lambda: alloc.TiltRelaxed(PAPER), id="relaxed-soc"),
    pytest.param(lambda: alloc.TiltRelaxed(PAPER, thrust_set="polytope"), id="relaxed-polytope"),
    pytest.param(lambda: alloc.TiltPseudoInverse(PAPER), id="pinv"),
]


def sub_intervals(rng, k=None):
    """Random sub-intervals of the rotors' limits, as keyword arguments: some degenerate,
    some thin (1e-7 to 1e-3 of the range wide), which uniform draws never give."""
    shape = (N,) if k is None else (k, N)

    def pair(lo, hi):
        a, b = rng.uniform(lo, hi, shape), rng.uniform(lo, hi, shape)
        b = np.where(rng.random(shape) < 0.1, a, b)
        lower, upper = np.minimum(a, b), np.maximum(a, b)
        thin = np.minimum(lower + 10 ** rng.uniform(-7, -3, shape) * (hi - lo), hi)
        return lower, np.where(rng.random(shape) < 0.2, thin, upper)

    speed, tilt = pair(W_MIN, W_MAX), pair(-E_MAX, E_MAX)
    return dict(zip(KEYS, (*speed, *tilt)))


def commands(rng, k):
    """Near hover, at the edge of reach and far beyond it."""
    scale = rng.choice([0.05, 0.3, 1.0, 5.0], (k, 1))
    u = rng.uniform(-1, 1, (k, 6)) * scale * REACH
    u[:, 2] += 0.4 * REACH[2]
    return u


def assert_inside(omega, tilt, b):
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(tilt))
    assert np.all((b["speed_lower"] <= omega) & (omega <= b["speed_upper"]))
    assert np.all((b["tilt_lower"] <= tilt) & (tilt <= b["tilt_upper"]))


@pytest.mark.parametrize("make", METHODS)
@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_results_stay_inside_per_call_bounds(make, seed):
    rng = np.random.default_rng(seed)
    a, u = make(), commands(rng, 4)
    solver = not isinstance(a, alloc.TiltPseudoInverse)
    for row in u:
        b = sub_intervals(rng)
        r = a.allocate(row, **b)
        assert_inside(r.omega, r.tilt, b)
        # On the cone a thin speed interval leaves a sliver of C_i on which Clarabel can stall
        # short of its tolerance (known limitation, docs/conventions.md): the clip still holds.
        width = b["speed_upper"] - b["speed_lower"]
        sliver = np.any((width > 0) & (width <= 1e-3 * (W_MAX - W_MIN)))
        if (
            solver
            and r.status in ("solved", "saturated")
            and not (sliver and a.thrust_set == "soc")
        ):
            assert r.violations == 0
    per_row = sub_intervals(rng, len(u))
    batch = a.allocate_batch(u, **per_row)
    assert_inside(batch.omega, batch.tilt, per_row)


def inside_per_call_set(rng, b, facets=None):
    """A wrench some thrusts inside each rotor's per-call convex set produce: tilt within
    [lo, hi], magnitude from the floor (tangent at the mid tilt) to the cone's radius or the
    chords' distance; None where the set is too thin for such a point."""
    lo, hi = b["tilt_lower"], b["tilt_upper"]
    tilt = lo + rng.random(N) * (hi - lo)
    f_lo = ROTOR.kf * b["speed_lower"] ** 2 / np.cos(tilt - 0.5 * (lo + hi))
    f_hi = ROTOR.kf * b["speed_upper"] ** 2
    if facets:
        f_hi = f_hi * np.cos((hi - lo) / (2 * facets))
    if np.any(f_lo >= f_hi * (1 - 1e-6)):
        return None
    f = f_lo + (0.001 + 0.998 * rng.random(N)) * (f_hi - f_lo)
    x = np.column_stack([-f * np.sin(tilt), f * np.cos(tilt)]).ravel()
    return PAPER.effectiveness_matrix @ x


@pytest.mark.parametrize("thrust_set,facets", [("soc", None), ("polytope", 8)])
def test_producible_within_bounds_is_solved_exactly(thrust_set, facets):
    rng = np.random.default_rng(3)
    qp = alloc.TiltAllocator(PAPER, thrust_set=thrust_set, facets=facets)
    rows, bounds = [], []
    while len(rows) < 40:
        b = sub_intervals(rng)
        u = inside_per_call_set(rng, b, facets)
        if u is not None:
            rows.append(u)
            bounds.append(b)
    for u, b in zip(rows, bounds):
        r = qp.allocate(u, **b)
        assert (r.status, r.violations) == ("solved", 0)
        assert np.allclose(r.achieved, u, rtol=0, atol=1e-7 * np.abs(u).max())
        assert_inside(r.omega, r.tilt, b)
    per_row = {key: np.array([b[key] for b in bounds]) for key in KEYS}
    batch = qp.allocate_batch(np.array(rows), **per_row)
    assert np.all(batch.status == "solved")
    assert_inside(batch.omega, batch.tilt, per_row)


@pytest.mark.parametrize("make", METHODS)
def test_no_bounds_and_own_limits_equal_the_plain_call(make):
    u = commands(np.random.default_rng(5), 12)
    own = dict(zip(KEYS, (W_MIN, W_MAX, -E_MAX, E_MAX)))
    plain, nones, explicit = make(), make(), make()
    for row in u:
        want = plain.allocate(row)
        for got in (nones.allocate(row, **dict.fromkeys(KEYS)), explicit.allocate(row, **own)):
            for field in ("omega", "tilt", "achieved", "speed_bound", "tilt_bound"):
                assert np.array_equal(getattr(got, field), getattr(want, field))
            assert (got.status, got.cost, got.violations) == (
                want.status,
                want.cost,
                want.violations,
            )
    # After other bounds were written into the programs, the own limits again and no bounds
    # at all, bit for bit (no smoothing: only the programs' data could carry over).
    narrowed = make()
    for row in u:
        narrowed.allocate(row, speed_upper=0.5 * (W_MIN + W_MAX), tilt_lower=0.1)
        for kwargs in (own, {}):
            got, want = narrowed.allocate(row, **kwargs), make().allocate(row)
            for field in ("omega", "tilt", "achieved", "speed_bound", "tilt_bound"):
                assert np.array_equal(getattr(got, field), getattr(want, field))
            assert (got.status, got.cost, got.violations) == (
                want.status,
                want.cost,
                want.violations,
            )


@pytest.mark.parametrize("make", METHODS)
def test_rate_limited_stream_steps_at_most_rate_times_dt(make):
    rate, tilt_rate, dt = 2000.0, 4.0, 0.005
    a, u = make(), commands(np.random.default_rng(11), 40)
    previous = a.allocate(u[0])
    full = 0
    for row in u[1:]:
        speed = alloc.rate_bounds(previous.omega, rate, dt, W_MIN, W_MAX)
        tilt = alloc.rate_bounds(previous.tilt, tilt_rate, dt, -E_MAX, E_MAX)
        r = a.allocate(
            row, speed_lower=speed[0], speed_upper=speed[1], tilt_lower=tilt[0], tilt_upper=tilt[1]
        )
        step_w, step_e = np.abs(r.omega - previous.omega), np.abs(r.tilt - previous.tilt)
        assert np.all(step_w <= rate * dt * (1 + 1e-12))
        assert np.all(step_e <= tilt_rate * dt * (1 + 1e-12))
        full += np.any(step_w >= rate * dt * (1 - 1e-6)) or np.any(
            step_e >= tilt_rate * dt * (1 - 1e-6)
        )
        previous = r
    assert full > 0  # the limits acted


BAD = [
    (dict(speed_lower=math.nan), "speed_lower[0]", "NaN"),
    (dict(speed_upper=W_MAX + 1), "speed_upper[0]", "501.0"),
    (dict(tilt_lower=[-E_MAX] * 5 + [-2.0]), "tilt_lower[5]", "-2.0"),
    (dict(speed_lower=300.0, speed_upper=200.0), "speed_upper[0]", "200.0"),
    (dict(tilt_lower=0.2, tilt_upper=[0.3, 0.3, 0.1, 0.3, 0.3, 0.3]), "tilt_upper[2]", "0.1"),
]


@pytest.mark.parametrize("make", METHODS)
@pytest.mark.parametrize("kwargs,name,value", BAD)
def test_bad_bounds_raise_and_leave_state_intact(make, kwargs, name, value):
    u = commands(np.random.default_rng(2), 3)
    spoilt, clean = make(), make()
    if not isinstance(spoilt, alloc.TiltPseudoInverse):
        # Smoothing, so that the state a bad call could corrupt matters.
        spoilt, clean = (
            type(a)(PAPER, thrust_set=a.thrust_set, smoothing=1.0) for a in (spoilt, clean)
        )
    spoilt.allocate(u[0])
    clean.allocate(u[0])
    with pytest.raises(alloc.InvalidParameterError, match=rf"{re.escape(name)} = {value}"):
        spoilt.allocate(u[1], **kwargs)
    with pytest.raises(alloc.InvalidParameterError, match=re.escape(name)):
        spoilt.allocate_batch(u, **kwargs)
    assert np.array_equal(spoilt.allocate(u[2]).omega, clean.allocate(u[2]).omega)


def test_bad_shapes_and_per_row_errors_name_the_row():
    qp = alloc.TiltAllocator(PAPER)
    u = commands(np.random.default_rng(4), 3)
    with pytest.raises(alloc.InvalidParameterError, match="speed_upper must be"):
        qp.allocate(u[0], speed_upper=np.full(5, W_MAX))
    with pytest.raises(alloc.InvalidParameterError, match="speed_upper must be"):
        qp.allocate(u[0], speed_upper=np.full((3, N), W_MAX))
    per_row = np.full((3, N), E_MAX)
    per_row[1, 4] = 0.5 * E_MAX
    with pytest.raises(alloc.InvalidParameterError, match=r"tilt_upper\[1, 4\]"):
        qp.allocate_batch(u, tilt_lower=0.6 * E_MAX, tilt_upper=per_row)


def test_split_batches_with_per_row_bounds_equal_single_calls():
    """Above the split threshold the rows run on several threads, each within its bounds."""
    rng = np.random.default_rng(9)
    u = commands(rng, 520)
    b = sub_intervals(rng, len(u))
    batch = alloc.TiltAllocator(PAPER).allocate_batch(u, **b)
    single = alloc.TiltAllocator(PAPER)
    for k in range(0, len(u), 37):
        single.reset()
        r = single.allocate(u[k], **{key: v[k] for key, v in b.items()})
        assert batch.status[k] == r.status
        assert np.allclose(batch.omega[k], r.omega, rtol=1e-7)
    assert_inside(batch.omega, batch.tilt, b)


SOLVERS = METHODS[:4]


@pytest.mark.parametrize("make", SOLVERS)
def test_thin_and_zero_intervals_give_no_violation(make):
    """The solvers keep their constraints to an absolute thrust error: a speed interval
    4e-5 rad/s wide, or a rotor held at zero speed (the tilt of a vanishing thrust is
    rounding), counts no violation (the tolerance is 1e-7 of the rotor's largest thrust)."""
    hover = np.array([0, 0, 0.4 * REACH[2], 0, 0, 0])
    a = make()
    lo = 0.5 * (W_MIN + W_MAX)
    r = a.allocate(hover, speed_lower=lo, speed_upper=lo + 4e-5)
    assert r.violations == 0
    assert_inside(r.omega, r.tilt, dict(zip(KEYS, (lo, lo + 4e-5, -E_MAX, E_MAX))))
    idle = alloc.TiltRotorVehicle.regular(
        N, float(np.linalg.norm(ROTOR.position)), ROTOR.kf, ROTOR.kt, 0.0, W_MAX, E_MAX
    )
    a = type(a)(idle, thrust_set=a.thrust_set)
    for upper in (0.0, [0.0] + [W_MAX] * (N - 1)):
        r = a.allocate(hover, speed_upper=upper)
        assert r.violations == 0
        assert r.omega[0] == 0.0
    assert r.status == "solved"  # five rotors hover it
