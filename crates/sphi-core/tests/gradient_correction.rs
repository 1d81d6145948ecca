//! `sph.gradient_correction`: D(u|φ) (5.21) and ∇u divided by the moment matrix B_i of the
//! current arrangement are exact for a linear velocity on any arrangement with a full
//! support, where the uncorrected sums are off by B_i/(−ρ_i) − 1 (docs/THEORY.md,
//! "Per-particle gradient correction"); at a truncated support (completeness below
//! `passes::FULL_SUPPORT`) nothing changes.

use sphi_core::case::Divergence;
use sphi_core::particles::Vector;
use sphi_core::setup::lattice::{inside, periodic_box, quiet_case, smoothing_length, table, SplitMix};
use sphi_core::world::World;
use sphi_core::KernelSpec;

const N: usize = 30;
const DX: f64 = 0.01;

/// u = A r with tr A = 0.1: a shear, a rotation and a dilatation.
fn a() -> nalgebra::Matrix2<f64> {
    nalgebra::Matrix2::new(0.3, -0.7, 1.1, -0.2)
}

/// A 30 × 30 patch (no walls, not periodic) of order `n`, the quintic spline at N_n = 21,
/// every particle displaced by up to ±0.2 Δx, carrying u = A r.
fn disordered(n: usize, fit: bool, correction: bool) -> World<2> {
    disordered_with(n, fit, correction, false)
}

fn disordered_with(n: usize, fit: bool, correction: bool, free_surface: bool) -> World<2> {
    disordered_case(n, fit, correction, free_surface, |_| {})
}

fn disordered_case(n: usize, fit: bool, correction: bool, free_surface: bool, edit: impl FnOnce(&mut sphi_core::case::Case)) -> World<2> {
    let h = smoothing_length(21.0, DX);
    let mut case = quiet_case(DX, 10.0);
    edit(&mut case);
    case.sph.fit = fit;
    case.sph.gradient_correction = correction;
    case.sph.gradient_correction_free_surface = free_surface;
    // u_j in (5.21): with ũ_j the FIT's smoothing of a linear u on a disordered set adds the
    // neighbours' first moments, which no correction of the gradient can remove
    case.sph.divergence = Divergence::Defiltered;
    let mut w = periodic_box(N, N, DX, &case, h, table(&KernelSpec::QuinticSpline, 2, n).unwrap(), [false, false]);
    let mut rng = SplitMix(11);
    for i in 0..w.state.particles.len() {
        w.state.particles.pos[i] += Vector::<2>::new(rng.next_f64(), rng.next_f64()) * (0.2 * DX);
        w.state.particles.vel[i] = a() * w.state.particles.pos[i];
    }
    w.evaluate();
    w
}

/// Particles a support radius and a spacing from the patch's edge: a full support.
fn interior(w: &World<2>) -> Vec<usize> {
    inside(w, N as f64 * DX, w.radius() + DX)
}

/// The largest |D(u|φ) − tr A| over the interior, relative to |A|.
fn divergence_error(w: &World<2>) -> f64 {
    interior(w).iter().map(|&i| (w.rates.continuity[i].div_u - a().trace()).abs()).fold(0.0, f64::max) / a().norm()
}

#[test]
fn corrected_divergence_is_exact_for_a_linear_velocity_on_a_disordered_arrangement() {
    for n in [0, 1] {
        let (raw, corrected) = (divergence_error(&disordered(n, true, false)), divergence_error(&disordered(n, true, true)));
        eprintln!("n = {n}: max |D − tr A| / |A|: uncorrected {raw:.2e}, corrected {corrected:.2e}");
        assert!(corrected < 1e-10, "n = {n}: corrected D off by {corrected:e} |A|");
        assert!(raw > 1e-3, "n = {n}: the uncorrected D should see the disorder: {raw:e} |A|");
    }
}

