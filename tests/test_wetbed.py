"""The interface tilt of the wet-bed cases (thesis 8.4) against interfaces whose angle is known
by construction: the report's numpy function (scripts/wetbed_validate.py `interface_tilt`)
on hand-made snapshots, and the solver's (energy.csv `interface_tilt_deg`,
sphi_core::diagnostics::mixing) and the report's on the t = 0 snapshot of the shipped
d = 0.07 m case whose bed water is flagged on either side of a leaning line. Neither is
compared with the other; the Rust diagnostic's own unit tests are in
crates/sphi-core/src/diagnostics/mixing.rs and crates/sphi-core/tests/mixing.rs.

The tilt (docs/THEORY.md, "Gates and mixing") is the mean angle from the vertical along the
interface between the +1 and −1 water: θ for a straight interface whose upper end leans
downstream by θ with the +1 water upstream, 90° for +1 lying on −1, −90° for +1 under −1."""

import csv
import importlib.util
import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
NN = 21  # neighbours of the wet-bed cases: h = √(N_n/4π) Δx (3.88), support 2h


def report():
    spec = importlib.util.spec_from_file_location("wetbed_validate", ROOT / "scripts" / "wetbed_validate.py")
    wv = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(wv)
    return wv


def drawn(deg, x0, y0):
    """The flag of the straight line through (x0, y0) leaning downstream by deg from the
    vertical: +1 upstream of it (above it for 90°), −1 on the other side."""
    s, c = math.sin(math.radians(deg)), math.cos(math.radians(deg))
    return lambda x, y: np.where(-(x - x0) * c + (y - y0) * s > 0.0, 1, -1)


def snapshot(flag_of, n=48, dx=0.01):
    """A snapshot group (the fields interface_tilt reads) of an n × n lattice of water at rest,
    no walls, flagged by flag_of(x, y); its `interface` field (a particle of the other flag
    within the support 2h) computed here by brute force."""
    i, j = np.meshgrid(np.arange(n), np.arange(n))
    pos = np.column_stack([(i.ravel() + 0.5) * dx, (j.ravel() + 0.5) * dx])
    flag = flag_of(pos[:, 0], pos[:, 1]).astype(np.int32)
    h = math.sqrt(NN / (4 * math.pi)) * dx
    d = np.hypot(pos[:, None, 0] - pos[None, :, 0], pos[:, None, 1] - pos[None, :, 1])
    other = flag[:, None] != flag[None, :]
    interface = ((d < 2 * h) & other).any(axis=1).astype(np.int32)
    g = {
        "kind": np.zeros(len(pos), np.int32),
        "flag": flag,
        "position": pos,
        "mass": np.full(len(pos), 1000.0 * dx * dx),
        "density": np.full(len(pos), 1000.0),
        "interface": interface,
    }
    return g, h


@pytest.mark.parametrize("deg", [-60.0, -25.0, 0.0, 10.0, 30.0, 45.0, 70.0, 90.0, -90.0])
def test_the_reports_tilt_of_a_straight_interface_is_its_angle(deg):
    pytest.importorskip("scipy")
    wv = report()
    # through the centre and off it: the lattice draws the line as a staircase whose mean
    # angle is the line's within 1.5° (measured); 0 and ±90° are exact by symmetry
    for x0, y0 in [(0.24, 0.24), (0.2413, 0.2381)]:
        g, h = snapshot(drawn(deg, x0, y0))
        tilt = wv.interface_tilt(g, h)
        tol = 1e-9 if deg in (0.0, 90.0, -90.0) else 2.0
        assert abs(tilt - deg) < tol, (deg, x0, y0, tilt)


def test_the_reports_tilt_is_the_mean_angle_along_the_interface():
    pytest.importorskip("scipy")
    wv = report()
    # +1 but in the lower right corner x > 0.36, y < 0.36 of the 0.48 m box: a vertical
    # interface 0.36 m long (0°) and a flat one 0.12 m long (90°), mean 90 × 0.12/0.48 =
    # 22.5° along the interface (the chord between the ends would be 18.4°)
    g, h = snapshot(lambda x, y: np.where((x < 0.36) | (y > 0.36), 1, -1))
    assert abs(wv.interface_tilt(g, h) - 22.5) < 1.0
    # one body only: no interface, no tilt
    g, h = snapshot(lambda x, y: np.ones_like(x, dtype=int))
    assert math.isnan(wv.interface_tilt(g, h))
    with pytest.raises(ValueError):
        wv.interface_tilt(g, h, "quintic-spline")


@pytest.mark.parametrize("deg", [-20.0, 30.0])
def test_the_solvers_and_the_reports_tilt_of_a_drawn_interface_in_the_wet_bed_case(tmp_path, sphi_cmd, deg):
    """cases/wetbed_d070.toml (Δx = 0.004: the bed water 17 layers deep) with the reservoir
    unflagged and the bed water flagged on either side of a line through (1.2, 0.035) at deg
    from the vertical; the solver's tilt at t = 0 (energy.csv) and the report's on the t = 0
    snapshot, each against deg. The particles within a support of the bed do not count and
    the free surface truncates the supports at the top: the lattice's staircase of the line
    has a mean angle within 3° of the line's here (measured: 2.1° off at −20°, 1.9° at
    30°; up to 3.7° through other points, crates/sphi-core/tests/mixing.rs)."""
    h5py = pytest.importorskip("h5py")
    pytest.importorskip("scipy")
    from scipy.spatial import cKDTree

    import sphi

    case = sphi.Case.from_toml(ROOT / "cases" / "wetbed_d070.toml")
    xy = case.particles()["position"]
    flag = np.where(xy[:, 0] < 0.39, 0, drawn(deg, 1.2, 0.035)(xy[:, 0], xy[:, 1]))
    case.set_initial(flag=flag)
    toml = tmp_path / "case.toml"
    toml.write_text(case.to_toml())
    out = tmp_path / "wb"
    r = subprocess.run(
        [*sphi_cmd, str(toml), "--quiet", "--out", str(out), "--set", "time.end=0.0002"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    with open(out / "energy.csv") as fh:
        first = next(csv.DictReader(fh))
    assert float(first["time"]) == 0.0
    solver = float(first["interface_tilt_deg"])
    assert abs(solver - deg) < 3.0, (deg, solver)
    s = json.loads((out / "summary.json").read_text())
    assert s["h"] == pytest.approx(math.sqrt(NN / (4 * math.pi)) * 0.004, rel=1e-9)
    with h5py.File(out / "particles.h5") as f:
        g = f["snapshot_000000"]
        assert g.attrs["time"] == 0.0
        mine = report().interface_tilt(g, s["h"], s["kernel"])
        # the interface from the geometry: the ±1 water within 2h of water of the other flag
        fl, pos, kind = g["flag"][:], g["position"][:], g["kind"][:]
    body = (kind == 0) & (np.abs(fl) == 1)
    plus, minus = cKDTree(pos[body & (fl == 1)]), cKDTree(pos[body & (fl == -1)])
    near = sum(len(n) > 0 for n in plus.query_ball_point(pos[body & (fl == -1)], 2 * s["h"]))
    near += sum(len(n) > 0 for n in minus.query_ball_point(pos[body & (fl == 1)], 2 * s["h"]))
    assert int(first["interface_particles"]) == near
    assert abs(mine - deg) < 3.0, (deg, mine)
