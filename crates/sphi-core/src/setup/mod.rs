//! Case → initial particles and the run's model (scheme, walls, forcing, time-step rule,
//! guards), each part built from its case tables. All particles sit on one lattice anchored
//! at `domain.min` with spacing Δx, so fluid and boundary particles interleave regularly
//! (with `boundary.layout = "rows"` the boundary particles sit in rows along each wall).
//! [`lattice`] builds the verification lattices of the tests the same way.

pub mod geometry;
pub mod initial;
pub mod lattice;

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
use geometry::Polyline;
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

/// The fluid particles of a layout, or the fields given for the blocks' particles.
fn apply_initial(p: &mut Particles<2>, init: &InitialFields, case: &Case, closure: &Closure, walls: &[(usize, Polyline, f64)]) -> Result<(), CaseError> {
    let dx = case.particles.spacing;
    let n = init.len().unwrap_or(0);
    if init.is_layout() {
        let (xs, ys) = (init.x.as_deref().unwrap_or(&[]), init.y.as_deref().unwrap_or(&[]));
        let d = &case.domain;
        for k in 0..n {
            let x = Vector::<2>::new(xs[k], ys[k]);
            if (0..2).any(|a| x[a] < d.min[a] || x[a] > d.max[a]) {
                return Err(invalid("initial.file", format!("row {k}: particle ({}, {}) is outside the domain", x[0], x[1])));
            }
            if let Some((w, _, _)) = walls.iter().find(|(_, wall, thick)| wall.in_solid(&x, *thick).is_some()) {
                return Err(invalid("initial.file", format!("row {k}: particle ({}, {}) is inside wall[{w}]", x[0], x[1])));
            }
            p.push(x, Vector::<2>::zeros(), case.physics.rho0, 0.0, 0.0, Kind::Fluid, 0);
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
        p.mass[i] = p.rho[i] * dx * dx;
        (p.rho_s[i], p.p_s[i], p.vel_s[i]) = (p.rho[i], p.p[i], p.vel[i]);
    }
    Ok(())
}

/// The model a (validated) case describes, with smoothing length h, the kernel table's
/// w(0) and the walls' motions: every part built from its case table.
pub fn model<const D: usize>(case: &Case, h: f64, w0: f64, motions: Vec<(i32, Prescribed<D>)>) -> Model<D> {
    let scheme = Scheme::<D>::from_case(case, h);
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

/// Build the world a case describes (a case with `initial.file` needs [`build_with`]).
pub fn build(case: &Case) -> Result<World<2>, CaseError> {
    build_with(case, None)
}

/// Build the world a case describes, with the user-defined initial fields or particle
/// layout its `initial.file` holds (read by the caller; see [`initial`]).
pub fn build_with(case: &Case, init: Option<&InitialFields>) -> Result<World<2>, CaseError> {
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
        (None, n) => lattice::smoothing_length(n.unwrap_or(DEFAULT_NEIGHBOURS), dx),
    };
    let kernel = spec.build().map_err(|e| invalid("sph.kernel", e.to_string()))?;
    let maxn = max_order(kernel.as_ref());
    if s.order > maxn {
        return Err(invalid("sph.order", format!("{} is too high for kernel {}: at most {maxn}", s.order, kernel.name())));
    }
    let w = ConvolutionFilter::new(kernel, 2).map_err(|e| invalid("sph.kernel", e.to_string()))?;
    let phi = DeconvolutionFilter::new(w, s.order, s.deconvolution).map_err(|e| invalid("sph.order", e.to_string()))?;
    let mut table = KernelTable::new(&phi);
    if s.lattice_correction {
        // docs/THEORY.md, "The hydrostatic tank", item 4
        let (bw, bphi) = table.lattice_beta(h / dx);
        table.renormalise(bw, bphi);
    }
    let support = table.support() * h;
    let ph = &case.physics;
    let closure = Closure::of(case);
    let mb = ph.rho0 * dx * dx;
    let lo = Vector::<2>::new(case.domain.min[0], case.domain.min[1]);
    let lattice = |i: i64, j: i64| lo + Vector::<2>::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
    let (case_walls, case_fluid) = case.walls_and_fluid();
    let walls: Vec<(usize, Polyline, f64)> = case_walls
        .iter()
        .enumerate()
        .map(|(k, wl)| {
            let layers = wl.layers.unwrap_or_else(|| (support / dx).ceil() as usize);
            (k, Polyline::of(&wl.points, wl.solid), layers as f64 * dx)
        })
        .collect();
    // count before allocating: a mistyped spacing must be an error, not an out-of-memory abort
    let fluid_estimate: f64 = case_fluid.iter().map(|f| ((f.max[0] - f.min[0]) / dx + 1.0) * ((f.max[1] - f.min[1]) / dx + 1.0)).sum();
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
    let mut p = Particles::<2>::default();
    let g = ph.gravity[1].abs();
    for (b, f) in case_fluid.iter().enumerate() {
        let i0 = ((f.min[0] - lo[0]) / dx - 0.5).ceil() as i64;
        let i1 = ((f.max[0] - lo[0]) / dx - 0.5).ceil() as i64;
        let j0 = ((f.min[1] - lo[1]) / dx - 0.5).ceil() as i64;
        let j1 = ((f.max[1] - lo[1]) / dx - 0.5).ceil() as i64;
        for j in j0..j1 {
            for i in i0..i1 {
                let x = lattice(i, j);
                if f.trim && walls.iter().any(|(_, wall, _)| wall.on_solid_side(&x) || (rows_gap > 0.0 && wall.nearest(&x).0 < rows_gap)) {
                    continue;
                }
                for (k, wall, thick) in &walls {
                    if wall.in_solid(&x, *thick).is_some() {
                        return Err(invalid(
                            &format!("fluid[{b}]"),
                            format!("overlaps wall[{k}] at ({:.4}, {:.4}): fluid must lie on the wall's open side", x[0], x[1]),
                        ));
                    }
                }
                let (pr, rho) = match f.initial_pressure {
                    InitialPressure::Zero => (0.0, ph.rho0),
                    InitialPressure::Hydrostatic => {
                        let pr = ph.rho0 * g * (f.max[1] - x[1]);
                        (pr, closure.density_of(pr))
                    }
                };
                p.push(x, Vector::<2>::new(f.velocity[0], f.velocity[1]), rho, pr, rho * dx * dx, Kind::Fluid, f.flag);
            }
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
    let outside_seam = |x: &Vector<2>| (0..2).any(|a| case.domain.periodic[a] && (x[a] < case.domain.min[a] || x[a] >= case.domain.max[a]));
    let wall_kind = |k: usize| if case_walls[k].motion.is_some() { (Kind::MovingBoundary, k as i32 + 1) } else { (Kind::FixedBoundary, 0) };
    // boundary.layout = "rows": the rows parallel to each wall first, then the lattice below
    // fills what they leave (corners, the walls' ends) with points at least 0.75 Δx from
    // every row particle; rows of two walls (or of one wall round a corner) that overlap
    // keep the first particle of any two closer than Δx/2
    let rows = case.boundary.layout == BoundaryLayout::Rows;
    let cell = |x: &Vector<2>| (((x[0] - lo[0]) / dx).floor() as i64, ((x[1] - lo[1]) / dx).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<Vector<2>>> = HashMap::new();
    let near = |grid: &HashMap<(i64, i64), Vec<Vector<2>>>, x: &Vector<2>, r: f64| {
        let (ci, cj) = cell(x);
        (ci - 1..=ci + 1).any(|i| (cj - 1..=cj + 1).any(|j| grid.get(&(i, j)).is_some_and(|v| v.iter().any(|y| (y - x).norm() < r))))
    };
    if rows {
        for (k, wall, thick) in &walls {
            let layers = (thick / dx).round() as usize;
            for (x, n, ds) in wall.rows(layers, dx) {
                if outside_seam(&x) || near(&grid, &x, 0.5 * dx) {
                    continue;
                }
                grid.entry(cell(&x)).or_default().push(x);
                let (kind, flag) = wall_kind(*k);
                p.push(x, Vector::<2>::zeros(), ph.rho0, 0.0, mb * ds / dx, kind, flag);
                let last = p.len() - 1;
                p.normal[last] = n;
            }
        }
    }
    // boundary particles: lattice points on a wall's solid side within its thickness
    let mut taken: HashSet<(i64, i64)> = HashSet::new();
    for (k, wall, thick) in &walls {
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for q in &wall.pts {
            xmin = xmin.min(q[0]);
            xmax = xmax.max(q[0]);
            ymin = ymin.min(q[1]);
            ymax = ymax.max(q[1]);
        }
        // the lattice box in f64 first: far-away points (1e308) must be an error, not an
        // integer overflow
        let (fi0, fi1) = (((xmin - thick - lo[0]) / dx).floor() - 1.0, ((xmax + thick - lo[0]) / dx).ceil() + 1.0);
        let (fj0, fj1) = (((ymin - thick - lo[1]) / dx).floor() - 1.0, ((ymax + thick - lo[1]) / dx).ceil() + 1.0);
        let cells = (fi1 - fi0 + 1.0) * (fj1 - fj0 + 1.0);
        if !(cells <= MAX_PARTICLES as f64) {
            return Err(invalid(&format!("wall[{k}].points"), "the wall's extent is too large for the spacing".into()));
        }
        let (i0, i1, j0, j1) = (fi0 as i64, fi1 as i64, fj0 as i64, fj1 as i64);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let x = lattice(i, j);
                // on a periodic axis the lattice inside the box is all there is: a wall drawn
                // across the box would otherwise add columns beyond the seam
                if outside_seam(&x) {
                    continue;
                }
                if let Some(n) = wall.in_solid(&x, *thick) {
                    if rows && near(&grid, &x, 0.75 * dx) {
                        continue;
                    }
                    if taken.insert((i, j)) {
                        // a moving wall's particles carry its index + 1 as flag: the key of its motion
                        let (kind, flag) = wall_kind(*k);
                        p.push(x, Vector::<2>::zeros(), ph.rho0, 0.0, mb, kind, flag);
                        let last = p.len() - 1;
                        p.normal[last] = n;
                    }
                }
            }
        }
    }
    let d = &case.domain;
    let periodic = Periodicity {
        lo,
        period: [
            if d.periodic[0] { Some(d.max[0] - d.min[0]) } else { None },
            if d.periodic[1] { Some(d.max[1] - d.min[1]) } else { None },
        ],
    };
    let model = model(case, h, table.eval(0.0).w, motions(case, &case_walls));
    let mut world = World::new(p, model, table, periodic, s.neighbour_search.build());
    world.reorder_every = case.particles.reorder_every;
    world.neighbour_skin = s.neighbour_skin;
    Ok(world)
}

/// The prescribed motion of each moving wall, keyed by its particles' flag.
fn motions(case: &Case, walls: &[crate::case::Wall]) -> Vec<(i32, Prescribed<2>)> {
    walls
        .iter()
        .enumerate()
        .filter_map(|(k, w)| {
            let m = w.motion.as_ref()?;
            let pm = match m.kind {
                MotionKind::Table => Prescribed::Table { t: m.t.clone(), x: m.x.iter().map(|x| Vector::<2>::new(x[0], x[1])).collect() },
                MotionKind::Piston => {
                    // each piston designed from its own keys (the first is what summary.json reports)
                    let (d, paddle) = case.piston(m)?;
                    let dir = Vector::<2>::new(m.direction[0], m.direction[1]).normalize();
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
