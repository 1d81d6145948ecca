//! The discrete SPH-i operators on analytic fields on a regular lattice, for n = 0, 1, 2:
//! G(p) (5.20) for linear p, D(u) (5.21) and ∇u for linear u, L(κ,p) (5.23) for quadratic
//! p, on a 40×40 lattice, checked at particles whose neighbours' supports lie inside it.
//!
//! Tolerance and why: on a square lattice the discrete operators reproduce these fields
//! exactly up to the lattice moment of the kernel derivative,
//!   β = Σ_j dΩ_j (∂φ/∂x)(r_i − r_j) (x_j − x_i)      (1 in the continuum),
//! so G = β ∇p, D = β ∇·u, ∇u = β A, and L = λ ∇²p with the analogous second moment λ.
//! Each test (1) checks the full solver pipeline (neighbour search, FIT, tables, DIT)
//! against β·exact to 1e-9 relative — the implementation is exact — and (2) checks that
//! β and λ are within the lattice-consistency error of 1. That error depends strongly on
//! n and N_n (docs/THEORY.md, "Lattice consistency of ∇φ_n"); at N_n = 91 with the
//! rational kernel p = 9 it is < 1e-4 (n = 0), < 1e-3 (n = 1), < 1e-2 (n = 2).
//! β comes from the solver's own kernel table; the last test checks that table, and β,
//! against the closed-form φ_n of the Gaussian, which shares no code with it.

use sphi_core::filters::kernel_table::KernelTable;
use sphi_core::case::{Case, PressureModel};
use sphi_core::setup::lattice::{inside, periodic_box, quiet_case, smoothing_length, table};
use sphi_core::particles::Vector;
use sphi_core::world::World;
use sphi_core::KernelSpec;

const N: usize = 40;
const DX: f64 = 0.01;
const NN: f64 = 91.0;

fn kernel_table(n: usize) -> KernelTable {
    table(&KernelSpec::Rational { p: 9 }, 2, n).unwrap()
}

/// The lattice with order n and the quiet case changed by `f`.
fn world_with(n: usize, f: impl FnOnce(&mut Case)) -> World<2> {
    let h = smoothing_length(NN, DX);
    let mut case = quiet_case(DX, 10.0);
    f(&mut case);
    periodic_box(N, N, DX, &case, h, kernel_table(n), [false, false])
}

fn world(n: usize) -> World<2> {
    world_with(n, |_| {})
}

/// β and λ of the lattice for the kernel table (see the module comment).
fn lattice_moments(t: &KernelTable, h: f64) -> (f64, f64) {
    let reach = (t.support() * h / DX).ceil() as i32 + 1;
    let (mut beta, mut lam) = (0.0, 0.0);
    let vol = DX * DX;
    for i in -reach..=reach {
        for j in -reach..=reach {
            let (x, y) = (i as f64 * DX, j as f64 * DX);
            let r = x.hypot(y);
            if r == 0.0 {
                continue;
            }
            let dphi = t.eval(r / h).dphi / h.powi(3);
            // ∇_i φ(r_i − r_j) with r_i = 0, r_j = (x, y): dφ/dr · (−x, −y)/r
            beta += vol * dphi * (-x / r) * x;
            // L of p = x²: 2 Σ dΩ (p_i − p_j) (r_ij·∇φ)/r² = 2 Σ dΩ (−x²) dφ/dr / r
            lam += 2.0 * vol * (-x * x) * dphi / r;
        }
    }
    (beta, lam / 2.0)
}

/// Particles two support radii from the lattice edge: they and all their neighbours have a
/// full support (so the FIT of a linear or quadratic field is exact for the neighbours too).
fn interior(w: &World<2>) -> Vec<usize> {
    inside(w, N as f64 * DX, 2.0 * w.radius() + 0.5 * DX)
}

/// ρ = 1000 + a x² with each particle's mass ρ Δx² (its volume stays Δx²).
fn quadratic_density(w: &mut World<2>, a: f64) {
    for i in 0..w.state.particles.len() {
        let x = w.state.particles.pos[i];
        w.state.particles.rho[i] = 1000.0 + a * x[0] * x[0];
        w.state.particles.mass[i] = w.state.particles.rho[i] * DX * DX;
    }
}

