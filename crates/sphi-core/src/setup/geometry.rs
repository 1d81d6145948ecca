//! Wall shapes: polylines (2D), boxes (containers and obstacles), planes (2D or 3D) and
//! closed triangulated surfaces (3D): distance, the solid side and its normal, and boundary
//! particles in rows along a polyline.

use crate::case::{BoxSolid, Wall, WallSide};
use crate::particles::Vector;

/// The shape of a wall: where its solid is, and the normal into it.
pub(crate) enum Shape<const D: usize> {
    /// a 2D polyline (its solid side left or right of the direction of travel)
    Polyline(Polyline),
    /// an axis-aligned box whose solid lies outside (a container; `open` faces as
    /// (axis, upper side) have no wall) or inside (an obstacle)
    Box { min: Vector<D>, max: Vector<D>, outside: bool, open: Vec<(usize, bool)> },
    /// a closed triangulated surface (3D), its solid inside or (`outside`) outside
    Mesh { mesh: Box<super::mesh::TriMesh>, outside: bool },
    /// a plane through `point` with unit normal `n` into the fluid: the solid is the
    /// half-space behind it within the domain box [lo, hi]
    Plane { point: Vector<D>, n: Vector<D>, lo: Vector<D>, hi: Vector<D> },
}

/// The first two components of a D-vector as a 2D one.
fn to2<const D: usize>(x: &Vector<D>) -> Vector<2> {
    Vector::<2>::new(x[0], x[1])
}

impl<const D: usize> Shape<D> {
    /// A case wall's shape (the case has checked that a polyline wall is 2D and an STL one
    /// 3D); an STL wall's surface is `mesh`, read by the caller.
    pub fn of(wall: &Wall, mesh: Option<super::mesh::TriMesh>, domain: &crate::case::Domain) -> Self {
        if let Some(pl) = &wall.plane {
            let n: Vector<D> = crate::scheme::vector(&pl.normal);
            return Shape::Plane { point: crate::scheme::vector(&pl.point), n: n / n.norm(), lo: crate::scheme::vector(&domain.min), hi: crate::scheme::vector(&domain.max) };
        }
        match (&wall.shape_box, &wall.stl, mesh) {
            (Some(b), _, _) => Shape::Box {
                min: crate::scheme::vector(&b.min),
                max: crate::scheme::vector(&b.max),
                outside: b.solid == BoxSolid::Outside,
                open: b.open_faces(),
            },
            (_, Some(m), Some(mesh)) => Shape::Mesh { mesh: Box::new(mesh), outside: m.solid == BoxSolid::Outside },
            _ => Shape::Polyline(Polyline::of(&wall.points, wall.solid)),
        }
    }

    /// The box [lo, hi] the wall's own points span (its solid lies within `thickness` of it).
    pub fn bounds(&self) -> (Vector<D>, Vector<D>) {
        match self {
            Shape::Polyline(pl) => {
                let (mut lo, mut hi) = (Vector::<D>::repeat(f64::INFINITY), Vector::<D>::repeat(f64::NEG_INFINITY));
                for q in &pl.pts {
                    for a in 0..2 {
                        lo[a] = lo[a].min(q[a]);
                        hi[a] = hi[a].max(q[a]);
                    }
                }
                (lo, hi)
            }
            Shape::Box { min, max, .. } => (*min, *max),
            // the plane's solid is clipped to the domain box
            Shape::Plane { lo, hi, .. } => (*lo, *hi),
            Shape::Mesh { mesh, .. } => {
                let (lo, hi) = mesh.bounds();
                (crate::scheme::vector(&lo), crate::scheme::vector(&hi))
            }
        }
    }

    /// Distance to the wall's surface (a box's on its solid side only, ∞ elsewhere: only the
    /// rows layout's gap reads it, and rows are laid along polylines).
    pub fn distance(&self, x: &Vector<D>) -> f64 {
        match self {
            Shape::Polyline(pl) => pl.nearest(&to2(x)).0,
            Shape::Box { .. } => self.solid_depth(x).map_or(f64::INFINITY, |(d, _)| d),
            Shape::Mesh { mesh, .. } => mesh.signed_distance([x[0], x[1], x[2 % D]]).0.abs(),
            Shape::Plane { point, n, .. } => (x - point).dot(n).abs(),
        }
    }

