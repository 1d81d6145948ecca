//! The de-filtering integral transforms (5.20)–(5.23) as particle sums with dΩ_j = m_j/ρ_j,
//! ∇φ_ij = ∇_i φ_h(r_i − r_j), and the SPH-i equations [4]–[6] (5.29)–(5.31).

use crate::boundary::wall_force;
use crate::params::{Divergence, FallbackPair, PressureModel};
use crate::particles::{Kind, Vector};
use crate::world::{Matrix, World};
use crate::kernel_table::{pair_distance, KernelTable, KernelValues};
use crate::neighbours::Periodicity;
use crate::particles::Particles;
use rayon::prelude::*;

/// One interacting pair (i, j): r_ij = r_i − r_j, kernel values, ∇_i φ_ij (or ∇_i w_ij for
/// particles using the φ_0 fallback) and dΩ_j = m_j/ρ_j.
pub(crate) struct Pair<const D: usize> {
    pub dx: Vector<D>,
    pub r: f64,
    pub kv: KernelValues,
    pub gphi: Vector<D>,
    /// ∇_i w_ij
    pub gw: Vector<D>,
    /// dw/dr / r = ∇_i w_ij · r̂ / r, so that ∇_i w_ij = r_ij × this
    pub dw_r: f64,
    pub vol: f64,
}

/// What the DIT passes read of a particle, packed together: a neighbour costs two cache
/// lines instead of one per field (the passes are bound by memory access, docs/BENCHMARKS.md).
/// Refreshed by [`pack`] once the FIT has run.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Side<const D: usize> {
    pub pos: Vector<D>,
    pub vel: Vector<D>,
    pub vel_s: Vector<D>,
    pub rho: f64,
    pub rho_s: f64,
    pub p: f64,
    pub p_s: f64,
    /// dΩ = m/ρ
    pub vol: f64,
    pub mass: f64,
    /// p/ρ as G(p|φ) (5.20) uses it (with `pressure.clamp_tension`, max(p, 0)/ρ)
    pub p_rho: f64,
    /// weight θ of φ_n: 1 with a full support, 0 below the fallback completeness, linear
    /// over [fallback, fallback + ramp]
    pub theta: f64,
    pub kind: Kind,
    pub dry: bool,
}

impl<const D: usize> Default for Side<D> {
    fn default() -> Self {
        let z = Vector::<D>::zeros();
        Side { pos: z, vel: z, vel_s: z, rho: 0.0, rho_s: 0.0, p: 0.0, p_s: 0.0, vol: 0.0, mass: 0.0, p_rho: 0.0, theta: 1.0, kind: Kind::Fluid, dry: false }
    }
}

/// Pack the particles' current fields (after the FIT) for the DIT passes.
pub(crate) fn pack<const D: usize>(world: &mut World<D>) {
    let (pt, vol, fallback, clamp) = (&world.particles, &world.vol, world.params.surface_fallback, world.params.clamp_tension);
    world.side.resize(pt.len(), Side::default());
    world.side.par_iter_mut().enumerate().for_each(|(i, s)| {
        let theta = if fallback <= 0.0 { 1.0 } else { ((pt.completeness[i] - fallback) / FALLBACK_RAMP).clamp(0.0, 1.0) };
        *s = Side {
            pos: pt.pos[i],
            vel: pt.vel[i],
            vel_s: pt.vel_s[i],
            rho: pt.rho[i],
            rho_s: pt.rho_s[i],
            p: pt.p[i],
            p_s: pt.p_s[i],
            vol: vol[i],
            mass: pt.mass[i],
            p_rho: if clamp { pt.p[i].max(0.0) } else { pt.p[i] } / pt.rho[i],
            theta,
            kind: pt.kind[i],
            dry: pt.dry[i],
        };
    });
}

