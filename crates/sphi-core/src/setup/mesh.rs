//! Closed triangulated surfaces (a wall read from STL): checked to be closed, consistently
//! oriented and non-degenerate, oriented outwards, and queried for the signed distance with
//! angle-weighted pseudo-normals (Bærentzen & Aanæs 2005): the sign of (x − c)·n at the
//! nearest point c, with n the face normal there, the sum of the two faces' normals on an
//! edge, the angle-weighted sum of the faces' normals at a vertex — exact for a closed
//! surface wherever the nearest point lies.

use crate::case::CaseError;
use std::collections::HashMap;

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// Where on a triangle its nearest point to x lies.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Feature {
    Face,
    /// the edge from corner k to corner (k + 1) % 3
    Edge(usize),
    Vertex(usize),
}

/// A closed, outward-oriented triangle mesh.
#[derive(Clone, Debug)]
pub struct TriMesh {
    vertices: Vec<V3>,
    /// corner vertex indices, counter-clockwise seen from outside
    faces: Vec<[usize; 3]>,
    face_normal: Vec<V3>,
    /// per face, the pseudo-normals of its edges k → k + 1
    edge_normal: Vec<[V3; 3]>,
    vertex_normal: Vec<V3>,
    /// per face, its bounding box (for culling)
    face_box: Vec<(V3, V3)>,
}

fn bad(key: &str, msg: String) -> CaseError {
    CaseError::Invalid { key: key.to_string(), msg }
}

impl TriMesh {
    /// The mesh of triangles (three corners each, m), checked: finite corners, no triangle
    /// of (nearly) zero area, every edge shared by exactly two triangles that run it in
    /// opposite directions (closed and consistently oriented). Turned outwards if its
    /// winding encloses a negative volume. Errors name `key`.
    pub fn new(triangles: &[[V3; 3]], key: &str) -> Result<Self, CaseError> {
        if triangles.len() < 4 {
            return Err(bad(key, format!("{} triangles: a closed surface needs at least 4", triangles.len())));
        }
        let mut index: HashMap<[u64; 3], usize> = HashMap::new();
        let mut vertices: Vec<V3> = Vec::new();
        let mut faces: Vec<[usize; 3]> = Vec::with_capacity(triangles.len());
        for (t, tri) in triangles.iter().enumerate() {
            let mut f = [0; 3];
            for (k, p) in tri.iter().enumerate() {
                if !p.iter().all(|x| x.is_finite()) {
                    return Err(bad(key, format!("triangle {t} has a corner that is not a finite point: {p:?}")));
                }
                // +0.0 and −0.0 are one point
                let bits = [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits(), (p[2] + 0.0).to_bits()];
                f[k] = *index.entry(bits).or_insert_with(|| {
                    vertices.push(*p);
                    vertices.len() - 1
                });
            }
            faces.push(f);
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for v in &vertices {
            for a in 0..3 {
                lo[a] = lo[a].min(v[a]);
                hi[a] = hi[a].max(v[a]);
            }
        }
        let size = norm(sub(hi, lo));
        for (t, f) in faces.iter().enumerate() {
            let n = cross(sub(vertices[f[1]], vertices[f[0]]), sub(vertices[f[2]], vertices[f[0]]));
            if f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || norm(n) <= 1e-12 * size * size {
                return Err(bad(key, format!("triangle {t} is degenerate (zero area)")));
            }
        }
        // every directed edge once, and its reverse once
        let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
        for (t, f) in faces.iter().enumerate() {
            for k in 0..3 {
                let e = (f[k], f[(k + 1) % 3]);
                if directed.insert(e, t).is_some() {
                    return Err(bad(key, format!("triangle {t} runs an edge in the same direction as another triangle: the surface is not consistently oriented (or an edge has more than two triangles)")));
                }
            }
        }
        for (&(a, b), &t) in &directed {
            if !directed.contains_key(&(b, a)) {
                return Err(bad(
                    key,
                    format!("the surface is open: the edge of triangle {t} from {:?} to {:?} has no neighbour (a closed surface is needed to tell inside from outside)", vertices[a], vertices[b]),
                ));
            }
        }
        // outwards: the enclosed volume ⅙ Σ a·(b × c) is positive
        let volume: f64 = faces.iter().map(|f| dot(vertices[f[0]], cross(vertices[f[1]], vertices[f[2]]))).sum::<f64>() / 6.0;
        if volume < 0.0 {
            for f in &mut faces {
                f.swap(1, 2);
            }
        }
        let face_normal: Vec<V3> = faces
            .iter()
            .map(|f| {
                let n = cross(sub(vertices[f[1]], vertices[f[0]]), sub(vertices[f[2]], vertices[f[0]]));
                scale(n, 1.0 / norm(n))
            })
            .collect();
        let mut edge_sum: HashMap<(usize, usize), V3> = HashMap::new();
        let mut vertex_normal = vec![[0.0; 3]; vertices.len()];
        for (t, f) in faces.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                let e = edge_sum.entry((a.min(b), a.max(b))).or_insert([0.0; 3]);
                *e = add(*e, face_normal[t]);
                // the face's angle at corner k
                let (u, w) = (sub(vertices[f[(k + 1) % 3]], vertices[a]), sub(vertices[f[(k + 2) % 3]], vertices[a]));
                let angle = (dot(u, w) / (norm(u) * norm(w))).clamp(-1.0, 1.0).acos();
                vertex_normal[a] = add(vertex_normal[a], scale(face_normal[t], angle));
            }
        }
        let edge_normal = faces
            .iter()
            .map(|f| std::array::from_fn(|k| edge_sum[&(f[k].min(f[(k + 1) % 3]), f[k].max(f[(k + 1) % 3]))]))
            .collect();
        let face_box = faces
            .iter()
            .map(|f| {
                let (mut l, mut h) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                for &v in f {
                    for a in 0..3 {
                        l[a] = l[a].min(vertices[v][a]);
                        h[a] = h[a].max(vertices[v][a]);
                    }
                }
                (l, h)
            })
            .collect();
        Ok(TriMesh { vertices, faces, face_normal, edge_normal, vertex_normal, face_box })
    }

    /// The box the mesh spans.
    pub fn bounds(&self) -> (V3, V3) {
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for v in &self.vertices {
            for a in 0..3 {
                lo[a] = lo[a].min(v[a]);
                hi[a] = hi[a].max(v[a]);
            }
        }
        (lo, hi)
    }

    /// (signed distance, negative inside; the nearest point on the surface).
    pub fn signed_distance(&self, x: V3) -> (f64, V3) {
        let mut best = (f64::INFINITY, [0.0; 3], 0usize, Feature::Face);
        for (t, f) in self.faces.iter().enumerate() {
            // a triangle whose box is farther than the best so far cannot be nearer
            let (l, h) = self.face_box[t];
            let box_d2: f64 = (0..3).map(|a| (l[a] - x[a]).max(0.0).max(x[a] - h[a]).powi(2)).sum();
            if box_d2 >= best.0 {
                continue;
            }
            let (c, feature) = closest_on_triangle(x, self.vertices[f[0]], self.vertices[f[1]], self.vertices[f[2]]);
            let d2 = dot(sub(x, c), sub(x, c));
            if d2 < best.0 {
                best = (d2, c, t, feature);
            }
        }
        let (d2, c, t, feature) = best;
        let n = match feature {
            Feature::Face => self.face_normal[t],
            Feature::Edge(k) => self.edge_normal[t][k],
            Feature::Vertex(k) => self.vertex_normal[self.faces[t][k]],
        };
        let d = d2.sqrt();
        (if dot(sub(x, c), n) < 0.0 { -d } else { d }, c)
    }
}