/// Without the FIT (ũ = u) ∇u of a linear u is exact too.
#[test]
fn corrected_velocity_gradient_is_exact_without_the_fit() {
    for correction in [false, true] {
        let w = disordered(0, false, correction);
        let grads = w.velocity_gradients();
        let err = interior(&w).iter().map(|&i| (grads[i] - a()).norm()).fold(0.0, f64::max) / a().norm();
        if correction {
            assert!(err < 1e-10, "corrected ∇u off by {err:e} |A|");
        } else {
            assert!(err > 1e-3, "the uncorrected ∇u should see the disorder: {err:e} |A|");
        }
    }
}

/// Where the support is truncated (the patch's edge: completeness below FULL_SUPPORT) the
/// correction is not applied: those particles' D is the uncorrected one, bit for bit.
#[test]
fn truncated_supports_are_left_uncorrected() {
    let (raw, corrected) = (disordered(1, true, false), disordered(1, true, true));
    let p = &corrected.state.particles;
    let edge: Vec<usize> = (0..p.len()).filter(|&i| p.completeness[i] < sphi_core::passes::FULL_SUPPORT).collect();
    assert!(edge.len() > 3 * N, "{} particles with a truncated support", edge.len()); // about the outer row
    for &i in &edge {
        assert_eq!(raw.rates.continuity[i].div_u, corrected.rates.continuity[i].div_u, "particle {i} at the edge");
    }
    assert!(interior(&corrected).iter().any(|&i| raw.rates.continuity[i].div_u != corrected.rates.continuity[i].div_u));
}

/// `sph.gradient_correction_free_surface` or `sph.gradient_correction_support` without the
/// correction they qualify is an error naming the key.
#[test]
fn the_correction_s_qualifiers_need_the_correction() {
    for key in ["sph.gradient_correction_free_surface=true", "sph.gradient_correction_support=0.97"] {
        let name = key.split('=').next().unwrap();
        let e = sphi_core::case::Case::from_toml_str(BED, &[key.to_string()]).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains("sph.gradient_correction = true"), "{e}");
        let set = [key.to_string(), "sph.gradient_correction=true".to_string()];
        assert!(sphi_core::case::Case::from_toml_str(BED, &set).is_ok(), "{key}");
    }
}

/// `sph.gradient_correction_free_surface`: the particles at δ+-SPH's free surface (the
/// patch's edge) or with one of them in their support are left uncorrected, bit for bit,
/// the rest (the patch's middle) corrected, exact for the linear u.
#[test]
fn the_free_surface_and_its_support_are_left_uncorrected() {
    let (raw, corrected) = (disordered(1, true, false), disordered_with(1, true, true, true));
    let p = &corrected.state.particles;
    let mut surface = Vec::new();
    sphi_core::scheme::free_surface::detect(p, &corrected.neighbours, &corrected.periodic, &corrected.table, corrected.scheme.h, sphi_core::passes::pair_loop::BLOCK, &Default::default(), &mut surface);
    let near = |i: usize| surface[i].surface || corrected.neighbours.of(i).iter().any(|&j| surface[j as usize].surface);
    let (mut edge, mut middle) = (0, 0);
    for i in 0..p.len() {
        let (r, c) = (raw.rates.continuity[i].div_u, corrected.rates.continuity[i].div_u);
        if near(i) {
            edge += 1;
            assert_eq!(r, c, "particle {i} near the surface");
        } else {
            middle += 1;
            assert!((c - a().trace()).abs() < 1e-10 * a().norm(), "particle {i}: corrected D {c} against tr A");
        }
    }
    // the surface and the three rows under it around the 30 × 30 patch; the middle corrected
    assert!(edge > 3 * 4 * N && middle > 100, "{edge} near the surface, {middle} corrected");
}