/// What every pair evaluation needs.
pub(crate) struct Ctx<'a, const D: usize> {
    side: &'a [Side<D>],
    per: &'a Periodicity<D>,
    table: &'a KernelTable,
    h: f64,
    inv_h: f64,
    inv_hd1: f64,
    fallback_pair: FallbackPair,
}

/// Width of the completeness ramp over which a pair's gradient blends from ∇φ_n to ∇w.
const FALLBACK_RAMP: f64 = 0.05;

impl<'a, const D: usize> Ctx<'a, D> {
    /// The context of a world's current state.
    /// (Needs the packed fields of a prior [`World::evaluate`].)
    pub(crate) fn of(world: &'a World<D>) -> Self {
        Self::new(&world.side, &world.periodic, &world.table, &world.params)
    }

    /// The same from the world's parts (while another part is borrowed mutably).
    pub(crate) fn new(side: &'a [Side<D>], per: &'a Periodicity<D>, table: &'a KernelTable, prm: &crate::params::Params<D>) -> Self {
        let h = prm.h;
        Ctx { side, per, table, h, inv_h: 1.0 / h, inv_hd1: 1.0 / h.powi(D as i32 + 1), fallback_pair: prm.fallback_pair }
    }

    /// The pair (i, j) with ∇φ_ij = ∇w + θ_ij (∇φ_n − ∇w): θ_ij = min(θ_i, θ_j) by default,
    /// the same gradient for (i, j) and (j, i), so the pair forces stay equal and opposite
    /// where particles near the surface fall back to φ_0; or θ_i, so that a particle with a
    /// full support (θ = 1) sums ∇φ_n alone ([`FallbackPair`]).
    #[inline(always)]
    pub(crate) fn pair(&self, i: usize, j: usize) -> Pair<D> {
        let (si, sj) = (&self.side[i], &self.side[j]);
        let dx = self.per.displacement(&si.pos, &sj.pos);
        let r = dx.norm();
        let re = pair_distance(r, self.h);
        let kv = self.table.eval(re * self.inv_h);
        let theta = match self.fallback_pair {
            FallbackPair::Min => si.theta.min(sj.theta),
            FallbackPair::Particle => si.theta,
        };
        let d = kv.dw + theta * (kv.dphi - kv.dw);
        let s = self.inv_hd1 / re;
        let dw_r = kv.dw * s;
        Pair { dx, r, kv, gphi: dx * (d * s), gw: dx * dw_r, dw_r, vol: sj.vol }
    }
}

/// The Smagorinsky eddy viscosity ν_t = (C_s Δx)² |S|, |S| = √(2 S:S), S the strain rate of
/// ∇u, of the explicit-LES baseline (Dalrymple & Rogers 2006); 0 unless
/// `viscosity.smagorinsky` is set.
pub fn eddy_viscosity<const D: usize>(prm: &crate::params::Params<D>, grad_u: &Matrix<D>) -> f64 {
    if prm.smagorinsky <= 0.0 {
        return 0.0;
    }
    let s = (grad_u + grad_u.transpose()) * 0.5;
    (prm.smagorinsky * prm.dx).powi(2) * (2.0 * s.component_mul(&s).sum()).sqrt()
}

/// What both passes read: the parameters, the particles and the pair evaluation.
struct Pass<'a, const D: usize> {
    prm: &'a crate::params::Params<D>,
    pt: &'a Particles<D>,
    side: &'a [Side<D>],
    ctx: Ctx<'a, D>,
    /// the diffusion terms of (5.30) are on
    diffusion: bool,
    /// hydrostatic part taken out of the diffusion terms (ρ0, or 0)
    hydro: f64,
    /// σ ≢ 0 (a viscosity is set): D(μ,σ|φ) is summed
    viscous: bool,
    /// w(0), the scale of the boundary force's w_rel
    w0: f64,
    /// 1/c²
    inv_c2: f64,
    body: Vector<D>,
}

