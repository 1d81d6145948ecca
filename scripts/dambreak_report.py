"""Summarise dam-break runs (thesis 8.2) against the acceptance figures of docs/VALIDATION.md.

    python3 scripts/dambreak_report.py RUN_DIR [RUN_DIR ...]

Needs the probes of cases/dambreak.toml (P on the right wall, P0 at its foot, front) and
output.reference_length = H. Standard library only. For each run:
* front speed before impact: least-squares slope of the front position over
  t√(g/H) ∈ [1.2, 2.0], in units of √(gH) (thesis: 1.95);
* front speed just before impact (the thesis's U_max, read off Fig 8.9a "just before
  impact"): the slope over the last 0.25 t√(g/H) before the front reaches the wall (the
  front accelerates all the way, so this is also its largest speed);
* impact: the first t√(g/H) at which P > 0.1 ρ0 g H (acceptance 2.3–2.6), and when the
  front reaches the wall;
* the second pressure peak: the largest P over t√(g/H) ∈ [4.5, 7.5] and its time
  (acceptance 5.5–6.5);
* P0 max / (ρ0 g H) (acceptance within 20% of 2.67): the point probe's raw maximum (the
  first contact's one-particle spike, docs/VALIDATION.md), and the maximum of P0s, the wall
  pressure averaged over a 0.03 m sensor at the corner (where the case has it);
  scripts/dambreak_corner.py gives P0's maximum after the first-contact phase;
* the wall time, steps and particles.
"""

import csv
import json
import math
import sys
from pathlib import Path


def rows(path):
    with open(path) as fh:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def slope(ts, xs):
    n = len(ts)
    mt, mx = sum(ts) / n, sum(xs) / n
    return sum((t - mt) * (x - mx) for t, x in zip(ts, xs)) / sum((t - mt) ** 2 for t in ts)


def report(run: Path) -> dict:
    s = json.loads((run / "summary.json").read_text())
    case = (run / "case.toml").read_text()  # the resolved case, written by sphi
    p = rows(run / "probes.csv")
    if "tstar" not in p[0]:
        raise SystemExit(f"{run}: probes.csv has no tstar column (output.reference_length unset)")
    # the right wall: the largest x of the tank polyline (cases/dambreak.toml: 1.6 m)
    wall_x = max(float(v) for v in case.split("points = [[", 1)[1].split("]]", 1)[0].replace("[", "").replace("]", "").split(",")[0::2])
    win = [(r["tstar"], r["front_star"]) for r in p if 1.2 <= r["tstar"] <= 2.0 and math.isfinite(r["front_star"])]
    speed = slope([t for t, _ in win], [x for _, x in win]) if len(win) > 2 else float("nan")
    impact = next((r["tstar"] for r in p if r["P_star"] > 0.1), float("nan"))
    # "at the wall": within 1.1 spacings of it (the front particle cannot get closer)
    reach = next((r["tstar"] for r in p if r["front"] >= wall_x - 1.1 * s["dx"]), float("nan"))
    last = [(r["tstar"], r["front_star"]) for r in p if reach - 0.25 <= r["tstar"] < reach and math.isfinite(r["front_star"])]
    speed_impact = slope([t for t, _ in last], [x for _, x in last]) if len(last) > 2 else float("nan")
    late = [(r["P_star"], r["tstar"]) for r in p if 4.5 <= r["tstar"] <= 7.5]
    peak2, t2 = max(late) if late else (float("nan"), float("nan"))
    first = [(r["P_star"], r["tstar"]) for r in p if r["tstar"] < 4.5]
    peak1, t1 = max(first) if first else (float("nan"), float("nan"))
    p0 = [r["P0_star"] for r in p if math.isfinite(r["P0_star"])]
    p0s = [r["P0s_star"] for r in p if "P0s_star" in r and math.isfinite(r["P0s_star"])]
    return {
        "run": run.name,
        "status": s["status"],
        "order": s["order"],
        "particles": sum(s["particles"].values()),
        "fluid": s["particles"]["fluid"] + (s.get("fluid_particles_lost") or 0),
        "boundary": s["particles"]["fixed-boundary"] + s["particles"]["moving-boundary"],
        "steps": s["steps"],
        "wall_time_s": s["wall_time_s"],
        "threads": s["threads"],
        "tstar_end": p[-1]["tstar"],
        "front_speed": speed,
        "front_speed_impact": speed_impact,
        "impact_tstar": impact,
        "front_at_wall_tstar": reach,
        "first_peak": (peak1, t1),
        "second_peak": (peak2, t2),
        "p0_max": max(p0) if p0 else float("nan"),
        "p0s_max": max(p0s) if p0s else float("nan"),
        "lost": s.get("fluid_particles_lost"),
    }


def main(argv):
    for d in argv:
        r = report(Path(d))
        ok = lambda c: "yes" if c else "NO"
        print(f"### {r['run']}: order {r['order']}, {r['particles']} particles, status {r['status']}, "
              f"{r['steps']} steps in {r['wall_time_s']:.0f} s on {r['threads']} threads (to t√(g/H) = {r['tstar_end']:.2f})")
        print(f"- front speed over t√(g/H) 1.2–2.0: {r['front_speed']:.3f} √(gH) (thesis 1.95; within 5%: {ok(abs(r['front_speed'] / 1.95 - 1) < 0.05)})")
        print(f"- front speed over the 0.25 t√(g/H) before the wall: {r['front_speed_impact']:.3f} √(gH) (within 5% of 1.95: {ok(abs(r['front_speed_impact'] / 1.95 - 1) < 0.05)})")
        print(f"- impact (P > 0.1 ρ0gH) at t√(g/H) = {r['impact_tstar']:.3f} (2.3–2.6: {ok(2.3 <= r['impact_tstar'] <= 2.6)}); front at the wall at {r['front_at_wall_tstar']:.3f}")
        print(f"- first peak P/ρ0gH = {r['first_peak'][0]:.3f} at {r['first_peak'][1]:.3f}")
        print(f"- second peak P/ρ0gH = {r['second_peak'][0]:.3f} at t√(g/H) = {r['second_peak'][1]:.3f} (5.5–6.5: {ok(5.5 <= r['second_peak'][1] <= 6.5)})")
        print(f"- P0 max / ρ0gH = {r['p0_max']:.3f}, the raw point probe (2.67 ± 20%: {ok(abs(r['p0_max'] / 2.67 - 1) < 0.2)})")
        print(f"- P0s max / ρ0gH = {r['p0s_max']:.3f}, over the 0.03 m sensor (2.67 ± 20%: {ok(abs(r['p0s_max'] / 2.67 - 1) < 0.2)})")
        print(f"- fluid particles lost: {r['lost']}")
        print()


if __name__ == "__main__":
    main(sys.argv[1:] or ["runs/dambreak"])
