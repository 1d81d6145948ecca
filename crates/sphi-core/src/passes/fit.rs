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
use crate::particles::{Particles, Vector};
use rayon::prelude::*;

/// The FIT, or with `sph.fit = false` (order 0 only) standard SPH without it: the smoothed
/// fields are the fields themselves, ⟨ρ_h⟩ = ρ, ⟨p_h⟩ = p, ũ = u, as in textbook WCSPH (for
/// n = 0 the deconvolution is the identity; the FIT's smoothing is an O(h²) filter standard
/// SPH does not apply), and the completeness Σ_j w_ij dΩ_j is not summed either (the
/// surface fallback, its reader, is refused without the FIT; shifting sums its own).
/// `vols` are the particles' dΩ = m/ρ.
pub fn smooth<const D: usize>(p: &mut Particles<D>, vols: &[f64], nl: &NeighbourList, per: &Periodicity<D>, table: &KernelTable, h: f64, fit: bool) {
    let inv_h = 1.0 / h;
    // without a periodic axis the displacement is r_i − r_j: one test here, not one per
    // axis and pair (the same values)
    let wrap = per.is_periodic();
    let inv_hd = 1.0 / h.powi(D as i32);
    let w0 = table.eval(0.0).w * inv_hd;
    let (pos, vel, rho, pr, mass, kind, dry) = (&p.pos, &p.vel, &p.rho, &p.p, &p.mass, &p.kind, &p.dry);
    p.rho_s
        .par_iter_mut()
        .zip(p.p_s.par_iter_mut())
        .zip(p.vel_s.par_iter_mut().zip(p.completeness.par_iter_mut()))
        .enumerate()
        .for_each(|(i, ((rs, ps), (us, cs)))| {
            *cs = 1.0;
            if !kind[i].is_fluid() {
                return;
            }
            (*rs, *ps, *us) = (rho[i], pr[i], vel[i]);
            if !fit {
                return;
            }
            let mut sum_w = w0 * vols[i];
            let mut d_rho = 0.0;
            let mut d_p = 0.0;
            let mut d_u = Vector::<D>::zeros();
            for &j in nl.of(i) {
                let j = j as usize;
                if dry[j] {
                    continue; // a dry boundary particle
                }
                let dx = per.displacement_if(wrap, &pos[i], &pos[j]);
                let r = dx.norm();
                let w = table.eval(r * inv_h).w * inv_hd;
                let vol = vols[j];
                sum_w += w * vol;
                d_rho += (rho[i] - rho[j]) * w * vol;
                d_p += (pr[i] - pr[j]) * w * vol;
                if kind[j].is_fluid() {
                    d_u += (vel[i] - vel[j]) * (mass[j] * w);
                }
            }
            *cs = sum_w;
            *rs = rho[i] - d_rho;
            *ps = pr[i] - d_p;
            *us = vel[i] - d_u / *rs;
        });
}
