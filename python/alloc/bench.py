"""`python -m alloc bench`: timings from Python, each with its ratio to a baseline measured
in the same run, written to a markdown table and a JSON file.

Peers: the NumPy reference of this package, the least a NumPy user would write
(`pinv @ v`, then clip), Clarabel's own Python bindings on the same vectoring-rotor program
built once with only `b` updated, and cvxpy with a parametrised problem.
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
from alloc import reference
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
        "| n | soc | soc, shortcut off | polytope (8) |",
        "|---|---|---|---|",
    ]
    lines += [
        f"| {r['n']} | {r['soc_median_us']:.1f} | {r['soc_no_shortcut_median_us']:.1f} | "
        f"{r['polytope8_median_us']:.1f} |"
        for r in results["tilt_rotor_count"]
    ]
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
    (folder / "bench.json").write_text(json.dumps(results, indent=2))
    table = render(results)
    (folder / "bench.md").write_text(table + "\n")
    plot(results, folder / "bench.png")
    print(table)
    print(f"wrote {folder / 'bench.json'}, {folder / 'bench.md'}, {folder / 'bench.png'}")
    return results