impl<'a, const D: usize> Pass<'a, D> {
    /// From the world's parts (its rates are borrowed mutably meanwhile).
    fn new(prm: &'a crate::params::Params<D>, pt: &'a Particles<D>, side: &'a [Side<D>], per: &'a Periodicity<D>, table: &'a KernelTable, eval_time: f64) -> Self {
        Pass {
            prm,
            pt,
            side,
            ctx: Ctx::new(side, per, table, prm),
            diffusion: prm.pressure == PressureModel::Equation && prm.pressure_diffusion && prm.alpha > 0.0,
            // hydrostatic differences p^H_i − p^H_j = ρ0 g·r_ij and ρ^H_i − ρ^H_j = that / c²
            // (Fourtakas et al. 2019): the diffusion sees only the departure from rest
            hydro: if prm.hydrostatic_diffusion { prm.rho0 } else { 0.0 },
            viscous: !inviscid(prm),
            w0: table.eval(0.0).w,
            inv_c2: 1.0 / (prm.c * prm.c),
            body: prm.gravity + prm.body_force_at(eval_time),
        }
    }
}

/// No viscosity, so σ ≡ 0 and the momentum pass needs nothing from pass A: the two run as
/// one loop over the pairs (`World::evaluate`).
pub fn inviscid<const D: usize>(prm: &crate::params::Params<D>) -> bool {
    prm.nu <= 0.0 && prm.smagorinsky <= 0.0
}

/// Pass A's sums for one fluid particle i: D(u|φ) (5.21), ∇u, L(κ,p|φ) and L(1/ρ,ρ|φ)
/// (5.23), δ-SPH.
struct ContinuitySums<const D: usize> {
    rho_i: f64,
    p_i: f64,
    rs_i: f64,
    ps_i: f64,
    kap_i: f64,
    kaps_i: f64,
    s_div: f64,
    s_grad: Matrix<D>,
    l_kp: f64,
    l_rho: f64,
    delta: f64,
}

/// Pass A's results for one particle.
struct ContinuityOut<'o, const D: usize> {
    drho: &'o mut f64,
    dp: &'o mut f64,
    div: &'o mut f64,
    grad: &'o mut Matrix<D>,
    sigma: &'o mut Matrix<D>,
    dp_diff: &'o mut f64,
}

impl<const D: usize> ContinuitySums<D> {
    #[inline(always)]
    fn new(ps: &Pass<D>, i: usize) -> Self {
        let si = &ps.side[i];
        let prm = ps.prm;
        let (rho_i, p_i, rs_i, ps_i) = (si.rho, si.p, si.rho_s, si.p_s);
        ContinuitySums {
            rho_i,
            p_i,
            rs_i,
            ps_i,
            kap_i: 1.0 / prm.bulk_modulus(p_i),
            kaps_i: 1.0 / prm.bulk_modulus(ps_i),
            s_div: 0.0,
            s_grad: Matrix::<D>::zeros(),
            l_kp: 0.0,
            l_rho: 0.0,
            delta: 0.0,
        }
    }

