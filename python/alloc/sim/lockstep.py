"""Many variants of one scenario in lockstep: `sweep`.

The variants' states are the columns of one array (19, k) integrated by the same laws as a
single run (`alloc.sim.numeric.ARRAY` in place of `SCALAR`), with one `allocate_batch` per
time step for each allocator; a variant that crashes is frozen and leaves the others alone.
Variants whose vehicle, time grid or delays differ run as separate lockstep groups, chunks
of variants may go to any `concurrent.futures.Executor`.
"""

from __future__ import annotations

import math
import os
from collections import deque
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor
from typing import Any

import numpy as np

import alloc
from alloc.sim import overrides as ov
from alloc.sim import scenarios as sc
from alloc.sim.hexacopter import CascadedController, Failure, Gains, HexacopterPlant
from alloc.sim.numeric import ARRAY
from alloc.sim.progress import bar
from alloc.sim.rigid_body import ACT, quaternion_to_euler, rk4_step
from alloc.sim.wind import WindBank

#: Allocators whose `allocate_batch` is used (anything else is called row by row).
BATCH_ALLOCATORS = (alloc.WCA, alloc.CCA, alloc.ClampedCCA)


def sweep(
    name: str,
    allocator: Any = None,
    variants: Sequence[Mapping[str, Any]] = (),
    executor: Executor | None = None,
    *,
    progress: bool | None = None,
    **common: Any,
) -> list[sc.SimResult]:
    """Runs scenario `name` once per variant (a dict of `run_scenario` overrides, on top of
    the overrides `common`) and returns their `SimResult`s in order: the same results as
    `run_scenario(name, allocator, **common, **variant)` one by one (to round-off).

    Hexacopter scenarios run in lockstep (one vectorised simulation per group of variants
    sharing vehicle, `dt`, `duration`, `record_every` and delays); `tilt-pose` variants run
    one after the other. With `executor` (any `concurrent.futures.Executor`: a process pool,
    Dask's `Client.get_executor()`, …) the variants are split into one chunk per worker
    (`executor._max_workers` if it has one, else the CPU count) and the chunks run there;
    the allocator must then pickle. `progress`: a progress bar (None: only on a terminal
    and not under CI).

    Every variant is checked before anything runs; a bad one raises
    `alloc.InvalidParameterError` naming it (`variant 3: …`).
    """
    if isinstance(variants, Mapping) or not isinstance(variants, Sequence):
        raise alloc.InvalidParameterError(
            f"variants must be a list of dicts of overrides, got {variants!r}"
        )
    jobs, prepared = [], []
    for i, v in enumerate(variants):
        if not isinstance(v, Mapping):
            raise alloc.InvalidParameterError(f"variant {i} must be a dict of overrides, got {v!r}")
        overrides = {**common, **v}
        try:
            prepared.append(sc.prepare(name, allocator, overrides))
        except alloc.InvalidParameterError as e:
            raise alloc.InvalidParameterError(f"variant {i}: {e}") from None
        jobs.append(overrides)
    if executor is None:
        return run_chunk(name, allocator, jobs, progress, prepared)
    if not isinstance(executor, Executor):
        raise alloc.InvalidParameterError(
            f"executor must be a concurrent.futures.Executor or None, got {executor!r}"
        )
    workers = getattr(executor, "_max_workers", None) or os.cpu_count() or 1
    size = max(1, math.ceil(len(jobs) / workers))
    chunks = [jobs[i : i + size] for i in range(0, len(jobs), size)]
    futures = [executor.submit(run_chunk, name, allocator, c, False) for c in chunks]
    results: list[sc.SimResult] = []
    with bar(len(chunks), f"{name}: chunks", progress) as advance:
        for f in futures:
            results += f.result()
            advance(1)
    return results


def run_chunk(
    name: str,
    allocator: Any,
    jobs: list[dict[str, Any]],
    progress: bool | None,
    prepared: list[tuple[Any, dict[str, Any]]] | None = None,
) -> list[sc.SimResult]:
    """The runs of `jobs` (override dicts), here, in lockstep groups (`prepared`: their
    `scenarios.prepare`, if done already)."""
    if name in sc.TILT_SCENARIOS:
        out = []
        with bar(len(jobs), name, progress) as advance:
            for overrides in jobs:
                out.append(sc.run_scenario(name, allocator, **overrides))
                advance(1)
        return out
    if prepared is None:
        prepared = [sc.prepare(name, allocator, overrides) for overrides in jobs]
    groups: dict[Any, list[int]] = {}
    for i, (_, o) in enumerate(prepared):
        key = (
            o["vehicle"] or alloc.Hexacopter.ducard_hua_2023(),
            o["dt"],
            o["duration"],
            o["record_every"],
            ov.delay_steps(o, "sensor_delay"),
            ov.delay_steps(o, "actuator_delay"),
        )
        groups.setdefault(key, []).append(i)
    results: list[Any] = [None] * len(jobs)
    for (hexa, *_), members in groups.items():
        runs = _lockstep(name, hexa, [prepared[i] for i in members], progress)
        for i, r in zip(members, runs):
            results[i] = r
    return results


