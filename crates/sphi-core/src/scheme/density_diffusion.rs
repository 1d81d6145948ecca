//! δ-SPH: the Molteni–Colagrossi (2009) density diffusion added to dρ/dt, or Antuono et
//! al.'s (2010) with the renormalised density gradients.

use crate::particles::Vector;
use crate::passes::rates::ContinuityRate;
use crate::passes::terms::{ContinuityTerm, PairView};
use crate::passes::Packed;

/// δ h c Σ_j 2(ρ_j − ρ_i) (r_ji·∇_i w_ij)/r_ij² dΩ_j over the fluid neighbours, on the
/// departure from the hydrostatic state with `hydrostatic` (Fourtakas et al. 2019:
/// ρ^H_i − ρ^H_j = ρ0 g·r_ij / c², exactly zero on a column at rest, also where the support
/// is truncated). With `gradients` (`pressure.delta_gradients`) the pair's 2(ρ_j − ρ_i)
/// becomes ψ_ij = 2(ρ_j − ρ_i) − (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·(r_j − r_i) with the renormalised
/// gradients of [`crate::passes::density_gradient`] (Antuono et al. 2010): zero for a
/// quadratic ρ, so the term no longer diffuses a smooth field at first order in h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityDiffusion<const D: usize> {
    /// δ (δ-SPH uses 0.1)
    pub delta: f64,
    /// smoothing length h (m)
    pub h: f64,
    /// sound speed c (m/s)
    pub c: f64,
    /// 1/c²
    pub inv_c2: f64,
    /// ρ0 with the hydrostatic correction, else 0
    pub hydro: f64,
    /// gravity g (m/s²), for the hydrostatic density difference
    pub gravity: Vector<D>,
    /// ψ_ij with the particles' renormalised density gradients (Antuono et al. 2010)
    pub gradients: bool,
}

impl<const D: usize> DensityDiffusion<D> {
    /// The pair's ψ_ij: 2(ρ_j − ρ_i) of the departure, with the gradients' part.
    #[inline(always)]
    fn psi(&self, v: &PairView<D>) -> f64 {
        // r_ji·∇_i w_ij / r² = −(dw/dr)/r
        let mut psi = 2.0 * self.departure(v.si.rho, v.sj.rho, &v.q.dx);
        if self.gradients {
            // − (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·(r_j − r_i), r_j − r_i = −r_ij
            let g = v.nb.density_gradient;
            psi += (g[v.i] + g[v.j]).dot(&v.q.dx);
        }
        psi
    }

    /// ρ_j − ρ_i of the departure from the hydrostatic state (ρ^H_i − ρ^H_j = ρ0 g·r_ij/c²
    /// when the term takes it), r_ij = `dx`.
    #[inline(always)]
    pub fn departure(&self, rho_i: f64, rho_j: f64, dx: &Vector<D>) -> f64 {
        rho_j - rho_i + self.hydro * self.gravity.dot(dx) * self.inv_c2
    }
}

impl<const D: usize> ContinuityTerm<D> for DensityDiffusion<D> {
    type Sums = f64;
    #[inline(always)]
    fn start(&self, _si: &Packed<D>) -> f64 {
        0.0
    }
    #[inline(always)]
    fn pair(&self, s: &mut f64, v: &PairView<D>) {
        if v.sj.kind.is_boundary() {
            return;
        }
        *s += self.psi(v) * -v.q.dw_r * v.q.vol;
    }
    /// ψ_ji = −ψ_ij exactly (each of its differences and r_ij changes sign): once for both.
    #[inline(always)]
    fn pair_both(&self, si: &mut f64, sj: &mut f64, v: &PairView<D>, w: &PairView<D>) {
        let t = self.psi(v) * -v.q.dw_r;
        *si += t * v.q.vol;
        *sj += -t * w.q.vol;
    }
    #[inline(always)]
    fn finish(&self, s: f64, _si: &Packed<D>, r: &mut ContinuityRate<D>) {
        r.drho += self.delta * self.h * self.c * s;
    }
}
