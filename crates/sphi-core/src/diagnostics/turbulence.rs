//! Turbulence diagnostics of the filtered fields (thesis 4.1).

use crate::world::World;

/// Per-particle turbulence diagnostics of the filtered fields (thesis 4.1): the SGS tensor,
/// the density-weighted turbulent kinetic energy, the dissipation rate and the vorticity.
/// Computed at output time (they allocate; the time loop itself does not need them).
#[derive(Clone, Debug, Default)]
pub struct Turbulence {
    /// ⟨H_h⟩ (4.15), Pa: the upper triangle row by row, (xx, xy, yy) in 2D (the rest 0),
    /// (xx, xy, xz, yy, yz, zz) in 3D; [`sgs_components`] of them
    pub sgs: Vec<[f64; 6]>,
    /// k̃_h (4.17), m²/s²
    pub tke: Vec<f64>,
    /// ε̃_h (4.18)–(4.19), m²/s³ (W/kg)
    pub dissipation: Vec<f64>,
    /// ω = ∂v/∂x − ∂u/∂y from the last evaluation's ∇u (in 3D |ω|), 1/s
    pub vorticity: Vec<f64>,
}

/// How many of [`Turbulence::sgs`]'s components a D-dimensional run has: D(D+1)/2.
pub const fn sgs_components(d: usize) -> usize {
    d * (d + 1) / 2
}

/// The (a, b), a ≤ b, of the SGS tensor's components, row by row.
fn sgs_pairs<const D: usize>() -> impl Iterator<Item = (usize, usize)> {
    (0..D).flat_map(|a| (a..D).map(move |b| (a, b)))
}

/// Run totals of [`Turbulence`]: Σ m k̃ (J), Σ m ε̃ (W) and the enstrophy power
/// P_ω = −2μ ∫ ½|ω|² dV (7.22) (W), per metre of depth in 2D.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TurbulenceTotals {
    /// Σ m k̃ over the fluid (J)
    pub tke: f64,
    /// Σ m ε̃ over the fluid (W)
    pub dissipation: f64,
    /// P_ω (7.22) = −2μ Σ V ½|ω|² (W)
    pub enstrophy_power: f64,
}

