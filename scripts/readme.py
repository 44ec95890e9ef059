"""The README's result blocks, from a fresh run: regenerate them, or check them.

    python scripts/readme.py            # rewrite every block from a full run (minutes)
    python scripts/readme.py --check    # a fresh, cheaper run against the README (< 60 s)

Each block sits between `<!-- begin NAME (scripts/readme.py) -->` and `<!-- end NAME -->`:

- `table1`: Table 1 of the vectoring-rotor paper, `alloc.table1.table1(1000, seed 0)`;
- `flight-metrics`: the metrics of every `reproduce` run (all scenarios, full length);
- `flight-claims`: the papers' claims next to those metrics (`report.claims`).

`--check` runs Table 1 as in the README (1000 samples), and the flight scenarios of
`CHECKED` at full length (the rest would take minutes); it compares every number within
`TOLERANCES`; it requires the claims table to be the one of the README's metrics, and its
verdicts to stay the same with the fresh rows put in. It prints each difference and exits
with status 1 if any.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from pathlib import Path
from typing import Any

from alloc.sim import report
from alloc.sim.scenarios import run_scenario
from alloc.table1 import METHODS, table1

README = Path(__file__).resolve().parent.parent / "README.md"
SAMPLES, SEED = 1000, 0
#: Scenario runs `--check` repeats at full length: one of each kind (yaw gains, payload,
#: failure with a crash, vectoring rotors), about 40 s on one CI core.
CHECKED = (
    ("yaw-detuned", "cca"),
    ("yaw-detuned", "wca"),
    ("payload-3.6", "cca"),
    ("failure-1", "wca"),
    ("tilt-pose", "proposed"),
    ("tilt-pose", "pseudo-inverse"),
)
#: How far a fresh number may be from the README's. Timings (CPU time, so that other work
#: on the machine does not inflate them) still depend on the machine and on how busy its
#: cores are (shared caches, clock): within a factor.
#: Accuracies: relative, except that two values both below the floor are rounding noise
#: and agree whatever they are. Counts: exact (the runs are deterministic); crash times
#: within a few recorded rows.
#: A run that crashes is compared by its fate (crashed, when, how many violations), not by
#: the errors it accumulated up to the crash: those are dominated by its last, diverging
#: steps, and round-off decides them. Measured: NumPy 2.4.6 and 2.5.5 fly `yaw-detuned` CCA
#: within 1e-12 m of each other until 6.19 s, then a saturation branch flips, the crash
#: comes at 6.57 s or 6.60 s, and the altitude RMSE up to it reads 0.587 or 0.619 m.
TOLERANCES = {
    "time_factor": 5.0,
    "relative": 0.05,
    "rounding_floor": 1e-9,
    "crash_time_s": 0.05,
}
#: The paper's Table 1 (Nery, Bezerra & Santos), by row and method; None: not printed.
PAPER = {
    "violations": (0, 0, 1214, 0),
    "force_error": (0, 0, 8.86, 1.33),
    "torque_error": (0, 0, 11.09, 1.00),
    "mean_cpu_s": (0.042, None, 0.0009, 0.044),
}
TABLE1_ROWS = (
    ("violations", "violations"),
    ("force error", "force_error"),
    ("torque error", "torque_error"),
    ("mean time, s", "mean_cpu_s"),
    ("p99 time, s", "p99_cpu_s"),
)
HEADERS = {
    "proposed-soc": "proposed (cone)",
    "proposed-polytope": "proposed (polytope, 8)",
    "pseudo-inverse": "pseudo-inverse",
    "relaxed": "relaxed",
}
METRICS = ("altitude_rmse", "yaw_rmse", "crashed", "crash_time", "violations", "run_time_s")
#: What a crashed run accumulated up to its crash (see `TOLERANCES`).
UP_TO_CRASH = ("altitude_rmse", "yaw_rmse")


def number(x: float) -> str:
    """Two significant digits, exponents without padding: 2.8e-13, 0.0041, 248."""
    if isinstance(x, int):
        return str(x)
    if x != 0 and abs(x) < 1e-3:
        return re.sub(r"e([+-])0*(\d)", r"e\1\2", f"{x:.1e}")
    return f"{x:.2g}"


def table1_block(results: dict[str, dict[str, Any]]) -> str:
    lines = [
        "| | " + " | ".join(HEADERS[m] for m in METHODS) + " |",
        "|---" * (len(METHODS) + 1) + "|",
    ]
    for label, key in TABLE1_ROWS:
        cells = []
        for k, m in enumerate(METHODS):
            paper = PAPER.get(key, (None,) * len(METHODS))[k]
            cells.append(number(results[m][key]) + ("" if paper is None else f" ({paper:g})"))
        suffix = " (paper)" if key in PAPER else ""
        lines.append(f"| {label}{suffix} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def metrics_block(metrics: report.Metrics) -> str:
    lines = [
        "| scenario | allocator | " + " | ".join(METRICS) + " |",
        "|---" * (len(METRICS) + 2) + "|",
    ]
    for (s, a), m in metrics.items():
        cells = [_cell(m.get(k)) for k in METRICS]
        lines.append(f"| {s} | {a} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _cell(x: Any) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if x is None:
        return "–"
    if isinstance(x, float):
        return f"{x:.4g}"
    return str(x)


def _parse_cell(text: str) -> Any:
    if text in ("yes", "no"):
        return text == "yes"
    if text == "–":
        return None
    if re.fullmatch(r"-?\d+", text):
        return int(text)
    return float(text)


def parse_metrics(block: str) -> report.Metrics:
    out: report.Metrics = {}
    for line in block.splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        values = {k: _parse_cell(c) for k, c in zip(METRICS, cells[2:])}
        out[cells[0], cells[1]] = {
            k: v for k, v in values.items() if v is not None or k == "crash_time"
        }
    return out


def parse_table1(block: str) -> dict[tuple[str, str], float]:
    """Cell (row label, column header) -> our number (the paper's in brackets dropped)."""
    lines = block.splitlines()
    headers = [c.strip() for c in lines[0].strip("|").split("|")][1:]
    out = {}
    for line in lines[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        row = cells[0].replace(" (paper)", "")
        for h, c in zip(headers, cells[1:]):
            out[row, h] = float(c.split(" (")[0])
    return out


def blocks(text: str) -> dict[str, tuple[int, int]]:
    """Block name -> (start, end) of its content in `text`."""
    out = {}
    for m in re.finditer(r"<!-- begin ([\w-]+) \(scripts/readme.py\) -->\n", text):
        end = text.find(f"<!-- end {m.group(1)} -->", m.end())
        if end < 0:
            raise SystemExit(f"README: block {m.group(1)!r} has no end marker")
        out[m.group(1)] = (m.end(), end)
    return out


def replace(text: str, new: dict[str, str]) -> str:
    found = blocks(text)
    for name in new:
        if name not in found:
            raise SystemExit(f"README: no block {name!r}")
    for name, (start, end) in sorted(found.items(), key=lambda kv: -kv[1][0]):
        if name in new:
            text = text[:start] + new[name].rstrip("\n") + "\n" + text[end:]
    return text


def block(text: str, name: str) -> str:
    start, end = blocks(text)[name]
    return text[start:end].rstrip("\n")


def _close(key: str, fresh: Any, quoted: Any) -> bool:
    t = TOLERANCES
    if isinstance(fresh, bool) or isinstance(quoted, bool) or quoted is None or fresh is None:
        return fresh == quoted
    if key == "crash_time" and fresh is not None and quoted is not None:
        return abs(fresh - quoted) <= t["crash_time_s"]
    if key in ("violations",):
        return int(fresh) == int(quoted)
    if "time" in key or "cpu" in key:
        return quoted > 0 and 1 / t["time_factor"] <= fresh / quoted <= t["time_factor"]
    if abs(fresh) < t["rounding_floor"] and abs(quoted) < t["rounding_floor"]:
        return True
    # The README prints 2–4 significant digits: allow that rounding on top.
    return math.isclose(fresh, quoted, rel_tol=t["relative"], abs_tol=t["rounding_floor"])


def verdicts(claims_block: str) -> list[tuple[str, str]]:
    """(claim, verdict) of each row of a claims table."""
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in claims_block.splitlines()]
    return [(r[0], r[-1]) for r in rows[2:]]


def check(text: str) -> list[str]:
    problems = []
    start = time.perf_counter()
    fresh = table1(SAMPLES, SEED)
    quoted = parse_table1(block(text, "table1"))
    for label, key in TABLE1_ROWS:
        for m in METHODS:
            got, want = fresh[m][key], quoted[label, HEADERS[m]]
            if not _close("violations" if key == "violations" else key, got, want):
                problems.append(f"table1 {label}, {HEADERS[m]}: README {want:g}, fresh {got:.3g}")
    print(f"table1: {SAMPLES} samples in {time.perf_counter() - start:.1f} s")
    metrics = parse_metrics(block(text, "flight-metrics"))
    fresh_metrics = dict(metrics)  # the README's, with the fresh rows put in
    for s, a in CHECKED:
        start = time.process_time()
        m = {**run_scenario(s, a).metrics, "run_time_s": time.process_time() - start}
        print(f"{s} {a}: {m['run_time_s']:.1f} s")
        want = metrics.get((s, a))
        if want is None:
            problems.append(f"flight-metrics: no row for {s} {a}")
            continue
        crashed = bool(m.get("crashed")) and bool(want.get("crashed"))
        for key in METRICS:
            if crashed and key in UP_TO_CRASH:
                continue
            if key in m or key in want:
                if not _close(key, m.get(key), want.get(key)):
                    problems.append(
                        f"flight-metrics {s} {a} {key}: README {_cell(want.get(key))},"
                        f" fresh {_cell(m.get(key))}"
                    )
        fresh_metrics[s, a] = {**want, **{k: m[k] for k in METRICS if k in m}}
    quoted_claims = block(text, "flight-claims")
    if report.claims(metrics) != quoted_claims:
        problems.append(
            "flight-claims is not the claims table of the README's own metrics:\n  README: "
            + quoted_claims.replace("\n", "\n          ")
            + "\n  of its metrics: "
            + report.claims(metrics).replace("\n", "\n          ")
        )
    # The verdicts must survive the fresh numbers (the numbers, printed to two digits,
    # are checked above within the tolerances).
    for (claim, quoted_verdict), fresh_verdict in zip(
        verdicts(quoted_claims), [v for _, v in verdicts(report.claims(fresh_metrics))]
    ):
        if quoted_verdict != fresh_verdict:
            problems.append(
                f"flight-claims {claim!r}: README {quoted_verdict!r}, fresh {fresh_verdict!r}"
            )
    return problems


def regenerate(text: str) -> str:
    start = time.perf_counter()
    fresh = table1(SAMPLES, SEED)
    seconds: dict[tuple[str, str], float] = {}
    results = report.run_all(seconds=seconds)
    metrics = {k: {**r.metrics, "run_time_s": seconds[k]} for k, r in results.items()}
    dump = README.parent / "out" / "readme-run.json"  # to re-render without re-running
    dump.parent.mkdir(exist_ok=True)
    dump.write_text(json.dumps({"table1": fresh, "metrics": [[*k, v] for k, v in metrics.items()]}))
    took = time.perf_counter() - start
    print(f"regenerated from a full run in {took:.0f} s")
    return replace(
        text,
        {
            "table1": table1_block(fresh),
            "flight-metrics": metrics_block(metrics),
            # From the metrics as printed, so that `--check` can recompute the same table.
            "flight-claims": report.claims(parse_metrics(metrics_block(metrics))),
        },
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="compare a fresh run with README")
    args = parser.parse_args(argv)
    text = README.read_text(encoding="utf-8")
    if not args.check:
        README.write_text(regenerate(text), encoding="utf-8")
        print(f"wrote {README}")
        return 0
    problems = check(text)
    for p in problems:
        print(f"README drift: {p}", file=sys.stderr)
    if problems:
        print(
            f"{len(problems)} README numbers differ from a fresh run (tolerances {TOLERANCES});"
            " run `python scripts/readme.py` to regenerate",
            file=sys.stderr,
        )
        return 1
    print("README blocks agree with a fresh run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
