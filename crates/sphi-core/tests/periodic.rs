//! Periodic boxes (issue 10): at rest stays at rest, a uniform flow is advected unchanged,
//! a particle crossing a periodic face re-enters with its state, and momentum is conserved
//! to round-off — for n = 0, 1, 2 — through the case file, set-up and the time loop.

use sphi_core::case::Case;
use sphi_core::setup::initial::InitialFields;
use sphi_core::particles::Vector;
use sphi_core::world::World;

const L: f64 = 0.2;
const DX: f64 = 0.01;

/// A fully periodic L × L box filled with fluid, no gravity; the pressure equation (5.30)
/// with its diffusion, physical and artificial viscosity all on (they must all be
/// periodic-consistent), order n, the initial fields given.
fn periodic_box(n: usize, init: &InitialFields, extra: &[&str]) -> World<2> {
    let text = format!(
        r#"
[domain]
min = [0.0, 0.0]
max = [{L}, {L}]
periodic = [true, true]
[particles]
spacing = {DX}
[[fluid]]
min = [0.0, 0.0]
max = [{L}, {L}]
[physics]
c = 10.0
nu = 1e-4
alpha = 1e-3
heat_capacity_ratio = 7.0
gravity = [0.0, 0.0]
[sph]
kernel = "quintic-spline"
neighbours = 19
order = {n}
[pressure]
model = "equation"
delta = 0.1
[viscosity]
artificial = 0.02
[time]
end = 1.0
cfl = 0.2
"#
    );
    let mut overrides: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    overrides.push("initial.file=\"(arrays)\"".into());
    let case = Case::from_toml_str(&text, &overrides).unwrap();
    sphi_core::setup::build_with::<2>(&case, Some(init)).unwrap()
}

/// Uniform fields: velocity (u, v) and pressure p0 on every one of the (L/Δx)² particles.
fn uniform(u: f64, v: f64, p0: f64) -> InitialFields {
    let n = ((L / DX).round() as usize).pow(2);
    InitialFields { u: Some(vec![u; n]), v: Some(vec![v; n]), p: Some(vec![p0; n]), ..Default::default() }
}

#[test]
fn a_periodic_box_at_rest_stays_at_rest() {
    // a uniform background pressure: any hole in the neighbourhoods across the seams gives
    // a force of order p0/(ρ Δx) ≈ 1e2 m/s² there
    for n in 0..=2 {
        let mut w = periodic_box(n, &uniform(0.0, 0.0, 1000.0), &[]);
        let x0 = w.state.particles.pos.clone();
        for _ in 0..100 {
            w.step().unwrap();
        }
        let umax = w.state.particles.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let dpmax = w.state.particles.p.iter().map(|p| (p - 1000.0).abs()).fold(0.0, f64::max);
        // particles are reordered in memory: compare each with its own start (ids are the
        // set-up order)
        let dxmax = w.state.particles.pos.iter().zip(&w.state.particles.id).map(|(a, &id)| (a - x0[id as usize]).norm()).fold(0.0, f64::max);
        assert!(umax < 1e-11, "n = {n}: |u|max = {umax:e} after 100 steps");
        assert!(dpmax < 1e-8, "n = {n}: |p − p0|max = {dpmax:e}");
        assert!(dxmax < 1e-13, "n = {n}: moved {dxmax:e} m");
    }
}

