//! The `sphi filter` command, run as a user would.

use std::process::Command;

fn sphi(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sphi")).args(args).output().expect("run sphi");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = sphi(args);
    assert_eq!(code, 0, "stderr: {err}");
    serde_json::from_str(&out).expect("valid JSON")
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Acceptance: `filter --kernel rational --p 9 --order 4 --json` gives the Fig 3.7 exact
/// column (to 1e-6 where the thesis's printed digits allow it; see tests/fig37.rs of
/// sphi-core and docs/THEORY.md for L_2 and L_4).
#[test]
fn json_reproduces_figure_3_7() {
    let v = json(&["filter", "--kernel", "rational", "--p", "9", "--order", "4", "--json"]);
    assert_eq!(v["kernel"], "rational");
    assert_eq!(v["p"], 9);
    assert_eq!(v["dim"], 2);
    let l = floats(&v["L_exact"]);
    let printed = [0.15915494, -0.0347461, 0.0154226, -0.0103981, 0.00942152];
    for k in [0usize, 1, 3] {
        assert!(((l[k] - printed[k]) / printed[k]).abs() < 1e-6, "L_{k} = {}", l[k]);
    }
    assert!((l[2] - printed[2]).abs() <= 5e-8);
    assert!(((l[4] - printed[4]) / printed[4]).abs() < 3e-5);
    let approx = v["L_approx"].as_array().unwrap();
    assert_eq!(approx.len(), 4);
    for (n, row) in approx.iter().enumerate() {
        let row = floats(row);
        assert_eq!(row.len(), 5);
        for k in 0..=n + 1 {
            assert!((row[k] - l[k]).abs() < 1e-12, "φ_{} L_{k}", n + 1);
        }
    }
    assert_eq!(floats(&v["J"]).len(), 5);
    assert!((floats(&v["M"])[0] - 1.0).abs() < 1e-14);
}

#[test]
fn text_table_marks_truncated_moments() {
    let (code, out, _) = sphi(&["filter", "--kernel", "rational", "--p", "9", "--order", "4"]);
    assert_eq!(code, 0);
    assert!(out.contains("-0.034746102"));
    // L_4 row: three starred entries (φ_1..φ_3), then φ_4 and exact unstarred
    let row = out.lines().find(|l| l.starts_with("L_4")).unwrap();
    assert_eq!(row.matches('*').count(), 3, "{row}");
}

#[test]
fn spectrum_trades_dissipation_for_instability() {
    let v = json(&["filter", "--kernel", "wendland-c6", "--order", "3", "--json", "--spectrum"]);
    let cd = floats(&v["spectrum"]["c_dissip"]);
    let ci = floats(&v["spectrum"]["c_instab"]);
    assert_eq!(cd.len(), 4);
    for n in 1..4 {
        // 3.7: raising n lowers numerical dissipation and raises the instability measure
        assert!(cd[n] < cd[n - 1] && ci[n] > ci[n - 1], "n {n}: {cd:?} {ci:?}");
    }
    assert!(cd.iter().chain(&ci).all(|c| (0.0..=1.0).contains(c)));
    assert_eq!(v["spectrum"]["positivity"]["positive_definite"], true);
}

#[test]
fn bad_input_is_a_one_line_error() {
    for (args, needle) in [
        (vec!["filter", "--kernel", "gauss"], "unknown kernel `gauss`"),
        (vec!["filter", "--kernel", "wendland-c2", "--p", "3"], "takes no parameter `p`"),
        (vec!["filter", "--p", "0"], "`p` = 0"),
        (vec!["filter", "--dim", "4"], "--dim must be 2 or 3"),
        (vec!["filter", "--order", "40"], "--order must be at most 12"),
        (vec!["filter", "--deconvolution", "magic"], "unknown --deconvolution `magic`"),
        (vec!["filter", "--kernel", "gaussian", "--cutoff", "NaN"], "`cutoff` = NaN"),
    ] {
        let (code, out, err) = sphi(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(out.is_empty());
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: {err}");
        assert!(lines[0].starts_with("sphi: error:") && lines[0].contains(needle), "{args:?}: {err}");
    }
    // clap's own errors (bad number) exit 2 and name the flag
    let (code, _, err) = sphi(&["filter", "--p", "nine"]);
    assert_eq!(code, 2);
    assert!(err.contains("--p"));
}

#[test]
fn even_p_warns_and_reports_indefinite_transform() {
    let (code, out, err) = sphi(&["filter", "--p", "6", "--order", "2", "--spectrum"]);
    assert_eq!(code, 0);
    assert!(err.contains("warning") && err.contains("even p = 6"), "{err}");
    assert!(out.contains("indefinite"), "{out}");
}

#[test]
fn h5_profiles_are_normalised() {
    let dir = std::env::temp_dir().join(format!("sphi-filter-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("w.h5");
    let (code, _, err) = sphi(&["filter", "--kernel", "wendland-c4", "--order", "2", "--h5", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let f = hdf5::File::open(&path).unwrap();
    let q: Vec<f64> = f.dataset("q").unwrap().read_raw().unwrap();
    let w: Vec<f64> = f.dataset("w").unwrap().read_raw().unwrap();
    let phi = f.dataset("phi").unwrap();
    assert_eq!(phi.shape(), vec![3, q.len()]);
    // 2π ∫ q w dq = 1 by the trapezoidal rule on the sampled profile
    let mut s = 0.0;
    for i in 1..q.len() {
        s += 0.5 * (q[i] - q[i - 1]) * (q[i] * w[i] + q[i - 1] * w[i - 1]);
    }
    assert!((2.0 * std::f64::consts::PI * s - 1.0).abs() < 1e-4, "{s}");
    let phi: Vec<f64> = phi.read_raw().unwrap();
    assert_eq!(&phi[..q.len()], &w[..], "φ_0 = w");
    std::fs::remove_dir_all(&dir).ok();
}
