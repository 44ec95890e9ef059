"""The vectoring-rotor allocators: exactness, optimality, bounds on any input, errors."""

import json
import math

import numpy as np
import pytest
from scipy.optimize import minimize

import alloc
from alloc.table1 import producible_wrenches

PAPER = alloc.TiltRotorVehicle.nery_bezerra_santos()
ROTOR = PAPER.rotors[0]
F_MIN, F_MAX = ROTOR.kf * ROTOR.omega_min**2, ROTOR.kf * ROTOR.omega_max**2
TAN = math.tan(ROTOR.tilt_max)


def inside_convex_set(veh, rng, k, facets=None):
    """Wrenches `Γ x` with every rotor's thrust inside C_i (of the polygon if `facets`)."""
    rotors = veh.rotors
    reach = np.array(
        [r.kf * r.omega_max**2 * (math.cos(r.tilt_max / facets) if facets else 1) for r in rotors]
    )
    f_min = np.array([r.kf * r.omega_min**2 for r in rotors])
    tilt = rng.uniform(-1, 1, (k, len(rotors))) * np.array([r.tilt_max for r in rotors])
    lo = f_min / np.cos(tilt)
    f = lo + rng.uniform(0, 1, lo.shape) * np.maximum(reach - lo, 0)
    x = np.stack([-f * np.sin(tilt), f * np.cos(tilt)], axis=2).reshape(k, -1)
    return x @ veh.effectiveness_matrix.T


def assert_within_bounds(veh, omega, tilt, tol=1e-7):
    lo = np.array([r.omega_min for r in veh.rotors])
    hi = np.array([r.omega_max for r in veh.rotors])
    tmax = np.array([r.tilt_max for r in veh.rotors])
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(tilt))
    assert np.all(omega >= lo * (1 - tol)) and np.all(omega <= hi * (1 + tol))
    assert np.all(np.abs(tilt) <= tmax * (1 + tol))


@pytest.mark.parametrize("thrust_set,facets", [("soc", None), ("polytope", 4), ("polytope", 16)])
def test_producible_commands_are_solved_exactly(thrust_set, facets):
    U = inside_convex_set(PAPER, np.random.default_rng(1), 300, facets)
    qp = alloc.TiltAllocator(PAPER, thrust_set=thrust_set, facets=facets)
    b = qp.allocate_batch(U)
    assert np.all(b.status == "solved")
    scale = np.abs(U).max(axis=1, keepdims=True)
    assert np.all(np.abs(b.achieved - U) <= 1e-7 * scale)
    assert np.all(b.violations == 0)
    assert_within_bounds(PAPER, b.omega, b.tilt)


def reference_optimum(u, polytope_facets=None):
    """Problem 2 with SciPy's SLSQP, an independent solver."""
    gamma = PAPER.effectiveness_matrix
    n = PAPER.n
    cons = [{"type": "eq", "fun": lambda x: gamma @ x - u, "jac": lambda x: gamma}]
    for i in range(n):
        fy, fz = 2 * i, 2 * i + 1
        cons.append({"type": "ineq", "fun": lambda x, fy=fy, fz=fz: TAN * x[fz] - abs(x[fy])})
        cons.append({"type": "ineq", "fun": lambda x, fz=fz: x[fz] - F_MIN})
        if polytope_facets is None:
            cons.append(
                {"type": "ineq", "fun": lambda x, fy=fy, fz=fz: F_MAX**2 - x[fy] ** 2 - x[fz] ** 2}
            )
        else:
            half = ROTOR.tilt_max / polytope_facets
            for k in range(polytope_facets):
                phi = -ROTOR.tilt_max + (2 * k + 1) * half
                normal = np.array([-math.sin(phi), math.cos(phi)])
                cons.append(
                    {
                        "type": "ineq",
                        "fun": lambda x, fy=fy, fz=fz, nrm=normal, h=half: (
                            F_MAX * math.cos(h) - nrm @ x[[fy, fz]]
                        ),
                    }
                )
    x0 = np.linalg.pinv(gamma) @ u
    res = minimize(
        lambda x: x @ x,
        x0,
        jac=lambda x: 2 * x,
        constraints=cons,
        method="SLSQP",
        options={"ftol": 1e-14, "maxiter": 500},
    )
    assert res.success, res.message
    return res.x