#[test]
fn a_uniform_flow_is_advected_unchanged_and_crosses_the_faces() {
    let (u, v) = (0.5, 0.2);
    for n in 0..=2 {
        let mut w = periodic_box(n, &uniform(u, v, 1000.0), &[]);
        let x0 = w.state.particles.pos.clone();
        // the particle closest to the right face, which it crosses within a few steps
        let k = (0..x0.len()).max_by(|&a, &b| x0[a][0].total_cmp(&x0[b][0]).then(x0[b][1].total_cmp(&x0[a][1]))).unwrap();
        // particles are reordered in memory: follow particle k by its id
        let at = |w: &World<2>| w.state.particles.id.iter().position(|&id| id as usize == k).unwrap();
        let state = |w: &World<2>| {
            let i = at(w);
            (w.state.particles.vel[i], w.state.particles.rho[i], w.state.particles.p[i])
        };
        let before = state(&w);
        let mut crossed = false;
        while w.state.clock.time < 0.02 {
            w.step().unwrap();
            crossed |= w.state.particles.pos[at(&w)][0] < 0.5 * L;
        }
        assert!(crossed, "n = {n}: particle {k} did not cross x = L by t = {}", w.state.clock.time);
        let after = state(&w);
        assert!((after.0 - before.0).norm() < 1e-12, "n = {n}: velocity {:?} → {:?}", before.0, after.0);
        assert!((after.1 - before.1).abs() < 1e-9 && (after.2 - before.2).abs() < 1e-8, "n = {n}: ρ, p {before:?} → {after:?}");
        let t = w.state.clock.time;
        for (i, x) in w.state.particles.pos.iter().enumerate() {
            // inside the box, and at x0 + U t modulo L
            assert!((0..2).all(|a| x[a] >= 0.0 && x[a] < L), "n = {n}: particle {i} at {x:?} outside the box");
            let mut d = x - (x0[w.state.particles.id[i] as usize] + Vector::<2>::new(u, v) * t);
            d.iter_mut().for_each(|c| *c -= L * (*c / L).round());
            assert!(d.norm() < 1e-12, "n = {n}: particle {i} off by {:e} m", d.norm());
            assert!((w.state.particles.vel[i] - Vector::<2>::new(u, v)).norm() < 1e-12);
        }
    }
}

#[test]
fn momentum_is_conserved_in_a_periodic_box() {
    // every term of the momentum equation is a pair sum with (i, j) and (j, i) equal and
    // opposite: G(p|φ) (5.20) with ∇φ_ji = −∇φ_ij, D(μ,σ|φ) (5.22), the artificial viscosity
    // (the surface fallback is idle with every support full); so Σ m u is constant to round-off, for
    // any order n, while the velocities themselves change a lot
    let m = ((L / DX).round() as usize).pow(2);
    // deterministic "random" fields (a linear congruential sequence)
    let mut s: u64 = 12345;
    let mut rnd = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let u: Vec<f64> = (0..m).map(|_| 0.1 * rnd()).collect();
    let v: Vec<f64> = (0..m).map(|_| 0.1 * rnd()).collect();
    let p: Vec<f64> = (0..m).map(|_| 1000.0 + 500.0 * rnd()).collect();
    let init = InitialFields { u: Some(u), v: Some(v), p: Some(p), ..Default::default() };
    for n in 0..=2 {
        let mut w = periodic_box(n, &init, &[]);
        let mom = |w: &World<2>| -> (Vector<2>, f64) {
            let pt = &w.state.particles;
            (0..pt.len()).fold((Vector::<2>::zeros(), 0.0), |(s, a), i| (s + pt.vel[i] * pt.mass[i], a + pt.mass[i] * pt.vel[i].norm()))
        };
        let (p0, scale) = mom(&w);
        let v0 = w.state.particles.vel.clone();
        for _ in 0..40 {
            w.step().unwrap();
        }
        let (p1, _) = mom(&w);
        let change = w.state.particles.vel.iter().zip(&v0).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        assert!(change > 1e-3, "n = {n}: the velocities hardly changed ({change:e}): nothing tested");
        assert!((p1 - p0).norm() < 1e-12 * scale, "n = {n}: Σ m u changed by {:e} (Σ m|u| = {scale:e})", (p1 - p0).norm());
    }
}

