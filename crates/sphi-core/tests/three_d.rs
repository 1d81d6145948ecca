//! Three dimensions (issue 30): the operators' lattice consistency on analytic fields in 3D
//! for n = 0, 1, 2; box walls (a 2D box container lays the same boundary particles as the
//! polyline tank it replaces); the 3D tank at rest holds its hydrostatic pressure; a 3D run
//! is bit-identical on 1 and 2 threads; 3D case errors name their key; the periodic Beltrami
//! (ABC) flow: its balance at t = 0 converging at second order, and its exact decay.

use sphi_core::case::{Case, PressureModel};
use sphi_core::filters::kernel_table::KernelTable;
use sphi_core::particles::{Kind, Vector};
use sphi_core::setup::lattice::{inside, periodic_lattice, quiet_case, smoothing_length_in, table};
use sphi_core::world::World;
use sphi_core::KernelSpec;

const N: usize = 18;
const DX: f64 = 0.01;
const NN: f64 = 30.0;

/// An N³ lattice (not periodic) with order n, the quintic spline at N_n = 30 within 2h (about
/// 100 within its support 3h): of the kernels, the one whose 3D lattice moments are nearest 1
/// (`cargo run --release -p sphi-core --example consistency 3`; docs/THEORY.md, "Three
/// dimensions").
fn lattice(n: usize, f: impl FnOnce(&mut Case)) -> World<3> {
    let h = smoothing_length_in(3, NN, DX);
    let mut case = quiet_case(DX, 10.0);
    f(&mut case);
    periodic_lattice([N; 3], DX, &case, h, table(&KernelSpec::QuinticSpline, 3, n).unwrap(), [false; 3])
}

/// β = Σ_j dΩ ∂_x φ(r_i − r_j) (x_j − x_i) on the cubic lattice, summed here independently of
/// the library (three nested loops), with dΩ = Δx³ and ∂_x φ = φ'(r)/h⁴ (−x/r).
fn beta(t: &KernelTable, h: f64) -> f64 {
    let reach = (t.support() * h / DX).ceil() as i32 + 1;
    let mut b = 0.0;
    for i in -reach..=reach {
        for j in -reach..=reach {
            for k in -reach..=reach {
                let (x, y, z) = (i as f64 * DX, j as f64 * DX, k as f64 * DX);
                let r = (x * x + y * y + z * z).sqrt();
                if r > 0.0 {
                    b += DX.powi(3) * t.eval(r / h).dphi / h.powi(4) * (-x / r) * x;
                }
            }
        }
    }
    b
}

/// Particles with a full support whose neighbours have full supports too.
fn interior(w: &World<3>) -> Vec<usize> {
    inside(w, N as f64 * DX, 2.0 * w.radius() + 0.5 * DX)
}

#[test]
fn gradient_of_linear_pressure_and_velocity_in_3d() {
    for n in 0..=2 {
        let mut w = lattice(n, |c| c.pressure.model = PressureModel::Equation);
        let b = beta(&w.table, w.scheme.h);
        // the library's lattice moment is the same sum
        let (_, b_lib) = w.table.lattice_beta_in::<3>(w.scheme.h / DX);
        assert!((b - b_lib).abs() < 1e-12, "n {n}: β {b} vs the library's {b_lib}");
        // the continuum moment is 1; the cubic lattice's aliasing at N_n = 30 is 4.7e-4 (n = 0),
        // 8.5e-3 (n = 1) and −0.12 (n = 2: why n = 2 needs far more neighbours in 3D)
        assert!((b - 1.0).abs() < [1e-3, 1.5e-2, 0.2][n], "n {n}: β − 1 = {:.3e}", b - 1.0);
        let g = Vector::<3>::new(300.0, -120.0, 45.0);
        let a = nalgebra::Matrix3::new(0.3, -0.2, 0.1, 0.5, 0.1, -0.4, 0.2, 0.05, -0.15);
        for i in 0..w.state.particles.len() {
            let x = w.state.particles.pos[i];
            w.state.particles.p[i] = 50.0 + g.dot(&x);
            w.state.particles.vel[i] = a * x;
        }
        w.evaluate();
        let inner = interior(&w);
        assert!(inner.len() >= 64, "{}", inner.len());
        let grads = w.velocity_gradients();
        for &i in &inner {
            // ρ du/dt = −G(p) + (the linear velocity's viscous term: none, ν = 0)
            let gp = -w.rates.momentum[i].acc * w.state.particles.rho[i];
            assert!((gp - g * b).norm() < 1e-9 * g.norm(), "n {n} particle {i}: G(p) {gp:?} vs β g {:?}", g * b);
            let c = &w.rates.continuity[i];
            assert!((c.div_u - b * a.trace()).abs() < 1e-9 * a.norm(), "n {n}: div u {} vs {}", c.div_u, b * a.trace());
            assert!((grads[i] - a * b).norm() < 1e-9 * a.norm(), "n {n}: ∇u {} vs {}", grads[i], a * b);
        }
    }
}

