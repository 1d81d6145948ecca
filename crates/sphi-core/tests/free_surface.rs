//! The free-surface detection of Marrone et al. (2010) and the δ+-SPH shifting that uses it
//! (Sun et al. 2017), on a layer of fluid periodic in x with free top and bottom faces.
//!
//! On the lattice the free surface is exactly the top and bottom rows, with normals ±y;
//! on a lattice jittered by ±0.2 Δx it is still those rows and nothing deeper. Shifting a
//! jittered layer 300 times (U = 1 m/s, Δt = h/10: 30 h of travel) regularises its
//! interior (the spread of the completeness C falls more than twofold) while the faces and
//! the four rows under them stay where they are: none moves across the surface by 0.02 Δx
//! on average. (The completeness rule, threshold 0.95, shifts the second row 0.36 Δx and
//! the third and fourth 0.12 Δx towards the face in the same test — the fluid under a
//! surface packs up against it, which in a flow lifts the surface; the test prints both.)
//!
//! The volume relaxation (`sph.shifting_volume_relaxation`): a lattice layer whose densities
//! are 4% high (its volumes m/ρ smaller than the space the particles occupy: C = 0.96, as
//! a shifted wave's bulk drifts) relaxes the particles with a full support back to the
//! lattice's completeness (within 1e-3) and, in the middle, to the lattice's densities,
//! and leaves the densities of the particles with a face particle in their support alone.

use sphi_core::case::ShiftingFreeSurface;
use sphi_core::particles::Vector;
use sphi_core::scheme::free_surface::{detect, SurfacePoint};
use sphi_core::scheme::shifting::{ShiftWork, Shifting};
use sphi_core::setup::lattice::{periodic_box, quiet_case, smoothing_length, table, SplitMix};
use sphi_core::world::World;
use sphi_core::KernelSpec;

const NX: usize = 40;
const NY: usize = 12;
const DX: f64 = 0.01;

/// The layer with Wendland C2 at N_n neighbours, each particle moved by up to ±jitter Δx.
fn layer(nn: f64, jitter: f64) -> (World<2>, f64) {
    layer_of(NY, nn, jitter)
}

fn layer_of(rows: usize, nn: f64, jitter: f64) -> (World<2>, f64) {
    let h = smoothing_length(nn, DX);
    let case = quiet_case(DX, 10.0);
    let mut w = periodic_box(NX, rows, DX, &case, h, table(&KernelSpec::WendlandC2, 2, 0).unwrap(), [true, false]);
    let mut rng = SplitMix(7);
    for x in w.state.particles.pos.iter_mut() {
        x[0] += jitter * DX * rng.next_f64();
        x[1] += jitter * DX * rng.next_f64();
    }
    w.evaluate();
    (w, h)
}

fn row(i: usize) -> usize {
    i / NX // periodic_box lays the rows bottom to top
}

fn surface_of(w: &World<2>, h: f64) -> Vec<SurfacePoint<2>> {
    let mut out = Vec::new();
    detect(&w.state.particles, &w.neighbours, &w.periodic, &w.table, h, w.pair_block, &Default::default(), &mut out);
    out
}

#[test]
fn the_lattice_surface_is_the_top_and_bottom_rows() {
    for nn in [21.0, 40.0] {
        let (w, h) = layer(nn, 0.0);
        let s = surface_of(&w, h);
        println!("N_n {nn}: λ on the faces {:.3}, in the middle {:.4}", s[0].lambda, s[NX * NY / 2].lambda);
        for (i, sp) in s.iter().enumerate() {
            let edge = row(i) == 0 || row(i) == NY - 1;
            assert_eq!(sp.surface, edge, "N_n {nn}: particle {i} in row {} (λ {:.3})", row(i), sp.lambda);
            if edge {
                let up = if row(i) == 0 { -1.0 } else { 1.0 };
                assert!((sp.normal - Vector::<2>::new(0.0, up)).norm() < 1e-9, "normal {:?}", sp.normal);
                assert!(sp.lambda > 0.2 && sp.lambda < 0.75, "a flat surface's λ is about a half: {}", sp.lambda);
            }
            if row(i) >= 4 && row(i) < NY - 4 {
                assert!(sp.lambda > 0.95 && sp.lambda < 1.0001, "a full support's λ is the lattice's β, near 1: {}", sp.lambda);
            }
        }
    }
}

