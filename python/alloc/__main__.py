"""Command line: `python -m alloc reproduce|demo|table1|bench|compare`."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import tempfile
from pathlib import Path
from typing import NoReturn

import alloc


def _writable_folder(path: str) -> str | None:
    """Creates the folder `path` if need be and checks a file can be written in it.
    Returns why not, having removed the folders it created, or None."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        return f"{path!r} is a file, not a folder"
    created = [p for p in (folder, *folder.parents) if not p.exists()]  # deepest first
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as e:
        for p in created:
            with contextlib.suppress(OSError):
                p.rmdir()
        return f"cannot write to folder {path!r}: {e.strerror or e}"
    return None


def _writable_file(path: str) -> str | None:
    """Checks `path` can be opened for writing, without changing or leaving a file there.
    Returns why not, or None."""
    file = Path(path)
    existed = os.path.lexists(file)  # a dangling link too: never unlink what was there
    try:
        # Append mode: an existing file keeps its content should the run fail later.
        with open(file, "a", encoding="utf-8"):
            pass
    except OSError as e:
        return f"cannot write {path!r}: {e.strerror or e}"
    if not existed:
        file.unlink()
    return None


def _check(args: argparse.Namespace) -> str | None:
    """What is wrong with the arguments, found before any long work, or None."""
    if args.command == "table1":
        if args.samples < 1:
            return f"--samples must be >= 1, got {args.samples}"
        if args.seed < 0:
            return f"--seed must be >= 0, got {args.seed}"
        if args.json:
            why = _writable_file(args.json)
            return f"--json: {why}" if why else None
        return None
    why = _writable_folder(args.out)
    return f"--out: {why}" if why else None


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
    compare = commands.add_parser(
        "compare", help="every allocation method side by side: tables and attainable sets"
    )
    compare.add_argument(
        "--out", default="out/compare", help="folder for compare.md/json/png (default: out/compare)"
    )
    compare.add_argument("--quick", action="store_true", help="a short run (fewer commands)")
    args = parser.parse_args(argv)
    command = {
        "demo": demo,
        "table1": table,
        "reproduce": rep,
        "bench": bench,
        "compare": compare,
    }[args.command]

    def fail(message: str) -> NoReturn:
        # One line and exit status 2, as argparse does for a bad argument.
        command.exit(2, f"{command.prog}: error: {' '.join(message.split())}\n")

    problem = _check(args)
    if problem:
        fail(problem)
    try:
        if args.command == "demo":
            from alloc.demo import run

            run(args.out)
        elif args.command == "reproduce":
            from alloc.sim.report import reproduce

            reproduce(args.out, args.quick)
        elif args.command == "bench":
            from alloc.bench import run as run_bench

            run_bench(args.out, args.quick)
        elif args.command == "compare":
            from alloc.compare import run as run_compare

            run_compare(args.out, args.quick)
        elif args.command == "table1":
            from alloc.table1 import run as run_table1

            run_table1(args.samples, args.seed, args.json)
    except alloc.AllocError as e:
        fail(f"{type(e).__name__}: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
