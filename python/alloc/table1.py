"""Regenerates Table 1 of the tilt paper (Section 4.1): random producible wrenches through
the proposed allocator (exact cone and polytope), the pseudo-inverse and the relaxed one.

Wrenches are drawn as `u = Γ x` with every rotor's thrust inside its *true* non-convex set
(speed uniform in `[ω_min, ω_max]`, tilt uniform in `[−ε_max, ε_max]`), so each one is
producible by the vehicle, though not always inside the convex subset `C` the proposed
method works in.

Errors are the mean over the samples of `|f_achieved − f| / |f|` and `|τ_achieved − τ| / |τ|`
(the paper does not define its normalisation). Violations count speed and tilt bounds the
raw commands broke before any clipping, summed over samples and rotors. Times are wall
time per call from Python (`*_time_s`), and the calling thread's CPU time per call
(`*_cpu_s`), which other work on the machine does not inflate.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from typing import Any

import numpy as np

import alloc

METHODS = ("proposed-soc", "proposed-polytope", "pseudo-inverse", "relaxed")
POLYTOPE_FACETS = 8


def producible_wrenches(vehicle: alloc.TiltRotorVehicle, samples: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    gamma = vehicle.effectiveness_matrix
    rotors = vehicle.rotors
    lo = np.array([r.omega_min for r in rotors])
    hi = np.array([r.omega_max for r in rotors])
    kf = np.array([r.kf for r in rotors])
    tilt_max = np.array([r.tilt_max for r in rotors])
    omega = rng.uniform(lo, hi, (samples, len(rotors)))
    tilt = rng.uniform(-tilt_max, tilt_max, (samples, len(rotors)))
    f = kf * omega**2
    x = np.stack([-f * np.sin(tilt), f * np.cos(tilt)], axis=2).reshape(samples, -1)
    return x @ gamma.T


def allocators(vehicle: alloc.TiltRotorVehicle) -> dict[str, Any]:
    return {
        "proposed-soc": alloc.TiltAllocator(vehicle, thrust_set="soc"),
        "proposed-polytope": alloc.TiltAllocator(
            vehicle, thrust_set="polytope", facets=POLYTOPE_FACETS
        ),
        "pseudo-inverse": alloc.TiltPseudoInverse(vehicle),
        "relaxed": alloc.TiltRelaxed(vehicle),
    }


def _relative(err: np.ndarray, ref: np.ndarray) -> float:
    return float(
        np.mean(np.linalg.norm(err, axis=1) / np.maximum(np.linalg.norm(ref, axis=1), 1e-12))
    )


def evaluate(allocate: Callable[[np.ndarray], Any], wrenches: np.ndarray) -> dict[str, Any]:
    times, cpu, achieved, violations = [], [], [], 0
    statuses: dict[str, int] = {}
    for u in wrenches:
        start, start_cpu = time.perf_counter(), time.thread_time()
        r = allocate(u)
        times.append(time.perf_counter() - start)
        cpu.append(time.thread_time() - start_cpu)
        achieved.append(r.achieved)
        violations += r.violations
        statuses[r.status] = statuses.get(r.status, 0) + 1
    err = np.array(achieved) - wrenches
    return {
        "violations": int(violations),
        "force_error": _relative(err[:, :3], wrenches[:, :3]),
        "torque_error": _relative(err[:, 3:], wrenches[:, 3:]),
        "p99_time_s": float(np.percentile(times, 99)),
        "max_time_s": float(np.max(times)),
        "mean_time_s": float(np.mean(times)),
        "mean_cpu_s": float(np.mean(cpu)),
        "p99_cpu_s": float(np.percentile(cpu, 99)),
        "statuses": statuses,
    }


def table1(samples: int = 1000, seed: int = 0) -> dict[str, dict[str, Any]]:
    vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    wrenches = producible_wrenches(vehicle, samples, seed)
    return {name: evaluate(a.allocate, wrenches) for name, a in allocators(vehicle).items()}


def render(results: dict[str, dict[str, Any]]) -> str:
    rows = [
        ("Violations", "violations", "{:d}"),
        ("Force error (normalised)", "force_error", "{:.4g}"),
        ("Torque error (normalised)", "torque_error", "{:.4g}"),
        ("Max. time (s)", "max_time_s", "{:.3g}"),
        ("Mean time (s)", "mean_time_s", "{:.3g}"),
    ]
    names = list(results)
    width = max(len(n) for n in names) + 2
    lines = ["".ljust(28) + "".join(n.rjust(width) for n in names)]
    for label, key, fmt in rows:
        lines.append(
            label.ljust(28) + "".join(fmt.format(results[n][key]).rjust(width) for n in names)
        )
    lines.append("")
    for n in names:
        lines.append(
            f"{n}: " + ", ".join(f"{k} {v}" for k, v in sorted(results[n]["statuses"].items()))
        )
    return "\n".join(lines)


def run(samples: int, seed: int, json_path: str | None) -> None:
    results = table1(samples, seed)
    print(f"Table 1 of Nery, Bezerra & Santos: {samples} producible wrenches, seed {seed}")
    print(render(results))
    if json_path:
        with open(json_path, "w", encoding="utf-8") as f:
            json.dump(results, f, indent=2)
        print(f"wrote {json_path}")