def _common(values: list[Any]) -> Any:
    """One value if every variant has it (a 0-d array: NumPy multiplies an array by it
    faster than by a Python float), else an array (k,)."""
    first = values[0]
    if all(v == first for v in values):
        return np.array(float(first))
    return np.array(values, dtype=float)


def _failure_layers(failures: list[tuple[Failure, ...]]) -> list[tuple[int, Any, Any]]:
    """Per rotor, the j-th failure of that rotor in each variant (never, if it has none)."""
    layers = []
    for rotor in range(1, 7):
        per_variant = [[f for f in fs if f.rotor == rotor] for fs in failures]
        for j in range(max(len(p) for p in per_variant)):
            time = [p[j].time if j < len(p) else math.inf for p in per_variant]
            eff = [p[j].effectiveness if j < len(p) else 1.0 for p in per_variant]
            layers.append((rotor - 1, np.array(time), np.array(eff)))
    return layers


def _lockstep(
    name: str, hexa: alloc.Hexacopter, runs: list[tuple[Any, dict[str, Any]]], progress: Any
) -> list[sc.SimResult]:
    k = len(runs)
    os_ = [o for _, o in runs]
    o0 = os_[0]
    # One allocator object per distinct allocator (WCA by yaw reserve).
    allocators: dict[Any, tuple[str, Any, list[int]]] = {}
    labels = []
    for i, (allocator, o) in enumerate(runs):
        if isinstance(allocator, str) and allocator == "wca":
            key: Any = (
                "wca",
                sc.yaw_reserve(
                    hexa, o["yaw_reserve_reading"], o["yaw_reserve_fraction"], o["mass"]
                ),
            )
        else:
            key = ("object", id(allocator)) if not isinstance(allocator, str) else allocator
        if key not in allocators:
            label, obj = sc._hexa_allocator(allocator, hexa, o)
            allocators[key] = (label, obj, [])
        allocators[key][2].append(i)
        labels.append(allocators[key][0])
    failures = [sc.failures_of(o) for o in os_]
    masses = [o["mass"] for o in os_]
    mass = _common(masses)
    plant = HexacopterPlant(
        hexa,
        mass=mass,
        rotor_time_constant=_common([o["rotor_time_constant"] for o in os_]),
        drag_linear=_common([o["drag_linear"] for o in os_]),
        drag_quadratic=_common([o["drag_quadratic"] for o in os_]),
        wind=WindBank([sc.hexacopter_wind(o) for o in os_]),
        ops=ARRAY,
    )
    plant.layers = _failure_layers(failures)
    controller_inertia = tuple(np.array(j) for j in plant.inertia)
    plant.inertia = controller_inertia
    plant.omega_min, plant.omega_max = np.array(hexa.omega_min), np.array(hexa.omega_max)
    yaw = [sc.yaw_gain_pair(o) for o in os_]
    gains = Gains(
        yaw=_common([y[0] for y in yaw]),
        yaw_rate=_common([y[1] for y in yaw]),
        **{f: _common([o[key] for o in os_]) for key, f in ov.HEXA_GAINS.items()},
    )
    controller = CascadedController(gains, mass=mass, inertia=controller_inertia, ops=ARRAY)
    start = (0.0, 0.0, -sc.HOVER_ALTITUDE)
    state = np.array(
        [HexacopterPlant(hexa, mass=m).initial_state(start) for m in masses], dtype=float
    ).T.copy()
    yaw_reference = _yaw_reference(np.array([o["yaw_steps"] for o in os_]))
    dt, every = o0["dt"], o0["record_every"]
    step_0d = np.array(dt)
    steps = round(o0["duration"] / dt)
    seen = deque([state] * ov.delay_steps(o0, "sensor_delay"))
    omega = state[ACT : ACT + 6].T.copy()
    achieved = np.zeros((k, 4))
    pending = deque([omega.copy()] * ov.delay_steps(o0, "actuator_delay"))
    groups = [(label, obj, np.array(members)) for label, obj, members in allocators.values()]
    alive = np.ones(k, dtype=bool)
    everyone = True  # `alive.all()`, kept as a bool
    calls = np.zeros(k, dtype=np.int64)  # plus `common_calls`, the steps all started
    common_calls = 0
    saturated = np.zeros(k, dtype=np.int64)
    checked: set[int] = set()
    crash: list[Any] = [None] * k
    crash_time: list[Any] = [None] * k
    records: dict[str, list[Any]] = {key: [] for key in ("t", "p", "e", "y", "w", "u", "a")}
    rows = np.zeros(k, dtype=np.int64)
    with np.errstate(all="ignore"), bar(steps, f"{name}: {k} variants", progress) as advance:
        for step in range(steps):
            t = step * dt
            if everyone:
                common_calls += 1
            else:
                calls += alive
            yaw_ref = yaw_reference(t)
            seen.append(state)
            u = np.array(controller(seen.popleft(), start, yaw_ref, step_0d), dtype=float)
            u = (u if u.shape == (4, k) else np.broadcast_to(u, (4, k))).T.copy()
            if not np.isfinite(u).all():
                bad = alive & ~np.isfinite(u).all(axis=1)
                for j in np.flatnonzero(bad):
                    crash[j], crash_time[j] = "divergence", t
                alive &= ~bad
                everyone = bool(alive.all())
            for label, obj, members in groups:
                idx: Any = members if everyone else members[alive[members]]
                if everyone and len(groups) == 1:
                    idx = slice(None)  # views, not copies
                if isinstance(idx, slice) or idx.size:
                    _allocate(
                        label, obj, u, idx, omega, achieved, saturated, checked, plant, step, t
                    )
            if pending:
                pending.append(omega.copy())
                plant.command = pending.popleft().T
            else:  # a view: `omega` changes only at the next step's allocation
                plant.command = omega.T
            if step % every == 0:
                euler: np.ndarray = np.array(quaternion_to_euler(state[6:10], ARRAY))
                records["t"].append(t)
                records["p"].append(state[0:3].T.copy())
                records["e"].append(euler.T)
                records["y"].append(np.broadcast_to(yaw_ref, (k,)))
                records["w"].append(state[ACT : ACT + 6].T.copy())
                records["u"].append(u)
                records["a"].append(achieved.copy())
                rows += alive
                codes = sc.crash_codes(state[0:3], state[3:6], euler, 0.0, False)
                if codes.any():
                    for j in np.flatnonzero(alive & (codes > 0)):
                        crash[j], crash_time[j] = sc.CRASH_REASONS[codes[j]], t
                    alive &= codes == 0
                    everyone = bool(alive.all())
            if not everyone and not alive.any():
                break
            new = rk4_step(plant.derivative, t, state, dt, ARRAY)
            state = new if everyone else np.where(alive, new, state)
            advance(1)
    stacked = {key: np.array(rows) for key, rows in records.items()}
    return [
        _result(
            name,
            labels[i],
            stacked,
            i,
            int(rows[i]),
            crash[i],
            crash_time[i],
            int(saturated[i]),
            int(calls[i]) + common_calls,
        )
        for i in range(k)
    ]


