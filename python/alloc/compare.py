"""`python -m alloc compare`: every allocation method side by side on the Table 1
hexacopter and a quadrotor.

Per method, on one seeded set of commands (3 in 4 inside the envelope, the rest beyond it
in torque, 1 in 8 beyond it in thrust): the fraction produced exactly (every axis within
`EXACT_TOL` of its reach), thrust, torque-magnitude, torque-direction and yaw errors (mean
and worst, with the worst commands), and the time per call from Python. Then the
attainable `(L, M)` set each method reaches, exactly, at several thrusts and yaw levels,
against the physical set computed by linear programs (scipy's HiGHS): along each direction
the largest producible torque is found by bisection on the method and by an LP on the
vehicle. Then every hexacopter method flown through one scenario of each kind of the
simulator (`alloc.compare_flights`). Writes `compare.md`, `compare.json` and
`attainable_<vehicle>.png` to `--out`.
"""

from __future__ import annotations

import importlib
import json
import platform
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import numpy.typing as npt
from scipy.optimize import linprog

import alloc
from alloc import compare_flights

Array = npt.NDArray[np.float64]
#: A command counts as produced when every axis is within this fraction of its reach.
EXACT_TOL = 1e-6
#: WCA's yaw reserve `N_max` (N·m) in the comparison (the README's example).
WCA_YAW_RESERVE = 0.05
#: Commands whose (L̂, M̂) is below this fraction of the reach have no direction to keep.
DIRECTION_FLOOR = 1e-3


@dataclass
class Settings:
    """How much work a run does."""

    commands: int
    timing_calls: int
    directions: int
    bisection_steps: int
    thrust_levels: tuple[float, ...]
    yaw_levels: tuple[float, ...]


# At exactly half thrust the planar hexacopter's pseudo-inverse set is the whole set: the
# levels avoid making that the only thrust looked at.
FULL = Settings(4000, 400, 72, 24, (0.2, 0.35, 0.5, 0.75), (0.0, 0.25, 0.5))
QUICK = Settings(300, 30, 24, 12, (0.3,), (0.0, 0.5))


@dataclass
class Method:
    """One row of the comparison: a name and the batch allocation returning `achieved`."""

    name: str
    key: str  # the plot style's allocator key
    batch: Callable[[Array], Array]
    single: Callable[[Array], object]
    allocator: Any  # the object itself, for the flights


def reach(veh: alloc.Multirotor) -> Array:
    """Per axis, `Σ_j |a_ij| max(|lower_j|, |upper_j|)`: the scale of every error."""
    bound = np.maximum(np.abs(veh.lower), np.abs(veh.upper))
    return np.asarray(np.abs(veh.effectiveness) @ bound)


def wls_by_priority(veh: Any) -> Any:
    """WLS weighting thrust first, then roll/pitch, then yaw, on rows scaled to their reach."""
    wv = np.array([100.0, 10.0, 10.0, 1.0]) / reach(veh)
    return alloc.WLS(veh, wv, np.ones(veh.n))


def thrust_range(veh: alloc.Multirotor) -> tuple[float, float]:
    t = veh.effectiveness[0]
    a, b = t * veh.lower, t * veh.upper
    return float(np.minimum(a, b).sum()), float(np.maximum(a, b).sum())


def commands(veh: alloc.Multirotor, k: int, seed: int) -> Array:
    """Seeded commands: thrust over the range (1 in 8 times 1.5), roll/pitch within ±0.3 of
    their reach and yaw within ±0.3 of its reach (1 in 4 of both times 3)."""
    rng = np.random.default_rng(seed)
    r = reach(veh)
    t_lo, t_hi = thrust_range(veh)
    v = np.empty((k, 4))
    v[:, 0] = rng.uniform(t_lo, t_hi, k) * np.where(np.arange(k) % 8 == 7, 1.5, 1.0)
    v[:, 1:] = rng.uniform(-0.3, 0.3, (k, 3)) * r[1:]
    v[:, 1:] *= np.where(np.arange(k) % 4 == 3, 3.0, 1.0)[:, None]
    return v