fn consistency_bound(n: usize) -> f64 {
    [1e-4, 1e-3, 1e-2][n]
}

#[test]
fn gradient_of_linear_pressure() {
    for n in 0..=2 {
        // the pressure equation: p as set, no EOS
        let mut w = world_with(n, |c| c.pressure.model = PressureModel::Equation);
        let (beta, _) = lattice_moments(&w.table, w.scheme.h);
        assert!((beta - 1.0).abs() < consistency_bound(n), "n {n}: β = {beta}");
        let b = Vector::<2>::new(300.0, -120.0);
        for i in 0..w.state.particles.len() {
            w.state.particles.p[i] = 50.0 + b.dot(&w.state.particles.pos[i]);
        }
        w.evaluate();
        let inner = interior(&w);
        assert!(inner.len() > 150, "{}", inner.len());
        for &i in &inner {
            let g = -w.rates.momentum[i].acc * w.state.particles.rho[i]; // ρ du/dt = −G(p)
            let err = (g - b * beta).norm() / b.norm();
            assert!(err < 1e-9, "n {n} particle {i}: G = {g:?} vs β b = {:?} (rel {err:.2e})", b * beta);
        }
    }
}

#[test]
fn divergence_and_gradient_of_linear_velocity() {
    for n in 0..=2 {
        let mut w = world(n);
        let (beta, _) = lattice_moments(&w.table, w.scheme.h);
        let a = nalgebra::Matrix2::new(0.3, -0.2, 0.5, 0.1);
        for i in 0..w.state.particles.len() {
            w.state.particles.vel[i] = a * w.state.particles.pos[i];
        }
        w.evaluate();
        // an inviscid scheme without shifting: ∇u is summed on demand
        let grads = w.velocity_gradients();
        for &i in &interior(&w) {
            let div = w.rates.continuity[i].div_u;
            assert!((div - beta * a.trace()).abs() < 1e-9 * a.norm(), "n {n}: div {div} vs {}", beta * a.trace());
            let g = grads[i];
            assert!((g - a * beta).norm() < 1e-9 * a.norm(), "n {n}: ∇u {g} vs {}", a * beta);
        }
    }
}

#[test]
fn laplacian_of_quadratic_pressure() {
    for n in 0..=2 {
        // γ_K = 0: κ = 1/K0 constant, so dp/dt = K0 γα ∇·(κ∇p) = α ∇²p with α = γ = 1
        let mut w = world_with(n, |c| {
            c.pressure.model = PressureModel::Equation;
            c.pressure.diffusion = true;
            c.physics.alpha = 1.0;
            c.physics.heat_capacity_ratio = 1.0;
            c.physics.gamma = 0.0;
        });
        let (_, lam) = lattice_moments(&w.table, w.scheme.h);
        assert!((lam - 1.0).abs() < 10.0 * consistency_bound(n), "n {n}: λ = {lam}");
        let (ax, ay) = (2.0e4, 7.0e3);
        for i in 0..w.state.particles.len() {
            let x = w.state.particles.pos[i];
            w.state.particles.p[i] = ax * x[0] * x[0] + ay * x[1] * x[1];
        }
        w.evaluate();
        let lap = 2.0 * (ax + ay);
        for &i in &interior(&w) {
            let got = w.rates.continuity[i].dp; // α = 1
            assert!((got - lam * lap).abs() < 1e-8 * lap, "n {n}: ∇²p {got} vs λ∇²p {}", lam * lap);
        }
    }
}

/// Bit-identical results for 1 and 2 threads: every sum runs over a sorted neighbour list.
#[test]
fn thread_count_does_not_change_results() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let h = smoothing_length(19.0, DX);
            let mut w = periodic_box(24, 24, DX, &quiet_case(DX, 10.0), h, table(&KernelSpec::QuinticSpline, 2, 1).unwrap(), [true, false]);
            let mut rng = sphi_core::setup::lattice::SplitMix(7);
            for i in 0..w.state.particles.len() {
                w.state.particles.vel[i] = Vector::<2>::new(rng.next_f64(), rng.next_f64()) * 0.01;
            }
            for _ in 0..30 {
                w.step().unwrap();
            }
            (w.state.particles.pos.clone(), w.state.particles.vel.clone(), w.state.particles.rho.clone(), w.state.particles.p.clone())
        })
    };
    let a = run(1);
    let b = run(2);
    assert!(a == b, "results differ between 1 and 2 threads");
}