@pytest.mark.parametrize("facets", [None, 6])
def test_optimum_matches_an_independent_solver(facets):
    U = inside_convex_set(PAPER, np.random.default_rng(2), 12, facets)
    qp = alloc.TiltAllocator(PAPER, thrust_set="polytope" if facets else "soc", facets=facets)
    for u in U:
        r = qp.allocate(u)
        x = reference_optimum(u, facets)
        ours = r.thrust.ravel()
        assert ours @ ours == pytest.approx(x @ x, rel=1e-5)
        np.testing.assert_allclose(ours, x, rtol=0, atol=1e-4 * np.abs(x).max())


def wild_wrenches(rng, k):
    typical = inside_convex_set(PAPER, rng, k) * rng.uniform(0.5, 3.0, (k, 1))
    extreme = rng.normal(0, 1, (k, 6)) * 10.0 ** rng.uniform(-9, 9, (k, 1))
    return np.where(rng.random((k, 1)) < 0.5, typical, extreme)


@pytest.mark.parametrize(
    "make",
    [
        lambda v: alloc.TiltAllocator(v, thrust_set="soc"),
        lambda v: alloc.TiltAllocator(v, thrust_set="polytope", facets=4),
        lambda v: alloc.TiltRelaxed(v),
        lambda v: alloc.TiltPseudoInverse(v),
    ],
    ids=["soc", "polytope", "relaxed", "pseudo-inverse"],
)
def test_any_command_respects_every_bound(make):
    U = wild_wrenches(np.random.default_rng(3), 10_000)
    b = make(PAPER).allocate_batch(U)
    assert_within_bounds(PAPER, b.omega, b.tilt)
    assert np.all(np.isfinite(b.achieved)) and np.all(np.isfinite(b.thrust))
    assert set(b.status) <= {"solved", "saturated"}, set(b.status)
    # Never beyond the true magnitude bound, and upright enough.
    magnitude = np.linalg.norm(b.thrust, axis=2)
    assert np.all(magnitude <= F_MAX * (1 + 1e-9))
    assert np.all(magnitude >= F_MIN * (1 - 1e-9))


def test_polytope_is_conservative():
    """The inscribed polygon never lets a thrust beyond the true bound, and costs reach."""
    U = wild_wrenches(np.random.default_rng(4), 1000)
    for facets in (1, 2, 4, 8):
        b = alloc.TiltAllocator(PAPER, thrust_set="polytope", facets=facets).allocate_batch(U)
        raw = np.linalg.norm(b.thrust, axis=2)
        assert np.all(raw <= F_MAX * (1 + 1e-9))
        assert np.all(b.violations == 0)


def test_saturated_commands_keep_torque_first():
    u = np.array([30.0, 0.0, 30.0, 0.2, -0.1, 0.05])  # far beyond the lateral force available
    r = alloc.TiltAllocator(PAPER).allocate(u)
    assert r.status == "saturated"
    torque_err = np.linalg.norm(r.achieved[3:] - u[3:])
    force_err = np.linalg.norm(r.achieved[:3] - u[:3])
    assert torque_err < 0.05 * force_err
    assert_within_bounds(PAPER, r.omega, r.tilt)


@pytest.mark.parametrize("n", [4, 6, 8])
def test_regular_layouts(n):
    veh = alloc.TiltRotorVehicle.regular(
        n=n, arm=0.3, kf=2e-5, kt=4e-7, omega_min=80.0, omega_max=600.0, tilt_max=1.0
    )
    U = inside_convex_set(veh, np.random.default_rng(n), 100)
    b = alloc.TiltAllocator(veh).allocate_batch(U)
    assert np.all(b.status == "solved")
    assert b.omega.shape == (100, n) and b.thrust.shape == (100, n, 2)
    assert np.all(np.abs(b.achieved - U) <= 1e-7 * np.abs(U).max(axis=1, keepdims=True))


def test_irregular_layout_with_per_rotor_limits():
    rng = np.random.default_rng(7)
    rotors = []
    for i, psi in enumerate([0.0, 1.0, 2.2, 3.3, 4.1, 5.5, 6.0]):
        rotors.append(
            alloc.Rotor(
                [0.2 * math.cos(psi), 0.35 * math.sin(psi), rng.uniform(-0.05, 0.05)],
                spin=(-1) ** i,
                kf=rng.uniform(1.5e-5, 3e-5),
                kt=rng.uniform(3e-7, 6e-7),
                omega_min=rng.uniform(50, 120),
                omega_max=rng.uniform(450, 700),
                tilt_max=rng.uniform(0.5, 1.3),
            )
        )
    veh = alloc.TiltRotorVehicle(rotors)
    U = inside_convex_set(veh, rng, 200)
    b = alloc.TiltAllocator(veh).allocate_batch(U)
    assert np.all(b.status == "solved")
    assert_within_bounds(veh, b.omega, b.tilt)
    b = alloc.TiltAllocator(veh).allocate_batch(U * 5)  # mostly beyond reach
    assert "saturated" in set(b.status)
    assert_within_bounds(veh, b.omega, b.tilt)


