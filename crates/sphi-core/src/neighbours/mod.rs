//! Fixed-radius neighbour search behind one interface, two backends: a uniform cell-linked
//! list ([`CellList`]) and a kd-tree ([`KdTree`], kiddo). Lists are sorted by index, so every
//! sum over neighbours is taken in the same order whatever the backend and thread count.
//! Periodic axes use the minimum-image convention.

mod cell_list;
mod kd_tree;
mod skin;

pub use cell_list::CellList;
pub use kd_tree::KdTree;
pub use skin::Skin;

use crate::particles::Vector;

/// Per-particle neighbour lists (j ≠ i, |r_i − r_j| < radius), sorted ascending.
/// The inner Vecs keep their capacity between rebuilds (no allocation once warm).
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// `lists[i]`: the neighbours j of particle i, ascending
    pub lists: Vec<Vec<u32>>,
}

impl NeighbourList {
    /// The neighbours of particle `i`, ascending.
    pub fn of(&self, i: usize) -> &[u32] {
        &self.lists[i]
    }
    /// Number of pairs (each counted from both sides).
    pub fn pairs(&self) -> usize {
        self.lists.iter().map(|l| l.len()).sum()
    }
    pub(crate) fn resize(&mut self, n: usize) {
        self.lists.resize_with(n, Vec::new);
    }
    /// Heap bytes: the outer Vec and every list's buffer.
    pub fn memory_bytes(&self) -> usize {
        crate::particles::bytes_of(&self.lists) + self.lists.iter().map(crate::particles::bytes_of).sum::<usize>()
    }
}
/// Keep a list's unused capacity small. `push` grows a buffer by doubling, which leaves up to
/// half of it unused, and in 3D the lists are the largest per-particle arrays
/// (docs/BENCHMARKS.md, "Three dimensions"). A list is shrunk only when its slack passes an
/// eighth of its length, and then to a thirty-second, so one whose length wanders by a few
/// entries between rebuilds is not reallocated each time.
#[inline]
pub(crate) fn trim(list: &mut Vec<u32>) {
    let n = list.len();
    if list.capacity() > n + n / 8 + 4 {
        list.shrink_to(n + n / 32 + 2);
    }
}

/// Periodic box: for each axis, `Some(length)` if periodic with the box starting at `lo`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Periodicity<const D: usize> {
    /// lower corner of the box on the periodic axes (m)
    pub lo: Vector<D>,
    /// per axis, the period L (m) if the axis is periodic
    pub period: [Option<f64>; D],
}

