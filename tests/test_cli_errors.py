"""Bad command-line input: one line on stderr and exit status 2, before any long work."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import alloc
from alloc.__main__ import main

# Where each command's long work lives: replaced so a test fails if the work starts.
WORK = {
    "table1": "alloc.table1.run",
    "demo": "alloc.demo.run",
    "reproduce": "alloc.sim.report.reproduce",
    "bench": "alloc.bench.run",
}


def _refuse_work(monkeypatch):
    def started(*args, **kwargs):
        raise AssertionError("the long work started before the arguments were checked")

    for target in WORK.values():
        monkeypatch.setattr(target, started)


def _exit_2(capsys, argv):
    """Runs `main(argv)`; asserts exit status 2 and one stderr line, which it returns."""
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"python -m alloc {argv[0]}: error: ")
    return lines[0]


def _not_a_folder(tmp_path: Path) -> Path:
    """A path below a regular file: no one, root included, can create or write it."""
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    return blocker / "out"


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--samples", "0"], "--samples must be >= 1, got 0"),
        (["--samples", "-5"], "--samples must be >= 1, got -5"),
        (["--seed", "-1"], "--seed must be >= 0, got -1"),
    ],
)
def test_table1_bad_numbers(monkeypatch, capsys, argv, expected):
    _refuse_work(monkeypatch)
    assert _exit_2(capsys, ["table1", *argv]).endswith(expected)


def test_table1_unwritable_json_found_first(monkeypatch, capsys, tmp_path):
    _refuse_work(monkeypatch)
    for path in (tmp_path / "missing-folder" / "t.json", _not_a_folder(tmp_path), tmp_path):
        line = _exit_2(capsys, ["table1", "--samples", "3", "--json", str(path)])
        assert "--json" in line and str(path) in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]  # nothing left behind


def test_table1_json_probe_keeps_an_existing_file(monkeypatch, tmp_path):
    seen = []
    monkeypatch.setattr("alloc.table1.run", lambda *args: seen.append(args))
    existing = tmp_path / "old.json"
    existing.write_text("{}")
    assert main(["table1", "--samples", "3", "--json", str(existing)]) == 0
    assert existing.read_text() == "{}"
    fresh = tmp_path / "new.json"
    assert main(["table1", "--samples", "3", "--seed", "7", "--json", str(fresh)]) == 0
    assert not fresh.exists()  # the probe leaves nothing; writing it is the run's job
    link = tmp_path / "link.json"
    link.symlink_to(tmp_path / "target.json")
    assert main(["table1", "--samples", "3", "--json", str(link)]) == 0
    assert link.is_symlink()  # the user's link is kept
    assert seen == [(3, 0, str(existing)), (3, 7, str(fresh)), (3, 0, str(link))]


@pytest.mark.parametrize("command", ["demo", "reproduce", "bench"])
def test_unwritable_out_found_first(monkeypatch, capsys, tmp_path, command):
    _refuse_work(monkeypatch)
    out = _not_a_folder(tmp_path)
    line = _exit_2(capsys, [command, "--out", str(out / "deeper")])
    assert "--out" in line and str(out / "deeper") in line
    assert _exit_2(capsys, [command, "--out", str(out.parent)]).endswith("is a file, not a folder")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root writes to read-only folders"
)
def test_read_only_out_folder_found_first(monkeypatch, capsys, tmp_path):
    _refuse_work(monkeypatch)
    read_only = tmp_path / "read-only"
    read_only.mkdir()
    read_only.chmod(0o500)
    try:
        assert "--out" in _exit_2(capsys, ["reproduce", "--quick", "--out", str(read_only)])
        assert "--out" in _exit_2(capsys, ["demo", "--out", str(read_only / "new")])
        assert list(read_only.iterdir()) == []
    finally:
        read_only.chmod(0o700)


def test_folders_made_for_a_failed_probe_are_removed(monkeypatch, capsys, tmp_path):
    """A folder that can be made but not written in (as for root nothing is read-only, the
    write is refused here by hand): the folders made for it go again."""
    _refuse_work(monkeypatch)

    def refused(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr("tempfile.TemporaryFile", refused)
    line = _exit_2(capsys, ["bench", "--out", str(tmp_path / "new" / "deeper")])
    assert line.endswith("Permission denied")
    assert list(tmp_path.iterdir()) == []


def test_out_folder_is_created_for_the_run(monkeypatch, tmp_path):
    seen = []
    monkeypatch.setattr("alloc.demo.run", lambda out: seen.append(Path(out).is_dir()))
    assert main(["demo", "--out", str(tmp_path / "new" / "folder")]) == 0
    assert seen == [True]
    assert list((tmp_path / "new" / "folder").iterdir()) == []  # the probe file is gone


def test_alloc_error_during_a_command_is_one_line(monkeypatch, capsys):
    def run(*args):
        raise alloc.InvalidParameterError("facets must be >= 3,\n got 2")

    monkeypatch.setattr("alloc.table1.run", run)
    line = _exit_2(capsys, ["table1", "--samples", "3"])
    assert line.endswith("InvalidParameterError: facets must be >= 3, got 2")


def test_other_errors_still_raise(monkeypatch):
    def run(*args):
        raise RuntimeError("a bug, not bad input")

    monkeypatch.setattr("alloc.table1.run", run)
    with pytest.raises(RuntimeError, match="a bug"):
        main(["table1", "--samples", "3"])


def test_exit_status_from_the_shell():
    env = {**os.environ, "PYTHONPATH": str(Path(alloc.__file__).parents[1])}
    done = subprocess.run(
        [sys.executable, "-m", "alloc", "table1", "--samples", "0"],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert done.returncode == 2
    assert done.stdout == ""
    assert done.stderr == "python -m alloc table1: error: --samples must be >= 1, got 0\n"