/// The nearest point of triangle abc to p and the feature it lies on (Ericson, Real-Time
/// Collision Detection, 5.1.5: Voronoi regions of the corners, edges and face).
fn closest_on_triangle(p: V3, a: V3, b: V3, c: V3) -> (V3, Feature) {
    let (ab, ac, ap) = (sub(b, a), sub(c, a), sub(p, a));
    let (d1, d2) = (dot(ab, ap), dot(ac, ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = sub(p, b);
    let (d3, d4) = (dot(ab, bp), dot(ac, bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (add(a, scale(ab, d1 / (d1 - d3))), Feature::Edge(0));
    }
    let cp = sub(p, c);
    let (d5, d6) = (dot(ab, cp), dot(ac, cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (add(a, scale(ac, d2 / (d2 - d6))), Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return (add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)))), Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (add(a, add(scale(ab, v), scale(ac, w))), Feature::Face)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 12 triangles of the box [lo, hi], wound outwards (or inwards).
    pub(crate) fn cube(lo: V3, hi: V3, inwards: bool) -> Vec<[V3; 3]> {
        let c = |i: usize| [if i & 1 == 0 { lo[0] } else { hi[0] }, if i & 2 == 0 { lo[1] } else { hi[1] }, if i & 4 == 0 { lo[2] } else { hi[2] }];
        // each face as a quad of corner indices, counter-clockwise from outside
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let mut t = Vec::new();
        for q in quads {
            let (a, b, cc, d) = (c(q[0]), c(q[1]), c(q[2]), c(q[3]));
            if inwards {
                t.push([a, cc, b]);
                t.push([a, d, cc]);
            } else {
                t.push([a, b, cc]);
                t.push([a, cc, d]);
            }
        }
        t
    }

    #[test]
    fn the_signed_distance_to_a_cube_is_the_boxs() {
        for inwards in [false, true] {
            let m = TriMesh::new(&cube([0.0; 3], [1.0, 2.0, 3.0], inwards), "wall[0].stl").unwrap();
            // inside: the nearest face; outside beside a face, an edge, a corner
            for (x, d) in [([0.5, 1.0, 1.0], -0.5), ([0.1, 1.0, 1.5], -0.1), ([1.5, 1.0, 1.5], 0.5), ([1.5, 2.5, 1.5], 0.5f64.hypot(0.5)), ([-1.0, -1.0, -1.0], 3f64.sqrt())] {
                let (s, _) = m.signed_distance(x);
                assert!((s - d).abs() < 1e-12, "inwards {inwards}: {x:?}: {s} vs {d}");
            }
        }
    }

    #[test]
    fn bad_meshes_are_errors_that_say_why() {
        let open = &cube([0.0; 3], [1.0; 3], false)[..11];
        let e = TriMesh::new(open, "wall[1].stl").unwrap_err().to_string();
        assert!(e.contains("wall[1].stl") && e.contains("open"), "{e}");
        let mut flipped = cube([0.0; 3], [1.0; 3], false);
        flipped[3] = [flipped[3][0], flipped[3][2], flipped[3][1]];
        let e = TriMesh::new(&flipped, "k").unwrap_err().to_string();
        assert!(e.contains("oriented"), "{e}");
        let mut nan = cube([0.0; 3], [1.0; 3], false);
        nan[5][1][2] = f64::NAN;
        assert!(TriMesh::new(&nan, "k").unwrap_err().to_string().contains("finite"));
        let mut flat = cube([0.0; 3], [1.0; 3], false);
        flat.push([[0.0; 3], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]]);
        assert!(TriMesh::new(&flat, "k").unwrap_err().to_string().contains("degenerate"));
    }
}