/// `sph.pressure_gradient_correction`: G(p|φ) with each side of a pair corrected by its
/// own particle's C = −ρ B^{−T} is the energy partner of the corrected divergence (docs/
/// THEORY.md, "Corrected pressure gradient"). A periodic 20 × 20 box displaced by ±0.03 Δx
/// (every completeness above `correction::INTERIOR`, so both corrections apply everywhere)
/// with random ρ, p and u, the FIT on (⟨ρ_h⟩ ≠ ρ), u_j in D(u|φ), orders 0 and 1: the
/// kinetic and compression work, Σ_i m_i (u_i·du_i/dt + p_i/ρ_i² dρ_i/dt), cancel to
/// rounding with both corrections, and not with the divergence's alone; Σ_i m_i du_i/dt
/// vanishes (pair antisymmetry) with and without the pressure gradient's.
fn random_box(n: usize, divergence_corrected: bool, pressure_corrected: bool) -> World<2> {
    let h = smoothing_length(21.0, DX);
    let mut case = quiet_case(DX, 10.0);
    case.sph.divergence = Divergence::Defiltered;
    case.sph.gradient_correction = divergence_corrected;
    case.sph.pressure_gradient_correction = pressure_corrected;
    let mut w = periodic_box(20, 20, DX, &case, h, table(&KernelSpec::QuinticSpline, 2, n).unwrap(), [true, true]);
    let mut rng = SplitMix(5);
    for i in 0..w.state.particles.len() {
        let p = &mut w.state.particles;
        p.rho[i] = 1000.0 * (1.0 + 0.01 * (rng.next_f64() - 0.5));
        p.p[i] = 1000.0 + 500.0 * (rng.next_f64() - 0.5);
        p.vel[i] = Vector::<2>::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5) * 0.1;
        p.pos[i] += Vector::<2>::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5) * (0.06 * DX);
    }
    w.evaluate();
    w
}

/// (dE/dt / Σ|terms|, |Σ m du/dt| / Σ |m du/dt|)
fn balances(w: &World<2>) -> (f64, f64) {
    let pt = &w.state.particles;
    let (mut energy, mut scale, mut momentum, mut mscale) = (0.0, 0.0, Vector::<2>::zeros(), 0.0);
    for i in 0..pt.len() {
        let acc = w.rates.momentum[i].acc;
        let kin = pt.mass[i] * pt.vel[i].dot(&acc);
        let int = pt.mass[i] * pt.p[i] / (pt.rho[i] * pt.rho[i]) * w.rates.continuity[i].drho;
        energy += kin + int;
        scale += kin.abs() + int.abs();
        momentum += acc * pt.mass[i];
        mscale += (acc * pt.mass[i]).norm();
    }
    (energy / scale, momentum.norm() / mscale)
}

#[test]
fn corrected_pressure_gradient_is_the_energy_partner_of_the_corrected_divergence() {
    for n in [0, 1] {
        let both = random_box(n, true, true);
        let low = both.state.particles.completeness.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(low >= sphi_core::passes::correction::INTERIOR, "every particle corrected: the lowest completeness {low}");
        let ((e_both, m_both), (e_div, m_div)) = (balances(&both), balances(&random_box(n, true, false)));
        eprintln!("n = {n}: dE/dt / Σ|terms|: both corrected {e_both:.2e}, the divergence only {e_div:.2e}; momentum {m_both:.1e}, {m_div:.1e}");
        assert!(e_both.abs() < 1e-12, "n = {n}: both corrected, dE/dt / Σ|terms| = {e_both:e}");
        assert!(e_div.abs() > 1e-4, "n = {n}: the corrected divergence alone should not conserve energy: {e_div:e}");
        assert!(m_both < 1e-12 && m_div < 1e-12, "n = {n}: momentum {m_both:e}, {m_div:e}");
    }
}