impl<const D: usize> Periodicity<D> {
    /// No periodic axis.
    pub fn none() -> Self {
        Periodicity { lo: Vector::<D>::zeros(), period: [None; D] }
    }
    /// True if any axis is periodic.
    pub fn is_periodic(&self) -> bool {
        self.period.iter().any(|p| p.is_some())
    }
    /// r_a − r_b under the minimum-image convention.
    #[inline]
    pub fn displacement(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut d = a - b;
        for (k, p) in self.period.iter().enumerate() {
            if let Some(l) = p {
                // Most pairs are within half a period, where n = ±0 with d's sign (r's), told
                // without the division: |d| < l/2 exactly when d/l rounds below ½ (that is
                // |d|/l < ½ − 2⁻⁵⁵, and the largest double below l/2 is at most
                // l/2 (1 − 2⁻⁵³)), so the same bits.
                if d[k].abs() < 0.5 * l {
                    d[k] -= l * 0.0f64.copysign(d[k]);
                    continue;
                }
                // (d/l).round() without the libm call `round` compiles to on baseline
                // x86-64 (9% of a periodic run's time): the same value, bit for bit, for
                // the |d/l| < 1.5 of wrapped positions (round is half away from zero)
                let r = d[k] / l;
                let n = if r.abs() < 0.5 {
                    0.0f64.copysign(r) // as round: −0 for r in (−½, 0]
                } else if r.abs() < 1.5 {
                    r.signum()
                } else {
                    r.round()
                };
                d[k] -= l * n;
            }
        }
        d
    }
    /// [`Self::displacement`] if `wrap` (the box has a periodic axis: [`Self::is_periodic`],
    /// tested once per pass), else r_a − r_b: the same values, without a test per axis and pair.
    #[inline(always)]
    pub fn displacement_if(&self, wrap: bool, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        if wrap {
            self.displacement(a, b)
        } else {
            a - b
        }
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
    /// Backend name, as in case files (`sph.neighbour_search`).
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
    /// uniform cell-linked list (default)
    #[default]
    CellList,
    /// kd-tree (kiddo)
    KdTree,
}

impl Backend {
    /// A fresh instance of the backend.
    pub fn build<const D: usize>(self) -> Box<dyn NeighbourSearch<D>> {
        match self {
            Backend::CellList => Box::new(CellList::<D>::default()),
            Backend::KdTree => Box::new(KdTree::<D>::default()),
        }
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
                    // no list keeps more than an eighth of its length spare (`trim`)
                    for l in &out.lists {
                        assert!(l.capacity() <= l.len() + l.len() / 8 + 4, "{}: {} of {}", s.name(), l.len(), l.capacity());
                    }
                }
            }
        }
    }

    /// The minimum image is d − L round(d/L), bit for bit, over the whole range of d/L
    /// (halves, their neighbours in the last bit, far values, ±0, NaN).
    #[test]
    fn minimum_image_is_the_rounded_one() {
        let l = 3.2;
        let per = Periodicity::<2> { lo: Vector::<2>::zeros(), period: [Some(l), None] };
        let mut rs: Vec<f64> = (-4000..=4000).map(|k| k as f64 / 1000.0).collect();
        for h in [0.5f64, 1.5, 2.5] {
            for v in [h, -h] {
                rs.extend([v, f64::from_bits(v.to_bits() + 1), f64::from_bits(v.to_bits() - 1)]);
            }
        }
        rs.extend([0.0, -0.0, 1e300, -1e300]);
        let (mut state, mut n) = (0x2545F4914F6CDD1Du64, 0);
        while n < 20_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            rs.push((state >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0);
            n += 1;
        }
        for r in rs {
            let d = r * l;
            let got = per.displacement(&Vector::<2>::new(d, 1.0), &Vector::<2>::zeros());
            let want = d - l * (d / l).round();
            assert_eq!(got[0].to_bits(), want.to_bits(), "d/L = {r}: {} vs {want}", got[0]);
            assert_eq!(got[1], 1.0);
        }
        let nan = per.displacement(&Vector::<2>::new(f64::NAN, 0.0), &Vector::<2>::zeros());
        assert!(nan[0].is_nan());
        // d itself within 64 ulps of l/2 (the fast path's bound) and of l (½ − 2⁻⁵³), both
        // signs, for periods of either rounding
        for l in [3.2, 1.0, 0.7, 1.0 / 3.0, 2.0f64.sqrt(), 1e-3, 12345.678] {
            let per = Periodicity::<2> { lo: Vector::<2>::zeros(), period: [Some(l), None] };
            for c in [0.5 * l, l * (0.5 - f64::EPSILON / 2.0)] {
                for k in -64i64..=64 {
                    for d in [f64::from_bits((c.to_bits() as i64 + k) as u64), -f64::from_bits((c.to_bits() as i64 + k) as u64)] {
                        let got = per.displacement(&Vector::<2>::new(d, 0.0), &Vector::<2>::zeros())[0];
                        let want = d - l * (d / l).round();
                        assert_eq!(got.to_bits(), want.to_bits(), "L = {l}, d = {d:e}: {got} vs {want}");
                    }
                }
            }
        }
    }

    #[test]
    fn far_flung_particles_do_not_blow_up_the_grid() {
        // a blown-up step can fling particles anywhere before the guards see them: the
        // cell list must neither overflow its cell count nor allocate an empty grid the
        // size of the span, and must still find every pair (including the far pair)
        let mut pos = lattice(10, 0.6);
        pos.push(Vector::<2>::new(1e12, -3e11));
        pos.push(Vector::<2>::new(1e12 + 0.5, -3e11));
        pos.push(Vector::<2>::new(1e300, 1e300));
        for r in [1.1, 2.6] {
            let expect = brute(&pos, r, &Periodicity::none());
            let mut s = Backend::CellList.build::<2>();
            let mut out = NeighbourList::default();
            s.update(&pos, r, &Periodicity::none(), &mut out);
            assert_eq!(out.lists, expect, "r {r}");
            assert!(s.memory_bytes() < 64 << 20, "{} bytes", s.memory_bytes());
        }
    }
}

