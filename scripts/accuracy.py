"""Error against cost (issue 27 item 4): each method at three resolutions on each case, the
wall time of every run from this machine in one session, a PNG of error against wall time
per case (docs/figures/accuracy_<case>.png, `_quick` at the quick level) and the table of
docs/VALIDATION.md ("Error against cost").

    .venv/bin/python scripts/accuracy.py [--level quick|full] [--cases c,c] [--methods m,m]
        [--jobs 2] [--out runs/validate/accuracy] [--report-only]

The methods, each a change of the case's own keys (its walls, probes, c, time step):
* `n0`: standard SPH, order 0, no shifting (δ-SPH where the case is Tait, as every shipped
  case but the tank is);
* `n0-shift`: the same with δ+-SPH particle shifting (Sun et al. 2017; A = 2, free-surface
  aware, and the volume relaxation κ = 0.01 where the pressure is the equation of state's;
  Taylor–Green: its own shifting at the largest |u|, A = 6);
* `n1-shift`, `n2-shift`: SPH-i, the FIT with de-filtering order 1 or 2 and the same
  shifting, with what n ≥ 1 needs to be consistent and stable at these neighbour counts
  (quintic spline, lattice correction, motion with ũ, surface fallback; `SPHI` below);
* `sph-i`: the one SPH-i configuration (issue 27 item 5), `--set sph.scheme=sph-i` and nothing
  case-specific: the named scheme's keys replace the case's (crates/sphi-core/src/case/schemes.rs);
  `sph-i-wn`, `sph-i-gc-nb`, `sph-i-gc-097`, `sph-i-gc-fs`: it with the keys of the gradient
  correction's screening (docs/VALIDATION.md).
The errors, each against an independent reference:
* Taylor–Green: decay rate of max|u| against −2νk², L1 speed error at t = L/U (PySPH's
  measures, scripts/taylor_green.py);
* periodic wave (H/h0 0.4): the last period's crest and the phase speed against the
  stream-function solution (scripts/periodic_wave.py);
* hydrostatic tank: the probe's mean over the second half of the run against ρ0 g (h0 − y);
* dam break: the front speed just before the wall against 1.95 √(gH) (thesis 8.2), and the
  quasi-static wall pressure (t√(g/H) 3.3–5.3, y = 0.1–0.3 H) against the local hydrostatic
  ρ0 g (η_wall − y) (scripts/dambreak_quasistatic.py);
* the README wave (cases/wave.toml): G2's height against the paddle's target H and the
  paddle's mean power against the linear energy flux E c_g.
`--level quick` is the coarse end (about 1.5 h on 2 cores: shorter runs, smaller
resolutions); `full` the issue's (days). Every run is one thread (RAYON_NUM_THREADS=1),
`--jobs` at a time; a run already in --out with a summary of the same keys is not run again,
so an interrupted study continues where it stopped.
"""

import argparse
import hashlib
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import dambreak_quasistatic  # noqa: E402
import dambreak_report  # noqa: E402
import hydrostatic_report  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
BINARY = Path(os.environ.get("SPHI", str(ROOT / "target" / "release" / "sphi")))

# δ+-SPH shifting for a free surface, with the volume relaxation (Tait cases)
SHIFT = ["sph.shifting=2.0", "sph.shifting_free_surface=delta-plus", "sph.shifting_volume_relaxation=0.01"]
NO_SHIFT = ["sph.shifting=0", "sph.shifting_volume_relaxation=0"]


# SPH-i as the stability study and the lattice consistency allow (docs/THEORY.md, "Lattice
# consistency of ∇φ_n", "Stability of the discrete SPH-i operators"): the quintic spline,
# whose ∇φ_1 is the closest to consistent at 19–40 neighbours (β − 1 = +1.0e-2 at N_n 21,
# −6.8e-3 at 40; Wendland C2's is −0.43 at 21), the lattice correction, particles moved
# with the smoothed velocity ũ (n ≥ 1 with dr/dt = u grows), φ_n blended into w where the
# support is truncated
SPHI = ["sph.fit=true", "sph.kernel=quintic-spline", "sph.lattice_correction=true", "sph.motion=smoothed",
        "sph.surface_fallback=0.9"]


