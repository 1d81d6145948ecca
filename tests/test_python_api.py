"""The Python API: Case, run, load, plot, errors and Ctrl-C (issue 7)."""

import json
import os
import runpy
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import sphi
import sphi.plot

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "hydrostatic.toml"
RHO_G_H = 1000.0 * 9.81 * 0.3  # bottom pressure of the 0.3 m column


def small(end=0.02):
    """The hydrostatic tank, started from the hydrostatic state, for a few steps."""
    return sphi.Case.from_toml(CASE).set("time.end", end).set("fluid.0.initial_pressure", "hydrostatic")


def test_case_round_trips_and_names_bad_keys():
    c = sphi.Case.from_toml(CASE)
    assert c.name == "hydrostatic"
    assert c["particles.spacing"] == 0.01 and c["fluid.0.max"] == [1.0, 0.3]
    c.set("sph.order", 0).set("probe.0.at", [0.5, 0.1])
    assert c["sph.order"] == 0 and c["probe.0.at"] == [0.5, 0.1]
    again = sphi.Case.from_dict(c.to_dict())
    assert again.to_toml() == c.to_toml()
    with pytest.raises(sphi.CaseError, match="ordr"):
        c.set("sph.ordr", 1)
    with pytest.raises(sphi.CaseError, match="particles.spacing"):
        c.set("particles.spacing", -0.01)
    with pytest.raises(sphi.CaseError, match="time.end"):
        c.set("time.end", float("nan"))
    # a failed set leaves the case as it was
    assert c["particles.spacing"] == 0.01
    with pytest.raises(sphi.CaseError):
        sphi.Case.from_str("[domain\nmin = [0, 0]")
    assert issubclass(sphi.CaseError, ValueError)


def test_a_second_run_into_a_run_directory_needs_overwrite(tmp_path):
    out = tmp_path / "run"
    sphi.run(small(), out=out, progress=False)
    before = {f: (out / f).read_bytes() for f in ("probes.csv", "energy.csv", "particles.h5", "summary.json")}
    with pytest.raises(FileExistsError, match="overwrite=True") as e:
        sphi.run(small(0.005), out=out, progress=False)
    assert "sphi resume" in str(e.value)
    assert all((out / f).read_bytes() == b for f, b in before.items())
    r = sphi.run(small(0.005), out=out, progress=False, overwrite=True)
    assert r.summary["status"] == "completed" and (out / "probes.csv").read_bytes() != before["probes.csv"]


def test_run_and_load_give_numpy_results(tmp_path):
    out = tmp_path / "run"
    r = sphi.run(small(), out=out, progress=False)
    probes, energy = r.probes, r.energy
    t, p = np.asarray(probes["time"]), np.asarray(probes["P"])
    assert t[0] == 0.0 and t[-1] >= 0.02 - 1e-9
    # the probe at y = 0.06 m of a column at rest reads ρ0 g (h0 − y) within a few %
    assert abs(p[-1] / 2354.4 - 1) < 0.05, p[-1]
    assert np.all(np.asarray(energy["kinetic"]) >= 0)
    assert r.summary["status"] == "completed"
    again = sphi.load(out)
    assert len(again) == len(r) >= 2
    assert np.allclose(again.times, r.times)
    s = again.snapshot(-1)
    n = len(s["kind"])
    assert s["position"].shape == (n, 2) and s["velocity"].shape == (n, 2)
    assert s["kind"].dtype.kind == "i" and (s["kind"] == 0).sum() == 3000
    fluid = s["kind"] == 0
    # hydrostatic: the deepest fluid carries about ρ0 g h0
    assert 0.9 * RHO_G_H < s["pressure"][fluid].max() < 1.1 * RHO_G_H
    times = [snap["time"] for snap in again.snapshots()]
    assert times == list(again.times)
    assert again.case["time.end"] == 0.02


def test_run_accepts_a_path_and_overrides(tmp_path):
    r = sphi.run(str(CASE), out=tmp_path / "o", overrides={"time.end": 0.005}, progress=False)
    assert r.summary["simulated_time"] >= 0.005 - 1e-9
    with pytest.raises(sphi.CaseError, match="bogus"):
        sphi.run(CASE, out=tmp_path / "bad", overrides={"bogus.key": 1})