    /// The pair (i, j), j not dry.
    #[inline(always)]
    fn pair(&mut self, ps: &Pass<D>, i: usize, j: usize, q: &Pair<D>) {
        let (si, sj) = (&ps.side[i], &ps.side[j]);
        let prm = ps.prm;
        let Pair { dx, r: rr, gphi, dw_r, vol, .. } = *q;
        let rho_i = self.rho_i;
        let boundary = sj.kind.is_boundary();
        if prm.density_diffusion > 0.0 && !boundary {
            // Molteni & Colagrossi (2009): 2 (ρ_j − ρ_i) r_ji·∇_i w_ij / r² dΩ_j, and
            // r_ji·∇_i w_ij / r² = −(dw/dr)/r
            let drho_h = ps.hydro * prm.gravity.dot(&dx) * ps.inv_c2;
            self.delta += 2.0 * (sj.rho - rho_i + drho_h) * -dw_r * vol;
        }
        // (5.21): ũ_j of a wall is the wall's own velocity; ∇u uses the no-slip ghost.
        // `sph.divergence = "defiltered"` takes u_j for ũ_j (energy-conserving with (5.20))
        let u_div = if boundary || prm.divergence == Divergence::Defiltered { sj.vel } else { sj.vel_s };
        let u_grad = sj.vel_s;
        self.s_div += sj.rho_s * (si.vel - u_div).dot(&gphi) * vol;
        self.s_grad += (si.vel - u_grad) * gphi.transpose() * (sj.rho_s * vol);
        if ps.diffusion {
            let (p_i, ps_i, rs_i, kap_i, kaps_i) = (self.p_i, self.ps_i, self.rs_i, self.kap_i, self.kaps_i);
            // (5.23) with ⟨κ⟩ ≈ κ(⟨p⟩) and ⟨1/ρ⟩ ≈ 1/⟨ρ⟩ (docs/THEORY.md)
            let f = dx.dot(&gphi) / (rr * rr) * vol;
            let kap_j = 1.0 / prm.bulk_modulus(sj.p);
            let kaps_j = 1.0 / prm.bulk_modulus(sj.p_s);
            let dp_h = ps.hydro * prm.gravity.dot(&dx);
            // ρ^H difference from the same p^H difference: dρ/ρ = κ dp
            let drho_h = dp_h * 0.5 * (rho_i + sj.rho) * 0.5 * (kap_i + kap_j);
            self.l_kp += 0.5 * ((kaps_i + kaps_j) * (p_i - sj.p - dp_h) + (kap_i + kap_j) * (ps_i - sj.p_s - dp_h)) * f;
            self.l_rho += 0.5
                * ((1.0 / rs_i + 1.0 / sj.rho_s) * (rho_i - sj.rho - drho_h)
                    + (1.0 / rho_i + 1.0 / sj.rho) * (rs_i - sj.rho_s - drho_h))
                * f;
        }
    }

    /// (5.29), (5.30), (2.10) from the sums.
    #[inline(always)]
    fn finish(self, ps: &Pass<D>, o: ContinuityOut<D>) {
        let prm = ps.prm;
        let rho_i = self.rho_i;
        *o.div = -self.s_div / rho_i;
        *o.grad = -self.s_grad / rho_i;
        *o.drho = -rho_i * *o.div + prm.density_diffusion * prm.h * prm.c * self.delta; // (5.29) [+ δ-SPH]
        *o.dp_diff = 0.0;
        *o.dp = if prm.pressure == PressureModel::Equation {
            // (5.30): κ_s dp/dt = −D(u) + γ α L(κ_s, p) − α L(1/ρ, ρ)
            let mut rhs = -*o.div;
            if ps.diffusion {
                let l = prm.heat_ratio * prm.alpha * self.l_kp - prm.alpha * self.l_rho;
                rhs += l;
                *o.dp_diff = prm.bulk_modulus(self.p_i) * l;
            }
            prm.bulk_modulus(self.p_i) * rhs
        } else {
            0.0
        };
        // (2.10): σ = μ(∇u + ∇uᵀ) − ⅔ μ (∇·u) 1
        let grad = &*o.grad;
        let mu = (prm.nu + eddy_viscosity(prm, grad)) * rho_i;
        *o.sigma = (grad + grad.transpose()) * mu - Matrix::<D>::identity() * (2.0 / 3.0 * mu * grad.trace());
    }

    /// A particle that is not fluid has no rates.
    fn zero(o: ContinuityOut<D>) {
        (*o.drho, *o.dp, *o.div, *o.dp_diff) = (0.0, 0.0, 0.0, 0.0);
        *o.grad = Matrix::<D>::zeros();
        *o.sigma = Matrix::<D>::zeros();
    }
}