#[test]
fn the_lattice_correction_makes_3d_gradients_exact() {
    for n in 0..=1 {
        let mut w = lattice(n, |c| c.pressure.model = PressureModel::Equation);
        let (bw, bphi) = w.table.lattice_beta_in::<3>(w.scheme.h / DX);
        w.table.renormalise(bw, bphi);
        let g = Vector::<3>::new(-80.0, 20.0, 200.0);
        for i in 0..w.state.particles.len() {
            w.state.particles.p[i] = g.dot(&w.state.particles.pos[i]);
        }
        w.evaluate();
        for &i in &interior(&w) {
            let gp = -w.rates.momentum[i].acc * w.state.particles.rho[i];
            assert!((gp - g).norm() < 1e-9 * g.norm(), "n {n}: {gp:?} vs {g:?}");
        }
    }
}

const TANK_2D: &str = r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]
[particles]
spacing = 0.02
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 0.3]
[physics]
c = 20.0
[time]
end = 1.0
"#;

#[test]
fn a_2d_box_container_lays_the_polyline_tanks_particles() {
    let poly = Case::from_toml_str(&format!("{TANK_2D}[[wall]]\npoints = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]\n"), &[]).unwrap();
    let boxed = Case::from_toml_str(&format!("{TANK_2D}[[wall]]\nbox = {{ min = [0.0, 0.0], max = [1.0, 1.0], open = [\"+y\"] }}\n"), &[]).unwrap();
    let key = |w: &World<2>, kind: Kind| {
        let p = w.particles();
        let mut v: Vec<(i64, i64)> = (0..p.len())
            .filter(|&i| p.kind[i] == kind && p.pos[i][1] <= 1.0)
            .map(|i| ((p.pos[i][0] / 1e-6).round() as i64, (p.pos[i][1] / 1e-6).round() as i64))
            .collect();
        v.sort();
        v
    };
    let (a, b) = (sphi_core::setup::build::<2>(&poly).unwrap(), sphi_core::setup::build::<2>(&boxed).unwrap());
    assert_eq!(key(&a, Kind::Fluid), key(&b, Kind::Fluid));
    let (wa, wb) = (key(&a, Kind::FixedBoundary), key(&b, Kind::FixedBoundary));
    assert!(wa.len() > 300, "{}", wa.len());
    assert_eq!(wa, wb, "the boundary particles below the walls' top differ");
    // the normals into the solid along the flat parts: −x on the left wall, −y below
    let p = b.particles();
    for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::FixedBoundary) {
        let (x, y, n) = (p.pos[i][0], p.pos[i][1], p.normal[i]);
        if x < 0.0 && y > 0.0 {
            assert!((n - Vector::<2>::new(-1.0, 0.0)).norm() < 1e-12, "{x} {y} {n:?}");
        }
        if y < 0.0 && x > 0.0 && x < 1.0 {
            assert!((n - Vector::<2>::new(0.0, -1.0)).norm() < 1e-12, "{x} {y} {n:?}");
        }
    }
}

const TANK_3D: &str = r#"
dim = 3
[domain]
min = [-0.1, -0.1, -0.1]
max = [0.3, 0.3, 0.4]
[particles]
spacing = 0.025
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.2]
[[wall]]
box = { min = [0.0, 0.0, 0.0], max = [0.2, 0.2, 0.3], open = ["+z"] }
[physics]
nu = 1.0e-6
c = 14.0
[sph]
neighbours = 50
lattice_correction = true
[pressure]
model = "tait"
delta = 0.1
[viscosity]
artificial = 0.1
[boundary]
force = "none"
pressure = "extrapolated"
[time]
end = 0.3
cfl = 0.2
[[probe]]
name = "P"
kind = "point"
at = [0.1, 0.1, 0.05]
[[probe]]
name = "H"
kind = "gauge"
at = [0.1, 0.1]
[[probe]]
name = "W"
kind = "wall"
from = [0.0, 0.05, 0.0]
to = [0.0, 0.15, 0.1]
[[probe]]
name = "F"
kind = "front"
"#;

