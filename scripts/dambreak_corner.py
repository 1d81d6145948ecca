"""What the corner probe P0 of the dam break records (thesis 8.2, Fig 8.9b): runs
cases/dambreak.toml through the impact with the probes sampled every 0.1 ms and snapshots
every 0.5 ms, then compares P0 with the pressure of the fluid particles next to the corner.

    python3 scripts/dambreak_corner.py [--out runs/validate/dambreak_corner] [--set KEY=VALUE ...]
                                       [--report-only]

Prints, for each P0 peak above 2.67 ρ0gH · 1.2 (the acceptance's upper bound), the largest
pressure of a fluid particle within 1.3 Δx of the corner and how many are there. Writes
docs/figures/dambreak_p0_corner.png (P0 against the same particle pressure). Needs
Python ≥ 3.11 (tomllib), h5py, numpy and matplotlib (the .venv of scripts/test).
"""

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(ROOT / "runs/validate/dambreak_corner"))
    ap.add_argument("--set", action="append", default=[], help="extra case override (repeatable)")
    ap.add_argument("--figure", default=str(ROOT / "docs/figures/dambreak_p0_corner.png"))
    ap.add_argument("--report-only", action="store_true", help="report on the run already in --out")
    a = ap.parse_args()
    import h5py
    import numpy as np

    out = Path(a.out)
    args = [str(ROOT / "target/release/sphi"), str(ROOT / "cases/dambreak.toml"), "--quiet", "--overwrite", "--out", str(out),
            "--set", "time.end=0.5", "--set", "output.probe_every=0.0001", "--set", "output.snapshot_every=0.0005"]
    for s in a.set:
        args += ["--set", s]
    if not a.report_only and subprocess.run(args).returncode != 0:
        sys.exit("the run failed")
    import tomllib

    case = tomllib.loads((out / "case.toml").read_text())
    rho0, g = case["physics"]["rho0"], -case["physics"]["gravity"][1]
    H = case["output"]["reference_length"]
    wall_x = case["wall"][0]["points"][2][0]  # the tank's bottom-right corner
    corner = np.array([wall_x, 0.0])
    unit = rho0 * g * H
    ts = np.sqrt(g / H)
    pr = np.genfromtxt(out / "probes.csv", delimiter=",", names=True)
    f = h5py.File(out / "particles.h5", "r")
    snaps = []
    for s in sorted(f.keys()):
        gr = f[s]
        x, k = gr["position"][:], gr["kind"][:]
        near = (k == 0) & (np.hypot(x[:, 0] - corner[0], x[:, 1] - corner[1]) < 1.3 * case["particles"]["spacing"])
        snaps.append((gr.attrs["time"], gr["pressure"][:], near))
    times = np.array([s[0] for s in snaps])
    pmax = np.array([p[near].max() / unit if near.any() else np.nan for _, p, near in snaps])

    p0 = pr["P0_star"]
    # the local maxima of P0 above the acceptance's upper bound
    peaks = [i for i in range(1, len(p0) - 1) if p0[i] > 1.2 * 2.67 and p0[i] >= p0[i - 1] and p0[i] > p0[i + 1]]
    print("t√(g/H)  P0/ρ0gH  largest corner-particle p/ρ0gH  fluid particles within 1.3 Δx")
    for i in peaks:
        j = int(np.argmin(abs(times - pr["time"][i])))
        _, p, near = snaps[j]
        if near.any():
            print(f"{pr['tstar'][i]:7.3f}  {p0[i]:7.2f}  {p[near].max() / unit:12.2f}  {near.sum():12d}")
    print(f"P0 max {np.nanmax(p0):.2f} ρ0gH; largest corner-particle pressure {np.nanmax(pmax):.2f} ρ0gH")
    # the first-contact phase: from the contact (P0 > 0.1 ρ0gH) until the quarter disc of
    # radius 2 Δx at the corner (π Δx² of water: three particles at the initial spacing)
    # holds three or more fluid particles in every later snapshot; before that, one or two
    # particles alone at the corner ring between compression and tension (docs/VALIDATION.md)
    dx = case["particles"]["spacing"]
    count = np.array([(np.hypot(f[s]["position"][:, 0] - corner[0], f[s]["position"][:, 1] - corner[1]) < 2 * dx)[f[s]["kind"][:] == 0].sum()
                      for s in sorted(f.keys())])
    contact = pr["time"][np.argmax(np.nan_to_num(p0) > 0.1)]
    thin = np.nonzero((times >= contact) & (count < 3))[0]
    end = times[thin[-1] + 1] if len(thin) and thin[-1] + 1 < len(times) else (contact if not len(thin) else np.inf)
    after = (pr["time"] >= end) & np.isfinite(p0)
    if after.any():
        print(f"first-contact phase: t√(g/H) {contact * ts:.3f}–{end * ts:.3f}; P0 max after it {p0[after].max():.2f} ρ0gH "
              f"(raw maximum {np.nanmax(p0):.2f})")
    else:
        print(f"first-contact phase: from t√(g/H) {contact * ts:.3f} to beyond the run's end (the corner never holds three particles for good)")
    if "P0s_star" in pr.dtype.names:
        p0s = pr["P0s_star"]
        print(f"P0s (the 0.03 m sensor at the corner): max {np.nanmax(p0s):.2f} ρ0gH, after the first-contact phase "
              f"{np.nanmax(np.where(pr['time'] >= end, p0s, np.nan)) if np.isfinite(end) else float('nan'):.2f} ρ0gH")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # from just before the first contact (P0 > 0.1 ρ0gH)
    t0 = pr["time"][np.argmax(np.nan_to_num(p0) > 0.1)] - 0.002
    m = pr["time"] >= t0
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(pr["tstar"][m], p0[m], lw=0.8, label="P0 (probe, every 0.1 ms)")
    ax.plot(times[times >= t0] * ts, pmax[times >= t0], ".", ms=3,
            label="largest pressure of a fluid particle within 1.3 Δx of the corner")
    ax.axhline(2.67 * 1.2, ls=":", c="k")
    ax.axhline(2.67 * 0.8, ls=":", c="k", label="2.67 ρ0gH ± 20%")
    ax.set_xlabel("t √(g/H)")
    ax.set_ylabel("p / ρ0 g H")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title("dam break, the corner probe P0 " + " ".join(a.set))
    fig.tight_layout()
    fig.savefig(a.figure, dpi=90)
    print("figure:", a.figure)


if __name__ == "__main__":
    main()