def methods(shift, base_off):
    """The four methods from a case's shifting keys and the keys that turn its own off."""
    return {
        "n0": ["sph.order=0"] + base_off,
        "n0-shift": ["sph.order=0"] + shift,
        "n1-shift": SPHI + ["sph.order=1"] + shift,
        "n2-shift": SPHI + ["sph.order=2"] + shift,
        "sph-i": ["sph.scheme=sph-i"],
        # screening variants of the one configuration (docs/VALIDATION.md, "The gradient
        # correction at n = 1, with walls and a free surface")
        "sph-i-wn": ["sph.scheme=sph-i", "sph.wall_divergence=normal"],
        "sph-i-gc-nb": ["sph.scheme=sph-i", "sph.gradient_correction=true", "sph.wall_divergence=normal", "sph.shifting_velocity=neighbours"],
        "sph-i-gc-097": ["sph.scheme=sph-i", "sph.gradient_correction=true", "sph.gradient_correction_support=0.97", "sph.wall_divergence=normal", "sph.shifting_velocity=neighbours"],
        "sph-i-gc-fs": ["sph.scheme=sph-i", "sph.gradient_correction=true", "sph.gradient_correction_free_surface=true", "sph.wall_divergence=normal", "sph.shifting_velocity=neighbours"],
    }


def tg_errors(d):
    import taylor_green
    r = taylor_green.measure(d)
    return {"decay-rate error": abs(r["rate_err"]), "L1 speed error": r["l1"]}


def pw_errors(d):
    import periodic_wave
    r = periodic_wave.report(d)
    if "crest_last_vs_design" not in r or "phase_speed_error" not in r:
        return {}
    # the last period's crest against the stream-function wave's (the loss from the first
    # period, the measure of the ten-period runs, is dominated by the start over two periods)
    return {"crest error": abs(1 - r["crest_last_vs_design"]), "phase speed error": abs(r["phase_speed_error"])}


def tank_errors(d):
    p = hydrostatic_report.series(Path(d) / "probes.csv", "P")
    end = p[-1][0]
    late = [v for t, v in p if t >= 0.5 * end and math.isfinite(v)]
    return {"probe error": abs(sum(late) / len(late) / hydrostatic_report.EXACT - 1)} if late else {}


def dambreak_errors(d):
    r = dambreak_report.report(Path(d))
    out = {}
    if math.isfinite(r["front_speed_impact"]):
        out["front speed error"] = abs(r["front_speed_impact"] / 1.95 - 1)
    q = dambreak_quasistatic.measure(d)
    if q is not None:
        ratios = [b["ratio"] for b in q["bands"] if math.isfinite(b["ratio"])]
        if ratios:
            out["quasi-static wall pressure error"] = sum(abs(x - 1) for x in ratios) / len(ratios)
    return out


def wave_errors(d):
    s = json.loads((Path(d) / "summary.json").read_text())
    w = s.get("wave", {})
    out = {}
    g2 = w.get("gauges", {}).get("G2", {}).get("height_over_target")
    if g2 is not None:
        out["G2 height error"] = abs(g2 - 1)
    pw = (w.get("paddle_power") or {}).get("mean_over_linear_flux")
    if pw is not None:
        out["paddle power error"] = abs(pw - 1)
    return out