/// The diagnostics for every particle (zero for boundary particles).
///
/// (4.15) ⟨H⟩_i = Σ_j ρ_j (u_j − ũ_i)⊗(u_j − ũ_i) w_ij dΩ_j over the fluid (self included);
/// (4.17) ρ̃_i k̃_i = ½ tr ⟨H⟩_i;
/// (4.19) s_j = −½ Σ_l ν (ρ̃_l/ρ_j + ρ̃_l/ρ_l) |ũ_j − u_l|² (r_jl·∇φ_jl)/r_jl² dΩ_l, the
/// small-scale dissipation function at each particle (the ½ is not in the thesis: without
/// it a simple shear u = γy gives 2νγ², twice the dissipation νγ²; docs/THEORY.md), with φ = φ_n of the run and ν the
/// physical viscosity (plus the eddy viscosity of an LES run, `nu_t`);
/// (4.18) ρ̃_i ε̃_i = Σ_j ρ_j s_j w_ij dΩ_j, its filtered value.
/// With φ = w (n = 0) r·∇w ≤ 0 and s ≥ 0: ε̃ as computed here is the (positive) rate of
/// loss of kinetic energy; the thesis writes the sign the other way (docs/THEORY.md).
pub fn turbulence<const D: usize>(world: &World<D>, nu_t: Option<&[f64]>) -> Turbulence {
    use rayon::prelude::*;
    let pt = &world.state.particles;
    let h = world.scheme.h;
    // the physical viscosity of (4.19)
    let nu = world.scheme.viscosity.map_or(0.0, |v| v.nu);
    let inv_hd = 1.0 / crate::setup::cell_mass::<D>(1.0, h);
    let inv_hd1 = inv_hd / h;
    let nl = &world.neighbours;
    let n = pt.len();
    let w0 = world.table.eval(0.0).w * inv_hd;
    let fluid = |j: usize| pt.kind[j].is_fluid();
    // (4.19) at every fluid particle
    let s: Vec<f64> = (0..n)
        .into_par_iter()
        .map(|j| {
            if !fluid(j) {
                return 0.0;
            }
            let nu_j = nu + nu_t.map_or(0.0, |v| v[j]);
            let mut acc = 0.0;
            for &l in nl.of(j) {
                let l = l as usize;
                if !fluid(l) {
                    continue;
                }
                let d = world.periodic.displacement(&pt.pos[j], &pt.pos[l]);
                let r = crate::filters::kernel_table::pair_distance(d.norm(), h);
                let kv = world.table.eval(r / h);
                // r·∇φ / r² = φ'(r)/r
                let rdphi = kv.dphi * inv_hd1 / r;
                let du2 = (pt.vel_s[j] - pt.vel[l]).norm_squared();
                acc -= 0.5 * nu_j * (pt.rho_s[l] / pt.rho[j] + pt.rho_s[l] / pt.rho[l]) * du2 * rdphi * pt.mass[l] / pt.rho[l];
            }
            acc
        })
        .collect();
    let grad_u = world.velocity_gradients();
    let per_particle: Vec<([f64; 6], f64, f64, f64)> = (0..n)
        .into_par_iter()
        .map(|i| {
            if !fluid(i) {
                return ([0.0; 6], 0.0, 0.0, 0.0);
            }
            let ut = pt.vel_s[i];
            let self_w = w0 * pt.mass[i] / pt.rho[i];
            let du = pt.vel[i] - ut;
            let mut hh = [0.0; 6];
            for (c, (a, b)) in sgs_pairs::<D>().enumerate() {
                hh[c] = pt.rho[i] * du[a] * du[b] * self_w;
            }
            let mut eps = pt.rho[i] * s[i] * self_w;
            for &j in nl.of(i) {
                let j = j as usize;
                if !fluid(j) {
                    continue;
                }
                let d = world.periodic.displacement(&pt.pos[i], &pt.pos[j]);
                let wv = world.table.eval(d.norm() / h).w * inv_hd * pt.mass[j] / pt.rho[j];
                let du = pt.vel[j] - ut;
                for (c, (a, b)) in sgs_pairs::<D>().enumerate() {
                    hh[c] += pt.rho[j] * du[a] * du[b] * wv;
                }
                eps += pt.rho[j] * s[j] * wv;
            }
            let g = grad_u.get(i).copied().unwrap_or_else(crate::passes::rates::Matrix::<D>::zeros);
            let trace = sgs_pairs::<D>().zip(hh).filter(|((a, b), _)| a == b).fold(0.0, |t, (_, v)| t + v);
            let omega = if D == 2 {
                g[(1, 0)] - g[(0, 1)]
            } else {
                let c = |a: usize, b: usize| g[(a, b)] - g[(b, a)];
                (c(2, 1).powi(2) + c(0, 2).powi(2) + c(1, 0).powi(2)).sqrt()
            };
            (hh, 0.5 * trace / pt.rho_s[i], eps / pt.rho_s[i], omega)
        })
        .collect();
    let mut t = Turbulence::default();
    for (sgs, k, e, w) in per_particle {
        t.sgs.push(sgs);
        t.tke.push(k);
        t.dissipation.push(e);
        t.vorticity.push(w);
    }
    t
}

/// The totals of [`turbulence`] over the fluid.
pub fn turbulence_totals<const D: usize>(world: &World<D>, t: &Turbulence) -> TurbulenceTotals {
    let pt = &world.state.particles;
    let mu = world.scheme.rho0 * world.scheme.viscosity.map_or(0.0, |v| v.nu);
    let mut out = TurbulenceTotals::default();
    for i in 0..pt.len() {
        if pt.kind[i].is_fluid() {
            out.tke += pt.mass[i] * t.tke[i];
            out.dissipation += pt.mass[i] * t.dissipation[i];
            // (7.22): −2μ ∫ ½ |ω|² dV
            out.enstrophy_power -= mu * t.vorticity[i] * t.vorticity[i] * pt.mass[i] / pt.rho[i];
        }
    }
    out
}

