"""The golden-results gate: every shipped case (and variants that reach the other method
keys) run for a few hundred steps at 1 and 2 threads; the SHA-256 of probes.csv, energy.csv
and of the contents of particles.h5 (every snapshot's datasets and time/step, in name
order: the file's own bytes hold HDF5 timestamps) are compared with scripts/golden.json.

    .venv/bin/python scripts/golden.py            # check (exit 1 on any difference)
    .venv/bin/python scripts/golden.py --record   # write scripts/golden.json
    .venv/bin/python scripts/golden.py --only dambreak,hydrostatic

A refactoring must leave every hash unchanged; a change meant to move results re-records
them and says which figures moved. 1 and 2 threads must agree bit for bit in every run.
Needs the release binary (cargo build --release) and h5py (the .venv of scripts/test).
"""

import argparse
import csv
import hashlib
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "scripts" / "golden.json"

# SPH-i keys of scripts/dambreak_validate.py
SPHI_I = ["pressure.model=equation", "sph.kernel=quintic-spline", "sph.neighbours=19", "sph.lattice_correction=true",
          "sph.surface_fallback=0.9", "sph.shifting=2.0"]

# cases/dambreak.toml's method before it shipped δ+ shifting (2026-12-25): the variants of
# the dam break keep the method they were recorded with
DB_UNSHIFTED = ["sph.shifting=0", "sph.shifting_free_surface=completeness", "sph.shifting_volume_relaxation=0"]

# name: (case file, overrides); each end time gives 100–300 steps
RUNS = {
    "bench_dambreak": ("bench_dambreak", ["time.end=0.002"]),
    "dambreak": ("dambreak", ["time.end=0.025"]),
    # the dam break's δ-SPH without shifting: "dambreak" as recorded before the case shipped δ+
    "dambreak_delta_sph": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED),
    "hydrostatic": ("hydrostatic", ["time.end=0.035"]),
    "wave": ("wave", ["time.end=0.06"]),
    "wave_case1": ("wave_case1", ["time.end=0.01"]),
    "wave_case2": ("wave_case2", ["time.end=0.01"]),
    "wave_case3": ("wave_case3", ["time.end=0.01"]),
    "wetbed_d005": ("wetbed_d005", ["time.end=0.008"]),
    "wetbed_d015": ("wetbed_d015", ["time.end=0.01"]),
    "wetbed_d058": ("wetbed_d058", ["time.end=0.012"]),
    "wetbed_d070": ("wetbed_d070", ["time.end=0.012"]),
    # variants: every method key the shipped cases leave at one value
    "dambreak_sphi1_cons": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED + SPHI_I + ["sph.order=1", "sph.divergence=defiltered"]),
    "dambreak_sphi2": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED + SPHI_I + ["sph.order=2", "pressure.clamp_tension=true"]),
    "dambreak_les": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED + ["viscosity.smagorinsky=0.12", "viscosity.artificial=0.0",
                                  "pressure.model=linear", "sph.neighbour_search=kd-tree", "sph.neighbour_skin=0"]),
    "dambreak_walls": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED + ["boundary.force=lennard-jones", "boundary.strength=5.0",
                                    "boundary.pressure=none", "boundary.layout=rows", "viscosity.artificial_all_pairs=true",
                                    "viscosity.artificial_walls=true", "particles.reorder_every=0"]),
    "dambreak_mk": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED + ["boundary.force=monaghan-kajtar", "boundary.strength=2.0",
                                 "sph.fit=false", "pressure.hydrostatic_diffusion=false", "sph.shifting=1.0"]),
    "hydrostatic_sphi1": ("hydrostatic", ["time.end=0.035", "sph.order=1"]),
    "hydrostatic_min": ("hydrostatic", ["time.end=0.035", "sph.order=1", "sph.surface_fallback_pair=min", "sph.motion=defiltered",
                                        "pressure.diffusion=false", "boundary.force=damped",
                                        "physics.body_force=[0.1, 0.0]", "physics.body_force_table=[[0.0, 0.0, 0.0], [0.03, 0.5, 0.0]]"]),
    "hydrostatic_n0_pressure": ("hydrostatic", ["time.end=0.035", "sph.order=0", "sph.kernel=wendland-c2",
                                                "sph.neighbours=21", "pressure.delta=0.0", "physics.nu=1e-3"]),
    "periodic_tg": (None, []),
    # the shipped Taylor–Green case (gradient correction, Morris de-filtered, shifting at
    # max|u|); the same with Morris's raw term (the case until 2026-12-24), and
    # SPH-i n = 1 on that (Morris with w at n = 1)
    "taylor_green": ("taylor_green", ["time.end=0.05", "particles.spacing=0.025"]),
    "taylor_green_raw": ("taylor_green", ["time.end=0.05", "particles.spacing=0.025", "viscosity.defilter=false"]),
    "taylor_green_sphi1": ("taylor_green", ["time.end=0.05", "particles.spacing=0.025", "sph.fit=true", "sph.order=1",
                                            "sph.lattice_correction=true", "sph.motion=smoothed", "viscosity.defilter=false"]),
    # Morris's term normalised by its moment (the 3D Beltrami case's; 2D here)
    "taylor_green_normalised": ("taylor_green", ["time.end=0.05", "particles.spacing=0.025", "viscosity.defilter=false",
                                                 "viscosity.normalise=true"]),
    # δ-SPH in Antuono et al.'s form with the de-filtered, normalised Morris term (the two
    # fields of the pass before the DIT in one loop), and at a free surface and walls
    "taylor_green_antuono": ("taylor_green", ["time.end=0.05", "particles.spacing=0.025", "pressure.delta_gradients=true",
                                              "viscosity.normalise=true"]),
    "dambreak_antuono": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED + ["pressure.delta_gradients=true"]),
    # the gradient correction at a free surface and walls (left out below the full-support
    # completeness and where a wall particle is in the support)
    "dambreak_sphi1_gc": ("dambreak", ["time.end=0.025"] + DB_UNSHIFTED + SPHI_I + ["sph.order=1", "sph.divergence=defiltered",
                                                                      "sph.gradient_correction=true"]),
    "periodic_wave": ("periodic_wave", ["time.end=0.03"]),
}

