"""Progress bars for long flight runs, drawn by `rich` (MIT; the optional extra
`progress`): shown only on a terminal and not under CI, and never without `rich`.

    with bar(total, "wind: 64 variants") as advance:
        ...
        advance(1)
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Iterator


def wanted(enabled: bool | None) -> bool:
    """`enabled`, or when None: stderr is a terminal and `CI` is not set."""
    if enabled is not None:
        return enabled
    return sys.stderr.isatty() and not os.environ.get("CI")


@contextlib.contextmanager
def bar(
    total: int, description: str, enabled: bool | None = None
) -> Iterator[Callable[[int], None]]:
    """A progress bar of `total` steps; yields the function advancing it."""
    if not wanted(enabled):
        yield lambda n: None
        return
    try:
        from rich.console import Console
        from rich.progress import Progress
    except ImportError:  # the optional extra is not installed
        yield lambda n: None
        return
    with Progress(console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task(description, total=total)
        yield lambda n: progress.advance(task, n)
