"""WLS and Prioritized from Python, against independent solvers: scipy's bounded least
squares (BVLS) for WLS, and the three stages of the lexicographic optimum written here as
linear programs for scipy's HiGHS, on random commands for quad, hex and octo."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from scipy.optimize import linprog, lsq_linear

import alloc

ROTOR = dict(arm=0.25, kf=1e-5, km=2e-7, omega_min=100.0, omega_max=900.0)


def vehicles() -> dict[str, alloc.Multirotor]:
    return {
        "quad": alloc.Multirotor.quad_x(**ROTOR),
        "hex": alloc.Multirotor.hex_x(**ROTOR),
        "octo": alloc.Multirotor.octo_x(**ROTOR),
        "table1": alloc.Multirotor.from_hexacopter(alloc.Hexacopter.ducard_hua_2023()),
    }


def reach(veh: alloc.Multirotor) -> np.ndarray:
    bound = np.maximum(np.abs(veh.lower), np.abs(veh.upper))
    return np.abs(veh.effectiveness) @ bound


def commands(veh: alloc.Multirotor, k: int, seed: int) -> np.ndarray:
    """Thrust from below zero to beyond the range, torques up to 1.5 of their reach."""
    rng = np.random.default_rng(seed)
    r = reach(veh)
    v = rng.uniform(-1.0, 1.0, (k, 4)) * r
    v[:, 0] = rng.uniform(-0.1, 1.1, k) * r[0]
    v[:, 1:] *= rng.choice([0.2, 0.6, 1.5], (k, 1))
    return v


def lexicographic(veh: alloc.Multirotor, v: np.ndarray) -> np.ndarray:
    """The wrench of the lexicographic optimum, stage by stage with HiGHS, on inputs
    scaled to [0, 1] and rows scaled to their reach; each stage's optimum is held to 1e-9."""
    a, lo, hi = veh.effectiveness, veh.lower, veh.upper
    span = hi - lo
    r = reach(veh)
    g = a * span / r[:, None]  # scaled rows: w(x) = g x + base
    base = a @ lo / r
    t = v / r - base  # targets in scaled rows, relative to x = 0
    n = veh.n
    box = [(0.0, 1.0)] * n
    hold = 1e-9

    def solve(c, a_ub, b_ub, a_eq=None, b_eq=None, extra=(None, None)):
        res = linprog(
            c, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq, bounds=[*box, extra], method="highs"
        )
        assert res.status == 0, res.message
        return res

    def epigraph(row):  # rows for |g_row x − t_row| ≤ e, e the last variable
        return [[*g[row], -1.0], [*-g[row], -1.0]], [t[row], -t[row]]

    def held(row, value):  # |g_row x − value| ≤ hold
        return [[*g[row], 0.0], [*-g[row], 0.0]], [value + hold, -value + hold]

    # Stage 1: least |T − T̂|.
    rows, rhs = epigraph(0)
    x = solve([0.0] * n + [1.0], rows, rhs, extra=(0.0, None)).x[:n]
    t_star = g[0] @ x
    # Stage 2: largest λ ∈ [0, 1] with (L, M) = λ (L̂, M̂).
    rows, rhs = held(0, t_star)
    eq = [[*g[1], -v[1] / r[1]], [*g[2], -v[2] / r[2]]]
    res = linprog(
        [0.0] * n + [-1.0],
        A_ub=rows,
        b_ub=rhs,
        A_eq=eq,
        b_eq=[-base[1], -base[2]],
        bounds=[*box, (0.0, 1.0)],
        method="highs",
    )
    if res.status == 0 and np.hypot(v[1], v[2]) > 0:
        lam = res.x[n]
        lm = (lam * v[1] / r[1] - base[1], lam * v[2] / r[2] - base[2])
    else:  # no λ feasible: the closest (L, M) in the ∞-norm
        r1, b1 = epigraph(1)
        r2, b2 = epigraph(2)
        x = solve([0.0] * n + [1.0], rows + r1 + r2, rhs + b1 + b2, extra=(0.0, None)).x[:n]
        lm = (g[1] @ x, g[2] @ x)
    # Stage 3: least |N − N̂|.
    rows = held(0, t_star)[0] + held(1, lm[0])[0] + held(2, lm[1])[0]
    rhs = held(0, t_star)[1] + held(1, lm[0])[1] + held(2, lm[1])[1]
    r3, b3 = epigraph(3)
    x = solve([0.0] * n + [1.0], rows + r3, rhs + b3, extra=(0.0, None)).x[:n]
    return a @ (lo + span * x)


@pytest.mark.parametrize("name", ["quad", "hex", "octo", "table1"])
def test_prioritized_is_the_lexicographic_optimum(name: str) -> None:
    veh = vehicles()[name]
    p = alloc.Prioritized(veh)
    r = reach(veh)
    for v in commands(veh, 12, seed=len(name)):
        got = p.allocate(v)
        assert np.all(got.u >= veh.lower) and np.all(got.u <= veh.upper)
        expected = lexicographic(veh, v)
        np.testing.assert_allclose(
            got.achieved / r, expected / r, rtol=0, atol=2e-6, err_msg=f"{v}"
        )


