//! Fixed-radius neighbour search behind one interface, two backends: a uniform cell-linked
//! list ([`CellList`]) and a kd-tree ([`KdTree`], kiddo). Lists are sorted by index, so every
//! sum over neighbours is taken in the same order whatever the backend and thread count.
//! Periodic axes use the minimum-image convention.

use crate::particles::Vector;
use rayon::prelude::*;

/// Per-particle neighbour lists (j ≠ i, |r_i − r_j| < radius), sorted ascending.
/// The inner Vecs keep their capacity between rebuilds (no allocation once warm).
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    pub lists: Vec<Vec<u32>>,
}

impl NeighbourList {
    pub fn of(&self, i: usize) -> &[u32] {
        &self.lists[i]
    }
    /// Number of pairs (each counted from both sides).
    pub fn pairs(&self) -> usize {
        self.lists.iter().map(|l| l.len()).sum()
    }
    fn resize(&mut self, n: usize) {
        self.lists.resize_with(n, Vec::new);
    }
    /// Heap bytes: the outer Vec and every list's buffer.
    pub fn memory_bytes(&self) -> usize {
        crate::world::bytes_of(&self.lists) + self.lists.iter().map(crate::world::bytes_of).sum::<usize>()
    }
}

/// Verlet lists with a skin: candidate lists within (1 + skin) × radius, kept while no
/// particle has moved more than half the skin since they were built, filtered at every
/// evaluation into the exact lists. A pair within the radius now was within radius + skin
/// when the candidates were built (each particle moved at most skin/2), and the filter
/// keeps the candidates' order, so the exact lists are the same sorted lists a fresh search
/// gives: results do not change, only the cost (docs/BENCHMARKS.md).
#[derive(Clone, Debug, Default)]
pub struct Skin<const D: usize> {
    candidates: NeighbourList,
    /// positions when the candidates were built
    reference: Vec<Vector<D>>,
    /// the candidates' radius
    radius: f64,
    valid: bool,
}

impl<const D: usize> Skin<D> {
    /// Forget the candidates (the particles were reordered or removed).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Heap bytes of the candidate lists and reference positions.
    pub fn memory_bytes(&self) -> usize {
        self.candidates.memory_bytes() + crate::world::bytes_of(&self.reference)
    }

    /// The exact lists `out` for the positions; `skin` is a fraction of the radius (0 = a
    /// fresh search every time). Returns whether the search ran.
    pub fn update(&mut self, search: &mut dyn NeighbourSearch<D>, skin: f64, pos: &[Vector<D>], radius: f64, periodic: &Periodicity<D>, out: &mut NeighbourList) -> bool {
        if skin <= 0.0 {
            search.update(pos, radius, periodic, out);
            return true;
        }
        let outer = radius * (1.0 + skin);
        let half2 = (0.5 * skin * radius).powi(2);
        let keep = self.valid
            && self.radius == outer
            && self.reference.len() == pos.len()
            && pos.par_iter().zip(self.reference.par_iter()).all(|(x, x0)| periodic.displacement(x, x0).norm_squared() <= half2);
        if !keep {
            search.update(pos, outer, periodic, &mut self.candidates);
            self.reference.clear();
            self.reference.extend_from_slice(pos);
            self.radius = outer;
            self.valid = true;
        }
        out.resize(pos.len());
        let r2 = radius * radius;
        out.lists.par_iter_mut().zip(self.candidates.lists.par_iter()).enumerate().for_each(|(i, (list, cand))| {
            list.clear();
            let xi = &pos[i];
            list.extend(cand.iter().copied().filter(|&j| periodic.displacement(xi, &pos[j as usize]).norm_squared() < r2));
        });
        !keep
    }
}

/// Periodic box: for each axis, `Some(length)` if periodic with the box starting at `lo`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Periodicity<const D: usize> {
    pub lo: Vector<D>,
    pub period: [Option<f64>; D],
}

impl<const D: usize> Periodicity<D> {
    pub fn none() -> Self {
        Periodicity { lo: Vector::<D>::zeros(), period: [None; D] }
    }
    pub fn is_periodic(&self) -> bool {
        self.period.iter().any(|p| p.is_some())
    }
    /// r_a − r_b under the minimum-image convention.
    #[inline]
    pub fn displacement(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut d = a - b;
        for (k, p) in self.period.iter().enumerate() {
            if let Some(l) = p {
                d[k] -= l * (d[k] / l).round();
            }
        }
        d
    }
    /// Wrap a position into the box.
    pub fn wrap(&self, x: &mut Vector<D>) {
        for (k, p) in self.period.iter().enumerate() {
            if let Some(l) = p {
                x[k] = self.lo[k] + (x[k] - self.lo[k]).rem_euclid(*l);
            }
        }
    }
}