def test_weights_and_smoothing():
    u = inside_convex_set(PAPER, np.random.default_rng(8), 1)[0]
    plain = alloc.TiltAllocator(PAPER).allocate(u)
    heavy = alloc.TiltAllocator(PAPER, rotor_weights=[10, 1, 1, 1, 1, 1]).allocate(u)
    # Weighting rotor 1 moves thrust off it.
    assert np.linalg.norm(heavy.thrust[0]) < np.linalg.norm(plain.thrust[0])
    # Smoothing adds λ|x − x_prev|²: after the same first command, the step to a second
    # one is shorter than without it, and both still produce their commands.
    u2 = u * np.array([1, 1, 1.1, 1, 1, 1])
    steps = []
    for smoothing in (0.0, 5.0):
        qp = alloc.TiltAllocator(PAPER, smoothing=smoothing)
        first, second = qp.allocate(u), qp.allocate(u2)
        assert first.status == second.status == "solved"
        np.testing.assert_allclose(second.achieved, u2, atol=1e-6)
        steps.append(np.linalg.norm(second.thrust - first.thrust))
    assert steps[1] < steps[0]


def test_bad_input_and_state_intact():
    qp = alloc.TiltAllocator(PAPER, smoothing=1.0)
    u = inside_convex_set(PAPER, np.random.default_rng(9), 1)[0]
    qp.allocate(u)
    with pytest.raises(alloc.NonFiniteInputError):
        qp.allocate([0, 0, math.nan, 0, 0, 0])
    U = np.tile(u, (4, 1))
    U[2, 4] = math.inf
    with pytest.raises(alloc.NonFiniteInputError, match="row 2, component 4"):
        qp.allocate_batch(U)
    with pytest.raises(alloc.InvalidInputError, match=r"shape \(6,\)"):
        qp.allocate([0, 0, 1])
    with pytest.raises(alloc.InvalidInputError, match=r"shape \(k, 6\)"):
        qp.allocate_batch(np.zeros((3, 4)))
    # The failed calls changed nothing: the same command gives the same answer.
    fresh = alloc.TiltAllocator(PAPER, smoothing=1.0)
    fresh.allocate(u)
    np.testing.assert_array_equal(qp.allocate(u).thrust, fresh.allocate(u).thrust)
    for kwargs in (
        {"thrust_set": "box"},
        {"thrust_set": "polytope", "facets": 0},
        {"rotor_weights": [1, 2]},
        {"smoothing": -1.0},
        {"tolerance": 0.0},
        {"max_iter": 0},
        {"wrench_weights": [1, 1, 1, 1, 1, -1]},
    ):
        with pytest.raises(alloc.InvalidParameterError):
            alloc.TiltAllocator(PAPER, **kwargs)


def test_table1_runs(tmp_path):
    from alloc.__main__ import main

    out = tmp_path / "t1.json"
    assert main(["table1", "--samples", "40", "--seed", "3", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert set(data) == {"proposed-soc", "proposed-polytope", "pseudo-inverse", "relaxed"}
    for entry in data.values():
        assert {"violations", "force_error", "torque_error", "max_time_s", "mean_time_s"} <= set(
            entry
        )
    assert data["proposed-soc"]["violations"] == data["relaxed"]["violations"] == 0
    assert data["proposed-soc"]["force_error"] < 1e-9
    # The sampled wrenches are producible by construction.
    U = producible_wrenches(PAPER, 40, 3)
    assert U.shape == (40, 6)


def test_bench_quick_runs(tmp_path):
    from alloc.__main__ import main

    assert main(["bench", "--quick", "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "bench.json").read_text())
    assert {"hexa_single", "hexa_batch", "tilt_peers", "tilt_rotor_count"} <= set(data)
    rows = data["multirotor_single"]
    pinv = [r for r in rows if r["method"] == "PseudoInverse"]
    assert len(pinv) == 2 and all(r["ratio_pinv"] == 1.0 for r in pinv)
    assert {r["rows"] for r in data["multirotor_batch"]} == {1_000, 10_000}
    assert (tmp_path / "bench.png").stat().st_size > 10_000
