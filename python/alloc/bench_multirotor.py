"""The general multirotor methods timed from Python (part of `python -m alloc bench`).

On the vehicles and commands of `python -m alloc compare` (the Table 1 hexacopter as
`Multirotor.from_hexacopter` and a quadrotor ×; about a third of the commands saturate):
single `allocate` calls (median, p99, max) and `allocate_batch` of 10⁴ and 10⁶ rows (best
wall time, per row), each as a ratio to `PseudoInverse` and to the least a NumPy user
would write (`pinv @ v`, then clip to the bounds), both timed in the same run.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

import alloc
from alloc.compare import commands, vehicles, wls_by_priority

#: Prioritized solves up to two programs per saturating command (~0.5 ms each): a batch of
#: 10⁶ rows would take minutes, so it is timed only up to this many rows.
PRIORITIZED_MAX_ROWS = 10_000


def _methods(veh: alloc.Multirotor) -> list[tuple[str, Any]]:
    return [
        ("PseudoInverse", alloc.PseudoInverse(veh)),
        ("SequentialDesaturation (disabled)", alloc.SequentialDesaturation(veh)),
        (
            "SequentialDesaturation (roll-pitch-yaw)",
            alloc.SequentialDesaturation(veh, airmode="roll-pitch-yaw"),
        ),
        ("PriorityMixer", alloc.PriorityMixer(veh)),
        ("WLS", wls_by_priority(veh)),
        ("Prioritized", alloc.Prioritized(veh)),
    ]


def _numpy_baseline(veh: alloc.Multirotor) -> tuple[Callable[[Any], Any], Callable[[Any], Any]]:
    """`clip(pinv(A) @ v)` for one command, and `clip(V @ pinv(A)ᵀ)` for a batch."""
    p = np.linalg.pinv(veh.effectiveness)
    pt = p.T.copy()
    lo, hi = veh.lower, veh.upper
    return (lambda v: np.clip(p @ v, lo, hi)), (lambda V: np.clip(V @ pt, lo, hi))


def _per_call_us(f: Callable[[Any], Any], rows: np.ndarray, repeat: int) -> np.ndarray:
    for row in rows[:10]:
        f(row)  # warm up
    times = []
    for _ in range(repeat):
        for row in rows:
            t = time.perf_counter_ns()
            f(row)
            times.append(time.perf_counter_ns() - t)
    return np.array(times, dtype=float) / 1e3


def _best_s(f: Callable[[], Any], repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def single(k: int = 2000, repeat: int = 3) -> list[dict[str, Any]]:
    """Per vehicle: the NumPy baseline, then every method, one call at a time."""
    out = []
    for name, veh, _ in vehicles():
        v = commands(veh, k, seed=1)
        one, _ = _numpy_baseline(veh)
        rows = [("NumPy pinv @ v, clip (baseline)", one)]
        rows += [(label, a.allocate) for label, a in _methods(veh)]
        timed = [(label, _per_call_us(f, v, repeat)) for label, f in rows]
        base = float(np.median(timed[0][1]))
        pinv = float(np.median(timed[1][1]))
        for label, t in timed:
            med = float(np.median(t))
            out.append(
                {
                    "vehicle": name,
                    "method": label,
                    "median_us": med,
                    "p99_us": float(np.percentile(t, 99)),
                    "max_us": float(t.max()),
                    "ratio_pinv": med / pinv,
                    "ratio_numpy": med / base,
                }
            )
    return out


def batch(
    sizes: tuple[int, ...] = (10_000, 1_000_000), prioritized_max_rows: int = PRIORITIZED_MAX_ROWS
) -> list[dict[str, Any]]:
    """Per vehicle and size: best wall time of `allocate_batch` (fresh result each time);
    Prioritized only up to `prioritized_max_rows` rows."""
    out = []
    for name, veh, _ in vehicles():
        _, many = _numpy_baseline(veh)
        methods = _methods(veh)
        for k in sizes:
            v = commands(veh, k, seed=k)
            repeat = 5 if k <= 10_000 else 2
            rows: list[tuple[str, Callable[[], Any], int]] = [
                ("NumPy pinv @ v, clip (baseline)", partial(many, v), repeat)
            ]
            for label, a in methods:
                if label == "Prioritized" and k > prioritized_max_rows:
                    continue
                slow = label in ("WLS", "Prioritized")
                rows.append((label, partial(a.allocate_batch, v), 1 if slow else repeat))
            timed = [(label, _best_s(f, r)) for label, f, r in rows]
            base, pinv = timed[0][1], timed[1][1]
            for label, s in timed:
                out.append(
                    {
                        "vehicle": name,
                        "method": label,
                        "rows": k,
                        "best_s": s,
                        "ns_per_row": s / k * 1e9,
                        "ratio_pinv": s / pinv,
                        "ratio_numpy": s / base,
                    }
                )
    return out


def render(results: dict[str, Any]) -> list[str]:
    lines = [
        "## General multirotor methods, one call from Python",
        "",
        "| vehicle | method | median µs | p99 µs | max µs | ÷ PseudoInverse | ÷ NumPy |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['vehicle']} | {r['method']} | {r['median_us']:.2f} | {r['p99_us']:.2f} | "
        f"{r['max_us']:.0f} | {r['ratio_pinv']:.2f} | {r['ratio_numpy']:.2f} |"
        for r in results["multirotor_single"]
    ]
    lines += [
        "",
        "## General multirotor methods, batches from Python (best wall time)",
        "",
        "| vehicle | rows | method | ns per row | ÷ PseudoInverse | ÷ NumPy |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['vehicle']} | {r['rows']:,} | {r['method']} | {r['ns_per_row']:.0f} | "
        f"{r['ratio_pinv']:.2f} | {r['ratio_numpy']:.2f} |"
        for r in results["multirotor_batch"]
    ]
    batches = results["multirotor_batch"]
    largest = max((r["rows"] for r in batches if r["method"] == "Prioritized"), default=0)
    lines += [
        "",
        f"Prioritized is timed in batches of at most {largest:,} rows.",
    ]
    return lines


def measure(quick: bool) -> dict[str, Any]:
    """Both tables of this part of `python -m alloc bench` (`quick`: small sizes, and
    Prioritized in batches of 1000 rows at most; numbers not meaningful)."""
    return {
        "multirotor_single": single(k=200 if quick else 2000, repeat=1 if quick else 3),
        "multirotor_batch": batch(
            (1_000, 10_000) if quick else (10_000, 1_000_000),
            prioritized_max_rows=1_000 if quick else PRIORITIZED_MAX_ROWS,
        ),
    }