#[test]
fn a_3d_tank_at_rest_holds_its_hydrostatic_pressure() {
    // the box's five faces, three layers each (support 2h = 2.29 Δx), none on top
    let w = sphi_core::setup::build::<3>(&Case::from_toml_str(TANK_3D, &[]).unwrap()).unwrap();
    let p = w.particles();
    assert!((0..p.len()).filter(|&i| p.kind[i].is_boundary()).all(|i| p.pos[i][2] <= 0.3 + 1e-9));
    tank_at_rest(TANK_3D);
}

/// The 3D tank with its box wall replaced by five planes (the floor and four sides): the
/// planes lay the lattice behind them within the domain box, and the water stays at rest.
#[test]
fn a_3d_tank_of_planes_holds_its_hydrostatic_pressure() {
    let planes = [([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]), ([0.2, 0.0, 0.0], [-2.0, 0.0, 0.0]), ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]), ([0.0, 0.2, 0.0], [0.0, -1.0, 0.0])];
    let walls: String = planes.iter().map(|(p, n)| format!("[[wall]]\nplane = {{ point = {p:?}, normal = {n:?} }}\n")).collect();
    let text = TANK_3D.replace("[[wall]]\nbox = { min = [0.0, 0.0, 0.0], max = [0.2, 0.2, 0.3], open = [\"+z\"] }\n", &walls);
    assert!(text.contains("plane") && !text.contains("box"));
    let case = Case::from_toml_str(&text, &[]).unwrap();
    let w = sphi_core::setup::build::<3>(&case).unwrap();
    let (p, dx) = (w.particles(), case.particles.spacing);
    // every boundary particle is behind a plane within the layers, the normal that plane's
    // −n̂; the floor's (laid first, so a corner point is the floor's): every lattice point of
    // the domain with −thickness < z < 0
    let thick = 3.0 * dx; // the support 2h = 2.29 Δx: three layers
    let mut floor = 0;
    for i in (0..p.len()).filter(|&i| p.kind[i].is_boundary()) {
        let x = p.pos[i];
        let behind = planes.iter().find(|(q, n)| {
            let n = Vector::<3>::from_row_slice(n).normalize();
            let d = -(x - Vector::<3>::from_row_slice(q)).dot(&n);
            d > 0.0 && d <= thick + 1e-9 && (p.normal[i] + n).norm() < 1e-12
        });
        assert!(behind.is_some(), "boundary particle at {x:?} (normal {:?}) is behind no plane", p.normal[i]);
        floor += usize::from((p.normal[i] - Vector::<3>::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    }
    // the domain [−0.1, 0.3]² in x, y: 16 × 16 columns, three layers under z = 0 (the side
    // planes' particles reach down to the domain's bottom, z = −0.0875 m)
    assert_eq!(floor, 16 * 16 * 3, "the floor's particles");
    tank_at_rest(&text);
    // a plane whose solid lies outside the domain box lays nothing: an error naming it
    let e = Case::from_toml_str(&format!("{TANK_3D}[[wall]]\nplane = {{ point = [0.0, 0.0, -0.5], normal = [0.0, 0.0, 1.0] }}\n"), &[]).map(|c| sphi_core::setup::build::<3>(&c).err().map(|e| e.to_string()).unwrap_or_default()).unwrap();
    assert!(e.contains("`wall[1].plane`") && e.contains("no boundary particles"), "{e}");
    let e = Case::from_toml_str(&format!("{TANK_3D}[[wall]]\nplane = {{ point = [0.0, 0.0, 0.0], normal = [0.0, 0.0, 0.0] }}\n"), &[]).unwrap_err().to_string();
    assert!(e.contains("`wall[1].plane.normal`"), "{e}");
    let e = Case::from_toml_str(&format!("{TANK_3D}[[wall]]\nplane = {{ point = [0.0, 0.0], normal = [0.0, 0.0, 1.0] }}\n"), &[]).unwrap_err().to_string();
    assert!(e.contains("`wall[1].plane.point`") && e.contains("3 components"), "{e}");
}

/// The tank of `text` at rest to its end: the probes read the hydrostatic state, none lost.
fn tank_at_rest(text: &str) {
    let case = Case::from_toml_str(text, &[]).unwrap();
    assert_eq!(case.physics.gravity, vec![0.0, 0.0, -9.81], "the 3D default gravity is down z");
    let mut w = sphi_core::setup::build::<3>(&case).unwrap();
    let fluid0 = w.particles().count(Kind::Fluid);
    assert_eq!(fluid0, 8 * 8 * 8);
    w.evaluate();
    let (mut t, mut samples) = (0.0, Vec::new());
    while t < case.time.end {
        w.step().unwrap();
        t = w.state.clock.time;
        if t > 0.15 {
            samples.push(sphi_core::diagnostics::sample(&w, &case.probe[0], &case.domain.min, &case.domain.max));
        }
    }
    let probe = |k: usize| sphi_core::diagnostics::sample(&w, &case.probe[k], &case.domain.min, &case.domain.max);
    // the gauge on the tank's axis reads the still surface h0 = 0.2 m
    let (h, dx) = (probe(1), case.particles.spacing);
    assert!((h - 0.2).abs() < 0.5 * dx, "gauge {h} m vs h0 = 0.2 m");
    // the rectangle 0.05 ≤ y ≤ 0.15, 0 ≤ z ≤ 0.1 on the wall x = 0: ρ0 g (h0 − z̄), z̄ = 0.05 m
    let wall = probe(2);
    assert!((wall / (1000.0 * 9.81 * 0.15) - 1.0).abs() < 0.05, "wall probe {wall} Pa");
    // the front: the last lattice column, x = 0.2 − Δx/2
    let front = probe(3);
    eprintln!("3D tank at t = {t:.3} s: P {:.1} Pa (mean of the last half), gauge {h:.5} m, wall {wall:.1} Pa, front {front:.5} m", samples.iter().sum::<f64>() / samples.len() as f64);
    assert!((front - (0.2 - 0.5 * dx)).abs() < 0.1 * dx, "front {front} m");
    assert_eq!(w.particles().count(Kind::Fluid), fluid0, "fluid lost");
    // the mean pressure at the probe over the last half against ρ0 g (h0 − z), h0 = 0.2 m
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    let exact = 1000.0 * 9.81 * (0.2 - 0.05);
    assert!((mean / exact - 1.0).abs() < 0.03, "P {mean:.1} Pa vs ρ0 g (h0 − z) = {exact:.1} Pa");
    // and the water is (nearly) at rest: the mean speed well below √(g h0) = 1.4 m/s
    let pt = w.particles();
    let speed = (0..pt.len()).filter(|&i| pt.kind[i] == Kind::Fluid).map(|i| pt.vel[i].norm()).sum::<f64>() / fluid0 as f64;
    assert!(speed < 0.02, "mean speed {speed} m/s");
}

#[test]
fn a_3d_run_is_the_same_on_one_and_two_threads() {
    let case = Case::from_toml_str(TANK_3D, &["particles.spacing=0.05".into()]).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut w = sphi_core::setup::build::<3>(&case).unwrap();
            for _ in 0..30 {
                w.step().unwrap();
            }
            let p = w.particles();
            (0..p.len()).flat_map(|i| (0..3).map(move |a| (p.pos[i][a].to_bits(), p.vel[i][a].to_bits()))).collect::<Vec<_>>()
        })
    };
    let (one, two) = (run(1), run(2));
    assert!(one.len() > 1000);
    assert!(one == two, "1 and 2 threads differ");
}

