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
