"""The Taylor–Green vortex (cases/taylor_green.toml) with every method at several
resolutions, measured as PySPH's `taylor_green` example measures it, and optionally PySPH's
own results side by side:

    .venv/bin/python scripts/taylor_green.py [--n 50,100,200] [--methods m,m] [--end 1.0]
        [--out runs/validate/taylor_green] [--pysph DIR] [--report-only]

Measures, over the fluid particles of every snapshot at their current positions (the exact
field u_e = U e^{bt} (−cos kx sin ky, sin kx cos ky), b = −2νk², k = 2π/L):
* decay(t) = max_i |u_i|; the decay rate is the least-squares slope of ln decay(t) over the
  snapshots, its error (rate − b)/b;
* L1(t) = mean_i ||u_i| − |u_e(x_i)|| / mean_i |u_e(x_i)| (PySPH's `l1`), at t = end;
* the amplitude a(t) = Σ u·u_e / Σ u_e·u_e (the projection on the vortex), a(end) − 1.
The observed order between two resolutions is log(e_coarse/e_fine)/log(N_fine/N_coarse).
PySPH's results are read from DIR/<scheme>_nx<N>/results.npz (written by `pysph run
taylor_green --scheme S --nx N --tf T -d DIR/S_nxN`; PySPH is not a dependency: install it
in a scratch venv).
"""

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "taylor_green.toml"

# the keys each method changes from the shipped case
METHODS = {
    # the shipped method: WCSPH + δ-SPH + Morris viscosity + shifting at the largest |u| +
    # the per-particle gradient correction of ∇·u, quintic spline N_n = 21, Verlet
    "delta-plus": [],
    # the same without the gradient correction
    "delta-plus-nogc": ["sph.gradient_correction=false"],
    # the shipped method until 2026-12-21: Wendland C2 at N_n = 28, no gradient correction
    "delta-plus-wc2": ["sph.kernel=wendland-c2", "sph.neighbours=28", "sph.gradient_correction=false"],
    # SPH-i n = 1 (the FIT, motion with ũ, lattice correction) with the shipped method's parts
    "sphi-1": ["sph.fit=true", "sph.order=1", "sph.lattice_correction=true", "sph.motion=smoothed"],
    # the same with the predictor–corrector (two evaluations per step; the shipped method
    # until 2026-12-18)
    "delta-plus-pc": ["time.integrator=predictor-corrector"],
    # the same with the thesis's viscous stress (5.22) instead of Morris's operator
    "delta-plus-stress": ["viscosity.operator=stress"],
    # shifting as Lind et al. (each particle's |u|), Wendland C2 N_n = 21: sphi's earlier best
    "shift-local": ["sph.shifting_velocity=local", "sph.shifting=2.0", "viscosity.operator=stress",
                    "sph.kernel=wendland-c2", "sph.neighbours=21", "sph.fit=true", "time.cfl=0.2"],
    # standard WCSPH, no shifting, no density diffusion
    "wcsph": ["sph.shifting=0.0", "pressure.delta=0.0"],
}


def run(method, n, out, end):
    args = [str(ROOT / "target/release/sphi"), str(CASE), "--quiet", "--overwrite", "--out", str(out)]
    sets = METHODS[method] + [f"particles.spacing={1.0 / n!r}", f"time.end={end}"]
    for s in sets:
        args += ["--set", s]
    print("==", method, n, " ".join(sets), flush=True)
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr.strip()[-400:], flush=True)


def measure(d, nu=0.01, u0=1.0, length=1.0):
    k = 2 * math.pi / length
    b = -2 * nu * k * k
    ts, dec, l1, amp = [], [], [], []
    with h5py.File(Path(d) / "particles.h5", "r") as f:
        for g in sorted(x for x in f if x.startswith("snapshot_")):
            s = f[g]
            m = s["kind"][()] == 0
            x, v = s["position"][()][m], s["velocity"][()][m]
            t = float(s.attrs["time"])
            e = u0 * math.exp(b * t)
            ue = np.stack([-e * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1]), e * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])], 1)
            sp, se = np.hypot(v[:, 0], v[:, 1]), np.hypot(ue[:, 0], ue[:, 1])
            ts.append(t)
            dec.append(sp.max())
            l1.append(np.abs(sp - se).mean() / se.mean())
            amp.append((v * ue).sum() / (ue * ue).sum())
    summary = json.loads((Path(d) / "summary.json").read_text())
    rate = np.polyfit(ts, np.log(dec), 1)[0]
    return {"t": ts[-1], "rate": rate, "rate_err": rate / b - 1, "l1": l1[-1], "amp_err": amp[-1] - 1,
            "wall_s": summary["wall_time_s"], "steps": summary["steps"], "status": summary["status"],
            "particles": summary["particles"]["fluid"]}


def measure_pysph(d):
    r = np.load(Path(d) / "results.npz")
    t, decay, l1 = r["t"], r["decay"], r["l1"]
    b = np.log(r["decay_ex"][-1]) / t[-1] if t[-1] > 0 else float("nan")
    rate = np.polyfit(t, np.log(decay), 1)[0]
    return {"t": float(t[-1]), "rate": rate, "rate_err": rate / b - 1, "l1": float(l1[-1])}


def order(e1, e2, n1, n2):
    return math.log(abs(e1) / abs(e2)) / math.log(n2 / n1) if e1 and e2 else float("nan")


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--n", default="50,100,200")
    a.add_argument("--methods", default=",".join(METHODS))
    a.add_argument("--end", type=float, default=1.0)
    a.add_argument("--out", default=str(ROOT / "runs" / "validate" / "taylor_green"))
    a.add_argument("--pysph", default=None, help="directory of PySPH runs <scheme>_nx<N>/results.npz")
    a.add_argument("--report-only", action="store_true")
    o = a.parse_args()
    ns = [int(x) for x in o.n.split(",")]
    out = Path(o.out)
    rows = []
    for m in o.methods.split(","):
        res = {}
        for n in ns:
            d = out / f"{m}_{n}"
            if not o.report_only:
                run(m, n, d, o.end)
            if (d / "particles.h5").exists():
                res[n] = measure(d)
        rows.append((m, res))
    print(f"\n| method | N² | decay-rate error | L1 speed error (t = {o.end:g}) | amplitude error | wall s | status |")
    print("|---|---|---|---|---|---|---|")
    for m, res in rows:
        for n, r in res.items():
            print(f"| sphi {m} | {n}² | {100 * r['rate_err']:+.2f}% | {100 * r['l1']:.2f}% | {100 * r['amp_err']:+.2f}% | {r['wall_s']:.0f} | {r['status']} |")
        if len(res) >= 2:
            n1, n2 = min(res), max(res)
            print(f"| sphi {m} order {n1}²→{n2}² | | {order(res[n1]['rate_err'], res[n2]['rate_err'], n1, n2):.2f} | {order(res[n1]['l1'], res[n2]['l1'], n1, n2):.2f} | | | |")
    if o.pysph:
        for p in sorted(Path(o.pysph).glob("*_nx*")):
            if (p / "results.npz").exists():
                r = measure_pysph(p)
                print(f"| PySPH {p.name} | | {100 * r['rate_err']:+.2f}% | {100 * r['l1']:.2f}% | | | |")
    (out / "results.json").parent.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps({m: res for m, res in rows}, indent=1))


if __name__ == "__main__":
    main()