STEEP = ["initial.height=0.2"]
CASES = {
    "taylor-green": {
        "case": "taylor_green.toml",
        "methods": methods([], ["sph.shifting=0"]),
        "spacing": {"quick": [1 / 25, 1 / 50, 1 / 100], "full": [1 / 50, 1 / 100, 1 / 200]},
        "keys": {"quick": ["time.end=1.0"], "full": ["time.end=1.0"]},
        "label": lambda dx: f"{round(1 / dx)}²",
        "errors": tg_errors,
    },
    "periodic-wave": {
        "case": "periodic_wave.toml",
        # the method before the shifting: the bed's wall force, without which δ-SPH alone lost
        # particles through the bed (docs/VALIDATION.md)
        "methods": methods(SHIFT + ["boundary.force=none"],
                           NO_SHIFT + ["boundary.force=damped", "boundary.ks=1e4", "boundary.r0_spacings=1"]),
        "spacing": {"quick": [0.05, 0.04, 0.032], "full": [0.04, 0.02, 0.01]},  # whole spacings in L = 3.2 m
        # two periods (T = 1.614 s) quick, ten full
        "keys": {"quick": STEEP + ["time.end=3.23"], "full": STEEP + ["time.end=16.14"]},
        "label": lambda dx: f"H/Δx {0.2 / dx:.3g}",
        "errors": pw_errors,
    },
    "hydrostatic": {
        "case": "hydrostatic.toml",
        # the pressure equation: no volume relaxation (p does not follow ρ)
        "methods": methods(SHIFT[:2], ["sph.shifting=0"]),
        "spacing": {"quick": [0.03, 0.02, 0.01], "full": [0.02, 0.01, 0.005]},
        "keys": {"quick": ["time.end=3"], "full": ["time.end=15"]},
        "label": lambda dx: f"Δx {dx:g}",
        "errors": tank_errors,
    },
    "dambreak": {
        "case": "dambreak.toml",
        "methods": methods(SHIFT, NO_SHIFT),
        "spacing": {"quick": [0.04, 0.02, 0.01], "full": [0.02, 0.01, 0.005]},
        "keys": {"quick": ["time.end=1.0"], "full": ["time.end=1.7"]},
        "label": lambda dx: f"Δx {dx:g}",
        "errors": dambreak_errors,
    },
    "wave": {
        "case": "wave.toml",
        "methods": methods(SHIFT, NO_SHIFT),
        "spacing": {"quick": [0.04, 0.03, 0.02], "full": [0.02, 0.014, 0.01]},
        # four periods: two whole periods after the second enter the paddle's mean power
        "keys": {"quick": ["time.end=7.2"], "full": ["time.end=7.2"]},
        "label": lambda dx: f"Δx {dx:g}",
        "errors": wave_errors,
    },
}


def keys_of(case, method, dx, level):
    c = CASES[case]
    return c["methods"][method] + c["keys"][level] + [f"particles.spacing={dx!r}"]


def run(case, method, dx, level, d):
    keys = keys_of(case, method, dx, level)
    stamp = d / "accuracy_keys.json"
    # the keys and the case file's text: a run of an edited case is not reused
    mark = {"keys": keys, "case_sha256": hashlib.sha256((ROOT / "cases" / CASES[case]["case"]).read_bytes()).hexdigest()}
    if (d / "summary.json").exists() and stamp.exists() and json.loads(stamp.read_text()) == mark:
        s = json.loads((d / "summary.json").read_text())
        if s.get("status") != "running":
            return
    args = [str(BINARY), str(ROOT / "cases" / CASES[case]["case"]), "--quiet", "--overwrite", "--out", str(d)]
    for k in keys:
        args += ["--set", k]
    print("==", case, method, " ".join(keys), flush=True)
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    r = subprocess.run(args, capture_output=True, text=True, env=env)
    if r.returncode != 0:  # a failed run is a result: its summary says how it ended
        print(f"   {case} {method} {dx:g}: exit {r.returncode}: {r.stderr.strip()[-300:]}", flush=True)
    if (d / "summary.json").exists():
        stamp.write_text(json.dumps(mark))


def measure(case, d):
    s = json.loads((d / "summary.json").read_text())
    row = {"status": s.get("status"), "wall_s": s.get("wall_time_s"), "fluid": s.get("particles", {}).get("fluid"),
           "lost": s.get("fluid_particles_lost"), "steps": s.get("steps"), "simulated": s.get("simulated_time")}
    completed = str(row["status"]).startswith("completed")
    try:
        row["errors"] = CASES[case]["errors"](d) if completed else {}
    except Exception as e:  # noqa: BLE001 — a run the measure cannot read is reported as such
        row["errors"], row["measure_failed"] = {}, f"{type(e).__name__}: {e}"
    return row


