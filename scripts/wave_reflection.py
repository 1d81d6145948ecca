"""Incident and reflected waves from three or more gauges on the flat bed of a flume run
(least squares per harmonic, Mansard & Funke 1980, Proc. 17th ICCE): how much of a gauge's
wave height is the wave the paddle made, and how much the beach sent back?
(docs/VALIDATION.md, "Waves", case 2.)

    .venv/bin/python scripts/wave_reflection.py RUN_DIR [--gauges G1 G2 G3] [--at G2]
        [--harmonics 6] [--wavelength L]

For each whole period k ≥ 2 of the piston (as summary.json's gauge heights), each harmonic
n ω of η at the gauges is fitted by an incident wave e^{i(n k x − n ω t)} and a reflected one
e^{i(−n k x − n ω t)}. k = 2π/L with L the wavelength of the steady nonlinear wave of the
case's T, h0, H (sphi.stream_wave; `--wavelength` to give another): the harmonics of a
steady wave are bound to it and travel at its celerity. (A reflected wave's harmonics are
partly free waves with their own wavenumbers: the misfit printed per harmonic says how
well the two-wave model fits.) Prints per period and harmonic the incident and reflected
amplitudes against the designed wave's, the reflection coefficient, and the height of the
incident wave rebuilt from its harmonics at the gauge `--at`.
"""

import argparse
import sys
import tomllib
from pathlib import Path

import numpy as np


def harmonic(t, eta, period, n):
    """Complex amplitude A of η's harmonic n over one whole period: η ≈ Re(A e^{−i n ω t})."""
    om = 2.0 * np.pi / period
    return 2.0 * np.mean((eta - eta.mean()) * np.exp(1j * n * om * t)) if n > 0 else eta.mean()


def separate(amplitudes, xs, kn):
    """Incident and reflected complex amplitudes (a_I, a_R) of one harmonic from its
    amplitudes at gauges xs, A(x) = a_I e^{i kn x} + a_R e^{−i kn x}, by least squares; also
    the largest misfit relative to the mean |A| and the condition number of the fit (large
    when every gauge spacing is near a multiple of half the harmonic's wavelength)."""
    xs = np.asarray(xs, float)
    m = np.stack([np.exp(1j * kn * xs), np.exp(-1j * kn * xs)], axis=1)
    a = np.asarray(amplitudes)
    sol = np.linalg.lstsq(m, a, rcond=None)[0]
    misfit = np.abs(m @ sol - a).max() / np.abs(a).mean()
    return sol[0], sol[1], misfit, np.linalg.cond(m)


def incident_height(incident, k, x, period, samples=4000):
    """Crest-to-trough height at x of the incident wave Σ_n Re(a_n e^{i(n k x − n ω t)})."""
    om = 2.0 * np.pi / period
    t = np.linspace(0.0, period, samples, endpoint=False)
    eta = sum((a * np.exp(1j * n * (k * x - om * t))).real for n, a in enumerate(incident, start=1))
    return eta.max() - eta.min()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--gauges", nargs="+", default=["G1", "G2", "G3"])
    ap.add_argument("--at", default="G2")
    ap.add_argument("--harmonics", type=int, default=6)
    ap.add_argument("--wavelength", type=float)
    a = ap.parse_args(argv)
    case = tomllib.loads((a.run / "case.toml").read_text())
    piston = next(w["motion"] for w in case["wall"] if w.get("motion", {}).get("kind") == "piston")
    period, height, depth = piston["period"], piston["height"], case["flume"]["depth"]
    x = {p["name"]: p["x"] for p in case.get("probe", []) if p.get("kind") == "gauge"}
    missing = [g for g in a.gauges + [a.at] if g not in x]
    if missing or len(a.gauges) < 2:
        sys.exit(f"need two or more gauges of the case (it has {sorted(x)}; not found: {missing})")
    import sphi

    wave = sphi.stream_wave(period, depth, height)
    k = 2.0 * np.pi / a.wavelength if a.wavelength else wave.k
    design = np.asarray(wave.coefficients)[1 : a.harmonics + 1]  # η = Σ e_n cos(n k X)
    d = np.genfromtxt(a.run / "probes.csv", delimiter=",", names=True)
    t = d["time"]
    print(f"{a.run}: T = {period} s, H = {height} m, L = {2 * np.pi / k:.4f} m, gauges {a.gauges} at {[x[g] for g in a.gauges]} m")
    kk = 2
    while (kk + 1) * period <= t[-1] + 1e-9:
        m = (t >= kk * period - 1e-9) & (t < (kk + 1) * period - 1e-9)
        incident = []
        span = {g: np.ptp(d[g][m]) for g in a.gauges}
        late = [g for g in a.gauges if span[g] < 0.5 * max(span.values())]
        if late:
            # a gauge the wave train has not reached for the whole period: no fit
            print(f"period [{kk * period:.2f}, {(kk + 1) * period:.2f}] s: skipped, {late} read less than half the others' height (the wave has not reached them yet)")
            kk += 1
            continue
        print(f"period [{kk * period:.2f}, {(kk + 1) * period:.2f}] s (amplitudes / H):")
        for n in range(1, a.harmonics + 1):
            amps = [harmonic(t[m], d[g][m], period, n) for g in a.gauges]
            ai, ar, mis, cond = separate(amps, [x[g] for g in a.gauges], n * k)
            incident.append(ai)
            warn = f" — ill-conditioned (condition {cond:.0f}): the gauges are about half a wavelength apart" if cond > 10 else ""
            print(f"  n = {n}: incident {abs(ai) / height:.3f} (designed {abs(design[n - 1]) / height:.3f}), reflected {abs(ar) / height:.3f}, K_r {abs(ar) / abs(ai):.2f}, misfit {mis:.2f}{warn}")
        hi = incident_height(incident, k, x[a.at], period)
        hd = incident_height(design, 0.0, 0.0, period)
        print(f"  incident height at {a.at}: {hi / height:.3f} H (the designed wave's first {a.harmonics} harmonics: {hd / height:.3f} H)")
        kk += 1


if __name__ == "__main__":
    main()
