"""The dam-break report's front speeds (scripts/dambreak_report.py) on a front whose motion
is known exactly: x/H = 2 + a t*²/2 (uniform acceleration), sampled as sphi samples it.

A least-squares slope of a quadratic over uniformly spaced samples, symmetric about the
window's centre, is the derivative at the centre exactly, so the report must return a·1.6
over t* ∈ [1.2, 2.0] (up to the samples' placement) and a·(t_wall − 0.125) over the 0.25
before the wall."""

import importlib.util
import json
import math
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def load():
    spec = importlib.util.spec_from_file_location("dambreak_report", ROOT / "scripts" / "dambreak_report.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def write_run(d: Path, a: float, H=0.3, dx=0.01, wall=1.6, dts=0.0114):
    d.mkdir()
    (d / "case.toml").write_text(f"[[wall]]\npoints = [[0.0, 0.8], [0.0, 0.0], [{wall}, 0.0], [{wall}, 0.8]]\n")
    (d / "summary.json").write_text(json.dumps({
        "status": "completed", "order": 0, "dx": dx, "steps": 1, "wall_time_s": 1.0, "threads": 1,
        "fluid_particles_lost": 0, "particles": {"fluid": 10, "fixed-boundary": 5, "moving-boundary": 0},
    }))
    g = 9.81
    rows = ["time,P,P0,front,tstar,P_star,P0_star,front_star"]
    k = 0
    while True:
        ts = k * dts
        xs = min(2.0 + 0.5 * a * ts * ts, wall / H)  # the front stops at the wall
        t = ts / math.sqrt(g / H)
        # P0: dry (NaN) until the front is at the wall, then 2.5 ρ0gH for 0.2 t*
        hit = xs >= wall / H
        p0s = (2.5 if abs(ts - 3.5) < 0.1 else 0.3) if hit else float("nan")
        rows.append(f"{t},0,{p0s * 1000 * g * H},{xs * H},{ts},0,{p0s},{xs}")
        if ts > 4.0:
            break
        k += 1
    (d / "probes.csv").write_text("\n".join(rows) + "\n")
    # the sample at which the front first is within 1.1 dx of the wall
    return next(j * dts for j in range(k + 1) if 2.0 + 0.5 * a * (j * dts) ** 2 >= wall / H - 1.1 * dx / H)


def test_front_speeds_of_a_uniformly_accelerating_front(tmp_path):
    rep = load()
    a = 0.6  # reaches the wall (x/H = 5.33) at t* = 3.33
    dts = 0.0114  # sphi's probe cadence at dx = 0.01 (0.002 s); no window edge on a sample
    reach = write_run(tmp_path / "run", a, dts=dts)
    r = rep.report(tmp_path / "run")
    assert abs(r["front_speed"] - a * 1.6) <= a * dts / 2 + 1e-9
    assert abs(r["front_at_wall_tstar"] - reach) < 1e-9
    # the window [reach − 0.25, reach): its samples are centred within half a sample of
    # reach − 0.125, and the slope is the derivative there
    assert abs(r["front_speed_impact"] - a * (reach - 0.125)) <= a * dts / 2 + 1e-9
    assert abs(r["p0_max"] - 2.5) < 1e-9
