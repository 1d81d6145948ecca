//! `sphi CASE`: output files, overrides, bad input, and a short hydrostatic run.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn sphi(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sphi")).current_dir(root()).args(args).output().expect("run sphi");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphi-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write_case(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

const GOOD: &str = r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 0.3]
[[wall]]
points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
[physics]
c = 17.0
[time]
end = 0.01
"#;

#[test]
fn bad_cases_give_one_line_errors_naming_the_key() {
    let d = tmpdir("bad");
    for (edit, needle) in [
        (GOOD.replace("spacing = 0.01", "spacng = 0.01"), "spacng"),
        (GOOD.replace("spacing = 0.01", "spacing = -0.01"), "particles.spacing"),
        (GOOD.replace("max = [1.0, 0.3]", "max = [1.5, 0.3]"), "fluid[0]"),
        (GOOD.replace("c = 17.0", "c = nan"), "physics.c"),
        (GOOD.replace("end = 0.01", "end = \"soon\""), "end"),
        (GOOD.replace("[[wall]]", "[[wall]"), "TOML"),
        (GOOD.replace("min = [0.0, 0.0]\nmax = [1.0, 0.3]", "min = [-0.05, 0.0]\nmax = [1.0, 0.3]"), "overlaps wall[0]"),
    ] {
        let case = write_case(&d, &edit);
        let (code, _, err) = sphi(&[case.to_str().unwrap(), "--out", d.join("o").to_str().unwrap()]);
        assert_eq!(code, 1, "{needle}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{needle}: {err}");
        assert!(lines[0].starts_with("sphi: error:") && lines[0].contains(needle), "{needle}: {err}");
    }
    // a bad override names the key too
    let case = write_case(&d, GOOD);
    let (code, _, err) = sphi(&[case.to_str().unwrap(), "--set", "time.end=-1", "--out", d.join("o").to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("time.end"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

/// A shortened version of the hydrostatic validation (thesis 8.1), from the hydrostatic
/// state to 0.2 s, for the shipped SPH-i n = 1 and for standard SPH (n = 0): no particle
/// leaves the tank, every output file is written and readable, and the probe stays near
/// ρ0 g (h0 − y) = 2354.4 Pa. n = 0: mean over 0.05–0.2 s within 1%, every sample within 3%
/// (the start excites a ±2% acoustic oscillation that the pressure equation's diffusion
/// damps). n = 1: the hydrostatic state is not its discrete equilibrium (the 15-s run
/// settles at +0.8%, its top rows slightly compressed), and over the first 0.2 s the column
/// is still compressing towards it: the mean over 0.05–0.2 s is +1.7% (2026-12-18; +1.6% over
/// the last two whole acoustic periods 4h0/c = 0.07 s, so it is an offset, not the ringing),
/// samples −1.0% … +5.0%. The bounds, mean 2.5% and samples 6%, are therefore not a physical
/// criterion but the envelope of that start transient with a third of margin: what they
/// catch is a start that blows up or drifts away; the physical criterion (1% of ρ0 g (h0 − y)
/// once settled) is the 15-s validation's (docs/VALIDATION.md, "Hydrostatic tank (thesis 8.1)").
#[test]
fn short_hydrostatic_run_writes_everything() {
    for (order, mean_tol, sample_tol) in [(0, 0.01, 0.03), (1, 0.025, 0.06)] {
        let d = tmpdir(&format!("hydro{order}"));
        let (code, _, err) = sphi(&[
            "cases/hydrostatic.toml",
            "--set",
            "time.end=0.2",
            "--set",
            &format!("sph.order={order}"),
            "--set",
            "fluid.0.initial_pressure=hydrostatic",
            "--set",
            "output.snapshot_every=0.1",
            "--out",
            d.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(code, 0, "{err}");
        for f in ["particles.h5", "particles.xdmf", "probes.csv", "energy.csv", "summary.json", "case.toml"] {
            assert!(d.join(f).exists(), "{f} missing");
        }
        let probes = std::fs::read_to_string(d.join("probes.csv")).unwrap();
        let mut lines = probes.lines();
        assert_eq!(lines.next().unwrap(), "time,P");
        let vals: Vec<(f64, f64)> = lines
            .map(|l| {
                let mut it = l.split(',').map(|x| x.parse::<f64>().unwrap());
                (it.next().unwrap(), it.next().unwrap())
            })
            .collect();
        assert!(vals.len() > 15);
        for (t, p) in &vals {
            assert!((p - 2354.4).abs() < sample_tol * 2354.4, "n = {order}, t = {t}: P = {p}");
        }
        let late: Vec<f64> = vals.iter().filter(|(t, _)| *t >= 0.05).map(|v| v.1).collect();
        let mean = late.iter().sum::<f64>() / late.len() as f64;
        assert!((mean - 2354.4).abs() < mean_tol * 2354.4, "n = {order}: mean P = {mean}");
        let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["status"], "completed");
        assert_eq!(summary["particles"]["fluid"], 3000);
        assert_eq!(summary["fluid_particles_lost"], 0);
        assert!(summary["simulated_time"].as_f64().unwrap() >= 0.2 - 1e-9);
        // the scheme is named ("custom": the case names none) with its parts
        assert_eq!(summary["scheme"], "custom");
        let parts = summary["scheme_parts"].as_array().unwrap();
        assert!(parts.iter().any(|p| p.as_str().unwrap().starts_with("closure: Equation")), "{parts:?}");
        // HDF5: snapshots at 0, 0.1, 0.2 with every field of the right length
        let f = hdf5::File::open(d.join("particles.h5")).unwrap();
        let groups = f.member_names().unwrap();
        assert_eq!(groups.len(), 3, "{groups:?}");
        for g in &groups {
            let g = f.group(g).unwrap();
            let n = g.dataset("pressure").unwrap().shape()[0];
            assert_eq!(g.dataset("position").unwrap().shape(), vec![n, 2]);
            let kind: Vec<i32> = g.dataset("kind").unwrap().read_raw().unwrap();
            assert_eq!(kind.iter().filter(|k| **k == 0).count(), 3000);
            let pos: Vec<f64> = g.dataset("position").unwrap().read_raw().unwrap();
            for (i, k) in kind.iter().enumerate() {
                if *k == 0 {
                    let (x, y) = (pos[2 * i], pos[2 * i + 1]);
                    assert!((0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y), "fluid particle outside the tank: ({x}, {y})");
                }
            }
        }
        // XDMF: one grid per snapshot, every referenced dataset exists
        let x = std::fs::read_to_string(d.join("particles.xdmf")).unwrap();
        assert_eq!(x.matches("<Grid Name=\"snapshot_").count(), 3);
        for line in x.lines().filter(|l| l.contains("particles.h5:/")) {
            let path = line.split("particles.h5:/").nth(1).unwrap().split('<').next().unwrap();
            assert!(f.dataset(path).is_ok(), "XDMF references missing {path}");
        }
        std::fs::remove_dir_all(&d).ok();
    }
}

/// `--threads` takes a positive count: 0 or a word is a usage error naming the option, and
/// nothing is run or written.
#[test]
fn threads_must_be_a_positive_count() {
    let dir = tmpdir("threads");
    let out = dir.join("run");
    for bad in ["0", "two", "1.5"] {
        for cmd in [vec!["cases/hydrostatic.toml", "--threads", bad, "--out", out.to_str().unwrap()], vec!["resume", out.to_str().unwrap(), "--threads", bad]] {
            let (code, _, err) = sphi(&cmd);
            assert_eq!(code, 2, "{cmd:?}: {err}");
            assert!(err.contains("--threads"), "{cmd:?}: {err}");
            assert!(!out.exists(), "{cmd:?} wrote {}", out.display());
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn initial_file_relative_to_the_case_is_read_copied_and_resumable() {
    let dir = tmpdir("initial");
    // a 10 × 10 periodic box; the file gives u and the flag of its 100 particles
    let case = r#"
[domain]
min = [0.0, 0.0]
max = [0.1, 0.1]
periodic = [true, true]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0]
max = [0.1, 0.1]
[physics]
c = 10.0
gravity = [0.0, 0.0]
[sph]
kernel = "wendland-c2"
neighbours = 21
[pressure]
model = "tait"
[time]
end = 0.002
[initial]
file = "fields.csv"
"#;
    let path = write_case(&dir, case);
    let mut csv = String::from("# a shear wave\nu, flag\n");
    for k in 0..100 {
        let y = (k / 10) as f64 * 0.01 + 0.005;
        csv.push_str(&format!("{:.17e},{}\n", 0.1 * (2.0 * std::f64::consts::PI * y / 0.1).sin(), k % 3));
    }
    std::fs::write(dir.join("fields.csv"), &csv).unwrap();
    let out = dir.join("run");
    let (code, _, err) = sphi(&[path.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let h5 = out.join("particles.h5");
    let fields = sphi_cli::output::read_snapshot(&h5, "snapshot_000000").unwrap();
    let get = |name: &str| fields.iter().find(|(n, _)| n == name).map(|(_, d)| d).unwrap();
    let sphi_cli::output::FieldData::F64(_, vel) = get("velocity") else { panic!() };
    let sphi_cli::output::FieldData::I32(_, flag) = get("flag") else { panic!() };
    for k in 0..100 {
        let y = (k / 10) as f64 * 0.01 + 0.005;
        assert_eq!(vel[2 * k], 0.1 * (2.0 * std::f64::consts::PI * y / 0.1).sin(), "u of particle {k}");
        assert_eq!(flag[k], (k % 3) as i32);
    }
    // the run keeps a copy, which its case.toml names, so a resume finds it
    assert_eq!(std::fs::read_to_string(out.join("initial.csv")).unwrap(), csv);
    std::fs::remove_file(dir.join("fields.csv")).unwrap();
    let (code, _, err) = sphi(&["resume", out.to_str().unwrap(), "--quiet", "--set", "time.end=0.004"]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn initial_file_as_hdf5_gives_a_particle_layout() {
    let dir = tmpdir("initial-h5");
    // 3 particles in a box without blocks, from an HDF5 file with x, y, v and an integer flag
    let h5 = dir.join("layout.h5");
    {
        let f = hdf5::File::create(&h5).unwrap();
        let put = |name: &str, v: &[f64]| f.new_dataset::<f64>().shape([v.len()]).create(name).unwrap().write_raw(v).unwrap();
        put("x", &[0.02, 0.05, 0.08]);
        put("y", &[0.05, 0.05, 0.05]);
        put("v", &[0.0, 0.25, -0.5]);
        f.new_dataset::<i32>().shape([3]).create("flag").unwrap().write_raw(&[7, -1, 2]).unwrap();
    }
    let case = r#"
[domain]
min = [0.0, 0.0]
max = [0.1, 0.1]
[particles]
spacing = 0.01
[physics]
c = 10.0
gravity = [0.0, 0.0]
[time]
end = 0.001
[initial]
file = "layout.h5"
"#;
    let path = write_case(&dir, case);
    let out = dir.join("run");
    let (code, _, err) = sphi(&[path.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let fields = sphi_cli::output::read_snapshot(&out.join("particles.h5"), "snapshot_000000").unwrap();
    let get = |name: &str| fields.iter().find(|(n, _)| n == name).map(|(_, d)| d).unwrap();
    let sphi_cli::output::FieldData::F64(shape, pos) = get("position") else { panic!() };
    assert_eq!(shape, &vec![3, 2]);
    assert_eq!(pos, &vec![0.02, 0.05, 0.05, 0.05, 0.08, 0.05]);
    let sphi_cli::output::FieldData::F64(_, vel) = get("velocity") else { panic!() };
    assert_eq!(vel, &vec![0.0, 0.0, 0.0, 0.25, 0.0, -0.5]);
    let sphi_cli::output::FieldData::I32(_, flag) = get("flag") else { panic!() };
    assert_eq!(flag, &vec![7, -1, 2]);
    assert!(out.join("initial.h5").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// `sphi bench`: one row per method and thread count; the standard-SPH row has the
/// neighbour count of h = 1.414 Δx (20 on the square lattice inside the water, fewer at
/// the surface and walls), its phases add up to at most the step, and the memory per
/// particle is the solver's (hundreds of bytes, not zero, not megabytes). A method name it
/// does not know is an error that names it.
#[test]
fn bench_times_the_phases() {
    let (code, out, err) = sphi(&["bench", "--particles", "3000", "--methods", "sph,sphi-n1-21", "--threads", "1,2", "--seconds", "0.2"]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<Vec<String>> = out
        .lines()
        .filter(|l| l.starts_with("| sph"))
        .map(|l| l.split('|').map(|c| c.trim().to_string()).collect())
        .collect();
    assert_eq!(rows.len(), 4, "{out}");
    let num = |r: &Vec<String>, k: usize| r[k].parse::<f64>().unwrap_or_else(|_| panic!("column {k} of {r:?}"));
    for r in &rows {
        // columns: 1 method, 3 neighbours, 8–13 phases, 14 step, 16 bytes/particle
        // Each of the six phases and the step is printed to 0.01 ms, so the printed sum may
        // exceed the printed step by up to 7 × 0.005 ms of rounding (CI once saw 7.73 > 7.71).
        let phases: f64 = (8..=13).map(|k| num(r, k)).sum();
        assert!(phases <= num(r, 14) * 1.001 + 0.035 + 1e-9, "phases {phases} > step {}: {r:?}", num(r, 14));
        assert!(num(r, 16) > 200.0 && num(r, 16) < 5000.0, "{r:?}");
        assert!(num(r, 6) > 0.0, "{r:?}");
    }
    let nb = num(&rows[0], 3);
    assert!(rows[0][1] == "sph" && (14.0..=20.5).contains(&nb), "{:?}", rows[0]);
    let (code, _, err) = sphi(&["bench", "--methods", "sph-fast"]);
    assert_ne!(code, 0);
    assert!(err.contains("sph-fast") && !err.contains("panicked"), "{err}");
}

/// A run never replaces another run's results unasked: into a directory that holds them it
/// stops with an error naming `--overwrite` and `sphi resume`, and leaves every file as it
/// was; with `--overwrite` it runs.
#[test]
fn a_second_run_into_a_run_directory_needs_overwrite() {
    let d = tmpdir("overwrite");
    let case = write_case(&d, GOOD);
    let out = d.join("o");
    let (code, _, err) = sphi(&[case.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let files = ["probes.csv", "energy.csv", "particles.h5", "summary.json", "checkpoint.h5"];
    let before: Vec<Vec<u8>> = files.iter().map(|f| std::fs::read(out.join(f)).unwrap()).collect();
    let (code, _, err) = sphi(&[case.to_str().unwrap(), "--quiet", "--set", "time.end=0.001", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--overwrite") && err.contains("sphi resume") && err.lines().count() == 1, "{err}");
    for (f, b) in files.iter().zip(&before) {
        assert_eq!(&std::fs::read(out.join(f)).unwrap(), b, "{f} changed");
    }
    let (code, _, err) = sphi(&[case.to_str().unwrap(), "--quiet", "--overwrite", "--set", "time.end=0.001", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_ne!(std::fs::read(out.join("probes.csv")).unwrap(), before[0], "--overwrite did not run");
    std::fs::remove_dir_all(&d).ok();
}