/// Pass B's sums for one fluid particle i: G(p|φ) (5.20), D(μ,σ|φ) (5.22), artificial
/// viscosity, the boundary force, and the moving boundaries' force and power on i.
struct MomentumSums<const D: usize> {
    rho_i: f64,
    rs_i: f64,
    m_i: f64,
    g: Vector<D>,
    ds: Vector<D>,
    a_av: Vector<D>,
    f_wall: Vector<D>,
    fp: Vector<D>,
    pp: f64,
}

/// Pass B's results for one particle.
struct MomentumOut<'o, const D: usize> {
    acc: &'o mut Vector<D>,
    fw: &'o mut Vector<D>,
    fp: &'o mut Vector<D>,
    pp: &'o mut f64,
}

impl<const D: usize> MomentumSums<D> {
    #[inline(always)]
    fn new(ps: &Pass<D>, i: usize) -> Self {
        let si = &ps.side[i];
        let z = Vector::<D>::zeros();
        MomentumSums { rho_i: si.rho, rs_i: si.rho_s, m_i: si.mass, g: z, ds: z, a_av: z, f_wall: z, fp: z, pp: 0.0 }
    }

    /// A dry boundary particle j only repels.
    #[inline(always)]
    fn dry_pair(&mut self, ps: &Pass<D>, i: usize, j: usize, q: &Pair<D>) {
        let (si, sj) = (&ps.side[i], &ps.side[j]);
        let f = wall_force(&ps.prm.wall, &q.dx, q.r, &(si.vel - sj.vel), &ps.pt.normal[j], self.m_i, sj.mass, q.kv.w / ps.w0);
        self.f_wall += f;
        if sj.kind == Kind::MovingBoundary {
            self.fp += f;
            self.pp += f.dot(&sj.vel);
        }
    }

    /// The pair (i, j), j not dry; `sigma` is pass A's σ (unread when inviscid).
    #[inline(always)]
    fn pair(&mut self, ps: &Pass<D>, sigma: &[Matrix<D>], i: usize, j: usize, q: &Pair<D>) {
        let (si, sj) = (&ps.side[i], &ps.side[j]);
        let prm = ps.prm;
        let h = prm.h;
        let Pair { dx, r: rr, kv, gphi, gw, vol, .. } = *q;
        let (rho_i, rs_i, m_i) = (self.rho_i, self.rs_i, self.m_i);
        let moving = sj.kind == Kind::MovingBoundary;
        let (rho_j, rs_j) = (sj.rho, sj.rho_s);
        // (5.20)
        let g_ij = gphi * ((si.p_rho * rs_j + sj.p_rho * rs_i) * vol);
        // (5.22); a boundary particle carries the fluid's stress continued into the wall
        let ds_ij = if ps.viscous { (sigma[i] * (rs_j / rho_i) + sigma[j] * (rs_i / rho_j)) * gphi * vol } else { Vector::<D>::zeros() };
        let mut av_ij = Vector::<D>::zeros();
        let du = si.vel - sj.vel;
        let av = prm.artificial_viscosity;
        if av > 0.0 && (prm.artificial_walls || sj.kind.is_fluid()) {
            let vr = du.dot(&dx);
            if vr < 0.0 || prm.artificial_all_pairs {
                // Monaghan (1992) with ∇w, which is monotone: always dissipative (Π ∝ −u_ij·r_ij,
                // so receding pairs lose energy too when they are included)
                let mu = h * vr / (rr * rr + 0.01 * h * h);
                let pi = -av * prm.c * mu / (0.5 * (rho_i + rho_j));
                av_ij = -gw * (sj.mass * pi);
            }
        }
        let mut fw_ij = Vector::<D>::zeros();
        if sj.kind.is_boundary() {
            fw_ij = wall_force(&prm.wall, &dx, rr, &du, &ps.pt.normal[j], m_i, sj.mass, kv.w / ps.w0);
        }
        if moving {
            // the whole force of this moving boundary particle on i: its power F·u_j is
            // what a paddle delivers to the water
            let f = ((ds_ij - g_ij) / rho_i + av_ij) * m_i + fw_ij;
            self.fp += f;
            self.pp += f.dot(&sj.vel);
        }
        self.g += g_ij;
        self.ds += ds_ij;
        self.a_av += av_ij;
        self.f_wall += fw_ij;
    }