#[test]
fn a_jittered_surface_is_found_and_nothing_deeper() {
    let (w, h) = layer(40.0, 0.2);
    let s = surface_of(&w, h);
    let edge = (0..s.len()).filter(|&i| row(i) == 0 || row(i) == NY - 1);
    let found = edge.clone().filter(|&i| s[i].surface).count();
    println!("{found} of the {} face particles found", 2 * NX);
    assert!(found >= 2 * NX - 2, "{found} of the {} face particles found", 2 * NX);
    let deep: Vec<usize> = (0..s.len()).filter(|&i| s[i].surface && row(i) >= 2 && row(i) < NY - 2).collect();
    assert!(deep.is_empty(), "particles two rows deep or more marked as surface: {deep:?}");
    for i in edge.filter(|&i| s[i].surface) {
        let up = if row(i) == 0 { -1.0 } else { 1.0 };
        assert!(s[i].normal[1] * up > 0.8, "particle {i}'s normal {:?}", s[i].normal);
    }
}

/// Top-row height change (in Δx) and the spread of C in the interior before and after
/// shifting the jittered layer 300 times.
fn shifted(model: ShiftingFreeSurface) -> (f64, f64, f64) {
    let (mut w, h) = layer(40.0, 0.2);
    let top: Vec<usize> = (0..w.state.particles.len()).filter(|&i| row(i) == NY - 1).collect();
    let bottom: Vec<usize> = (0..w.state.particles.len()).filter(|&i| row(i) == 0).collect();
    let mean_y = |w: &World<2>, set: &[usize]| set.iter().map(|&i| w.state.particles.pos[i][1]).sum::<f64>() / set.len() as f64;
    let spread = |w: &World<2>| {
        let t = &w.table;
        let inv_hd = 1.0 / (h * h);
        let p = &w.state.particles;
        let cs: Vec<f64> = (0..p.len())
            .filter(|&i| p.pos[i][1] > 4.0 * DX && p.pos[i][1] < (NY as f64 - 4.0) * DX)
            .map(|i| t.eval(0.0).w * inv_hd * DX * DX + w.neighbours.of(i).iter().map(|&j| t.eval(w.periodic.displacement(&p.pos[i], &p.pos[j as usize]).norm() / h).w * inv_hd * DX * DX).sum::<f64>())
            .collect();
        let m = cs.iter().sum::<f64>() / cs.len() as f64;
        (cs.iter().map(|c| (c - m).powi(2)).sum::<f64>() / cs.len() as f64).sqrt()
    };
    let (y0, yb0, s0) = (mean_y(&w, &top), mean_y(&w, &bottom), spread(&w));
    let mid = 0.5 * NY as f64 * DX;
    let out0: Vec<f64> = w.state.particles.pos.iter().map(|x| (x[1] - mid).abs()).collect();
    for v in w.state.particles.vel.iter_mut() {
        *v = Vector::<2>::new(1.0, 0.0);
    }
    let s = Shifting { coefficient: 2.0, surface: 0.95, delta_plus: model == ShiftingFreeSurface::DeltaPlus, velocity: sphi_core::case::ShiftingVelocity::Local, volume_relaxation: 0.0, h, dx: DX };
    let mut work = ShiftWork::default();
    let dt = 0.1 * h; // U = 1 m/s: a tenth of h per step
    for _ in 0..300 {
        w.evaluate();
        let rates = w.rates.continuity.clone();
        s.shift(&mut w.state.particles, &w.neighbours, &w.periodic, &w.table, &rates, &mut work, dt, w.pair_block);
    }
    w.evaluate();
    let face = ((mean_y(&w, &top) - y0) + (yb0 - mean_y(&w, &bottom))) / (2.0 * DX);
    // the mean outward move of each of the four rows under a face
    let rows: Vec<f64> = (0..4)
        .map(|r| {
            let set: Vec<usize> = (0..w.state.particles.len()).filter(|&i| row(i) == r || row(i) == NY - 1 - r).collect();
            set.iter().map(|&i| (w.state.particles.pos[i][1] - mid).abs() - out0[i]).sum::<f64>() / (set.len() as f64 * DX)
        })
        .collect();
    println!("{model:?}: the faces move out {face:.3} Δx, the rows under them {rows:.3?} Δx; spread of C {s0:.2e} -> {:.2e}", spread(&w));
    (rows.iter().fold(face.abs(), |a, r| a.max(r.abs())), s0, spread(&w))
}

