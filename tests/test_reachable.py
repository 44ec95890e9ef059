"""The attainable sets against linear programs over the rotor limits."""

import math

import numpy as np
import pytest
from scipy.optimize import linprog

import alloc

DIRECTIONS = [(math.cos(t), math.sin(t)) for t in np.linspace(0, 2 * math.pi, 24, endpoint=False)]


def support_lp(hexa, thrust, d, yaw_free=False):
    """max d·(L, M) over Ω in the rotor box with A Ω = (T, ·, ·, 0) (N free if `yaw_free`)."""
    a = hexa.allocation_matrix
    rows = [0] if yaw_free else [0, 3]
    res = linprog(
        -(d[0] * a[1] + d[1] * a[2]),
        A_eq=a[rows],
        b_eq=[thrust, 0.0][: len(rows)],
        bounds=[(hexa.omega_min**2, hexa.omega_max**2)] * 6,
        method="highs",
    )
    assert res.status == 0
    return -res.fun


def support_hexagon(vertices, d):
    return max(d[0] * x + d[1] * y for x, y in vertices)


@pytest.mark.parametrize("frac", [0.02, 0.1, 0.2, 0.3, 0.45, 0.5, 0.55, 0.7, 0.8, 0.9, 0.98])
def test_wca_hexagon_is_the_physical_set_at_zero_yaw(hexa, frac):
    t = hexa.thrust_min + frac * (hexa.thrust_max - hexa.thrust_min)
    vertices = alloc.reachable(hexa, t, yaw_reserve=0.0).wca_vertices
    for d in DIRECTIONS:
        lp = support_lp(hexa, t, d)
        assert support_hexagon(vertices, d) == pytest.approx(lp, rel=1e-7, abs=1e-9)


def test_cca_roll_is_two_thirds_in_the_outer_thrust_ranges(hexa):
    t_min, t_max = hexa.thrust_min, hexa.thrust_max
    t2, t4 = (2 * t_min + t_max) / 3, (t_min + 2 * t_max) / 3
    for t in [*np.linspace(t_min, t2, 6)[1:], *np.linspace(t4, t_max, 6)[:-1]]:
        r = alloc.reachable(hexa, t, yaw_reserve=0.0)
        assert r.cca_l_max / support_lp(hexa, t, (1, 0)) == pytest.approx(2 / 3, rel=1e-7)
    t_mid = (t_min + t_max) / 2
    r = alloc.reachable(hexa, t_mid, yaw_reserve=0.0)
    assert r.cca_l_max == pytest.approx(r.wca_l_max, rel=1e-12)


def test_cca_pitch_against_the_physical_range(hexa):
    """Fig. 6 compares CCA's pitch with the physical one, yaw torque allowed.

    The paper says 75 % throughout [T1, T5] and 50 % outside. We find 3/4 at T_mid and
    1/2 below T1 = (5 T_min + T_max)/6 and above T5 = (T_min + 5 T_max)/6, as printed, but
    in between the ratio rises from 1/2 at T1 to 3/4 at T_mid (2/3 half-way), so "always
    75 %" holds only at T_mid.
    """
    t_min, t_max = hexa.thrust_min, hexa.thrust_max
    t1, t5, t_mid = (5 * t_min + t_max) / 6, (t_min + 5 * t_max) / 6, (t_min + t_max) / 2

    def ratio(t):
        return alloc.reachable(hexa, t, yaw_reserve=0.0).cca_m_max / support_lp(
            hexa, t, (0, 1), yaw_free=True
        )

    assert ratio(t_mid) == pytest.approx(3 / 4, rel=1e-7)
    for t in [*np.linspace(t_min, t1, 5)[1:], *np.linspace(t5, t_max, 5)[:-1]]:
        assert ratio(t) == pytest.approx(1 / 2, rel=1e-7)
    assert ratio((t1 + t_mid) / 2) == pytest.approx(2 / 3, rel=1e-7)


def test_sizes_and_limits(hexa):
    t_mid = (hexa.thrust_min + hexa.thrust_max) / 2
    r = alloc.reachable(hexa, t_mid, yaw_reserve=0.0)
    # At T_mid the two hexagons coincide (Section V-E1, remark).
    np.testing.assert_allclose(r.wca_vertices, r.cca_vertices, rtol=1e-12)
    assert r.wca_m_max == pytest.approx(hexa.arm / 4 * (hexa.thrust_max - hexa.thrust_min))
    for t in [0.0, -1.0, hexa.thrust_min * 0.99, hexa.thrust_max * 1.01]:
        r = alloc.reachable(hexa, t, yaw_reserve=0.0)
        assert (r.alpha, r.beta, r.wca_l_max, r.cca_m_max) == (0, 0, 0, 0)
    with_reserve = alloc.reachable(hexa, t_mid, yaw_reserve=0.2)
    assert with_reserve.wca_l_max < alloc.reachable(hexa, t_mid, yaw_reserve=0.0).wca_l_max
