//! The time integrators (`time.integrator`): both are second order in Δt, measured on the
//! Taylor–Green vortex of cases/taylor_green.toml (32², no shifting: shifting moves the
//! particles by an amount ∝ Δt, a first-order operation outside the integrator) with a fixed
//! Δt against the same integrator at Δt/8; and they agree with each other to within that
//! error.

use sphi_core::case::Case;
use sphi_core::particles::Vector;

/// Velocities and positions at t = 0.04 s with the fixed step `dt`.
fn run(integrator: &str, dt: f64, euler_every: u64) -> (Vec<Vector<2>>, Vec<Vector<2>>) {
    let sets: Vec<String> = [
        "particles.spacing=0.03125".to_string(),
        "sph.shifting=0.0".into(),
        format!("time.integrator={integrator}"),
        format!("time.verlet_euler_every={euler_every}"),
        format!("time.dt={dt}"),
        "time.end=0.04".into(),
    ]
    .into();
    let case = Case::from_toml_str(include_str!("../../../cases/taylor_green.toml"), &sets).unwrap();
    let mut w = sphi_core::setup::build::<2>(&case).unwrap();
    let steps = (0.04 / dt).round() as usize;
    for _ in 0..steps {
        w.step().unwrap();
    }
    assert!((w.time() - 0.04).abs() < 1e-12);
    (w.particles().vel.clone(), w.particles().pos.clone())
}

/// The largest velocity difference between two runs (m/s; the vortex's U is 1 m/s).
fn diff(a: &(Vec<Vector<2>>, Vec<Vector<2>>), b: &(Vec<Vector<2>>, Vec<Vector<2>>)) -> f64 {
    a.0.iter().zip(&b.0).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max)
}

/// errors at Δt, Δt/2 against Δt/8; returns (e1, e2, observed order)
fn order(integrator: &str, euler_every: u64) -> (f64, f64, f64) {
    let dt = 8.0e-4; // the case's CFL 0.6 would take 1.9e-3
    let reference = run(integrator, dt / 8.0, euler_every);
    let e1 = diff(&run(integrator, dt, euler_every), &reference);
    let e2 = diff(&run(integrator, dt / 2.0, euler_every), &reference);
    // the reference's own error is (1/8)² of e1: correct the ratio for it
    let p = ((e1 - e1 / 64.0) / (e2 - e1 / 64.0)).log2();
    (e1, e2, p)
}

#[test]
fn the_predictor_corrector_is_second_order() {
    let (e1, e2, p) = order("predictor-corrector", 40);
    eprintln!("predictor-corrector: |Δu| {e1:.3e} (Δt), {e2:.3e} (Δt/2), order {p:.2}");
    assert!(p > 1.8 && p < 2.5, "observed order {p}");
}

/// Leapfrog without the periodic Euler step (only the first step is one): second order.
#[test]
fn verlet_is_second_order() {
    let (e1, e2, p) = order("verlet", 1_000_000);
    eprintln!("verlet: |Δu| {e1:.3e} (Δt), {e2:.3e} (Δt/2), order {p:.2}");
    assert!(p > 1.8 && p < 2.5, "observed order {p}");
}

/// The two integrators solve the same equations: at Δt/8 they agree to within the error of
/// either at Δt.
#[test]
fn the_integrators_agree() {
    let dt = 8.0e-4;
    let pc = run("predictor-corrector", dt / 8.0, 40);
    let v = run("verlet", dt / 8.0, 40);
    let pc_coarse = run("predictor-corrector", dt, 40);
    let (d, e) = (diff(&pc, &v), diff(&pc, &pc_coarse));
    eprintln!("|u_verlet − u_pc| at Δt/8 {d:.3e}; predictor–corrector's own error at Δt {e:.3e}");
    assert!(d < e, "{d} vs {e}");
}
