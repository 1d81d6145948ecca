"""Run the hydrostatic tank (thesis 8.1) from Python and plot the probe pressure against
ρ0 g (h0 − y) = 2354.4 Pa, the kinetic energy and the last pressure field.

    python examples/hydrostatic.py [END_TIME] [OUT_DIR] [SPACING]
    (defaults: 1 s, runs/hydrostatic_py, the case's Δx = 0.01 m)

Started with p = 0 (8.1), the probe oscillates about ρ0 g (h0 − y) with the column's acoustic
period 4 h0/c = 0.07 s until the diffusion damps it (over seconds; docs/VALIDATION.md). A coarser
SPACING is a quick look (0.03 m: 340 particles).
"""

import sys
from pathlib import Path

import sphi
import sphi.plot

ROOT = Path(__file__).resolve().parent.parent


def main(end=1.0, out="runs/hydrostatic_py", spacing=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    case = sphi.Case.from_toml(ROOT / "cases" / "hydrostatic.toml").set("time.end", end)
    if spacing is not None:
        case.set("particles.spacing", spacing)
    result = sphi.run(case, out=out, overwrite=True)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    sphi.plot.probe(result, "P", reference=([0, end], [2354.4, 2354.4]), reference_label="ρ0 g (h0 − y)", ax=ax[0])
    ax[0].set_ylabel("p (Pa)")
    sphi.plot.energy(result, ax=ax[1])
    sphi.plot.snapshot(result, -1, field="pressure", ax=ax[2])
    png = Path(out) / "hydrostatic.png"
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    print(f"probe P at t = {result.probes['time'][-1]:.3f} s: {result.probes['P'][-1]:.1f} Pa; figure {png}")
    return result, png


if __name__ == "__main__":
    a = sys.argv[1:]
    main(float(a[0]) if a else 1.0, a[1] if len(a) > 1 else "runs/hydrostatic_py", float(a[2]) if len(a) > 2 else None)