/// The same with everything a case can switch on: walls (extrapolated pressure, wall stress,
/// damped force, dry particles), the pressure equation with its diffusion, δ-SPH, artificial
/// viscosity, the surface fallback, n = 1, shifting, and the adaptive Δt; with either
/// integrator.
#[test]
fn thread_count_does_not_change_a_full_case() {
    for integrator in ["predictor-corrector", "verlet"] {
        thread_count_does_not_change_a_full_case_with(integrator);
    }
}

fn thread_count_does_not_change_a_full_case_with(integrator: &str) {
    let text = include_str!("../../../cases/hydrostatic.toml");
    let mut sets: Vec<String> = ["sph.order=1", "sph.shifting=2.0", "physics.nu=1e-3"].iter().map(|s| s.to_string()).collect();
    sets.push(format!("time.integrator={integrator}"));
    sets.push("time.verlet_euler_every=7".into());
    let case = sphi_core::case::Case::from_toml_str(text, &sets).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut w = sphi_core::setup::build::<2>(&case).unwrap();
            for _ in 0..25 {
                w.step().unwrap();
            }
            (w.state.particles.pos.clone(), w.state.particles.vel.clone(), w.state.particles.rho.clone(), w.state.particles.p.clone(), w.state.clock.time)
        })
    };
    let a = run(1);
    let b = run(2);
    assert!(a.1.iter().any(|v| v.norm() > 1e-4), "nothing moved");
    assert!(a == b, "results differ between 1 and 2 threads ({integrator})");
}

/// δ-SPH density diffusion (Molteni & Colagrossi 2009) is δ h c ∇²ρ: exact for a quadratic
/// density up to the lattice moment λ of ∇w.
#[test]
fn density_diffusion_is_a_laplacian() {
    let mut w = world_with(0, |c| c.pressure.delta = 0.1);
    let (_, lam) = lattice_moments(&w.table, w.scheme.h); // n = 0: the table's ∇φ is ∇w
    let a = 3.0e3;
    quadratic_density(&mut w, a);
    w.evaluate();
    let expect = 0.1 * w.scheme.h * w.scheme.c * lam * 2.0 * a;
    for &i in &interior(&w) {
        let got = w.rates.continuity[i].drho;
        assert!((got - expect).abs() < 1e-6 * expect, "dρ/dt {got} vs δhcλ∇²ρ {expect}");
    }
}

/// `boundary.dry_above_surface`: in a tank filled to 0.3 m, boundary particles that see
/// the water only below them (above the free surface) are dry (left out of the sums), those
/// beside and below the water are not.
#[test]
fn boundary_particles_above_the_surface_are_dry() {
    let text = r#"
        [domain]
        min = [-0.1, -0.1]
        max = [0.5, 0.6]
        [particles]
        spacing = 0.01
        [[fluid]]
        min = [0.0, 0.0]
        max = [0.4, 0.3]
        [[wall]]
        points = [[0.0, 0.5], [0.0, 0.0], [0.4, 0.0], [0.4, 0.5]]
        [physics]
        c = 17.0
        [boundary]
        dry_above_surface = true
        [time]
        end = 0.01
    "#;
    let case = sphi_core::case::Case::from_toml_str(text, &[]).unwrap();
    let mut w = sphi_core::setup::build::<2>(&case).unwrap();
    w.evaluate();
    let p = &w.state.particles;
    let (mut dry_above, mut wet_below) = (0, 0);
    for i in 0..p.len() {
        if !p.kind[i].is_boundary() {
            assert!(!p.dry[i]);
            continue;
        }
        let y = p.pos[i][1];
        let sees_fluid = w.neighbours.of(i).iter().any(|&j| p.kind[j as usize].is_fluid());
        if y > 0.3 && sees_fluid {
            assert!(p.dry[i], "boundary particle at {:?} should be dry", p.pos[i]);
            dry_above += 1;
        }
        if y < 0.29 && sees_fluid {
            assert!(!p.dry[i], "boundary particle at {:?} beside/below the water should be wet", p.pos[i]);
            wet_below += 1;
        }
    }
    assert!(dry_above >= 4 && wet_below > 200, "{dry_above} {wet_below}");
}

