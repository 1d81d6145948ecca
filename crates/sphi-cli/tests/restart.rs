//! Checkpoints and `sphi resume` (issue 9, item 1): a run of 2T, a run of T resumed to 2T,
//! and a run interrupted mid-way and resumed produce bit-identical particles and series.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The hydrostatic tank from p = 0 (the release makes every field change from step to
/// step) with SPH-i n = 1, whose de-filtered fields are state a resume must restore too (the
/// case ships n = 0); sampling intervals that do not divide T, so that the end-of-run rows
/// and snapshot a resume must cut off are there.
fn args(end: f64, out: &Path) -> Vec<String> {
    let case = root().join("cases/hydrostatic.toml");
    let mut a: Vec<String> = vec!["sphi".into(), case.display().to_string()];
    // a time-dependent body force too: the resumed run must take it at the right times
    let table = "physics.body_force_table=[[0.0, 0.0, 0.0], [0.05, 0.5, 0.0]]".to_string();
    for s in [format!("time.end={end}"), "sph.order=1".into(), "output.snapshot_every=0.0035".into(), "output.probe_every=0.0007".into(), table] {
        a.push("--set".into());
        a.push(s);
    }
    a.extend(["--quiet".into(), "--out".into(), out.display().to_string()]);
    a
}

fn never() -> impl FnMut() -> bool + Send {
    || false
}

fn run(args: &[String], stop: &mut (dyn FnMut() -> bool + Send)) -> i32 {
    sphi_cli::run_with(args.iter().cloned(), stop)
}

/// (snapshot index, every dataset of every snapshot as bytes, probes.csv, energy.csv)
type Outputs = (Vec<(String, f64, u64)>, Vec<Vec<u8>>, String, String);

/// Every dataset of every snapshot, and both series, as bytes.
fn outputs(dir: &Path) -> Outputs {
    let h5 = dir.join("particles.h5");
    let index = sphi_cli::output::snapshot_index(&h5).unwrap();
    let mut data = Vec::new();
    for (name, _, _) in &index {
        for (field, d) in sphi_cli::output::read_snapshot(&h5, name).unwrap() {
            let mut bytes = field.into_bytes();
            match d {
                sphi_cli::output::FieldData::F64(_, v) => v.iter().for_each(|x| bytes.extend(x.to_bits().to_le_bytes())),
                sphi_cli::output::FieldData::I32(_, v) => v.iter().for_each(|x| bytes.extend(x.to_le_bytes())),
            }
            data.push(bytes);
        }
    }
    let probes = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    let energy = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
    (index, data, probes, energy)
}

fn assert_same(a: &Path, b: &Path) {
    let (ia, da, pa, ea) = outputs(a);
    let (ib, db, pb, eb) = outputs(b);
    assert_eq!(ia, ib, "snapshot times and steps");
    assert_eq!(da.len(), db.len());
    for (k, (x, y)) in da.iter().zip(&db).enumerate() {
        assert!(x == y, "dataset {k} differs");
    }
    assert_eq!(pa, pb, "probes.csv");
    assert_eq!(ea, eb, "energy.csv");
    let xa = std::fs::read_to_string(a.join("particles.xdmf")).unwrap();
    let xb = std::fs::read_to_string(b.join("particles.xdmf")).unwrap();
    assert_eq!(xa, xb, "particles.xdmf");
}

