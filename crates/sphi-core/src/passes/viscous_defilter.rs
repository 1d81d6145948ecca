//! The smoothing error of Morris's viscous term (`viscosity.defilter`): β L(u)_i of every
//! particle, L the term's operator with ν = 1 and β = M₂/(4D)
//! ([`crate::scheme::LaminarViscosity`]), so that pass B takes the term of u − βL(u): the
//! first step of de-filtering L = ∇²(1 + β∇²) + O(h⁴), the SPH-i idea (ch. 3) applied to
//! the viscous operator (docs/THEORY.md, "De-filtering Morris's term"). The term reads the
//! neighbours' offsets, so they are a pass of their own before the DIT ([`super::dit::run`],
//! fused with the other neighbour fields the DIT reads).

use super::dit::Pass;
use super::terms::PairView;
use super::{Packed, PairKernel, SupportRamp};
use crate::particles::Vector;
use crate::scheme::LaminarViscosity;

/// β L(u)_i of every fluid particle, times the [`SupportRamp`] of its completeness: zero
/// where a free surface cuts the support (L(u) is O(|∇u|/h) off there and its offset would
/// be an error of the first order) and for boundary particles. (With a switch at 0.97 instead
/// of the ramp the Taylor–Green vortex's Δt-convergence test saw orders 0.85 and 1.16.)
/// The sums run over the non-dry pairs with the pair terms of Morris's term itself (its
/// moment too, when it is normalised).
pub struct ViscousOffset<'a> {
    visc: &'a LaminarViscosity,
    support: SupportRamp,
}

impl<'a> ViscousOffset<'a> {
    /// The pass of `visc` with `kernel`'s smoothing length.
    pub fn new<const D: usize>(visc: &'a LaminarViscosity, kernel: &PairKernel<D>) -> Self {
        ViscousOffset { visc, support: SupportRamp::new(kernel) }
    }
}

impl<const D: usize> Pass<D> for ViscousOffset<'_> {
    /// L(u)_i, its moment, the completeness
    type Sums = (Vector<D>, f64, f64);
    type Out<'o> = &'o mut Vector<D>;
    #[inline(always)]
    fn start(&self, si: &Packed<D>) -> Self::Sums {
        (Vector::<D>::zeros(), 0.0, self.support.start(si.vol))
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        s.0 += LaminarViscosity::operator_pair(v);
        if self.visc.normalised {
            s.1 -= v.q.r * v.q.r * v.q.dw_r * v.q.vol;
        }
        s.2 += self.support.pair(v.q);
    }
    #[inline(always)]
    fn dry_pair(&self, _s: &mut Self::Sums, _v: &PairView<D>) {}
    #[inline(always)]
    fn finish(&self, s: Self::Sums, _si: &Packed<D>, out: &mut Vector<D>) {
        let (mut lap, moment, completeness) = s;
        let ramp = SupportRamp::ramp(completeness);
        if self.visc.normalised && moment > 0.1 * D as f64 {
            lap *= D as f64 / moment;
        }
        *out = lap * (self.visc.beta * ramp);
    }
    fn zero(out: &mut Vector<D>) {
        *out = Vector::<D>::zeros();
    }
}
