//! The power balance of ch. 7 and the accessible power (8.1).

use crate::particles::Vector;
use crate::world::World;

/// The power balance of ch. 7 over a set of fluid particles (W per metre of depth in 2D).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerBalance {
    /// P_bf (7.24): Σ m_i b·u_i, b = gravity + body force
    pub body: f64,
    /// P_nf (7.25): the power of the normal (pressure) stresses
    pub normal: f64,
    /// P_vf (7.26): the power of the viscous stresses
    pub viscous: f64,
    /// P_hf (7.27), read as Σ V_i (dp/dt)_diffusion of (5.30) (zero without its L terms)
    pub heat: f64,
    /// P_Ω (7.21): −2μ Σ V_i (∇·Ω)_i·u_i
    pub rotation: f64,
    /// P_ω (7.22): −2μ Σ V_i ½|ω_i|²
    pub enstrophy: f64,
    /// P_fs (7.20) as the remainder P_vf − P_Ω − P_ω of (7.19)
    pub surface: f64,
    /// Σ ½ m |u|² of the set (J)
    pub kinetic: f64,
}

impl PowerBalance {
    /// P_in (7.8) = P_bf + P_nf + P_vf + P_hf.
    pub fn total(&self) -> f64 {
        self.body + self.normal + self.viscous + self.heat
    }
}

/// The power balance (7.24)–(7.27), (7.19)–(7.22) over the fluid particles i with
/// `only_psi` false, or over those marked ψ (the control volume Ω_b of 8.3.3) with true.
///
/// The double sums run over every non-dry neighbour j of i, fluid or boundary, with the
/// run's ∇φ_ij (as G and D use it), dΩ = m/ρ, and a boundary particle's own (wall)
/// velocity: inside the set the pair terms cancel (they are symmetric in i, j times the
/// antisymmetric ∇φ_ij), so P_nf and P_vf are the power of the stresses across the set's
/// boundary, discretely. (∇·Ω)_i = Σ_j (Ω_j − Ω_i)·∇φ_ij dΩ_j over the fluid, with
/// Ω = ½(∇u − ∇uᵀ) of the last evaluation and (∇·Ω)_a = ∂_b Ω_ab (= ½∇²u for a
/// solenoidal u, which makes (7.17) an identity). docs/THEORY.md, "Power balance".
pub fn power_balance<const D: usize>(world: &World<D>, only_psi: bool) -> PowerBalance {
    use rayon::prelude::*;
    let pt = &world.state.particles;
    let (rc, packed) = (&world.rates.continuity, world.packed());
    let ctx = world.pair_kernel();
    let body = world.forcing.at(world.eval_time);
    let mu = world.scheme.rho0 * world.scheme.viscosity.map_or(0.0, |v| v.nu);
    let grad_u = world.velocity_gradients();
    let omega = |i: usize| (grad_u[i] - grad_u[i].transpose()) * 0.5;
    let per: Vec<[f64; 8]> = (0..pt.len())
        .into_par_iter()
        .map(|i| {
            if !pt.kind[i].is_fluid() || (only_psi && !pt.psi[i]) {
                return [0.0; 8];
            }
            let (rho_i, rs_i, u_i) = (pt.rho[i], pt.rho_s[i], pt.vel[i]);
            let vol_i = pt.mass[i] / rho_i;
            let (mut nf, mut vf) = (0.0, 0.0);
            let mut div_omega = Vector::<D>::zeros();
            let om_i = omega(i);
            let su_i = rc[i].sigma * u_i;
            for &j in world.neighbours.of(i) {
                let j = j as usize;
                if pt.dry[j] {
                    continue;
                }
                let q = ctx.pair(i, j);
                let (rho_j, rs_j, u_j) = (pt.rho[j], pt.rho_s[j], pt.vel[j]);
                // (7.25), (7.26), with p/ρ as G(p|φ) (5.20) takes it (max(p, 0)/ρ under
                // `pressure.clamp_tension`): the power of the force the momentum equation applies
                let pu = u_i * (packed[i].p_rho * rs_j) + u_j * (packed[j].p_rho * rs_i);
                nf -= vol_i * q.vol * pu.dot(&q.gphi);
                let su = su_i * (rs_j / rho_i) + (rc[j].sigma * u_j) * (rs_i / rho_j);
                vf += vol_i * q.vol * su.dot(&q.gphi);
                if pt.kind[j].is_fluid() {
                    div_omega += (omega(j) - om_i) * q.gphi * q.vol;
                }
            }
            let g = &grad_u[i];
            let w2: f64 = (0..D).flat_map(|a| (0..D).map(move |b| (a, b))).map(|(a, b)| g[(a, b)] * g[(a, b)] - g[(a, b)] * g[(b, a)]).sum();
            [
                pt.mass[i] * body.dot(&u_i),
                nf,
                vf,
                vol_i * rc[i].dp_diffusion,
                -2.0 * mu * vol_i * div_omega.dot(&u_i),
                -mu * vol_i * w2, // (7.12): |ω|² = ∇u:∇u − ∇u:∇uᵀ
                0.0,
                0.5 * pt.mass[i] * u_i.norm_squared(),
            ]
        })
        .collect();
    // serial sum in particle order: the same for every thread count
    let mut t = [0.0; 8];
    for v in &per {
        for k in 0..8 {
            t[k] += v[k];
        }
    }
    PowerBalance {
        body: t[0],
        normal: t[1],
        viscous: t[2],
        heat: t[3],
        rotation: t[4],
        enstrophy: t[5],
        surface: t[2] - t[4] - t[5],
        kinetic: t[7],
    }
}

/// The accessible power (8.1) P = ½ ρ0 S |ū|³ of the water inside the box [lo, hi] now,
/// ū the mass-weighted mean horizontal velocity there (0 with no water inside).
pub fn accessible_power<const D: usize>(world: &World<D>, lo: &[f64], hi: &[f64], swept: f64) -> f64 {
    let pt = &world.state.particles;
    let (mut m, mut mu) = (0.0, 0.0);
    for i in 0..pt.len() {
        if pt.kind[i].is_fluid() && (0..D).all(|k| pt.pos[i][k] >= lo[k] && pt.pos[i][k] <= hi[k]) {
            m += pt.mass[i];
            mu += pt.mass[i] * pt.vel[i][0];
        }
    }
    if m > 0.0 {
        0.5 * world.scheme.rho0 * swept * (mu / m).abs().powi(3)
    } else {
        0.0
    }
}

