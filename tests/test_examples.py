"""Every example script runs at a tiny size and computes what it promises. Each check is
against physics or mathematics known without sphi (hydrostatics, the column's acoustic period,
the dam break's front speed and energy budget, the shear wave's viscous decay, linear wave
theory, the kernels' formulas and the deconvolution's moment conditions), with the tolerance
the coarse resolution needs and the value measured at it."""

import math
import runpy
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
G = 9.81


def example(name):
    return runpy.run_path(str(ROOT / "examples" / name))


def is_png(p):
    data = Path(p).read_bytes()
    return data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


# ---------------------------------------------------------------------------- hydrostatic


def test_hydrostatic_example_oscillates_about_the_hydrostatic_pressure(tmp_path):
    """cases/hydrostatic.toml (standard SPH) at Δx = 0.03 m to 0.25 s (3.5 acoustic periods).
    Started with p = 0, the probe at y = 0.06 m swings by ±70% about ρ0 g (h0 − y) = 2354.4 Pa
    with the period of the column's quarter-wave mode, 4 h0/c (c = u_ref/Ma = 17.155 m/s):
    fitted p(t) = a + b cos ωt + c sin ωt, a is within 5% of ρ0 g (h0 − y) (measured −2.6%),
    and 2π/ω is that of a column between 4 h0/c = 0.0700 s and 4 (h0 + Δx)/c = 0.0770 s: the
    discrete column's ends (the wall's particles, the truncated support at the top) are
    placed to within a spacing. Measured 0.0760 s; 0.0734 s at Δx = 0.02 and 0.0722 s at
    0.015 (+8.6%, +4.9%, +3.2%: first order, an end offset of 0.9 Δx); SPH-i n = 1 0.0712 s
    at 0.03 (2026-12-21)."""
    pytest.importorskip("matplotlib")
    result, png = example("hydrostatic.py")["main"](0.25, str(tmp_path / "hs"), 0.03)
    s = result.summary
    assert s["status"] == "completed" and s["fluid_particles_lost"] == 0
    assert is_png(png)
    p = result.probes
    t, P = np.asarray(p["time"]), np.asarray(p["P"])
    assert t[-1] == pytest.approx(0.25, abs=0.01)
    hydro = 1000.0 * G * (0.3 - 0.06)
    keep = t >= 0.025  # after the first compression
    best = None
    for period in np.linspace(0.04, 0.12, 401):
        w = 2 * np.pi / period
        A = np.column_stack([np.ones(keep.sum()), np.cos(w * t[keep]), np.sin(w * t[keep])])
        coef = np.linalg.lstsq(A, P[keep], rcond=None)[0]
        misfit = np.sum((A @ coef - P[keep]) ** 2)
        if best is None or misfit < best[0]:
            best = (misfit, period, coef)
    _, period, (mean, b, c) = best
    assert abs(mean / hydro - 1) < 0.05, (mean, hydro)
    assert 4 * 0.3 / 17.155 <= period <= 4 * (0.3 + 0.03) / 17.155, period
    # it oscillates (a column that did not move would have no period to fit) ...
    assert math.hypot(b, c) > 0.3 * hydro
    # ... and the water stays put: its kinetic energy is bounded by the potential energy the
    # column can release by compressing under its weight: its top sinks by g h0²/2c² =
    # 1.5 mm, m g × 1.5 mm = 4.4 J/m (measured: at most 1.7 J/m)
    ke = np.asarray(result.energy["kinetic"])
    assert 0 < ke.max() < 4.4, ke.max()


# ---------------------------------------------------------------------------- dam break


