//! The repulsive wall force (6.11), radial and along the wall normal ("damped-normal"):
//! the force field a fluid particle feels over a row of boundary particles and over the
//! staircase of the shipped beach.

use sphi_core::case::Case;
use sphi_core::boundary::{wall_force, WallForceParams};
use sphi_core::case::WallForce;
use sphi_core::particles::{Kind, Vector};
use sphi_core::setup::build;

type V = Vector<2>;

fn params(force: WallForce, spacing: f64) -> WallForceParams {
    WallForceParams { force, ks: 1.0e4, kd: 0.3, r0: spacing, spacing, strength: 0.0 }
}

/// Total wall force on a fluid particle at `x` with velocity `u` from boundary particles
/// at `walls` (position, normal into the solid).
fn total(prm: &WallForceParams, x: V, u: V, walls: &[(V, V)]) -> V {
    walls.iter().fold(V::zeros(), |f, (xj, nj)| {
        let dx = x - xj;
        f + wall_force(prm, &dx, dx.norm(), &u, nj, 1.0, 1.0, 0.0)
    })
}

/// A straight bed: boundary particles Δ apart on y = 0, normals pointing down into it.
fn row(spacing: f64) -> Vec<(V, V)> {
    (-20..=20).map(|k| (V::new(k as f64 * spacing, 0.0), V::new(0.0, -1.0))).collect()
}

#[test]
fn over_a_straight_row_the_normal_force_depends_on_the_height_only() {
    let d = 0.005;
    let prm = params(WallForce::DampedNormal, d);
    let walls = row(d);
    for &y in &[0.3 * d, 0.6 * d, 0.9 * d] {
        for k in 0..=20 {
            let x = V::new(k as f64 / 20.0 * d, y);
            let f = total(&prm, x, V::zeros(), &walls);
            // the windows ½(1 + cos(π t/Δ)) of a row sum to 1: the spring k^s (r0 − y), up
            let want = prm.ks * (prm.r0 - y);
            assert!(f[0].abs() < 1e-9 * want, "tangential force {} at {x:?}", f[0]);
            assert!((f[1] - want).abs() < 1e-9 * want, "normal force {} ≠ {want} at {x:?}", f[1]);
        }
    }
    // out of range: nothing
    assert_eq!(total(&prm, V::new(0.3 * d, 1.01 * d), V::zeros(), &walls), V::zeros());
    // the dashpot opposes the approach: u = (0, −v) adds k^d v, up
    let v = 0.2;
    let f = total(&prm, V::new(0.37 * d, 0.5 * d), V::new(0.0, -v), &walls);
    let want = prm.ks * 0.5 * d + prm.kd * v;
    assert!((f[1] - want).abs() < 1e-9 * want && f[0].abs() < 1e-9 * want, "{f:?} vs {want}");
}

#[test]
fn the_radial_force_has_a_notch_between_each_two_boundary_particles() {
    // the thesis's (6.11) from each particle: at 0.6 Δ over the row a particle a quarter
    // spacing from the midpoint is pushed towards it harder than gravity pulls along a 1:10
    // beach (g sin θ = 0.98 m/s²), which is what traps a thin film (docs/THEORY.md)
    let d = 0.005;
    let prm = params(WallForce::Damped, d);
    let walls = row(d);
    let f = total(&prm, V::new(0.25 * d, 0.6 * d), V::zeros(), &walls);
    assert!(f[0] > 2.0, "push towards the midpoint x = Δ/2: {f:?}");
    let f = total(&prm, V::new(0.75 * d, 0.6 * d), V::zeros(), &walls);
    assert!(f[0] < -2.0, "push towards the midpoint x = Δ/2: {f:?}");
    // a boundary particle without a normal falls back to the radial force
    let n = params(WallForce::DampedNormal, d);
    let bare: Vec<(V, V)> = walls.iter().map(|(x, _)| (*x, V::zeros())).collect();
    let x = V::new(0.25 * d, 0.6 * d);
    assert_eq!(total(&n, x, V::zeros(), &bare), total(&prm, x, V::zeros(), &walls));
}

