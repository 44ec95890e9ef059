"""A batch study: 10⁶ commands around hover through WCA and CCA in one call each, how
often each is out of reach and how much roll/pitch torque each delivers, against the size
of the request; a plot and a JSON summary.

    python examples/batch_study.py --rows 1000000 --out out/batch
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import alloc
from alloc import plotstyle as ps
from alloc.sim import wca_yaw_reserve

HOVER = 27.47  # N: 2.8 kg at 9.81 m/s²
TORQUE = 4.5  # N·m: the largest |(L, M)| asked, beyond every hexagon


def commands(rows: int, seed: int) -> np.ndarray:
    """Thrust hover ± 10 N, roll and pitch torque up to 4.5 N·m in any direction, yaw ± 0.05."""
    rng = np.random.default_rng(seed)
    size = TORQUE * np.sqrt(rng.uniform(0, 1, rows))  # uniform over the disc
    angle = rng.uniform(0, 2 * np.pi, rows)
    return np.column_stack(
        [
            HOVER + rng.uniform(-10, 10, rows),
            size * np.cos(angle),
            size * np.sin(angle),
            rng.uniform(-0.05, 0.05, rows),
        ]
    )


def main(argv: list[str] | None = None) -> dict[str, dict[str, float]]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", type=int, default=1_000_000, help="commands (10⁶)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="out/batch", help="folder for the PNG and JSON")
    args = parser.parse_args(argv)
    if args.rows < 100:
        parser.error("--rows must be >= 100")
    hexa = alloc.Hexacopter.ducard_hua_2023()
    allocators = {
        "wca": alloc.WCA(hexa, yaw_reserve=wca_yaw_reserve(hexa)),
        "cca": alloc.CCA(hexa),
    }
    V = commands(args.rows, args.seed)
    asked = np.hypot(V[:, 1], V[:, 2])
    edges = np.linspace(0, TORQUE, 31)
    centre = (edges[1:] + edges[:-1]) / 2
    bins = np.clip(np.digitize(asked, edges) - 1, 0, len(centre) - 1)
    counts = np.bincount(bins, minlength=len(centre))
    summary, curves = {}, {}
    for name, a in allocators.items():
        start = time.perf_counter()
        b = a.allocate_batch(V)
        took = time.perf_counter() - start
        got = np.hypot(b.achieved[:, 1], b.achieved[:, 2])
        delivered = np.bincount(bins, got / np.maximum(asked, 1e-12), len(centre))
        out_of_reach = np.bincount(bins, b.saturated, len(centre))
        curves[name] = (out_of_reach / np.maximum(counts, 1), delivered / np.maximum(counts, 1))
        summary[name] = {
            "rows": args.rows,
            "seconds": took,
            "ns_per_row": took / args.rows * 1e9,
            "saturated_fraction": float(b.saturated.mean()),
            "mean_torque_delivered": float(np.mean(got / np.maximum(asked, 1e-12))),
        }
        print(
            f"{ps.label(name)}: {args.rows:,} rows in {took * 1e3:.1f} ms"
            f" ({summary[name]['ns_per_row']:.1f} ns/row), out of reach"
            f" {summary[name]['saturated_fraction']:.1%}"
        )
    plt = ps.pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True)
    for name, (sat, delivered) in curves.items():
        left.plot(centre, sat * 100, color=ps.colour(name), label=ps.label(name))
        right.plot(centre, delivered * 100, color=ps.colour(name), label=ps.label(name))
    left.set_ylabel("commands out of reach [%]")
    right.set_ylabel("roll/pitch torque delivered [% of asked]")
    for ax in (left, right):
        ax.set_xlabel("asked roll/pitch torque |(L, M)| [N·m]")
        ps.legend(ax)
        ax.grid(True, alpha=0.3)
    ps.finish(
        fig,
        f"{args.rows:,} commands around hover (T = {HOVER:g} ± 10 N, |N| ≤ 0.05 N·m),"
        " Table 1 vehicle, WCA yaw reserve 5 % of T_max",
    )
    folder = Path(args.out)
    folder.mkdir(parents=True, exist_ok=True)
    fig.savefig(folder / "batch_study.png", dpi=110)
    plt.close(fig)
    (folder / "batch_study.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    print(f"wrote {folder / 'batch_study.png'} and {folder / 'batch_study.json'}")
    return summary


if __name__ == "__main__":
    main()
