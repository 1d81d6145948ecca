"""A run written by the CLI opens in numpy (h5py) and its XDMF index is valid for ParaView."""

import csv
import json
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, sphi_cmd):
    out = tmp_path_factory.mktemp("hydro")
    r = subprocess.run(
        [*sphi_cmd, str(ROOT / "cases" / "hydrostatic.toml"), "--set", "time.end=0.03", "--set", "output.snapshot_every=0.01",
         "--set", "output.probe_every=0.001", "--out", str(out), "--quiet"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    return out


def test_h5py_reads_every_field(run_dir):
    h5py = pytest.importorskip("h5py")
    with h5py.File(run_dir / "particles.h5") as f:
        assert "case" in f.attrs and "units" in f.attrs
        snaps = sorted(k for k in f if k.startswith("snapshot_"))
        assert len(snaps) >= 4
        times = [f[s].attrs["time"] for s in snaps]
        assert times == sorted(times) and times[0] == 0.0
        for s in snaps:
            g = f[s]
            n = g["pressure"].shape[0]
            for name in ("position", "velocity", "velocity_smoothed"):
                assert g[name].shape == (n, 2) and np.all(np.isfinite(g[name][:]))
            for name in ("density", "pressure", "density_smoothed", "pressure_smoothed", "mass", "kind", "flag"):
                assert g[name].shape == (n,)
            kind = g["kind"][:]
            assert (kind == 0).sum() == 3000
            assert np.all(g["density"][:] > 900)


def test_xdmf_is_valid_and_points_at_real_datasets(run_dir):
    h5py = pytest.importorskip("h5py")
    tree = ET.parse(run_dir / "particles.xdmf")  # well-formed XML
    root = tree.getroot()
    assert root.tag == "Xdmf" and root.get("Version") == "3.0"
    coll = root.find("Domain/Grid")
    assert coll.get("GridType") == "Collection" and coll.get("CollectionType") == "Temporal"
    grids = coll.findall("Grid")
    with h5py.File(run_dir / "particles.h5") as f:
        assert len(grids) == len([k for k in f if k.startswith("snapshot_")])
        for g in grids:
            assert g.find("Time").get("Value") is not None
            topo = g.find("Topology")
            assert topo.get("TopologyType") == "Polyvertex"
            n = int(topo.get("NumberOfElements"))
            assert g.find("Geometry").get("GeometryType") == "XY"
            for item in g.iter("DataItem"):
                assert item.get("Format") == "HDF"
                file, path = item.text.strip().split(":")
                assert file == "particles.h5"
                dims = tuple(int(d) for d in item.get("Dimensions").split())
                assert f[path].shape == dims and dims[0] == n


def test_csv_and_summary(run_dir):
    with open(run_dir / "probes.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["time", "P"]
    assert len(rows) >= 4  # t = 0 and every 0.01 s
    with open(run_dir / "energy.csv") as fh:
        e = list(csv.DictReader(fh))
    assert set(e[0]) == {"time", "kinetic", "potential", "boundary_work", "fluid_particles", "tke", "dissipation", "enstrophy_power",
                         "paddle_power", "paddle_work", "paddle_force_x", "paddle_force_y",
                         "p_bf", "p_nf", "p_vf", "p_hf", "p_in", "p_fs", "p_rotation"}
    # no moving wall in the tank: no paddle power
    assert all(float(r["paddle_power"]) == 0 for r in e)
    # the body force's power P_bf = Σ m g·u (7.24), from the velocities, is the rate of
    # change of the potential energy Σ m g y, from the positions: −∫ P_bf dt (trapezoid over
    # the 1-ms samples, second order) against ΔE_pot over the tank's first 0.03 s (the water
    # settles by 5 J; measured agreement 0.08%, 7.7% with 10-ms samples)
    t = [float(r["time"]) for r in e]
    pbf = [float(r["p_bf"]) for r in e]
    work = -sum(0.5 * (pbf[k] + pbf[k + 1]) * (t[k + 1] - t[k]) for k in range(len(e) - 1))
    d_pot = float(e[-1]["potential"]) - float(e[0]["potential"])
    assert d_pot < -1.0, d_pot
    assert abs(work - d_pot) < 5e-3 * abs(d_pot), (work, d_pot)
    # Σ m k̃ is a sum of squares (4.17); P_ω = −μ Σ ω² dΩ (7.22); ε̃ ≥ 0 for n = 0 (w' ≤ 0)
    assert all(float(r["tke"]) >= 0 and float(r["enstrophy_power"]) <= 0 and float(r["dissipation"]) >= 0 for r in e)
    assert float(e[-1]["tke"]) > 0
    s = json.loads((run_dir / "summary.json").read_text())
    assert s["status"] == "completed" and s["particles"]["fluid"] == 3000
    for key in ("steps", "simulated_time", "wall_time_s", "particle_steps_per_s", "threads", "sphi_version"):
        assert key in s