def _general(name: str, key: str, allocator: Any) -> Method:
    return Method(
        name,
        key,
        lambda c: np.asarray(allocator.allocate_batch(c).achieved),
        allocator.allocate,
        allocator,
    )


def methods(
    veh: alloc.Multirotor, hexa: alloc.Hexacopter | None
) -> tuple[list[Method], dict[str, str]]:
    """The methods that exist in this build for `veh` (WCA and CCA only on the planar
    hexacopter `hexa`), and why others are left out."""
    out: list[Method] = []
    skipped: dict[str, str] = {}
    if hexa is not None:
        # The API tour's yaw reserve, and none (the paper's law for N̂ = 0).
        out.append(_general("WCA", "wca", alloc.WCA(hexa, yaw_reserve=WCA_YAW_RESERVE)))
        out.append(_general("WCA (no yaw reserve)", "wca", alloc.WCA(hexa, yaw_reserve=0.0)))
        out.append(_general("CCA", "cca", alloc.CCA(hexa)))
        clamped = getattr(alloc, "ClampedCCA", None)
        label = "CCA behind WCA's thrust clamp and yaw limit"
        if clamped is None:
            skipped[label] = "alloc.ClampedCCA is not in this build"
        else:
            out.append(_general(label, "clamped-cca", clamped(hexa)))
    else:
        for name in ("WCA", "CCA"):
            skipped[name] = "planar hexacopters only"
    out.append(_general("PseudoInverse", "pseudo-inverse", alloc.PseudoInverse(veh)))
    sequential = getattr(alloc, "SequentialDesaturation", None)
    for mode in ("disabled", "roll-pitch", "roll-pitch-yaw"):
        label = f"SequentialDesaturation ({mode})"
        if sequential is None:
            skipped[label] = "alloc.SequentialDesaturation is not in this build"
        else:
            out.append(_general(label, "sequential-desaturation", sequential(veh, airmode=mode)))
    mixer = getattr(alloc, "PriorityMixer", None)
    if mixer is None:
        skipped["PriorityMixer"] = "alloc.PriorityMixer is not in this build"
    else:
        out.append(_general("PriorityMixer", "priority-mixer", mixer(veh)))
    out.append(_general("WLS", "wls", wls_by_priority(veh)))
    out.append(_general("Prioritized", "prioritized", alloc.Prioritized(veh)))
    return out, skipped


def errors(veh: alloc.Multirotor, v: Array, achieved: Array) -> dict[str, Any]:
    """The error statistics of one method's `achieved` against the commands `v`."""
    r = reach(veh)
    gap = np.abs(achieved - v) / r
    exact = np.all(gap <= EXACT_TOL, axis=1)
    lm, lm_hat = achieved[:, 1:3] / r[1:3], v[:, 1:3] / r[1:3]
    size, size_hat = np.linalg.norm(lm, axis=1), np.linalg.norm(lm_hat, axis=1)
    has_direction = size_hat > DIRECTION_FLOOR
    cos = np.sum(lm * lm_hat, axis=1) / np.maximum(size * size_hat, 1e-300)
    angle = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    angle = np.where(size > 1e-12, angle, 0.0)  # no torque at all: no direction error
    angle = np.where(has_direction, angle, 0.0)
    magnitude = np.abs(size - size_hat)
    worst_dir, worst_thrust = int(np.argmax(angle)), int(np.argmax(gap[:, 0]))
    return {
        "exact_fraction": float(exact.mean()),
        "thrust_error_mean": float(gap[:, 0].mean()),
        "thrust_error_max": float(gap[:, 0].max()),
        "torque_magnitude_error_mean": float(magnitude.mean()),
        "torque_magnitude_error_max": float(magnitude.max()),
        "direction_error_deg_mean": float(angle[has_direction].mean()),
        "direction_error_deg_max": float(angle.max()),
        "yaw_error_mean": float(gap[:, 3].mean()),
        "yaw_error_max": float(gap[:, 3].max()),
        "worst_direction_command": v[worst_dir].tolist(),
        "worst_direction_achieved": achieved[worst_dir].tolist(),
        "worst_thrust_command": v[worst_thrust].tolist(),
        "worst_thrust_achieved": achieved[worst_thrust].tolist(),
    }