    /// ρ du/dt = −G(p|φ) + D(μ,σ|φ) + ρ (g + body force) + boundary force (+ AV).
    #[inline(always)]
    fn finish(self, ps: &Pass<D>, o: MomentumOut<D>) {
        *o.fw = self.f_wall;
        *o.fp = self.fp;
        *o.pp = self.pp;
        *o.acc = (self.ds - self.g) / self.rho_i + ps.body + self.a_av + self.f_wall / self.m_i;
    }

    fn zero(o: MomentumOut<D>) {
        *o.acc = Vector::<D>::zeros();
        *o.fw = Vector::<D>::zeros();
        *o.fp = Vector::<D>::zeros();
        *o.pp = 0.0;
    }
}

/// Pass A: D(u|φ) (5.21), ∇u, σ (2.10), the continuity equation (5.29) and the pressure
/// equation (5.30) with L(κ,p|φ) and L(1/ρ,ρ|φ) (5.23); then the walls' σ.
pub fn continuity_and_pressure<const D: usize>(world: &mut World<D>) {
    {
        let ps = Pass::new(&world.params, &world.particles, &world.side, &world.periodic, &world.table, world.eval_time);
        let (pt, nl) = (ps.pt, &world.neighbours);
        let r = &mut world.rates;
        r.drho
            .par_iter_mut()
            .zip(r.dp.par_iter_mut())
            .zip(r.div_u.par_iter_mut().zip(r.grad_u.par_iter_mut()))
            .zip(r.sigma.par_iter_mut().zip(r.dp_diffusion.par_iter_mut()))
            .enumerate()
            .for_each(|(i, (((drho, dp), (div, grad)), (sigma, dp_diff)))| {
                let o = ContinuityOut { drho, dp, div, grad, sigma, dp_diff };
                if !pt.kind[i].is_fluid() {
                    return ContinuitySums::zero(o);
                }
                let mut a = ContinuitySums::new(&ps, i);
                for &j in nl.of(i) {
                    let j = j as usize;
                    if !ps.side[j].dry {
                        a.pair(&ps, i, j, &ps.ctx.pair(i, j));
                    }
                }
                a.finish(&ps, o);
            });
    }
    wall_stress(world);
}

/// The walls' σ: the fluid's continued into the wall, a Shepard average over the fluid
/// neighbours (as the wall pressure is). Without it D(μ,σ|φ) (5.22) next to a wall is the
/// one-sided sum σ_i Σ_fluid ∇φ dΩ, a spurious force ∝ σ/h along the wall that feeds the
/// shear it comes from (a channel flow then accelerates forwards at one wall and
/// backwards at the other; docs/THEORY.md, "Walls").
fn wall_stress<const D: usize>(world: &mut World<D>) {
    if inviscid(&world.params) {
        return; // σ ≡ 0, walls included (pass A zeroes them)
    }
    let h = world.params.h;
    let (pt, per, table, nl) = (&world.particles, &world.periodic, &world.table, &world.neighbours);
    let r = &mut world.rates;
    let sigma = &r.sigma;
    r.sigma_wall.par_iter_mut().enumerate().for_each(|(i, sw)| {
        *sw = Matrix::<D>::zeros();
        if !pt.kind[i].is_boundary() || pt.dry[i] {
            return;
        }
        let mut wsum = 0.0;
        for &j in nl.of(i) {
            let j = j as usize;
            if pt.kind[j].is_fluid() {
                let w = table.eval(per.displacement(&pt.pos[i], &pt.pos[j]).norm() / h).w;
                *sw += sigma[j] * w;
                wsum += w;
            }
        }
        if wsum > 0.0 {
            *sw /= wsum;
        }
    });
    for i in 0..pt.len() {
        if pt.kind[i].is_boundary() {
            r.sigma[i] = r.sigma_wall[i];
        }
    }
}