def _yaw_reference(flags: np.ndarray) -> Any:
    """The yaw reference as a function of `t`: the yaw steps for the variants that fly
    them (a float when all or none do)."""
    if flags.all():
        return sc.yaw_steps
    if not flags.any():
        return lambda t: 0.0
    return lambda t: np.where(flags, sc.yaw_steps(t), 0.0)


def _allocate(
    label: str,
    obj: Any,
    u: np.ndarray,
    idx: Any,
    omega: np.ndarray,
    achieved: np.ndarray,
    saturated: np.ndarray,
    checked: set[int],
    plant: Any,
    step: int,
    t: float,
) -> None:
    """The allocations of rows `idx` (indices or a slice) of `u` into `omega`,
    `achieved`, `saturated`."""
    if isinstance(obj, BATCH_ALLOCATORS):
        r = obj.allocate_batch(u[idx])
        omega[idx], achieved[idx] = r.omega, r.achieved
        saturated[idx] += r.saturated
        return
    for i in np.arange(len(u))[idx]:
        r = obj.allocate(u[i].tolist())
        if i not in checked:
            sc._check_first_result(r, label, plant, False)
            checked.add(int(i))
        w = np.asarray(r.omega, dtype=float).reshape(-1)
        if w.size != 6:
            sc._refuse_result(label, False, f"wrong count of values at step {step} (t = {t:g} s)")
        if not np.isfinite(w).all():
            sc._refuse_result(
                label, False, f"NaN or infinities at step {step} (t = {t:g} s): omega {w.tolist()}"
            )
        omega[i] = w
        achieved[i] = np.asarray(r.achieved, dtype=float)
        saturated[i] += bool(r.saturated)


def _result(
    name: str,
    label: str,
    records: dict[str, Any],
    i: int,
    n: int,
    crashed: Any,
    crash_time: Any,
    saturated: int,
    calls: int,
) -> sc.SimResult:
    def column(key: str) -> np.ndarray:
        rows = records[key]
        return np.ascontiguousarray(rows[:n, i]) if n else np.array([])

    yaw = column("y")
    res = sc.SimResult(
        scenario=name,
        allocator=label,
        time=np.array(records["t"][:n]),
        position=column("p"),
        position_ref=np.tile((0.0, 0.0, -sc.HOVER_ALTITUDE), (n, 1)),
        attitude=column("e"),
        attitude_ref=np.column_stack([np.zeros(n), np.zeros(n), yaw]),
        rotor_speed=column("w"),
        command=column("u"),
        achieved=column("a"),
    )
    sc.finish(res, crashed, crash_time, saturated, calls)
    return res