def call_times(method: Method, v: Array) -> dict[str, float]:
    """Median, p99 and max of single `allocate` calls from Python, in µs."""
    for row in v[:5]:
        method.single(row)  # warm up
    times = np.empty(len(v))
    for i, row in enumerate(v):
        start = time.perf_counter_ns()
        method.single(row)
        times[i] = (time.perf_counter_ns() - start) / 1e3
    return {
        "time_us_median": float(np.median(times)),
        "time_us_p99": float(np.percentile(times, 99)),
        "time_us_max": float(times.max()),
    }


def physical_radius(veh: alloc.Multirotor, thrust: float, yaw: float, theta: Array) -> Array:
    """Along each direction `θ`, the largest `s` with `(T, s cos θ, s sin θ, N)` producible
    within the bounds (an LP in `(x, s)`, inputs scaled to [0, 1]), in N·m; -1 where even
    `s = 0` is not."""
    a, lo, span = veh.effectiveness, veh.lower, veh.upper - veh.lower
    g = a * span
    base = a @ lo
    n = veh.n
    out = np.empty(len(theta))
    for i, th in enumerate(theta):
        eq = np.zeros((4, n + 1))
        eq[:, :n] = g
        eq[1, n], eq[2, n] = -np.cos(th), -np.sin(th)
        rhs = np.array([thrust, 0.0, 0.0, yaw]) - base
        scale = np.abs(eq).sum(axis=1)
        res = linprog(
            np.r_[np.zeros(n), -1.0],
            A_eq=eq / scale[:, None],
            b_eq=rhs / scale,
            bounds=[(0.0, 1.0)] * n + [(0.0, None)],
            method="highs",
        )
        out[i] = res.x[n] if res.status == 0 else -1.0
    return out


def max_yaw(veh: alloc.Multirotor, thrust: float) -> float:
    """The largest `N` producible with `T = thrust` and `L = M = 0` (an LP)."""
    a, lo, span = veh.effectiveness, veh.lower, veh.upper - veh.lower
    g = a * span
    rhs = np.array([thrust, 0.0, 0.0]) - (a @ lo)[:3]
    res = linprog(-g[3], A_eq=g[:3], b_eq=rhs, bounds=[(0.0, 1.0)] * veh.n, method="highs")
    return float(-res.fun + a[3] @ lo) if res.status == 0 else 0.0


def method_radius(
    veh: alloc.Multirotor,
    method: Method,
    thrust: float,
    yaw: float,
    theta: Array,
    limit: Array,
    steps: int,
) -> Array:
    """Along each direction, the largest torque the method produces exactly (bisection on
    `[0, 1.02 limit]`, all directions in one batch per step)."""
    r = reach(veh)
    lo = np.zeros(len(theta))
    hi = 1.02 * np.maximum(limit, 0.0)

    def produced(s: Array) -> npt.NDArray[np.bool_]:
        v = np.column_stack(
            [np.full(len(s), thrust), s * np.cos(theta), s * np.sin(theta), np.full(len(s), yaw)]
        )
        got = method.batch(v)
        return np.asarray(np.all(np.abs(got - v) <= EXACT_TOL * r, axis=1))

    at_top = produced(hi)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        ok = produced(mid)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    zero_ok = produced(np.zeros(len(theta)))
    return np.where(at_top, hi, np.where(zero_ok, lo, 0.0))


def polygon_area(theta: Array, radius: Array) -> float:
    """Area of the star polygon with `radius[k]` along `theta[k]` (evenly spaced)."""
    r = np.maximum(radius, 0.0)
    step = 2 * np.pi / len(theta)
    return float(0.5 * np.sin(step) * np.sum(r * np.roll(r, -1)))


