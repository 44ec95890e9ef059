"""The three examples run, at small sizes, and write what they say they write."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run(script, *args, cwd):
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_control_loop(tmp_path):
    path = tmp_path / "loop.json"
    text = run(
        "control_loop.py", "--rate", "500", "--seconds", "0.5", "--json", str(path), cwd=tmp_path
    )
    summary = json.loads(path.read_text())
    assert summary["ticks"] == 250
    assert (
        0
        < summary["allocate_median_us"]
        <= summary["allocate_p99_us"]
        <= summary["allocate_max_us"]
    )
    assert abs(summary["altitude_error_m"]) < 0.05  # it hovered
    assert "p99" in text


def test_batch_study(tmp_path):
    run("batch_study.py", "--rows", "20000", "--out", str(tmp_path), cwd=tmp_path)
    summary = json.loads((tmp_path / "batch_study.json").read_text())
    assert (tmp_path / "batch_study.png").read_bytes()[:4] == b"\x89PNG"
    wca, cca = summary["wca"], summary["cca"]
    assert wca["rows"] == cca["rows"] == 20000
    # WCA's attainable set contains CCA's: it is out of reach less often.
    assert 0 < wca["saturated_fraction"] < cca["saturated_fraction"] < 1


def test_monte_carlo(tmp_path):
    run("monte_carlo.py", "--runs", "2", "--duration", "1.5", "--out", str(tmp_path), cwd=tmp_path)
    data = json.loads((tmp_path / "runs.json").read_text())
    assert len(data["runs"]) == 4
    assert set(data["summary"]) == {"wca", "cca"}
    draws = [(r["mass"], tuple(r["yaw_gains"])) for r in data["runs"]]
    assert draws[:2] == draws[2:]  # both allocators fly the same draws
