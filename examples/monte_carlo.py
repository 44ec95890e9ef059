"""A Monte Carlo run over the simulator: the yaw-step manoeuvre with a random payload
(total mass 2.8–3.6 kg) and random yaw gains, for WCA and CCA, with the same draws for
both; crash rate and altitude RMSE percentiles, and every run in a JSON file.

    python examples/monte_carlo.py --runs 50 --duration 20 --out out/monte_carlo
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from alloc.sim import run_scenario


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=50, help="draws (each flown by both)")
    parser.add_argument("--duration", type=float, default=20.0, help="seconds of flight")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="out/monte_carlo", help="folder for runs.json")
    args = parser.parse_args(argv)
    if args.runs < 1 or not args.duration > 0:
        parser.error("--runs must be >= 1 and --duration > 0")
    rng = np.random.default_rng(args.seed)
    draws = [
        {"mass": float(rng.uniform(2.8, 3.6)), "yaw_gains": tuple(rng.uniform([1, 2], [8, 20]))}
        for _ in range(args.runs)
    ]
    runs, summary = [], {}
    for allocator in ("wca", "cca"):
        rmse, crashed = [], 0
        for d in draws:
            r = run_scenario("yaw-tuned", allocator, duration=args.duration, dt=1e-3, **d)
            m = r.metrics
            runs.append(
                {
                    "allocator": allocator,
                    **d,
                    **{k: m[k] for k in ("altitude_rmse", "yaw_rmse", "crashed", "crash_time")},
                }
            )
            crashed += bool(m["crashed"])
            rmse.append(m["altitude_rmse"])
        p = np.percentile(rmse, [50, 90, 100])
        summary[allocator] = {
            "runs": args.runs,
            "crash_rate": crashed / args.runs,
            "altitude_rmse_median_m": float(p[0]),
            "altitude_rmse_p90_m": float(p[1]),
            "altitude_rmse_max_m": float(p[2]),
        }
        print(
            f"{allocator.upper()}: {crashed}/{args.runs} crashed; altitude RMSE median"
            f" {p[0] * 1e3:.3g} mm, p90 {p[1] * 1e3:.3g} mm, max {p[2] * 1e3:.3g} mm"
        )
    folder = Path(args.out)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "runs.json"
    path.write_text(json.dumps({"summary": summary, "runs": runs}, indent=2), encoding="utf-8")
    print(f"wrote {path}")
    return summary


if __name__ == "__main__":
    main()