def test_load_reads_a_cli_run(tmp_path, sphi_cmd):
    out = tmp_path / "cli"
    res = subprocess.run(sphi_cmd + [str(CASE), "--set", "time.end=0.005", "--out", str(out), "--quiet"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    r = sphi.load(out)
    assert r.summary["status"] == "completed" and len(r) >= 2
    assert r.snapshot(0)["time"] == 0.0
    with pytest.raises(FileNotFoundError):
        sphi.load(tmp_path / "nothing")


@pytest.mark.parametrize("threads", [None, 2])
def test_ctrl_c_stops_cleanly(tmp_path, threads):
    """SIGINT to a Python process running sphi.run: KeyboardInterrupt, and the run's files
    are complete and loadable with status 'interrupted' (on the default pool, and on a pool
    of its own, where the solver is not on the main thread that handles signals)."""
    out = tmp_path / "int"
    # A process started in the background by a non-interactive shell (CI runners, nohup)
    # inherits SIGINT ignored, and Python then installs no KeyboardInterrupt handler; an
    # interactive session always has it, so the child installs it, as a terminal would give.
    script = textwrap.dedent(f"""
        import signal
        signal.signal(signal.SIGINT, signal.default_int_handler)
        import sphi
        c = sphi.Case.from_toml({str(CASE)!r}).set("time.end", 100.0).set("output.snapshot_every", 0.001)
        try:
            sphi.run(c, out={str(out)!r}, progress=False, threads={threads!r})
        except KeyboardInterrupt:
            print("KeyboardInterrupt raised")
            raise SystemExit(130)
        print("finished without interruption")
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # wait until the run has written a few snapshots
    deadline = time.time() + 120
    while time.time() < deadline:
        s = out / "summary.json"
        if s.exists() and json.loads(s.read_text())["steps"] > 20:
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, (stdout, stderr)
    assert "KeyboardInterrupt raised" in stdout
    r = sphi.load(out)
    assert r.summary["status"] == "interrupted"
    assert threads is None or r.summary["threads"] == threads
    last = r.snapshot(-1)
    assert last["step"] == r.summary["steps"] and last["time"] > 0
    # the series end at the interrupted state
    assert len(r.probes["time"]) >= 2 and abs(r.probes["time"][-1] - last["time"]) < 1e-12


def test_plot_helpers(tmp_path):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    r = sphi.run(small(0.005), out=tmp_path / "p", progress=False)

    ax = sphi.plot.probe(r, "P", reference=([0, 0.005], [2354.4, 2354.4]))
    assert len(ax.lines) == 2
    ax = sphi.plot.energy(r, which=("kinetic", "potential"))
    assert len(ax.lines) == 2
    ax = sphi.plot.snapshot(r, -1, field="velocity")
    assert len(ax.collections) == 2  # boundaries + fluid
    png = tmp_path / "s.png"
    ax.figure.savefig(png)
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_hydrostatic_example_runs(tmp_path):
    pytest.importorskip("matplotlib")
    mod = runpy.run_path(str(ROOT / "examples" / "hydrostatic.py"))
    result, png = mod["main"](0.01, str(tmp_path / "ex"))
    assert result.summary["status"] == "completed"
    assert png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 10_000


def test_resume_continues_a_run_bit_identically(tmp_path):
    case = small(0.01).set("output.probe_every", 0.0007).set("output.snapshot_every", 0.0035)
    full = sphi.run(case, out=tmp_path / "full", overrides={"time.end": 0.02}, progress=False)
    # the first half on one thread, the rest on two: the same bits as the default pool's run
    half = sphi.run(case, out=tmp_path / "half", progress=False, threads=1)
    assert half.summary["simulated_time"] < 0.0101
    assert half.summary["threads"] == 1
    again = sphi.run(resume=tmp_path / "half", overrides={"time.end": 0.02}, progress=False, threads=2)
    assert again.summary["threads"] == 2
    assert again.summary["status"] == "completed"
    assert again.summary["steps"] == full.summary["steps"]
    assert (tmp_path / "half" / "probes.csv").read_text() == (tmp_path / "full" / "probes.csv").read_text()
    assert len(again) == len(full)
    a, b = full.snapshot(-1), again.snapshot(-1)
    for k in ("position", "velocity", "pressure", "density"):
        assert np.array_equal(a[k], b[k]), k
    with pytest.raises(FileNotFoundError, match="checkpoint"):
        sphi.resume(tmp_path)
    with pytest.raises(ValueError):
        sphi.run(case, resume=tmp_path / "half")
    for bad in (0, -1, 70000):
        with pytest.raises(ValueError, match="threads"):
            sphi.run(case, out=tmp_path / "never", progress=False, threads=bad)
    assert not (tmp_path / "never").exists()


def periodic_box(n=20, order=0):
    """A fully periodic 0.2 m box of fluid, no gravity."""
    return sphi.Case.from_dict({
        "domain": {"min": [0.0, 0.0], "max": [0.2, 0.2], "periodic": [True, True]},
        "particles": {"spacing": 0.2 / n},
        "fluid": [{"min": [0.0, 0.0], "max": [0.2, 0.2]}],
        "physics": {"c": 10.0, "nu": 1e-4, "gravity": [0.0, 0.0]},
        "sph": {"kernel": "wendland-c2", "neighbours": 21, "order": order},
        "pressure": {"model": "tait"},
        "time": {"end": 0.004, "cfl": 0.2},
        "output": {"probe_every": 0.001, "snapshot_every": 0.002},
    })


def test_user_initial_fields_reach_the_solver(tmp_path):
    case = periodic_box()
    parts = case.particles()
    assert parts["position"].shape == (400, 2)
    x, y = parts["x"], parts["y"]
    u = 0.1 * np.sin(2 * np.pi * y / 0.2)          # a shear wave
    case.set_initial(u=u, flag=(x > 0.1).astype(int))
    r = sphi.run(case, out=tmp_path / "shear", progress=False)
    s0 = r.snapshot(0)
    fluid = s0["kind"] == 0
    assert np.array_equal(s0["velocity"][fluid][:, 0], u)      # bit for bit through the CSV
    assert np.array_equal(s0["flag"][fluid], (x > 0.1).astype(np.int32))
    # the run directory keeps its own copy of the initial file, and its case points there
    assert (tmp_path / "shear" / "initial.csv").exists()
    assert str(tmp_path / "shear" / "initial.csv") in (tmp_path / "shear" / "case.toml").read_text()
    # a shear wave only decays (viscosity): the kinetic energy falls, and u keeps its shape
    ke = r.energy["kinetic"]
    assert ke[-1] < ke[0] and ke[-1] > 0.9 * ke[0]
    last = r.snapshot(-1)
    assert np.corrcoef(last["velocity"][fluid][:, 0], np.sin(2 * np.pi * last["position"][fluid][:, 1] / 0.2))[0, 1] > 0.999


def test_bad_initial_fields_are_clear_errors():
    case = periodic_box()
    before = case.to_toml()
    with pytest.raises(sphi.CaseError, match="400"):
        case.set_initial(u=np.zeros(399))
    with pytest.raises(sphi.CaseError, match="finite"):
        case.set_initial(u=np.full(400, np.nan))
    with pytest.raises(sphi.CaseError, match="unknown column"):
        case.set_initial(w=np.zeros(400))
    with pytest.raises(sphi.CaseError, match="outside the domain"):
        case.set_initial(x=[0.05, 0.5], y=[0.05, 0.05])
    assert case.to_toml() == before, "a failed set_initial leaves the case unchanged"


def test_a_particle_layout_given_as_arrays(tmp_path):
    g = (np.arange(20) + 0.5) * 0.01
    x, y = np.meshgrid(g, g)
    d = periodic_box().to_dict()
    del d["fluid"]
    case = sphi.Case.from_dict(d, initial={"x": x.ravel(), "y": y.ravel(), "v": np.full(400, 0.05)})
    assert case["fluid"] == []
    p = case.particles()
    assert np.array_equal(p["x"], x.ravel()) and np.all(p["velocity"][:, 1] == 0.05)
    r = sphi.run(case, out=tmp_path / "layout", progress=False)
    last = r.snapshot(-1)
    # uniform flow in a periodic box: advected unchanged, positions wrapped into the box
    assert np.allclose(last["velocity"][:, 1], 0.05, atol=1e-12)
    assert last["position"].min() >= 0.0 and last["position"].max() < 0.2


def test_periodic_box_example_follows_the_exact_decay(tmp_path):
    mod = runpy.run_path(str(ROOT / "examples" / "periodic_box.py"))
    result, png, ke, exact = mod["main"](0.1, str(tmp_path / "box"))
    assert result.summary["status"] == "completed"
    # the shear wave's kinetic energy follows exp(−2νk²t) within 1% over 0.1 s (8% decay)
    assert abs(ke[-1] / exact[-1] - 1) < 0.01, (ke[-1], exact[-1])
    assert ke[-1] < 0.95 * ke[0]
    if png is not None:
        assert png.read_bytes()[:4] == b"\x89PNG"


def test_dambreak_example_plots_tke(tmp_path):
    pytest.importorskip("matplotlib")
    mod = runpy.run_path(str(ROOT / "examples" / "dambreak.py"))
    result, png = mod["main"](0.03, str(tmp_path / "db"))
    assert result.summary["status"] == "completed"
    snap = result.snapshot(-1)
    assert snap["tke"].shape == snap["pressure"].shape and (snap["tke"] >= 0).all()
    assert snap["tke"].max() > 0   # the collapsing column already shears
    assert png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 10_000


def test_wave_example_from_python(tmp_path):
    """examples/wave.py: the piston flume's design, the paddle's series and the ids reach numpy."""
    pytest.importorskip("matplotlib")
    mod = runpy.run_path(str(ROOT / "examples" / "wave.py"))
    r, png = mod["main"](0.05, 0.02, str(tmp_path / "wave"))
    w = r.summary["wave"]
    assert w["breaker"] == "plunging" and abs(w["stroke_m"] - 0.1299) < 1e-3
    # (8.6) starts at rest and pushes: the paddle does positive work from the start
    assert r.energy["paddle_work"][-1] > 0
    snap = r.snapshot(-1)
    assert set(np.unique(snap["kind"])) >= {0, 1, 2}
    assert "psi" in snap and "id" in snap
    # ids are a permutation of the set-up order, whatever the memory order
    assert sorted(snap["id"].tolist()) == list(range(len(snap["id"])))
    assert png.read_bytes()[:4] == b"\x89PNG"


def _linear_wavenumber(period, depth, g=9.81):
    omega, k = 2 * np.pi / period, 2 * np.pi / (period * np.sqrt(g * depth))
    for _ in range(60):
        t = np.tanh(k * depth)
        k -= (g * k * t - omega**2) / (g * t + g * k * depth * (1 - t * t))
    return k


def test_stream_wave_is_linear_when_small_and_its_stroke_is_its_flux():
    # a small wave: the dispersion relation and a cosine surface whose up-crossing is at the paddle
    w = sphi.stream_wave(1.8, 0.2, 1e-4)
    k = _linear_wavenumber(1.8, 0.2)
    assert w.k == pytest.approx(k, rel=1e-6)
    x = np.linspace(0.0, w.wavelength, 50)
    assert np.allclose(w.eta(x, 0.0), 0.5e-4 * np.cos(k * x + np.pi / 2), atol=1e-7)
    # Table 8.2 case 2: the designed height, zero mean, and a stroke equal to the volume the
    # crest carries past the paddle per period, S = (2/h0) ∫ η over crest half (mass balance)
    w = sphi.stream_wave(2.7, 0.2, 0.0758)
    x = np.linspace(0.0, w.wavelength, 4001)
    eta = w.eta(x, 0.0)
    assert eta.max() - eta.min() == pytest.approx(0.0758, rel=1e-3)
    assert abs(np.trapezoid(eta, x)) < 1e-9
    above = np.where(eta > 0, eta, 0.0)
    assert 1.0 / 0.2 * np.trapezoid(above, x) == pytest.approx(w.stroke, rel=1e-4)
    assert w.stroke < 0.8 * w.linear_stroke and w.wavelength > 1.05 * 2 * np.pi / _linear_wavenumber(2.7, 0.2)
    with pytest.raises(ValueError, match="breaking limit"):
        sphi.stream_wave(2.7, 0.2, 0.17)
    with pytest.raises(ValueError, match="height"):
        sphi.stream_wave(2.7, 0.2, -1.0)


def test_stream_wave_kinematics_are_the_waves():
    # Table 8.2 case 2: velocity and pressure inside the wave against what defines them
    w = sphi.stream_wave(2.7, 0.2, 0.0758)
    x = np.linspace(0.0, w.wavelength, 97)
    for t in (0.0, 0.77):
        eta = w.eta(x, t)
        top = w.depth + eta
        # kinematic surface condition (the surface moves with the wave): ∂η/∂t = v − u ∂η/∂x,
        # with ∂η/∂t = −c ∂η/∂x for a permanent wave
        d = 1e-6
        slope = (w.eta(x + d, t) - w.eta(x - d, t)) / (2 * d)
        u, v = w.velocity(x, top, t)
        assert np.allclose(v, (u - w.celerity) * slope, atol=1e-4 * w.celerity)
        # atmospheric pressure at the surface, none through the bed, and no net flux
        assert np.allclose(w.pressure(x, top, t), 0.0, atol=1e-3 * 1000 * 9.81 * w.depth)
        assert np.allclose(w.velocity(x, 0.0, t)[1], 0.0, atol=1e-12)
        y = np.linspace(0.0, 1.0, 201)[:, None] * top[None, :]
        q = np.trapezoid(w.velocity(x[None, :], y, t)[0], y, axis=0)
        assert abs(np.trapezoid(q, x) / w.wavelength) < 1e-5 * w.celerity * w.depth
        # the flux through a section is c η for a permanent wave with no net flux
        assert np.allclose(q, w.celerity * eta, atol=2e-3 * w.celerity * w.height)
    # the bed pressure under the crest exceeds hydrostatic less than the crest's height
    # implies (the fluid accelerates downwards there), under the trough more
    xc = x[np.argmax(w.eta(x, 0.0))]
    xt = x[np.argmin(w.eta(x, 0.0))]
    for xx, sign in ((xc, -1), (xt, 1)):
        hydro = 1000 * 9.81 * (w.depth + w.eta(xx, 0.0))
        assert sign * (w.pressure(xx, 0.0, 0.0) - hydro) > 0


def test_docstring_examples():
    # the examples in the module's docstrings are what `help(sphi)` shows a user
    import doctest

    import sphi._waves

    for module in (sphi, sphi._waves):
        r = doctest.testmod(module)
        assert r.attempted > 0 and r.failed == 0, f"{module.__name__}: {r}"


def test_a_3d_run_loads_as_n_by_3_arrays_and_plots_a_slab(tmp_path):
    """cases/hydrostatic3d.toml, coarse and short: the Python API in 3D (issue 30, item 4)."""
    case = sphi.Case.from_toml(ROOT / "cases" / "hydrostatic3d.toml")
    case.set("particles.spacing", 0.05).set("time.end", 0.01).set("fluid.0.initial_pressure", "hydrostatic")
    parts = case.particles()
    r = sphi.run(case, out=tmp_path / "t3", progress=False)
    assert r.summary["status"] == "completed" and r.summary["fluid_particles_lost"] == 0
    s = r.snapshot(-1)
    n = len(s["pressure"])
    assert s["position"].shape == (n, 3) and s["velocity"].shape == (n, 3) and s["sgs"].shape == (n, 6)
    fluid = s["kind"] == 0
    # the fluid block [0, 0.3]³ on the lattice (i + ½) Δx from domain.min = −0.1
    assert fluid.sum() == 6 ** 3 and s["position"][fluid].min() > 0 and s["position"][fluid].max() < 0.3
    # the probe near the bottom reads about ρ0 g (h0 − z) at the start from the hydrostatic state
    assert abs(r.probes["P"][0] / (1000 * 9.81 * 0.24) - 1) < 0.1
    assert parts["position"].shape == (6 ** 3, 3) and len(parts["z"]) == 6 ** 3
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    ax = sphi.plot.snapshot(r, -1, slab=(1, 0.105, 0.02))
    assert len(ax.collections) == 2
    # a slab one lattice plane thick (y = 0.105 m): 6 × 6 fluid particles in the x–z view
    assert len(ax.collections[1].get_offsets()) == 6 * 6


def test_an_stl_wall_is_found_next_to_its_case_file(tmp_path, monkeypatch):
    """A case's STL wall file is relative to the case file, from Python as from `sphi CASE`."""
    lo, hi = (0.3, 0.05, 0.0), (0.5, 0.2, 0.15)
    corner = lambda i: tuple(hi[a] if i >> a & 1 else lo[a] for a in range(3))
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    facets = []
    for q in quads:
        for tri in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
            verts = "\n".join("vertex %r %r %r" % corner(i) for i in tri)
            facets.append(f"facet normal 0 0 0\nouter loop\n{verts}\nendloop\nendfacet")
    (tmp_path / "obstacle.stl").write_text("solid box\n" + "\n".join(facets) + "\nendsolid box\n")
    text = (ROOT / "cases" / "hydrostatic3d.toml").read_text()
    text += '\n[[wall]]\nstl = { file = "obstacle.stl" }\n'
    text = text.replace("max = [0.3, 0.3, 0.3]", "max = [0.25, 0.3, 0.3]")
    (tmp_path / "case.toml").write_text(text)
    monkeypatch.chdir(ROOT)
    case = sphi.Case.from_toml(tmp_path / "case.toml").set("particles.spacing", 0.05)
    assert case.particles()["position"].shape[1] == 3
    with pytest.raises(sphi.CaseError, match="wall"):
        sphi.Case.from_toml(tmp_path / "case.toml").set("wall.1.stl.file", str(tmp_path / "none.stl")).particles()
