import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def sphi_cmd():
    """The installed `sphi` console command (from pip), as an argv prefix."""
    exe = Path(sys.executable).parent / "sphi"
    if exe.exists():
        return [str(exe)]
    found = shutil.which("sphi")
    assert found, "the sphi console script is not installed"
    return [found]


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)