/// A column at rest under gravity (linear EOS, hydrostatic p and ρ, free surface on top,
/// truncated support at the bottom too): with `hydrostatic_diffusion` the δ-SPH term sees
/// only the departure from the hydrostatic state and is zero to rounding at every
/// particle, the truncated ones included; without it, the particles near the surface and
/// the bottom get a spurious density change (Fourtakas et al. 2019).
#[test]
fn density_diffusion_leaves_a_column_at_rest_alone() {
    let rate = |hydrostatic: bool| {
        let h = smoothing_length(19.0, DX);
        let mut case = quiet_case(DX, 10.0);
        case.physics.gravity = vec![0.0, -9.81];
        case.pressure.delta = 0.1;
        case.pressure.hydrostatic_diffusion = hydrostatic;
        let mut w = periodic_box(20, 20, DX, &case, h, table(&KernelSpec::QuinticSpline, 2, 0).unwrap(), [true, false]);
        let top = 20.0 * DX;
        for i in 0..w.state.particles.len() {
            let p = 1000.0 * 9.81 * (top - w.state.particles.pos[i][1]);
            w.state.particles.rho[i] = w.scheme.closure.density_of(p);
            w.state.particles.mass[i] = w.state.particles.rho[i] * DX * DX;
        }
        w.evaluate();
        w.rates.continuity.iter().fold(0.0f64, |m, r| m.max(r.drho.abs()))
    };
    let (with, without) = (rate(true), rate(false));
    // scale: δ h c |∇ρ| / h ≈ 0.1 c ρ0 g/c² ≈ 0.1 kg/m³/s; rounding of ρ ≈ 1000 is ~1e-13 of it
    assert!(with < 1e-8, "corrected δ-SPH term on a column at rest: max |dρ/dt| = {with:e}");
    assert!(without > 1e-2, "uncorrected δ-SPH term should be spurious at the surface: {without:e}");
}

/// With `sph.surface_fallback_pair = "min"` (the default) the pair gradient blends ∇φ_n
/// into ∇w by the smaller of the two particles' weights, so ∇φ_ij = −∇φ_ji and the
/// pressure forces of a free blob (no gravity, no walls, random pressures) still sum to
/// zero; with each particle's own weight (`"particle"`) they do not (measured: 2.4% of
/// Σ|f| on this blob, where most particles are near its surface).
#[test]
fn surface_fallback_conserves_momentum() {
    use sphi_core::case::FallbackPair;
    let net = |pair: FallbackPair| {
        let h = smoothing_length(19.0, DX);
        let mut case = quiet_case(DX, 10.0);
        case.sph.surface_fallback = 0.9;
        case.sph.surface_fallback_pair = pair;
        let mut w = periodic_box(16, 16, DX, &case, h, table(&KernelSpec::QuinticSpline, 2, 1).unwrap(), [false, false]);
        let mut rng = sphi_core::setup::lattice::SplitMix(11);
        for i in 0..w.state.particles.len() {
            w.state.particles.rho[i] = 1000.0 * (1.0 + 0.01 * rng.next_f64());
            w.state.particles.pos[i] += Vector::<2>::new(rng.next_f64(), rng.next_f64()) * (0.1 * DX);
        }
        w.evaluate();
        let p = &w.state.particles;
        let blended = (0..p.len()).filter(|&i| p.completeness[i] > 0.9 && p.completeness[i] < 0.95).count();
        assert!(blended > 0, "no particle in the blending ramp: the test does not test it");
        let (mut total, mut scale) = (Vector::<2>::zeros(), 0.0);
        for i in 0..p.len() {
            total += w.rates.momentum[i].acc * p.mass[i];
            scale += (w.rates.momentum[i].acc * p.mass[i]).norm();
        }
        total.norm() / scale
    };
    let (min, own) = (net(FallbackPair::Min), net(FallbackPair::Particle));
    assert!(min < 1e-12, "min(θ_i, θ_j): net force {min:e} of Σ|f|");
    assert!(own > 1e-4, "θ_i: the blending zone's pair forces should not cancel: {own:e} of Σ|f|");
}

