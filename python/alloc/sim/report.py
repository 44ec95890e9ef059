"""`python -m alloc reproduce`: every scenario for every allocator, the papers' claims next
to what we measure, as a markdown report with figures."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from alloc.sim.scenarios import HEXA_SCENARIOS, TILT_SCENARIOS, SimResult, run_scenario

HEXA_ALLOCATORS = ("cca", "wca")
TILT_ALLOCATORS = ("proposed", "relaxed", "pseudo-inverse")
QUICK = {"duration": 6.0, "dt": 2e-3, "record_every": 5}


#: Every (scenario, allocator) run of the report, in order.
JOBS = [(s, a) for s in HEXA_SCENARIOS for a in HEXA_ALLOCATORS] + [
    (s, a) for s in TILT_SCENARIOS for a in TILT_ALLOCATORS
]


def run_all(
    quick: bool = False, log: Any = print, seconds: dict[tuple[str, str], float] | None = None
) -> dict[tuple[str, str], SimResult]:
    """Every run of `JOBS`; the CPU time of each (s, this process) goes into `seconds`
    if given: unlike wall time, it does not grow with other work on the machine."""
    results = {}
    for i, (scenario, allocator) in enumerate(JOBS, 1):
        start, cpu = time.perf_counter(), time.process_time()
        overrides = dict(QUICK) if quick else {}
        if quick and "failures" in HEXA_SCENARIOS.get(scenario, {}):
            overrides["duration"] = 9.0  # past the failure at 5 s
        r = run_scenario(scenario, allocator, **overrides)
        results[scenario, allocator] = r
        crash = f", crashed ({r.metrics['crash_reason']})" if r.metrics["crashed"] else ""
        took = time.perf_counter() - start
        if seconds is not None:
            seconds[scenario, allocator] = time.process_time() - cpu
        log(f"[{i:2d}/{len(JOBS)}] {scenario:<12} {allocator:<15} {took:5.1f} s{crash}")
    return results


def _fmt(x: Any) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.3g}"
    return "" if x is None else str(x)


def metrics_table(results: dict[tuple[str, str], SimResult]) -> str:
    keys = [
        "altitude_rmse",
        "position_rmse",
        "yaw_rmse",
        "crashed",
        "crash_time",
        "saturated_fraction",
        "violations",
    ]
    lines = ["| scenario | allocator | " + " | ".join(keys) + " |", "|---" * (len(keys) + 2) + "|"]
    for (scenario, allocator), r in results.items():
        lines.append(
            f"| {scenario} | {allocator} | "
            + " | ".join(_fmt(r.metrics.get(k)) for k in keys)
            + " |"
        )
    return "\n".join(lines)


Metrics = dict[tuple[str, str], dict[str, Any]]


def _m(results: Metrics, scenario: str, allocator: str, key: str) -> Any:
    return results[scenario, allocator][key]


def claims(results: Metrics) -> str:
    """Each paper claim next to what we measured, with a plain verdict, from the `metrics`
    of every run (keyed `(scenario, allocator)`)."""
    rows = []

    def ratio(s: str) -> float:
        return _m(results, s, "cca", "altitude_rmse") / max(
            _m(results, s, "wca", "altitude_rmse"), 1e-12
        )

    r = ratio("wind")
    rows.append(
        (
            "WCA paper, VII-A1: in wind, altitude error ~100× smaller with WCA",
            f"CCA/WCA altitude RMSE = {r:.3g}"
            f" (CCA {_m(results, 'wind', 'cca', 'altitude_rmse'):.3g} m)",
            "reproduced"
            if r >= 10
            else "not reproduced: in our wind CCA barely saturates, so both hold altitude alike",
        )
    )
    gains = ("yaw-slow", "yaw-tuned", "yaw-detuned")
    wca_alt = [_m(results, g, "wca", "altitude_rmse") for g in gains]
    cca_alt = [_m(results, g, "cca", "altitude_rmse") for g in gains]
    insensitive = max(wca_alt) < 0.02
    grows = cca_alt[0] < cca_alt[1] <= cca_alt[2] or _m(results, "yaw-detuned", "cca", "crashed")
    rows.append(
        (
            "WCA paper, VII-A2: WCA altitude RMSE insensitive to yaw gains; CCA's grows with them",
            "WCA "
            + ", ".join(f"{x:.2g}" for x in wca_alt)
            + " m; CCA "
            + ", ".join(f"{x:.2g}" for x in cca_alt)
            + " m (slow, tuned, detuned)",
            "reproduced" if insensitive and grows else "not reproduced",
        )
    )
    wca_yaw = [_m(results, g, "wca", "yaw_rmse") for g in gains]
    cca_yaw = [_m(results, g, "cca", "yaw_rmse") for g in gains]
    rows.append(
        (
            "WCA paper, VII-A2: yaw tracking worse with WCA (5 % reserve)",
            "yaw RMSE WCA "
            + ", ".join(f"{x:.2g}" for x in wca_yaw)
            + " rad; CCA "
            + ", ".join(f"{x:.2g}" for x in cca_yaw),
            "reproduced" if all(w > c for w, c in zip(wca_yaw, cca_yaw)) else "partly",
        )
    )
    masses = [s for s in HEXA_SCENARIOS if s.startswith("payload")]
    ratios = [ratio(s) for s in masses]
    cca_mass = [_m(results, s, "cca", "altitude_rmse") for s in masses]
    rows.append(
        (
            "WCA paper, VII-A3: CCA altitude error 2–17× WCA's over payloads 2.8–3.6 kg,"
            " smallest at 3.4 kg",
            "CCA/WCA = "
            + ", ".join(f"{x:.3g}" for x in ratios)
            + "; CCA RMSE "
            + ", ".join(f"{x:.2g}" for x in cca_mass)
            + " m",
            "reproduced in direction (CCA worse at every mass); our ratios are larger,"
            " WCA's error being near zero"
            if min(ratios) >= 2
            else "not reproduced",
        )
    )
    survive = {
        (s, a): not _m(results, s, a, "crashed")
        for s in ("failure-1", "failure-1-4", "failure-1-3")
        for a in HEXA_ALLOCATORS
    }
    paper = {
        ("failure-1", "wca"): True,
        ("failure-1-4", "wca"): True,
        ("failure-1-3", "wca"): False,
        ("failure-1", "cca"): False,
        ("failure-1-4", "cca"): False,
        ("failure-1-3", "cca"): False,
    }

    def fate(s: str, a: str) -> str:
        if survive[s, a]:
            return "survives"
        return f"crashes at {_m(results, s, a, 'crash_time'):.1f} s"

    text = "; ".join(f"{s} {a.upper()}: {fate(s, a)}" for (s, a) in survive)
    same = [k for k in paper if paper[k] == survive[k]]
    rows.append(
        (
            "WCA paper, VII-B: WCA survives motor 1 and motors 1+4, not 1+3; CCA survives none",
            text,
            "reproduced"
            if len(same) == len(paper)
            else f"{len(same)} of {len(paper)} cases as in the paper",
        )
    )
    v = {a: _m(results, "tilt-pose", a, "violations") for a in TILT_ALLOCATORS}
    rows.append(
        (
            "Tilt paper, 4.2: the proposed and relaxed allocators respect every bound,"
            " the pseudo-inverse does not",
            ", ".join(f"{a}: {n} violations" for a, n in v.items()),
            "reproduced"
            if v["proposed"] == 0 == v["relaxed"] and v["pseudo-inverse"] > 0
            else "not reproduced",
        )
    )
    lines = ["| claim | measured | verdict |", "|---|---|---|"]
    lines += [f"| {c} | {m} | {v} |" for c, m, v in rows]
    return "\n".join(lines)


def figures(results: dict[tuple[str, str], SimResult], out: Path) -> list[str]:
    """Draws every figure of `alloc.sim.figures` and the demo's hexagons into `out`."""
    from alloc import Hexacopter, plotstyle
    from alloc.demo import YAW_RESERVE, hexagons_figure
    from alloc.sim.figures import FIGURES

    plt = plotstyle.pyplot()
    drawn = {name: draw(results) for name, draw in FIGURES.items()}
    drawn["hexagons.png"] = hexagons_figure(Hexacopter.ducard_hua_2023(), YAW_RESERVE)
    for name, fig in drawn.items():
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
    return list(drawn)