/// Start-up of a plane Poiseuille flow: periodic in x, walls at y = 0 and H, driven by a
/// body force F from rest. The series solution is
/// u(y, t) = F/(2ν) y(H − y) − Σ_{k odd} 4FH²/(νπ³k³) sin(kπy/H) exp(−k²π²νt/H²).
#[test]
fn poiseuille_start_up_follows_the_series_solution() {
    let (f, nu, h) = (0.008, 1e-3, 0.1);
    let text = format!(
        r#"
[domain]
min = [0.0, -0.03]
max = [0.05, 0.13]
periodic = [true, false]
[particles]
spacing = 0.005
[[fluid]]
min = [0.0, 0.0]
max = [0.05, {h}]
[[wall]]
points = [[0.0, 0.0], [0.05, 0.0]]
[[wall]]
points = [[0.05, {h}], [0.0, {h}]]
[physics]
c = 0.2
nu = {nu}
gravity = [0.0, 0.0]
body_force = [{f}, 0.0]
[sph]
kernel = "wendland-c2"
neighbours = 21
[pressure]
model = "tait"
delta = 0.1
[time]
end = 1.0
cfl = 0.2
"#
    );
    let case = Case::from_toml_str(&text, &[]).unwrap();
    let mut w = sphi_core::setup::build::<2>(&case).unwrap();
    let series = |y: f64, t: f64| {
        let mut u = f / (2.0 * nu) * y * (h - y);
        for k in (1..200).step_by(2) {
            let k = k as f64;
            let pi = std::f64::consts::PI;
            u -= 4.0 * f * h * h / (nu * pi.powi(3) * k.powi(3)) * (k * pi * y / h).sin() * (-k * k * pi * pi * nu * t / (h * h)).exp();
        }
        u
    };
    while w.state.clock.time < 1.0 - 1e-9 {
        w.step().unwrap();
    }
    let pt = &w.state.particles;
    let fluid: Vec<usize> = (0..pt.len()).filter(|&i| pt.kind[i].is_fluid()).collect();
    let umax = fluid.iter().map(|&i| pt.vel[i][0]).fold(0.0, f64::max);
    let smax = series(0.5 * h, w.state.clock.time);
    // 0.615 of the steady 0.01 m/s at t = 1 s (one diffusion time H²/π²ν)
    assert!((umax / smax - 1.0).abs() < 0.05, "u_max {umax:.5} against {smax:.5}");
    // away from the walls (more than 4Δx) the profile follows the series solution; the
    // first rows carry a grid-scale zig-zag the two-pass D(μ,σ|φ) does not damp
    // (docs/THEORY.md, "Walls")
    let inner: Vec<usize> = fluid.iter().copied().filter(|&i| pt.pos[i][1] > 0.02 && pt.pos[i][1] < h - 0.02).collect();
    let rms = (inner.iter().map(|&i| (pt.vel[i][0] - series(pt.pos[i][1], w.state.clock.time)).powi(2)).sum::<f64>() / inner.len() as f64).sqrt();
    assert!(rms < 0.05 * smax, "rms error {rms:.2e} in the interior (u_max {smax:.2e})");
    // and no cross-flow
    let vmax = fluid.iter().map(|&i| pt.vel[i][1].abs()).fold(0.0, f64::max);
    assert!(vmax < 0.01 * smax, "cross-flow {vmax:.2e}");
}

#[test]
fn a_body_force_table_accelerates_a_periodic_box_exactly() {
    // a(t) ramps 0 → 2 m/s² over 0.01 s, then holds: u(t) = t²/0.01 up to 0.01 s, then
    // 0.01 + 2 (t − 0.01). The midpoint rule of the predictor–corrector integrates a
    // piecewise-linear a(t) exactly where a step does not straddle the kink, and every
    // particle sees the same acceleration (uniform state)
    let table = "physics.body_force_table=[[0.0, 0.0, 0.0], [0.01, 2.0, 0.0]]";
    let mut w = periodic_box(1, &uniform(0.0, 0.0, 1000.0), &[table, "time.dt=0.0005"]);
    let exact = |t: f64| if t <= 0.01 { t * t / 0.01 } else { 0.01 + 2.0 * (t - 0.01) };
    while w.state.clock.time < 0.02 - 1e-12 {
        w.step().unwrap();
        for v in &w.state.particles.vel {
            assert!((v[0] - exact(w.state.clock.time)).abs() < 1e-12, "u = {} at t = {}, exact {}", v[0], w.state.clock.time, exact(w.state.clock.time));
            assert!(v[1].abs() < 1e-14);
        }
    }
    let bf = &w.forcing;
    assert_eq!(bf.body_force_at(-1.0)[0], 0.0);
    assert_eq!(bf.body_force_at(0.005)[0], 1.0);
    assert_eq!(bf.body_force_at(5.0)[0], 2.0);
}
