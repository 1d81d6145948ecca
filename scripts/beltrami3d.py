"""The 3D Beltrami (ABC) flow (cases/beltrami3d.toml) at several resolutions: the decay rate,
the velocity and pressure errors against the exact solution, and their observed order.

    .venv/bin/python scripts/beltrami3d.py [--n 16,24,32] [--methods m,m] [--end 0.5]
        [--out runs/validate/beltrami3d] [--report-only]

The exact field (x from the box's corner, k = 2π/L, e = exp(−νk²t)):
u_e = U e (sin kz + cos ky, sin kx + cos kz, sin ky + cos kx), p_e = −ρ0 (|u_e|² − 3U²e²)/2.
Measured over the fluid particles of every snapshot at their current positions:
* the amplitude a(t) = Σ u·u_e / Σ u_e·u_e (the projection on the flow, which ignores the
  disorder); the decay rate is the least-squares slope of ln(e a(t)) over the snapshots, its
  error (rate − b)/b with b = −νk²; and a(end) − 1;
* the velocity error ‖u − u_e‖₂ / ‖u_e‖₂ at t = end (L2 over the particles);
* the pressure error ‖p' − p_e'‖₂ / ‖p_e'‖₂ at t = end, primes removing each field's mean
  (a weakly compressible run's mean pressure is not the exact one's);
* L1 = mean ||u| − |u_e|| / mean |u_e| at t = end (PySPH's Taylor–Green measure).
The observed order between two resolutions is log(e_coarse/e_fine)/log(N_fine/N_coarse).
"""

import argparse
import json
import math
import os
import subprocess
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "beltrami3d.toml"

# the keys each method changes from the shipped case
METHODS = {
    # the shipped method: the Taylor–Green case's, Wendland C2 at N_n = 50, Morris's term
    # normalised and de-filtered (u − βL(u): its smoothing error βk² out; since 2026-12-24)
    "delta-plus": [],
    # the same not de-filtered (the case on 2026-12-23), and not normalised either (before:
    # a decay-rate floor)
    "delta-plus-norm": ["viscosity.defilter=false"],
    "delta-plus-raw": ["viscosity.normalise=false", "viscosity.defilter=false"],
    # the same with δ-SPH in Antuono et al.'s form (the renormalised density gradients)
    "delta-plus-antuono": ["pressure.delta_gradients=true"],
    # the same with the quintic spline (the 2D Taylor–Green case's kernel) at N_n = 57
    "delta-plus-quintic": ["sph.kernel=quintic-spline", "sph.neighbours=57"],
    # SPH-i n = 1 (the FIT, motion with ũ, lattice correction) with the shipped method's parts
    "sphi-1": ["sph.kernel=quintic-spline", "sph.neighbours=57", "sph.fit=true", "sph.order=1",
               "sph.lattice_correction=true", "sph.motion=smoothed"],
    # the same with the energy-conserving divergence (u_i − u_j: the partner of (5.20))
    "sphi-1-div": ["sph.kernel=quintic-spline", "sph.neighbours=57", "sph.fit=true", "sph.order=1",
                   "sph.lattice_correction=true", "sph.motion=smoothed", "sph.divergence=defiltered"],
    # the one SPH-i configuration (`sph.scheme = "sph-i"`, issue 27 item 5) over the case's
    # closure, viscous term and N_n; and at the N_n of the other quintic-spline rows
    "sph-i": ["sph.scheme=sph-i"],
    "sph-i-57": ["sph.scheme=sph-i", "sph.neighbours=57"],
    "sph-i-gc-nb": ["sph.scheme=sph-i", "sph.gradient_correction=true", "sph.shifting_velocity=neighbours"],
    # standard WCSPH, no shifting, no density diffusion
    "wcsph": ["sph.shifting=0.0", "pressure.delta=0.0"],
}


def run(method, n, out, end):
    args = [os.environ.get("SPHI", str(ROOT / "target/release/sphi")), str(CASE), "--quiet", "--overwrite", "--out", str(out)]
    sets = METHODS[method] + [f"particles.spacing={1.0 / n!r}", f"time.end={end}"]
    for s in sets:
        args += ["--set", s]
    print("==", method, n, " ".join(sets), flush=True)
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr.strip()[-400:], flush=True)