#[test]
fn a_3d_case_names_the_key_that_is_wrong() {
    let err = |over: &[&str], extra: &str| {
        let over: Vec<String> = over.iter().map(|s| s.to_string()).collect();
        Case::from_toml_str(&format!("{TANK_3D}{extra}"), &over).unwrap_err().to_string()
    };
    let e = err(&["domain.min=[0.0, 0.0]"], "");
    assert!(e.contains("`domain.min`") && e.contains("3 components"), "{e}");
    let e = err(&["fluid.0.velocity=[1.0, 0.0]"], "");
    assert!(e.contains("`fluid[0].velocity`"), "{e}");
    let e = err(&["physics.gravity=[0.0, -9.81]"], "");
    assert!(e.contains("`physics.gravity`"), "{e}");
    let e = err(&["probe.0.at=[0.1, 0.1]"], "");
    assert!(e.contains("`probe[0].at`"), "{e}");
    let e = err(&[], "[[wall]]\npoints = [[0.0, 0.0], [1.0, 0.0]]\n");
    assert!(e.contains("`wall[1].points`") && e.contains("3D"), "{e}");
    let e = err(&[], "[[wall]]\nbox = { min = [0.0, 0.0, 0.0], max = [0.1, 0.1, 0.1], open = [\"+w\"] }\n");
    assert!(e.contains("`wall[1].box.open`"), "{e}");
    let e = err(&["dim=4"], "");
    assert!(e.contains("`dim`"), "{e}");
    // what 3D does not have yet is an error, not a silent 2D run
    let e = err(&[], "[mixing]\n");
    assert!(e.contains("`mixing`") && e.contains("2D only"), "{e}");
    // a 3D case is not built as a 2D world
    let case = Case::from_toml_str(TANK_3D, &[]).unwrap();
    let e = sphi_core::setup::build::<2>(&case).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("`dim`"), "{e}");
}