/// Without the FIT there is no completeness to tell the interior from a free surface: the
/// key is refused, by name.
#[test]
fn corrected_pressure_gradient_needs_the_fit() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../cases/hydrostatic.toml")).unwrap();
    let set = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let e = sphi_core::case::Case::from_toml_str(&text, &set(&["sph.fit=false", "sph.pressure_gradient_correction=true"])).unwrap_err();
    assert!(e.to_string().contains("sph.pressure_gradient_correction") && e.to_string().contains("sph.fit"), "{e}");
    assert!(sphi_core::case::Case::from_toml_str(&text, &set(&["sph.pressure_gradient_correction=true"])).is_ok());
}

/// A layer periodic in x on a bed wall at rest (SPH-i n = 1, the FIT, the divergence
/// corrected), its fluid jittered by ±0.15 Δx and moving at a uniform velocity `u`.
const BED: &str = r#"
[domain]
min = [0.0, -0.05]
max = [0.3, 0.2]
periodic = [true, false]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0]
max = [0.3, 0.12]
[[wall]]
points = [[0.0, 0.0], [0.3, 0.0]]
[physics]
c = 20.0
gravity = [0.0, 0.0]
[sph]
order = 1
fit = true
kernel = "quintic-spline"
neighbours = 21
lattice_correction = true
divergence = "defiltered"
shifting = 0.0
[pressure]
model = "tait"
[time]
end = 0.01
"#;

fn on_a_bed(u: Vector<2>, wall_divergence: &str, correction: bool) -> World<2> {
    let set = [format!("sph.wall_divergence={wall_divergence}"), format!("sph.gradient_correction={correction}")];
    let case = sphi_core::case::Case::from_toml_str(BED, &set).unwrap();
    let mut w = sphi_core::setup::build::<2>(&case).unwrap();
    let mut rng = SplitMix(5);
    let p = &mut w.state.particles;
    for i in 0..p.len() {
        if p.kind[i].is_fluid() {
            p.pos[i] += Vector::<2>::new(rng.next_f64(), rng.next_f64()) * (0.15 * DX);
            p.vel[i] = u;
        }
    }
    w.evaluate();
    w
}

/// The fluid particles within a support radius of the bed whose support is full (the
/// wall's particles fill it): the corrected ones that have the wall in their sums.
fn near_the_bed(w: &World<2>) -> Vec<usize> {
    let p = &w.state.particles;
    (0..p.len()).filter(|&i| p.kind[i].is_fluid() && p.pos[i][1] < w.radius() && p.completeness[i] >= sphi_core::passes::FULL_SUPPORT).collect()
}

