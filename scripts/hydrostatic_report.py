"""Summarise hydrostatic-tank runs (thesis 8.1) for docs/VALIDATION.md.

    python3 scripts/hydrostatic_report.py RUN_DIR [RUN_DIR ...]

For each run: the probe's mean and standard deviation over 10-15 s against
ρ0 g (h0 − y) = 2354.4 Pa, particles lost, the kinetic energy at 1, 5, 10, 15 s, and how
the run ended. Standard library only.
"""

import csv
import json
import math
import sys
from pathlib import Path

EXACT = 2354.4


def series(path, col):
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    return [(float(r["time"]), float(r[col])) for r in rows]


def report(run: Path) -> str:
    s = json.loads((run / "summary.json").read_text())
    p = series(run / "probes.csv", "P")
    ke = series(run / "energy.csv", "kinetic")
    late = [v for t, v in p if 10.0 <= t <= 15.0 and math.isfinite(v)]
    lines = [f"### {run.name}: order {s['order']}, kernel {s['kernel']}, status: {s['status']}"]
    lines.append(f"- simulated {s['simulated_time']:.3f} s in {s['steps']} steps, {s['wall_time_s']:.0f} s wall "
                 f"({s['particle_steps_per_s']:.3g} particle-steps/s, {s['threads']} threads)")
    lines.append(f"- fluid particles lost: {s['fluid_particles_lost']}")
    if late:
        mean = sum(late) / len(late)
        std = math.sqrt(sum((v - mean) ** 2 for v in late) / len(late))
        lines.append(f"- probe P over 10-15 s: mean {mean:.1f} Pa ({100 * (mean / EXACT - 1):+.2f}% of {EXACT}), "
                     f"std {std:.2f} Pa ({100 * std / mean:.3f}% of the mean)")
    else:
        lines.append("- probe P: the run did not reach 10 s")
    end = p[-1][0] if p else 0.0
    tail = [v for t, v in p if end - 2.0 <= t <= end and math.isfinite(v)]
    if tail and end >= 3.0:
        mean = sum(tail) / len(tail)
        std = math.sqrt(sum((v - mean) ** 2 for v in tail) / len(tail))
        lines.append(f"- probe P over the last 2 s ({end - 2:.1f}-{end:.1f} s): mean {mean:.1f} Pa "
                     f"({100 * (mean / EXACT - 1):+.2f}%), std {std:.2f} Pa ({100 * std / mean:.3f}%)")
    marks = []
    for t0 in (0.5, 1, 2, 5, 10, 15):
        near = [v for t, v in ke if abs(t - t0) < 0.006]
        if near:
            marks.append(f"{t0:g} s: {near[0]:.3g} J")
    lines.append("- kinetic energy " + ", ".join(marks))
    return "\n".join(lines)


if __name__ == "__main__":
    for d in sys.argv[1:]:
        d = Path(d)
        if (d / "summary.json").exists():
            print(report(d))
            print()
        else:
            print(f"### {d.name}: no summary.json")