def attainable(
    veh: alloc.Multirotor, rows: list[Method], settings: Settings
) -> list[dict[str, Any]]:
    """Per (thrust, yaw) level, the physical set's and every method's radii and areas."""
    theta = np.linspace(0.0, 2 * np.pi, settings.directions, endpoint=False)
    t_lo, t_hi = thrust_range(veh)
    out = []
    for tf in settings.thrust_levels:
        thrust = t_lo + tf * (t_hi - t_lo)
        n_top = max_yaw(veh, thrust)
        for yf in settings.yaw_levels:
            yaw = yf * n_top
            limit = physical_radius(veh, thrust, yaw, theta)
            physical = polygon_area(theta, limit)
            level: dict[str, Any] = {
                "thrust_fraction": tf,
                "thrust": thrust,
                "yaw_fraction": yf,
                "yaw": yaw,
                "directions": theta.tolist(),
                "physical_radii": limit.tolist(),
                "physical_area": physical,
                "radii": {},
                "area_fraction": {},
            }
            for m in rows:
                radius = method_radius(veh, m, thrust, yaw, theta, limit, settings.bisection_steps)
                level["radii"][m.name] = radius.tolist()
                level["area_fraction"][m.name] = (
                    polygon_area(theta, radius) / physical if physical > 0 else 0.0
                )
            out.append(level)
    return out


def _colour(key: str) -> str | None:
    try:
        style = importlib.import_module("alloc.plotstyle")
    except ImportError:
        return None
    entry = getattr(style, "ALLOCATORS", {}).get(key)
    return None if entry is None else str(entry[1])


