"""The dam break's quasi-static wall pressure (thesis 8.2; issue 27's acceptance): after the
impact and the run-up, while the water piles against the right wall (t√(g/H) 3.3–5.3), the
pressure on the wall should be nearly hydrostatic under the local water depth there,
ρ0 g (η_wall − y). For each run directory:

    .venv/bin/python scripts/dambreak_quasistatic.py RUN_DIR [RUN_DIR ...] [--window A B]

(`--window A B`: another window in t√(g/H), e.g. the settling water long after the second
peak, `--window 25 40` on a run to t = 7 s.)

* η_wall(t), from each snapshot: the top of the water column within 3 Δx of the right wall
  (fluid particles there sorted by height; the column ends at the first gap over 2 Δx, so
  spray above it does not count), plus Δx/2 (a particle stands for a cell);
* p(y) at the wall: the mean pressure of the fluid particles within 2 Δx of the wall and
  within Δx of the height y, for y = 0.1, 0.2, 0.3 H;
* the ratio of the window's mean p(y) to the window's mean ρ0 g (η_wall − y);
* the same for the wall sensor P of probes.csv (its centre, 0.267 H), each sample against the
  η_wall of the nearest snapshot;
* the mean vertical velocity of the water at the wall above 0.2 H (the range over the
  window): the reference holds only if the water there is nearly at rest (it is not in
  cases/dambreak.toml: the window is the run-up, docs/VALIDATION.md).
* with `--bed`, the bed's pressure against the weight above it, over the same window: the
  fluid in each 0.1 m wide column between x = 0.2 and 1.4 m, its mass per width over ρ0 gives
  the depth d of a compact column (blind to voids and to the surface's shape), and the mean
  pressure of the column's bottom row (y < Δx, centre ≈ Δx/2) should be ρ0 g (d − Δx/2) when
  the water is at rest or moves slowly; also how many fluid particles are inside a wall (below
  the bed line or beyond a side wall) at the window's end.
Needs h5py and numpy (the .venv of scripts/test).
"""

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import h5py
import numpy as np

WINDOW = (3.3, 5.3)
HEIGHTS = (0.1, 0.2, 0.3)
SENSOR = 0.0801 / 0.3  # cases/dambreak.toml's P: 0.0576–0.1026 m, centre 0.267 H


def column_top(y, dx):
    """The top of the contiguous column of heights y from the bed up."""
    y = np.sort(y)
    if len(y) == 0:
        return 0.0
    gaps = np.nonzero(np.diff(y) > 2.0 * dx)[0]
    top = y[gaps[0]] if len(gaps) else y[-1]
    return top + 0.5 * dx


def snapshots(run, window, H, g):
    """(time, snapshot, fluid mask) of each snapshot of the run in the window of t√(g/H)."""
    tscale = math.sqrt(g / H)
    with h5py.File(Path(run) / "particles.h5", "r") as f:
        for name in sorted(k for k in f if k.startswith("snapshot_")):
            snap = f[name]
            t = float(snap.attrs["time"])
            if window[0] <= t * tscale <= window[1]:
                yield t, snap, snap["kind"][()] == 0


def measure(run, window=WINDOW, H=0.3, wall_x=1.6, rho0=1000.0, g=9.81):
    run = Path(run)
    s = json.loads((run / "summary.json").read_text())
    dx = s["dx"]
    tscale = math.sqrt(g / H)
    rows = []
    for t, snap, fl in snapshots(run, window, H, g):
        x = snap["position"][()][fl]
        p = snap["pressure"][()][fl]
        strip = x[:, 0] >= wall_x - 3.0 * dx
        eta = column_top(x[strip, 1], dx)
        near = x[:, 0] >= wall_x - 2.0 * dx
        vel = snap["velocity"][()][fl]
        sheet = near & (x[:, 1] > 0.2 * H)
        vy = float(vel[sheet, 1].mean()) if sheet.any() else float("nan")
        pw = []
        for yh in HEIGHTS:
            band = near & (np.abs(x[:, 1] - yh * H) < dx)
            pw.append(p[band].mean() if band.any() else float("nan"))
        rows.append((t, eta, pw, vy))
    if not rows:
        return None
    ts = np.array([r[0] for r in rows])
    etas = np.array([r[1] for r in rows])
    vys = np.array([r[3] for r in rows])
    out = {"run": run.name, "snapshots": len(rows), "eta_wall_over_H": float(etas.mean() / H), "bands": [],
           "vy_sheet": [float(np.nanmin(vys)), float(np.nanmax(vys))]}
    for k, yh in enumerate(HEIGHTS):
        pm = np.array([r[2][k] for r in rows])
        hydro = rho0 * g * np.maximum(etas - yh * H, 0.0)
        ok = np.isfinite(pm)
        out["bands"].append({"y_over_H": yh, "p_over_rho0gH": float(pm[ok].mean() / (rho0 * g * H)),
                             "hydrostatic_over_rho0gH": float(hydro[ok].mean() / (rho0 * g * H)),
                             "ratio": float(pm[ok].mean() / hydro[ok].mean())})
    with open(run / "probes.csv") as fh:
        probes = [r for r in csv.DictReader(fh)]
    ps, hs = [], []
    for r in probes:
        t = float(r["time"])
        if window[0] <= t * tscale <= window[1]:
            eta = etas[np.argmin(np.abs(ts - t))]
            ps.append(float(r["P"]))
            hs.append(rho0 * g * max(eta - SENSOR * H, 0.0))
    out["sensor"] = {"p_over_rho0gH": float(np.mean(ps) / (rho0 * g * H)),
                     "hydrostatic_over_rho0gH": float(np.mean(hs) / (rho0 * g * H)),
                     "ratio": float(np.mean(ps) / np.mean(hs))}
    return out


