//! Case → initial particles and parameters. All particles sit on one lattice anchored at
//! `domain.min` with spacing Δx, so fluid and boundary particles interleave regularly
//! (with `boundary.layout = "rows"` the boundary particles sit in rows along each wall).

use crate::case::{BoundaryLayout, Case, CaseError, InitialPressure, MotionKind, PistonProfile, Side};
use crate::motion::Prescribed;
use crate::filter::{ConvolutionFilter, DeconvolutionFilter};
use crate::initial::InitialFields;
use crate::kernel::{max_order, KernelSpec};
use crate::kernel_table::KernelTable;
use crate::neighbours::Periodicity;
use crate::params::{Guards, Params, TimeStep, WallParams};
use crate::particles::{Kind, Particles, Vector};
use crate::world::World;
use std::collections::{HashMap, HashSet};

/// Default mean neighbour count when neither `sph.neighbours` nor `sph.h` is given:
/// h = 1.41 Δx, as DualSPHysics' default (coefh = 1 in 2D).
pub const DEFAULT_NEIGHBOURS: f64 = 25.0;

/// Most particles a case may ask for (about 10 GB of state).
pub const MAX_PARTICLES: usize = 20_000_000;

fn invalid(key: &str, msg: String) -> CaseError {
    CaseError::Invalid { key: key.to_string(), msg }
}

/// Signed geometry of a wall polyline: distance to the polyline and whether a point is on
/// its solid side (pseudo-normals at vertices).
struct Polyline {
    pts: Vec<Vector<2>>,
    /// +1 if the solid is on the right of the direction of travel
    side: f64,
}