/// Pass B: the momentum equation (5.31) without the stray G(σ|φ):
/// ρ du/dt = −G(p|φ) + D(μ,σ|φ) + ρ (g + body force), plus the wall force and optional artificial viscosity.
pub fn momentum<const D: usize>(world: &mut World<D>) {
    let ps = Pass::new(&world.params, &world.particles, &world.side, &world.periodic, &world.table, world.eval_time);
    let (pt, nl) = (ps.pt, &world.neighbours);
    let r = &mut world.rates;
    let sigma = &r.sigma;
    r.acc
        .par_iter_mut()
        .zip(r.wall_force.par_iter_mut())
        .zip(r.paddle_force.par_iter_mut().zip(r.paddle_power.par_iter_mut()))
        .enumerate()
        .for_each(|(i, ((acc, fw), (fp, pp)))| {
            let o = MomentumOut { acc, fw, fp, pp };
            if !pt.kind[i].is_fluid() {
                return MomentumSums::zero(o);
            }
            let mut b = MomentumSums::new(&ps, i);
            for &j in nl.of(i) {
                let j = j as usize;
                let q = ps.ctx.pair(i, j);
                if ps.side[j].dry {
                    b.dry_pair(&ps, i, j, &q);
                } else {
                    b.pair(&ps, sigma, i, j, &q);
                }
            }
            b.finish(&ps, o);
        });
}

/// Passes A and B in one loop over the pairs, for an inviscid case (σ ≡ 0, so B reads
/// nothing A writes): each pair is evaluated once, and every sum runs in the same order
/// as in the two passes, so the results are the same bit for bit.
pub fn continuity_and_momentum<const D: usize>(world: &mut World<D>) {
    debug_assert!(inviscid(&world.params));
    let ps = Pass::new(&world.params, &world.particles, &world.side, &world.periodic, &world.table, world.eval_time);
    let (pt, nl) = (ps.pt, &world.neighbours);
    let r = &mut world.rates;
    let none: &[Matrix<D>] = &[];
    r.drho
        .par_iter_mut()
        .zip(r.dp.par_iter_mut())
        .zip(r.div_u.par_iter_mut().zip(r.grad_u.par_iter_mut()))
        .zip(r.sigma.par_iter_mut().zip(r.dp_diffusion.par_iter_mut()))
        .zip(
            r.acc
                .par_iter_mut()
                .zip(r.wall_force.par_iter_mut())
                .zip(r.paddle_force.par_iter_mut().zip(r.paddle_power.par_iter_mut())),
        )
        .enumerate()
        .for_each(|(i, ((((drho, dp), (div, grad)), (sigma, dp_diff)), ((acc, fw), (fp, pp))))| {
            let oa = ContinuityOut { drho, dp, div, grad, sigma, dp_diff };
            let ob = MomentumOut { acc, fw, fp, pp };
            if !pt.kind[i].is_fluid() {
                ContinuitySums::zero(oa);
                return MomentumSums::zero(ob);
            }
            let mut a = ContinuitySums::new(&ps, i);
            let mut b = MomentumSums::new(&ps, i);
            for &j in nl.of(i) {
                let j = j as usize;
                let q = ps.ctx.pair(i, j);
                if ps.side[j].dry {
                    b.dry_pair(&ps, i, j, &q);
                } else {
                    a.pair(&ps, i, j, &q);
                    b.pair(&ps, none, i, j, &q);
                }
            }
            a.finish(&ps, oa);
            b.finish(&ps, ob);
        });
}