#[test]
fn delta_plus_shifting_keeps_the_faces_in_place() {
    let (moved, s0, s1) = shifted(ShiftingFreeSurface::DeltaPlus);
    shifted(ShiftingFreeSurface::Completeness); // for the comparison it prints
    assert!(moved < 0.02, "the face or a row under it moved by {moved} Δx across the surface");
    assert!(s1 < 0.5 * s0, "the interior was not regularised: spread of C {s0} -> {s1}");
}

#[test]
fn volume_relaxation_brings_the_bulk_back_to_the_lattice_volumes() {
    const ROWS: usize = 24;
    let (mut w, h) = layer_of(ROWS, 40.0, 0.0);
    let c_lattice = w.table.lattice_completeness::<2>(h / DX);
    // densities 4% high: volumes m/ρ 4% smaller than the lattice's cells
    let rho_lattice: Vec<f64> = w.state.particles.rho.clone();
    for r in w.state.particles.rho.iter_mut() {
        *r *= 1.04;
    }
    let rho0: Vec<f64> = w.state.particles.rho.clone();
    let s = Shifting { coefficient: 2.0, surface: 0.95, delta_plus: true, velocity: sphi_core::case::ShiftingVelocity::Local, volume_relaxation: 0.01, h, dx: DX };
    let mut work = ShiftWork::default();
    // u = 0: nothing moves, only the volumes relax
    for _ in 0..3000 {
        let rates = w.rates.continuity.clone();
        s.shift(&mut w.state.particles, &w.neighbours, &w.periodic, &w.table, &rates, &mut work, 1e-3, w.pair_block);
    }
    let p = &w.state.particles;
    let inv_hd = 1.0 / (h * h);
    let w0 = w.table.eval(0.0).w * inv_hd;
    let completeness = |i: usize| w0 * p.mass[i] / p.rho[i] + w.neighbours.of(i).iter().map(|&j| w.table.eval(w.periodic.displacement(&p.pos[i], &p.pos[j as usize]).norm() / h).w * inv_hd * p.mass[j as usize] / p.rho[j as usize]).sum::<f64>();
    // the supports reach 3.56 Δx: rows 0–3 and 20–23 have a face particle in theirs
    let band = |i: usize| row(i) < 4 || row(i) >= ROWS - 4;
    let (mut c_worst, mut rho_worst) = (0.0f64, 0.0f64);
    for i in (0..p.len()).filter(|&i| !band(i)) {
        c_worst = c_worst.max((completeness(i) / c_lattice - 1.0).abs());
        if (8..16).contains(&row(i)) {
            rho_worst = rho_worst.max((p.rho[i] / rho_lattice[i] - 1.0).abs());
        }
    }
    println!("C_lattice {c_lattice:.5}; full supports: largest |C/C_lattice − 1| {c_worst:.1e}; rows 8–15: largest |ρ/ρ_lattice − 1| {rho_worst:.1e}");
    // from 0.04 (the grid-scale modes near the band relax at the rate of the kernel's small
    // high-wavenumber transform, so not to round-off in 3000 steps)
    assert!(c_worst < 1e-3, "the relaxation did not bring C to the lattice's: |C/C_lattice − 1| up to {c_worst}");
    assert!(rho_worst < 2e-3, "the bulk did not return to the lattice's density: {rho_worst}");
    for i in (0..p.len()).filter(|&i| band(i)) {
        assert_eq!(p.rho[i], rho0[i], "particle {i} (row {}) has a face particle in its support and must keep its density", row(i));
    }
}