def test_dambreak_example_front_runs_along_the_bed(tmp_path):
    """cases/dambreak.toml at Δx = 0.03 m to t √(g/H) = 2 (before the front reaches the right
    wall): the front leaves the column's face, runs forward monotonically at a speed below
    the ideal-fluid bound 2 √(gH) (Ritter) and above 1.2 √(gH) (measured 1.52 between
    t √(g/H) = 1 and 2, δ-SPH alone 1.53; just before the wall 1.93 at Δx = 0.005,
    docs/VALIDATION.md), the kinetic energy comes
    from the potential energy with some dissipated but none created, and k̃ is a small part
    of it."""
    pytest.importorskip("matplotlib")
    H, dx = 0.3, 0.03
    end = 2.0 * math.sqrt(H / G)
    result, png = example("dambreak.py")["main"](end, str(tmp_path / "db"), dx)
    s = result.summary
    assert s["status"] == "completed" and s["fluid_particles_lost"] == 0
    assert is_png(png)
    p = result.probes
    ts, front = np.asarray(p["time"]) * math.sqrt(G / H), np.asarray(p["front"])
    assert abs(front[0] - 0.6) <= dx  # the column's face, W = 0.6 m
    assert np.all(np.diff(front) >= -0.1 * dx)  # never back by more than a tenth of Δx
    i1, i2 = np.argmin(abs(ts - 1.0)), np.argmin(abs(ts - 2.0))
    speed = (front[i2] - front[i1]) / H / (ts[i2] - ts[i1])  # in units of √(gH)
    assert 1.2 < speed < 2.0, speed
    np.testing.assert_allclose(p["tstar"], ts, rtol=1e-6)  # probes.csv's t √(g/H)
    assert front[-1] < 1.6  # not at the right wall yet: the wall sensor has read nothing
    assert np.all(np.asarray(p["P_star"]) == 0)
    e = result.energy
    ke, pe = np.asarray(e["kinetic"]), np.asarray(e["potential"])
    released = pe[0] - pe[-1]
    assert 0.7 * released < ke[-1] <= released, (ke[-1], released)  # measured 0.89
    tke = np.asarray(e["tke"])
    assert 0 < tke[-1] < 0.1 * ke[-1]  # Σ m k̃: measured 1.2 J/m of 90 J/m
    assert (result.snapshot(-1)["tke"] >= 0).all()


# ---------------------------------------------------------------------------- periodic box


def test_periodic_box_example_shear_wave_decays_at_the_viscous_rate(tmp_path):
    """The shear wave u = U sin(2πy/L) on 20 × 20 particles to 0.6 s: its kinetic energy
    decays as exp(−2νk²t), k = 2π/L, at a rate within 20% of 2νk² = 0.79/s (measured 12%
    low at this resolution, 7% low at 40 × 40), at the same rate over both halves of the
    run (an exponential), and the velocity stays a sine of y along x."""
    nu, k = 0.01, 2 * np.pi
    result, png, ke, _ = example("periodic_box.py")["main"](0.6, str(tmp_path / "box"), n=20)
    assert result.summary["status"] == "completed"
    t = np.asarray(result.energy["time"])
    ke = np.asarray(ke)
    rate = -np.log(ke[-1] / ke[0]) / t[-1]
    assert abs(rate / (2 * nu * k**2) - 1) < 0.2, rate
    half = np.argmin(abs(t - t[-1] / 2))
    first, second = -np.log(ke[half] / ke[0]) / t[half], -np.log(ke[-1] / ke[half]) / (t[-1] - t[half])
    assert abs(first / second - 1) < 0.05, (first, second)
    snap = result.snapshot(-1)
    y, u, v = snap["position"][:, 1], snap["velocity"][:, 0], snap["velocity"][:, 1]
    amp = np.linalg.lstsq(np.column_stack([np.sin(k * y), np.cos(k * y)]), u, rcond=None)[0]
    # amplitude exp(−νk²t) of U = 1, within the energy's 20%; no cosine part, no v
    assert abs(amp[0] / math.exp(-nu * k**2 * snap["time"]) - 1) < 0.1, amp
    assert abs(amp[1]) < 1e-3 and np.sqrt(np.mean(v**2)) < 0.01
    assert np.sqrt(np.mean((u - amp[0] * np.sin(k * y)) ** 2)) < 0.01 * amp[0]
    if png is not None:
        assert is_png(png)


# ---------------------------------------------------------------------------- wave flume


def linear_wavenumber(period, depth):
    """k of ω² = g k tanh kh, by Newton's method."""
    omega, k = 2 * np.pi / period, 2 * np.pi / (period * math.sqrt(G * depth))
    for _ in range(50):
        th = math.tanh(k * depth)
        k -= (G * k * th - omega**2) / (G * th + G * k * depth * (1 - th * th))
    return k


