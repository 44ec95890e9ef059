"""The README's first command: the demo runs and writes its picture."""

from alloc.__main__ import main


def test_demo(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert text.count("  CCA ") == 3 and text.count("  WCA ") == 3
    png = tmp_path / "hexagons.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
