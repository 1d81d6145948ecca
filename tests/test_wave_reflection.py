"""scripts/wave_reflection.py: incident and reflected waves from three gauges. A synthetic
record of known incident and reflected harmonics must come back exactly."""

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import wave_reflection as wr  # noqa: E402

T, K = 2.7, 1.5679
XS = [1.9, 3.75, 4.5]
INC = [0.02, 0.008 * np.exp(0.3j)]
REF = [0.004 * np.exp(1.1j), 0.001 * np.exp(-0.4j)]


def record(x, t):
    om = 2 * np.pi / T
    eta = np.zeros_like(t)
    for n, (ai, ar) in enumerate(zip(INC, REF), start=1):
        eta += (ai * np.exp(1j * n * (K * x - om * t)) + ar * np.exp(1j * n * (-K * x - om * t))).real
    return 0.2 + eta


def test_known_incident_and_reflected_harmonics_come_back():
    t = np.arange(0, 4 * 270) * 0.01
    m = (t >= 2 * T - 1e-9) & (t < 3 * T - 1e-9)
    for n in (1, 2):
        amps = [wr.harmonic(t[m], record(x, t)[m], T, n) for x in XS]
        ai, ar, mis, cond = wr.separate(amps, XS, n * K)
        assert abs(ai - INC[n - 1]) < 1e-12 and abs(ar - REF[n - 1]) < 1e-12, (n, ai, ar)
        assert mis < 1e-9 and cond < 10
    # a gauge pair half a wavelength apart cannot separate (the classic singular spacing),
    # which the condition number reports (the script then warns)
    half = [1.0, 1.0 + np.pi / K]
    amps = [wr.harmonic(t[m], record(x, t)[m], T, 1) for x in half]
    assert wr.separate(amps, half, K)[3] > 1e12


def test_incident_height_of_a_sine_and_of_two_harmonics():
    assert abs(wr.incident_height([0.03], K, 1.234, T) - 0.06) < 1e-6
    # a cos ωt + b cos 2ωt with b > a/4 has its troughs off t = T/2: against a dense evaluation
    tt = np.linspace(0, T, 100000, endpoint=False)
    om = 2 * np.pi / T
    eta = 0.03 * np.cos(om * tt) + 0.012 * np.cos(2 * om * tt)
    assert abs(wr.incident_height([0.03, 0.012], 0.0, 0.0, T) - (eta.max() - eta.min())) < 1e-6
