"""Markdown tables from criterion's estimates (target/criterion), per element: run after
`cargo bench -p alloc-benches`. Every ratio is to a baseline of the same run."""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")


def per_element_ns(group: str, bench: str, elements: int) -> float:
    path = ROOT / group / bench / "new" / "estimates.json"
    return json.loads(path.read_text())["median"]["point_estimate"] / elements


def hexa() -> str:
    names = ["wls-alloc", "nalgebra-pinv-clip", "cca", "wca-edge", "wca-interpolated"]
    rows = {n: per_element_ns("hexa_single", n, 1024) for n in names}
    base = rows["wls-alloc"]
    out = ["| method | ns per allocation | × faster than wls-alloc |", "|---|---|---|"]
    out += [f"| {n} | {t:.1f} | {base / t:.1f} |" for n, t in rows.items()]
    out += [
        "",
        "| rows | sequential ns/row | 2 threads ns/row | parallel speed-up |",
        "|---|---|---|---|",
    ]
    for k in (1_000, 4_000, 16_000, 64_000, 256_000, 1_000_000):
        seq = per_element_ns("hexa_batch", f"wca_{k}", k)
        par = per_element_ns("hexa_batch", f"wca-parallel_{k}", k)
        out.append(f"| {k:,} | {seq:.1f} | {par:.1f} | {seq / par:.2f} |")
    return "\n".join(out)


def tilt() -> str:
    methods = [
        "soc",
        "soc-no-shortcut",
        "polytope4",
        "polytope8",
        "polytope16",
        "pseudo-inverse",
        "relaxed",
    ]
    out = []
    for kind in ("producible", "saturating"):
        out += [
            f"{kind} wrenches, µs per command (× relaxed, the baseline):",
            "",
            "| n | " + " | ".join(methods) + " |",
            "|---" * (len(methods) + 1) + "|",
        ]
        for n in (4, 6, 8, 12, 16):
            t = {m: per_element_ns("tilt", f"{m}_n{n}_{kind}", 64) / 1e3 for m in methods}
            cells = [f"{t[m]:.2f} ({t[m] / t['relaxed']:.2f})" for m in methods]
            out.append(f"| {n} | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    print(hexa())
    print()
    print(tilt())