impl Polyline {
    /// (distance, outward-into-solid unit normal at the nearest point, point − nearest).
    fn nearest(&self, x: &Vector<2>) -> (f64, Vector<2>, Vector<2>) {
        let mut best = (f64::INFINITY, Vector::<2>::zeros(), Vector::<2>::zeros());
        let n = self.pts.len();
        for s in 0..n - 1 {
            let (a, b) = (self.pts[s], self.pts[s + 1]);
            let ab = b - a;
            let t = ((x - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            let c = a + ab * t;
            let d = (x - c).norm();
            if d < best.0 - 1e-12 {
                // normal of the segment pointing into the solid: right of travel = (dy, −dx)
                let seg_n = Vector::<2>::new(ab[1], -ab[0]).normalize() * self.side;
                let normal = if t <= 0.0 || t >= 1.0 {
                    // at a vertex: average the adjacent segments' normals
                    let v = if t <= 0.0 { s } else { s + 1 };
                    let mut m = Vector::<2>::zeros();
                    for q in [v.wrapping_sub(1), v] {
                        if q < n - 1 {
                            let e = self.pts[q + 1] - self.pts[q];
                            m += Vector::<2>::new(e[1], -e[0]).normalize() * self.side;
                        }
                    }
                    m.normalize()
                } else {
                    seg_n
                };
                best = (d, normal, x - c);
            }
        }
        best
    }

    /// Points in rows parallel to the wall (`boundary.layout = "rows"`): `layers` rows at
    /// (l + ½) Δx behind the polyline along its normal, at arc-length positions (k + ½) ds
    /// along each straight piece, ds = length / round(length/Δx) ≈ Δx; each with its
    /// segment's normal (into the solid) and ds. (A staircase of lattice points under a
    /// slope makes the wall force depend on where along the wall a particle is: docs/THEORY.md,
    /// "Chapter 6 — walls".)
    fn rows(&self, layers: usize, dx: f64) -> Vec<(Vector<2>, Vector<2>, f64)> {
        let segs: Vec<(Vector<2>, Vector<2>, f64)> = self
            .pts
            .windows(2)
            .filter_map(|w| {
                let ab = w[1] - w[0];
                let len = ab.norm();
                (len > 0.0).then(|| (w[0], ab / len, len))
            })
            .collect();
        // straight pieces: split where the wall turns by more than 2° (a flat bed then keeps
        // the lattice's positions, a smooth bump's short segments stay one piece), a piece
        // shorter than 2 Δx joining the next
        let mut pieces: Vec<std::ops::Range<usize>> = Vec::new();
        let mut first = 0;
        for s in 1..=segs.len() {
            let turn = s < segs.len() && segs[s - 1].1.dot(&segs[s].1) < 2f64.to_radians().cos();
            let len: f64 = segs[first..s].iter().map(|g| g.2).sum();
            if s == segs.len() || (turn && len >= 2.0 * dx) {
                pieces.push(first..s);
                first = s;
            }
        }
        let mut out = Vec::new();
        for piece in pieces {
            let segs = &segs[piece];
            let total: f64 = segs.iter().map(|s| s.2).sum();
            let m = (total / dx).round().max(1.0) as usize;
            let ds = total / m as f64;
            let (mut seg, mut start) = (0, 0.0);
            for k in 0..m {
                let sk = (k as f64 + 0.5) * ds;
                while seg + 1 < segs.len() && sk > start + segs[seg].2 {
                    start += segs[seg].2;
                    seg += 1;
                }
                let (a, t, _) = segs[seg];
                let n = Vector::<2>::new(t[1], -t[0]) * self.side;
                let c = a + t * (sk - start);
                for l in 0..layers {
                    out.push((c + n * ((l as f64 + 0.5) * dx), n, ds));
                }
            }
        }
        out
    }

    /// Is x on the solid side, at any distance?
    fn on_solid_side(&self, x: &Vector<2>) -> bool {
        let (_, n, rel) = self.nearest(x);
        rel.dot(&n) > 1e-12
    }

    /// Is x on the solid side within `thickness`?
    fn in_solid(&self, x: &Vector<2>, thickness: f64) -> Option<Vector<2>> {
        let (d, n, rel) = self.nearest(x);
        if d <= thickness && rel.dot(&n) > 1e-12 {
            Some(n)
        } else {
            None
        }
    }
}

/// The fluid particles of a layout, or the fields given for the blocks' particles.
fn apply_initial(p: &mut Particles<2>, init: &InitialFields, case: &Case, params: &Params<2>, walls: &[(usize, Polyline, f64)]) -> Result<(), CaseError> {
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
            (Some(pr), None) => (p.p[i], p.rho[i]) = (pr, params.density_of(pr)),
            (None, Some(rho)) => (p.p[i], p.rho[i]) = (params.eos(rho), rho),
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

/// Build the world a case describes (a case with `initial.file` needs [`build_with`]).
pub fn build(case: &Case) -> Result<World<2>, CaseError> {
    build_with(case, None)
}

/// Build the world a case describes, with the user-defined initial fields or particle
/// layout its `initial.file` holds (read by the caller; see [`crate::initial`]).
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
        (None, n) => crate::lattice::smoothing_length(n.unwrap_or(DEFAULT_NEIGHBOURS), dx),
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
    let c = case.sound_speed();
    let ph = &case.physics;
    let r0 = case.boundary_r0();
    let mb = ph.rho0 * dx * dx;
    let params = Params::<2> {
        dx,
        h,
        rho0: ph.rho0,
        c,
        k0: ph.rho0 * c * c,
        gamma_k: ph.gamma,
        heat_ratio: ph.heat_capacity_ratio,
        alpha: ph.alpha,
        nu: ph.nu,
        gravity: Vector::<2>::new(ph.gravity[0], ph.gravity[1]),
        pressure: case.pressure.model,
        pressure_diffusion: case.pressure.diffusion,
        clamp_tension: case.pressure.clamp_tension,
        density_diffusion: case.pressure.delta,
        hydrostatic_diffusion: case.pressure.hydrostatic_diffusion,
        artificial_viscosity: case.viscosity.artificial,
        smagorinsky: case.viscosity.smagorinsky,
        artificial_all_pairs: case.viscosity.artificial_all_pairs,
        artificial_walls: case.viscosity.artificial_walls,
        motion: s.motion,
        fit: s.fit,
        divergence: s.divergence,
        surface_fallback: s.surface_fallback,
        fallback_pair: s.surface_fallback_pair,
        shifting: s.shifting,
        shifting_surface: s.shifting_surface,
        wall: WallParams {
            force: case.boundary.force,
            ks: case.boundary.ks,
            // (6.14): k^d = m_B ν / Δr_B², Δr_B the range r0 of the boundary force
            kd: case.boundary.kd.unwrap_or(mb * ph.nu / (r0 * r0)),
            r0,
            spacing: dx,
            strength: case.boundary.strength,
            pressure: case.boundary.pressure,
            dry_above_surface: case.boundary.dry_above_surface,
        },
        dt: TimeStep {
            fixed: case.time.dt,
            cfl: case.time.cfl,
            viscous: case.time.viscous,
            thermal: case.time.thermal,
            force: case.time.force,
            min: case.time.min_dt,
        },
        guards: Guards {
            lo: Vector::<2>::new(case.domain.min[0], case.domain.min[1]),
            hi: Vector::<2>::new(case.domain.max[0], case.domain.max[1]),
            escaped: case.guards.escaped,
            min_neighbours: case.guards.min_neighbours,
            too_few_neighbours: case.guards.too_few_neighbours,
            density: case.guards.density_range.map(|r| r * ph.rho0),
            density_out: case.guards.density_out,
            max_removed: case.guards.max_removed,
        },
        body_force: Vector::<2>::new(ph.body_force[0], ph.body_force[1]),
        body_force_table: ph.body_force_table.iter().map(|r| (r[0], Vector::<2>::new(r[1], r[2]))).collect(),
    };
    let lo = Vector::<2>::new(case.domain.min[0], case.domain.min[1]);
    let lattice = |i: i64, j: i64| lo + Vector::<2>::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
    let (case_walls, case_fluid) = case.walls_and_fluid();
    let walls: Vec<(usize, Polyline, f64)> = case_walls
        .iter()
        .enumerate()
        .map(|(k, wl)| {
            let layers = wl.layers.unwrap_or_else(|| (support / dx).ceil() as usize);
            let side = if wl.solid == Side::Right { 1.0 } else { -1.0 };
            (k, Polyline { pts: wl.points.iter().map(|p| Vector::<2>::new(p[0], p[1])).collect(), side }, layers as f64 * dx)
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
                        (pr, params.density_of(pr))
                    }
                };
                p.push(x, Vector::<2>::new(f.velocity[0], f.velocity[1]), rho, pr, rho * dx * dx, Kind::Fluid, f.flag);
            }
        }
    }
    if let Some(init) = init {
        apply_initial(&mut p, init, case, &params, &walls)?;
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
    let mut world = World::new(p, params, table, periodic, s.neighbour_search.build());
    world.motions = motions(case, &case_walls);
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