def bed(run, window, H=0.3, width=1.6, rho0=1000.0, g=9.81, columns=(0.2, 1.4, 0.1)):
    """The bed row's pressure against the weight of each column (see the module's note)."""
    run = Path(run)
    dx = json.loads((run / "summary.json").read_text())["dx"]
    ratios, inside, last = [], 0, None
    edges = np.arange(columns[0], columns[1] + 1e-9, columns[2])
    for t, snap, fl in snapshots(run, window, H, g):
        x = snap["position"][()][fl]
        p = snap["pressure"][()][fl]
        m = snap["mass"][()][fl]
        for a, b in zip(edges[:-1], edges[1:]):
            col = (x[:, 0] >= a) & (x[:, 0] < b) & (x[:, 1] >= 0.0)
            row = col & (x[:, 1] < dx)
            if not row.any():
                continue
            depth = m[col].sum() / (rho0 * (b - a))
            ratios.append(p[row].mean() / (rho0 * g * (depth - 0.5 * dx)))
        inside = int(((x[:, 1] < 0.0) | (x[:, 0] < 0.0) | (x[:, 0] > width)).sum())
        last = t
    if not ratios:
        return None
    r = np.array(ratios)
    return {"samples": len(r), "ratio_mean": float(r.mean()), "ratio_std": float(r.std()), "inside_walls": inside, "at": last}


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", default=["runs/dambreak"])
    ap.add_argument("--window", nargs=2, type=float, default=WINDOW, metavar=("A", "B"),
                    help="the window in t√(g/H) (default 3.3 5.3, issue 27's)")
    ap.add_argument("--bed", action="store_true", help="also the bed's pressure against the weight of each column")
    args = ap.parse_args(argv)
    window = tuple(args.window)
    for d in args.runs:
        r = measure(d, window)
        if r is None:
            print(f"{d}: no snapshot in t√(g/H) {window[0]}–{window[1]}")
            continue
        print(f"### {r['run']}: η_wall {r['eta_wall_over_H']:.3f} H (mean of {r['snapshots']} snapshots, t√(g/H) {window[0]}–{window[1]}); "
              f"mean v_y of the water at the wall above 0.2 H: {r['vy_sheet'][0]:.2f} to {r['vy_sheet'][1]:.2f} m/s")
        for b in r["bands"]:
            print(f"- y = {b['y_over_H']:.1f} H: p {b['p_over_rho0gH']:.3f} ρ0gH, hydrostatic {b['hydrostatic_over_rho0gH']:.3f}: ratio {b['ratio']:.3f}")
        sn = r["sensor"]
        print(f"- sensor P (0.267 H): {sn['p_over_rho0gH']:.3f} ρ0gH, hydrostatic {sn['hydrostatic_over_rho0gH']:.3f}: ratio {sn['ratio']:.3f}")
        if args.bed:
            b = bed(d, window)
            print(f"- the bed row against the weight above it (0.1 m columns, x 0.2–1.4 m, {b['samples']} samples): "
                  f"ratio {b['ratio_mean']:.3f} ± {b['ratio_std']:.3f}; fluid particles inside a wall at t = {b['at']:.3f} s: {b['inside_walls']}")


if __name__ == "__main__":
    main(sys.argv[1:])