# a periodic Taylor–Green box (no shipped case yet): periodic axes, viscosity, initial fields
TG_N = 24


def periodic_case(out):
    out.mkdir(parents=True, exist_ok=True)
    L, U = 1.0, 1.0
    dx = L / TG_N
    xs = (np.arange(TG_N) + 0.5) * dx
    rows = []
    for y in xs:
        for x in xs:
            k = 2 * math.pi / L
            rows.append((-U * math.cos(k * x) * math.sin(k * y), U * math.sin(k * x) * math.cos(k * y),
                         -0.25 * 1000.0 * U * U * (math.cos(2 * k * x) + math.cos(2 * k * y))))
    with open(out / "tg.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["u", "v", "p"])
        for r in rows:
            w.writerow([repr(v) for v in r])
    case = f"""name = "periodic_tg"
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = [true, true]
[particles]
spacing = {dx!r}
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.0]
initial_pressure = "zero"
[physics]
c = 10.0
nu = 0.01
gravity = [0.0, 0.0]
[sph]
kernel = "wendland-c2"
neighbours = 21
order = 1
shifting = 2.0
[pressure]
model = "tait"
[time]
end = 0.15
cfl = 0.2
[initial]
file = "tg.csv"
[[probe]]
name = "P"
kind = "point"
at = [0.25, 0.25]
"""
    (out / "tg.toml").write_text(case)
    return out / "tg.toml"


def content_hash(h5path):
    h = hashlib.sha256()
    with h5py.File(h5path, "r") as f:
        for g in sorted(k for k in f.keys() if k.startswith("snapshot_")):
            grp = f[g]
            h.update(g.encode())
            h.update(np.float64(grp.attrs["time"]).tobytes())
            h.update(np.uint64(grp.attrs["step"]).tobytes())
            for d in sorted(grp.keys()):
                a = grp[d][()]
                h.update(d.encode())
                h.update(str(a.dtype).encode() + str(a.shape).encode())
                h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def file_hash(p):
    return hashlib.sha256(p.read_bytes()).hexdigest()


def run_one(name, threads, work):
    case, sets = RUNS[name]
    out = work / f"{name}-t{threads}"
    if case is None:
        path = periodic_case(work / f"{name}-input")
    else:
        path = ROOT / "cases" / f"{case}.toml"
    args = [str(ROOT / "target/release/sphi"), str(path), "--quiet", "--overwrite", "--out", str(out)]
    for s in sets + ["output.snapshot_every=1e9"]:
        args += ["--set", s]
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    r = subprocess.run(args, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        return {"error": r.stderr.strip()[-300:]}
    summary = json.loads((out / "summary.json").read_text())
    return {
        "steps": summary["steps"],
        "probes.csv": file_hash(out / "probes.csv"),
        "energy.csv": file_hash(out / "energy.csv"),
        "particles.h5": content_hash(out / "particles.h5"),
    }


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--record", action="store_true")
    a.add_argument("--only", default=",".join(RUNS))
    a.add_argument("--work", default=str(ROOT / "runs" / "golden"))
    args = a.parse_args()
    names = [n for n in args.only.split(",") if n]
    work = Path(args.work)
    golden = json.loads(GOLDEN.read_text()) if GOLDEN.exists() else {}
    bad = 0
    for name in names:
        r1 = run_one(name, 1, work)
        r2 = run_one(name, 2, work)
        same_threads = r1 == r2
        if args.record:
            golden[name] = r1
            status = "recorded"
        else:
            status = "same" if golden.get(name) == r1 else "DIFFERS"
        if not same_threads:
            status += ", 1 vs 2 threads DIFFER"
        if "DIFF" in status or "error" in r1:
            bad += 1
        print(f"{name:26s} steps {r1.get('steps', '-')!s:>5}  {status}" + (f"  {r1['error']}" if "error" in r1 else ""), flush=True)
    if args.record:
        GOLDEN.write_text(json.dumps(golden, indent=1, sort_keys=True) + "\n")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
