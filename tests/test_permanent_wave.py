"""scripts/permanent_wave.py: the stream-function wave in a periodic flume one wavelength long
(docs/VALIDATION.md, "Waves"). The fast version: the set-up is the designed wave, and sphi
carries it at the designed celerity (the long version measures how its height decays)."""

import sys
from pathlib import Path

import numpy as np

import sphi

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import permanent_wave  # noqa: E402


def test_the_permanent_wave_travels_at_its_celerity(tmp_path):
    # Table 8.2 case 2 at dx = L/400 ≈ 0.01 m, for 0.45 s: the crest passes the gauge at x = 0
    case, wave, n = permanent_wave.build(ROOT / "cases/wave_case2.toml", 400, 0.45 / 2.7)
    assert 7500 < n < 8500
    r = sphi.run(case, tmp_path, progress=False)
    assert r.summary["status"] == "completed"
    assert r.summary["particles"]["fluid"] == n and r.summary["removed_by_guards"]["density_out"] == 0
    t = np.asarray(r.probes["time"])
    eta = np.asarray(r.probes["G0"]) - wave.depth
    design = wave.eta(0.0, t)
    # the record at t = 0 is the designed surface to the lattice's resolution (±Δx/2)
    dx = wave.wavelength / 400
    assert abs(eta[0] - design[0]) < 0.6 * dx
    # the crest arrives when the celerity says: the design shifted in time fits the record
    # best with no shift (the crest, at x = 0 at t ≈ 0.375 s, is flat-topped: its peak time
    # alone is ill-defined by ±0.04 s)
    assert 0.3 < t[np.argmax(design)] < 0.45 and eta.max() > 0.7 * wave.height
    shifts = np.arange(-0.05, 0.0501, 0.0025)
    rms = [np.sqrt(np.mean((eta - wave.eta(0.0, t - s)) ** 2)) for s in shifts]
    best = shifts[int(np.argmin(rms))]
    assert abs(best) <= 0.01, f"best shift {best:+.4f} s"
    # and it is the designed surface within the resolution
    assert abs(eta.max() - design.max()) < 0.6 * dx
    assert min(rms) < 0.04 * wave.height, f"rms {min(rms) / wave.height:.3f} H"
