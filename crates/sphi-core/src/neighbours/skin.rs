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

