"""Dam break (thesis 8.2) with every method at the same particle count: runs
cases/dambreak.toml once per method (only the method keys change), then writes the table of
docs/VALIDATION.md ("Dam break") and PNG plots into docs/figures/.

    .venv/bin/python scripts/dambreak_validate.py [--spacing DX] [--out runs/validate/dambreak] [--only M,M]

Methods (the `--set` keys each one changes from the case file):
* wcsph      standard WCSPH: Tait EOS, Monaghan artificial viscosity, no density diffusion
* delta-sph  WCSPH + δ-SPH density diffusion (δ = 0.1), the case's method until 2026-12-25
* delta-sph-nofit  the same without the FIT (sph.fit = false: ⟨ρ_h⟩ = ρ, ũ = u), textbook
             WCSPH as the reference codes run it (cases/bench_dambreak.toml)
* delta-sph-verlet  delta-sph with the Verlet integrator (one evaluation per step)
* les        explicit LES: δ-SPH + a Smagorinsky eddy viscosity (C_s = 0.12), no artificial viscosity
* sph-i-1    SPH-i n = 1: the pressure equation (5.30) with α, quintic spline, N_n = 19,
             lattice correction, surface fallback, particle shifting
* sph-i-2    the same with n = 2
* sph-i-1-cons  sph-i-1 with the energy-conserving divergence (sph.divergence = "defiltered":
             u_j for ũ_j in (5.21), docs/THEORY.md)
* sph-i-1-cons-verlet  sph-i-1-cons with the Verlet integrator
* n0-shift, n1-shift  scripts/accuracy.py's methods of the same names: δ-SPH with δ+ shifting
             (A = 2, volume relaxation 0.01) — the case as shipped since 2026-12-25 —, and
             SPH-i n = 1 (FIT, quintic spline, lattice correction, motion with ũ, surface
             fallback) with the same shifting
(every method but n0-shift and n1-shift turns the case's δ+ shifting off)
Plots need matplotlib (the .venv of scripts/test has it).
"""

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import dambreak_report  # noqa: E402
from accuracy import CASES as ACCURACY_CASES  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
# the case's δ+ shifting off (it ships it since 2026-12-25): the methods below are measured without it
UNSHIFTED = ["sph.shifting=0", "sph.shifting_free_surface=completeness", "sph.shifting_volume_relaxation=0"]
SPHI_I = UNSHIFTED + ["pressure.model=equation", "sph.kernel=quintic-spline", "sph.neighbours=19", "sph.lattice_correction=true",
                      "sph.surface_fallback=0.9", "sph.shifting=2.0"]
METHODS = {
    "wcsph": UNSHIFTED + ["pressure.delta=0.0"],
    "delta-sph": UNSHIFTED,
    "delta-sph-nofit": UNSHIFTED + ["sph.fit=false"],
    "delta-sph-verlet": UNSHIFTED + ["time.integrator=verlet"],
    "les": UNSHIFTED + ["viscosity.smagorinsky=0.12", "viscosity.artificial=0.0"],
    "sph-i-1": SPHI_I + ["sph.order=1"],
    "sph-i-2": SPHI_I + ["sph.order=2"],
    "sph-i-1-cons": SPHI_I + ["sph.order=1", "sph.divergence=defiltered"],
    "sph-i-1-cons-verlet": SPHI_I + ["sph.order=1", "sph.divergence=defiltered", "time.integrator=verlet"],
    "n0-shift": ACCURACY_CASES["dambreak"]["methods"]["n0-shift"],
    "n1-shift": ACCURACY_CASES["dambreak"]["methods"]["n1-shift"],
}
INSTANTS = [0.425, 1.100, 1.550, 1.625]


def run(method, out, spacing):
    args = [str(ROOT / "target/release/sphi"), str(ROOT / "cases/dambreak.toml"), "--quiet", "--overwrite", "--out", str(out)]
    # to t = 1.7 s (t√(g/H) = 9.7): past the thesis's last instant, 1.625 s
    for s in METHODS[method] + ["time.end=1.7"] + ([f"particles.spacing={spacing}"] if spacing else []):
        args += ["--set", s]
    print("==", method, " ".join(METHODS[method]), flush=True)
    subprocess.run(args)  # a failing method is a result: its summary says how it ended