    /// For x on the solid side: (distance to the surface, unit normal into the solid).
    fn solid_depth(&self, x: &Vector<D>) -> Option<(f64, Vector<D>)> {
        match self {
            Shape::Mesh { mesh, outside } => {
                let p = [x[0], x[1], x[2 % D]];
                let (s, c) = mesh.signed_distance(p);
                // the solid: inside (s < 0) for an obstacle, outside for a container; the
                // normal into it along x − c either way
                let d = s.abs();
                let solid = if *outside { s > 1e-12 } else { s < -1e-12 };
                solid.then(|| (d, Vector::<D>::from_fn(|a, _| if a < 3 { (p[a] - c[a]) / d } else { 0.0 })))
            }
            Shape::Plane { point, n, lo, hi } => {
                // behind the plane and within the domain box (closed: a lattice point on
                // its face counts)
                let d = -(x - point).dot(n);
                let within = (0..D).all(|a| x[a] >= lo[a] - 1e-12 && x[a] <= hi[a] + 1e-12);
                (d > 1e-12 && within).then(|| (d, -*n))
            }
            Shape::Polyline(pl) => {
                let (d, n, rel) = pl.nearest(&to2(x));
                (rel.dot(&n) > 1e-12).then(|| (d, Vector::<D>::from_fn(|a, _| if a < 2 { n[a] } else { 0.0 })))
            }
            Shape::Box { min, max, outside: true, open } => {
                // beyond an open face there is no wall; beyond a closed one the solid, the
                // normal along x − (its nearest point of the box)
                let mut out = Vector::<D>::zeros();
                for a in 0..D {
                    if x[a] < min[a] {
                        if open.contains(&(a, false)) {
                            return None;
                        }
                        out[a] = x[a] - min[a];
                    } else if x[a] > max[a] {
                        if open.contains(&(a, true)) {
                            return None;
                        }
                        out[a] = x[a] - max[a];
                    }
                }
                let d = out.norm();
                (d > 1e-12).then(|| (d, out / d))
            }
            Shape::Box { min, max, outside: false, .. } => {
                // inside: the nearest face, the normal into the box across it
                let mut best: Option<(f64, Vector<D>)> = None;
                for a in 0..D {
                    for (d, sign) in [(x[a] - min[a], 1.0), (max[a] - x[a], -1.0)] {
                        if d <= 1e-12 {
                            return None;
                        }
                        if best.as_ref().is_none_or(|b| d < b.0) {
                            let mut n = Vector::<D>::zeros();
                            n[a] = sign;
                            best = Some((d, n));
                        }
                    }
                }
                best
            }
        }
    }

    /// Is x on the solid side, at any distance?
    pub fn on_solid_side(&self, x: &Vector<D>) -> bool {
        self.solid_depth(x).is_some()
    }

    /// Is x on the solid side within `thickness`? The unit normal into the solid there.
    pub fn in_solid(&self, x: &Vector<D>, thickness: f64) -> Option<Vector<D>> {
        self.solid_depth(x).and_then(|(d, n)| (d <= thickness).then_some(n))
    }
}

/// Signed geometry of a wall polyline: distance to the polyline and whether a point is on
/// its solid side (pseudo-normals at vertices).
pub(crate) struct Polyline {
    /// vertices (m), in the direction of travel
    pub pts: Vec<Vector<2>>,
    /// +1 if the solid is on the right of the direction of travel
    pub side: f64,
}

impl Polyline {
    /// (distance, outward-into-solid unit normal at the nearest point, point − nearest).
    pub fn nearest(&self, x: &Vector<2>) -> (f64, Vector<2>, Vector<2>) {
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
    pub fn rows(&self, layers: usize, dx: f64) -> Vec<(Vector<2>, Vector<2>, f64)> {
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
}

impl Polyline {
    /// A case wall's polyline.
    pub fn of(points: &[Vec<f64>], solid: WallSide) -> Self {
        let side = if solid == WallSide::Right { 1.0 } else { -1.0 };
        Polyline { pts: points.iter().map(|p| Vector::<2>::new(p[0], p[1])).collect(), side }
    }
}
