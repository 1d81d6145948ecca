//! The smoothing error of Morris's viscous term (`viscosity.defilter`): β L(u)_i of every
//! particle, L the term's operator with ν = 1 and β = M₂/(4D)
//! ([`crate::scheme::LaminarViscosity`]), so that pass B takes the term of u − βL(u): the
//! first step of de-filtering L = ∇²(1 + β∇²) + O(h⁴), the SPH-i idea (ch. 3) applied to
//! the viscous operator (docs/THEORY.md, "De-filtering Morris's term"). The term reads the
//! neighbours' offsets, so they are a pass of their own before the DIT ([`super::dit::run`],
//! fused with the other neighbour fields the DIT reads).

use super::correction::INTERIOR;
use super::dit::Pass;
use super::terms::PairView;
use super::{Packed, PairKernel, FULL_SUPPORT};
use crate::particles::Vector;
use crate::scheme::LaminarViscosity;

/// β L(u)_i of every fluid particle, times a ramp of its completeness c = Σ_j w_ij dΩ_j from
/// 0 at [`FULL_SUPPORT`] to 1 at [`INTERIOR`]: zero where a free surface cuts the support
/// (L(u) is O(|∇u|/h) off there and its offset would be an error of the first order) and
/// for boundary particles. A ramp, not a switch: a particle of a jittered arrangement whose c
/// crossed a threshold would make the right-hand side jump, and the integrators first order
/// (the Taylor–Green vortex's Δt-convergence test saw 0.85 and 1.16 with a switch at 0.97).
/// The sums run over the non-dry pairs with the pair terms of Morris's term itself (its
/// moment too, when it is normalised).
pub struct ViscousOffset<'a> {
    visc: &'a LaminarViscosity,
    inv_hd: f64,
    w0: f64,
}

impl<'a> ViscousOffset<'a> {
    /// The pass of `visc` with `kernel`'s smoothing length.
    pub fn new<const D: usize>(visc: &'a LaminarViscosity, kernel: &PairKernel<D>) -> Self {
        ViscousOffset { visc, inv_hd: 1.0 / kernel.h().powi(D as i32), w0: kernel.w0() }
    }
}

impl<const D: usize> Pass<D> for ViscousOffset<'_> {
    /// L(u)_i, its moment, the completeness
    type Sums = (Vector<D>, f64, f64);
    type Out<'o> = &'o mut Vector<D>;
    #[inline(always)]
    fn start(&self, si: &Packed<D>) -> Self::Sums {
        (Vector::<D>::zeros(), 0.0, si.vol * self.w0)
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        s.0 += LaminarViscosity::operator_pair(v);
        if self.visc.normalised {
            s.1 -= v.q.r * v.q.r * v.q.dw_r * v.q.vol;
        }
        s.2 += v.q.kv.w * self.inv_hd * v.q.vol;
    }
    #[inline(always)]
    fn dry_pair(&self, _s: &mut Self::Sums, _v: &PairView<D>) {}
    #[inline(always)]
    fn finish(&self, s: Self::Sums, _si: &Packed<D>, out: &mut Vector<D>) {
        let (mut lap, moment, completeness) = s;
        let ramp = ((completeness - FULL_SUPPORT) / (INTERIOR - FULL_SUPPORT)).clamp(0.0, 1.0);
        if self.visc.normalised && moment > 0.1 * D as f64 {
            lap *= D as f64 / moment;
        }
        *out = lap * (self.visc.beta * ramp);
    }
    fn zero(out: &mut Vector<D>) {
        *out = Vector::<D>::zeros();
    }
}