/// `sph.lattice_correction`: with ∇φ_n divided by its lattice moment, G(p|φ_1) of a linear
/// pressure is exact on the lattice even at N_n = 19, where the uncorrected quintic-spline
/// ∇φ_1 is 1.6% short (β − 1 = −1.58e-2, docs/THEORY.md).
#[test]
fn lattice_correction_makes_linear_gradients_exact() {
    let h = smoothing_length(19.0, DX);
    let mut t = table(&KernelSpec::QuinticSpline, 2, 1).unwrap();
    let (bw, bphi) = t.lattice_beta(h / DX);
    assert!((bphi - 1.0).abs() > 1e-2, "β(φ_1) = {bphi}: nothing to correct");
    t.renormalise(bw, bphi);
    let mut case = quiet_case(DX, 10.0);
    case.pressure.model = PressureModel::Equation;
    let mut w = periodic_box(N, N, DX, &case, h, t, [false, false]);
    let b = Vector::<2>::new(-200.0, 450.0);
    for i in 0..w.state.particles.len() {
        w.state.particles.p[i] = 10.0 + b.dot(&w.state.particles.pos[i]);
    }
    w.evaluate();
    for &i in &interior(&w) {
        let g = -w.rates.momentum[i].acc * w.state.particles.rho[i];
        assert!((g - b).norm() < 1e-9 * b.norm(), "particle {i}: G = {g:?} vs {b:?}");
    }
}

/// The Verlet skin (`sph.neighbour_skin`) changes the cost, not the results: the exact
/// lists filtered from the candidates are the sorted lists a fresh search gives. A coarse
/// dam break that moves far enough for the candidates to be rebuilt many times (and
/// reordered every 50 steps, which also rebuilds them).
#[test]
fn neighbour_skin_does_not_change_results() {
    let text = include_str!("../../../cases/dambreak.toml");
    let run = |skin: f64| {
        let sets = vec!["particles.spacing=0.02".to_string(), format!("sph.neighbour_skin={skin}")];
        let case = sphi_core::case::Case::from_toml_str(text, &sets).unwrap();
        let mut w = sphi_core::setup::build::<2>(&case).unwrap();
        for _ in 0..400 {
            w.step().unwrap();
        }
        let state = (w.state.particles.pos.clone(), w.state.particles.vel.clone(), w.state.particles.rho.clone(), w.state.particles.p.clone(), w.state.clock.time);
        (state, w.times.rebuilds, w.times.evaluations)
    };
    let (fresh, r0, e0) = run(0.0);
    let (skin, r1, e1) = run(0.1);
    assert_eq!(r0, e0, "without a skin every evaluation searches");
    assert_eq!(e0, e1);
    assert!(r1 > 8 && 4 * r1 < e1, "with the skin: {r1} searches in {e1} evaluations");
    assert!(fresh.1.iter().any(|v| v.norm() > 0.3), "the column has not collapsed");
    assert!(fresh == skin, "the skin changed the results");
}