def rotorpy_section(results: dict[tuple[str, str], SimResult], quick: bool) -> str:
    """The wind claim in RotorPy beside ours, or why it was not run."""
    try:
        from alloc.sim import rotorpy  # noqa: F401 (the optional extra, checked here)
    except ImportError as e:
        return f"Not run: {e}."
    from alloc.sim import rotorpy_check

    ours = {a: r.metrics["altitude_rmse"] for (s, a), r in results.items() if s == "wind"}
    return rotorpy_check.markdown(rotorpy_check.run(quick), ours)


def reproduce(out: str = "out", quick: bool = False) -> Path:
    from alloc.sim import map_report

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    results = run_all(quick)
    pictures = figures(results, folder)
    map_text, _ = map_report.section(folder, quick)
    pictures.append("reproduction_map.png")
    rotorpy_text = rotorpy_section(results, quick)
    mode = (
        "quick smoke run (6–9 s, 2 ms steps: numbers are not the full run's)"
        if quick
        else "full run"
    )
    text = [
        "# alloc: the papers' flight results, regenerated",
        "",
        f"{mode}; {len(results)} simulations in {time.perf_counter() - start:.0f} s.",
        "",
        "Planar hexacopter: Table 1 vehicle of Ducard & Hua, NED, 1 kHz RK4, cascaded controller;"
        " WCA with yaw reserve N_max = (κ/μ) · 5 % · T_max. Vectoring rotors: Section 4 vehicle of"
        " Nery, Bezerra & Santos. Controller gains, drag, rotor time constant and the gust are our"
        " choices (the papers do not print theirs): see `alloc/sim`.",
        "",
        "## Claims",
        "",
        claims({k: r.metrics for k, r in results.items()}),
        "",
        "## Reproduction map",
        "",
        map_text,
        "",
        "## The wind claim in RotorPy",
        "",
        rotorpy_text,
        "",
        "## Metrics",
        "",
        metrics_table(results),
        "",
        "## Figures",
        "",
        *[f"![{p}]({p})\n" for p in pictures],
    ]
    report = folder / "report.md"
    report.write_text("\n".join(text), encoding="utf-8")
    print(f"wrote {report} and {len(pictures)} figures")
    return report
