"""Every ```python block of the README runs as written, none holds a placeholder, and the
set-up is still two commands. (The README's numbers are checked against a fresh run by
`scripts/readme.py --check`, which `scripts/test` runs after the suite.)"""

from __future__ import annotations

import contextlib
import io
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")
BLOCK = re.compile(r"^```(\w*)\n(.*?)^```$", re.S | re.M)
BLOCKS = [
    (m.group(1), m.group(2), README[: m.start()].count("\n") + 1) for m in BLOCK.finditer(README)
]
PYTHON = [(code, line) for lang, code, line in BLOCKS if lang == "python"]


def test_there_are_python_blocks():
    assert len(PYTHON) >= 3


@pytest.mark.parametrize(("code", "line"), PYTHON, ids=[f"line {n}" for _, n in PYTHON])
def test_python_block_runs_as_written(code, line):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, f"README.md, block at line {line}", "exec"), {"__name__": "__readme__"})
    assert "nan" not in out.getvalue().lower().split()


@pytest.mark.parametrize(("lang", "code", "line"), BLOCKS, ids=[f"line {n}" for *_, n in BLOCKS])
def test_no_placeholders(lang, code, line):
    for placeholder in (r"\[\.\.\.\]", r"\.\.\.\)", r"\(\.\.\.", r",\s*\.\.\.", "next_commands"):
        assert not re.search(placeholder, code), f"README line {line}: placeholder {placeholder}"


def test_two_setup_commands():
    section = README.split("## Two commands", 1)[1].split("\n## ", 1)[0]
    shell = [code.strip() for lang, code, _ in BLOCKS if lang == "sh" and code in section]
    assert shell == ['pip install ".[demo]" && python -m alloc reproduce', "bash scripts/test"]
    assert (ROOT / "scripts" / "test").is_file()
    assert "demo = [" in (ROOT / "pyproject.toml").read_text(encoding="utf-8")


def test_readme_check_finds_drift(monkeypatch):
    """The check compares numbers within the stated tolerances (and can fail)."""
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import readme
    finally:
        sys.path.pop(0)
    assert readme._close("mean_time_s", 2.0e-5, 2.0e-5 * 4.9)
    assert not readme._close("mean_time_s", 2.0e-5, 2.0e-5 * 5.1)
    assert readme._close("force_error", 2.8e-13, 1.6e-15)  # both rounding noise
    assert not readme._close("force_error", 0.0041, 0.0050)
    assert not readme._close("violations", 248, 249)
    assert not readme._close("crashed", True, False)
    table = readme.block(README, "table1")
    quoted = readme.parse_table1(table)
    assert len(quoted) == len(readme.TABLE1_ROWS) * len(readme.METHODS)
    metrics = readme.parse_metrics(readme.block(README, "flight-metrics"))
    assert set(metrics) >= set(readme.CHECKED)
    assert readme.report.claims(metrics) == readme.block(README, "flight-claims")
    verdicts = readme.verdicts(readme.block(README, "flight-claims"))
    assert len(verdicts) == 6 and all(claim and verdict for claim, verdict in verdicts)
