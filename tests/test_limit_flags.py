"""Safe defaults and limit flags of the hexacopter allocators, from their definitions.

WCA's default keeps the paper's yaw reserve; every result says which axis of `[T, L, M, N]`
was not delivered (`thrust_limited`, `torque_limited`, `yaw_limited`, `saturated` their
union), beyond `LIMIT_TOLERANCE` times the axis's reach.
"""

import numpy as np
import pytest

import alloc
from alloc import sim
from conftest import wild_commands

FLAGS = ("thrust_limited", "torque_limited", "yaw_limited", "saturated")


def flags(r):
    return tuple(bool(getattr(r, f)) for f in FLAGS)


def test_default_wca_keeps_the_papers_yaw_reserve(hexa):
    wca = alloc.WCA(hexa)
    assert wca.yaw_reserve == hexa.paper_yaw_reserve == sim.wca_yaw_reserve(hexa)
    # The reading of "5 % of the total thrust": a thrust margin of 5 % of T_max at each end.
    assert wca.thrust_max == pytest.approx(0.95 * hexa.thrust_max, rel=1e-12)
    assert wca.thrust_min == pytest.approx(hexa.thrust_min + 0.05 * hexa.thrust_max, rel=1e-12)
    assert wca.yaw_reserve == pytest.approx(0.0552, abs=5e-5)  # Table 1 (docs/conventions.md)
    # The example: yaw is produced up to the reserve, and within it exactly.
    assert wca.allocate([30, 0, 0, 0.1]).achieved[3] == pytest.approx(wca.yaw_reserve, rel=1e-12)
    r = wca.allocate([30, 0, 0, 0.02])
    assert r.achieved[3] == pytest.approx(0.02, rel=1e-12) and not r.saturated


def test_no_yaw_reserve_is_an_explicit_choice(hexa):
    wca = alloc.WCA(hexa, yaw_reserve=0.0)
    assert wca.thrust_max == hexa.thrust_max
    r = wca.allocate([30, 0, 0, 0.1])
    assert r.achieved[3] == 0 and flags(r) == (False, False, True, True)
    # Rounding noise on N is not a limit.
    assert flags(wca.allocate([30, 0, 0, 1e-15])) == (False,) * 4


def test_reachable_defaults_to_the_same_reserve(hexa):
    default = alloc.reachable(hexa, 30.0)
    explicit = alloc.reachable(hexa, 30.0, yaw_reserve=hexa.paper_yaw_reserve)
    assert (default.alpha, default.beta, default.wca_l_max) == (
        explicit.alpha,
        explicit.beta,
        explicit.wca_l_max,
    )
    assert alloc.reachable(hexa, 30.0, yaw_reserve=0.0).alpha > default.alpha


def test_axis_reach_is_the_largest_producible_magnitude(hexa):
    a = hexa.allocation_matrix
    lo, hi = a * hexa.omega_min**2, a * hexa.omega_max**2
    np.testing.assert_allclose(hexa.axis_reach, np.maximum(lo, hi).sum(axis=1), rtol=1e-14)
    assert hexa.axis_reach[3] == pytest.approx(hexa.yaw_torque_max, rel=1e-14)


@pytest.mark.parametrize("mode", ["interpolated", "edge"])
def test_wca_flags_name_the_limit_that_acted(hexa, mode):
    wca = alloc.WCA(hexa, mode=mode)
    t = 0.5 * (wca.thrust_min + wca.thrust_max)
    reach = alloc.reachable(hexa, t)
    inside = [t, 0.5 * reach.wca_l_max, 0.0, 0.5 * wca.yaw_reserve]
    assert flags(wca.allocate(inside)) == (False,) * 4
    assert flags(wca.allocate([wca.thrust_max + 5, 0, 0, 0])) == (True, False, False, True)
    assert flags(wca.allocate([wca.thrust_min - 1, 0, 0, 0])) == (True, False, False, True)
    assert flags(wca.allocate([t, 2 * reach.wca_l_max, 0, 0])) == (False, True, False, True)
    assert flags(wca.allocate([t, 0, -2 * reach.wca_m_max, 0])) == (False, True, False, True)
    assert flags(wca.allocate([t, 0, 0, -3 * wca.yaw_reserve])) == (False, False, True, True)
    assert wca.plan([t, 0, 0, -3 * wca.yaw_reserve]).reduced


def test_flag_tolerance_is_relative_to_the_axis_reach(hexa):
    wca = alloc.WCA(hexa)
    step = alloc.LIMIT_TOLERANCE * hexa.axis_reach[0]
    # Clamped by less than the tolerance: delivered to within it, not a limit.
    r = wca.allocate([wca.thrust_max + 0.5 * step, 0, 0, 0])
    assert r.achieved[0] == pytest.approx(wca.thrust_max, rel=1e-14) and not r.saturated
    assert wca.allocate([wca.thrust_max + 2 * step, 0, 0, 0]).thrust_limited


def test_cca_flags_compare_the_achieved_wrench(hexa):
    cca = alloc.CCA(hexa)
    t = 0.5 * (hexa.thrust_min + hexa.thrust_max)
    assert flags(cca.allocate([t, 0.5, -0.5, 0.05])) == (False,) * 4
    # Every rotor clipped at omega_max: only the thrust is missed.
    assert flags(cca.allocate([1.2 * hexa.thrust_max, 0, 0, 0])) == (True, False, False, True)
    # At the middle thrust a yaw beyond reach clips the rotors symmetrically: only N is missed.
    r = cca.allocate([t, 0, 0, 2 * hexa.yaw_torque_max])
    assert flags(r) == (False, False, True, True)
    assert r.achieved[0] == pytest.approx(t, rel=1e-12)
    assert cca.allocate([t, 3 * hexa.axis_reach[1], 0, 0]).torque_limited


@pytest.mark.parametrize(
    "allocator",
    [
        lambda h: alloc.WCA(h),
        lambda h: alloc.WCA(h, yaw_reserve=0.0, mode="edge"),
        lambda h: alloc.CCA(h),
    ],
)
def test_batch_flags_equal_single_calls_row_by_row(hexa, allocator):
    a = allocator(hexa)
    hover = np.tile([30.0, 0.0, 0.0, 0.0], (9, 1))
    v = np.vstack([wild_commands(np.random.default_rng(5), 203), hover])
    b = a.allocate_batch(v)
    singles = np.array([flags(a.allocate(row)) for row in v])
    np.testing.assert_array_equal(np.column_stack([getattr(b, f) for f in FLAGS]), singles)
    np.testing.assert_array_equal(b.saturated, b.thrust_limited | b.torque_limited | b.yaw_limited)
    assert singles[:, :3].any(axis=0).all() and not singles[-len(hover) :].any()
    # A flag is a field: alone, it equals the full batch's.
    for f in FLAGS:
        part = a.allocate_batch(v, fields=(f,))
        np.testing.assert_array_equal(getattr(part, f), getattr(b, f))
        assert part.achieved is None


def test_a_default_reserve_too_large_for_the_vehicle_is_refused_clearly():
    # omega_min² > 0.9 omega_max²: a 5 % margin at each end leaves no thrust range.
    narrow = alloc.Hexacopter(mu=1e-5, kappa=2e-7, arm=0.25, omega_min=480.0, omega_max=500.0)
    for make in (
        lambda **k: alloc.WCA(narrow, **k),
        lambda **k: alloc.reachable(narrow, 14.5, **k),
    ):
        with pytest.raises(alloc.InvalidParameterError, match=r"default yaw_reserve.*for none"):
            make()
        assert make(yaw_reserve=0.0) is not None