@pytest.mark.parametrize("name", ["quad", "hex", "octo"])
def test_prioritized_produces_what_the_pseudo_inverse_produces_and_keeps_direction(
    name: str,
) -> None:
    veh = vehicles()[name]
    p, pinv = alloc.Prioritized(veh), alloc.PseudoInverse(veh)
    r = reach(veh)
    cmds = commands(veh, 80, seed=3)
    ours, theirs = p.allocate_batch(cmds), pinv.allocate_batch(cmds)
    produced = ~theirs.saturated
    assert produced.any() and (~produced).any()
    np.testing.assert_allclose(ours.achieved[produced] / r, cmds[produced] / r, atol=1e-9)
    assert not ours.saturated[produced].any()
    # (L, M) = λ (L̂, M̂) with λ ∈ [0, 1]: cross product 0, 0 ≤ λ ≤ 1.
    lm, lm_hat = ours.achieved[:, 1:3] / r[1:3], cmds[:, 1:3] / r[1:3]
    cross = lm[:, 0] * lm_hat[:, 1] - lm[:, 1] * lm_hat[:, 0]
    assert np.all(np.abs(cross) <= 1e-6 * np.linalg.norm(lm_hat, axis=1))
    lam = np.sum(lm * lm_hat, axis=1) / np.sum(lm_hat**2, axis=1)
    assert np.all(lam >= -1e-6) and np.all(lam <= 1 + 1e-6)


def test_wls_is_bounded_least_squares() -> None:
    """With an explicit γ, WLS is min |[Wv A; γ Wu] u − [Wv v; γ Wu u_pref]| on the box,
    which scipy's BVLS solves independently (on rows and inputs scaled to O(1))."""
    veh = vehicles()["hex"]
    r = reach(veh)
    wv = 1.0 / r * np.array([100.0, 10.0, 10.0, 1.0])
    wu = np.linspace(1.0, 2.0, veh.n)
    u_pref = veh.lower + 0.3 * (veh.upper - veh.lower)
    gamma = 1e-3 / (veh.upper[0] - veh.lower[0])
    wls = alloc.WLS(veh, wv, wu, u_pref=u_pref, gamma=gamma)
    span = veh.upper - veh.lower
    for v in commands(veh, 25, seed=5):
        got = wls.allocate(v)
        m = np.vstack([wv[:, None] * veh.effectiveness, gamma * np.diag(wu / wu.min())]) * span
        rhs = np.concatenate([wv * v, gamma * wu / wu.min() * u_pref])
        rhs = rhs - m @ (veh.lower / span)
        ref = lsq_linear(m, rhs, bounds=(0.0, 1.0), method="bvls", tol=1e-14)
        np.testing.assert_allclose((got.u - veh.lower) / span, ref.x, atol=1e-6, err_msg=f"{v}")


def test_wls_honours_per_call_bounds_and_warm_starts_to_the_same_answer() -> None:
    veh = vehicles()["quad"]
    wv = 1.0 / reach(veh) * np.array([100.0, 10.0, 10.0, 1.0])
    warm = alloc.WLS(veh, wv, np.ones(4))
    upper = veh.lower + 0.6 * (veh.upper - veh.lower)
    for v in commands(veh, 30, seed=9):
        got = warm.allocate(v, upper=upper)
        cold = alloc.WLS(veh, wv, np.ones(4)).allocate(v, upper=upper)
        assert np.all(got.u <= upper) and np.all(got.u >= veh.lower)
        np.testing.assert_allclose(got.u, cold.u, rtol=1e-7, atol=1e-9 * veh.upper[0])


def test_wls_settings_are_checked_and_named() -> None:
    veh = vehicles()["quad"]
    with pytest.raises(alloc.InvalidParameterError, match="wv"):
        alloc.WLS(veh, wu=np.ones(4))
    with pytest.raises(alloc.InvalidInputError, match="wv has length 3"):
        alloc.WLS(veh, [1.0, 1.0, 1.0], np.ones(4))
    with pytest.raises(alloc.InvalidParameterError, match=r"wu\[2\] = -1"):
        alloc.WLS(veh, np.ones(4), [1.0, 1.0, -1.0, 1.0])
    with pytest.raises(alloc.InvalidParameterError, match="gamma"):
        alloc.WLS(veh, np.ones(4), np.ones(4), gamma=0.0)
    with pytest.raises(alloc.InvalidParameterError, match="max_iter"):
        alloc.WLS(veh, np.ones(4), np.ones(4), max_iter=0)
    with pytest.raises(alloc.InvalidInputError, match="u_pref has length 2"):
        alloc.WLS(veh, np.ones(4), np.ones(4), u_pref=[1.0, 2.0])


def test_both_pickle_with_their_settings() -> None:
    veh = vehicles()["quad"]
    wls = alloc.WLS(veh, np.ones(4), np.arange(1.0, 5.0), gamma=0.5, max_iter=7)
    again = pickle.loads(pickle.dumps(wls))
    assert repr(again) == repr(wls)
    v = [16.0, 0.3, -0.2, 0.1]
    np.testing.assert_array_equal(
        again.allocate(v).u,
        alloc.WLS(*wls.__getnewargs_ex__()[0], **wls.__getnewargs_ex__()[1]).allocate(v).u,
    )
    p = alloc.Prioritized(veh)
    p.set_effectiveness([1.0, 1.0, 0.5, 1.0])
    q = pickle.loads(pickle.dumps(p))
    assert q.effectiveness == [1.0, 1.0, 0.5, 1.0]
    np.testing.assert_allclose(q.allocate(v).achieved, p.allocate(v).achieved, atol=1e-9)


def test_a_failed_rotor_keeps_thrust_in_both() -> None:
    veh = vehicles()["hex"]
    v = np.array([0.4 * reach(veh)[0], 0.0, 0.0, 0.0])
    for a in (
        alloc.Prioritized(veh),
        alloc.WLS(veh, 1.0 / reach(veh) * [100, 10, 10, 1], np.ones(6)),
    ):
        a.set_effectiveness([1.0, 0.0, 1.0, 1.0, 1.0, 1.0])
        got = a.allocate(v)
        assert abs(got.achieved[0] - v[0]) <= 1e-3 * v[0]
        assert np.all(np.isfinite(got.u))
