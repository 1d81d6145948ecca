//! Morris, Fox & Zhu's laminar viscous term (`viscosity.operator = "morris"`) sums w'(r)/r,
//! the monotone kernel's, at every order n: on a disordered arrangement its Laplacian of a
//! quadratic velocity stays near ν∇²u, where ∇φ_n's version (its negative lobe's weights
//! of the other sign) is far off and makes the Taylor–Green vortex at n = 1 decay too
//! slowly (docs/THEORY.md, "The Taylor–Green vortex").

use sphi_core::case::ViscousOperator;
use sphi_core::particles::Vector;
use sphi_core::setup::lattice::{inside, periodic_box, quiet_case, smoothing_length, table, SplitMix};
use sphi_core::KernelSpec;

const N: usize = 30;
const DX: f64 = 0.01;
const NU: f64 = 1e-3;

/// The mean Morris acceleration over the interior of a 30 × 30 patch displaced by up to
/// ±`jitter` Δx and carrying u = (x², 0), relative to ν∇²u = (2ν, 0).
fn laplacian_error(n: usize, jitter: f64) -> f64 {
    let h = smoothing_length(21.0, DX);
    let mut case = quiet_case(DX, 10.0);
    case.viscosity.operator = ViscousOperator::Morris;
    case.physics.nu = NU;
    let mut w = periodic_box(N, N, DX, &case, h, table(&KernelSpec::QuinticSpline, 2, n).unwrap(), [false, false]);
    let mut rng = SplitMix(5);
    for i in 0..w.state.particles.len() {
        w.state.particles.pos[i] += Vector::<2>::new(rng.next_f64(), rng.next_f64()) * (jitter * DX);
        let x = w.state.particles.pos[i][0];
        w.state.particles.vel[i] = Vector::<2>::new(x * x, 0.0);
    }
    w.evaluate();
    let interior = inside(&w, N as f64 * DX, w.radius() + DX);
    let mean = interior.iter().map(|&i| w.rates.momentum[i].acc).sum::<Vector<2>>() / interior.len() as f64;
    (mean - Vector::<2>::new(2.0 * NU, 0.0)).norm() / (2.0 * NU)
}

#[test]
fn morris_laplacian_holds_on_a_disordered_arrangement_at_every_order() {
    for n in [0, 1, 2] {
        let (lattice, disordered) = (laplacian_error(n, 0.0), laplacian_error(n, 0.2));
        eprintln!("n = {n}: mean |a − ν∇²u| / |ν∇²u|: lattice {lattice:.2e}, ±0.2 Δx {disordered:.2e}");
        assert!(lattice < 2e-2 && disordered < 3e-2, "n = {n}: {lattice:e}, {disordered:e}");
    }
}

/// Morris's term of the shear wave u = (sin k x_{D−1}, 0, …), k = 2π, on the arrangement
/// a case (`text`, with `sets`) lays, projected on ν∇²u = −νk² u: 1 for an exact operator.
/// Density, mass and pressure uniform (the cases' masses follow their initial pressure
/// fields).
fn shear_ratio<const D: usize>(text: &str, sets: &[String]) -> f64 {
    let case = sphi_core::case::Case::from_toml_str(text, sets).unwrap();
    let mut w = sphi_core::setup::build::<D>(&case).unwrap();
    let (k, nu, rho0) = (2.0 * std::f64::consts::PI, case.physics.nu, case.physics.rho0);
    let p = &mut w.state.particles;
    for i in 0..p.len() {
        p.vel[i] = Vector::<D>::from_fn(|a, _| if a == 0 { (k * p.pos[i][D - 1]).sin() } else { 0.0 });
        (p.rho[i], p.mass[i], p.p[i]) = (rho0, rho0 * case.particles.spacing.powi(D as i32), 0.0);
    }
    w.evaluate();
    let p = &w.state.particles;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..p.len() {
        num += w.rates.momentum[i].acc.dot(&p.vel[i]);
        den += -nu * k * k * p.vel[i].norm_squared();
    }
    num / den
}

