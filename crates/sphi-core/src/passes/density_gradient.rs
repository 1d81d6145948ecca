//! The renormalised density gradients of δ-SPH's diffusion in Antuono et al.'s (2010) form
//! (`pressure.delta_gradients`): ⟨∇ρ⟩_i = M_i⁻¹ Σ_j (ρ_j − ρ_i) ∇_i w_ij dΩ_j, M_i =
//! Σ_j ∇_i w_ij ⊗ (r_j − r_i) dΩ_j (the identity in the continuum, by parts), exact for a
//! linear ρ on any arrangement. The diffusion's pair then reads ψ_ij = 2(ρ_j − ρ_i) −
//! (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·(r_j − r_i), zero for a quadratic ρ (the trapezoid rule), so the term
//! is δ h c O(h²∇⁴ρ) on a smooth field instead of δ h c ∇²ρ: first order in h no longer
//! (docs/THEORY.md, "δ-SPH in Antuono et al.'s form"). The term reads the neighbours'
//! gradients, so they are a pass of their own before the DIT ([`super::dit::run`], fused
//! with the other neighbour fields the DIT reads).

use super::dit::Pass;
use super::rates::Matrix;
use super::terms::PairView;
use super::{Packed, PairKernel, SupportRamp};
use crate::particles::Vector;
use crate::scheme::DensityDiffusion;

/// ⟨∇ρ⟩_i of every fluid particle over its fluid neighbours (those the diffusion term sums
/// over), of the departure from the hydrostatic state when the term takes it, times the
/// [`SupportRamp`] of the fluid completeness: where a free surface or a wall cuts the
/// support the term falls back to Molteni and Colagrossi's (M_i is near singular at a
/// surface's last row, and there the missing neighbours stand for nothing a gradient could
/// continue). Zero for boundary particles.
pub struct DensityGradient<'a, const D: usize> {
    diffusion: &'a DensityDiffusion<D>,
    support: SupportRamp,
}

impl<'a, const D: usize> DensityGradient<'a, D> {
    /// The pass of `diffusion` with `kernel`'s smoothing length.
    pub fn new(diffusion: &'a DensityDiffusion<D>, kernel: &PairKernel<D>) -> Self {
        DensityGradient { diffusion, support: SupportRamp::new(kernel) }
    }
}

impl<const D: usize> Pass<D> for DensityGradient<'_, D> {
    /// Σ (ρ_j − ρ_i) ∇w dΩ, M_i, the completeness
    type Sums = (Vector<D>, Matrix<D>, f64);
    type Out<'o> = &'o mut Vector<D>;
    #[inline(always)]
    fn start(&self, si: &Packed<D>) -> Self::Sums {
        (Vector::<D>::zeros(), Matrix::<D>::zeros(), self.support.start(si.vol))
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        if v.sj.kind.is_boundary() {
            return;
        }
        let q = v.q;
        s.0 += q.gw * (self.diffusion.departure(v.si.rho, v.sj.rho, &q.dx) * q.vol);
        s.1 -= q.gw * (q.dx * q.vol).transpose();
        s.2 += self.support.pair(q);
    }
    #[inline(always)]
    fn dry_pair(&self, _s: &mut Self::Sums, _v: &PairView<D>) {}
    #[inline(always)]
    fn finish(&self, s: Self::Sums, _si: &Packed<D>, out: &mut Vector<D>) {
        let (sum, moment, completeness) = s;
        let ramp = SupportRamp::ramp(completeness);
        *out = match moment.try_inverse() {
            Some(m_inv) if ramp > 0.0 => m_inv * sum * ramp,
            _ => Vector::<D>::zeros(),
        };
    }
    fn zero(out: &mut Vector<D>) {
        *out = Vector::<D>::zeros();
    }
}