#[test]
fn the_kd_tree_and_the_cell_list_give_the_same_3d_run() {
    let run = |backend: &str| {
        let case = Case::from_toml_str(TANK_3D, &["particles.spacing=0.05".into(), format!("sph.neighbour_search=\"{backend}\"")]).unwrap();
        let mut w = sphi_core::setup::build::<3>(&case).unwrap();
        for _ in 0..20 {
            w.step().unwrap();
        }
        let p = w.particles();
        (w.neighbours.pairs(), (0..p.len()).flat_map(|i| (0..3).map(move |a| p.pos[i][a])).collect::<Vec<f64>>())
    };
    let ((pairs_c, cell), (pairs_k, kd)) = (run("cell-list"), run("kd-tree"));
    assert_eq!(pairs_c, pairs_k, "neighbour pairs");
    assert!(pairs_c > 10_000, "{pairs_c}");
    let worst = cell.iter().zip(&kd).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-12, "positions differ by {worst:e} m");
}

#[test]
fn a_3d_box_wall_moves_with_its_table() {
    // an obstacle that slides 0.05 m in +y per second along the floor of the tank
    let moving = "[[wall]]\nbox = { min = [0.05, 0.05, 0.0], max = [0.1, 0.1, 0.05], solid = \"inside\" }\nmotion = { kind = \"table\", t = [0.0, 1.0], x = [[0.0, 0.0, 0.0], [0.0, 0.05, 0.0]] }\n";
    // the block trimmed around the obstacle (its particles inside the box dropped)
    let case = Case::from_toml_str(&format!("{TANK_3D}{moving}"), &["time.end=0.05".into(), "fluid.0.trim=true".into()]).unwrap();
    let mut w = sphi_core::setup::build::<3>(&case).unwrap();
    let p0: Vec<Vector<3>> = (0..w.particles().len()).filter(|&i| w.particles().kind[i] == Kind::MovingBoundary).map(|i| w.particles().pos[i]).collect();
    assert!(p0.len() >= 8, "{} moving particles", p0.len());
    // the 2 × 2 × 2 lattice points inside the obstacle are not fluid
    assert_eq!(w.particles().count(Kind::Fluid), 8 * 8 * 8 - 8);
    while w.state.clock.time < case.time.end {
        w.step().unwrap();
    }
    let t = w.state.clock.time;
    let p = w.particles();
    let now: Vec<Vector<3>> = (0..p.len()).filter(|&i| p.kind[i] == Kind::MovingBoundary).map(|i| p.pos[i]).collect();
    assert_eq!(now.len(), p0.len());
    for (a, b) in p0.iter().zip(&now) {
        let d = b - a;
        assert!((d - Vector::<3>::new(0.0, 0.05 * t, 0.0)).norm() < 1e-12, "moved {d:?} in {t} s");
    }
}

/// The shipped 3D Beltrami case (cases/beltrami3d.toml) at `n`³ particles.
fn beltrami(n: usize, end: f64) -> Case {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../cases/beltrami3d.toml")).unwrap();
    Case::from_toml_str(&text, &[format!("particles.spacing={}", 1.0 / n as f64), format!("time.end={end}")]).unwrap()
}

