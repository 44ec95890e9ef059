"""The wind claim (VII-A1) again in RotorPy, an independent simulator: the Table 1
hexacopter with CCA, WCA and the ablation, and RotorPy's own quadrotor with the general
allocators, hovering in eq. (50)'s wind under RotorPy's SE3 controller."""

from __future__ import annotations

import time
from typing import Any

import alloc
from alloc.sim import claims
from alloc.sim.overrides import HEXA_DEFAULTS
from alloc.sim.scenarios import SimResult, _hexa_allocator

HEXA_ALLOCATORS = ("cca", "wca", "clamped-cca")


def hexa_allocator(name: str, hexa: alloc.Hexacopter) -> Any:
    """The allocator `run_scenario` builds by `name`, with the simulator's default settings
    (the same yaw reserve)."""
    return _hexa_allocator(name, hexa, dict(HEXA_DEFAULTS))[1]


def quad_allocators(params: dict[str, Any]) -> dict[str, Any]:
    """The general allocators of `alloc.Multirotor` for a RotorPy quadrotor, by name (none
    when this build has no `Multirotor`)."""
    from alloc.sim import rotorpy as rp

    if not hasattr(alloc, "Multirotor"):
        return {}
    from alloc.compare import wls_by_priority

    vehicle = rp.multirotor_from_params(params)
    names = ("PseudoInverse", "SequentialDesaturation", "PriorityMixer", "Prioritized")
    methods = {n: getattr(alloc, n)(vehicle) for n in names if hasattr(alloc, n)}
    methods["WLS"] = wls_by_priority(vehicle)  # WLS has no default weights
    return methods


def run(quick: bool, log: Any = print) -> dict[str, dict[str, SimResult]]:
    from alloc.sim import rotorpy as rp

    duration = 10.0 if quick else 40.0
    hexa = alloc.Hexacopter.ducard_hua_2023()
    params = rp.hexacopter_params(hexa.allocation_matrix, hexa.omega_min, hexa.omega_max)
    out: dict[str, dict[str, SimResult]] = {"hexacopter": {}, "quadrotor": {}}
    jobs = [("hexacopter", n, hexa_allocator(n, hexa), params) for n in HEXA_ALLOCATORS]
    jobs += [
        ("quadrotor", n, a, rp.HUMMINGBIRD) for n, a in quad_allocators(rp.HUMMINGBIRD).items()
    ]
    for vehicle, name, allocator, p in jobs:
        start = time.perf_counter()
        r = rp.fly(allocator, p, duration=duration, wind=rp.paper_wind(), label=name)
        out[vehicle][name] = r
        log(f"rotorpy: {vehicle:<10} {name:<22} {time.perf_counter() - start:5.1f} s")
    return out


def markdown(results: dict[str, dict[str, SimResult]], ours: dict[str, float] | None) -> str:
    """The RotorPy runs as a table, with the claim's verdict there and, from `ours`
    (altitude RMSE by allocator in our simulator's `wind` run), here."""
    hexa = results["hexacopter"]
    runs = {("wind", a): r for a, r in hexa.items()}
    lines = [
        "| vehicle | allocator | altitude RMSE [m] | position RMSE [m] | crashed |"
        + (" ours: altitude RMSE [m] |" if ours else ""),
        "|---|---|---|---|---|" + ("---|" if ours else ""),
    ]
    for vehicle, by_name in results.items():
        for name, r in by_name.items():
            m = r.metrics
            mine = (
                f" {ours[name]:.3g} |"
                if ours and vehicle == "hexacopter" and name in ours
                else (" |" if ours else "")
            )
            lines.append(
                f"| {vehicle} | {name} | {m['altitude_rmse']:.3g} | {m['position_rmse']:.3g} |"
                f" {'yes' if m['crashed'] else 'no'} |{mine}"
            )
    verdict = claims.wind(runs, "wca")
    ratio = 10 ** (verdict.margin + claims.math.log10(claims.WIND_FACTOR))
    lines += [
        "",
        f"Wind claim in RotorPy (hexacopter): CCA/WCA altitude RMSE = {ratio:.3g} —"
        f" {'holds' if verdict.holds else 'does not hold'} (~100× asked: ≥ 32).",
    ]
    if ours:
        lines.append(
            f"In our simulator (same wind, our cascaded controller): CCA/WCA ="
            f" {ours['cca'] / max(ours['wca'], 1e-300):.3g}."
        )
    return "\n".join(lines)
