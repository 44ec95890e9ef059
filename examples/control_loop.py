"""A fixed-rate control loop in Python: the simulator's cascaded controller and hexacopter
plant stepped at `--rate` Hz in real time, `alloc.WCA.allocate` called once per tick, and
the time of each call measured (median, p99, max) along with the ticks that overran.

    python examples/control_loop.py --rate 1000 --seconds 5
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import alloc
from alloc.sim import wca_yaw_reserve
from alloc.sim.hexacopter import CascadedController, Gains, HexacopterPlant
from alloc.sim.rigid_body import rk4_step


def main(argv: list[str] | None = None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rate", type=float, default=1000.0, help="loop rate, Hz (1000)")
    parser.add_argument("--seconds", type=float, default=5.0, help="flight time, s (5)")
    parser.add_argument("--json", default=None, help="also write the timings here")
    args = parser.parse_args(argv)
    if not (args.rate > 0 and args.seconds > 0):
        parser.error("--rate and --seconds must be > 0")

    hexa = alloc.Hexacopter.ducard_hua_2023()
    wca = alloc.WCA(hexa, yaw_reserve=wca_yaw_reserve(hexa))  # the paper's 5 % reserve
    plant = HexacopterPlant(hexa, mass=2.8)
    controller = CascadedController(Gains(), mass=2.8)
    hover = (0.0, 0.0, -10.0)  # NED: 10 m up
    state = plant.initial_state(hover)
    dt = 1.0 / args.rate
    ticks = round(args.seconds * args.rate)
    calls = np.empty(ticks)
    overruns = 0
    start = time.perf_counter()
    for k in range(ticks):
        t = k * dt
        yaw_ref = 0.5 if t >= args.seconds / 2 else 0.0  # a yaw step half-way
        command = controller(state, hover, yaw_ref, dt)
        before = time.perf_counter_ns()
        r = wca.allocate(command)
        calls[k] = time.perf_counter_ns() - before
        plant.command = list(r.omega)
        state = rk4_step(plant.derivative, t, state, dt)
        deadline = start + (k + 1) * dt
        slack = deadline - time.perf_counter()
        if slack > 0:
            time.sleep(slack)
        else:
            overruns += 1
    wall = time.perf_counter() - start
    summary = {
        "ticks": ticks,
        "rate_hz": args.rate,
        "allocate_median_us": float(np.median(calls)) / 1e3,
        "allocate_p99_us": float(np.percentile(calls, 99)) / 1e3,
        "allocate_max_us": float(np.max(calls)) / 1e3,
        "overrun_ticks": overruns,
        "wall_s": wall,
        "altitude_error_m": float(state[2] - hover[2]),
    }
    print(
        f"{ticks} ticks at {args.rate:g} Hz in {wall:.2f} s ({overruns} overran);"
        f" allocate: median {summary['allocate_median_us']:.1f} µs,"
        f" p99 {summary['allocate_p99_us']:.1f} µs, max {summary['allocate_max_us']:.1f} µs;"
        f" altitude error at the end {summary['altitude_error_m'] * 1e3:.2f} mm"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(summary, indent=2), encoding="utf-8")
    return summary


if __name__ == "__main__":
    main()
