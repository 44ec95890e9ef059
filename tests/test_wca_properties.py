"""Limits, exactness and thrust-first behaviour for every finite command."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import alloc
from alloc import reference

finite = st.floats(allow_nan=False, allow_infinity=False)
commands = st.lists(finite, min_size=4, max_size=4)
modes = st.sampled_from(["interpolated", "edge"])
reserves = st.floats(0.0, 0.5)
HEXA = alloc.Hexacopter.ducard_hua_2023()
VEH = reference.Vehicle.of(HEXA)


def within_limits(omega_sq, rel=0.0):
    lo, hi = HEXA.omega_min**2, HEXA.omega_max**2
    return np.all(omega_sq >= lo * (1 - rel)) and np.all(omega_sq <= hi * (1 + rel))


@settings(max_examples=3000, deadline=None)
@given(commands, reserves, modes)
def test_wca_speeds_within_limits_before_clipping(v, yaw_reserve, mode):
    wca = alloc.WCA(HEXA, yaw_reserve=yaw_reserve, mode=mode)
    r = wca.allocate(v)
    assert np.all(r.omega >= HEXA.omega_min) and np.all(r.omega <= HEXA.omega_max)
    # Ω before the rounding clip: eq. (20) applied to the planned command and weights.
    plan = wca.plan(v)
    np.testing.assert_array_equal(plan.weights, r.weights)
    raw = reference.weighted_inverse(VEH, *plan.weights) @ plan.command
    assert within_limits(raw, rel=1e-9), raw
    assert np.all(np.isfinite(r.achieved)) and np.all(np.isfinite(r.weights))


@settings(max_examples=3000, deadline=None)
@given(commands)
def test_cca_speeds_within_limits(v):
    r = alloc.CCA(HEXA).allocate(v)
    assert np.all(r.omega >= HEXA.omega_min) and np.all(r.omega <= HEXA.omega_max)


@settings(max_examples=3000, deadline=None)
@given(commands, reserves, modes)
def test_outside_thrust_is_clamped_and_direction_kept(v, yaw_reserve, mode):
    wca = alloc.WCA(HEXA, yaw_reserve=yaw_reserve, mode=mode)
    t, l, m, n = wca.allocate(v).achieved
    assert math.isclose(t, min(max(v[0], wca.thrust_min), wca.thrust_max), rel_tol=1e-12)
    assert abs(n - min(max(v[3], -yaw_reserve), yaw_reserve)) <= 1e-12
    scale = max(abs(v[1]), abs(v[2]))
    if scale > 0:
        ul, um = v[1] / scale, v[2] / scale
        tol = 1e-9 * max(abs(l), abs(m)) + 1e-12
        assert abs(l * um - m * ul) <= tol
        assert l * ul + m * um >= -tol


@settings(max_examples=3000, deadline=None)
@given(
    st.floats(0, 1), st.floats(0, 2 * math.pi), st.floats(0, 1), st.floats(-1, 1), reserves, modes
)
def test_exact_inside_the_wca_set(thrust_frac, angle, radius, yaw_frac, yaw_reserve, mode):
    wca = alloc.WCA(HEXA, yaw_reserve=yaw_reserve, mode=mode)
    t = min(wca.thrust_min + thrust_frac * (wca.thrust_max - wca.thrust_min), wca.thrust_max)
    reach = alloc.reachable(HEXA, t, yaw_reserve=yaw_reserve)
    dl, dm = math.cos(angle), math.sin(angle)
    # The hexagon's gauge (Fig. 19) in this direction, in N·m.
    gauge = max(abs(dm), (math.sqrt(3) * abs(dl) + abs(dm)) / 2)
    k = radius * reach.wca_m_max / gauge
    v = [t, dl * k, dm * k, yaw_frac * yaw_reserve]
    r = wca.allocate(v)
    size = max(abs(x) for x in v)
    np.testing.assert_allclose(r.achieved, v, rtol=0, atol=1e-9 * size)
    assert not r.saturated or radius > 1 - 1e-9  # on the boundary rounding may tip it


def test_saturated_reports_reductions(hexa):
    wca = alloc.WCA(hexa, yaw_reserve=0.05)
    assert not wca.allocate([30, 0.5, 0.5, 0.01]).saturated
    assert wca.allocate([30, 50, 0, 0]).saturated  # torque scaled
    assert wca.allocate([100, 0, 0, 0]).saturated  # thrust clamped
    assert wca.allocate([30, 0, 0, 1.0]).saturated  # yaw limited
    cca = alloc.CCA(hexa)
    assert not cca.allocate([30, 0.5, 0.5, 0.01]).saturated
    assert cca.allocate([30, 50, 0, 0]).saturated