/// A neighbour-search backend.
pub trait NeighbourSearch<const D: usize>: Send + Sync {
    fn name(&self) -> &'static str;
    /// Rebuild `out` for the positions.
    fn update(&mut self, pos: &[Vector<D>], radius: f64, periodic: &Periodicity<D>, out: &mut NeighbourList);
    /// Heap bytes of the backend's own arrays.
    fn memory_bytes(&self) -> usize;
}

/// Which backend, as written in case files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Backend {
    #[default]
    CellList,
    KdTree,
}

impl Backend {
    pub fn build<const D: usize>(self) -> Box<dyn NeighbourSearch<D>> {
        match self {
            Backend::CellList => Box::new(CellList::<D>::default()),
            Backend::KdTree => Box::new(KdTree::<D>::default()),
        }
    }
}

/// Uniform grid of cells of side ≥ radius; particles counting-sorted into cells.
#[derive(Clone, Debug, Default)]
pub struct CellList<const D: usize> {
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    cell_of: Vec<u32>,
    fill: Vec<u32>,
}

#[derive(Clone, Copy)]
struct Grid<const D: usize> {
    lo: Vector<D>,
    size: f64,
    dims: [usize; D],
    periodic: [bool; D],
}

impl<const D: usize> Grid<D> {
    fn cell_coords(&self, x: &Vector<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            let v = ((x[k] - self.lo[k]) / self.size).floor();
            c[k] = (v.max(0.0) as usize).min(self.dims[k] - 1);
        }
        c
    }
    fn index(&self, c: &[usize; D]) -> usize {
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] + c[k];
        }
        idx
    }
    fn total(&self) -> usize {
        self.dims.iter().product()
    }
}

impl<const D: usize> CellList<D> {
    fn grid(pos: &[Vector<D>], radius: f64, periodic: &Periodicity<D>) -> Grid<D> {
        let mut lo = Vector::<D>::repeat(f64::INFINITY);
        let mut hi = Vector::<D>::repeat(f64::NEG_INFINITY);
        for x in pos {
            for k in 0..D {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let mut dims = [1usize; D];
        let mut per = [false; D];
        let mut size = radius;
        // periodic axes need the cell size to divide the period: use the smallest size ≥ radius
        // per axis; one common size keeps the index arithmetic simple, so take the largest.
        for k in 0..D {
            if let Some(l) = periodic.period[k] {
                let n = (l / radius).floor().max(1.0);
                size = size.max(l / n);
            }
        }
        for k in 0..D {
            match periodic.period[k] {
                Some(l) => {
                    lo[k] = periodic.lo[k];
                    dims[k] = ((l / size).round() as usize).max(1);
                    per[k] = dims[k] >= 3;
                }
                None => {
                    let span = (hi[k] - lo[k]).max(0.0);
                    dims[k] = ((span / size).floor() as usize + 1).min(1 << 20);
                }
            }
        }
        Grid { lo, size, dims, periodic: per }
    }
}

impl<const D: usize> NeighbourSearch<D> for CellList<D> {
    fn name(&self) -> &'static str {
        "cell-list"
    }

    fn memory_bytes(&self) -> usize {
        use crate::world::bytes_of as b;
        b(&self.cell_start) + b(&self.cell_items) + b(&self.cell_of) + b(&self.fill)
    }

    fn update(&mut self, pos: &[Vector<D>], radius: f64, periodic: &Periodicity<D>, out: &mut NeighbourList) {
        let n = pos.len();
        out.resize(n);
        if n == 0 {
            return;
        }
        let grid = Self::grid(pos, radius, periodic);
        // a periodic axis with fewer than 3 cells cannot use the 3^D stencil without
        // double counting: search all particles instead (small boxes only)
        let brute = (0..D).any(|k| periodic.period[k].is_some() && !grid.periodic[k]);
        let ncells = grid.total();
        self.cell_of.clear();
        self.cell_of.extend(pos.iter().map(|x| grid.index(&grid.cell_coords(x)) as u32));
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_items.clear();
        self.cell_items.resize(n, 0);
        self.fill.clone_from(&self.cell_start);
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.cell_items[self.fill[c as usize] as usize] = i as u32;
            self.fill[c as usize] += 1;
        }
        let r2 = radius * radius;
        let (start, items) = (&self.cell_start, &self.cell_items);
        out.lists.par_iter_mut().enumerate().for_each(|(i, list)| {
            list.clear();
            let xi = &pos[i];
            if brute {
                for (j, xj) in pos.iter().enumerate() {
                    if j != i && periodic.displacement(xi, xj).norm_squared() < r2 {
                        list.push(j as u32);
                    }
                }
                return;
            }
            let ci = grid.cell_coords(xi);
            let stencil = 3usize.pow(D as u32);
            for s in 0..stencil {
                let mut c = [0usize; D];
                let mut rem = s;
                let mut valid = true;
                for k in 0..D {
                    let off = (rem % 3) as isize - 1;
                    rem /= 3;
                    let v = ci[k] as isize + off;
                    let dim = grid.dims[k] as isize;
                    if grid.periodic[k] {
                        c[k] = v.rem_euclid(dim) as usize;
                    } else if v < 0 || v >= dim {
                        valid = false;
                        break;
                    } else {
                        c[k] = v as usize;
                    }
                }
                if !valid {
                    continue;
                }
                let cell = grid.index(&c);
                for &j in &items[start[cell] as usize..start[cell + 1] as usize] {
                    if j as usize != i && periodic.displacement(xi, &pos[j as usize]).norm_squared() < r2 {
                        list.push(j);
                    }
                }
            }
            list.sort_unstable();
        });
    }
}

