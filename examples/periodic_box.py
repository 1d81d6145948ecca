"""A periodic box with a user-defined velocity field: a decaying shear wave
u = U sin(2πy/L), whose kinetic energy falls as exp(−2νk²t), k = 2π/L (an exact solution of
the Navier–Stokes equations), and optionally the Taylor–Green vortex
u = −U cos kx sin ky, v = U sin kx cos ky, p = −ρU²/4 (cos 2kx + cos 2ky), whose kinetic
energy falls as exp(−4νk²t).

    python examples/periodic_box.py [END_TIME] [OUT_DIR] [--taylor-green] [--order N] [--particles N]
    (defaults: 1 s, runs/periodic_box, 40 particles per side)

Measured (40 × 40 particles, Re = UL/ν = 100, c = 10U, Wendland C2, N_n = 21):
* shear wave, n = 0: E(1 s)/E(0) = 0.481 against 0.454 (the discrete viscosity is 7% low at
  this resolution); n = 1 with shifting 0.449. At 20 × 20 (`--particles 20`, seconds) the
  decay rate is 12% below 2νk².
* Taylor–Green, n = 0 with particle shifting: E(1 s)/E(0) = 0.083 against 0.206 (vortex amplitude 0.26
  against 0.45). The vortex's stagnation
  points stretch the Lagrangian particle arrangement by e^{kUt}; standard SPH is known to
  lose this flow to particle disorder (the reason for shifting and transport-velocity
  schemes), and sphi does too (docs/VALIDATION.md, "Periodic box").
"""

import argparse
from pathlib import Path

import numpy as np

import sphi

L, U, NU, RHO0 = 1.0, 1.0, 0.01, 1000.0
K = 2 * np.pi / L


def box(end, order, shifting, n=40):
    return sphi.Case.from_dict({
        "name": "periodic_box",
        "domain": {"min": [0.0, 0.0], "max": [L, L], "periodic": [True, True]},
        "particles": {"spacing": L / n},
        "fluid": [{"min": [0.0, 0.0], "max": [L, L]}],
        "physics": {"rho0": RHO0, "c": 10 * U, "nu": NU, "gravity": [0.0, 0.0]},
        "sph": {"kernel": "wendland-c2", "neighbours": 21, "order": order, "shifting": shifting},
        "pressure": {"model": "tait"},
        "time": {"end": end, "cfl": 0.2},
        "output": {"probe_every": end / 100, "snapshot_every": end / 4},
    })


def main(end=1.0, out="runs/periodic_box", taylor_green=False, order=0, n=40):
    case = box(end, order, 2.0 if (taylor_green or order > 0) else 0.0, n)
    xy = case.particles()["position"]
    x, y = xy[:, 0], xy[:, 1]
    if taylor_green:
        case.set_initial(u=-U * np.cos(K * x) * np.sin(K * y), v=U * np.sin(K * x) * np.cos(K * y),
                         p=-RHO0 * U**2 / 4 * (np.cos(2 * K * x) + np.cos(2 * K * y)))
    else:
        case.set_initial(u=U * np.sin(K * y))
    result = sphi.run(case, out=out, progress=False, overwrite=True)
    t, ke = result.energy["time"], result.energy["kinetic"]
    # ∇²u = −k²u for the shear wave, −2k²u for the vortex; E ∝ u²
    exact = ke[0] * np.exp(-(4 if taylor_green else 2) * NU * K**2 * t)
    print(f"{'Taylor–Green' if taylor_green else 'shear wave'}, n = {order}: "
          f"E({t[-1]:.2f} s)/E(0) = {ke[-1] / ke[0]:.4f}, exact {exact[-1] / ke[0]:.4f}")
    png = None
    try:
        import matplotlib
    except ImportError:
        print("(matplotlib is not installed: no figure)")
        return result, png, ke, exact
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, ke / ke[0], label=f"sphi, n = {order}")
    ax.plot(t, exact / ke[0], "k--", label="exact")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("E / E(0)")
    ax.set_title("Taylor–Green vortex" if taylor_green else "decaying shear wave")
    ax.legend()
    png = Path(out) / "kinetic_energy.png"
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    print(f"figure {png}")
    return result, png, ke, exact


if __name__ == "__main__":
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("end", nargs="?", type=float, default=1.0)
    a.add_argument("out", nargs="?", default="runs/periodic_box")
    a.add_argument("--taylor-green", action="store_true")
    a.add_argument("--order", type=int, default=0)
    a.add_argument("--particles", type=int, default=40, help="particles per side of the box")
    args = a.parse_args()
    main(args.end, args.out, args.taylor_green, args.order, args.particles)
