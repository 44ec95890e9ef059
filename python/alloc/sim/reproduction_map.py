"""The reproduction map: each WCA flight claim (`claims.CLAIMS`) over the simulator
parameters the paper leaves unstated, sampled by a Latin hypercube with a fixed seed.

For each point every run a claim needs is flown with CCA, WCA and the ablation
`"clamped-cca"` (CCA behind WCA's thrust clamp and yaw limit), all points of a scenario
and allocator in lockstep through `alloc.sim.sweep` (the groups spread over an executor's
workers). The map reports, per claim, the fraction of the space
where it holds (with WCA, and with the ablation in WCA's place), which parameters decide it
(the largest difference in that fraction between the lower and upper half of a range, or
between the levels of a choice), and one plot.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from alloc import sim
from alloc.sim.claims import CLAIMS, RUNS, Claim, Verdict
from alloc.sim.scenarios import SimResult

ALLOCATORS = ("cca", "wca", "clamped-cca")
SUBJECTS = ("wca", "clamped-cca")
#: Overrides only the allocators built with WCA's envelope read.
RESERVE_KEYS = ("yaw_reserve_reading", "yaw_reserve_fraction")


@dataclass(frozen=True)
class Parameter:
    """One unstated setting: a range `(low, high)` or a tuple of `levels`, and why."""

    name: str
    low: float = 0.0
    high: float = 0.0
    levels: tuple[Any, ...] = ()
    unit: str = ""
    why: str = ""

    def value(self, u: float) -> Any:
        """The setting at `u` in [0, 1): linear in the range, or the `floor(u n)`-th level."""
        if self.levels:
            return self.levels[min(int(u * len(self.levels)), len(self.levels) - 1)]
        return self.low + u * (self.high - self.low)

    def describe(self) -> str:
        if self.levels:
            return " / ".join(map(str, self.levels))
        return f"{self.low:g} – {self.high:g} {self.unit}".rstrip()


#: The plausible space (the simulator's default inside every range, in brackets in `why`).
SPACE: tuple[Parameter, ...] = (
    Parameter(
        "drag_linear",
        0.1,
        0.6,
        unit="N·s/m",
        why="[0.3] linear (rotor-induced) drag of a 3 kg hexacopter: c₁/m of 0.04–0.2 /s",
    ),
    Parameter(
        "drag_quadratic",
        0.02,
        0.2,
        unit="N·s²/m²",
        why="[0.1] ½ρC_dA with C_dA 0.03–0.3 m² (frame, arms, battery)",
    ),
    Parameter(
        "rotor_time_constant",
        0.01,
        0.08,
        unit="s",
        why="[0.02] first-order motor+propeller response of 10–13 inch props",
    ),
    Parameter(
        "attitude_gain",
        4.0,
        10.0,
        unit="1/s",
        why="[6] attitude-angle P: roll/pitch bandwidth 0.6–1.6 Hz",
    ),
    Parameter(
        "rate_gain",
        12.0,
        30.0,
        unit="1/s",
        why="[20] body-rate P: 2–5 Hz, a few times the attitude loop",
    ),
    Parameter(
        "velocity_gain",
        1.5,
        4.5,
        unit="1/s",
        why="[3] velocity P of the position cascade (altitude loop included)",
    ),
    Parameter(
        "yaw_gain_scale",
        0.5,
        2.0,
        why="[1] scales all three yaw gain sets (slow, tuned, detuned): the paper prints none",
    ),
    Parameter(
        "yaw_reserve_reading",
        levels=("max-thrust", "hover-thrust", "max-yaw-torque"),
        why="[max-thrust] '5 % of the total thrust' as γT_max, γmg, or γ of eq. (8)'s N_max",
    ),
    Parameter(
        "yaw_reserve_fraction",
        0.03,
        0.08,
        why="[0.05] γ: the paper's 5 %, give or take what a rounding or reading could move",
    ),
    Parameter(
        "wind_scale",
        0.7,
        1.3,
        why="[1] eq. (50)'s amplitudes (7, 7.5 m/s) scaled: airspeed vs. wind, gust factor",
    ),
    Parameter(
        "wind_frequency_scale",
        0.7,
        1.3,
        why="[1] eq. (50)'s frequencies (0.5, 0.4 Hz) scaled: rad/s vs Hz is excluded",
    ),
    Parameter(
        "gust_speed",
        3.0,
        9.0,
        unit="m/s",
        why="[5.8] the failure scenarios' 3 s gust (unsized in the paper), along (5, 3, 0)",
    ),
    Parameter(
        "gust_shape",
        levels=("step", "1-cosine"),
        why="[step] the gust's shape: a step or MIL-F-8785C's 1-cosine",
    ),
    Parameter(
        "sensor_delay",
        levels=(0.0, 0.012),
        unit="s",
        why="[0] sensor latency, none or 12 ms (each delay is a lockstep group of its own)",
    ),
)
TUNED_YAW = (3.0, 6.0)
YAW_SETS = {"slow": (1.0, 2.0), "tuned": TUNED_YAW, "detuned": (8.0, 20.0)}
GUST_DIRECTION = np.array([5.0, 3.0, 0.0]) / math.hypot(5.0, 3.0)


def latin_hypercube(n: int, dims: int, seed: int) -> np.ndarray:
    """`n` points in [0, 1)^dims, one in each of the `n` strata of every axis."""
    rng = np.random.default_rng(seed)
    strata = np.stack([rng.permutation(n) for _ in range(dims)], axis=1)
    return (strata + rng.uniform(size=(n, dims))) / n


def sample(n: int, seed: int, space: Sequence[Parameter] = SPACE) -> list[dict[str, Any]]:
    """`n` points of `space` (a Latin hypercube; levels drawn by strata too)."""
    u = latin_hypercube(n, len(space), seed)
    return [{p.name: p.value(float(x)) for p, x in zip(space, row)} for row in u]


def overrides(point: dict[str, Any], key: str, allocator: str) -> dict[str, Any]:
    """The `run_scenario` overrides flying run `key` (of `claims.RUNS`) at `point`."""
    _, extra = RUNS[key]
    o: dict[str, Any] = {k: v for k, v in point.items() if k in _DIRECT}
    o.update(extra)
    s = point.get("yaw_gain_scale", 1.0)
    name = extra.get("yaw_gains", "tuned")
    o["yaw_gains"] = tuple(s * g for g in YAW_SETS[name])
    if key == "wind":
        a, f = point.get("wind_scale", 1.0), point.get("wind_frequency_scale", 1.0)
        o["wind_amplitude"] = (7.0 * a, 7.5 * a)
        o["wind_frequency"] = (0.5 * f, 0.4 * f)
    if key.startswith("failure"):
        o["gust_velocity"] = tuple(float(x) for x in point.get("gust_speed", 0.0) * GUST_DIRECTION)
        o["gust_shape"] = point.get("gust_shape", "step")
    if allocator == "cca":
        for k in RESERVE_KEYS:
            o.pop(k, None)
    return o


_DIRECT = (
    "drag_linear",
    "drag_quadratic",
    "rotor_time_constant",
    "attitude_gain",
    "rate_gain",
    "velocity_gain",
    "sensor_delay",
    *RESERVE_KEYS,
)


def run_group(
    scenario: str, allocator: str, variants: list[dict[str, Any]], common: dict[str, Any]
) -> list[SimResult]:
    """One scenario's variants with one allocator, in lockstep (`alloc.sim.sweep`)."""
    return list(sim.sweep(scenario, allocator, variants, **common))