def plot(case, rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    names = sorted({k for r in rows for k in r["errors"]})
    if not names:
        return
    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names), 4.2), squeeze=False)
    for ax, name in zip(axes[0], names):
        for m in CASES[case]["methods"]:
            pts = sorted((r["wall_s"], r["errors"][name], r["label"]) for r in rows if r["method"] == m and name in r["errors"])
            if not pts:
                continue
            line, = ax.plot([p[0] for p in pts], [max(p[1], 1e-5) for p in pts], "o-", label=m)
            for x, y, lab in pts:
                ax.annotate(lab, (x, max(y, 1e-5)), fontsize=7, textcoords="offset points", xytext=(3, 3), color=line.get_color())
            failed = [r for r in rows if r["method"] == m and not str(r["status"]).startswith("completed")]
            for r in failed:
                ax.plot([r["wall_s"]], [1.0], "x", color=line.get_color())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("wall time (s, one thread)")
        ax.set_ylabel(name)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{case}: error against cost (x at 1: the run failed)")
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=110)
    plt.close(fig)


def table(results):
    lines = ["| case | method | resolution | fluid | status | wall s | errors |", "|---|---|---|---|---|---|---|"]
    for case, rows in results.items():
        for r in rows:
            errs = ", ".join(f"{k} {100 * v:.2f}%" for k, v in r["errors"].items()) or r.get("measure_failed", "–")
            status = str(r["status"])[:60] + (f", {r['lost']} lost" if r.get("lost") else "")
            lines.append(f"| {case} | {r['method']} | {r['label']} | {r['fluid']} | {status} | {r['wall_s']:.0f} | {errs} |")
    return "\n".join(lines)


def compact(results, methods):
    """docs/VALIDATION.md's table: a row per case and resolution, a column per method with its
    errors (in the order of the case's measures) and wall time, or how it failed."""
    lines = ["| case | resolution | " + " | ".join(methods) + " |", "|---|---|" + "---|" * len(methods)]
    for case, rows in results.items():
        names = sorted({k for r in rows for k in r["errors"]})
        for label in dict.fromkeys(r["label"] for r in rows):
            cells = []
            for m in methods:
                r = next((r for r in rows if r["method"] == m and r["label"] == label), None)
                if r is None:
                    cells.append("–")
                elif not str(r["status"]).startswith("completed"):
                    cells.append(f"failed at t = {r['simulated']:.2f} s ({r['lost']} lost), {r['wall_s']:.0f} s")
                else:
                    e = " / ".join(f"{100 * r['errors'][k]:.2f}%" if k in r["errors"] else "–" for k in names)
                    cells.append(f"{e}, {r['wall_s']:.0f} s" + (f", {r['lost']} lost" if r.get("lost") else ""))
            lines.append(f"| {case} ({' / '.join(names)}) | {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--level", choices=["quick", "full"], default="quick")
    a.add_argument("--cases", default=",".join(CASES))
    a.add_argument("--methods", default="n0,n0-shift,n1-shift,n2-shift")
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--out", default=str(ROOT / "runs" / "validate" / "accuracy"))
    a.add_argument("--figures", default=str(ROOT / "docs" / "figures"))
    a.add_argument("--report-only", action="store_true")
    o = a.parse_args()
    cases = o.cases.split(",")
    for c in cases:
        if c not in CASES:
            a.error(f"unknown case {c!r} (known: {', '.join(CASES)})")
    ms = o.methods.split(",")
    out = Path(o.out) / o.level
    todo = [(c, m, dx, out / c / f"{m}_{dx:g}") for c in cases for dx in CASES[c]["spacing"][o.level] for m in ms
            if m in CASES[c]["methods"]]
    if not o.report_only:
        if not BINARY.exists():
            sys.exit(f"{BINARY} not built: cargo build --release")
        with ThreadPoolExecutor(max_workers=o.jobs) as ex:
            list(ex.map(lambda t: run(t[0], t[1], t[2], o.level, t[3]), todo))
    results = {}
    for c, m, dx, d in todo:
        if (d / "summary.json").exists():
            row = measure(c, d)
            row.update(method=m, dx=dx, label=CASES[c]["label"](dx))
            results.setdefault(c, []).append(row)
    for c, rows in results.items():
        plot(c, rows, Path(o.figures) / f"accuracy_{c}{'' if o.level == 'full' else '_quick'}.png")
    text = compact(results, ms) + "\n\n" + table(results)
    out.mkdir(parents=True, exist_ok=True)
    print(text)
    (out / "accuracy.md").write_text(text + "\n")
    (out / "results.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
