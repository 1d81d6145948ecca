//! The kd-tree backend (kiddo).

use super::{NeighbourList, NeighbourSearch, Periodicity};
use crate::particles::Vector;
use rayon::prelude::*;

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
        crate::particles::bytes_of(&self.points)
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
            super::trim(list);
        });
    }
}

