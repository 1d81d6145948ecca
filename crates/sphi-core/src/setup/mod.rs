//! Case → initial particles and the run's model (scheme, walls, forcing, time-step rule,
//! guards), each part built from its case tables. All particles sit on one lattice anchored
//! at `domain.min` with spacing Δx, so fluid and boundary particles interleave regularly
//! (with `boundary.layout = "rows"` the boundary particles sit in rows along each wall).
//! [`lattice`] builds the verification lattices of the tests the same way.

pub mod geometry;
pub mod initial;
pub mod lattice;
pub mod mesh;

use crate::boundary::{Prescribed, WallModel};
use crate::case::{BoundaryLayout, Case, CaseError, InitialPressure, MotionKind, PistonProfile};
use crate::filters::filter::{ConvolutionFilter, DeconvolutionFilter};
use crate::filters::kernel::{max_order, KernelSpec};
use crate::filters::kernel_table::KernelTable;
use crate::neighbours::Periodicity;
use crate::particles::{Kind, Particles, Vector};
use crate::scheme::{vector, Closure, Forcing, Scheme};
use crate::time::{GuardRules, StepRule};
use crate::world::{Model, World};
use geometry::Shape;
use initial::InitialFields;
use std::collections::{HashMap, HashSet};

/// Default mean neighbour count when neither `sph.neighbours` nor `sph.h` is given:
/// h = 1.41 Δx, as DualSPHysics' default (coefh = 1 in 2D).
pub const DEFAULT_NEIGHBOURS: f64 = 25.0;

/// Most particles a case may ask for (about 10 GB of state).
pub const MAX_PARTICLES: usize = 20_000_000;

fn invalid(key: &str, msg: String) -> CaseError {
    CaseError::Invalid { key: key.to_string(), msg }
}

/// The mass ρ Δx^D of a lattice cell ((ρ Δx) Δx in 2D, as the 2D set-up always formed it).
pub(crate) fn cell_mass<const D: usize>(rho: f64, dx: f64) -> f64 {
    (0..D).fold(rho, |m, _| m * dx)
}

/// A D-vector with the given first two components (the rest zero): the 2D fields' values.
pub(crate) fn planar<const D: usize>(a: f64, b: f64) -> Vector<D> {
    Vector::<D>::from_fn(|k, _| match k {
        0 => a,
        1 => b,
        _ => 0.0,
    })
}

/// Walls as (index, shape, thickness).
type Walls<const D: usize> = [(usize, Shape<D>, f64)];

/// The fluid particles of a layout, or the fields given for the blocks' particles (2D: the
/// case refuses `initial.file` in 3D).
fn apply_initial<const D: usize>(p: &mut Particles<D>, init: &InitialFields, case: &Case, closure: &Closure, walls: &Walls<D>) -> Result<(), CaseError> {
    let dx = case.particles.spacing;
    let n = init.len().unwrap_or(0);
    if init.is_layout() {
        let (xs, ys) = (init.x.as_deref().unwrap_or(&[]), init.y.as_deref().unwrap_or(&[]));
        let d = &case.domain;
        for k in 0..n {
            let x = planar::<D>(xs[k], ys[k]);
            if (0..D).any(|a| x[a] < d.min[a] || x[a] > d.max[a]) {
                return Err(invalid("initial.file", format!("row {k}: particle ({}, {}) is outside the domain", x[0], x[1])));
            }
            if let Some((w, _, _)) = walls.iter().find(|(_, wall, thick)| wall.in_solid(&x, *thick).is_some()) {
                return Err(invalid("initial.file", format!("row {k}: particle ({}, {}) is inside wall[{w}]", x[0], x[1])));
            }
            p.push(x, Vector::<D>::zeros(), case.physics.rho0, 0.0, 0.0, Kind::Fluid, 0);
        }
    } else if n != p.len() {
        return Err(invalid("initial.file", format!("{n} rows, but the [[fluid]] blocks make {} fluid particles", p.len())));
    }
    let first = p.len() - n;
    let get = |c: &Option<Vec<f64>>, k: usize| c.as_ref().map(|c| c[k]);
    for k in 0..n {
        let i = first + k;
        if let Some(u) = get(&init.u, k) {
            p.vel[i][0] = u;
        }
        if let Some(v) = get(&init.v, k) {
            p.vel[i][1] = v;
        }
        match (get(&init.p, k), get(&init.rho, k)) {
            (Some(pr), Some(rho)) => (p.p[i], p.rho[i]) = (pr, rho),
            (Some(pr), None) => (p.p[i], p.rho[i]) = (pr, closure.density_of(pr)),
            (None, Some(rho)) => (p.p[i], p.rho[i]) = (closure.eos(rho), rho),
            (None, None) => {}
        }
        if let Some(f) = &init.flag {
            p.flag[i] = f[k];
        }
        p.mass[i] = cell_mass::<D>(p.rho[i], dx);
        (p.rho_s[i], p.p_s[i], p.vel_s[i]) = (p.rho[i], p.p[i], p.vel[i]);
    }
    Ok(())
}

