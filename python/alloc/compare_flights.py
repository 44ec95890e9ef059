"""The flights of `python -m alloc compare`: every method of `compare.methods` flown on
the Table 1 hexacopter through one scenario of each kind of `alloc.sim` (wind, yaw gains,
payload, rotor failures).

The general methods run on `Multirotor.from_hexacopter(hexa)`, where `u = ω²`; their
results (`omega`, `achieved`, `saturated`) are what the simulator's contract asks of a
custom allocator (`alloc.sim.scenarios`), so they fly as they are. The allocator does not
know of a failure (as in the paper's scenarios): the plant loses the rotor's thrust.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from alloc import sim
from alloc.sim.progress import bar

#: One scenario of each kind.
SCENARIOS = ("wind", "yaw-tuned", "payload-3.4", "failure-1", "failure-1-4", "failure-1-3")
#: `--quick`: shorter flights on a coarser grid (the failures come at 5 s; RK4 at 4 ms is
#: well inside the 20 ms rotor time constant).
QUICK_OVERRIDES: dict[str, Any] = {"duration": 6.0, "dt": 4e-3, "record_every": 5}


def fly(build: Callable[[], list[Any]], quick: bool) -> dict[str, dict[str, dict[str, Any]]]:
    """Per scenario, per method: the flight's metrics and the rotor speeds it reached.
    `build()` gives fresh `compare.Method`s (stateful methods such as WLS's warm start
    must not carry one flight into the next)."""
    overrides = QUICK_OVERRIDES if quick else {}
    out: dict[str, dict[str, dict[str, Any]]] = {}
    count = len(build())
    with bar(len(SCENARIOS) * count, "compare: flights") as advance:
        for scenario in SCENARIOS:
            out[scenario] = {}
            for method in build():
                r = sim.run_scenario(scenario, allocator=method.allocator, **overrides)
                m = r.metrics
                out[scenario][method.name] = {
                    "altitude_rmse": m["altitude_rmse"],
                    "yaw_rmse": m["yaw_rmse"],
                    "position_rmse": m["position_rmse"],
                    "crashed": m["crashed"],
                    "crash_reason": m["crash_reason"],
                    "crash_time": m["crash_time"],
                    "saturated_fraction": m["saturated_fraction"],
                    "rotor_speed_min": float(np.min(r.rotor_speed)),
                    "rotor_speed_max": float(np.max(r.rotor_speed)),
                    "duration": float(r.time[-1]) if len(r.time) else 0.0,
                }
                advance(1)
    return out


def table(flights: dict[str, dict[str, dict[str, Any]]], quick: bool) -> list[str]:
    """Markdown: one row per method, per scenario altitude / yaw RMSE or the crash."""
    names = list(next(iter(flights.values())))
    grid = f" (quick: {QUICK_OVERRIDES})" if quick else " (the scenarios' own durations, dt 1 ms)"
    lines = [
        f"Flights{grid}: altitude / yaw RMSE (m / rad), and the crash if any:",
        "",
        "| method \\ scenario | " + " | ".join(flights) + " |",
        "|---" * (1 + len(flights)) + "|",
    ]
    for name in names:
        cells = []
        for scenario in flights:
            f = flights[scenario][name]
            cell = f"{f['altitude_rmse']:.3f} / {f['yaw_rmse']:.3f}"
            if f["crashed"]:
                cell += f" crash {f['crash_reason']} at {f['crash_time']:.1f} s"
            cells.append(cell)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines
