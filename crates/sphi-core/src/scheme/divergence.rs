//! D(u|φ) (5.21) and ∇u: the velocity divergence of the continuity and pressure equations,
//! with the neighbour velocity the case chooses (`sph.divergence`).

use crate::case::{Divergence, WallDivergence};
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
/// correction"). Where the support is truncated (the completeness below `full_support`,
/// [`crate::passes::FULL_SUPPORT`] by default: a free surface, where B_i⁻¹ would amplify the
/// missing part of the sum), holds a wall particle, or B_i is singular, the sums are used
/// uncorrected: the wall's velocity is not a linear continuation of the fluid's (the fluid
/// slides along it), and corrected next to a bed the n = 1 dam break lost particles along
/// the bed and the walls (docs/THEORY.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityDivergence {
    /// the neighbour velocity in (5.21): ũ_j as printed or u_j
    pub neighbour: Divergence,
    /// divide by the moment matrix B_i of the current arrangement (`sph.gradient_correction`)
    pub correction: bool,
    /// the completeness from which the correction applies (`sph.gradient_correction_support`)
    pub full_support: f64,
    /// not at δ+-SPH's free surface nor with it in the support
    /// (`sph.gradient_correction_free_surface`)
    pub free_surface: bool,
    /// a wall's part of u_i − u_w: full, or along its normal (`sph.wall_divergence`)
    pub wall: WallDivergence,
    /// sum ∇u in the pass: the scheme reads it (σ, shifting); otherwise only diagnostics
    /// do, and [`crate::world::World::velocity_gradients`] sums it on demand
    pub gradient: bool,
    /// a fluid neighbour's velocity in (5.21) is u_j: `Divergence::Defiltered`, or ũ_j = u_j
    /// without the FIT (then u_i − u_j is the pair's, and (5.21)'s pair term symmetric)
    pub fluid_velocity: bool,
}

/// The sums of (5.21) and of ∇u (and, corrected, the divergence's tensor and the moment).
#[derive(Clone, Copy, Debug)]
pub struct DivergenceSums<const D: usize> {
    div: f64,
    grad: Matrix<D>,
    div_tensor: Matrix<D>,
    moment: Matrix<D>,
    /// a wall particle in the support: left uncorrected
    walls: bool,
}

impl<const D: usize> ContinuityTerm<D> for VelocityDivergence {
    type Sums = DivergenceSums<D>;
    #[inline(always)]
    fn start(&self, _si: &Packed<D>) -> Self::Sums {
        let z = Matrix::<D>::zeros();
        DivergenceSums { div: 0.0, grad: z, div_tensor: z, moment: z, walls: false }
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        let (si, sj, q) = (v.si, v.sj, v.q);
        // `sph.divergence = "defiltered"` takes u_j for ũ_j (energy-conserving with (5.20))
        let u_div = if sj.kind.is_boundary() || self.neighbour == Divergence::Defiltered { sj.vel } else { sj.vel_s };
        let mut rel = si.vel - u_div;
        if sj.kind.is_boundary() && self.wall == WallDivergence::Normal {
            // the free-slip ghost: the slip along the wall is no jump of the divergence (with
            // the full jump, at n = 1 ∇φ_1's sums on a disordered arrangement turn the slip
            // into D: test `a_wall_in_the_divergence_sees_only_the_normal_jump`)
            let n = &v.nb.normal[v.j];
            rel = n * n.dot(&rel);
        }
        s.div += sj.rho_s * rel.dot(&q.gphi) * q.vol;
        if self.gradient {
            s.grad += (si.vel - sj.vel_s) * q.gphi.transpose() * (sj.rho_s * q.vol);
        }
        if self.correction {
            let gc = q.gphi * (sj.rho_s * q.vol);
            s.div_tensor += rel * gc.transpose();
            s.moment += q.dx * gc.transpose();
            s.walls |= sj.kind.is_boundary();
        }
    }
    /// With u_j for a fluid neighbour and neither ∇u nor the correction summed, the pair's
    /// (u_i − u_j)·∇φ_ij is j's (u_j − u_i)·∇φ_ji (the two negations are exact): once for
    /// both sides.
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        if !self.fluid_velocity || self.gradient || self.correction {
            self.pair(si, v);
            self.pair(sj, w);
            return;
        }
        let (a, b, q) = (v.si, v.sj, v.q);
        let d = (a.vel - b.vel).dot(&q.gphi);
        si.div += b.rho_s * d * q.vol;
        sj.div += a.rho_s * d * w.q.vol;
    }
    /// D(u|φ), ∇u, dρ/dt = −ρ D(u|φ) (5.29), and −D(u|φ) as the start of (5.30)'s
    /// right-hand side.
    #[inline(always)]
    fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>) {
        // no conditioning test: on a strongly strained arrangement ∇φ_1's moment can be near
        // singular or of the wrong sign along one axis, and there the correction is needed
        // most (the Taylor–Green vortex at n = 1 is lost with |det| ≥ 0.01 required)
        let inverse = if self.correction && si.full && !s.walls { s.moment.try_inverse() } else { None };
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