#[test]
fn resumed_runs_are_bit_identical_to_an_uninterrupted_one() {
    let base = std::env::temp_dir().join(format!("sphi-test-restart-{}", std::process::id()));
    let (full, halves, cut) = (base.join("full"), base.join("halves"), base.join("cut"));
    let t = 0.0125;
    assert_eq!(run(&args(2.0 * t, &full), &mut never()), 0);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(full.join("summary.json")).unwrap()).unwrap();
    let steps = summary["steps"].as_u64().unwrap();
    assert!(steps > 100, "{steps} steps: too few to test anything");

    // T on one thread (`--threads 1`), then `sphi resume DIR --set time.end=2T --threads 2`:
    // the same bits as the run of 2T on the default pool
    let mut first = args(t, &halves);
    first.extend(["--threads".into(), "1".into()]);
    assert_eq!(run(&first, &mut never()), 0);
    let threads = |dir: &Path| {
        let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
        s["threads"].as_u64().unwrap()
    };
    assert_eq!(threads(&halves), 1);
    let resume = |dir: &Path, extra: &[&str]| {
        let mut a: Vec<String> = vec!["sphi".into(), "resume".into(), dir.display().to_string(), "--quiet".into()];
        a.extend(extra.iter().map(|s| s.to_string()));
        run(&a, &mut never())
    };
    assert_eq!(resume(&halves, &["--set", &format!("time.end={}", 2.0 * t), "--threads", "2"]), 0);
    assert_eq!(threads(&halves), 2);
    assert_same(&full, &halves);

    // interrupted after 61 steps (between samples), then resumed
    let mut calls = 0;
    let mut stop = || {
        calls += 1;
        calls == 61
    };
    assert_eq!(run(&args(2.0 * t, &cut), &mut stop), 130);
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(cut.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "interrupted");
    assert_eq!(s["steps"], 61);
    assert_eq!(resume(&cut, &[]), 0);
    assert_same(&full, &cut);
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(cut.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "completed");
    assert_eq!(s["steps"], steps);
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn resume_without_a_checkpoint_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("sphi-test-nockpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("case.toml"), std::fs::read_to_string(root().join("cases/hydrostatic.toml")).unwrap()).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sphi")).arg("resume").arg(&dir).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("no checkpoint.h5"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The same with a moving piston and a control volume: the paddle's work, the walls'
/// motion and the ψ markers survive a checkpoint (cases/wave.toml, coarse and short); with
/// either integrator (Verlet's previous state is in the checkpoint, and the cut falls between
/// two of its Euler steps).
#[test]
fn a_resumed_wave_run_is_bit_identical() {
    for integrator in ["predictor-corrector", "verlet"] {
        a_resumed_wave_run_is_bit_identical_with(integrator);
    }
}

fn a_resumed_wave_run_is_bit_identical_with(integrator: &str) {
    let base = std::env::temp_dir().join(format!("sphi-test-restart-wave-{integrator}-{}", std::process::id()));
    let (full, cut) = (base.join("full"), base.join("cut"));
    let integrator = format!("time.integrator={integrator}");
    let args = |out: &Path| -> Vec<String> {
        let mut a: Vec<String> = vec!["sphi".into(), root().join("cases/wave.toml").display().to_string()];
        for s in [
            integrator.as_str(),
            "particles.spacing=0.02",
            "time.end=0.06",
            "output.snapshot_every=0.007",
            "output.probe_every=0.0013",
            "control_volume.min=[0.0, 0.0]",
            "control_volume.max=[0.05, 0.3]",
        ] {
            a.push("--set".into());
            a.push(s.into());
        }
        a.extend(["--quiet".into(), "--out".into(), out.display().to_string()]);
        a
    };
    assert_eq!(run(&args(&full), &mut never()), 0);
    let mut calls = 0;
    let mut stop = || {
        calls += 1;
        calls == 77
    };
    assert_eq!(run(&args(&cut), &mut stop), 130);
    let resume: Vec<String> = vec!["sphi".into(), "resume".into(), cut.display().to_string(), "--quiet".into()];
    assert_eq!(run(&resume, &mut never()), 0);
    assert_same(&full, &cut);
    // the run did something: the paddle worked, and the ψ column is there and counts water
    let energy = std::fs::read_to_string(full.join("energy.csv")).unwrap();
    let head: Vec<&str> = energy.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = energy.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    let col = |n: &str| last[head.iter().position(|h| *h == n).unwrap()];
    assert!(col("paddle_work") > 0.0 && col("psi_particles") > 0.0, "{energy}");
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(full.join("summary.json")).unwrap()).unwrap();
    assert!(s["steps"].as_u64().unwrap() > 100);
    assert_eq!(s["wave"]["breaker"], "plunging");
    assert!((s["wave"]["stroke_m"].as_f64().unwrap() - 0.1299).abs() < 1e-3);
    std::fs::remove_dir_all(&base).ok();
}

/// In 3D (cases/hydrostatic3d.toml, coarse and short, from p = 0): a run interrupted and
/// resumed is bit-identical to one that was not; its snapshots hold N×3 fields and the XDMF
/// index reads them as XYZ geometry (ParaView).
#[test]
fn a_resumed_3d_run_is_bit_identical_and_its_output_is_3d() {
    let base = std::env::temp_dir().join(format!("sphi-test-restart-3d-{}", std::process::id()));
    let (full, cut) = (base.join("full"), base.join("cut"));
    let args = |out: &Path| -> Vec<String> {
        let mut a: Vec<String> = vec!["sphi".into(), root().join("cases/hydrostatic3d.toml").display().to_string()];
        for s in ["particles.spacing=0.05", "time.end=0.025", "output.snapshot_every=0.0035", "output.probe_every=0.0007"] {
            a.push("--set".into());
            a.push(s.into());
        }
        a.extend(["--quiet".into(), "--out".into(), out.display().to_string()]);
        a
    };
    assert_eq!(run(&args(&full), &mut never()), 0);
    let mut calls = 0;
    let mut stop = || {
        calls += 1;
        calls == 23
    };
    assert_eq!(run(&args(&cut), &mut stop), 130);
    let resume = vec!["sphi".into(), "resume".into(), cut.display().to_string(), "--quiet".into()];
    assert_eq!(run(&resume, &mut never()), 0);
    assert_same(&full, &cut);
    let h5 = full.join("particles.h5");
    let index = sphi_cli::output::snapshot_index(&h5).unwrap();
    assert!(index.len() >= 5, "{} snapshots", index.len());
    let fields = sphi_cli::output::read_snapshot(&h5, &index[0].0).unwrap();
    let shape = |name: &str| match &fields.iter().find(|(n, _)| n == name).unwrap().1 {
        sphi_cli::output::FieldData::F64(s, _) | sphi_cli::output::FieldData::I32(s, _) => s.clone(),
    };
    let n = shape("pressure")[0];
    assert!(n > 500, "{n} particles");
    assert_eq!(shape("position"), vec![n, 3]);
    assert_eq!(shape("velocity"), vec![n, 3]);
    assert_eq!(shape("sgs"), vec![n, 6]);
    let xdmf = std::fs::read_to_string(full.join("particles.xdmf")).unwrap();
    assert!(xdmf.contains("GeometryType=\"XYZ\"") && xdmf.contains(&format!("Dimensions=\"{n} 3\"")), "{xdmf:.600}");
    std::fs::remove_dir_all(&base).ok();
}