/// `sph.fit = false` (order 0): textbook WCSPH. With the FIT a quadratic density is
/// smoothed, ⟨ρ⟩ − ρ = −Σ_j (ρ_i − ρ_j) w_ij dΩ_j = a h² M₂ > 0 for ρ = ρ0 + a x²
/// (M₂ = ∫ q_x² w d²q); without it ⟨ρ_h⟩ = ρ, ũ = u exactly, and the continuity equation
/// is the textbook one: dρ/dt = −ρ β ∇·u for a linear u.
#[test]
fn without_the_fit_the_smoothed_fields_are_the_fields() {
    let mut w = world(0);
    let (beta, _) = lattice_moments(&w.table, w.scheme.h);
    let a = 3.0e3;
    quadratic_density(&mut w, a);
    w.evaluate();
    let inner = interior(&w);
    let lift = |w: &World<2>| inner.iter().map(|&i| w.state.particles.rho_s[i] - w.state.particles.rho[i]).fold(f64::INFINITY, f64::min);
    // M₂ of the rational p = 9 kernel is about 0.1–0.2 (in units of h²): the FIT lifts ρ
    assert!(lift(&w) > 0.05 * a * w.scheme.h * w.scheme.h, "FIT: ⟨ρ⟩ − ρ = {}", lift(&w));
    w.scheme.fit = false;
    w.evaluate();
    for &i in &inner {
        assert_eq!(w.state.particles.rho_s[i], w.state.particles.rho[i]);
        assert_eq!(w.state.particles.p_s[i], w.state.particles.p[i]);
        assert_eq!(w.state.particles.vel_s[i], w.state.particles.vel[i]);
    }
    // uniform density, linear velocity: dρ/dt = −ρ D(u) with D(u) = β ∇·u
    let mut w = world(0);
    w.scheme.fit = false;
    let m = nalgebra::Matrix2::new(0.3, -0.2, 0.5, 0.1);
    for i in 0..w.state.particles.len() {
        w.state.particles.vel[i] = m * w.state.particles.pos[i];
    }
    w.evaluate();
    for &i in &interior(&w) {
        let expect = -w.state.particles.rho[i] * beta * m.trace();
        assert!((w.rates.continuity[i].drho - expect).abs() < 1e-9 * expect.abs(), "dρ/dt {} vs {expect}", w.rates.continuity[i].drho);
        assert_eq!(w.state.particles.vel_s[i], w.state.particles.vel[i]);
    }
}

/// The fallback's pair weight on a column at rest (hydrostatic pressure, n = 1, quintic
/// spline at N_n = 19 with the lattice correction, fallback 0.9, as the tank runs it). With
/// min(θ_i, θ_j) the particles with a full support just under the blending zone sum a
/// mixture of ∇w (towards the surface) and ∇φ_1 (below) and are pushed by nearly g
/// (8.8 m/s² upwards two spacings under the surface, docs/THEORY.md "The surface fallback's
/// pair weight"); with θ_i (`"particle"`) they sum ∇φ_1 alone and what is left is the
/// truncation error of φ_1's wide lobe, of the size standard SPH (n = 0) has on its top row
/// (measured: n = 0 0.94 m/s² on its top row; n = 1 with θ_i 1.00, with min 9.2 m/s²).
#[test]
fn full_support_particles_under_the_fallback_zone_stay_at_rest() {
    use sphi_core::case::FallbackPair;
    let text = r#"
[domain]
min = [-0.05, -0.05]
max = [0.45, 0.35]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0]
max = [0.4, 0.2]
initial_pressure = "hydrostatic"
[[wall]]
points = [[0.0, 0.3], [0.0, 0.0], [0.4, 0.0], [0.4, 0.3]]
[physics]
c = 14.0
[sph]
kernel = "quintic-spline"
neighbours = 19
lattice_correction = true
surface_fallback = 0.9
[pressure]
model = "tait"
[boundary]
dry_above_surface = true
[time]
end = 1.0
"#;
    // the largest |a| of the fluid particles away from the side walls and the bed (whose
    // wall continuation is a separate approximation), of all or only of those with a full
    // support (θ = 1: completeness ≥ fallback + ramp)
    let worst = |order: usize, pair: FallbackPair, full_only: bool| {
        let case = sphi_core::case::Case::from_toml_str(text, &[format!("sph.order={order}")]).unwrap();
        let mut w = sphi_core::setup::build::<2>(&case).unwrap();
        w.scheme.surface.pair = pair;
        w.evaluate();
        let p = &w.state.particles;
        (0..p.len())
            .filter(|&i| p.kind[i].is_fluid() && (!full_only || p.completeness[i] >= 0.95))
            .filter(|&i| p.pos[i][0] > 0.1 && p.pos[i][0] < 0.3 && p.pos[i][1] > 0.1)
            .map(|i| w.rates.momentum[i].acc.norm())
            .fold(0.0f64, f64::max)
    };
    let sph = worst(0, FallbackPair::Particle, false);
    let (own, min) = (worst(1, FallbackPair::Particle, true), worst(1, FallbackPair::Min, true));
    assert!(own < 1.5 * sph, "θ_i: a full-support particle at rest feels {own:.3} m/s² (n = 0's surface error {sph:.3})");
    assert!(min > 5.0 * sph, "min(θ_i, θ_j) should push the rows under the blending zone: {min:.3} m/s² (n = 0: {sph:.3})");
}