@dataclass
class ClaimMap:
    """One claim over the sampled points: verdicts per subject, fractions, what decides."""

    claim: Claim
    verdicts: dict[str, list[Verdict]]
    fraction: dict[str, float]
    deciders: list[tuple[str, float, str]]  # (parameter, effect, where it holds more)


@dataclass
class ReproductionMap:
    points: list[dict[str, Any]]
    runs: list[dict[tuple[str, str], SimResult]]
    claims: list[ClaimMap]
    seed: int
    settings: dict[str, Any]
    seconds: float
    space: tuple[Parameter, ...] = SPACE
    notes: list[str] = field(default_factory=list)


def fly(
    points: list[dict[str, Any]],
    common: dict[str, Any],
    executor: Executor | None = None,
    allocators: Sequence[str] = ALLOCATORS,
    keys: Sequence[str] = tuple(RUNS),
    log: Any = None,
    durations: dict[str, float] | None = None,
) -> list[dict[tuple[str, str], SimResult]]:
    """Every run of `keys` at every point with every allocator: one lockstep sweep per
    scenario and allocator (`durations[scenario]` s, else the scenario's own). Returns, per
    point, `runs[key, allocator]`."""
    runs: list[dict[tuple[str, str], SimResult]] = [{} for _ in points]
    scenarios: dict[str, list[str]] = {}
    for key in keys:
        scenarios.setdefault(RUNS[key][0], []).append(key)
    groups = []
    for scenario, scenario_keys in scenarios.items():
        settings = dict(common)
        if durations and scenario in durations:
            settings["duration"] = durations[scenario]
        jobs = [(i, k) for i in range(len(points)) for k in scenario_keys]
        for allocator in allocators:
            variants = [overrides(points[i], k, allocator) for i, k in jobs]
            groups.append((scenario, allocator, jobs, variants, settings))
    # Whole groups go to the workers (lockstep pays off with many variants per group),
    # the largest first.
    groups.sort(key=lambda g: -len(g[3]) * float(g[4].get("duration", 30.0)))
    start = time.perf_counter()
    if executor is None:
        outcomes: Any = (run_group(g[0], g[1], g[3], g[4]) for g in groups)
    else:
        futures = [executor.submit(run_group, g[0], g[1], g[3], g[4]) for g in groups]
        outcomes = (f.result() for f in futures)
    for (scenario, allocator, jobs, variants, _), results in zip(groups, outcomes):
        for (i, k), r in zip(jobs, results):
            runs[i][k, allocator] = r
        if log:
            took = time.perf_counter() - start
            log(f"map: {scenario:<10} {allocator:<12} {len(variants):4d} runs, {took:6.1f} s in")
    return runs


