//! δ-SPH's density diffusion (`pressure.delta`) on an analytic density field: Molteni and
//! Colagrossi's form is δ h c ∇²ρ on a full support — a first-order (in h) diffusion of every
//! smooth field, which damps the Taylor–Green vortex by O(h) — and Antuono et al.'s, with
//! the renormalised gradients (`pressure.delta_gradients`), vanishes on a smooth field at
//! O(h²) relative to it (docs/THEORY.md, "δ-SPH's diffusion to third order").

use sphi_core::particles::Vector;

/// The δ-SPH rate dρ/dt of ρ = ρ0 (1 + ε sin kx sin ky), k = 2π, u = 0, on the Taylor–Green
/// case's arrangement (periodic unit box, quintic spline, N_n 21) at n², jittered by
/// ±`jitter` Δx, projected on δ h c ∇²ρ = −2k² δ h c (ρ − ρ0): 1 for Molteni and
/// Colagrossi's form on a full support, 0 for an exact Antuono form.
fn diffusion_ratio(n: usize, jitter: f64, gradients: bool) -> f64 {
    let sets = [
        format!("particles.spacing={}", 1.0 / n as f64),
        format!("particles.jitter={jitter}"),
        format!("pressure.delta_gradients={gradients}"),
    ];
    let case = sphi_core::case::Case::from_toml_str(include_str!("../../../cases/taylor_green.toml"), &sets).unwrap();
    let mut w = sphi_core::setup::build::<2>(&case).unwrap();
    let (k, eps, rho0) = (2.0 * std::f64::consts::PI, 1e-3, case.physics.rho0);
    let p = &mut w.state.particles;
    for i in 0..p.len() {
        let x = p.pos[i];
        p.vel[i] = Vector::<2>::zeros();
        p.rho[i] = rho0 * (1.0 + eps * (k * x[0]).sin() * (k * x[1]).sin());
        p.mass[i] = rho0 * case.particles.spacing.powi(2);
    }
    w.evaluate();
    let coef = case.pressure.delta * w.scheme.h * w.scheme.c * -2.0 * k * k;
    let p = &w.state.particles;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..p.len() {
        let d = p.rho[i] - rho0;
        num += w.rates.continuity[i].drho * d;
        den += coef * d * d;
    }
    num / den
}

#[test]
fn molteni_diffuses_a_smooth_density_at_first_order_and_antuono_does_not() {
    for jitter in [0.0, 0.1] {
        let m = [32, 64].map(|n| diffusion_ratio(n, jitter, false));
        let a = [32, 64].map(|n| diffusion_ratio(n, jitter, true));
        let order = (a[0] / a[1]).abs().log2();
        eprintln!("jitter {jitter}: Molteni {:.4} {:.4}; Antuono {:.2e} {:.2e}, order {order:.2}", m[0], m[1], a[0], a[1]);
        // Molteni–Colagrossi: δ h c ∇²ρ to a few per cent
        assert!(m.iter().all(|r| (r - 1.0).abs() < 0.05), "{m:?}");
        // Antuono: a small fraction of it, falling at second order
        assert!(a[0].abs() < 0.07 && order > 1.5, "{a:?}, order {order}");
    }
}

#[test]
fn the_gradient_form_without_delta_sph_is_refused_by_name() {
    let sets = ["pressure.delta=0.0".to_string(), "pressure.delta_gradients=true".to_string()];
    let e = sphi_core::case::Case::from_toml_str(include_str!("../../../cases/taylor_green.toml"), &sets).unwrap_err();
    assert!(e.to_string().contains("pressure.delta_gradients"), "{e}");
}