/// `sph.wall_divergence = "normal"`: a wall's part of the velocity jump in D(u|φ) is its
/// component along the wall's normal (a free-slip ghost, docs/THEORY.md "Per-particle
/// gradient correction"). Fluid sliding over the bed at a uniform 3 m/s then has D(u|φ) = 0
/// next to it to rounding; with the full jump u_i − u_w (the default) its tangential 3 m/s
/// shows in D on the disordered arrangement through ∇φ_1's sums. Fluid moving into the bed
/// is compressed next to it (D < 0) either way. With `sph.gradient_correction` the particles
/// with a wall in their support are left uncorrected (bit for bit), the others corrected.
#[test]
fn a_wall_in_the_divergence_sees_only_the_normal_jump() {
    let slide = Vector::<2>::new(3.0, 0.0);
    let worst = |w: &World<2>| near_the_bed(w).iter().map(|&i| w.rates.continuity[i].div_u.abs()).fold(0.0, f64::max);
    let (normal, full) = (on_a_bed(slide, "normal", false), on_a_bed(slide, "full", false));
    assert!(near_the_bed(&normal).len() > 60, "{} particles next to the bed", near_the_bed(&normal).len());
    let (n, f) = (worst(&normal), worst(&full));
    eprintln!("sliding at 3 m/s, max |D| next to the bed: normal {n:.2e}, full {f:.2e} 1/s");
    assert!(n < 1e-9, "normal jump: |D| = {n:e} 1/s next to the bed");
    assert!(f > 1.0, "the full jump should show the slip in D: {f:e} 1/s");
    let into = on_a_bed(Vector::<2>::new(0.0, -0.1), "normal", false);
    let first: Vec<f64> = near_the_bed(&into).into_iter().filter(|&i| into.state.particles.pos[i][1] < 1.5 * DX).map(|i| into.rates.continuity[i].div_u).collect();
    let mean = first.iter().sum::<f64>() / first.len() as f64;
    eprintln!("moving into the bed at 0.1 m/s: mean D of the first row {mean:.3} 1/s");
    assert!(first.len() > 20 && mean < -1.0, "the first row is compressed: mean D {mean} 1/s over {}", first.len());
    // corrected: a wall in the support leaves the sums uncorrected, the rest of the layer not
    let shear = |correction: bool| {
        let mut w = on_a_bed(Vector::<2>::zeros(), "normal", correction);
        for i in 0..w.state.particles.len() {
            if w.state.particles.kind[i].is_fluid() {
                w.state.particles.vel[i] = a() * w.state.particles.pos[i];
            }
        }
        w.evaluate();
        w
    };
    let (raw, corrected) = (shear(false), shear(true));
    let p = &corrected.state.particles;
    let walled = |i: usize| corrected.neighbours.of(i).iter().any(|&j| p.kind[j as usize].is_boundary());
    let (mut near, mut far) = (0, 0);
    for i in (0..p.len()).filter(|&i| p.kind[i].is_fluid() && p.completeness[i] >= sphi_core::passes::FULL_SUPPORT && p.pos[i][1] < 0.08) {
        let (r, c) = (raw.rates.continuity[i].div_u, corrected.rates.continuity[i].div_u);
        if walled(i) {
            near += 1;
            assert_eq!(r, c, "particle {i} with a wall in its support");
        } else if p.pos[i][1] > corrected.radius() + DX && (p.pos[i][0] - 0.15).abs() < 0.15 - corrected.radius() - DX {
            // (A r is not periodic: away from the box's periodic ends)
            far += 1;
            assert!((c - a().trace()).abs() < 1e-10 * a().norm(), "particle {i}: corrected D {c} against tr A");
        }
    }
    assert!(near > 60 && far > 30, "{near} particles next to the wall, {far} corrected");
}

/// ∇u is summed in the pass only where the scheme reads it (σ, shifting); the diagnostics'
/// on-demand sum over the last evaluation's packed fields and lists gives the same bits as
/// the pass, corrected or not, with the FIT or without.
#[test]
fn velocity_gradients_on_demand_are_the_pass_s_bit_for_bit() {
    for (n, fit, correction) in [(0, false, false), (1, true, false), (1, true, true)] {
        // shifting reads ∇u: the pass sums it (the shift itself runs only in a step)
        let w = disordered_case(n, fit, correction, false, |c| c.sph.shifting = 2.0);
        assert!(w.scheme.divergence.gradient);
        let again = w.sum_velocity_gradients();
        let mut nonzero = 0;
        for (i, g) in again.iter().enumerate() {
            let pass = w.rates.continuity[i].grad_u;
            assert!(g.iter().zip(pass.iter()).all(|(a, b)| a.to_bits() == b.to_bits()), "n {n}, particle {i}: {g} vs the pass's {pass}");
            nonzero += usize::from(g.norm() > 0.1 * a().norm());
        }
        assert!(nonzero > N * N / 2, "n {n}: ∇u of u = A r should be about A: {nonzero} of {}", N * N);
        // without σ and shifting the pass leaves it to the diagnostics
        let quiet = disordered(n, fit, correction);
        assert!(!quiet.scheme.divergence.gradient);
        assert!(quiet.rates.continuity.iter().all(|r| r.grad_u.norm() == 0.0));
        assert_eq!(quiet.velocity_gradients().len(), N * N);
    }
}
