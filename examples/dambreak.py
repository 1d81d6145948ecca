"""Run the dam break of thesis 8.2 from Python and plot a snapshot coloured by the turbulent
kinetic energy k̃ (4.17), with the wall-pressure sensor against time.

    python examples/dambreak.py [END_TIME] [OUT_DIR] [SPACING]
    (defaults: 1.1 s, runs/dambreak_py, the case's Δx = 0.01 m)

At t = 1.1 s the backward plunging jet falls onto the flow (thesis Fig 8.6c). The default
resolution (Δx = 0.01 m) takes about 2 minutes on 2 cores to 1.1 s; a coarser SPACING is a
quick look (0.03 m: 200 particles, the column's collapse in seconds).
"""

import sys
from pathlib import Path

import sphi
import sphi.plot

ROOT = Path(__file__).resolve().parent.parent


def main(end=1.1, out="runs/dambreak_py", spacing=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    case = sphi.Case.from_toml(ROOT / "cases" / "dambreak.toml").set("time.end", end)
    if spacing is not None:
        case.set("particles.spacing", spacing)
    result = sphi.run(case, out=out, overwrite=True)
    fig, ax = plt.subplots(2, 1, figsize=(10, 7))
    sphi.plot.snapshot(result, -1, field="tke", ax=ax[0], cmap="viridis")
    ax[0].set_title(f"k̃ (m²/s²) at t = {result.snapshot(-1)['time']:.3f} s")
    ax[0].set_xlim(-0.05, 1.65)
    ax[0].set_ylim(-0.05, 0.65)
    p = result.probes
    ax[1].plot(p["tstar"], p["P_star"])
    ax[1].set_xlabel("t √(g/H)")
    ax[1].set_ylabel("P / ρ0 g H")
    ax[1].set_title("pressure sensor on the right wall")
    png = Path(out) / "dambreak_tke.png"
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    tke = result.energy["tke"]
    print(f"Σ m k̃ at t = {result.energy['time'][-1]:.3f} s: {tke[-1]:.3e} J/m; figure {png}")
    return result, png


if __name__ == "__main__":
    a = sys.argv[1:]
    main(float(a[0]) if a else 1.1, a[1] if len(a) > 1 else "runs/dambreak_py", float(a[2]) if len(a) > 2 else None)