def test_wave_example_makes_the_designed_wave(tmp_path):
    """cases/wave.toml at Δx = 0.05 m (four particles deep) to 1.3 s: the piston's design in
    summary.json against the thesis's formulas (the wavelength (8.5), the piston transfer
    function (8.4) H/S = 2 (cosh 2kh − 1)/(sinh 2kh + 2kh), linear theory's E c_g), and the first crest at gauge G1 (1.2 m
    from the paddle): its height above the still level within 40% of H/2 (measured 0.92 H/2),
    arriving no sooner than a disturbance at the long-wave speed √(g (h0 + H/2)) could
    (measured 0.90 s against 0.79 s), while G2 (2.45 m) has not yet seen it."""
    pytest.importorskip("matplotlib")
    result, png = example("wave.py")["main"](1.3, 0.05, str(tmp_path / "wave"))
    assert result.summary["status"] == "completed"
    assert is_png(png)
    w = result.summary["wave"]
    T, h0, H = 1.8, 0.2, 0.0664
    # the wavelength of Fenton & McKee's (1990) approximation (8.5), 1.6% longer here than
    # the exact linear dispersion relation's (docs/THEORY.md, "Wavemaker")
    l0 = G * T * T / (2 * np.pi)
    L = l0 * math.tanh((2 * np.pi * h0 / l0) ** 0.75) ** (2 / 3)
    assert w["wavelength_m"] == pytest.approx(L, rel=1e-9)
    assert abs(L * linear_wavenumber(T, h0) / (2 * np.pi) - 1) < 0.02
    k = 2 * np.pi / L
    hs = 2 * (math.cosh(2 * k * h0) - 1) / (math.sinh(2 * k * h0) + 2 * k * h0)
    assert w["height_over_stroke"] == pytest.approx(hs, rel=1e-6)
    assert w["stroke_m"] == pytest.approx(H / hs, rel=1e-6)
    cg = 0.5 * (1 + 2 * k * h0 / math.sinh(2 * k * h0)) * L / T
    assert w["linear_energy_flux_W_per_m"] == pytest.approx(1000 * G * H**2 / 8 * cg, rel=1e-6)
    p = result.probes
    t = np.asarray(p["time"])
    g1 = np.asarray(p["G1"]) - p["G1"][0]  # above the still level the gauge reads at t = 0
    g2 = np.asarray(p["G2"]) - p["G2"][0]
    assert abs(g1.max() / (H / 2) - 1) < 0.4, g1.max()
    arrival = t[np.argmax(g1 > H / 4)]
    assert 1.2 / math.sqrt(G * (h0 + H / 2)) < arrival < 1.2, arrival
    assert g2.max() < H / 8, g2.max()
    # the paddle pushes the water: it has done positive work on it
    assert result.energy["paddle_work"][-1] > 0


# ---------------------------------------------------------------------------- filters


def rational(q, p):
    return ((1 - q * q / 4) / (1 + q * q / 4)) ** p


def wendland_c6(q):
    r = q / 2
    return np.where(r < 1, (1 - r) ** 8 * (32 * r**3 + 25 * r**2 + 8 * r + 1), 0.0)


def radial_moment(q, f, m):
    """∫ r^m f d²r of a radial function sampled on q ≥ 0 (Simpson's rule: 1e-8 here)."""
    from scipy.integrate import simpson

    return 2 * np.pi * simpson(q ** (m + 1) * f, x=q)


