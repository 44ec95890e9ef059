"""Flight simulator speed: `alloc.sim.sweep` of k variants against k `run_scenario` calls,
measured in the same run (wall and CPU time), as a markdown table.

    python benches/sim_sweep.py [--duration 2] [--variants 64] [--json out/sim_sweep.json]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from alloc import sim
from alloc.sim.lockstep import sweep


def _timed(f: Any) -> tuple[float, float, Any]:
    wall, cpu = time.perf_counter(), time.process_time()
    out = f()
    return time.perf_counter() - wall, time.process_time() - cpu, out


def variants(k: int) -> list[dict[str, Any]]:
    """A mass × drag grid (k variants) of the wind scenario."""
    side = int(np.ceil(np.sqrt(k)))
    grid = [
        {"mass": 2.6 + 0.4 * i / side, "drag_linear": 0.1 + 0.4 * j / side}
        for i in range(side)
        for j in range(side)
    ]
    return grid[:k]


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=2.0, help="simulated seconds per run")
    parser.add_argument("--variants", type=int, default=64)
    parser.add_argument("--scenario", default="wind")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)
    vs = variants(args.variants)
    common = {"duration": args.duration}
    singles = []
    wall_single = cpu_single = 0.0
    for v in vs:
        w, c, _r = _timed(lambda v=v: sim.run_scenario(args.scenario, "wca", **common, **v))
        singles.append(w)
        wall_single, cpu_single = wall_single + w, cpu_single + c
    wall_one, _cpu_one, _ = _timed(lambda: sweep(args.scenario, "wca", vs[:1], **common))
    wall_sweep, cpu_sweep, results = _timed(lambda: sweep(args.scenario, "wca", vs, **common))
    ten = 10.0 / args.duration
    out = {
        "scenario": args.scenario,
        "duration": args.duration,
        "variants": len(vs),
        "run_scenario_total_s": wall_single,
        "run_scenario_cpu_s": cpu_single,
        "run_scenario_per_10s_median": float(np.median(singles)) * ten,
        "run_scenario_per_10s_max": float(np.max(singles)) * ten,
        "sweep_k1_per_10s": wall_one * ten,
        "sweep_total_s": wall_sweep,
        "sweep_cpu_s": cpu_sweep,
        "speedup_wall": wall_single / wall_sweep,
        "speedup_cpu": cpu_single / cpu_sweep,
    }
    k = len(vs)
    print(f"| {args.scenario}, {args.duration:g} s simulated | wall s | CPU s | ratio |")
    print("|---|---:|---:|---:|")
    print(f"| {k} × `run_scenario` (baseline) | {wall_single:.2f} | {cpu_single:.2f} | 1 |")
    print(
        f"| `sweep`, {k} variants | {wall_sweep:.2f} | {cpu_sweep:.2f} |"
        f" {out['speedup_wall']:.1f}× wall, {out['speedup_cpu']:.1f}× CPU |"
    )
    print(
        f"| one `run_scenario` per simulated 10 s (median, max) |"
        f" {out['run_scenario_per_10s_median']:.2f}, {out['run_scenario_per_10s_max']:.2f} | | |"
    )
    print(
        f"| `sweep` of 1 variant per simulated 10 s | {out['sweep_k1_per_10s']:.2f} | |"
        f" {out['sweep_k1_per_10s'] / out['run_scenario_per_10s_median']:.1f}× slower |"
    )
    assert all(not r.metrics["crashed"] for r in results)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
