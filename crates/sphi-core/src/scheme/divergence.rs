//! D(u|φ) (5.21) and ∇u: the velocity divergence of the continuity and pressure equations,
//! with the neighbour velocity the case chooses (`sph.divergence`).

use crate::case::Divergence;
use crate::passes::rates::{ContinuityRate, Matrix};
use crate::passes::terms::{ContinuityTerm, PairView};
use crate::passes::Packed;

/// D(u|φ) = −(1/ρ_i) Σ_j ⟨ρ_h⟩_j (u_i − ũ_j)·∇φ_ij dΩ_j (5.21) (u_j for ũ_j with
/// `Divergence::Defiltered`, and always for a wall: ũ_j of a wall is its own velocity), and
/// ∇u = −(1/ρ_i) Σ_j ⟨ρ_h⟩_j (u_i − ũ_j) ⊗ ∇φ_ij dΩ_j with the wall's no-slip ghost ũ_j.
///
/// With `correction` both are divided by the sums' moment on the current arrangement,
/// B_i = Σ_j ⟨ρ_h⟩_j (r_i − r_j) ⊗ ∇φ_ij dΩ_j (−ρ_i β 1 on the lattice): the sums of a
/// linear u = A r are A B_i, so ∇u = (Σ …) B_i⁻¹ and D(u|φ) = tr of the same with the
/// divergence's neighbour velocity are exact for it on any arrangement. The flow strains
/// the arrangement along its own strain, and ∇φ_n's moment is far more sensitive to that
/// than ∇w's; uncorrected, tr((B/(−ρβ) − 1)∇u) has one sign over the whole flow and the
/// continuity equation dilates the fluid (docs/THEORY.md, "Per-particle gradient
/// correction"). Where the support is truncated (the completeness below
/// [`crate::passes::FULL_SUPPORT`]: a free surface, where B_i⁻¹ would amplify the missing
/// part of the sum) or B_i singular the sums are used uncorrected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityDivergence {
    /// the neighbour velocity in (5.21): ũ_j as printed or u_j
    pub neighbour: Divergence,
    /// divide by the moment matrix B_i of the current arrangement (`sph.gradient_correction`)
    pub correction: bool,
}

/// The sums of (5.21) and of ∇u (and, corrected, the divergence's tensor and the moment).
#[derive(Clone, Copy, Debug)]
pub struct DivergenceSums<const D: usize> {
    div: f64,
    grad: Matrix<D>,
    div_tensor: Matrix<D>,
    moment: Matrix<D>,
}

impl<const D: usize> ContinuityTerm<D> for VelocityDivergence {
    type Sums = DivergenceSums<D>;
    #[inline(always)]
    fn start(&self, _si: &Packed<D>) -> Self::Sums {
        let z = Matrix::<D>::zeros();
        DivergenceSums { div: 0.0, grad: z, div_tensor: z, moment: z }
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        let (si, sj, q) = (v.si, v.sj, v.q);
        // `sph.divergence = "defiltered"` takes u_j for ũ_j (energy-conserving with (5.20))
        let u_div = if sj.kind.is_boundary() || self.neighbour == Divergence::Defiltered { sj.vel } else { sj.vel_s };
        s.div += sj.rho_s * (si.vel - u_div).dot(&q.gphi) * q.vol;
        s.grad += (si.vel - sj.vel_s) * q.gphi.transpose() * (sj.rho_s * q.vol);
        if self.correction {
            let gc = q.gphi * (sj.rho_s * q.vol);
            s.div_tensor += (si.vel - u_div) * gc.transpose();
            s.moment += q.dx * gc.transpose();
        }
    }
    /// D(u|φ), ∇u, dρ/dt = −ρ D(u|φ) (5.29), and −D(u|φ) as the start of (5.30)'s
    /// right-hand side.
    #[inline(always)]
    fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>) {
        // no conditioning test: on a strongly strained arrangement ∇φ_1's moment can be near
        // singular or of the wrong sign along one axis, and there the correction is needed
        // most (the Taylor–Green vortex at n = 1 is lost with |det| ≥ 0.01 required)
        let inverse = if self.correction && si.full { s.moment.try_inverse() } else { None };
        if let Some(b_inv) = inverse {
            r.div_u = (s.div_tensor * b_inv).trace();
            r.grad_u = s.grad * b_inv;
        } else {
            r.div_u = -s.div / si.rho;
            r.grad_u = -s.grad / si.rho;
        }
        r.drho = -si.rho * r.div_u;
        r.dp_rhs = -r.div_u;
    }
}
