"""The reproduction map as markdown and as one figure (a panel per claim)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from alloc.sim.reproduction_map import ClaimMap, Parameter, ReproductionMap

#: A parameter "decides" a claim when the fraction where it holds differs by this much
#: between the halves of its range (or its levels).
DECISIVE = 0.25


#: Edges are capped at ±3 (decades, or cases), so that a crash (an infinite edge) counts as
#: a large finite one; an edge of WCA's below 0.3 (a factor 2) is too small to share out.
EDGE_CAP = 3.0
EDGE_MIN = 0.3


def advantage_kept(cm: ClaimMap, m: ReproductionMap) -> float | str:
    """The median, over the points where WCA has an edge over CCA (at least `EDGE_MIN`),
    of the ablation's edge divided by WCA's, both capped at `EDGE_CAP` (1: the clamp and
    yaw limit deliver it all, 0: the weight laws do); or why there is none."""
    if cm.claim.advantage is None:
        return "n/a (CCA only)"
    kept = []
    for runs in m.runs:
        edges = [cm.claim.advantage(runs, s) for s in ("wca", "clamped-cca")]
        if any(math.isnan(e) for e in edges):
            continue  # nothing to compare (e.g. no gain set flown by both)
        ours, ablation = (max(-EDGE_CAP, min(EDGE_CAP, e)) for e in edges)
        if abs(ours) >= EDGE_MIN:
            kept.append(ablation / ours)
    if not kept:
        return "n/a (WCA's edge under a factor 2 everywhere)"
    return float(np.median(kept))


def _where(cm: ClaimMap) -> str:
    f = cm.fraction["wca"]
    if f == 0:
        return "holds nowhere in the sampled space"
    if f == 1:
        return "holds everywhere in the sampled space"
    strong = [d for d in cm.deciders if d[1] >= DECISIVE]
    if not strong:
        top = cm.deciders[0] if cm.deciders else None
        return "no parameter decides it" + (f" (strongest: {top[0]}, {top[1]:.2f})" if top else "")
    return "holds more where " + "; ".join(
        f"{name} {side} ({effect:+.2f})" for name, effect, side in strong[:3]
    )


def _pct(x: float) -> str:
    return f"{100 * x:.0f} %"


def markdown(m: ReproductionMap, figure: str | None = None) -> str:
    lines = [
        f"{len(m.points)} points of a Latin hypercube (seed {m.seed}) over {len(m.space)}"
        f" parameters; each point flies every run a claim needs with CCA, WCA and the ablation"
        f" ClampedCCA (CCA behind WCA's thrust clamp and yaw limit): "
        f"{sum(len(r) for r in m.runs)} runs in {m.seconds:.0f} s"
        + (f" (settings: {_settings(m.settings)})" if m.settings else "")
        + ".",
        "",
        "| claim | holds with WCA | with ClampedCCA in WCA's place | WCA's edge the ablation"
        " keeps (median) | where |",
        "|---|---|---|---|---|",
    ]
    for cm in m.claims:
        kept = advantage_kept(cm, m)
        lines.append(
            f"| {cm.claim.name}: {cm.claim.paper} | {_pct(cm.fraction['wca'])} |"
            f" {_pct(cm.fraction['clamped-cca'])} |"
            f" {kept if isinstance(kept, str) else f'{kept:.2f}'} | {_where(cm)} |"
        )
    lines += [
        "",
        "'Edge kept': the ablation's edge over CCA divided by WCA's (log10 of the altitude"
        " RMSE ratio; for yaw tracking, of the yaw RMSE ratio; for failures, cases survived"
        " beyond CCA's; each capped at ±3, a crash counting as 3), the median over the points"
        " where WCA's edge is at least a factor 2 (0.3): 1 means the clamp and the yaw limit"
        " alone deliver WCA's result, 0 that the weight laws deliver it all.",
        "",
        "Parameters (simulator default in brackets):",
        "",
        "| parameter | range | why |",
        "|---|---|---|",
        *[f"| {p.name} | {p.describe()} | {p.why} |" for p in m.space],
    ]
    if figure:
        lines += ["", f"![reproduction map]({figure})"]
    return "\n".join(lines)


def _settings(s: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in s.items())


def _axis(p: Parameter, values: list[Any]) -> np.ndarray:
    if p.levels:
        return np.array([p.levels.index(v) for v in values], dtype=float)
    return np.asarray(values, dtype=float)


def plot(m: ReproductionMap, path: Path) -> Path:
    """A panel per claim: its margin (> 0 where it holds) against the parameter that
    decides it most, WCA and the ablation."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = _colours()
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    by_name = {p.name: p for p in m.space}
    for ax, cm in zip(axes.flat, m.claims):
        p = by_name[cm.deciders[0][0]] if cm.deciders else m.space[0]
        x = _axis(p, [pt[p.name] for pt in m.points])
        for subject, marker, offset in (("wca", "o", -0.08), ("clamped-cca", "x", 0.08)):
            y = np.array([v.margin for v in cm.verdicts[subject]], dtype=float)
            finite = y[np.isfinite(y)]
            span = max(1.0, float(np.abs(finite).max())) if finite.size else 1.0
            y = np.clip(np.nan_to_num(y, nan=-span, posinf=span, neginf=-span), -span, span)
            ax.scatter(
                x + (offset if p.levels else 0.0),
                y,
                marker=marker,
                c=colours[subject],
                label=f"{'WCA' if subject == 'wca' else 'ClampedCCA'}"
                f" ({_pct(cm.fraction[subject])})",
                s=22,
            )
        ax.axhline(0.0, color="k", lw=0.8)
        if p.levels:
            ax.set_xticks(range(len(p.levels)), [str(v) for v in p.levels], fontsize=7)
        ax.set_xlabel(p.name + (f" [{p.unit}]" if p.unit else ""), fontsize=8)
        ax.set_ylabel("margin (> 0: holds)", fontsize=8)
        ax.set_title(cm.claim.name, fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle("WCA flight claims over the unstated parameters (±∞ drawn at the edge)")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def _colours() -> dict[str, str]:
    from alloc import plotstyle

    return {name: plotstyle.colour(name) for name in ("wca", "clamped-cca")}


#: The coarse map of `reproduce --quick` (about a minute) and the full one (minutes on two
#: cores). The quick map's shorter flights keep three yaw steps and the failure gust.
QUICK_MAP: dict[str, Any] = {
    "n": 6,
    "common": {"dt": 4e-3, "record_every": 5},
    "durations": {"wind": 20.0, "yaw-tuned": 20.0, "failure-1": 25.0},
}
FULL_MAP: dict[str, Any] = {"n": 12, "common": {"dt": 4e-3, "record_every": 5}, "durations": None}
SEED = 20230917


def section(out: Path, quick: bool, log: Any = print) -> tuple[str, ReproductionMap]:
    """Builds the map (in worker processes where the machine has several cores), writes
    its figure into `out` and returns its markdown and the map."""
    import os
    from concurrent.futures import ProcessPoolExecutor

    from alloc.sim.reproduction_map import build

    plan = QUICK_MAP if quick else FULL_MAP
    workers = min(2, os.cpu_count() or 1)
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            m = build(plan["n"], SEED, plan["common"], pool, log, durations=plan["durations"])
    else:
        m = build(plan["n"], SEED, plan["common"], None, log, durations=plan["durations"])
    name = "reproduction_map.png"
    plot(m, out / name)
    return markdown(m, name), m
