"""The example scripts run and write what they promise."""

import runpy
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def test_filters_example_writes_figures(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    monkeypatch.setattr(sys, "argv", ["filters.py", str(tmp_path)])
    mod = runpy.run_path(str(ROOT / "examples" / "filters.py"))
    written = mod["main"](tmp_path)
    assert len(written) == 4
    for p in written:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, p
