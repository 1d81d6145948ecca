//! The laminar viscous term in Morris, Fox & Zhu's (1997) form: the Laplacian of u from a
//! first derivative of the kernel, pair by pair.

use crate::particles::Vector;
use crate::passes::terms::{Channel, MomentumTerm, PairView};

/// a_i = Σ_j m_j (μ_i + μ_j)/(ρ_i ρ_j) (r_ij·∇w_ij)/r_ij² (u_i − u_j), μ = ρ ν
/// (`viscosity.operator = "morris"`), with the kernel w at every order n: ∇φ_n's weights
/// change sign over its negative lobe, and on a disordered arrangement its Laplacian of a
/// quadratic u is 10% off on average at n = 1 (w's: 0.2%), which left the Taylor–Green
/// vortex at n = 1 decaying 2% too slowly at 100² (docs/THEORY.md). With u_j − u_i =
/// r_ji·∇u + ½ r_ji r_ji : ∇∇u and ∫ r_a r_b w'(r)/r d²r = −δ_ab (in 2D, by parts),
/// Σ_j dΩ_j 2(u_i − u_j)(r_ij·∇w)/r² → ∇²u: the term is ν∇²u to second order on a full support, and, unlike D(μ,σ|φ) (5.22) of
/// ∇u from pass A, it reads no stress of the neighbours, so it damps the grid-scale modes
/// ∇u cannot see and an inviscid-σ scheme keeps its single fused loop. (r·∇w)/r² is
/// w'(r)/r, finite at r = 0, so the usual 0.01 h² in the denominator is left out: it makes
/// the operator 1% weak for a neighbour at r = h, which shows as a decay rate of the
/// Taylor–Green vortex ~1% slow at every resolution (docs/THEORY.md). A wall partner
/// enters with its no-slip ghost velocity ũ_j = 2u_w − ū (`boundary::extrapolation`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaminarViscosity {
    /// ν (m²/s)
    pub nu: f64,
}

impl<const D: usize> MomentumTerm<D> for LaminarViscosity {
    const CHANNEL: Channel = Channel::Acceleration;
    #[inline(always)]
    fn pair(&self, v: &PairView<D>) -> Vector<D> {
        let (si, sj, q) = (v.si, v.sj, v.q);
        let u_j = if sj.kind.is_boundary() { sj.vel_s } else { sj.vel };
        (si.vel - u_j) * (sj.mass * self.nu * (si.rho + sj.rho) / (si.rho * sj.rho) * q.dw_r)
    }
}
