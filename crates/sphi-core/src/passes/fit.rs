//! The filtering integral transform, steps [1]–[3] of 5.2, in the difference forms
//! (5.24), (5.26), (5.28) with dΩ_j = m_j/ρ_j:
//!   ⟨ρ_h⟩_i = ρ_i − Σ_j (ρ_i − ρ_j) w_ij dΩ_j
//!   ⟨p_h⟩_i = p_i − Σ_j (p_i − p_j) w_ij dΩ_j
//!   ũ_i     = u_i − (1/⟨ρ_h⟩_i) Σ_j ρ_j (u_i − u_j) w_ij dΩ_j
//! The difference forms make a truncated support (free surface) harmless: missing
//! neighbours remove a correction instead of a share of the value. Boundary particles take
//! part in the density and pressure sums with their extrapolated values and are left out
//! of the velocity sum (the wall does not drag the smoothed velocity: free slip in the FIT).

use crate::filters::kernel_table::KernelTable;
use crate::neighbours::{NeighbourList, Periodicity};
use crate::particles::{Kind, Particles, Vector};
use crate::passes::pair_loop::{self, PairBuffers, PairSums};
use rayon::prelude::*;

/// The FIT, or with `sph.fit = false` (order 0 only) standard SPH without it: the smoothed
/// fields are the fields themselves, ⟨ρ_h⟩ = ρ, ⟨p_h⟩ = p, ũ = u, as in textbook WCSPH (for
/// n = 0 the deconvolution is the identity; the FIT's smoothing is an O(h²) filter standard
/// SPH does not apply), and the completeness Σ_j w_ij dΩ_j is not summed either (the
/// surface fallback, its reader, is refused without the FIT; shifting sums its own).
/// `vols` are the particles' dΩ = m/ρ. Each pair of fluid particles in a block of `block`
/// indices is evaluated once ([`pair_loop::run`]: the gather's bits).
#[allow(clippy::too_many_arguments)]
pub fn smooth<const D: usize>(p: &mut Particles<D>, vols: &[f64], nl: &NeighbourList, per: &Periodicity<D>, table: &KernelTable, h: f64, fit: bool, block: usize, buffers: &PairBuffers) {
    let inv_hd = 1.0 / h.powi(D as i32);
    let (pos, vel, rho, pr, mass, kind, dry) = (&p.pos, &p.vel, &p.rho, &p.p, &p.mass, &p.kind, &p.dry);
    let outs = p.rho_s.par_iter_mut().zip(p.p_s.par_iter_mut()).zip(p.vel_s.par_iter_mut().zip(p.completeness.par_iter_mut()));
    if !fit {
        outs.enumerate().for_each(|(i, ((rs, ps), (us, cs)))| {
            *cs = 1.0;
            if kind[i].is_fluid() {
                (*rs, *ps, *us) = (rho[i], pr[i], vel[i]);
            }
        });
        return;
    }
    let l = Fit {
        pos,
        vel,
        rho,
        pr,
        mass,
        kind,
        dry,
        vols,
        per,
        table,
        inv_h: 1.0 / h,
        inv_hd,
        w0: table.eval(0.0).w * inv_hd,
        // without a periodic axis the displacement is r_i − r_j: one test here, not one
        // per axis and pair (the same values)
        wrap: per.is_periodic(),
    };
    pair_loop::run(&l, pos.len(), nl, block, buffers, outs);
}

/// The FIT's neighbour loop: the three difference sums and the completeness.
struct Fit<'a, const D: usize> {
    pos: &'a [Vector<D>],
    vel: &'a [Vector<D>],
    rho: &'a [f64],
    pr: &'a [f64],
    mass: &'a [f64],
    kind: &'a [Kind],
    dry: &'a [bool],
    vols: &'a [f64],
    per: &'a Periodicity<D>,
    table: &'a KernelTable,
    inv_h: f64,
    inv_hd: f64,
    w0: f64,
    wrap: bool,
}

/// One particle's sums: Σ w dΩ, Σ (ρ_i − ρ_j) w dΩ, Σ (p_i − p_j) w dΩ, Σ (u_i − u_j) m_j w.
type FitSums<const D: usize> = (f64, f64, f64, Vector<D>);

impl<const D: usize> Fit<'_, D> {
    /// i's side of the pair (i, j) with w_ij (h^−D included).
    #[inline(always)]
    fn add(&self, s: &mut FitSums<D>, i: usize, j: usize, w: f64) {
        let vol = self.vols[j];
        s.0 += w * vol;
        s.1 += (self.rho[i] - self.rho[j]) * w * vol;
        s.2 += (self.pr[i] - self.pr[j]) * w * vol;
        if self.kind[j].is_fluid() {
            s.3 += (self.vel[i] - self.vel[j]) * (self.mass[j] * w);
        }
    }
}

impl<const D: usize> PairSums for Fit<'_, D> {
    /// w_ij h^−D: all the two sides share
    type Pair = f64;
    type Sums = FitSums<D>;
    type Out<'a> = ((&'a mut f64, &'a mut f64), (&'a mut Vector<D>, &'a mut f64));
    #[inline(always)]
    fn particle(&self, i: usize) -> (Kind, bool) {
        (self.kind[i], self.dry[i])
    }
    #[inline(always)]
    fn start(&self, i: usize) -> FitSums<D> {
        (self.w0 * self.vols[i], 0.0, 0.0, Vector::<D>::zeros())
    }
    #[inline(always)]
    fn pair(&self, i: usize, j: usize) -> f64 {
        let r = self.per.displacement_if(self.wrap, &self.pos[i], &self.pos[j]).norm();
        self.table.eval(r * self.inv_h).w * self.inv_hd
    }
    #[inline(always)]
    fn one(&self, s: &mut FitSums<D>, i: usize, j: usize, w: &f64) {
        if !self.dry[j] {
            self.add(s, i, j, *w);
        }
    }
    #[inline(always)]
    fn both(&self, si: &mut FitSums<D>, sj: &mut FitSums<D>, i: usize, j: usize, w: &f64) {
        // r_ji = −r_ij exactly (the same norm), so w_ji = w_ij
        self.add(si, i, j, *w);
        self.add(sj, j, i, *w);
    }
    #[inline(always)]
    fn finish(&self, (sum_w, d_rho, d_p, d_u): FitSums<D>, i: usize, ((rs, ps), (us, cs)): Self::Out<'_>) {
        *cs = sum_w;
        *rs = self.rho[i] - d_rho;
        *ps = self.pr[i] - d_p;
        *us = self.vel[i] - d_u / *rs;
    }
    #[inline(always)]
    fn zero(&self, (_, (_, cs)): Self::Out<'_>) {
        // a boundary particle's smoothed fields are its own (extrapolated) ones
        *cs = 1.0;
    }
}
