//! The laminar viscous term in Morris, Fox & Zhu's (1997) form: the Laplacian of u from a
//! first derivative of the kernel, pair by pair.

use crate::particles::Vector;
use crate::passes::terms::{Channels, MomentumTerms, PairView};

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
///
/// With `normalised` (`viscosity.normalise`) the sum is divided by the moment it has on the
/// particles' current arrangement, m_i = −(1/D) Σ_j r_ij² (dw/dr)/r_ij dΩ_j (1 in the
/// continuum, by parts): then it is exact for u = |r − r_i|² on any arrangement. On a
/// disordered arrangement with a small support m_i falls below 1 — Wendland C2 at N_n 50 in
/// 3D: 0.979 by t = 0.5 s in the Beltrami flow, against 0.9955 on the lattice — and the raw
/// term is as much too weak, which the flow's decay showed as a floor (docs/THEORY.md,
/// "Three dimensions"). Per particle, so no longer pair-antisymmetric: the viscous forces
/// no longer sum to zero exactly.
///
/// With `beta` > 0 (`viscosity.defilter`) the term is taken of the de-filtered velocity
/// u − β L(u), L the operator itself with ν = 1 ([`crate::passes::viscous_defilter`], a pass
/// before the DIT). On a full support L(u) = ∇²u + β∇⁴u + O(h⁴) with β = M₂/(4D), M₂ =
/// ∫ r² w d^Dr (the fourth-order term of u_j − u_i against ∫ r_a r_b r_c r_d w'/r =
/// −(δ_ab δ_cd + δ_ac δ_bd + δ_ad δ_bc) M₂/D): a Fourier mode's viscous decay is short by
/// βk² (0.68% for the Taylor–Green vortex at 50²), and L(u − βL(u)) = ∇²u + O(h⁴)
/// (docs/THEORY.md, "De-filtering Morris's term"). Still pair-antisymmetric (without
/// `normalised`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaminarViscosity {
    /// ν (m²/s)
    pub nu: f64,
    /// divide by the moment m_i of the current arrangement
    pub normalised: bool,
    /// β = M₂/(4D) (m²) of the de-filtered velocity u − βL(u); 0: the raw term
    pub beta: f64,
    /// the factor by which de-filtering raises the operator's largest eigenvalue, 1 + βλ_max
    /// (λ_max ≤ 4 ∫ |w'|/r d^Dr, the bound of its most oscillatory mode): the viscous Δt
    /// limit divides by it. Verlet's leapfrog amplifies a damped mode's odd–even parasite
    /// by about 1 + Δt νλ a step, so the margin matters: the Taylor–Green vortex at 200²
    /// with the raw term's Δt and the de-filtered term grew grid-scale noise to 1.7 m/s by
    /// t = 1 s (docs/THEORY.md)
    pub stiffness: f64,
}

impl LaminarViscosity {
    /// The term of ν from the kernel `table` at smoothing length h, normalised and de-filtered
    /// as asked.
    pub fn new<const D: usize>(nu: f64, normalised: bool, defilter: bool, table: &crate::filters::kernel_table::KernelTable, h: f64) -> Self {
        if !defilter {
            return LaminarViscosity { nu, normalised, beta: 0.0, stiffness: 1.0 };
        }
        let beta = table.radial_integral::<D>(|q, v| q * q * v.w) * h * h / (4.0 * D as f64);
        let lambda = 4.0 * table.radial_integral::<D>(|q, v| v.dw.abs() / q) / (h * h);
        LaminarViscosity { nu, normalised, beta, stiffness: 1.0 + beta * lambda }
    }

    /// The pair's weight m_j ν (ρ_i + ρ_j)/(ρ_i ρ_j) (dw/dr)/r and u_j (ũ_j, the no-slip
    /// ghost velocity, for a wall partner).
    #[inline(always)]
    fn weight<const D: usize>(v: &PairView<D>, nu: f64) -> (f64, Vector<D>) {
        let (si, sj) = (v.si, v.sj);
        let u_j = if sj.kind.is_boundary() { sj.vel_s } else { sj.vel };
        (sj.mass * nu * (si.rho + sj.rho) / (si.rho * sj.rho) * v.q.dw_r, u_j)
    }

    /// L(u)_i's pair term, ν = 1.
    #[inline(always)]
    pub fn operator_pair<const D: usize>(v: &PairView<D>) -> Vector<D> {
        let (w, u_j) = Self::weight(v, 1.0);
        (v.si.vel - u_j) * w
    }

    /// The pair's term m_j (μ_i + μ_j)/(ρ_i ρ_j) (dw/dr)/r (u_i − u_j).
    #[inline(always)]
    fn term<const D: usize>(&self, v: &PairView<D>) -> Vector<D> {
        let (w, u_j) = Self::weight(v, self.nu);
        if self.beta > 0.0 {
            // (u_i − βL_i) − (u_j − βL_j); a wall's ghost velocity is not de-filtered
            let off = &v.nb.viscous_offset;
            let o_j = if v.sj.kind.is_boundary() { Vector::<D>::zeros() } else { off[v.j] };
            return ((v.si.vel - off[v.i]) - (u_j - o_j)) * w;
        }
        (v.si.vel - u_j) * w
    }
}

/// The term and, when normalised, its moment Σ_j −r_ij² (dw/dr)/r dΩ_j beside it.
impl<const D: usize> MomentumTerms<D> for Option<&LaminarViscosity> {
    type Sums = (Vector<D>, f64);
    #[inline(always)]
    fn zero(&self) -> Self::Sums {
        (Vector::<D>::zeros(), 0.0)
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>, c: &mut Channels<D>) {
        if let Some(t) = self {
            let f = t.term(v);
            s.0 += f;
            c.accel += f;
            if t.normalised {
                s.1 -= v.q.r * v.q.r * v.q.dw_r * v.q.vol;
            }
        }
    }
    #[inline(always)]
    fn dry_pair(&self, _s: &mut Self::Sums, _v: &PairView<D>, _c: &mut Channels<D>) {}
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        let mut c = Channels::default();
        self.pair(si, v, &mut c);
        self.pair(sj, w, &mut c);
    }
    #[inline(always)]
    fn finish(&self, s: Self::Sums, c: &mut Channels<D>) {
        if let Some(t) = self {
            // a particle with (nearly) no neighbours keeps the raw sum
            c.accel += if t.normalised && s.1 > 0.1 * D as f64 { s.0 * (D as f64 / s.1) } else { s.0 };
        }
    }
}