#[test]
fn along_the_shipped_beach_the_normal_force_never_pushes_along_the_slope() {
    let case = Case::from_toml_str(include_str!("../../../cases/wave.toml"), &[]).unwrap();
    let f = case.flume.clone().unwrap();
    let w = build::<2>(&case).unwrap();
    let p = &w.state.particles;
    let walls: Vec<(V, V)> = (0..p.len()).filter(|&i| p.kind[i] == Kind::FixedBoundary).map(|i| (p.pos[i], p.normal[i])).collect();
    let dx = case.particles.spacing;
    let th = f.slope.atan();
    let (along, up) = (V::new(th.cos(), th.sin()), V::new(-th.sin(), th.cos()));
    let g_along = 9.81 * th.sin();
    let mut radial_max = 0.0f64;
    for kind in [WallForce::Damped, WallForce::DampedNormal] {
        let prm = WallForceParams { spacing: dx, ..w.wall.term.params };
        let prm = WallForceParams { force: kind, ..prm };
        let mut pushed = 0;
        // a path on the beach 0.6 Δx above the slope line, over two steps of the staircase
        for k in 0..400 {
            let x0 = f.toe + 0.5 + k as f64 / 400.0 * 20.0 * dx;
            let x = V::new(x0, f.bed(x0)) + up * (0.6 * dx);
            let fa = total(&prm, x, V::zeros(), &walls).dot(&along);
            if kind == WallForce::DampedNormal {
                // the normals of the beach's particles are the slope's: no component along it
                assert!(fa.abs() < 1e-9 * prm.ks * dx, "force {fa} along the slope at {x:?}");
            } else {
                radial_max = radial_max.max(fa.abs());
                pushed += (fa.abs() > g_along) as usize;
            }
        }
        if kind == WallForce::Damped {
            assert!(pushed > 40, "the radial force beats gravity along the slope at {pushed} of 400 points");
        }
    }
    assert!(radial_max > 3.0 * g_along, "radial force along the slope at most {radial_max}");
}

/// Two fluid particles on one point (what the notches of the radial force did on the beach
/// of wave case 2, docs/VALIDATION.md) are a legal state: ∇w_ij = 0 between them, so the
/// rates, the step and the turbulence diagnostics stay finite (they were 0/0 = NaN).
#[test]
fn two_fluid_particles_on_one_point_step_finitely() {
    let text = r#"
[domain]
min = [-0.05, -0.05]
max = [0.25, 0.25]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0]
max = [0.2, 0.1]
[[wall]]
points = [[0.0, 0.2], [0.0, 0.0], [0.2, 0.0], [0.2, 0.2]]
[physics]
c = 20.0
nu = 1.0e-6
[sph]
kernel = "wendland-c2"
neighbours = 21
[pressure]
model = "tait"
delta = 0.1
[viscosity]
artificial = 0.01
[boundary]
force = "damped"
ks = 1.0e4
r0_spacings = 1.0
[time]
end = 1.0
"#;
    let case = Case::from_toml_str(text, &[]).unwrap();
    let mut w = build::<2>(&case).unwrap();
    let p = &mut w.state.particles;
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).collect();
    // two neighbours in the middle of the tank, one moved onto the other
    let a = *fluid.iter().min_by(|&&i, &&j| (p.pos[i] - V::new(0.1, 0.05)).norm().total_cmp(&(p.pos[j] - V::new(0.1, 0.05)).norm())).unwrap();
    let b = *fluid.iter().filter(|&&j| j != a).min_by(|&&i, &&j| (p.pos[i] - p.pos[a]).norm().total_cmp(&(p.pos[j] - p.pos[a]).norm())).unwrap();
    p.pos[b] = p.pos[a];
    for _ in 0..20 {
        w.step().expect("a step with a coincident pair");
    }
    let p = &w.state.particles;
    assert!(p.pos.iter().all(|x| x.iter().all(|c| c.is_finite())) && p.rho.iter().all(|r| r.is_finite()));
    let t = sphi_core::diagnostics::turbulence(&w, None);
    assert!(t.tke.iter().chain(t.dissipation.iter()).all(|v| v.is_finite()), "turbulence diagnostics not finite");
}

