"""Command line: `python -m alloc demo [--out DIR]`."""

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
    args = parser.parse_args(argv)
    if args.command == "demo":
        from alloc.demo import run

        run(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