def plots(results, out_png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import csv

    def series(d, col):
        with open(d / "probes.csv") as fh:
            r = list(csv.DictReader(fh))
        return [float(x["tstar"]) for x in r], [float(x[col]) for x in r]

    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    for name, d in results:
        t, p = series(d, "P_star")
        ax[0, 0].plot(t, p, label=name, lw=0.8)
        t, p0 = series(d, "P0_star")
        ax[0, 1].plot(t, p0, label=name, lw=0.8)
        t, f = series(d, "front_star")
        ax[1, 0].plot(t, f, label=name)
        with open(d / "energy.csv") as fh:
            e = list(csv.DictReader(fh))
        ax[1, 1].plot([float(x["time"]) for x in e], [float(x["kinetic"]) for x in e], label=name)
    ax[0, 0].set(xlabel="t√(g/H)", ylabel="P / ρ0 g H", title="wall sensor P (right wall, 0.267 H)", xlim=(0, 9.7))
    ax[0, 1].set(xlabel="t√(g/H)", ylabel="P0 / ρ0 g H", title="P0, foot of the right wall", xlim=(0, 9.7))
    ax[0, 1].axhline(2.67, color="k", ls="--", lw=0.8, label="2.67 (8.2)")
    ax[1, 0].plot([0, 8], [2, 2 + 1.95 * 8], "k--", lw=0.8, label="slope 1.95")
    ax[1, 0].set(xlabel="t√(g/H)", ylabel="front x / H", title="surge front", xlim=(0, 3), ylim=(1.9, 5.5))
    ax[1, 1].set(xlabel="t (s)", ylabel="E_kin (J/m)", title="kinetic energy", yscale="log", ylim=(1e-2, 1e3))
    for a in ax.flat:
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png / "dambreak_probes.png", dpi=90)
    # TKE and dissipation at the thesis's instants (Fig 8.6), for the shipped method
    import h5py
    import numpy as np

    name, d = next((r for r in results if r[0] == "n0-shift"), results[0])
    with h5py.File(d / "particles.h5", "r") as f:
        groups = sorted(k for k in f if k.startswith("snapshot_"))
        times = [f[g].attrs["time"] for g in groups]
        fig, ax = plt.subplots(len(INSTANTS), 2, figsize=(12, 2.4 * len(INSTANTS)))
        for k, t in enumerate(INSTANTS):
            g = groups[int(np.argmin([abs(x - t) for x in times]))]
            s = f[g]
            fl = s["kind"][()] == 0
            x = s["position"][()][fl]
            for j, (field, label) in enumerate([("tke", "k̃ (m²/s²)"), ("dissipation", "ε̃ (W/kg)")]):
                v = s[field][()][fl]
                sc = ax[k, j].scatter(x[:, 0], x[:, 1], c=v, s=1, cmap="viridis", vmin=0, vmax=max(np.percentile(v, 99), 1e-12))
                ax[k, j].set(aspect="equal", xlim=(0, 1.6), ylim=(0, 0.6), title=f"{name}: {label} at t = {s.attrs['time']:.3f} s")
                fig.colorbar(sc, ax=ax[k, j], shrink=0.8)
        fig.tight_layout()
        fig.savefig(out_png / "dambreak_tke.png", dpi=90)


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--spacing", type=float, default=None)
    a.add_argument("--out", default=str(ROOT / "runs/validate/dambreak"))
    a.add_argument("--only", default=",".join(METHODS))
    a.add_argument("--no-run", action="store_true", help="only report on existing runs")
    args = a.parse_args()
    out = Path(args.out)
    names = args.only.split(",")
    if not args.no_run:
        for m in names:
            run(m, out / m, args.spacing)
    rows = []
    results = []
    for m in names:
        d = out / m
        if not (d / "summary.json").exists():
            continue
        r = dambreak_report.report(d)
        rows.append((m, r))
        if (d / "probes.csv").exists():
            results.append((m, d))
    f = lambda v, fmt="{:.3f}": "—" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)
    print()
    print("| method | fluid + boundary particles | ended | to t√(g/H) | front speed /√(gH), t√(g/H) 1.2–2.0 | just before the wall (U_max) | front at wall | impact (P > 0.1) | 2nd peak P/ρ0gH at | P0 max /ρ0gH | lost | wall time |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for m, r in rows:
        status = r["status"] if len(r["status"]) < 20 else r["status"].split(":")[0] + ": " + r["status"].split(":")[1].split(" at ")[0].split(",")[0].strip()[:60]
        if r["tstar_end"] < 2.2:
            r["front_speed"] = float("nan")  # not measured: the run ended before the window
        print(f"| {m} | {r['fluid']} + {r['boundary']} | {status} | {f(r['tstar_end'], '{:.2f}')} | {f(r['front_speed'])} | {f(r['front_speed_impact'])} | {f(r['front_at_wall_tstar'])} | "
              f"{f(r['impact_tstar'])} | {f(r['second_peak'][0])} at {f(r['second_peak'][1])} | {f(r['p0_max'])} | {r['lost']} | "
              f"{r['wall_time_s']:.0f} s ({r['threads']} threads) |")
    try:
        png = ROOT / "docs/figures"
        png.mkdir(parents=True, exist_ok=True)
        plots(results, png)
        print(f"\nplots: {png}/dambreak_probes.png, {png}/dambreak_tke.png")
    except ImportError as e:
        print(f"\n(no plots: {e})")


if __name__ == "__main__":
    main()