/// [`shear_ratio`] on the Beltrami case's 3D arrangement (Wendland C2, N_n 50, 12³
/// periodic) jittered by ±`jitter` Δx, the raw term or normalised.
fn shear_ratio_3d(jitter: f64, normalise: bool) -> f64 {
    let sets = [format!("particles.spacing={}", 1.0 / 12.0), format!("particles.jitter={jitter}"), format!("viscosity.normalise={normalise}"), "viscosity.defilter=false".into()];
    shear_ratio::<3>(include_str!("../../../cases/beltrami3d.toml"), &sets)
}

/// With the small support of Wendland C2 at N_n 50 in 3D (radius 2.3 Δx) the term is weaker
/// on a disordered arrangement than on the lattice (measured at 12³, ±0.3 Δx: 0.939 against
/// 0.972; the lattice's shortfall is the smoothing error at kh = 0.6), and dividing it by its
/// moment there (`viscosity.normalise`) takes most of the difference out (0.968 against
/// 0.976) (docs/THEORY.md, "Three dimensions").
#[test]
fn the_normalised_morris_term_holds_on_a_disordered_3d_arrangement() {
    let (raw, normalised) = (shear_ratio_3d(0.3, false), shear_ratio_3d(0.3, true));
    let (raw_lattice, normalised_lattice) = (shear_ratio_3d(0.0, false), shear_ratio_3d(0.0, true));
    eprintln!("Morris's ratio to ν∇²u, 12³: lattice {raw_lattice:.5} (normalised {normalised_lattice:.5}), ±0.3 Δx {raw:.5} (normalised {normalised:.5})");
    assert!((normalised - normalised_lattice).abs() < 0.5 * (raw - raw_lattice).abs(), "raw {raw_lattice} → {raw}, normalised {normalised_lattice} → {normalised}");
}

#[test]
fn normalising_a_term_that_is_not_morris_is_refused() {
    let e = sphi_core::case::Case::from_toml_str(include_str!("../../../cases/beltrami3d.toml"), &["viscosity.operator=stress".to_string()])
        .expect_err("normalise with the stress operator accepted")
        .to_string();
    assert!(e.contains("viscosity.normalise"), "{e}");
}

/// [`shear_ratio`] on the Taylor–Green case's arrangement (quintic spline, N_n 21, n²
/// periodic) jittered by ±`jitter` Δx.
fn shear_ratio_2d(n: usize, jitter: f64, defilter: bool, normalise: bool) -> f64 {
    let sets = [format!("particles.spacing={}", 1.0 / n as f64), format!("particles.jitter={jitter}"), format!("viscosity.defilter={defilter}"), format!("viscosity.normalise={normalise}")];
    shear_ratio::<2>(include_str!("../../../cases/taylor_green.toml"), &sets)
}

/// On the lattice Morris's term (normalised: the lattice's own second moment, 1.0005 of the
/// continuum's at h = 1.29 Δx, divided out) is short of ν∇²u by its smoothing error βk²,
/// second order; of the de-filtered velocity u − βL(u) it is short by O(h⁴) (measured
/// −3.1e-2, −7.7e-3, −1.9e-3 raw; −1.3e-3, −8.7e-5, −6.3e-6 de-filtered at 16², 32², 64²)
/// (docs/THEORY.md, "De-filtering Morris's term").
#[test]
fn the_defiltered_morris_term_converges_at_fourth_order() {
    let errors = |defilter| [16, 32, 64].map(|n| (shear_ratio_2d(n, 0.0, defilter, true) - 1.0).abs());
    let (raw, de) = (errors(false), errors(true));
    let order = |e: [f64; 3]| (e[0] / e[2]).log2() / 2.0;
    eprintln!("|ratio − 1| at 16², 32², 64²: raw {raw:?} (order {:.2}), de-filtered {de:?} (order {:.2})", order(raw), order(de));
    assert!((1.7..2.3).contains(&order(raw)), "raw order {}", order(raw));
    assert!(order(de) > 3.5, "de-filtered order {}", order(de));
    assert!(de[1] < 0.05 * raw[1], "32²: {} against {}", de[1], raw[1]);
}

#[test]
fn defiltering_a_term_that_is_not_morris_is_refused() {
    let e = sphi_core::case::Case::from_toml_str(include_str!("../../../cases/taylor_green.toml"), &["viscosity.operator=stress".into(), "viscosity.defilter=true".into()])
        .expect_err("defilter with the stress operator accepted")
        .to_string();
    assert!(e.contains("viscosity.defilter"), "{e}");
}
