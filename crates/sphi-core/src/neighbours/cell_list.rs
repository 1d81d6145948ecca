//! The uniform cell-linked list: particles counting-sorted into cells of side ≥ the radius.

use super::{NeighbourList, NeighbourSearch, Periodicity};
use crate::particles::Vector;
use rayon::prelude::*;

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
                    // in f64 first: a particle flung far away (before the guards remove it)
                    // makes span/size huge or infinite
                    let span = (hi[k] - lo[k]).max(0.0);
                    dims[k] = (span / size).floor().clamp(0.0, ((1 << 20) - 1) as f64) as usize + 1;
                }
            }
        }
        // At most a few cells per particle: a far-flung particle would otherwise make an
        // empty grid too large to allocate. The cells past the last one are clamped into
        // it (`cell_coords`), so the 3^D stencil still finds every pair; only the lumped
        // cells get slower. Normal runs are far below the cap and unchanged.
        let cap = (4 * pos.len()).clamp(1 << 16, 1 << 28);
        while dims.iter().product::<usize>() > cap {
            let Some(k) = (0..D).filter(|&k| periodic.period[k].is_none() && dims[k] > 1).max_by_key(|&k| dims[k]) else { break };
            dims[k] = dims[k].div_ceil(2);
        }
        Grid { lo, size, dims, periodic: per }
    }
}

impl<const D: usize> NeighbourSearch<D> for CellList<D> {
    fn name(&self) -> &'static str {
        "cell-list"
    }

    fn memory_bytes(&self) -> usize {
        use crate::particles::bytes_of as b;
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
                super::trim(list);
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
            super::trim(list);
        });
    }
}

