"""The filter part of the Python API (thesis ch. 3)."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import sphi

trapezoid = getattr(np, "trapezoid", None) or np.trapz

# Figure 3.7 as printed (exact column); p = 9 reproduces it (docs/THEORY.md).
PRINTED_EXACT = [0.15915494, -0.0347461, 0.0154226, -0.0103981, 0.00942152]


def test_filter_moments_returns_numpy_and_matches_fig37():
    t = sphi.filter_moments(kernel="rational", p=9, order=4)
    for key in ("J", "M", "L_exact", "M_tilde"):
        assert isinstance(t[key], np.ndarray) and t[key].shape == (5,)
    assert t["L_approx"].shape == (4, 5)
    l = t["L_exact"]
    for k in (0, 1, 3):
        assert abs(l[k] / PRINTED_EXACT[k] - 1) < 1e-6
    # (3.81): φ_n reproduces L_0..L_n
    for n in range(1, 5):
        np.testing.assert_allclose(t["L_approx"][n - 1, : n + 1], l[: n + 1], rtol=1e-12, atol=1e-15)


def test_moments_agree_with_numpy_quadrature():
    f = sphi.Filter("rational", p=9, dim=2)
    q = np.linspace(0.0, f.support, 20001)
    w = f.w(q)
    # ∫ w d²r = 2π ∫ q w dq = 1, by numpy's trapezoid rule
    assert abs(2 * math.pi * trapezoid(q * w, q) - 1) < 1e-7
    J = f.moments(3)
    for k in range(4):
        assert abs(trapezoid(q ** (2 * k + 1) * w, q) / J[k] - 1) < 1e-6
    # φ_2 reproduces L_0..L_2 pointwise-integrated
    t = sphi.filter_moments("rational", p=9, order=2)
    phi = f.phi(q, 2)
    for k in range(3):
        assert abs(trapezoid(q ** (2 * k + 1) * phi, q) - t["L_exact"][k]) < 1e-7


def test_gradient_is_derivative():
    f = sphi.Filter("wendland-c4", dim=3)
    q = np.linspace(0.05, 1.95, 200)
    h = 1e-5
    fd = (f.w(q + h) - f.w(q - h)) / (2 * h)
    np.testing.assert_allclose(f.dw(q), fd, atol=1e-7)
    # φ_0 = w exactly (standard SPH)
    np.testing.assert_array_equal(f.phi(q, 0), f.w(q))
    np.testing.assert_array_equal(f.dphi(q, 0), f.dw(q))


def test_spectra():
    f = sphi.Filter("gaussian", cutoff=6.0, dim=2)
    k = np.linspace(0, 4, 9)
    np.testing.assert_allclose(f.w_hat(k), np.exp(-k * k / 4), atol=1e-12)
    s = sphi.filter_spectrum("wendland-c6", order=3)
    assert np.all(np.diff(s["c_dissip"]) < 0) and np.all(np.diff(s["c_instab"]) > 0)
    assert s["positive_definite"]


def test_errors_are_value_errors():
    with pytest.raises(ValueError, match="unknown kernel `nope`"):
        sphi.Filter("nope")
    with pytest.raises(ValueError, match="takes no parameter `p`"):
        sphi.filter_moments("cubic-spline", p=3)
    with pytest.raises(ValueError, match="too high"):
        sphi.Filter("cubic-spline").phi(np.array([0.5]), 2)
    with pytest.raises(ValueError, match="dim must be 2 or 3"):
        sphi.filter_moments(dim=5)


def test_even_p_warns():
    with pytest.warns(UserWarning, match="even p = 6"):
        sphi.filter_moments("rational", p=6, order=2)


def test_console_command_matches_python(sphi_cmd):
    out = subprocess.run(
        [*sphi_cmd, "filter", "--kernel", "rational", "--p", "9", "--order", "4", "--json"],
        capture_output=True, text=True, check=True,
    ).stdout
    d = json.loads(out)
    t = sphi.filter_moments("rational", p=9, order=4)
    np.testing.assert_array_equal(np.array(d["L_exact"]), t["L_exact"])
    bad = subprocess.run([*sphi_cmd, "filter", "--kernel", "nope"], capture_output=True, text=True)
    assert bad.returncode == 1 and "unknown kernel" in bad.stderr
    same = subprocess.run([sys.executable, "-m", "sphi", "filter", "--json"], capture_output=True, text=True, check=True)
    assert json.loads(same.stdout)["p"] == 9


def test_h5_profiles_open_in_h5py(tmp_path, sphi_cmd):
    h5py = pytest.importorskip("h5py")
    path = tmp_path / "w.h5"
    subprocess.run([*sphi_cmd, "filter", "--kernel", "rational", "--p", "9", "--order", "3", "--h5", str(path)], check=True,
                   capture_output=True)
    with h5py.File(path) as f:
        q, w, phi = f["q"][:], f["w"][:], f["phi"][:]
        assert phi.shape == (4, q.size)
        assert abs(2 * math.pi * trapezoid(q * w, q) - 1) < 1e-4
        assert f.attrs["kernel"] in ("rational(p=9)", b"rational(p=9)")