/// `boundary.layout = "rows"` lays the beach's boundary particles in rows parallel to the
/// slope at (l + ½) Δx behind it: with "damped-normal" a particle gliding 0.6 Δx from the
/// first row then feels the same push everywhere (no notches, no staircase risers), whereas
/// over the lattice's staircase the push switches on and off along the slope.
#[test]
fn rows_parallel_to_the_beach_push_the_same_all_along_it() {
    let mut spread = Vec::new();
    for layout in ["lattice", "rows"] {
        let set = [format!("boundary.layout=\"{layout}\""), "boundary.force=\"damped-normal\"".to_string()];
        let case = Case::from_toml_str(include_str!("../../../cases/wave.toml"), &set).unwrap();
        let f = case.flume.clone().unwrap();
        let w = build::<2>(&case).unwrap();
        let p = &w.state.particles;
        let dx = case.particles.spacing;
        let th = f.slope.atan();
        let (along, up) = (V::new(th.cos(), th.sin()), V::new(-th.sin(), th.cos()));
        let beach: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::FixedBoundary && p.pos[i][0] > f.toe + 0.2 && p.pos[i][0] < f.end - 0.2).collect();
        if layout == "rows" {
            // every beach particle on one of the rows, at a whole number of Δx + ½ behind
            // the slope line, with the slope's normal; the masses are their cells' ρ0 ds Δx
            for &i in &beach {
                let depth = -(p.pos[i] - V::new(p.pos[i][0], f.bed(p.pos[i][0]))).dot(&up);
                let rows = depth / dx - 0.5;
                assert!((rows - rows.round()).abs() < 1e-9 && rows > -0.5, "particle {i} at {} Δx behind the slope", depth / dx);
                assert!((p.normal[i] + up).norm() < 1e-12, "normal {:?}", p.normal[i]);
                assert!((p.mass[i] / (case.physics.rho0 * dx * dx) - 1.0).abs() < 1e-3);
            }
            // and no two boundary particles anywhere closer than Δx/2 (corners, walls' ends)
            let b: Vec<V> = (0..p.len()).filter(|&i| p.kind[i] != Kind::Fluid).map(|i| p.pos[i]).collect();
            for (k, x) in b.iter().enumerate() {
                assert!(b[k + 1..].iter().all(|y| (x - y).norm() >= 0.5 * dx - 1e-12), "two boundary particles closer than Δx/2 at {x:?}");
            }
        }
        let walls: Vec<(V, V)> = (0..p.len()).filter(|&i| p.kind[i] == Kind::FixedBoundary).map(|i| (p.pos[i], p.normal[i])).collect();
        let prm = WallForceParams { spacing: dx, ..w.wall.term.params };
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for k in 0..400 {
            let x0 = f.toe + 0.5 + k as f64 / 400.0 * 20.0 * dx;
            // 0.1 Δx above the slope line: 0.6 Δx from the first row
            let x = V::new(x0, f.bed(x0)) + up * (0.1 * dx);
            let fw = total(&prm, x, V::zeros(), &walls);
            let normal = fw.dot(&up);
            assert!(fw.dot(&along).abs() < 1e-9 * prm.ks * dx, "force along the slope {fw:?}");
            lo = lo.min(normal);
            hi = hi.max(normal);
        }
        // the spring k^s (r0 − 0.6 Δx) of a straight row at 0.6 Δx
        let want = prm.ks * (prm.r0 - 0.6 * dx);
        spread.push((lo / want, hi / want));
    }
    let (lat, rows) = (spread[0], spread[1]);
    assert!(rows.0 > 0.99 && rows.1 < 1.01, "rows: the push ranges over {rows:?} of k^s (r0 − y)");
    assert!(lat.0 < 0.5 && lat.1 > 1.5, "lattice: the push ranged over only {lat:?}");
}
