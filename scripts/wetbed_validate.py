"""Dam break onto a wet bed (thesis 8.4): runs cases/wetbed_d{005,015,058,070}.toml, prints
the table of docs/VALIDATION.md ("Wet-bed dam break") and writes PNG plots into
docs/figures/.

    python3 scripts/wetbed_validate.py [--spacing DX] [--out runs/validate/wetbed] [--report-only]

Table: particles, status, lost particles, wall time, the mixing measure and the interface
tilt (the mean angle from the vertical along the interface away from the walls, + = leaning
downstream, 90 = reservoir water lying on bed water; sphi_core::diagnostics::mixing, here
recomputed from the snapshots nearest t = 0.3 and 0.6 s) at t = 0.3 and 0.6 s.
Plots: particles coloured by flag at t = 0.1962, 0.2616, 0.3270, 0.392 s for d = 0.015 m
(Fig 8.25), at t = 0.3 and 0.6 s for all depths (Figs 8.26–8.27), and the mixing measure
and tilt against time for the four depths on one figure. Needs matplotlib, h5py and scipy.
"""

import argparse
import functools
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from runio import columns  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DEPTHS = ["005", "015", "058", "070"]


def at(series, t, name):
    ts = series["time"]
    k = min(range(len(ts)), key=lambda i: abs(ts[i] - t))
    return series[name][k], ts[k]


def interface_tilt(g, h, kernel="wendland-c2"):
    """The interface tilt of a snapshot group g, as sphi_core::diagnostics::mixing defines it
    (docs/THEORY.md, "Gates and mixing"): the mean angle from the vertical along the
    interface between particles away from the walls, from each interface particle's colour
    gradient corrected to be exact for linear fields. A twin of the Rust code, so that runs
    written before the definition changed can be reported with it; tests/test_wetbed.py
    checks it (and the solver's, through the CLI) against interfaces drawn at known angles.
    Needs scipy."""
    import numpy as np
    from scipy.spatial import cKDTree

    if kernel != "wendland-c2":
        raise ValueError(f"interface_tilt knows the Wendland C2 kernel only, not {kernel}")
    kind, flag, pos = g["kind"][:], g["flag"][:], g["position"][:]
    body = (kind == 0) & (np.abs(flag) == 1)
    vol = g["mass"][:] / g["density"][:]
    tree = cKDTree(pos)
    radius = 2.0 * h
    nbrs = tree.query_ball_point(pos, radius)
    free = np.array([all(kind[j] == 0 for j in js) for js in nbrs])
    colour = (flag == 1).astype(float)
    num = den = 0.0
    for i in np.flatnonzero(body & (g["interface"][:] == 1) & free):
        js = np.array([j for j in nbrs[i] if j != i and body[j]])
        if not any(flag[j] != flag[i] and free[j] for j in js):
            continue
        r = pos[js] - pos[i]  # r_j − r_i
        d = np.linalg.norm(r, axis=1)
        q = d / h
        # ∇_i w_ij ∝ w'(q) (r_i − r_j)/r, w ∝ (1 − q/2)⁴ (2q + 1): the constant cancels in M⁻¹ g
        gw = (-5.0 * q * (1.0 - q / 2.0) ** 3 / d)[:, None] * (-r) * vol[js][:, None]
        grad_sum = ((colour[js] - colour[i])[:, None] * gw).sum(0)
        m = np.einsum("ja,jb->ab", gw, r)
        try:
            grad = np.linalg.solve(m, grad_sum)
        except np.linalg.LinAlgError:
            continue
        w = np.linalg.norm(grad) * vol[i]
        num += w * np.degrees(np.arctan2(grad[1], -grad[0]))
        den += w
    return num / den if den > 0.0 else float("nan")


@functools.lru_cache(maxsize=None)
def snapshot_tilts(d):
    """(times, tilts) of a run's snapshots, from interface_tilt (once per run: the table and
    the plot both need them)."""
    import h5py

    s = json.loads((d / "summary.json").read_text())
    with h5py.File(d / "particles.h5", "r") as h5:
        names = sorted(k for k in h5 if k.startswith("snapshot_"))
        return [h5[n].attrs["time"] for n in names], [interface_tilt(h5[n], s["h"], s["kernel"]) for n in names]


