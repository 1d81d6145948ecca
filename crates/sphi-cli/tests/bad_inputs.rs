//! tests/bad_inputs/*.toml: each file's first line `# expect: TEXT` names the text its
//! one-line error must contain; a second line `# line: N` says where the defect is, and
//! the error must name that line (every file whose defect is in the text has one). The run must fail with exit code 1, print exactly one line
//! on stderr and never panic.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn sphi(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sphi")).current_dir(root()).args(args).output().expect("run sphi");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn check(args: &[&str], expect: &str, what: &str) {
    let (code, err) = sphi(args);
    assert_eq!(code, 1, "{what}: exit code {code}: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{what}: not one line: {err}");
    assert!(lines[0].starts_with("sphi: error:"), "{what}: {err}");
    assert!(lines[0].contains(expect), "{what}: expected {expect:?} in {err}");
    assert!(!err.contains("panicked"), "{what}: {err}");
}

#[test]
fn every_bad_input_gives_its_error() {
    let dir = root().join("tests/bad_inputs");
    let out = std::env::temp_dir().join(format!("sphi-test-bad-{}", std::process::id()));
    let mut n = 0;
    let mut located = 0;
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect();
    files.sort();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let expect = text.lines().next().and_then(|l| l.strip_prefix("# expect: ")).unwrap_or_else(|| panic!("{}: no `# expect:` line", f.display()));
        check(&[f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"], expect, &f.display().to_string());
        // and it names the case file, for parse and set-up errors alike
        check(&[f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"], f.to_str().unwrap(), &f.display().to_string());
        if let Some(line) = text.lines().nth(1).and_then(|l| l.strip_prefix("# line: ")) {
            check(&[f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"], &format!(": line {line}: "), &f.display().to_string());
            located += 1;
        }
        n += 1;
    }
    assert!(n >= 25, "only {n} bad inputs");
    assert!(located + 1 >= n, "only {located} of {n} bad inputs say where the defect is");
    // nothing was written for any of them
    assert!(!out.join("particles.h5").exists());
}

#[test]
fn unwritable_output_directory_is_named() {
    let blocker = std::env::temp_dir().join(format!("sphi-test-file-{}", std::process::id()));
    std::fs::write(&blocker, "a file, not a directory").unwrap();
    let out = blocker.join("run");
    check(&["cases/hydrostatic.toml", "--out", out.to_str().unwrap(), "--quiet"], "cannot create the output directory", "file in the way");
    check(&["cases/hydrostatic.toml", "--out", "/proc/sphi-cannot-write", "--quiet"], "/proc/sphi-cannot-write", "/proc");
    std::fs::remove_file(&blocker).ok();
}
