"""Command line: `python -m alloc reproduce|demo|table1|bench`."""

from __future__ import annotations

import argparse
import sys


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m alloc", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    demo = commands.add_parser(
        "demo", help="CCA vs WCA on the paper's examples, and the attainable hexagons as a PNG"
    )
    demo.add_argument("--out", default="out", help="folder for the PNG (default: out)")
    table = commands.add_parser("table1", help="regenerate Table 1 of the vectoring-rotor paper")
    table.add_argument("--samples", type=int, default=1000, help="random wrenches (default 1000)")
    table.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    table.add_argument("--json", default=None, help="also write the results to this JSON file")
    rep = commands.add_parser(
        "reproduce", help="run every flight scenario, write report and figures"
    )
    rep.add_argument(
        "--out", default="out", help="folder for report.md and the PNGs (default: out)"
    )
    rep.add_argument("--quick", action="store_true", help="a short smoke run of every scenario")
    bench = commands.add_parser("bench", help="timings against NumPy, Clarabel-Python, cvxpy")
    bench.add_argument("--out", default="out", help="folder for bench.md/json/png (default: out)")
    bench.add_argument("--quick", action="store_true", help="a short run (numbers not meaningful)")
    args = parser.parse_args(argv)
    if args.command == "demo":
        from alloc.demo import run

        run(args.out)
    elif args.command == "reproduce":
        from alloc.sim.report import reproduce

        reproduce(args.out, args.quick)
    elif args.command == "bench":
        from alloc.bench import run as run_bench

        run_bench(args.out, args.quick)
    elif args.command == "table1":
        from alloc.table1 import run as run_table1

        run_table1(args.samples, args.seed, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
