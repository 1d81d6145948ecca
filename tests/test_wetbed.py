"""The wet-bed report's interface tilt (scripts/wetbed_validate.py, a numpy twin used to
report runs written before the definition changed) agrees with the solver's
(energy.csv, sphi_core::diagnostics::mixing) on the same snapshots."""

import csv
import importlib.util
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


def test_the_report_computes_the_solvers_interface_tilt(tmp_path, sphi_cmd):
    h5py = pytest.importorskip("h5py")
    pytest.importorskip("scipy")
    out = tmp_path / "wb"
    r = subprocess.run(
        [*sphi_cmd, str(ROOT / "cases" / "wetbed_d058.toml"), "--quiet", "--out", str(out),
         "--set", "particles.spacing=0.008", "--set", "time.end=0.3",
         "--set", "output.snapshot_every=0.05", "--set", "output.probe_every=0.05"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    spec = importlib.util.spec_from_file_location("wetbed_validate", ROOT / "scripts" / "wetbed_validate.py")
    wv = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(wv)
    with open(out / "energy.csv") as fh:
        rows = {round(float(r["time"]), 9): float(r["interface_tilt_deg"]) for r in csv.DictReader(fh)}
    s = json.loads((out / "summary.json").read_text())
    compared = 0
    with h5py.File(out / "particles.h5") as f:
        for n in sorted(k for k in f if k.startswith("snapshot_")):
            t = round(float(f[n].attrs["time"]), 9)
            if t not in rows or np.isnan(rows[t]):
                continue
            mine = wv.interface_tilt(f[n], s["h"], s["kernel"])
            # the solver's sums use the positions and volumes of its last evaluation (the
            # corrector's), the snapshot those after the step: they differ by O(Δt)
            assert abs(mine - rows[t]) < 1.0, (t, mine, rows[t])
            compared += 1
    assert compared >= 4