/// Every index of the box lo..hi (exclusive), axis 0 fastest (the 2D set-up's row order:
/// the particle order, and so the bits of a run, follow it).
fn index_box<const D: usize>(lo: [i64; D], hi: [i64; D]) -> impl Iterator<Item = [i64; D]> {
    let counts: [u64; D] = std::array::from_fn(|a| (hi[a] - lo[a]).max(0) as u64);
    let total: u64 = counts.iter().product();
    (0..total).map(move |mut k| {
        std::array::from_fn(|a| {
            let i = lo[a] + (k % counts[a]) as i64;
            k /= counts[a];
            i
        })
    })
}

/// The model a (validated) case describes, with smoothing length h, the kernel table and
/// the walls' motions: every part built from its case table.
pub fn model<const D: usize>(case: &Case, h: f64, table: &KernelTable, motions: Vec<(i32, Prescribed<D>)>) -> Model<D> {
    let scheme = Scheme::<D>::from_case(case, h, table);
    let w0 = table.eval(0.0).w;
    let d = &case.domain;
    let (g, ph) = (&case.guards, &case.physics);
    let guards = GuardRules {
        lo: vector(&d.min),
        hi: vector(&d.max),
        escaped: g.escaped,
        min_neighbours: g.min_neighbours,
        too_few_neighbours: g.too_few_neighbours,
        density: g.density_range.map(|r| r * ph.rho0),
        density_out: g.density_out,
        max_removed: g.max_removed,
    };
    let forcing = Forcing {
        gravity: vector(&ph.gravity),
        body_force: vector(&ph.body_force),
        body_force_table: ph.body_force_table.iter().map(|r| (r[0], vector(&r[1..]))).collect(),
    };
    let wall = WallModel::from_case(case, scheme.closure, w0, motions);
    Model { scheme, wall, forcing, step_rule: StepRule::from_case(&case.time), guards }
}

/// Build the world a case describes (a case with `initial.file` needs [`build_with`]); D
/// must be the case's `dim`.
pub fn build<const D: usize>(case: &Case) -> Result<World<D>, CaseError> {
    build_with(case, None)
}

/// Build the world a case describes, with the user-defined initial fields or particle
/// layout its `initial.file` holds (read by the caller; see [`initial`]). D must be the
/// case's `dim` (the callers dispatch on it).
pub fn build_with<const D: usize>(case: &Case, init: Option<&InitialFields>) -> Result<World<D>, CaseError> {
    build_from(case, init, &[])
}

/// The triangles of each STL wall, by wall index, as read by the caller (in the file's
/// units: the case's `scale` and `offset` are applied here).
pub type WallMeshes = [(usize, Vec<[[f64; 3]; 3]>)];

/// A lattice point's displacement by up to `amp` along each axis, a function of its index
/// alone (the same for every thread count and every run).
fn jitter<const D: usize>(i: [i64; D], amp: f64) -> Vector<D> {
    if amp == 0.0 {
        return Vector::<D>::zeros();
    }
    let seed = i.iter().fold(0x2545F4914F6CDD1Du64, |s, &k| (s ^ k as u64).wrapping_mul(0x100000001B3).rotate_left(17));
    let mut r = lattice::SplitMix(seed);
    Vector::<D>::from_fn(|_, _| amp * r.next_f64())
}

