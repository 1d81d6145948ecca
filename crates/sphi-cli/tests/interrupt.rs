//! A run stopped by SIGINT ends cleanly; one killed with SIGKILL leaves every completed
//! snapshot and the CSV series readable (issue 9, item 2).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The hydrostatic tank for a long time, snapshots every 1 ms of simulated time, with
/// `extra` arguments.
fn start(out: &Path, extra: &[&str]) -> Child {
    let _ = std::fs::remove_dir_all(out);
    Command::new(env!("CARGO_BIN_EXE_sphi"))
        .current_dir(root())
        .args(["cases/hydrostatic.toml", "--set", "time.end=100", "--set", "output.snapshot_every=0.001", "--set", "output.probe_every=0.0005", "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .stderr(Stdio::piped())
        .spawn()
        .expect("start sphi")
}

fn snapshots(out: &Path) -> usize {
    std::fs::read_to_string(out.join("particles.xdmf")).map(|x| x.matches("<Grid Name=\"snapshot").count()).unwrap_or(0)
}

fn wait_for_snapshots(out: &Path, n: usize) {
    let t = Instant::now();
    while snapshots(out) < n {
        assert!(t.elapsed() < Duration::from_secs(300), "no {n} snapshots after 300 s");
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill").args([sig, &child.id().to_string()]).status().expect("kill").success();
    assert!(ok);
}

fn read_series(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let ncol = lines.next().unwrap().split(',').count();
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap_or_else(|_| panic!("bad number in {l:?}"))).collect();
            assert_eq!(v.len(), ncol, "short row {l:?} in {}", path.display());
            v
        })
        .collect()
}

#[test]
fn sigint_ends_the_run_cleanly() {
    let out = std::env::temp_dir().join(format!("sphi-test-sigint-{}", std::process::id()));
    // on a pool of its own, whose workers run the time loop and its stop rule
    let child = start(&out, &["--threads", "2"]);
    wait_for_snapshots(&out, 3);
    signal(&child, "-INT");
    let res = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at t ="), "{err}");
    assert!(err.contains(&format!("sphi resume {}", out.display())), "the message says how to resume: {err}");
    assert!(out.join("checkpoint.h5").exists(), "a checkpoint is written");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert_eq!(summary["threads"], 2);
    // the last snapshot is the interrupted state, and the series end there too
    let index = sphi_cli::output::snapshot_index(&out.join("particles.h5")).unwrap();
    let (_, t_last, step_last) = index.last().unwrap().clone();
    assert_eq!(step_last, summary["steps"].as_u64().unwrap());
    let probes = read_series(&out.join("probes.csv"));
    assert!((probes.last().unwrap()[0] - t_last).abs() < 1e-12);
    assert_eq!(snapshots(&out), index.len(), "XDMF lists every snapshot");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn sigkill_leaves_readable_results() {
    let out = std::env::temp_dir().join(format!("sphi-test-sigkill-{}", std::process::id()));
    let mut child = start(&out, &[]);
    wait_for_snapshots(&out, 4);
    signal(&child, "-KILL");
    child.wait().unwrap();
    let index = sphi_cli::output::snapshot_index(&out.join("particles.h5")).unwrap();
    assert!(index.len() >= 4, "{} snapshots", index.len());
    for (name, t, _) in &index {
        let fields = sphi_cli::output::read_snapshot(&out.join("particles.h5"), name).unwrap();
        assert_eq!(fields.len(), 16, "{name} at t = {t}");
    }
    // every snapshot the XDMF lists is in the HDF5 file
    assert!(snapshots(&out) <= index.len());
    assert!(read_series(&out.join("probes.csv")).len() >= 2);
    assert!(read_series(&out.join("energy.csv")).len() >= 2);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "running");
    std::fs::remove_dir_all(&out).ok();
}
