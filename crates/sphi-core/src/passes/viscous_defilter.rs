//! The smoothing error of Morris's viscous term (`viscosity.defilter`): β L(u)_i of every
//! particle, L the term's operator with ν = 1 and β = M₂/(4D)
//! ([`crate::scheme::LaminarViscosity`]), so that pass B takes the term of u − βL(u): the
//! first step of de-filtering L = ∇²(1 + β∇²) + O(h⁴), the SPH-i idea (ch. 3) applied to
//! the viscous operator (docs/THEORY.md, "De-filtering Morris's term"). The term reads the
//! neighbours' offsets, so they are a pass of their own, before the DIT.

use super::correction::INTERIOR;
use super::{PairKernel, FULL_SUPPORT};
use crate::neighbours::NeighbourList;
use crate::particles::Vector;
use crate::scheme::LaminarViscosity;
use rayon::prelude::*;

/// β L(u)_i of every fluid particle, times a ramp of its completeness c = Σ_j w_ij dΩ_j from
/// 0 at [`FULL_SUPPORT`] to 1 at [`INTERIOR`]: zero where a free surface cuts the support
/// (L(u) is O(|∇u|/h) off there and its offset would be an error of the first order) and
/// for boundary particles. A ramp, not a switch: a particle of a jittered arrangement whose c
/// crossed a threshold would make the right-hand side jump, and the integrators first order
/// (the Taylor–Green vortex's Δt-convergence test saw 0.85 and 1.16 with a switch at 0.97).
/// Each particle's sum in its neighbour list's order (thread-count independent), over the
/// pairs and with the pair terms of Morris's term itself (its moment too, when it is
/// normalised).
pub fn offsets<const D: usize>(visc: &LaminarViscosity, kernel: &PairKernel<D>, nl: &NeighbourList, out: &mut Vec<Vector<D>>) {
    let side = kernel.side;
    let inv_hd = 1.0 / kernel.h().powi(D as i32);
    out.resize(side.len(), Vector::<D>::zeros());
    out.par_iter_mut().enumerate().for_each(|(i, o)| {
        *o = Vector::<D>::zeros();
        let si = &side[i];
        if !si.kind.is_fluid() {
            return;
        }
        let (mut lap, mut moment, mut completeness) = (Vector::<D>::zeros(), 0.0, si.vol * kernel.w0());
        for &j in nl.of(i) {
            let j = j as usize;
            if side[j].dry {
                continue;
            }
            let q = kernel.pair(i, j);
            let v = super::terms::PairView { i, j, si, sj: &side[j], q: &q, nb: &super::terms::Neighbourhood::EMPTY };
            lap += LaminarViscosity::operator_pair(&v);
            moment -= q.r * q.r * q.dw_r * q.vol;
            completeness += q.kv.w * inv_hd * q.vol;
        }
        let ramp = ((completeness - FULL_SUPPORT) / (INTERIOR - FULL_SUPPORT)).clamp(0.0, 1.0);
        if visc.normalised && moment > 0.1 * D as f64 {
            lap *= D as f64 / moment;
        }
        *o = lap * (visc.beta * ramp);
    });
}
