//! The de-filtering integral transforms (5.20)–(5.23) as particle sums with dΩ_j = m_j/ρ_j,
//! ∇φ_ij = ∇_i φ_h(r_i − r_j), and the SPH-i equations [4]–[6] (5.29)–(5.31).

use crate::boundary::wall_force;
use crate::params::PressureModel;
use crate::particles::{Kind, Vector};
use crate::world::{Matrix, World};
use crate::kernel_table::{KernelTable, KernelValues};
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
    pub vol: f64,
}

/// What every pair evaluation needs.
pub(crate) struct Ctx<'a, const D: usize> {
    pt: &'a Particles<D>,
    /// dΩ = m/ρ of every particle at this evaluation
    vol: &'a [f64],
    per: &'a Periodicity<D>,
    table: &'a KernelTable,
    inv_h: f64,
    inv_hd1: f64,
    /// `sph.surface_fallback`: completeness below which a particle's pairs use ∇w
    fallback: f64,
}

/// Width of the completeness ramp over which a pair's gradient blends from ∇φ_n to ∇w.
const FALLBACK_RAMP: f64 = 0.05;

impl<'a, const D: usize> Ctx<'a, D> {
    /// The context of a world's current state.
    /// (Needs the volumes of a prior [`World::evaluate`].)
    pub(crate) fn of(world: &'a World<D>) -> Self {
        Self::new(&world.particles, &world.vol, &world.periodic, &world.table, &world.params)
    }

    /// The same from the world's parts (while another part is borrowed mutably).
    pub(crate) fn new(pt: &'a Particles<D>, vol: &'a [f64], per: &'a Periodicity<D>, table: &'a KernelTable, prm: &crate::params::Params<D>) -> Self {
        let h = prm.h;
        Ctx { pt, vol, per, table, inv_h: 1.0 / h, inv_hd1: 1.0 / h.powi(D as i32 + 1), fallback: prm.surface_fallback }
    }

    /// Weight θ of φ_n for particle i: 1 with a full support, 0 below the fallback
    /// completeness, linear over [fallback, fallback + ramp].
    #[inline(always)]
    fn theta(&self, i: usize) -> f64 {
        if self.fallback <= 0.0 {
            return 1.0;
        }
        ((self.pt.completeness[i] - self.fallback) / FALLBACK_RAMP).clamp(0.0, 1.0)
    }

