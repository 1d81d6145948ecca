//! The Taylor–Green vortex of cases/taylor_green.toml, short: 32 × 32 particles to t = 0.5 s
//! (Re = 100, c = 10 U). The decay rate of the largest speed, as PySPH's example measures
//! it (the least-squares slope of ln max|u| in time), against the exact −2νk²; the same
//! without shifting and density diffusion (standard WCSPH) loses the vortex to particle
//! disorder, so the measure tells the methods apart.

use sphi_core::case::Case;
use std::f64::consts::PI;

/// (decay-rate error, L1 speed error at the end) of the shipped case at 32², to t = 0.5.
fn taylor_green(extra: &[&str]) -> (f64, f64) {
    let mut sets = vec!["particles.spacing=0.03125".to_string(), "time.end=0.5".to_string()];
    sets.extend(extra.iter().map(|s| s.to_string()));
    let case = Case::from_toml_str(include_str!("../../../cases/taylor_green.toml"), &sets).unwrap();
    let mut w = sphi_core::setup::build::<2>(&case).unwrap();
    let (nu, k) = (0.01, 2.0 * PI);
    let b = -2.0 * nu * k * k;
    let (mut ts, mut ln_max) = (Vec::new(), Vec::new());
    let mut next = 0.0;
    let mut l1 = 0.0;
    loop {
        let t = w.time();
        if t + 1e-12 >= next {
            let p = w.particles();
            let e = (b * t).exp();
            let (mut max, mut err, mut norm) = (0.0f64, 0.0, 0.0);
            for i in 0..p.len() {
                let (x, y) = (p.pos[i][0], p.pos[i][1]);
                let exact = e * ((k * x).cos() * (k * y).sin()).hypot((k * x).sin() * (k * y).cos());
                max = max.max(p.vel[i].norm());
                err += (p.vel[i].norm() - exact).abs();
                norm += exact;
            }
            ts.push(t);
            ln_max.push(max.ln());
            l1 = err / norm;
            next += 0.05;
        }
        if t >= 0.5 - 1e-12 {
            break;
        }
        w.step().unwrap();
    }
    let n = ts.len() as f64;
    let (mt, my) = (ts.iter().sum::<f64>() / n, ln_max.iter().sum::<f64>() / n);
    let slope = ts.iter().zip(&ln_max).map(|(t, y)| (t - mt) * (y - my)).sum::<f64>() / ts.iter().map(|t| (t - mt).powi(2)).sum::<f64>();
    (slope / b - 1.0, l1)
}

#[test]
fn the_shipped_method_holds_the_decay_rate_within_3_percent() {
    let (rate, l1) = taylor_green(&[]);
    eprintln!("shipped method at 32²: decay-rate error {rate:+.4}, L1 {l1:.4}");
    assert!(rate.abs() < 0.03, "decay-rate error {rate}");
    assert!(l1 < 0.05, "L1 speed error {l1}");
}

#[test]
fn standard_wcsph_loses_the_vortex() {
    let (rate, l1) = taylor_green(&["sph.shifting=0.0", "pressure.delta=0.0"]);
    eprintln!("WCSPH at 32²: decay-rate error {rate:+.4}, L1 {l1:.4}");
    assert!(rate.abs() > 0.1 || l1 > 0.1, "decay-rate error {rate}, L1 {l1}");
}