#[test]
fn the_lattice_completeness_is_one_but_for_aliasing() {
    let t = table(&KernelSpec::WendlandC2, 2, 0).unwrap();
    // N_n = 40 (h = 1.78 Δx): the periodic wave's interior reads 1.0022 at t = 0 (a kd-tree
    // sum over the snapshot, scipy); wide kernels approach the continuum's 1
    let c40 = t.lattice_completeness::<2>(smoothing_length(40.0, 1.0));
    println!("C_lattice at N_n 40: {c40:.5}");
    assert!((c40 - 1.0022).abs() < 2e-4, "{c40}");
    assert!((t.lattice_completeness::<2>(4.0) - 1.0).abs() < 1e-4);
}

/// `sph.shifting_velocity = "neighbours"`: the shift's U is the largest |u_j| over the
/// particle's support. On a jittered layer at rest but for one particle's neighbours moving
/// around it at 1 m/s (the particle itself at rest: a stagnation point), "local" leaves that
/// particle where it is, "neighbours" shifts it by A h U Δt |∇C| with U = 1 m/s — the same
/// shift as "max" there — and both leave every particle whose support is at rest unmoved.
#[test]
fn neighbours_velocity_scale_shifts_a_stagnation_point_and_leaves_rest_alone() {
    use sphi_core::case::ShiftingVelocity;
    let (mut w, h) = layer(21.0, 0.2);
    let centre = (NY / 2) * NX + NX / 2;
    let ring: Vec<usize> = w.neighbours.of(centre).iter().map(|&j| j as usize).collect();
    for &j in &ring {
        let d = w.periodic.displacement(&w.state.particles.pos[j], &w.state.particles.pos[centre]);
        w.state.particles.vel[j] = Vector::<2>::new(-d[1], d[0]).normalize(); // 1 m/s around it
    }
    w.evaluate();
    let rates = w.rates.continuity.clone();
    let shift = |velocity: ShiftingVelocity| {
        let s = Shifting { coefficient: 2.0, surface: 0.95, delta_plus: true, velocity, volume_relaxation: 0.0, h, dx: DX };
        let mut p = w.state.particles.clone();
        let mut work = ShiftWork::default();
        s.shift(&mut p, &w.neighbours, &w.periodic, &w.table, &rates, &mut work, 0.1 * h, w.pair_block);
        (0..p.len()).map(|i| w.periodic.displacement(&p.pos[i], &w.state.particles.pos[i]).norm()).collect::<Vec<f64>>()
    };
    let (local, nb, max) = (shift(ShiftingVelocity::Local), shift(ShiftingVelocity::Neighbours), shift(ShiftingVelocity::Max));
    assert_eq!(local[centre], 0.0, "local: the stagnation point is not shifted");
    assert!(nb[centre] > 1e-3 * DX, "neighbours: the stagnation point is shifted ({:e} Δx)", nb[centre] / DX);
    assert!((nb[centre] - max[centre]).abs() <= 1e-12 * DX, "U = 1 m/s as the largest |u|: {} against {}", nb[centre], max[centre]);
    // a particle with nothing moving in its support
    let moving: Vec<usize> = std::iter::once(centre).chain(ring.iter().copied()).collect();
    let still = (0..w.state.particles.len()).filter(|&i| w.neighbours.of(i).iter().all(|&j| !moving.contains(&(j as usize))) && !moving.contains(&i));
    let mut n = 0;
    for i in still {
        n += 1;
        assert_eq!(nb[i], 0.0, "particle {i}: nothing moves in its support");
    }
    assert!(n > 100, "{n} particles at rest with a support at rest");
}
