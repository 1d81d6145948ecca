//! Monaghan's (1992) artificial viscosity.

use crate::particles::Vector;
use crate::passes::terms::{Channel, MomentumTerm, PairView};

/// a_i = −Σ_j m_j Π_ij ∇_i w_ij, Π_ij = −α_Π c μ_ij / ρ̄_ij, μ_ij = h u_ij·r_ij /(r² + 0.01 h²),
/// with ∇w, which is monotone: always dissipative (Π ∝ −u_ij·r_ij, so receding pairs lose
/// energy too when they are included).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialViscosity {
    /// α_Π
    pub alpha: f64,
    /// sound speed c (m/s)
    pub c: f64,
    /// smoothing length h (m)
    pub h: f64,
    /// receding pairs too (a linear viscosity ν ≈ α_Π h c/8)
    pub all_pairs: bool,
    /// fluid–boundary pairs too
    pub walls: bool,
}

impl<const D: usize> MomentumTerm<D> for ArtificialViscosity {
    const CHANNEL: Channel = Channel::Acceleration;
    #[inline(always)]
    fn pair(&self, v: &PairView<D>) -> Vector<D> {
        let (si, sj, q) = (v.si, v.sj, v.q);
        if !(self.walls || sj.kind.is_fluid()) {
            return Vector::<D>::zeros();
        }
        let vr = (si.vel - sj.vel).dot(&q.dx);
        if !(vr < 0.0 || self.all_pairs) {
            return Vector::<D>::zeros();
        }
        let h = self.h;
        let mu = h * vr / (q.r * q.r + 0.01 * h * h);
        let pi = -self.alpha * self.c * mu / (0.5 * (si.rho + sj.rho));
        -q.gw * (sj.mass * pi)
    }
    /// Π_ij is pair-symmetric (u_ji·r_ji = u_ij·r_ij, ρ_j + ρ_i = ρ_i + ρ_j): its two
    /// divisions once for both sides (each side's product as [`Self::pair`] takes it).
    #[inline(always)]
    fn pair_both(&self, v: &PairView<D>, w: &PairView<D>) -> (Vector<D>, Vector<D>) {
        let (si, sj, q) = (v.si, v.sj, v.q);
        let vr = (si.vel - sj.vel).dot(&q.dx);
        if !(vr < 0.0 || self.all_pairs) {
            let z = Vector::<D>::zeros();
            return (z, z);
        }
        let h = self.h;
        let mu = h * vr / (q.r * q.r + 0.01 * h * h);
        let pi = -self.alpha * self.c * mu / (0.5 * (si.rho + sj.rho));
        (-q.gw * (sj.mass * pi), -w.q.gw * (si.mass * pi))
    }
}