def exact(x, t, nu, u0, rho0, k):
    e = u0 * math.exp(-nu * k * k * t)
    sx, cx = np.sin(k * x[:, 0]), np.cos(k * x[:, 0])
    sy, cy = np.sin(k * x[:, 1]), np.cos(k * x[:, 1])
    sz, cz = np.sin(k * x[:, 2]), np.cos(k * x[:, 2])
    ue = e * np.stack([sz + cy, sx + cz, sy + cx], 1)
    pe = -0.5 * rho0 * ((ue * ue).sum(1) - 3 * e * e)
    return ue, pe, e


def measure(d, nu=0.01, u0=1.0, rho0=1000.0, length=1.0):
    k = 2 * math.pi / length
    b = -nu * k * k
    ts, amp = [], []
    with h5py.File(Path(d) / "particles.h5", "r") as f:
        snaps = sorted((x for x in f if x.startswith("snapshot_")), key=lambda g: float(f[g].attrs["time"]))
        for g in snaps:
            s = f[g]
            m = s["kind"][()] == 0
            x, v, p = s["position"][()][m], s["velocity"][()][m], s["pressure"][()][m]
            t = float(s.attrs["time"])
            ue, pe, e = exact(x, t, nu, u0, rho0, k)
            ts.append(t)
            amp.append((v * ue).sum() / (ue * ue).sum())
        # the errors at the last snapshot
        l2 = math.sqrt(((v - ue) ** 2).sum() / (ue * ue).sum())
        dp, dpe = p - p.mean(), pe - pe.mean()
        pl2 = math.sqrt(((dp - dpe) ** 2).sum() / (dpe * dpe).sum())
        sp, se = np.linalg.norm(v, axis=1), np.linalg.norm(ue, axis=1)
        l1 = np.abs(sp - se).mean() / se.mean()
    summary = json.loads((Path(d) / "summary.json").read_text())
    rate = np.polyfit(ts, np.log(np.exp(b * np.array(ts)) * np.array(amp)), 1)[0]
    return {"t": ts[-1], "rate": rate, "rate_err": rate / b - 1, "amp_err": amp[-1] - 1, "l2": l2, "p_l2": pl2,
            "l1": l1, "wall_s": summary["wall_time_s"], "steps": summary["steps"], "status": summary["status"],
            "particles": summary["particles"]["fluid"]}


def order(e1, e2, n1, n2):
    return math.log(abs(e1) / abs(e2)) / math.log(n2 / n1) if e1 and e2 else float("nan")


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--n", default="16,24,32")
    a.add_argument("--methods", default="delta-plus")
    a.add_argument("--end", type=float, default=0.5)
    a.add_argument("--out", default=str(ROOT / "runs" / "validate" / "beltrami3d"))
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
            if (d / "summary.json").exists() and (d / "particles.h5").exists():
                res[n] = measure(d)
        rows.append((m, res))
    print("\n| method | N³ | t | decay-rate error | amplitude error | velocity L2 | pressure L2 | L1 speed | steps | wall s | status |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for m, res in rows:
        for n, r in res.items():
            print(f"| {m} | {n}³ | {r['t']:.2f} | {100 * r['rate_err']:+.2f}% | {100 * r['amp_err']:+.2f}% | {100 * r['l2']:.2f}% | "
                  f"{100 * r['p_l2']:.1f}% | {100 * r['l1']:.2f}% | {r['steps']} | {r['wall_s']:.0f} | {r['status']} |")
        ks = sorted(res)
        for n1, n2 in zip(ks, ks[1:]):
            r1, r2 = res[n1], res[n2]
            print(f"| {m} order {n1}→{n2} | | | {order(r1['rate_err'], r2['rate_err'], n1, n2):.2f} | {order(r1['amp_err'], r2['amp_err'], n1, n2):.2f} | "
                  f"{order(r1['l2'], r2['l2'], n1, n2):.2f} | {order(r1['p_l2'], r2['p_l2'], n1, n2):.2f} | {order(r1['l1'], r2['l1'], n1, n2):.2f} | | | |")
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps({m: res for m, res in rows}, indent=1))


if __name__ == "__main__":
    main()
