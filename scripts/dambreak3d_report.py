"""The 3D dam break with obstacle (cases/dambreak3d.toml) against the experiment of
Kleefsman et al. (2005), SPHERIC benchmark 2, for docs/VALIDATION.md.

    .venv/bin/python scripts/dambreak3d_report.py RUN_DIR [--png docs/figures/dambreak3d.png]

Reads RUN_DIR/probes.csv (P1–P8 in Pa, H1–H4 in m) and the measured series in
docs/data/kleefsman2005_spheric2.csv; prints a markdown table per sensor: the first impact's
peak pressure raw and as the largest 20-ms mean (a sensor's reading; the run samples
every 5 ms, the experiment at 1 kHz) with its time, the water heights' arrival time (first H > 0.02 m), and the mean
absolute difference over the run's time span (dry probes count as 0 Pa; a gauge with no
water as 0 m). With matplotlib, a figure of every sensor against the experiment.
"""

import argparse
import csv
import json
import math
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXPERIMENT = ROOT / "docs" / "data" / "kleefsman2005_spheric2.csv"
PRESSURES = [f"P{k}" for k in range(1, 9)]
HEIGHTS = [f"H{k}" for k in range(1, 5)]


def read(path):
    with open(path) as fh:
        rows = [r for r in csv.reader(line for line in fh if not line.startswith("#"))]
    # the experiment's columns carry their units (t_s, P1_Pa, H1_m): names as probes.csv's
    head = ["time" if h == "t_s" else h.split("_")[0] for h in rows[0]]
    body = rows[1:]
    cols = {h: [] for h in head}
    for r in body:
        for h, v in zip(head, r):
            x = float(v)
            cols[h].append(x if math.isfinite(x) else 0.0)
    return cols


def at(ts, vs, t):
    """Linear interpolation of (ts, vs) at t (ts increasing)."""
    lo, hi = 0, len(ts) - 1
    if t <= ts[0]:
        return vs[0]
    if t >= ts[hi]:
        return vs[hi]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if ts[mid] <= t:
            lo = mid
        else:
            hi = mid
    f = (t - ts[lo]) / (ts[hi] - ts[lo])
    return vs[lo] + f * (vs[hi] - vs[lo])


def first_peak(ts, vs, t_max=1.0):
    pairs = [(v, t) for t, v in zip(ts, vs) if t <= t_max]
    return max(pairs) if pairs else (float("nan"), float("nan"))


def smoothed_peak(ts, vs, window=0.02, t_max=1.0):
    """The largest mean over `window` seconds (a sensor's 20-ms reading: the experiment's
    1-kHz series and the run's 5-ms one on the same footing), and its centre time."""
    best, t_best, j, acc = float("-inf"), float("nan"), 0, 0.0
    for i, t in enumerate(ts):
        if t > t_max:
            break
        acc += vs[i]
        while ts[j] < t - window:
            acc -= vs[j]
            j += 1
        mean = acc / (i - j + 1)
        if t >= window and mean > best:
            best, t_best = mean, t - 0.5 * window
    return best, t_best


def arrival(ts, vs, level=0.02):
    return next((t for t, v in zip(ts, vs) if v > level), float("nan"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run", type=Path)
    ap.add_argument("--png", type=Path, default=None)
    a = ap.parse_args()
    sim = read(a.run / "probes.csv")
    exp = read(EXPERIMENT)
    summary = json.loads((a.run / "summary.json").read_text())
    t_end = sim["time"][-1]
    grid = [k * 0.005 for k in range(int(min(t_end, exp["time"][-1]) / 0.005) + 1)]
    print(f"### {a.run.name}: Δx = {summary['dx']:.4f} m, {summary['particles']['fluid']} fluid particles, "
          f"status {summary['status']}, simulated {summary['simulated_time']:.2f} s in {summary['wall_time_s']:.0f} s "
          f"({summary['threads']} threads), fluid lost {summary['fluid_particles_lost']}")
    print()
    print("| sensor | raw first peak (t ≤ 1 s): sphi | experiment | 20-ms peak: sphi | experiment | its time: sphi | experiment | mean abs. difference / experiment's peak |")
    print("|---|---|---|---|---|---|---|---|")
    for name in PRESSURES:
        ps, _ = first_peak(sim["time"], sim[name])
        pe, _ = first_peak(exp["time"], exp[name])
        qs, ts_ = smoothed_peak(sim["time"], sim[name])
        qe, te = smoothed_peak(exp["time"], exp[name])
        mad = sum(abs(at(sim["time"], sim[name], t) - at(exp["time"], exp[name], t)) for t in grid) / len(grid)
        peak_all = max(exp[name])
        print(f"| {name} | {ps / 1e3:.2f} kPa | {pe / 1e3:.2f} kPa | {qs / 1e3:.2f} kPa | {qe / 1e3:.2f} kPa | {ts_:.3f} s | {te:.3f} s | {100 * mad / peak_all:.1f}% |")
    print()
    print("| gauge | arrival (H > 0.02 m): sphi | experiment | max H: sphi | experiment | mean abs. difference |")
    print("|---|---|---|---|---|---|")
    for name in HEIGHTS:
        mad = sum(abs(at(sim["time"], sim[name], t) - at(exp["time"], exp[name], t)) for t in grid) / len(grid)
        print(f"| {name} | {arrival(sim['time'], sim[name]):.3f} s | {arrival(exp['time'], exp[name]):.3f} s | "
              f"{max(sim[name]):.3f} m | {max(exp[name]):.3f} m | {1e3 * mad:.1f} mm |")
    if a.png is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(3, 4, figsize=(16, 10), sharex=True)
        for ax, name in zip(axes.flat, PRESSURES + HEIGHTS):
            scale, unit = (1e-3, "kPa") if name.startswith("P") else (1.0, "m")
            ax.plot(exp["time"], [v * scale for v in exp[name]], color="k", lw=0.8, label="experiment")
            ax.plot(sim["time"], [v * scale for v in sim[name]], color="C0", lw=1.0, label="sphi")
            ax.set_title(name)
            ax.set_ylabel(unit)
            ax.set_xlim(0, min(t_end, exp["time"][-1]))
        for ax in axes[-1]:
            ax.set_xlabel("t (s)")
        axes.flat[0].legend()
        fig.suptitle(f"3D dam break with obstacle (Kleefsman et al. 2005): sphi Δx = {summary['dx']:.4f} m")
        fig.tight_layout()
        a.png.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(a.png, dpi=110)
        print(f"\nfigure: {a.png}")


if __name__ == "__main__":
    main()
