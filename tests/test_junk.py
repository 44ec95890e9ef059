"""Junk fed to every public constructor, keyword and command: a valid result or an AllocError.

The properties live in `junk_worker.py`, one group per API area. Each group runs in its own
worker process (and each example in a child forked from it), so a segfault, an abort, a
SIGILL, a hang or a pyo3 PanicException fails that group's test instead of killing the run.
Workers run two at a time; each must finish within JUNK_GROUP_TIMEOUT seconds (120).
"""

import os
import signal
import subprocess
import sys
import time
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import NamedTuple

import pytest

import alloc

WORKER = Path(__file__).with_name("junk_worker.py")
# The slowest first, as the workers run two at a time.
GROUPS = (
    "tilt_allocate",
    "hexa_allocate",
    "tilt_settings",
    "hexa_out",
    "tilt_vehicle",
    "hexa_construct",
    "reachable",
)
TIMEOUT = float(os.environ.get("JUNK_GROUP_TIMEOUT", "120"))
PARALLEL = max(1, min(2, os.cpu_count() or 1))


class Run(NamedTuple):
    returncode: int
    stdout: str
    stderr: str
    seconds: float
    timed_out: bool


def _env() -> dict:
    """This process's environment, with the alloc this process imported first on the path."""
    env = dict(os.environ)
    package = Path(alloc.__file__).resolve().parent
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(package.parent), env.get("PYTHONPATH")]))
    env["JUNK_ALLOC_DIR"] = str(package)  # the worker checks it imports this very alloc
    env["OPENBLAS_NUM_THREADS"] = "1"  # the worker forks: keep it single-threaded
    env["RUST_BACKTRACE"] = "0"  # a panic message, not a backtrace, in the reports
    return env


def _run(group: str) -> Run:
    start = time.monotonic()
    proc = subprocess.Popen(
        [sys.executable, str(WORKER), group],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        errors="replace",
        env=_env(),
        start_new_session=os.name == "posix",  # its own process group, forked children too
    )
    try:
        stdout, stderr = proc.communicate(timeout=TIMEOUT)
        timed_out = False
    except subprocess.TimeoutExpired:
        if os.name == "posix":
            os.killpg(proc.pid, signal.SIGKILL)
        else:
            proc.kill()
        stdout, stderr = proc.communicate()
        timed_out = True
    return Run(proc.returncode, stdout, stderr, time.monotonic() - start, timed_out)


@pytest.fixture(scope="module")
def runs(request):
    """One future per selected group, all started now, PARALLEL at a time."""
    selected = [
        item.callspec.params["group"]
        for item in request.session.items
        if item.module is sys.modules[__name__] and hasattr(item, "callspec")
    ]
    pool = ThreadPoolExecutor(PARALLEL)
    futures = {group: pool.submit(_run, group) for group in dict.fromkeys(selected)}
    yield futures
    pool.shutdown(wait=True, cancel_futures=True)


def _tail(text: str, limit: int = 4000) -> str:
    return text if len(text) <= limit else "...\n" + text[-limit:]


@pytest.mark.parametrize("group", GROUPS)
def test_junk(group: str, runs: "dict[str, Future[Run]]"):
    run = runs[group].result()
    where = f"junk group {group!r} ({WORKER.name} {group}, {run.seconds:.1f} s)"
    if run.timed_out:
        pytest.fail(
            f"{where} hung: no verdict within {TIMEOUT:g} s\n"
            f"{_tail(run.stdout)}\n{_tail(run.stderr)}",
            pytrace=False,
        )
    if run.returncode < 0:
        name = signal.Signals(-run.returncode).name
        pytest.fail(
            f"{where}: the worker died by {name}\n{_tail(run.stdout)}\n{_tail(run.stderr)}",
            pytrace=False,
        )
    if run.returncode != 0:
        pytest.fail(
            f"{where} failed:\n{_tail(run.stdout, 30000)}\n{_tail(run.stderr)}", pytrace=False
        )