def plot(name: str, result: dict[str, Any], rows: list[Method], path: Path) -> None:
    """One panel per (thrust, yaw) level: the physical set filled, every method's outline."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    levels = result["attainable"]
    thrusts = sorted({lv["thrust_fraction"] for lv in levels})
    yaws = sorted({lv["yaw_fraction"] for lv in levels})
    fig, axes = plt.subplots(
        len(thrusts), len(yaws), figsize=(4.2 * len(yaws), 4.0 * len(thrusts)), squeeze=False
    )
    styles = ["-", "--", ":", "-."]
    for lv in levels:
        ax = axes[thrusts.index(lv["thrust_fraction"])][yaws.index(lv["yaw_fraction"])]
        th = np.array(lv["directions"] + lv["directions"][:1])
        r = np.maximum(np.array(lv["physical_radii"] + lv["physical_radii"][:1]), 0.0)
        ax.fill(r * np.cos(th), r * np.sin(th), color="0.85", label="physical (LP)")
        for i, m in enumerate(rows):
            rr = np.array(lv["radii"][m.name] + lv["radii"][m.name][:1])
            ax.plot(
                rr * np.cos(th),
                rr * np.sin(th),
                styles[i % len(styles)],
                color=_colour(m.key),
                lw=1.2,
                label=m.name,
            )
        ax.set_title(
            f"T = {lv['thrust']:.1f} N ({lv['thrust_fraction']:.0%}), "
            f"N = {lv['yaw']:.3f} N·m ({lv['yaw_fraction']:.0%} of max)",
            fontsize=9,
        )
        ax.set_xlabel("L (N·m)")
        ax.set_ylabel("M (N·m)")
        ax.set_aspect("equal")
    axes[0][0].legend(fontsize=7, loc="lower left")
    fig.suptitle(f"{name}: (L, M) produced exactly")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def vehicles() -> list[tuple[str, alloc.Multirotor, alloc.Hexacopter | None]]:
    """The Table 1 hexacopter and a 1.5 kg-class quadrotor × (PX4 numbering)."""
    hexa = alloc.Hexacopter.ducard_hua_2023()
    quad = alloc.Multirotor.quad_x(arm=0.2, kf=1.5e-5, km=2.4e-7, omega_min=100.0, omega_max=1000.0)
    return [
        ("hexacopter (Table 1)", alloc.Multirotor.from_hexacopter(hexa), hexa),
        ("quadrotor x", quad, None),
    ]


def _table(result: dict[str, Any]) -> list[str]:
    lines = [
        "| method | exact | thrust err mean / max | torque mag err mean / max "
        "| direction err mean / max (°) | yaw err mean / max | µs/call median / p99 |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, m in result["methods"].items():
        lines.append(
            f"| {name} | {m['exact_fraction']:.1%} "
            f"| {m['thrust_error_mean']:.2e} / {m['thrust_error_max']:.2e} "
            f"| {m['torque_magnitude_error_mean']:.2e} / {m['torque_magnitude_error_max']:.2e} "
            f"| {m['direction_error_deg_mean']:.2f} / {m['direction_error_deg_max']:.1f} "
            f"| {m['yaw_error_mean']:.2e} / {m['yaw_error_max']:.2e} "
            f"| {m['time_us_median']:.1f} / {m['time_us_p99']:.1f} |"
        )
    lines += ["", "Attainable (L, M) area reached exactly, as a fraction of the physical set:", ""]
    levels = result["attainable"]
    names = list(result["methods"])
    lines.append("| T | N | physical area (N·m)² | " + " | ".join(names) + " |")
    lines.append("|---" * (3 + len(names)) + "|")
    for lv in levels:
        cells = " | ".join(f"{lv['area_fraction'][n]:.3f}" for n in names)
        lines.append(
            f"| {lv['thrust_fraction']:.0%} | {lv['yaw_fraction']:.0%} "
            f"| {lv['physical_area']:.4g} | {cells} |"
        )
    return lines


def _fresh(veh: alloc.Multirotor, hexa: alloc.Hexacopter) -> Callable[[], list[Method]]:
    """Builds the methods anew (for one flight each: WLS's warm start is state)."""
    return lambda: methods(veh, hexa)[0]


def run(out: str, quick: bool) -> dict[str, Any]:
    """Runs the comparison, writes its files to `out` and prints the tables."""
    settings = QUICK if quick else FULL
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    report: dict[str, Any] = {
        "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
        "python": platform.python_version(),
        "quick": quick,
        "commands": settings.commands,
        "exact_tolerance": EXACT_TOL,
        "vehicles": {},
    }
    md = ["# Allocation methods compared", ""]
    md.append(
        f"{settings.commands} seeded commands per vehicle; errors are fractions of each axis's "
        f"reach; 'exact' means every axis within {EXACT_TOL:g} of its reach. Run: "
        f"{report['machine']}, Python {report['python']}{' (quick)' if quick else ''}."
    )
    for index, (name, veh, hexa) in enumerate(vehicles()):
        rows, skipped = methods(veh, hexa)
        for label, why in skipped.items():
            print(f"{name}: {label} skipped ({why})")
        v = commands(veh, settings.commands, seed=index + 1)
        result: dict[str, Any] = {"methods": {}, "skipped": skipped}
        for m in rows:
            stats = errors(veh, v, m.batch(v))
            stats.update(call_times(m, v[: settings.timing_calls]))
            result["methods"][m.name] = stats
        result["attainable"] = attainable(veh, rows, settings)
        report["vehicles"][name] = result
        slug = name.split(" ")[0]
        plot(name, result, rows, folder / f"attainable_{slug}.png")
        md += ["", f"## {name}", "", *_table(result)]
        if skipped:
            md += ["", "Not in this build: " + "; ".join(f"{k} ({w})" for k, w in skipped.items())]
        if hexa is not None:
            result["flights"] = compare_flights.fly(_fresh(veh, hexa), quick)
            md += ["", *compare_flights.table(result["flights"], quick)]
    text = "\n".join(md) + "\n"
    (folder / "compare.md").write_text(text, encoding="utf-8")
    (folder / "compare.json").write_text(json.dumps(report, indent=1), encoding="utf-8")
    print(text)
    return report
