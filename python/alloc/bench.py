"""`python -m alloc bench`: timings from Python, each with its ratio to a baseline measured
in the same run, written to a markdown table and a JSON file.

Peers: the NumPy reference of this package, the least a NumPy user would write
(`pinv @ v`, then clip), Clarabel's own Python bindings on the same vectoring-rotor program
built once with only `b` updated, cvxpy with a parametrised problem, and for the polytope
program DAQP (cold, as its Python API solves), OSQP (set up once, warm), ProxQP (dense, set
up once) and, if installed by hand, quadprog (GPL: never a dependency). The general
multirotor methods: `alloc.bench_multirotor`.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import alloc
from alloc import bench_multirotor, reference
from alloc.table1 import producible_wrenches


def _per_call(f: Callable[[Any], Any], inputs: list[Any], repeat: int) -> np.ndarray:
    """Nanoseconds of each call, over `repeat` passes of `inputs`."""
    times = []
    for _ in range(repeat):
        for x in inputs:
            t = time.perf_counter_ns()
            f(x)
            times.append(time.perf_counter_ns() - t)
    return np.array(times, dtype=float)


def _best(f: Callable[[], Any], repeat: int) -> float:
    """Best wall time of `repeat` runs, s."""
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def hexa_single(k: int = 2000, repeat: int = 5) -> list[dict[str, Any]]:
    hexa = alloc.Hexacopter.ducard_hua_2023()
    veh = reference.Vehicle.of(hexa)
    p = np.linalg.pinv(hexa.allocation_matrix)
    lo, hi = hexa.omega_min**2, hexa.omega_max**2
    rng = np.random.default_rng(0)
    commands = [
        np.array([rng.uniform(5, 60), *rng.normal(0, 2, 2), rng.normal(0, 0.05)]) for _ in range(k)
    ]
    wca = alloc.WCA(hexa, yaw_reserve=0.05)
    cca = alloc.CCA(hexa)
    rows = [
        ("NumPy pinv @ v, clip, sqrt (baseline)", lambda v: np.sqrt(np.clip(p @ v, lo, hi))),
        ("alloc.WCA.allocate", wca.allocate),
        ("alloc.CCA.allocate", cca.allocate),
        ("NumPy reference WCA", lambda v: reference.wca(veh, v, yaw_reserve=0.05)),
    ]
    out = []
    base = None
    for name, f in rows:
        reps = 1 if "reference" in name else repeat
        t = _per_call(f, commands, reps)
        med = float(np.median(t))
        base = base or med
        out.append(
            {
                "method": name,
                "median_ns": med,
                "p99_ns": float(np.percentile(t, 99)),
                "ratio": med / base,
            }
        )
    return out


def hexa_batch(
    sizes: tuple[int, ...] = (1_000, 10_000, 100_000, 1_000_000),
) -> list[dict[str, Any]]:
    hexa = alloc.Hexacopter.ducard_hua_2023()
    p = np.linalg.pinv(hexa.allocation_matrix).T.copy()
    lo, hi = hexa.omega_min**2, hexa.omega_max**2
    wca = alloc.WCA(hexa, yaw_reserve=0.05)
    cca = alloc.CCA(hexa)
    out = []
    for k in sizes:
        rng = np.random.default_rng(k)
        V = np.column_stack(
            [rng.uniform(5, 60, k), rng.normal(0, 2, (k, 2)), rng.normal(0, 0.05, k)]
        )
        repeat = max(3, min(50, 2_000_000 // k))
        reused = wca.allocate_batch(V)

        def numpy_minimal(V: np.ndarray = V) -> Any:
            return np.sqrt(np.clip(V @ p, lo, hi))

        def fresh(V: np.ndarray = V) -> Any:
            return wca.allocate_batch(V)

        def reuse(V: np.ndarray = V, into: alloc.BatchAllocation = reused) -> Any:
            return wca.allocate_batch(V, out=into)

        def speeds_only(V: np.ndarray = V) -> Any:
            return wca.allocate_batch(V, fields=("omega",))

        def classical(V: np.ndarray = V) -> Any:
            return cca.allocate_batch(V)

        base, ours, into, omega_only, cca_s = (
            _best(f, repeat) for f in (numpy_minimal, fresh, reuse, speeds_only, classical)
        )
        out.append(
            {
                "rows": k,
                "cca_s": cca_s,
                "numpy_pinv_clip_s": base,
                "wca_s": ours,
                "wca_out_s": into,
                "wca_omega_s": omega_only,
                "speedup_omega_vs_numpy": base / omega_only,
                "wca_ns_per_row": ours / k * 1e9,
                "wca_out_ns_per_row": into / k * 1e9,
                "speedup_vs_numpy": base / ours,
                "speedup_out_vs_numpy": base / into,
            }
        )
    # The NumPy reference, row by row, on the smallest batch only (it is slow on purpose).
    k = sizes[0]
    rng = np.random.default_rng(k)
    V = np.column_stack([rng.uniform(5, 60, k), rng.normal(0, 2, (k, 2)), rng.normal(0, 0.05, k)])
    veh = reference.Vehicle.of(hexa)
    t = _best(lambda: reference.batch(reference.wca, veh, V, yaw_reserve=0.05), 1)
    out[0]["reference_s"] = t
    return out


def exact_program(vehicle: alloc.TiltRotorVehicle) -> tuple[Any, ...]:
    """Problem 2 with the exact cone, as `TiltAllocator` builds it, for Clarabel-Python."""
    from scipy import sparse

    gamma = vehicle.effectiveness_matrix
    n = vehicle.n
    rows, b = [gamma], [np.zeros(6)]
    lin = []
    lin_b = []
    for i, r in enumerate(vehicle.rotors):
        t = math.tan(r.tilt_max)
        for a, bound in (([1, -t], 0.0), ([-1, -t], 0.0), ([0, -1], -r.kf * r.omega_min**2)):
            row = np.zeros(2 * n)
            row[2 * i : 2 * i + 2] = a
            lin.append(row)
            lin_b.append(bound)
    soc, soc_b = [], []
    for i, r in enumerate(vehicle.rotors):
        block = np.zeros((3, 2 * n))
        block[1, 2 * i], block[2, 2 * i + 1] = -1, -1
        soc.append(block)
        soc_b += [r.kf * r.omega_max**2, 0.0, 0.0]
    a_mat = sparse.csc_matrix(np.vstack([*rows, np.array(lin), *soc]))
    b_vec = np.concatenate([*b, lin_b, soc_b])
    p_mat = sparse.csc_matrix(2 * np.eye(2 * n))
    return p_mat, np.zeros(2 * n), a_mat, b_vec, n


def tilt_peers(samples: int = 1000, repeat: int = 3) -> list[dict[str, Any]]:
    vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    wrenches = list(producible_wrenches(vehicle, samples, seed=1))
    rows: list[tuple[str, Callable[[Any], Any]]] = []
    try:
        import clarabel

        p_mat, q, a_mat, b_vec, n = exact_program(vehicle)
        cones = [clarabel.ZeroConeT(6), clarabel.NonnegativeConeT(3 * n)] + [
            clarabel.SecondOrderConeT(3)
        ] * n
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.presolve_enable = False
        solver = clarabel.DefaultSolver(p_mat, q, a_mat, b_vec, cones, settings)
        b = b_vec.copy()

        def clarabel_solve(u: np.ndarray) -> Any:
            b[:6] = u
            solver.update(b=b)
            return solver.solve()

        rows.append(("Clarabel-Python, built once, b updated (baseline)", clarabel_solve))
    except ImportError:
        pass
    qp = alloc.TiltAllocator(vehicle)
    qp_only = alloc.TiltAllocator(vehicle, shortcut=False)
    rows += [
        ("alloc.TiltAllocator (soc)", qp.allocate),
        ("alloc.TiltAllocator (soc, shortcut off)", qp_only.allocate),
    ]
    try:
        import cvxpy as cp

        n = vehicle.n
        x, u = cp.Variable(2 * n), cp.Parameter(6)
        gamma = vehicle.effectiveness_matrix
        cons = [gamma @ x == u]
        for i, r in enumerate(vehicle.rotors):
            fy, fz = x[2 * i], x[2 * i + 1]
            cons += [
                cp.abs(fy) <= math.tan(r.tilt_max) * fz,
                fz >= r.kf * r.omega_min**2,
                cp.SOC(cp.Constant(r.kf * r.omega_max**2), x[2 * i : 2 * i + 2]),
            ]
        problem = cp.Problem(cp.Minimize(cp.sum_squares(x)), cons)

        def cvxpy_solve(w: np.ndarray) -> Any:
            u.value = w
            return problem.solve(solver="CLARABEL")

        rows.append(("cvxpy, parametrised, Clarabel", cvxpy_solve))
    except ImportError:
        pass
    out = []
    base = None
    for name, f in rows:
        reps = 1 if name.startswith("cvxpy") else repeat
        inputs = wrenches[:200] if name.startswith("cvxpy") else wrenches
        t = _per_call(f, inputs, reps) / 1e3
        med = float(np.median(t))
        base = base or med
        out.append(
            {
                "method": name,
                "median_us": med,
                "p99_us": float(np.percentile(t, 99)),
                "max_us": float(np.max(t)),
                "ratio": med / base,
            }
        )
    return out


def polytope_program(vehicle: alloc.TiltRotorVehicle, facets: int) -> tuple[Any, ...]:
    """Problem 2 on the polytope set, dense: min xᵀx s.t. Γ x = u, A x ≤ b (the wedge, the
    floor and the chords of `TiltAllocator(thrust_set="polytope")`)."""
    n = vehicle.n
    rows, bounds = [], []
    for i, r in enumerate(vehicle.rotors):
        t = math.tan(r.tilt_max)
        planes = [([1.0, -t], 0.0), ([-1.0, -t], 0.0), ([0.0, -1.0], -r.kf * r.omega_min**2)]
        half = r.tilt_max / facets
        reach = r.kf * r.omega_max**2 * math.cos(half)
        for k in range(facets):
            phi = -r.tilt_max + (2 * k + 1) * half
            planes.append(([-math.sin(phi), math.cos(phi)], reach))
        for a, bound in planes:
            row = np.zeros(2 * n)
            row[2 * i : 2 * i + 2] = a
            rows.append(row)
            bounds.append(bound)
    return vehicle.effectiveness_matrix, np.array(rows), np.array(bounds)


def _polytope_peers(
    vehicle: alloc.TiltRotorVehicle, facets: int
) -> list[tuple[str, Callable[[Any], Any]]]:
    """Each peer set up for the polytope program as a user would, solving for one wrench."""
    gamma, a_in, b_in = polytope_program(vehicle, facets)
    n2 = gamma.shape[1]
    peers: list[tuple[str, Callable[[Any], Any]]] = []
    try:
        import clarabel
        from scipy import sparse

        a_mat = sparse.csc_matrix(np.vstack([gamma, a_in]))
        b_vec = np.concatenate([np.zeros(6), b_in])
        cones = [clarabel.ZeroConeT(6), clarabel.NonnegativeConeT(len(b_in))]
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.presolve_enable = False
        solver = clarabel.DefaultSolver(
            sparse.csc_matrix(2 * np.eye(n2)), np.zeros(n2), a_mat, b_vec, cones, settings
        )
        b = b_vec.copy()

        def clarabel_solve(u: np.ndarray) -> Any:
            b[:6] = u
            solver.update(b=b)
            return solver.solve()

        peers.append(("Clarabel-Python, built once, b updated (baseline)", clarabel_solve))
    except ImportError:
        pass
    try:
        import daqp

        h = np.ascontiguousarray(2 * np.eye(n2))
        f_daqp = np.zeros(n2)
        a_all = np.ascontiguousarray(np.vstack([gamma, a_in]))
        upper = np.concatenate([np.zeros(6), b_in])
        lower = np.concatenate([np.zeros(6), np.full(len(b_in), -1e30)])
        sense = np.concatenate([np.full(6, 5), np.zeros(len(b_in))]).astype(np.int32)

        def daqp_solve(u: np.ndarray) -> Any:
            upper[:6] = u
            lower[:6] = u
            return daqp.solve(h, f_daqp, a_all, upper, lower, sense)

        peers.append(("DAQP from Python (dual active set, cold)", daqp_solve))
    except ImportError:
        pass
    try:
        import osqp
        from scipy import sparse

        a_osqp = sparse.csc_matrix(np.vstack([gamma, a_in]))
        l_osqp = np.concatenate([np.zeros(6), np.full(len(b_in), -np.inf)])
        u_osqp = np.concatenate([np.zeros(6), b_in])
        prob = osqp.OSQP()
        prob.setup(
            sparse.csc_matrix(2 * np.eye(n2)),
            np.zeros(n2),
            a_osqp,
            l_osqp,
            u_osqp,
            verbose=False,
            eps_abs=1e-8,
            eps_rel=1e-8,
            polishing=True,
            warm_starting=True,
        )

        def osqp_solve(u: np.ndarray) -> Any:
            l_osqp[:6] = u
            u_osqp[:6] = u
            prob.update(l=l_osqp, u=u_osqp)
            return prob.solve()

        peers.append(("OSQP from Python (set up once, warm, 1e-8)", osqp_solve))
    except ImportError:
        pass
    try:
        import proxsuite

        n_in = len(b_in)
        proxqp = proxsuite.proxqp.dense.QP(n2, 6, n_in)
        proxqp.settings.eps_abs = 1e-8
        proxqp.settings.verbose = False
        # The default initial guess: warm-starting from the previous result (0.8.0) reported
        # a tenth of producible wrenches infeasible, and crashed when no solve came first.
        lower = np.full(n_in, -np.inf)
        proxqp.init(2 * np.eye(n2), np.zeros(n2), gamma, np.zeros(6), a_in, lower, b_in)

        def proxqp_solve(u: np.ndarray) -> Any:
            proxqp.update(b=u)
            proxqp.solve()
            return proxqp.results.x

        peers.append(("ProxQP from Python (dense, set up once, 1e-8)", proxqp_solve))
    except ImportError:
        pass
    try:
        import quadprog  # GPL: only if installed by hand, never a dependency

        g = 2 * np.eye(n2)
        c_mat = np.vstack([gamma, -a_in]).T.copy()
        rhs = np.concatenate([np.zeros(6), -b_in])

        def quadprog_solve(u: np.ndarray) -> Any:
            rhs[:6] = u
            try:
                return quadprog.solve_qp(g, np.zeros(n2), c_mat, rhs, 6)
            except ValueError:  # infeasible
                return None

        peers.append(("quadprog from Python (cold)", quadprog_solve))
    except ImportError:
        pass
    return peers


def _percentiles(t_us: np.ndarray) -> dict[str, float]:
    return {
        "median_us": float(np.median(t_us)),
        "p99_us": float(np.percentile(t_us, 99)),
        "p999_us": float(np.percentile(t_us, 99.9)),
        "max_us": float(np.max(t_us)),
    }


def tilt_program_peers(samples: int = 1000, facets: int = 8) -> list[dict[str, Any]]:
    """The polytope program path (`shortcut=False`) against peers on the same program, for
    producible wrenches and for the same wrenches ×3 (mostly beyond reach)."""
    vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    producible = list(producible_wrenches(vehicle, samples, seed=1))
    saturating = [3.0 * u for u in producible]
    rows = _polytope_peers(vehicle, facets)
    qp = alloc.TiltAllocator(vehicle, thrust_set="polytope", facets=facets, shortcut=False)
    rows.insert(1, ("alloc.TiltAllocator polytope, shortcut off (active set)", qp.allocate))
    out = []
    for name, f in rows:
        entry: dict[str, Any] = {"method": name}
        for kind, inputs in (("producible", producible), ("saturating", saturating)):
            f(inputs[0])
            t = _per_call(f, inputs, 3) / 1e3
            entry[f"{kind}_median_us"] = float(np.median(t))
        out.append(entry)
    base = out[0]
    for entry in out:
        for kind in ("producible", "saturating"):
            entry[f"{kind}_ratio"] = entry[f"{kind}_median_us"] / base[f"{kind}_median_us"]
    return out


def control_stream(vehicle: alloc.TiltRotorVehicle, steps: int) -> np.ndarray:
    """Smooth wrenches around hover (sums of slow sines), scaled so that about 30 % of them
    cannot be produced."""
    weight = 0.5 * 6 * vehicle.rotors[0].kf * vehicle.rotors[0].omega_max ** 2
    k = np.arange(steps)[:, None]
    rng = np.random.default_rng(7)
    freq = rng.uniform(0.002, 0.02, (1, 6))
    phase = rng.uniform(0, 2 * np.pi, (1, 6))
    amp = np.array([8.5, 8.5, 14.0, 0.7, 0.7, 0.55])
    u = amp * np.sin(2 * np.pi * freq * k + phase)
    u[:, 2] += weight
    return u


def tilt_stream(steps: int = 20_000, warmup: int = 200) -> list[dict[str, Any]]:
    """Per-call time on the control-loop stream: p50/p99/p99.9/max after warm-up, without
    per-call bounds and (a quarter of the stream) with rate-limited ones."""
    vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    stream = list(control_stream(vehicle, steps))
    makers: tuple[tuple[str, Callable[[], Any]], ...] = (
        ("alloc.TiltAllocator cone (tangents)", lambda: alloc.TiltAllocator(vehicle)),
        (
            "alloc.TiltAllocator cone, Clarabel only",
            lambda: alloc.TiltAllocator(vehicle, active_set=False),
        ),
        (
            "alloc.TiltAllocator polytope (8)",
            lambda: alloc.TiltAllocator(vehicle, thrust_set="polytope", facets=8),
        ),
    )
    out = []
    for label, make in makers:
        qp = make()
        statuses = [qp.allocate(u).status for u in stream[:2000]]
        qp = make()
        t = _per_call(qp.allocate, stream, 1)[warmup:] / 1e3
        row = {"method": label, **_percentiles(t)}
        row["saturated_share"] = statuses.count("saturated") / len(statuses)
        out.append(row)
    for label, make in makers:
        t, share = _rate_limited(vehicle, make(), stream[: steps // 4])
        rate_limited = {"method": f"{label}, rate-limited", **_percentiles(t[warmup:])}
        out.append({**rate_limited, "saturated_share": share})
    clarabel_cone = _clarabel_cone(vehicle)
    if clarabel_cone is not None:
        polytope = _polytope_peers(vehicle, 8)[0][1]
        for label, f in (
            ("Clarabel-Python, cone program", clarabel_cone),
            ("Clarabel-Python, polytope (8) program", polytope),
        ):
            t = _per_call(f, stream[: steps // 4], 1)[warmup:] / 1e3
            out.append({"method": label, **_percentiles(t)})
    return out


def _rate_limited(
    vehicle: alloc.TiltRotorVehicle, qp: Any, stream: list[Any], dt: float = 0.01
) -> tuple[np.ndarray, float]:
    """Per-call µs of `qp` on `stream` with each call's speeds and tilts bounded by rate
    limits (2000 rad/s², 4 rad/s, over `dt`) from the previous result, as a loop with
    actuator dynamics would: a new thrust set every call, and on this stream the limits
    bind on nearly every call. Only `allocate` is timed."""
    rotors = vehicle.rotors
    w_lo, w_hi = [r.omega_min for r in rotors], [r.omega_max for r in rotors]
    e_hi = [r.tilt_max for r in rotors]
    e_lo = [-e for e in e_hi]
    previous = qp.allocate(stream[0])
    times, saturated = [], 0
    for u in stream:
        s_lo, s_hi = alloc.rate_bounds(previous.omega, 2000.0, dt, w_lo, w_hi)
        t_lo, t_hi = alloc.rate_bounds(previous.tilt, 4.0, dt, e_lo, e_hi)
        t = time.perf_counter_ns()
        previous = qp.allocate(
            u, speed_lower=s_lo, speed_upper=s_hi, tilt_lower=t_lo, tilt_upper=t_hi
        )
        times.append(time.perf_counter_ns() - t)
        saturated += previous.status == "saturated"
    return np.array(times, dtype=float) / 1e3, saturated / len(stream)


def _clarabel_cone(vehicle: alloc.TiltRotorVehicle) -> Callable[[Any], Any] | None:
    """Clarabel's Python bindings on Problem 2 with the cone, built once, `b` updated per
    wrench; None without clarabel."""
    try:
        import clarabel
    except ImportError:
        return None
    p_mat, q, a_mat, b_vec, n = exact_program(vehicle)
    cones = [clarabel.ZeroConeT(6), clarabel.NonnegativeConeT(3 * n)] + [
        clarabel.SecondOrderConeT(3)
    ] * n
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.presolve_enable = False
    solver = clarabel.DefaultSolver(p_mat, q, a_mat, b_vec, cones, settings)
    b = b_vec.copy()

    def clarabel_solve(u: np.ndarray) -> Any:
        b[:6] = u
        solver.update(b=b)
        return solver.solve()

    return clarabel_solve


def tilt_cone_program(samples: int = 1000) -> list[dict[str, Any]]:
    """The cone's program path (`shortcut=False`): moving tangents on the active set against
    Clarabel alone (`active_set=False`) and Clarabel-Python's one solve of Problem 2, for
    producible wrenches and for the same ×3 (mostly beyond reach)."""
    vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    producible = list(producible_wrenches(vehicle, samples, seed=1))
    saturating = [3.0 * u for u in producible]
    rows: list[tuple[str, Callable[[Any], Any]]] = []
    clarabel_cone = _clarabel_cone(vehicle)
    if clarabel_cone is not None:
        rows.append(("Clarabel-Python, cone program (baseline)", clarabel_cone))
    tangents = alloc.TiltAllocator(vehicle, shortcut=False)
    alone = alloc.TiltAllocator(vehicle, shortcut=False, active_set=False)
    rows += [
        ("alloc.TiltAllocator cone, shortcut off (tangents)", tangents.allocate),
        ("alloc.TiltAllocator cone, shortcut off, Clarabel only", alone.allocate),
    ]
    out = []
    for name, f in rows:
        entry: dict[str, Any] = {"method": name}
        for kind, inputs in (("producible", producible), ("saturating", saturating)):
            f(inputs[0])
            t = _per_call(f, inputs, 3) / 1e3
            entry[f"{kind}_median_us"] = float(np.median(t))
            entry[f"{kind}_p99_us"] = float(np.percentile(t, 99))
        out.append(entry)
    base = out[0]
    for entry in out:
        for kind in ("producible", "saturating"):
            entry[f"{kind}_ratio"] = entry[f"{kind}_median_us"] / base[f"{kind}_median_us"]
    return out


# Batches from this many rows are split over threads when rows are independent
# (`PARALLEL_ROWS` of the binding); shorter ones run on one thread.
_SPLIT_ROWS = 512


def tilt_batch_split(rows: int = 8192, repeat: int = 5) -> list[dict[str, Any]]:
    """Batch wall time split over threads against the same rows in batches too short to
    split (sequential), interleaved in one run; best and worst of `repeat`."""
    vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    u = control_stream(vehicle, rows)
    makers: list[tuple[str, Callable[[], Any]]] = [
        ("TiltAllocator (soc)", lambda: alloc.TiltAllocator(vehicle)),
        ("TiltAllocator (polytope)", lambda: alloc.TiltAllocator(vehicle, thrust_set="polytope")),
        ("TiltRelaxed (soc)", lambda: alloc.TiltRelaxed(vehicle)),
        ("TiltPseudoInverse", lambda: alloc.TiltPseudoInverse(vehicle)),
    ]
    pieces = [u[i : i + _SPLIT_ROWS - 1] for i in range(0, rows, _SPLIT_ROWS - 1)]
    results = []
    for name, make in makers:
        allocator = make()
        split, sequential = [], []
        for _ in range(repeat):
            t = time.perf_counter()
            allocator.allocate_batch(u)
            split.append(time.perf_counter() - t)
            t = time.perf_counter()
            for p in pieces:
                allocator.allocate_batch(p)
            sequential.append(time.perf_counter() - t)
        results.append(
            {
                "method": name,
                "rows": rows,
                "sequential_best_ms": 1e3 * min(sequential),
                "sequential_max_ms": 1e3 * max(sequential),
                "split_best_ms": 1e3 * min(split),
                "split_max_ms": 1e3 * max(split),
                "speedup": min(sequential) / min(split),
            }
        )
    return results


def tilt_rotor_count(
    counts: tuple[int, ...] = (4, 6, 8, 12, 16), samples: int = 400
) -> list[dict[str, Any]]:
    out = []
    for n in counts:
        vehicle = alloc.TiltRotorVehicle.regular(
            n=n,
            arm=0.25,
            kf=2.5e-5,
            kt=5e-7,
            omega_min=100.0,
            omega_max=500.0,
            tilt_max=math.pi / 3,
        )
        wrenches = list(producible_wrenches(vehicle, samples, seed=n))
        row: dict[str, Any] = {"n": n}
        for label, kwargs in (
            ("soc", {}),
            ("soc_no_shortcut", {"shortcut": False}),
            ("polytope8", {"thrust_set": "polytope", "facets": 8}),
            ("polytope8_no_shortcut", {"thrust_set": "polytope", "facets": 8, "shortcut": False}),
        ):
            qp = alloc.TiltAllocator(vehicle, **kwargs)
            row[f"{label}_median_us"] = float(np.median(_per_call(qp.allocate, wrenches, 1))) / 1e3
        out.append(row)
    return out


def render(results: dict[str, Any]) -> str:
    lines = [
        "## Planar hexacopter, one call from Python",
        "",
        "| method | median ns | p99 ns | time ÷ baseline |",
        "|---|---|---|---|",
    ]
    lines += [
        f"| {r['method']} | {r['median_ns']:.0f} | {r['p99_ns']:.0f} | {r['ratio']:.2f} |"
        for r in results["hexa_single"]
    ]
    lines += [
        "",
        "## Planar hexacopter, batches from Python (best of several runs)",
        "",
        "| rows | NumPy pinv+clip+sqrt (baseline) | WCA allocate_batch | × faster | "
        'WCA allocate_batch(out=) | × faster | WCA, fields=("omega",) | × faster |',
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['rows']:,} | {r['numpy_pinv_clip_s'] * 1e3:.3g} ms | {r['wca_s'] * 1e3:.3g} ms "
        f"({r['wca_ns_per_row']:.1f} ns/row) | {r['speedup_vs_numpy']:.2f} | "
        f"{r['wca_out_s'] * 1e3:.3g} ms ({r['wca_out_ns_per_row']:.1f} ns/row) | "
        f"{r['speedup_out_vs_numpy']:.2f} | {r['wca_omega_s'] * 1e3:.3g} ms | "
        f"{r['speedup_omega_vs_numpy']:.2f} |"
        for r in results["hexa_batch"]
    ]
    first = results["hexa_batch"][0]
    lines += [
        "",
        f"CCA's batch of {first['rows']:,} rows takes {first['cca_s'] * 1e3:.3g} ms; the NumPy "
        f"reference WCA, row by row, {first['reference_s'] * 1e3:.3g} ms "
        f"({first['reference_s'] / first['wca_s']:.0f}× WCA's batch).",
    ]
    lines += [
        "",
        "## Vectoring rotors, n = 6, exact cone, per command from Python",
        "",
        "| method | median µs | p99 µs | max µs | time ÷ baseline |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['method']} | {r['median_us']:.1f} | {r['p99_us']:.1f} | {r['max_us']:.0f} "
        f"| {r['ratio']:.2f} |"
        for r in results["tilt_peers"]
    ]
    lines += [
        "",
        "## Vectoring rotors, median µs per command against rotor count",
        "",
        "| n | soc | soc, shortcut off | polytope (8) | polytope (8), shortcut off |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['n']} | {r['soc_median_us']:.1f} | {r['soc_no_shortcut_median_us']:.1f} | "
        f"{r['polytope8_median_us']:.1f} | {r['polytope8_no_shortcut_median_us']:.1f} |"
        for r in results["tilt_rotor_count"]
    ]
    lines += [
        "",
        "## Vectoring rotors, n = 6, polytope (8) program only (`shortcut=False`), from Python",
        "",
        "| method | producible µs | × baseline | saturating (×3) µs | × baseline |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['method']} | {r['producible_median_us']:.1f} | {r['producible_ratio']:.2f} | "
        f"{r['saturating_median_us']:.1f} | {r['saturating_ratio']:.2f} |"
        for r in results["tilt_program_peers"]
    ]
    if "tilt_cone_program" in results:
        lines += [
            "",
            "## Vectoring rotors, n = 6, cone program only (`shortcut=False`), from Python",
            "",
            "| method | producible µs (p99) | × baseline | saturating (×3) µs (p99) | × baseline |",
            "|---|---|---|---|---|",
        ]
        lines += [
            f"| {r['method']} | {r['producible_median_us']:.1f} ({r['producible_p99_us']:.0f}) | "
            f"{r['producible_ratio']:.2f} | {r['saturating_median_us']:.1f} "
            f"({r['saturating_p99_us']:.0f}) | {r['saturating_ratio']:.2f} |"
            for r in results["tilt_cone_program"]
        ]
    lines += [
        "",
        "## Vectoring rotors, n = 6, control-loop stream (smooth, around hover), per call",
        "",
        "| method | median µs | p99 µs | p99.9 µs | max µs | saturated |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['method']} | {r['median_us']:.1f} | {r['p99_us']:.1f} | {r['p999_us']:.1f} | "
        f"{r['max_us']:.0f} | "
        + (f"{r['saturated_share']:.0%}" if "saturated_share" in r else "")
        + " |"
        for r in results["tilt_stream"]
    ]
    if "tilt_batch_split" in results:
        lines += [
            "",
            "## Vectoring rotors, n = 6, batches split over threads (no smoothing)",
            "",
            "| method | rows | sequential best / max ms | split best / max ms | speed-up |",
            "|---|---|---|---|---|",
        ]
        lines += [
            f"| {r['method']} | {r['rows']} | {r['sequential_best_ms']:.1f} / "
            f"{r['sequential_max_ms']:.1f} | {r['split_best_ms']:.1f} / {r['split_max_ms']:.1f} | "
            f"{r['speedup']:.2f}× |"
            for r in results["tilt_batch_split"]
        ]
    if "multirotor_single" in results:
        lines += ["", *bench_multirotor.render(results)]
    return "\n".join(lines)


def figure(results: dict[str, Any]) -> Any:
    """Time per command against batch size (hexacopter) and rotor count (vectoring rotors)."""
    from alloc import plotstyle as ps

    plt = ps.pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.4))
    batch = results["hexa_batch"]
    rows = [r["rows"] for r in batch]
    wca = ps.colour("wca")
    a.loglog(
        rows, [r["wca_ns_per_row"] for r in batch], "o-", color=wca, label="WCA allocate_batch"
    )
    a.loglog(
        rows,
        [r["wca_out_ns_per_row"] for r in batch],
        "^--",
        color=wca,
        label="WCA allocate_batch, out= reused",
    )
    a.loglog(
        rows,
        [r["numpy_pinv_clip_s"] / r["rows"] * 1e9 for r in batch],
        "s:",
        color=ps.BASELINE,
        label="NumPy pinv+clip+sqrt (baseline)",
    )
    a.set_title("planar hexacopter, batches from Python", fontsize=10)
    a.set_xlabel("batch size [rows]")
    a.set_ylabel("time per command [ns]")
    ps.legend(a)
    a.grid(True, which="both", alpha=0.3)
    counts = results["tilt_rotor_count"]
    ns = [r["n"] for r in counts]
    for key, text, style in (
        ("soc", "proposed, cone", "o-"),
        ("soc_no_shortcut", "proposed, cone, shortcut off", "^--"),
        ("polytope8", "proposed, polytope (8)", "s:"),
        ("polytope8_no_shortcut", "proposed, polytope (8), shortcut off", "v-."),
    ):
        b.plot(
            ns,
            [r[f"{key}_median_us"] for r in counts],
            style,
            color=ps.colour("proposed"),
            label=text,
        )
    b.set_title("vectoring rotors, one command from Python", fontsize=10)
    b.set_xticks(ns)
    b.set_xlabel("rotors n")
    b.set_ylabel("median time per command [µs]")
    ps.legend(b)
    b.grid(True, alpha=0.3)
    return ps.finish(fig, "alloc timings (this machine, one run; ratios in bench.md)")


def plot(results: dict[str, Any], path: Path) -> None:
    from alloc import plotstyle

    fig = figure(results)
    fig.savefig(path, dpi=110)
    plotstyle.pyplot().close(fig)


def run(out: str, quick: bool = False) -> dict[str, Any]:
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {}
    print("hexacopter, single calls …")
    results["hexa_single"] = hexa_single(k=300 if quick else 2000, repeat=1 if quick else 5)
    print("hexacopter, batches …")
    results["hexa_batch"] = hexa_batch(
        (1_000, 10_000) if quick else (1_000, 10_000, 100_000, 1_000_000)
    )
    print("vectoring rotors against Clarabel-Python and cvxpy …")
    results["tilt_peers"] = tilt_peers(samples=50 if quick else 1000, repeat=1 if quick else 3)
    print("vectoring rotors against rotor count …")
    results["tilt_rotor_count"] = tilt_rotor_count(
        (4, 6) if quick else (4, 6, 8, 12, 16), samples=30 if quick else 400
    )
    print("vectoring rotors, polytope program against DAQP, OSQP, Clarabel-Python …")
    results["tilt_program_peers"] = tilt_program_peers(samples=50 if quick else 1000)
    print("vectoring rotors, cone program: tangents against Clarabel …")
    results["tilt_cone_program"] = tilt_cone_program(samples=50 if quick else 1000)
    print("vectoring rotors, control-loop stream …")
    results["tilt_stream"] = tilt_stream(steps=2000 if quick else 20_000)
    print("vectoring rotors, batches split over threads …")
    results["tilt_batch_split"] = tilt_batch_split(
        rows=1024 if quick else 8192, repeat=1 if quick else 5
    )
    print("general multirotor methods, single calls and batches …")
    results.update(bench_multirotor.measure(quick))
    (folder / "bench.json").write_text(json.dumps(results, indent=2))
    table = render(results)
    (folder / "bench.md").write_text(table + "\n")
    plot(results, folder / "bench.png")
    print(table)
    print(f"wrote {folder / 'bench.json'}, {folder / 'bench.md'}, {folder / 'bench.png'}")
    return results