def judge(
    claim: Claim, runs: list[dict[tuple[str, str], SimResult]], subjects: Sequence[str] = SUBJECTS
) -> dict[str, list[Verdict]]:
    return {s: [claim.judge(r, s) for r in runs] for s in subjects}


def deciders(
    points: list[dict[str, Any]], holds: Sequence[bool], space: Sequence[Parameter] = SPACE
) -> list[tuple[str, float, str]]:
    """Per parameter, the largest difference in the fraction where the claim holds between
    two parts of its range (halves, or levels), strongest first."""
    out = []
    h = np.asarray(holds, dtype=float)
    for p in space:
        values = [pt[p.name] for pt in points]
        if p.levels:
            groups = {lv: h[[v == lv for v in values]] for lv in p.levels}
        else:
            mid = 0.5 * (p.low + p.high)
            groups = {
                f"< {mid:g}": h[[v < mid for v in values]],
                f">= {mid:g}": h[[v >= mid for v in values]],
            }
        rates = {str(k): float(g.mean()) for k, g in groups.items() if g.size}
        if len(rates) < 2:
            continue
        best = max(rates, key=lambda k: rates[k])
        effect = max(rates.values()) - min(rates.values())
        out.append((p.name, effect, best))
    return sorted(out, key=lambda x: -x[1])


def build(
    n: int,
    seed: int,
    common: dict[str, Any],
    executor: Executor | None = None,
    log: Any = None,
    space: tuple[Parameter, ...] = SPACE,
    durations: dict[str, float] | None = None,
) -> ReproductionMap:
    """Samples `n` points of `space`, flies them and judges every claim."""
    start = time.perf_counter()
    points = sample(n, seed, space)
    runs = fly(points, common, executor, log=log, durations=durations)
    maps = []
    for claim in CLAIMS:
        verdicts = judge(claim, runs)
        fraction = {s: float(np.mean([v.holds for v in vs])) for s, vs in verdicts.items()}
        decided = deciders(points, [v.holds for v in verdicts["wca"]], space)
        maps.append(ClaimMap(claim, verdicts, fraction, decided))
    return ReproductionMap(
        points,
        runs,
        maps,
        seed,
        {**common, **(durations or {})},
        time.perf_counter() - start,
        space,
    )
