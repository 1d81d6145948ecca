//! The turbulence diagnostics (4.15)–(4.19), (7.22) on analytic velocity fields on a
//! regular lattice: uniform flow has none; a simple shear u = (γy, 0) has
//! k̃ = ¼ γ² h² m₂ with m₂ = ∫ q² w(q) d²q (the continuum value of ½ Σ ρ |u_j − ũ_i|² w dΩ / ρ̃,
//! since ũ = u for a linear field), a dissipation rate ε̃ = ν γ² (the viscous dissipation of
//! a simple shear: ∫ y² (w'(r)/r) d²r = −∫ w d²r = −1, for φ_n as for w), vorticity −γ and
//! P_ω = −μ γ² × area.

use sphi_core::diagnostics::{turbulence, turbulence_totals};
use sphi_core::setup::lattice::{periodic_box, quiet_case, smoothing_length, table};
use sphi_core::particles::Vector;
use sphi_core::KernelSpec;

const N: usize = 40;
const DX: f64 = 0.01;

const NU: f64 = 1e-3;

/// The lattice in a simple shear u = (γy, 0), ν = 1e-3 and Smagorinsky's C_s.
fn sheared_les(n: usize, gamma: f64, smagorinsky: f64) -> sphi_core::world::World<2> {
    let h = smoothing_length(40.0, DX);
    let mut case = quiet_case(DX, 10.0);
    case.physics.nu = NU;
    case.viscosity.smagorinsky = smagorinsky;
    let mut w = periodic_box(N, N, DX, &case, h, table(&KernelSpec::WendlandC2, 2, n).unwrap(), [false, false]);
    for i in 0..w.state.particles.len() {
        w.state.particles.vel[i] = Vector::<2>::new(gamma * w.state.particles.pos[i][1], 0.0);
    }
    w.evaluate();
    w
}

fn sheared(n: usize, gamma: f64) -> sphi_core::world::World<2> {
    sheared_les(n, gamma, 0.0)
}

fn interior(w: &sphi_core::world::World<2>) -> Vec<usize> {
    sphi_core::setup::lattice::inside(w, N as f64 * DX, 2.0 * w.radius() + 0.5 * DX)
}

#[test]
fn uniform_flow_has_no_turbulence() {
    let mut w = sheared(0, 0.0);
    for v in w.state.particles.vel.iter_mut() {
        *v = Vector::<2>::new(0.3, -0.2);
    }
    w.evaluate();
    let t = turbulence(&w, None);
    for i in interior(&w) {
        assert!(t.tke[i].abs() < 1e-20 && t.dissipation[i].abs() < 1e-18 && t.vorticity[i].abs() < 1e-12, "particle {i}");
        assert!(t.sgs[i].iter().all(|x| x.abs() < 1e-16));
    }
}

#[test]
fn simple_shear_has_the_analytic_tke_dissipation_and_vorticity() {
    let gamma = 2.0;
    for n in 0..=1 {
        let w = sheared(n, gamma);
        let t = turbulence(&w, None);
        let h = w.scheme.h;
        // m₂ = ∫ q² w(q) 2π q dq for Wendland C2 in 2D, w(q) = 7/(4π) (1 − q/2)⁴ (2q + 1), q < 2
        let steps = 20000;
        let m2: f64 = (0..steps)
            .map(|k| {
                let q = 2.0 * (k as f64 + 0.5) / steps as f64;
                q * q * 7.0 / (4.0 * std::f64::consts::PI) * (1.0 - q / 2.0).powi(4) * (2.0 * q + 1.0) * 2.0 * std::f64::consts::PI * q * (2.0 / steps as f64)
            })
            .sum();
        let k_exact = 0.25 * gamma * gamma * h * h * m2;
        let eps_exact = NU * gamma * gamma;
        for i in interior(&w) {
            assert!((t.tke[i] / k_exact - 1.0).abs() < 0.02, "n = {n}: k̃ = {:e} against {k_exact:e}", t.tke[i]);
            // the lattice sum of y² φ'/r differs from its integral −1 by ~1% for w and ~8%
            // for φ_1 at N_n = 40 (docs/THEORY.md, "Lattice consistency of ∇φ_n")
            let tol = [0.03, 0.1][n];
            assert!((t.dissipation[i] / eps_exact - 1.0).abs() < tol, "n = {n}: ε̃ = {:e} against {eps_exact:e}", t.dissipation[i]);
            assert!((t.vorticity[i] + gamma).abs() < tol * gamma, "n = {n}: ω = {}", t.vorticity[i]);
            // the SGS tensor of a shear in x: only H_xx = 2 ρ̃ k̃
            assert!((t.sgs[i][0] / (2.0 * w.state.particles.rho_s[i] * t.tke[i]) - 1.0).abs() < 1e-9 && t.sgs[i][2].abs() < 1e-12);
        }
        // P_ω = −μ Σ ω² dΩ ≈ −μ γ² × area, the lattice's edges included (ω there is poorer)
        let tot = turbulence_totals(&w, &t);
        let area = (N as f64 * DX).powi(2);
        let mu = w.scheme.rho0 * NU;
        assert!((tot.enstrophy_power / (-mu * gamma * gamma * area) - 1.0).abs() < 0.3, "n = {n}: P_ω = {:e}", tot.enstrophy_power);
    }
}

#[test]
fn smagorinsky_eddy_viscosity_of_a_simple_shear() {
    // |S| = √(2 S:S) = γ for u = (γy, 0): ν_t = (C_s Δx)² γ, σ_xy = ρ (ν + ν_t) γ, and the
    // dissipation rate of the LES run (ν + ν_t) γ²
    let gamma = 2.0;
    let w = sheared_les(0, gamma, 0.12);
    let nu_t_exact = (0.12 * DX).powi(2) * gamma;
    let les = w.scheme.viscosity.expect("a viscous scheme");
    let nu_t: Vec<f64> = w.rates.continuity.iter().map(|r| les.eddy(&r.grad_u)).collect();
    let t = turbulence(&w, Some(&nu_t));
    for i in interior(&w) {
        assert!((nu_t[i] / nu_t_exact - 1.0).abs() < 0.01, "ν_t = {:e} against {nu_t_exact:e}", nu_t[i]);
        let sxy = w.rates.continuity[i].sigma[(0, 1)];
        let exact = w.state.particles.rho[i] * (NU + nu_t_exact) * gamma;
        assert!((sxy / exact - 1.0).abs() < 0.01, "σ_xy = {sxy} against {exact}");
        let eps = (NU + nu_t_exact) * gamma * gamma;
        assert!((t.dissipation[i] / eps - 1.0).abs() < 0.03, "ε̃ = {:e} against {eps:e}", t.dissipation[i]);
    }
}
