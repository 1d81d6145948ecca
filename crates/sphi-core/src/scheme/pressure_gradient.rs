//! G(p|φ) (5.20): the pressure gradient of the momentum equation, optionally with the
//! kernel-gradient correction of each particle ([`crate::passes::correction`]).

use crate::particles::Vector;
use crate::passes::terms::{Channel, MomentumTerm, PairView};

/// G_i = Σ_j (p_i/ρ_i ⟨ρ_h⟩_j + p_j/ρ_j ⟨ρ_h⟩_i) ∇φ_ij dΩ_j (5.20), with max(p, 0) for p
/// under `clamp_tension` (no tension: a free-surface stabiliser against the tensile
/// instability; the pressure field itself is unchanged). Pair-antisymmetric.
///
/// With `corrected` (`sph.pressure_gradient_correction`) each side of the pair takes its own
/// particle's correction C = −ρ B^{−T}: Σ_j (p_i/ρ_i ⟨ρ_h⟩_j C_i + p_j/ρ_j ⟨ρ_h⟩_i C_j) ∇φ_ij dΩ_j,
/// still pair-antisymmetric (momentum is conserved), and with the corrected divergence and
/// u_j in it the pair conserves energy as (5.20)–(5.21) do uncorrected (docs/THEORY.md,
/// "Corrected pressure gradient").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureGradient {
    /// use max(p, 0) in the sum (`pressure.clamp_tension`)
    pub clamp_tension: bool,
    /// correct ∇φ_ij by C_i and C_j (`sph.pressure_gradient_correction`)
    pub corrected: bool,
}

impl PressureGradient {
    /// p/ρ as the sum uses it (packed once per particle).
    #[inline(always)]
    pub fn p_over_rho(&self, p: f64, rho: f64) -> f64 {
        (if self.clamp_tension { p.max(0.0) } else { p }) / rho
    }
}

impl<const D: usize> MomentumTerm<D> for PressureGradient {
    const CHANNEL: Channel = Channel::Stress;
    /// −G's pair term (ρ du/dt = −G + …)
    #[inline(always)]
    fn pair(&self, v: &PairView<D>) -> Vector<D> {
        let (si, sj, q) = (v.si, v.sj, v.q);
        let (a, b) = (si.p_rho * sj.rho_s, sj.p_rho * si.rho_s);
        if self.corrected {
            let c = v.nb.correction;
            -((c[v.i] * q.gphi) * (a * q.vol) + (c[v.j] * q.gphi) * (b * q.vol))
        } else {
            -(q.gphi * ((a + b) * q.vol))
        }
    }
    /// Uncorrected, j's a + b is i's b + a: once for both sides.
    #[inline(always)]
    fn pair_both(&self, v: &PairView<D>, w: &PairView<D>) -> (Vector<D>, Vector<D>) {
        if self.corrected {
            return (self.pair(v), self.pair(w));
        }
        let (si, sj, q) = (v.si, v.sj, v.q);
        let ab = si.p_rho * sj.rho_s + sj.p_rho * si.rho_s;
        (-(q.gphi * (ab * q.vol)), -(w.q.gphi * (ab * w.q.vol)))
    }
}
