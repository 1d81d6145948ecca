//! Verlet lists with a skin: the neighbour search runs only when a particle has moved far
//! enough for the candidate lists to miss a pair.

use super::{NeighbourList, NeighbourSearch, Periodicity};
use crate::particles::Vector;
use rayon::prelude::*;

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
        self.candidates.memory_bytes() + crate::particles::bytes_of(&self.reference)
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
        // without a periodic axis the displacement is r_i − r_j: one test here instead of one
        // per axis and candidate (the same values)
        let wrap = periodic.is_periodic();
        out.lists.par_iter_mut().zip(self.candidates.lists.par_iter()).enumerate().for_each(|(i, (list, cand))| {
            list.clear();
            let xi = &pos[i];
            if wrap {
                list.extend(cand.iter().copied().filter(|&j| periodic.displacement(xi, &pos[j as usize]).norm_squared() < r2));
            } else {
                list.extend(cand.iter().copied().filter(|&j| (xi - pos[j as usize]).norm_squared() < r2));
            }
            super::trim(list);
        });
        !keep
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::Backend;

    /// The lists through the skin are a fresh search's as the particles move (periodic or
    /// not, short lists and lists of over 64), and the candidates are rebuilt only when a
    /// particle has moved half the skin.
    #[test]
    fn the_skin_s_lists_are_a_fresh_search_s() {
        let mut state = 0x9E3779B97F4A7C15u64;
        let mut rand = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let n = 24;
        let mut pos: Vec<Vector<2>> = (0..n * n).map(|k| Vector::<2>::new((k % n) as f64 + 0.5 + 0.3 * rand(), (k / n) as f64 + 0.5 + 0.3 * rand())).collect();
        let vel: Vec<Vector<2>> = pos.iter().map(|_| Vector::<2>::new(rand(), rand())).collect();
        for per in [Periodicity::none(), Periodicity { lo: Vector::<2>::zeros(), period: [Some(n as f64), None] }] {
            for radius in [1.6, 5.2] {
                let (mut skin, mut search, mut fresh) = (Skin::<2>::default(), Backend::CellList.build::<2>(), Backend::CellList.build::<2>());
                let (mut out, mut want) = (NeighbourList::default(), NeighbourList::default());
                let mut searches = 0;
                for _ in 0..40 {
                    searches += skin.update(search.as_mut(), 0.2, &pos, radius, &per, &mut out) as usize;
                    fresh.update(&pos, radius, &per, &mut want);
                    assert_eq!(out.lists, want.lists, "radius {radius} {:?}", per.period);
                    for (x, u) in pos.iter_mut().zip(&vel) {
                        *x += u * 0.02;
                        per.wrap(x);
                    }
                }
                assert!(radius < 5.0 || out.lists.iter().any(|l| l.len() > 64), "no long list");
                // 40 steps of at most 0.02·√½ each against half a skin of 0.16 or 0.52
                assert!((2..40).contains(&searches), "{searches} searches");
            }
        }
    }
}

