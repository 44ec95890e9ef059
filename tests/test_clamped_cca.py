"""ClampedCCA, the ablation of WCA's weight laws: CCA behind WCA's thrust clamp and yaw
limit. Inside the CCA hexagon WCA's weights are 1/3, so there the two agree exactly."""

import numpy as np
import pytest

import alloc
from alloc import sim

HEXA = alloc.Hexacopter.ducard_hua_2023()
SQRT3 = np.sqrt(3.0)


def inside_cca_hexagon(rng, reserve, k):
    """Commands whose clamped thrust's CCA hexagon holds their (L, M); thrust and yaw may be
    anywhere (both allocators clamp them alike)."""
    wca = alloc.WCA(HEXA, yaw_reserve=reserve)
    rows = []
    for _ in range(k):
        t = rng.uniform(0.8 * wca.thrust_min, 1.2 * wca.thrust_max)
        r = alloc.reachable(HEXA, float(np.clip(t, wca.thrust_min, wca.thrust_max)), reserve)
        angle, radius = rng.uniform(0, 2 * np.pi), rng.uniform(0, 0.999)
        dl, dm = np.cos(angle), np.sin(angle)
        scale = 0.0
        if r.cca_m_max > 0:  # at T̄_min and T̄_max the hexagon is a point
            gauge = max(abs(dm) / r.cca_m_max, (SQRT3 * abs(dl) + abs(dm)) / (SQRT3 * r.cca_l_max))
            scale = radius / gauge
        rows.append([t, dl * scale, dm * scale, rng.uniform(-3, 3) * reserve])
    return np.array(rows)


@pytest.mark.parametrize("fraction", [0.0, 0.05, 0.4])
def test_equals_wca_inside_the_cca_hexagon(fraction):
    reserve = fraction * HEXA.yaw_torque_max
    v = inside_cca_hexagon(np.random.default_rng(7), reserve, 400)
    a = alloc.WCA(HEXA, yaw_reserve=reserve).allocate_batch(v)
    b = alloc.ClampedCCA(HEXA, yaw_reserve=reserve).allocate_batch(v)
    np.testing.assert_array_equal(a.weights, 1.0 / 3.0)
    np.testing.assert_allclose(b.omega, a.omega, rtol=1e-12, atol=0)
    np.testing.assert_allclose(b.achieved, a.achieved, rtol=0, atol=1e-12 * HEXA.thrust_max)
    np.testing.assert_array_equal(b.saturated, a.saturated)


def test_outside_the_limits_hold_and_the_clamp_is_wcas():
    rng = np.random.default_rng(3)
    v = rng.uniform([-20, -3, -3, -0.3], [150, 3, 3, 0.3], size=(2000, 4))
    clamped = alloc.ClampedCCA(HEXA, yaw_reserve=0.05)
    r = clamped.allocate_batch(v)
    assert (r.omega >= HEXA.omega_min).all() and (r.omega <= HEXA.omega_max).all()
    np.testing.assert_array_equal(r.weights, 1.0 / 3.0)
    # The thrust and yaw handed to the pseudo-inverse are WCA's plan's.
    wca = alloc.WCA(HEXA, yaw_reserve=0.05)
    planned = np.array([wca.plan(row).command for row in v[:200]])
    limited = v[:200].copy()
    limited[:, 0] = np.clip(limited[:, 0], clamped.thrust_min, clamped.thrust_max)
    limited[:, 3] = np.clip(limited[:, 3], -0.05, 0.05)
    np.testing.assert_array_equal(planned[:, [0, 3]], limited[:, [0, 3]])
    # Where nothing was clipped, the limited command is produced exactly.
    raw = limited @ np.linalg.pinv(HEXA.allocation_matrix).T
    lo, hi = HEXA.omega_min**2, HEXA.omega_max**2
    unclipped = ((raw >= lo) & (raw <= hi)).all(axis=1)
    assert unclipped.any() and (~unclipped).any()
    head = r.achieved[:200]
    np.testing.assert_allclose(head[unclipped], limited[unclipped], atol=1e-9)
    assert r.saturated[:200][~unclipped].all()
    assert clamped.thrust_min == wca.thrust_min and clamped.thrust_max == wca.thrust_max


def test_settings_are_validated_and_shown():
    with pytest.raises(alloc.InvalidParameterError, match="yaw_reserve"):
        alloc.ClampedCCA(HEXA, yaw_reserve=-1.0)
    with pytest.raises(alloc.AllocError, match="yaw_reserve"):
        alloc.ClampedCCA(HEXA, yaw_reserve=HEXA.yaw_torque_max)
    with pytest.raises(alloc.InvalidParameterError, match="vehicle"):
        alloc.ClampedCCA("hexa")  # type: ignore[arg-type]
    c = alloc.ClampedCCA(HEXA, yaw_reserve=0.05)
    assert repr(c).startswith("ClampedCCA(Hexacopter(") and "yaw_reserve=0.05" in repr(c)
    assert c.yaw_reserve == 0.05 and c.vehicle == HEXA


def test_simulator_flies_it_by_name():
    r = sim.run_scenario("wind", "clamped-cca", duration=2.0, dt=2e-3)
    assert r.allocator == "clamped-cca" and not r.metrics["crashed"]
    w = r.rotor_speed
    assert (w >= HEXA.omega_min * (1 - 1e-9)).all() and (w <= HEXA.omega_max * (1 + 1e-9)).all()


def test_default_yaw_reserve_is_wcas():
    """Both default to the paper's reserve: the ablation differs from WCA only in its laws."""
    reserve = HEXA.paper_yaw_reserve
    assert alloc.ClampedCCA(HEXA).yaw_reserve == alloc.WCA(HEXA).yaw_reserve == reserve
    r = alloc.ClampedCCA(HEXA).allocate([30.0, 0.0, 0.0, 0.01])
    assert not r.yaw_limited and r.achieved[3] == pytest.approx(0.01, rel=1e-12)
