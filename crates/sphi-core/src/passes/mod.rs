//! The neighbour loops of one right-hand-side evaluation: the FIT (steps [1]–[3] of 5.2,
//! [`fit`]) and the DIT passes ([`dit`]: pass A, continuity and pressure; pass B,
//! momentum; or both in one loop for an inviscid scheme), each a tuple of scheme terms
//! ([`terms`]) over the packed fields ([`Packed`]) and the pair kernel ([`PairKernel`]).
//! A pass takes the slices it needs.

pub mod correction;
pub mod dit;
pub mod fit;
pub mod pair_loop;
pub mod rates;
pub mod terms;
pub mod viscous_defilter;
pub mod density_gradient;

use crate::filters::kernel_table::{pair_distance, KernelTable, KernelValues};
use crate::neighbours::Periodicity;
use crate::case::FallbackPair;
use crate::particles::{Kind, Particles, Vector};
use rayon::prelude::*;

/// What the DIT passes read of a particle, packed together: a neighbour costs two cache
/// lines instead of one per field (the passes are bound by memory access,
/// docs/BENCHMARKS.md). Refreshed by [`pack`] once the FIT has run.
#[derive(Clone, Copy, Debug)]
pub struct Packed<const D: usize> {
    /// position r (m)
    pub pos: Vector<D>,
    /// de-filtered velocity u (m/s)
    pub vel: Vector<D>,
    /// smoothed velocity ũ_h (5.28) (m/s); a wall's no-slip ghost velocity
    pub vel_s: Vector<D>,
    /// de-filtered density ρ (kg/m³)
    pub rho: f64,
    /// smoothed density ⟨ρ_h⟩ (5.24) (kg/m³)
    pub rho_s: f64,
    /// de-filtered pressure p (Pa)
    pub p: f64,
    /// smoothed pressure ⟨p_h⟩ (5.26) (Pa)
    pub p_s: f64,
    /// dΩ = m/ρ
    pub vol: f64,
    /// mass m (kg; per unit depth in 2D)
    pub mass: f64,
    /// p/ρ as G(p|φ) (5.20) uses it (`scheme::PressureGradient::p_over_rho`)
    pub p_rho: f64,
    /// weight θ of φ_n (`scheme::SurfaceFallback::theta`)
    pub theta: f64,
    /// fluid or boundary particle
    pub kind: Kind,
    /// a dry boundary particle: left out of the sums, it only repels
    pub dry: bool,
    /// a full support for the divergence's gradient correction: the FIT's completeness
    /// Σ_j w_ij dΩ_j at least `sph.gradient_correction_support` ([`FULL_SUPPORT`] unless set;
    /// always without the FIT, which does not sum it)
    pub full: bool,
}

/// The completeness from which a particle's support counts as full (not at a free surface).
pub const FULL_SUPPORT: f64 = 0.8;

/// A pass's completeness c = Σ_j w_ij dΩ_j (the particle's own term included) and the ramp
/// of it from 0 at [`FULL_SUPPORT`] to 1 at [`correction::INTERIOR`]: the weight of a
/// correction that holds only on a full support (the de-filtered viscous term's offset, δ-SPH's
/// gradients). A ramp, not a switch: a particle of a jittered arrangement whose c crossed a
/// threshold would make the right-hand side jump, and the integrators first order.
#[derive(Clone, Copy, Debug)]
pub struct SupportRamp {
    inv_hd: f64,
    w0: f64,
}

impl SupportRamp {
    /// The completeness of `kernel`'s smoothing length.
    pub fn new<const D: usize>(kernel: &PairKernel<D>) -> Self {
        SupportRamp { inv_hd: 1.0 / kernel.h().powi(D as i32), w0: kernel.w0() }
    }
    /// c before the first pair: the particle's own w(0) dΩ_i.
    #[inline(always)]
    pub fn start(&self, vol: f64) -> f64 {
        vol * self.w0
    }
    /// The pair's w_ij dΩ_j.
    #[inline(always)]
    pub fn pair<const D: usize>(&self, q: &Pair<D>) -> f64 {
        q.kv.w * self.inv_hd * q.vol
    }
    /// The ramp of c.
    #[inline(always)]
    pub fn ramp(c: f64) -> f64 {
        ((c - FULL_SUPPORT) / (correction::INTERIOR - FULL_SUPPORT)).clamp(0.0, 1.0)
    }
}