/// kd-tree backend (kiddo). Periodic images are found by querying shifted copies of the
/// query point near the faces.
#[derive(Clone, Debug, Default)]
pub struct KdTree<const D: usize> {
    points: Vec<[f64; D]>,
}

impl<const D: usize> NeighbourSearch<D> for KdTree<D> {
    fn name(&self) -> &'static str {
        "kd-tree"
    }

    /// The points' copy; the tree itself is rebuilt (and freed) at every update.
    fn memory_bytes(&self) -> usize {
        crate::world::bytes_of(&self.points)
    }

    fn update(&mut self, pos: &[Vector<D>], radius: f64, periodic: &Periodicity<D>, out: &mut NeighbourList) {
        use kiddo::SquaredEuclidean;
        let n = pos.len();
        out.resize(n);
        if n == 0 {
            return;
        }
        self.points.clear();
        self.points.extend(pos.iter().map(|x| {
            let mut p = [0.0; D];
            let mut w = *x;
            periodic.wrap(&mut w);
            p.copy_from_slice(w.as_slice());
            p
        }));
        let tree = kiddo::ImmutableKdTree::<f64, D>::new_from_slice(&self.points).expect("kd-tree build");
        let r2 = radius * radius;
        let points = &self.points;
        out.lists.par_iter_mut().enumerate().for_each(|(i, list)| {
            list.clear();
            // all combinations of image shifts (−L, 0, +L) on periodic axes near a face
            let base = points[i];
            let mut shifts: Vec<[f64; D]> = vec![[0.0; D]];
            for k in 0..D {
                if let Some(l) = periodic.period[k] {
                    let lo = periodic.lo[k];
                    let mut extra = Vec::new();
                    for s in &shifts {
                        if base[k] - lo < radius {
                            let mut t = *s;
                            t[k] = l;
                            extra.push(t);
                        }
                        if lo + l - base[k] < radius {
                            let mut t = *s;
                            t[k] = -l;
                            extra.push(t);
                        }
                    }
                    shifts.extend(extra);
                }
            }
            for s in &shifts {
                let mut q = base;
                for k in 0..D {
                    q[k] += s[k];
                }
                for item in tree.query(&q).within::<SquaredEuclidean<f64>>(r2).unsorted().execute() {
                    let j = item.item as usize;
                    if j != i && item.distance < r2 {
                        list.push(j as u32);
                    }
                }
            }
            list.sort_unstable();
            list.dedup();
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lattice(n: usize, jitter: f64) -> Vec<Vector<2>> {
        let mut v = Vec::new();
        let mut s = 12345u64;
        for i in 0..n {
            for j in 0..n {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let a = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let b = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                v.push(Vector::<2>::new(i as f64 + 0.5 + jitter * a, j as f64 + 0.5 + jitter * b));
            }
        }
        v
    }

    fn brute(pos: &[Vector<2>], r: f64, per: &Periodicity<2>) -> Vec<Vec<u32>> {
        (0..pos.len())
            .map(|i| {
                (0..pos.len())
                    .filter(|&j| j != i && per.displacement(&pos[i], &pos[j]).norm_squared() < r * r)
                    .map(|j| j as u32)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn backends_agree_with_brute_force() {
        let pos = lattice(17, 0.6);
        for per in [
            Periodicity::none(),
            Periodicity { lo: Vector::<2>::zeros(), period: [Some(17.0), None] },
            Periodicity { lo: Vector::<2>::zeros(), period: [Some(17.0), Some(17.0)] },
        ] {
            for r in [1.1, 2.6, 3.9] {
                let expect = brute(&pos, r, &per);
                for backend in [Backend::CellList, Backend::KdTree] {
                    let mut s = backend.build::<2>();
                    let mut out = NeighbourList::default();
                    s.update(&pos, r, &per, &mut out);
                    assert_eq!(out.lists, expect, "{} r {r} {:?}", s.name(), per.period);
                }
            }
        }
    }
}