def test_filters_example_draws_the_deconvolution_filters(tmp_path, monkeypatch):
    """Figs 3.8–3.11 as drawn (the lines of each figure, recorded when it is saved), against
    the kernels' formulas and the conditions that define φ_n: φ̂_n ŵ = 1 + O(k^{2n+2}), i.e.
    (2D) ∫φ_n = 1, ∫r²φ_n = −∫r²w and ∫r⁴φ_n = 4(∫r²w)² − ∫r⁴w for n = 2; and Fig 3.9's
    coefficients against their definitions (3.89)–(3.90) evaluated on Fig 3.11's curves."""
    pytest.importorskip("matplotlib")
    sp = pytest.importorskip("scipy.special")
    from matplotlib.figure import Figure

    drawn = {}
    save = Figure.savefig

    def record(fig, fname, *a, **kw):
        drawn[Path(fname).name] = [
            (ax.get_title(), {ln.get_label(): (np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)) for ln in ax.get_lines()})
            for ax in fig.axes
        ]
        return save(fig, fname, *a, **kw)

    monkeypatch.setattr(Figure, "savefig", record)
    monkeypatch.setattr(sys, "argv", ["filters.py", str(tmp_path)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        written = example("filters.py")["main"](tmp_path)
    names = ["fig3_8_filters.png", "fig3_9_coefficients.png", "fig3_10_phi_hat.png", "fig3_11_identity.png"]
    assert [p.name for p in written] == names and all(is_png(p) for p in written)

    # Fig 3.8: w of the rational kernel (3.82), normalised in 2D, and φ_2's moments
    for p, (title, lines) in zip((6, 9), drawn["fig3_8_filters.png"]):
        assert title == f"rational kernel, p = {p}"
        r, w = lines[r"$w_{h,p}$"]
        r2, phi = lines[r"$\varphi_{h,p,2}$"]
        assert np.array_equal(r, r2) and r[0] == -2 and r[-1] == 2
        half = r >= 0
        q, w, phi = r[half], w[half], phi[half]
        shape = rational(q, p)
        assert radial_moment(q, w, 0) == pytest.approx(1, abs=1e-6)
        np.testing.assert_allclose(w, shape / radial_moment(q, shape, 0), rtol=1e-6, atol=1e-12)
        m2, m4 = radial_moment(q, w, 2), radial_moment(q, w, 4)
        assert radial_moment(q, phi, 0) == pytest.approx(1, abs=1e-6)
        assert radial_moment(q, phi, 2) == pytest.approx(-m2, rel=1e-6)
        assert radial_moment(q, phi, 4) == pytest.approx(4 * m2 * m2 - m4, rel=1e-6)
        assert phi[0] > w[0] and phi.min() < 0  # sharper than w, with a negative lobe

    # Fig 3.10: φ̂_0 = ŵ, the Hankel transform 2π ∫ J_0(kq) w q dq of Wendland C6 (computed
    # here with scipy's J_0), φ̂_n(0) = 1
    (_, phis), = drawn["fig3_10_phi_hat.png"]
    k = phis["n = 0"][0]
    qq = np.linspace(0, 2, 4001)
    wc6 = wendland_c6(qq) / radial_moment(qq, wendland_c6(qq), 0)
    w_hat = np.array([2 * np.pi * np.trapezoid(sp.j0(kk * qq) * wc6 * qq, qq) for kk in k])
    np.testing.assert_allclose(phis["n = 0"][1], w_hat, atol=1e-6)
    for n in range(4):
        assert phis[f"n = {n}"][1][0] == pytest.approx(1, abs=1e-9)

    # Fig 3.11: φ̂_n ŵ, the product of Fig 3.10's curves with ŵ, and 1 − φ̂_n ŵ ∝ k^{2n+2}
    (_, ids), = drawn["fig3_11_identity.png"]
    i1, i2 = np.argmin(abs(k - 0.25)), np.argmin(abs(k - 0.5))
    for n in range(4):
        kk, prod = ids[f"n = {n}"]
        np.testing.assert_allclose(prod, phis[f"n = {n}"][1] * w_hat, atol=1e-6)
        slope = math.log((1 - prod[i2]) / (1 - prod[i1])) / math.log(k[i2] / k[i1])
        assert abs(slope - (2 * n + 2)) < 0.2, (n, slope)

    # Fig 3.9: c_dissip = 1 − ∫k²E|φ̂_nŵ|²/∫k²E with E ∝ k^(−5/3), c_instab = ∫k⁴|φ̂_nŵ|²/∫k⁴,
    # on [0, π] (docs/THEORY.md), from Fig 3.11's curves
    (_, cs), = drawn["fig3_9_coefficients.png"]
    ns, c_dissip = cs[r"$c_{n,\mathrm{dissip}}$"]
    _, c_instab = cs[r"$c_{n,\mathrm{instab}}$"]
    assert list(ns) == [0, 1, 2, 3]
    kb = np.linspace(0, np.pi, 2001)
    for n in range(4):
        t2 = np.interp(kb, k, ids[f"n = {n}"][1]) ** 2
        dissip = 1 - np.trapezoid(kb ** (1 / 3) * t2, kb) / np.trapezoid(kb ** (1 / 3), kb)
        instab = np.trapezoid(kb**4 * t2, kb) / np.trapezoid(kb**4, kb)
        assert c_dissip[n] == pytest.approx(dissip, abs=2e-3), (n, c_dissip[n], dissip)
        assert c_instab[n] == pytest.approx(instab, abs=2e-3), (n, c_instab[n], instab)
    # exact deconvolution: less dissipation, more of the unresolved scales kept, as n grows
    assert np.all(np.diff(c_dissip) < 0) and np.all(np.diff(c_instab) > 0)