impl<const D: usize> Default for Packed<D> {
    fn default() -> Self {
        let z = Vector::<D>::zeros();
        Packed { pos: z, vel: z, vel_s: z, rho: 0.0, rho_s: 0.0, p: 0.0, p_s: 0.0, vol: 0.0, mass: 0.0, p_rho: 0.0, theta: 1.0, kind: Kind::Fluid, dry: false, full: true }
    }
}

/// Pack the particles' current fields (after the FIT) with their volumes `vol`, the weight
/// θ of φ_n from the completeness, p/ρ as the pressure gradient reads it, and whether the
/// completeness is at least `full_from` and the particle is not marked in `near_surface`
/// (empty: none is).
pub fn pack<const D: usize>(
    pt: &Particles<D>,
    vol: &[f64],
    full_from: f64,
    near_surface: &[bool],
    theta: impl Fn(f64) -> f64 + Sync,
    p_over_rho: impl Fn(f64, f64) -> f64 + Sync,
    out: &mut Vec<Packed<D>>,
) {
    out.resize(pt.len(), Packed::default());
    out.par_iter_mut().enumerate().for_each(|(i, s)| {
        *s = Packed {
            pos: pt.pos[i],
            vel: pt.vel[i],
            vel_s: pt.vel_s[i],
            rho: pt.rho[i],
            rho_s: pt.rho_s[i],
            p: pt.p[i],
            p_s: pt.p_s[i],
            vol: vol[i],
            mass: pt.mass[i],
            p_rho: p_over_rho(pt.p[i], pt.rho[i]),
            theta: theta(pt.completeness[i]),
            kind: pt.kind[i],
            dry: pt.dry[i],
            full: pt.completeness[i] >= full_from && !near_surface.get(i).copied().unwrap_or(false),
        };
    });
}

/// One interacting pair (i, j): r_ij = r_i − r_j, kernel values, ∇_i φ_ij (blended with
/// ∇_i w_ij where the surface fallback acts) and dΩ_j = m_j/ρ_j.
#[derive(Clone, Copy, Debug)]
pub struct Pair<const D: usize> {
    /// r_ij = r_i − r_j (minimum image)
    pub dx: Vector<D>,
    /// |r_ij| (m)
    pub r: f64,
    /// w, w', φ_n, φ_n' at q = |r_ij|/h (units of h)
    pub kv: KernelValues,
    /// ∇_i φ_ij, blended with ∇_i w_ij by θ_ij
    pub gphi: Vector<D>,
    /// ∇_i w_ij
    pub gw: Vector<D>,
    /// dw/dr / r = ∇_i w_ij · r̂ / r, so that ∇_i w_ij = r_ij × this
    pub dw_r: f64,
    /// the same of the blended φ: ∇φ_ij = r_ij × this, finite as r → 0 (w''(0))
    pub dphi_r: f64,
    /// dΩ_j = m_j/ρ_j
    pub vol: f64,
}

/// What every pair evaluation needs: the packed fields, the periodic images, the kernel
/// table scaled by h, and the rule of the surface fallback's pair weight.
pub struct PairKernel<'a, const D: usize> {
    /// the packed fields of every particle
    pub side: &'a [Packed<D>],
    per: &'a Periodicity<D>,
    table: &'a KernelTable,
    h: f64,
    inv_h: f64,
    inv_hd1: f64,
    blend: FallbackPair,
    /// the table's φ_n ≡ w (order 0): ∇φ_ij = ∇w_ij, whatever θ
    phi_is_w: bool,
    /// a periodic axis: the minimum image; else r_ij = r_i − r_j
    wrap: bool,
}

impl<const D: usize> Pair<D> {
    /// All zero (a buffer's initial value).
    pub const ZERO: Self = Pair {
        dx: Vector::<D>::from_array_storage(nalgebra::ArrayStorage([[0.0; D]; 1])),
        r: 0.0,
        kv: KernelValues { w: 0.0, dw: 0.0, phi: 0.0, dphi: 0.0 },
        gphi: Vector::<D>::from_array_storage(nalgebra::ArrayStorage([[0.0; D]; 1])),
        gw: Vector::<D>::from_array_storage(nalgebra::ArrayStorage([[0.0; D]; 1])),
        dw_r: 0.0,
        dphi_r: 0.0,
        vol: 0.0,
    };
}