    /// The pair (i, j) with ∇φ_ij = ∇w + θ_ij (∇φ_n − ∇w), θ_ij = min(θ_i, θ_j): the same
    /// gradient for (i, j) and (j, i), so the pair forces stay equal and opposite where
    /// particles near the surface fall back to φ_0.
    #[inline(always)]
    pub(crate) fn pair(&self, i: usize, j: usize) -> Pair<D> {
        let dx = self.per.displacement(&self.pt.pos[i], &self.pt.pos[j]);
        let r = dx.norm();
        let kv = self.table.eval(r * self.inv_h);
        let theta = self.theta(i).min(self.theta(j));
        let d = kv.dw + theta * (kv.dphi - kv.dw);
        let s = self.inv_hd1 / r;
        Pair { dx, r, kv, gphi: dx * (d * s), gw: dx * (kv.dw * s), vol: self.vol[j] }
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

/// Pass A: D(u|φ) (5.21), ∇u, σ (2.10), the continuity equation (5.29) and the pressure
/// equation (5.30) with L(κ,p|φ) and L(1/ρ,ρ|φ) (5.23).
pub fn continuity_and_pressure<const D: usize>(world: &mut World<D>) {
    let prm = &world.params;
    let nl = &world.neighbours;
    let pt = &world.particles;
    let ctx = Ctx::new(pt, &world.vol, &world.periodic, &world.table, prm);
    let diffusion = prm.pressure == PressureModel::Equation && prm.pressure_diffusion && prm.alpha > 0.0;
    let r = &mut world.rates;
    r.drho
        .par_iter_mut()
        .zip(r.dp.par_iter_mut())
        .zip(r.div_u.par_iter_mut().zip(r.grad_u.par_iter_mut()))
        .zip(r.sigma.par_iter_mut().zip(r.dp_diffusion.par_iter_mut()))
        .enumerate()
        .for_each(|(i, (((drho, dp), (div, grad)), (sigma, dp_diff)))| {
            *dp_diff = 0.0;
            if !pt.kind[i].is_fluid() {
                *drho = 0.0;
                *dp = 0.0;
                *div = 0.0;
                *grad = Matrix::<D>::zeros();
                *sigma = Matrix::<D>::zeros();
                return;
            }
            let (rho_i, p_i, rs_i, ps_i) = (pt.rho[i], pt.p[i], pt.rho_s[i], pt.p_s[i]);
            let kap_i = 1.0 / prm.bulk_modulus(p_i);
            let kaps_i = 1.0 / prm.bulk_modulus(ps_i);
            let mut s_div = 0.0;
            let mut s_grad = Matrix::<D>::zeros();
            let mut l_kp = 0.0;
            let mut l_rho = 0.0;
            let mut delta = 0.0;
            // hydrostatic differences p^H_i − p^H_j = ρ0 g·r_ij and ρ^H_i − ρ^H_j = that / c²
            // (Fourtakas et al. 2019): the diffusion sees only the departure from rest
            let hydro = if prm.hydrostatic_diffusion { prm.rho0 } else { 0.0 };
            for &j in nl.of(i) {
                let j = j as usize;
                if pt.dry[j] {
                    continue;
                }
                let Pair { dx, r: rr, kv, gphi, vol, .. } = ctx.pair(i, j);
                let boundary = pt.kind[j].is_boundary();
                if prm.density_diffusion > 0.0 && !boundary {
                    // Molteni & Colagrossi (2009): r_ji·∇_i w_ij = −r dw/dr
                    let drho_h = hydro * prm.gravity.dot(&dx) / (prm.c * prm.c);
                    delta += 2.0 * (pt.rho[j] - rho_i + drho_h) * (-rr * kv.dw * ctx.inv_hd1) / (rr * rr) * vol;
                }
                // (5.21): ũ_j of a wall is the wall's own velocity; ∇u uses the no-slip ghost
                let u_div = if boundary { pt.vel[j] } else { pt.vel_s[j] };
                let u_grad = pt.vel_s[j];
                s_div += pt.rho_s[j] * (pt.vel[i] - u_div).dot(&gphi) * vol;
                s_grad += (pt.vel[i] - u_grad) * gphi.transpose() * (pt.rho_s[j] * vol);
                if diffusion {
                    // (5.23) with ⟨κ⟩ ≈ κ(⟨p⟩) and ⟨1/ρ⟩ ≈ 1/⟨ρ⟩ (docs/THEORY.md)
                    let f = dx.dot(&gphi) / (rr * rr) * vol;
                    let kap_j = 1.0 / prm.bulk_modulus(pt.p[j]);
                    let kaps_j = 1.0 / prm.bulk_modulus(pt.p_s[j]);
                    let dp_h = hydro * prm.gravity.dot(&dx);
                    // ρ^H difference from the same p^H difference: dρ/ρ = κ dp
                    let drho_h = dp_h * 0.5 * (rho_i + pt.rho[j]) * 0.5 * (kap_i + kap_j);
                    l_kp += 0.5
                        * ((kaps_i + kaps_j) * (p_i - pt.p[j] - dp_h) + (kap_i + kap_j) * (ps_i - pt.p_s[j] - dp_h))
                        * f;
                    l_rho += 0.5
                        * ((1.0 / rs_i + 1.0 / pt.rho_s[j]) * (rho_i - pt.rho[j] - drho_h)
                            + (1.0 / rho_i + 1.0 / pt.rho[j]) * (rs_i - pt.rho_s[j] - drho_h))
                        * f;
                }
            }
            *div = -s_div / rho_i;
            *grad = -s_grad / rho_i;
            *drho = -rho_i * *div + prm.density_diffusion * prm.h * prm.c * delta; // (5.29) [+ δ-SPH]
            *dp = if prm.pressure == PressureModel::Equation {
                // (5.30): κ_s dp/dt = −D(u) + γ α L(κ_s, p) − α L(1/ρ, ρ)
                let mut rhs = -*div;
                if diffusion {
                    let l = prm.heat_ratio * prm.alpha * l_kp - prm.alpha * l_rho;
                    rhs += l;
                    *dp_diff = prm.bulk_modulus(p_i) * l;
                }
                prm.bulk_modulus(p_i) * rhs
            } else {
                0.0
            };
            // (2.10): σ = μ(∇u + ∇uᵀ) − ⅔ μ (∇·u) 1
            let mu = (prm.nu + eddy_viscosity(prm, grad)) * rho_i;
            *sigma = (*grad + grad.transpose()) * mu - Matrix::<D>::identity() * (2.0 / 3.0 * mu * grad.trace());
        });
    wall_stress(world);
}

/// The walls' σ: the fluid's continued into the wall, a Shepard average over the fluid
/// neighbours (as the wall pressure is). Without it D(μ,σ|φ) (5.22) next to a wall is the
/// one-sided sum σ_i Σ_fluid ∇φ dΩ, a spurious force ∝ σ/h along the wall that feeds the
/// shear it comes from (a channel flow then accelerates forwards at one wall and
/// backwards at the other; docs/THEORY.md, "Walls").
fn wall_stress<const D: usize>(world: &mut World<D>) {
    if world.params.nu <= 0.0 && world.params.smagorinsky <= 0.0 {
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
    let prm = &world.params;
    let h = prm.h;
    let w0 = world.table.eval(0.0).w;
    // σ ≡ 0 without a viscosity (pass A writes zeros): skip D(μ,σ|φ)
    let viscous = prm.nu > 0.0 || prm.smagorinsky > 0.0;
    let nl = &world.neighbours;
    let pt = &world.particles;
    let ctx = Ctx::new(pt, &world.vol, &world.periodic, &world.table, prm);
    let av = prm.artificial_viscosity;
    let body = prm.gravity + prm.body_force_at(world.eval_time);
    let r = &mut world.rates;
    let sigma = &r.sigma;
    r.acc
        .par_iter_mut()
        .zip(r.wall_force.par_iter_mut())
        .zip(r.paddle_force.par_iter_mut().zip(r.paddle_power.par_iter_mut()))
        .enumerate()
        .for_each(|(i, ((acc, fw), (fp, pp)))| {
        *fp = Vector::<D>::zeros();
        *pp = 0.0;
        if !pt.kind[i].is_fluid() {
            *acc = Vector::<D>::zeros();
            *fw = Vector::<D>::zeros();
            return;
        }
        let (rho_i, p_i, rs_i, m_i) = (pt.rho[i], pt.p[i], pt.rho_s[i], pt.mass[i]);
        let mut g = Vector::<D>::zeros();
        let mut ds = Vector::<D>::zeros();
        let mut a_av = Vector::<D>::zeros();
        let mut f_wall = Vector::<D>::zeros();
        for &j in nl.of(i) {
            let j = j as usize;
            let Pair { dx, r: rr, kv, gphi, gw, vol } = ctx.pair(i, j);
            let moving = pt.kind[j] == Kind::MovingBoundary;
            if pt.dry[j] {
                // a dry boundary particle only repels
                let f = wall_force(&prm.wall, &dx, rr, &(pt.vel[i] - pt.vel[j]), m_i, pt.mass[j], kv.w / w0);
                f_wall += f;
                if moving {
                    *fp += f;
                    *pp += f.dot(&pt.vel[j]);
                }
                continue;
            }
            let (rho_j, rs_j) = (pt.rho[j], pt.rho_s[j]);
            // (5.20)
            let (pi_g, pj_g) = if prm.clamp_tension { (p_i.max(0.0), pt.p[j].max(0.0)) } else { (p_i, pt.p[j]) };
            let g_ij = gphi * ((pi_g / rho_i * rs_j + pj_g / rho_j * rs_i) * vol);
            // (5.22); a boundary particle carries the fluid's stress continued into the wall
            let ds_ij = if viscous { (sigma[i] * (rs_j / rho_i) + sigma[j] * (rs_i / rho_j)) * gphi * vol } else { Vector::<D>::zeros() };
            let mut av_ij = Vector::<D>::zeros();
            let du = pt.vel[i] - pt.vel[j];
            if av > 0.0 && (prm.artificial_walls || pt.kind[j].is_fluid()) {
                let vr = du.dot(&dx);
                if vr < 0.0 || prm.artificial_all_pairs {
                    // Monaghan (1992) with ∇w, which is monotone: always dissipative (Π ∝ −u_ij·r_ij,
                    // so receding pairs lose energy too when they are included)
                    let mu = h * vr / (rr * rr + 0.01 * h * h);
                    let pi = -av * prm.c * mu / (0.5 * (rho_i + rho_j));
                    av_ij = -gw * (pt.mass[j] * pi);
                }
            }
            let mut fw_ij = Vector::<D>::zeros();
            if pt.kind[j].is_boundary() {
                fw_ij = wall_force(&prm.wall, &dx, rr, &du, m_i, pt.mass[j], kv.w / w0);
            }
            if moving {
                // the whole force of this moving boundary particle on i: its power F·u_j is
                // what a paddle delivers to the water
                let f = ((ds_ij - g_ij) / rho_i + av_ij) * m_i + fw_ij;
                *fp += f;
                *pp += f.dot(&pt.vel[j]);
            }
            g += g_ij;
            ds += ds_ij;
            a_av += av_ij;
            f_wall += fw_ij;
        }
        *fw = f_wall;
        *acc = (ds - g) / rho_i + body + a_av + f_wall / m_i;
    });
}