def table(runs):
    lines = [
        "| d (m) | dx | fluid particles | status | lost | wall time | mixing M at 0.3 / 0.6 s | tilt at 0.3 / 0.6 s (°) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for tag, d in runs:
        s = json.loads((d / "summary.json").read_text())
        e = columns(d / "energy.csv")
        m3, _ = at(e, 0.3, "mixing")
        m6, _ = at(e, 0.6, "mixing")
        # the tilt recomputed from the snapshots (interface_tilt), so that runs written
        # before its definition changed report the current one
        ts, th = snapshot_tilts(d)
        t3, _ = at({"time": ts, "t": th}, 0.3, "t")
        t6, _ = at({"time": ts, "t": th}, 0.6, "t")
        lost = s["fluid_particles_lost"]
        lines.append(
            f"| 0.{tag} | {s['dx']} | {s['particles']['fluid']} | {s['status'][:30]} | {lost} | {s['wall_time_s']:.0f} s | "
            f"{m3:.3f} / {m6:.3f} | {t3:.1f} / {t6:.1f} |"
        )
    return "\n".join(lines)


def snapshots_near(h5, times):
    names = sorted(k for k in h5 if k.startswith("snapshot_"))
    ts = [h5[n].attrs["time"] for n in names]
    return [names[min(range(len(ts)), key=lambda i: abs(ts[i] - t))] for t in times]


def plot_flags(ax, g, title):
    fl = g["kind"][:] == 0
    x = g["position"][:][fl]
    f = g["flag"][:][fl]
    ax.scatter(x[:, 0], x[:, 1], c=f, s=0.3, cmap="coolwarm", vmin=-1, vmax=1)
    b = g["kind"][:] != 0
    xb = g["position"][:][b]
    ax.scatter(xb[:, 0], xb[:, 1], c="0.6", s=0.2)
    ax.set_xlim(0.0, 1.6)
    ax.set_ylim(-0.01, 0.3)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=8)


def plots(runs, figdir):
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figdir.mkdir(parents=True, exist_ok=True)
    by = dict(runs)
    if "015" in by:
        times = [0.1962, 0.2616, 0.3270, 0.392]
        with h5py.File(by["015"] / "particles.h5", "r") as h5:
            fig, ax = plt.subplots(len(times), 1, figsize=(9, 2.2 * len(times)))
            for a, n in zip(ax, snapshots_near(h5, times)):
                plot_flags(a, h5[n], f"d = 0.015 m, t = {h5[n].attrs['time']:.4f} s (red +1 reservoir, blue −1 bed)")
            fig.tight_layout()
            fig.savefig(figdir / "wetbed_d015_flags.png", dpi=110)
            plt.close(fig)
    fig, ax = plt.subplots(len(runs), 2, figsize=(14, 1.9 * len(runs)), squeeze=False)
    for r, (tag, d) in enumerate(runs):
        with h5py.File(d / "particles.h5", "r") as h5:
            for c, n in enumerate(snapshots_near(h5, [0.3, 0.6])):
                plot_flags(ax[r][c], h5[n], f"d = 0.{tag} m, t = {h5[n].attrs['time']:.4f} s")
    fig.tight_layout()
    fig.savefig(figdir / "wetbed_flags.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for tag, d in runs:
        e = columns(d / "energy.csv")
        ax[0].plot(e["time"], e["mixing"], label=f"d = 0.{tag} m")
        ts, th = snapshot_tilts(d)
        ax[1].plot(ts, th, "o-", ms=3, label=f"d = 0.{tag} m")
    ax[0].set_ylabel("mixing measure M")
    ax[1].set_ylabel("interface tilt (° from vertical)")
    ax[1].set_xlabel("t (s)")
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figdir / "wetbed_mixing.png", dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spacing", type=float, default=None)
    ap.add_argument("--out", default="runs/validate/wetbed")
    ap.add_argument("--depths", default=",".join(DEPTHS))
    ap.add_argument("--report-only", action="store_true")
    a = ap.parse_args()
    out = Path(a.out)
    runs = []
    for tag in a.depths.split(","):
        d = out / f"d{tag}"
        if not a.report_only:
            args = [str(ROOT / "target/release/sphi"), str(ROOT / f"cases/wetbed_d{tag}.toml"), "--quiet", "--overwrite", "--out", str(d)]
            if a.spacing:
                args += ["--set", f"particles.spacing={a.spacing}"]
            print("== wet bed d = 0." + tag, flush=True)
            subprocess.run(args)
        if (d / "summary.json").exists():
            runs.append((tag, d))
    print(table(runs))
    if runs:
        try:
            plots(runs, ROOT / "docs/figures")
        except ImportError as e:
            print(f"(no plots: {e})")


if __name__ == "__main__":
    main()