/// The ABC flow's shape (U = 1, L = 1) at x and its Lagrangian acceleration
/// Du/Dt = ∂u/∂t + (u·∇)u = −νk²u + ∇(|u|²/2): what −∇p/ρ + ν∇²u must give at t = 0.
fn abc(x: &Vector<3>, nu: f64) -> (Vector<3>, Vector<3>) {
    let k = 2.0 * std::f64::consts::PI;
    let ((sx, cx), (sy, cy), (sz, cz)) = ((k * x[0]).sin_cos(), (k * x[1]).sin_cos(), (k * x[2]).sin_cos());
    let u = Vector::<3>::new(sz + cy, sx + cz, sy + cx);
    // (u·∇)u, component by component
    let adv = Vector::<3>::new(u[1] * (-k * sy) + u[2] * (k * cz), u[0] * (k * cx) + u[2] * (-k * sz), u[0] * (-k * sx) + u[1] * (k * cy));
    (u, adv - u * (nu * k * k))
}

/// The relative L2 error of the momentum equation's acceleration at t = 0 against the exact
/// Lagrangian one, over every particle of the periodic lattice.
fn beltrami_acceleration_error(w: &mut World<3>, nu: f64) -> f64 {
    w.evaluate();
    let p = w.particles();
    let (mut err, mut norm) = (0.0, 0.0);
    for i in 0..p.len() {
        let (u, acc) = abc(&p.pos[i], nu);
        assert!((p.vel[i] - u).norm() < 1e-12, "the set-up velocity is the exact field");
        err += (w.rates.momentum[i].acc - acc).norm_squared();
        norm += acc.norm_squared();
    }
    (err / norm).sqrt()
}

#[test]
fn the_3d_beltrami_flow_is_balanced_and_decays_at_its_exact_rate() {
    let case = beltrami(16, 0.2);
    let nu = case.physics.nu;
    // t = 0: the operators' −∇p/ρ + ν∇²u give the flow's Lagrangian acceleration (the
    // pressure balancing the advection), converging at second order in Δx (h/Δx fixed)
    let e24 = beltrami_acceleration_error(&mut sphi_core::setup::build::<3>(&beltrami(24, 0.2)).unwrap(), nu);
    let mut w = sphi_core::setup::build::<3>(&case).unwrap();
    let fluid0 = w.particles().count(Kind::Fluid);
    assert_eq!(fluid0, 16 * 16 * 16);
    let e16 = beltrami_acceleration_error(&mut w, nu);
    let order = (e16 / e24).ln() / 1.5f64.ln();
    // then to t = 0.2 s: the projection on the flow decays as exp(−νk²t)
    let mut t = 0.0;
    while t < case.time.end - 1e-12 {
        w.step().unwrap();
        t = w.state.clock.time;
    }
    let p = w.particles();
    let e = (-nu * 4.0 * std::f64::consts::PI.powi(2) * t).exp();
    let (mut uv, mut ee, mut d2) = (0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let (u, _) = abc(&p.pos[i], nu);
        uv += p.vel[i].dot(&u);
        ee += u.norm_squared();
        d2 += (p.vel[i] - u * e).norm_squared();
    }
    let (amp, l2) = (uv / ee / e, (d2 / (ee * e * e)).sqrt());
    eprintln!("Beltrami: acceleration at t = 0 within {:.2}% (16³), {:.2}% (24³): order {order:.2}; 16³ at t = {t:.3} s: amplitude / exact {amp:.5}, velocity L2 {:.2}%", 100.0 * e16, 100.0 * e24, 100.0 * l2);
    assert!(e24 < 0.035, "the t = 0 acceleration is {:.1}% off at 24³", 100.0 * e24);
    assert!(order > 1.5, "the t = 0 acceleration error converges at order {order:.2}");
    assert!((amp - 1.0).abs() < 0.01, "amplitude {amp} of the exact decay");
    assert!(l2 < 0.03, "velocity L2 error {l2}");
    assert_eq!(w.particles().count(Kind::Fluid), fluid0, "fluid lost");
}
#[test]
fn the_beltrami_field_is_3d_only() {
    let e = Case::from_toml_str(include_str!("../../../cases/taylor_green.toml"), &["initial.field=\"beltrami\"".into()]).unwrap_err().to_string();
    assert!(e.contains("`initial.field`") && e.contains("dim = 3"), "{e}");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../cases/beltrami3d.toml")).unwrap();
    let e = Case::from_toml_str(&text, &["domain.periodic=[true, true, false]".into()]).unwrap_err().to_string();
    assert!(e.contains("`initial.field`") && e.contains("periodic"), "{e}");
    let e = Case::from_toml_str(&text, &["initial.field=\"taylor-green\"".into()]).unwrap_err().to_string();
    assert!(e.contains("`initial.field`") && e.contains("2D only"), "{e}");
}