/// The kernel table against closed forms it does not share code with: the Gaussian
/// w = e^{−q²}/π has ŵ = e^{−k²/4}, so the deconvolution by D² = 1/ŵ² (3.78) is
/// e^{k²/2} = Σ (−∇²/2)^m/m!, and with ∇²e^{−q²} = (4q² − 4)e^{−q²},
/// ∇⁴e^{−q²} = (16q⁴ − 64q² + 32)e^{−q²} (2D):
///   φ_0 = e^{−q²}/π,  φ_1 = (3 − 2q²)e^{−q²}/π,  φ_2 = (7 − 10q² + 2q⁴)e^{−q²}/π.
/// Cut at q = 6 (e^{−36}: the cut is below round-off, and n ≤ 2 is allowed there). The
/// table's φ_n and dφ_n/dq, and the lattice moment β the tests above take from the table,
/// must be these.
#[test]
fn kernel_table_and_beta_match_the_closed_form_gaussian() {
    use std::f64::consts::PI;
    let closed = |n: usize, q: f64| -> (f64, f64) {
        let e = (-q * q).exp() / PI;
        let (q2, q3) = (q * q, q * q * q);
        match n {
            0 => (e, -2.0 * q * e),
            1 => ((3.0 - 2.0 * q2) * e, (4.0 * q3 - 10.0 * q) * e),
            _ => ((7.0 - 10.0 * q2 + 2.0 * q2 * q2) * e, (-34.0 * q + 28.0 * q3 - 4.0 * q3 * q2) * e),
        }
    };
    let h = smoothing_length(25.0, DX);
    for n in 0..=2 {
        let t = table(&KernelSpec::Gaussian { cutoff: 6.0 }, 2, n).unwrap();
        // the table interpolates linearly (Δq = 1/4096): within 2e-7 of the peak
        // (filters/kernel_table.rs); its values at the nodes are exact
        let scale = 2e-7 * closed(n, 0.0).0;
        for k in 0..=500 {
            let q = 5.9 * k as f64 / 500.0;
            let (phi, dphi) = closed(n, q);
            let v = t.eval(q);
            assert!((v.phi - phi).abs() < scale, "n {n}, q {q}: φ {} vs closed form {phi}", v.phi);
            assert!((v.dphi - dphi).abs() < scale, "n {n}, q {q}: dφ/dq {} vs closed form {dphi}", v.dphi);
        }
        // β = Σ dΩ (∂φ/∂x)(−x_j) x_j over the lattice from the closed form
        let reach = (6.0 * h / DX).ceil() as i32 + 1;
        let mut beta = 0.0;
        for i in -reach..=reach {
            for j in -reach..=reach {
                let (x, y) = (i as f64 * DX, j as f64 * DX);
                let r = x.hypot(y);
                if r > 0.0 && r < 6.0 * h {
                    beta += DX * DX * closed(n, r / h).1 / h.powi(3) * (-x / r) * x;
                }
            }
        }
        let (from_table, _) = lattice_moments(&t, h);
        // (the interpolation's 2e-7 of the peak, summed with signs: 1.5e-8 measured at n = 0)
        assert!((beta - from_table).abs() < 1e-7, "n {n}: β {from_table} from the table, {beta} from the closed form");
        // the continuum value: ∫ ∂φ/∂x (−x) dΩ = ∫ φ dΩ = 1 (for a Gaussian on a lattice of
        // h = 1.41 Δx the aliasing error is small, and grows with n as φ̂_n = ŵ Σ (k²/2)^m/m!
        // does at the first alias k = 2π/Δx: ×40 for n = 1, ×800 for n = 2; measured
        // −2.2e-7, −8.5e-6, −1.6e-4)
        assert!((beta - 1.0).abs() < [1e-6, 4e-5, 1e-3][n], "n {n}: β = {beta}");
    }
}