impl<'a, const D: usize> PairKernel<'a, D> {
    /// The kernel over these packed fields, periodic images, table and h, with the surface fallback's pair rule.
    pub fn new(side: &'a [Packed<D>], per: &'a Periodicity<D>, table: &'a KernelTable, h: f64, blend: FallbackPair) -> Self {
        let phi_is_w = table.phi_is_w_everywhere();
        PairKernel { side, per, table, h, inv_h: 1.0 / h, inv_hd1: 1.0 / h.powi(D as i32 + 1), blend, phi_is_w, wrap: per.is_periodic() }
    }

    /// The smoothing length h.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// w(0) h^{−D}: a particle's own weight in Σ_j w_ij dΩ_j.
    pub fn w0(&self) -> f64 {
        self.table.eval(0.0).w / self.h.powi(D as i32)
    }

    /// θ_ij: min(θ_i, θ_j) (pair-symmetric: the pair forces stay equal and opposite) or θ_i
    /// (each particle sums one operator) (docs/THEORY.md, "The surface fallback's pair
    /// weight").
    #[inline(always)]
    pub fn pair_weight(&self, theta_i: f64, theta_j: f64) -> f64 {
        match self.blend {
            FallbackPair::Min => theta_i.min(theta_j),
            FallbackPair::Particle => theta_i,
        }
    }

    /// The pair (i, j) with ∇φ_ij = ∇w + θ_ij (∇φ_n − ∇w) ([`Self::pair_weight`]).
    #[inline(always)]
    pub fn pair(&self, i: usize, j: usize) -> Pair<D> {
        let (si, sj) = (&self.side[i], &self.side[j]);
        let dx = self.per.displacement_if(self.wrap, &si.pos, &sj.pos);
        let r = dx.norm();
        let re = pair_distance(r, self.h);
        let s = self.inv_hd1 / re;
        if self.phi_is_w {
            // the blend below is ∇w + θ·0: the same bits without it (sums never hold −0)
            let kv = self.table.eval_w(re * self.inv_h);
            let dw_r = kv.dw * s;
            let gw = dx * dw_r;
            return Pair { dx, r, kv, gphi: gw, gw, dw_r, dphi_r: dw_r, vol: sj.vol };
        }
        let kv = self.table.eval(re * self.inv_h);
        let theta = self.pair_weight(si.theta, sj.theta);
        let d = kv.dw + theta * (kv.dphi - kv.dw);
        let (dw_r, dphi_r) = (kv.dw * s, d * s);
        Pair { dx, r, kv, gphi: dx * dphi_r, gw: dx * dw_r, dw_r, dphi_r, vol: sj.vol }
    }

    /// The pair (j, i) from `q`, the pair (i, j): what [`Self::pair`]`(j, i)` gives, bit for
    /// bit, without its square root, division and table reads (r and the kernel values are
    /// the same; r_ji is computed as r_j − r_i, not negated, for the same signed zeros).
    #[inline(always)]
    pub fn mirror(&self, q: &Pair<D>, i: usize, j: usize) -> Pair<D> {
        let (si, sj) = (&self.side[i], &self.side[j]);
        let dx = self.per.displacement_if(self.wrap, &sj.pos, &si.pos);
        if self.phi_is_w {
            let gw = dx * q.dw_r;
            return Pair { dx, gphi: gw, gw, vol: si.vol, ..*q };
        }
        let dphi_r = if self.blend == FallbackPair::Min {
            q.dphi_r
        } else {
            let kv = &q.kv;
            let theta = self.pair_weight(sj.theta, si.theta);
            (kv.dw + theta * (kv.dphi - kv.dw)) * (self.inv_hd1 / pair_distance(q.r, self.h))
        };
        Pair { dx, gphi: dx * dphi_r, gw: dx * q.dw_r, dphi_r, vol: si.vol, ..*q }
    }
}