/// [`build_with`] with the STL walls' surfaces (`meshes`, read by the caller).
pub fn build_from<const D: usize>(case: &Case, init: Option<&InitialFields>, meshes: &WallMeshes) -> Result<World<D>, CaseError> {
    if case.dim != D {
        return Err(invalid("dim", format!("the case is {}D, the world asked for {D}D", case.dim)));
    }
    match (&case.initial.file, init) {
        (Some(f), None) => return Err(invalid("initial.file", format!("{f} has not been read (sphi and the Python module read it)"))),
        (_, Some(i)) if i.is_layout() && !case.fluid.is_empty() => {
            return Err(invalid("initial.file", "it gives a particle layout (columns x, y): remove the [[fluid]] blocks".into()));
        }
        _ => {}
    }
    let dx = case.particles.spacing;
    let s = &case.sph;
    let spec = KernelSpec::from_name(&s.kernel, s.p, s.cutoff).map_err(|e| invalid("sph.kernel", e.to_string()))?;
    let h = match (s.h, s.neighbours) {
        (Some(h), _) => h,
        (None, n) => lattice::smoothing_length_in(D, n.unwrap_or(DEFAULT_NEIGHBOURS), dx),
    };
    let kernel = spec.build().map_err(|e| invalid("sph.kernel", e.to_string()))?;
    let maxn = max_order(kernel.as_ref());
    if s.order > maxn {
        return Err(invalid("sph.order", format!("{} is too high for kernel {}: at most {maxn}", s.order, kernel.name())));
    }
    let w = ConvolutionFilter::new(kernel, D).map_err(|e| invalid("sph.kernel", e.to_string()))?;
    let phi = DeconvolutionFilter::new(w, s.order, s.deconvolution).map_err(|e| invalid("sph.order", e.to_string()))?;
    let mut table = KernelTable::new(&phi);
    if s.lattice_correction {
        // docs/THEORY.md, "The hydrostatic tank", item 4
        let (bw, bphi) = table.lattice_beta_in::<D>(h / dx);
        table.renormalise(bw, bphi);
    }
    let support = table.support() * h;
    let ph = &case.physics;
    let closure = Closure::of(case);
    let mb = cell_mass::<D>(ph.rho0, dx);
    let lo: Vector<D> = vector(&case.domain.min);
    let lattice = |i: [i64; D]| lo + Vector::<D>::from_fn(|a, _| (i[a] as f64 + 0.5) * dx);
    let (case_walls, case_fluid) = case.walls_and_fluid();
    let mut walls: Vec<(usize, Shape<D>, f64)> = Vec::with_capacity(case_walls.len());
    for (k, wl) in case_walls.iter().enumerate() {
        let layers = wl.layers.unwrap_or_else(|| (support / dx).ceil() as usize);
        let surface = match &wl.stl {
            Some(m) => {
                let key = format!("wall[{k}].stl.file");
                let tris = meshes.iter().find(|(w, _)| *w == k).map(|(_, t)| t).ok_or_else(|| invalid(&key, format!("{} has not been read (sphi and the Python module read it)", m.file)))?;
                Some(mesh::TriMesh::new(&m.place(tris), &key)?)
            }
            None => None,
        };
        walls.push((k, Shape::of(wl, surface, &case.domain), layers as f64 * dx));
    }
    // count before allocating: a mistyped spacing must be an error, not an out-of-memory abort
    let fluid_estimate: f64 = case_fluid.iter().map(|f| (0..D).map(|a| (f.max[a] - f.min[a]) / dx + 1.0).product::<f64>()).sum();
    if !(fluid_estimate <= MAX_PARTICLES as f64) {
        return Err(invalid(
            "particles.spacing",
            format!("{dx} m makes about {fluid_estimate:.3e} fluid particles (limit {MAX_PARTICLES})"),
        ));
    }
    // with boundary particles in rows at Δx/2 behind a wall, a fluid lattice point just in
    // front of a sloping wall can be 0.5 Δx from the first row (on the lattice never less
    // than Δx): those within Δx/4 of the wall are left out, which takes the start-up jolt
    // on the shipped beach from 0.50 to 0.17 m/s (docs/THEORY.md, "Chapter 6 — walls")
    let rows_gap = if case.boundary.layout == BoundaryLayout::Rows { 0.25 * dx } else { 0.0 };
    let mut p = Particles::<D>::default();
    // the vertical is the last axis (y in 2D, z in 3D)
    let up = D - 1;
    let g = ph.gravity[up].abs();
    let index = |x: f64, a: usize| ((x - lo[a]) / dx - 0.5).ceil() as i64;
    for (b, f) in case_fluid.iter().enumerate() {
        let i0: [i64; D] = std::array::from_fn(|a| index(f.min[a], a));
        let i1: [i64; D] = std::array::from_fn(|a| index(f.max[a], a));
        for i in index_box(i0, i1) {
            let x = lattice(i) + jitter(i, case.particles.jitter * dx);
            if f.trim && walls.iter().any(|(_, wall, _)| wall.on_solid_side(&x) || (rows_gap > 0.0 && wall.distance(&x) < rows_gap)) {
                continue;
            }
            for (k, wall, thick) in &walls {
                if wall.in_solid(&x, *thick).is_some() {
                    let at: Vec<String> = (0..D).map(|a| format!("{:.4}", x[a])).collect();
                    return Err(invalid(
                        &format!("fluid[{b}]"),
                        format!("overlaps wall[{k}] at ({}): fluid must lie on the wall's open side", at.join(", ")),
                    ));
                }
            }
            let (pr, rho) = match f.initial_pressure {
                InitialPressure::Zero => (0.0, ph.rho0),
                InitialPressure::Hydrostatic => {
                    let pr = ph.rho0 * g * (f.max[up] - x[up]);
                    (pr, closure.density_of(pr))
                }
            };
            p.push(x, vector(&f.velocity), rho, pr, cell_mass::<D>(rho, dx), Kind::Fluid, f.flag);
        }
    }
    if let Some(init) = init {
        apply_initial(&mut p, init, case, &closure, &walls)?;
    }
    if let Some(field) = case.initial.field {
        initial::apply_field(&mut p, field, case, &closure)?;
    }
    if p.is_empty() {
        return Err(invalid("fluid", "the fluid blocks contain no particle at this spacing".into()));
    }
    let outside_seam = |x: &Vector<D>| (0..D).any(|a| case.domain.periodic[a] && (x[a] < case.domain.min[a] || x[a] >= case.domain.max[a]));
    let wall_kind = |k: usize| if case_walls[k].motion.is_some() { (Kind::MovingBoundary, k as i32 + 1) } else { (Kind::FixedBoundary, 0) };
    // boundary.layout = "rows" (2D polylines): the rows parallel to each wall first, then
    // the lattice below fills what they leave (corners, the walls' ends) with points at
    // least 0.75 Δx from every row particle; rows of two walls (or of one wall round a
    // corner) that overlap keep the first particle of any two closer than Δx/2
    let rows = case.boundary.layout == BoundaryLayout::Rows;
    let cell = |x: &Vector<D>| -> [i64; D] { std::array::from_fn(|a| ((x[a] - lo[a]) / dx).floor() as i64) };
    let mut grid: HashMap<[i64; D], Vec<Vector<D>>> = HashMap::new();
    let near = |grid: &HashMap<[i64; D], Vec<Vector<D>>>, x: &Vector<D>, r: f64| {
        let c = cell(x);
        index_box(std::array::from_fn(|a| c[a] - 1), std::array::from_fn(|a| c[a] + 2))
            .any(|n| grid.get(&n).is_some_and(|v| v.iter().any(|y| (y - x).norm() < r)))
    };
    if rows {
        for (k, wall, thick) in &walls {
            let Shape::Polyline(line) = wall else { continue };
            let layers = (thick / dx).round() as usize;
            for (x, n, ds) in line.rows(layers, dx) {
                let (x, n) = (planar::<D>(x[0], x[1]), planar::<D>(n[0], n[1]));
                if outside_seam(&x) || near(&grid, &x, 0.5 * dx) {
                    continue;
                }
                grid.entry(cell(&x)).or_default().push(x);
                let (kind, flag) = wall_kind(*k);
                p.push(x, Vector::<D>::zeros(), ph.rho0, 0.0, mb * ds / dx, kind, flag);
                let last = p.len() - 1;
                p.normal[last] = n;
            }
        }
    }
    // boundary particles: lattice points on a wall's solid side within its thickness
    let mut taken: HashSet<[i64; D]> = HashSet::new();
    for (k, wall, thick) in &walls {
        let (wlo, whi) = wall.bounds();
        // the lattice box in f64 first: far-away points (1e308) must be an error, not an
        // integer overflow
        let f0: [f64; D] = std::array::from_fn(|a| ((wlo[a] - thick - lo[a]) / dx).floor() - 1.0);
        let f1: [f64; D] = std::array::from_fn(|a| ((whi[a] + thick - lo[a]) / dx).ceil() + 1.0);
        let cells: f64 = (0..D).map(|a| f1[a] - f0[a] + 1.0).product();
        if !(cells <= MAX_PARTICLES as f64) {
            let key = if case_walls[*k].shape_box.is_some() {
                "box"
            } else if case_walls[*k].stl.is_some() {
                "stl"
            } else if case_walls[*k].plane.is_some() {
                "plane"
            } else {
                "points"
            };
            return Err(invalid(&format!("wall[{k}].{key}"), "the wall's extent is too large for the spacing".into()));
        }
        let (i0, i1): ([i64; D], [i64; D]) = (std::array::from_fn(|a| f0[a] as i64), std::array::from_fn(|a| f1[a] as i64 + 1));
        let before = p.len();
        for i in index_box(i0, i1) {
            let x = lattice(i);
            // on a periodic axis the lattice inside the box is all there is: a wall drawn
            // across the box would otherwise add columns beyond the seam
            if outside_seam(&x) {
                continue;
            }
            if let Some(n) = wall.in_solid(&x, *thick) {
                if rows && near(&grid, &x, 0.75 * dx) {
                    continue;
                }
                if taken.insert(i) {
                    // a moving wall's particles carry its index + 1 as flag: the key of its motion
                    let (kind, flag) = wall_kind(*k);
                    p.push(x, Vector::<D>::zeros(), ph.rho0, 0.0, mb, kind, flag);
                    let last = p.len() - 1;
                    p.normal[last] = n;
                }
            }
        }
        // a plane's solid is clipped to the domain box: one drawn at or beyond the box's
        // face has none there
        if case_walls[*k].plane.is_some() && p.len() == before {
            return Err(invalid(&format!("wall[{k}].plane"), "lays no boundary particles: its solid (behind the plane, within its thickness) must lie inside the domain box; extend `domain` past the wall".into()));
        }
    }
    let d = &case.domain;
    let periodic = Periodicity { lo, period: std::array::from_fn(|a| if d.periodic[a] { Some(d.max[a] - d.min[a]) } else { None }) };
    let model = model(case, h, &table, motions(case, &case_walls));
    let mut world = World::new(p, model, table, periodic, s.neighbour_search.build());
    world.reorder_every = case.particles.reorder_every;
    world.neighbour_skin = s.neighbour_skin;
    Ok(world)
}

/// The prescribed motion of each moving wall, keyed by its particles' flag.
fn motions<const D: usize>(case: &Case, walls: &[crate::case::Wall]) -> Vec<(i32, Prescribed<D>)> {
    walls
        .iter()
        .enumerate()
        .filter_map(|(k, w)| {
            let m = w.motion.as_ref()?;
            let pm = match m.kind {
                MotionKind::Table => Prescribed::Table { t: m.t.clone(), x: m.x.iter().map(|x| vector(x)).collect() },
                MotionKind::Piston => {
                    // each piston designed from its own keys (the first is what summary.json reports)
                    let (d, paddle) = case.piston(m)?;
                    let dir: Vector<D> = vector::<D>(&m.direction).normalize();
                    let omega = 2.0 * std::f64::consts::PI / d.period;
                    match (m.profile, paddle) {
                        (_, Some(paddle)) => Prescribed::Stream { paddle, dir },
                        (PistonProfile::Sine, None) => Prescribed::Sine { stroke: d.stroke, omega, dir },
                        (_, None) => Prescribed::Cosine { stroke: d.stroke, omega, dir },
                    }
                }
            };
            Some((k as i32 + 1, pm))
        })
        .collect()
}
