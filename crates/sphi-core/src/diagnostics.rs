//! Diagnostics sampled during a run: probes (point pressure, wall-averaged pressure, wave
//! gauges) and energies.

use crate::case::{Probe, ProbeKind};
use crate::particles::{Kind, Vector};
use crate::world::World;

/// Shepard-interpolated de-filtered pressure at x over fluid and boundary particles:
/// p(x) = Σ_j p_j w_h(x − x_j) dΩ_j / Σ_j w_h(x − x_j) dΩ_j; NaN where no particle is within
/// reach (the point is dry). Boundary particles count only when they carry the fluid's
/// pressure (`boundary.pressure = "extrapolated"`): with "none" their p = 0 is a convention,
/// not a pressure, and would pull the reading towards zero next to a wall.
pub fn pressure_at(world: &World<2>, x: &Vector<2>) -> f64 {
    let pt = &world.particles;
    let h = world.params.h;
    let r = world.radius();
    let walls_carry_pressure = world.params.wall.pressure == crate::params::WallPressure::Extrapolated;
    let (mut num, mut den) = (0.0, 0.0);
    let mut fluid_weight = 0.0;
    for j in 0..pt.len() {
        if !(pt.kind[j].is_fluid() || (walls_carry_pressure && pt.kind[j].is_boundary())) {
            continue;
        }
        let d = world.periodic.displacement(x, &pt.pos[j]);
        let dn = d.norm();
        if dn >= r {
            continue;
        }
        let w = world.table.eval(dn / h).w * pt.mass[j] / pt.rho[j];
        num += pt.p[j] * w;
        den += w;
        if pt.kind[j] == Kind::Fluid {
            fluid_weight += w;
        }
    }
    if fluid_weight <= 0.0 || den <= 0.0 {
        f64::NAN
    } else {
        num / den
    }
}

/// Fluid "fraction" Σ_fluid w_h(x − x_j) dΩ_j normalised by h^{−ν} (≈ 1 inside the fluid
/// for a full support, 0 outside), over the candidate particles `js` in increasing order
/// (the sum over all particles when the candidates hold every one within reach).
fn fluid_fraction(world: &World<2>, x: &Vector<2>, js: impl Iterator<Item = usize>) -> f64 {
    let pt = &world.particles;
    let h = world.params.h;
    let r = world.radius();
    let mut s = 0.0;
    for j in js {
        if !pt.kind[j].is_fluid() {
            continue;
        }
        let d = world.periodic.displacement(x, &pt.pos[j]);
        let dn = d.norm();
        if dn < r {
            s += world.table.eval(dn / h).w / (h * h) * pt.mass[j] / pt.rho[j];
        }
    }
    s
}

/// Free-surface elevation at x: the highest y where the fluid fraction reaches ½, scanned
/// down from the top in steps of Δx/4 (so isolated splash particles above do not count
/// unless they form a full layer) and interpolated linearly within the last step.
pub fn surface_elevation(world: &World<2>, x: f64, ytop: f64, ybottom: f64) -> f64 {
    let step = 0.25 * world.params.dx;
    // the fluid particles within reach of the vertical line through x: the scan's samples
    // see no others (a column instead of every particle at each of the samples)
    let r = world.radius();
    let pt = &world.particles;
    let column: Vec<usize> = (0..pt.len())
        .filter(|&j| pt.kind[j].is_fluid() && world.periodic.displacement(&Vector::<2>::new(x, pt.pos[j][1]), &pt.pos[j])[0].abs() < r)
        .collect();
    let mut y = ytop;
    let mut above = 0.0;
    while y >= ybottom {
        let f = fluid_fraction(world, &Vector::<2>::new(x, y), column.iter().copied());
        if f >= 0.5 {
            // the ½ crossing between this sample and the one above, linearly: the
            // elevation then varies continuously with the particles, not in steps of Δx/4
            return if y < ytop && f > above { y + step * (f - 0.5) / (f - above) } else { y };
        }
        above = f;
        y -= step;
    }
    f64::NAN
}

/// The value of a probe now.
pub fn sample(world: &World<2>, probe: &Probe, domain_min: [f64; 2], domain_max: [f64; 2]) -> f64 {
    match probe.kind {
        ProbeKind::Point => {
            let a = probe.at.unwrap_or([0.0, 0.0]);
            pressure_at(world, &Vector::<2>::new(a[0], a[1]))
        }
        ProbeKind::Wall => {
            // average over 11 points of the segment; dry points count as zero (atmospheric) pressure
            let f = probe.from.unwrap_or([0.0, 0.0]);
            let t = probe.to.unwrap_or([0.0, 0.0]);
            let (a, b) = (Vector::<2>::new(f[0], f[1]), Vector::<2>::new(t[0], t[1]));
            let vals: Vec<f64> = (0..11).map(|k| pressure_at(world, &(a + (b - a) * (k as f64 / 10.0)))).collect();
            let wet: Vec<f64> = vals.into_iter().filter(|v| v.is_finite()).collect();
            if wet.is_empty() {
                0.0
            } else {
                wet.iter().sum::<f64>() / 11.0
            }
        }
        ProbeKind::Gauge => surface_elevation(world, probe.x.unwrap_or(0.0), domain_max[1], domain_min[1]),
        ProbeKind::Front => front(world, probe.x),
    }
}

/// The surge front: the largest x of the fluid body that contains `start` (default the
/// leftmost fluid particle), where the body is the run of fluid particles, sorted by x,
/// with no gap wider than 2Δx between neighbours in x. A splash droplet ahead of the front
/// is more than 2Δx away and does not count; a jet still attached to the body does.
/// NaN without fluid.
pub fn front(world: &World<2>, start: Option<f64>) -> f64 {
    let pt = &world.particles;
    let mut xs: Vec<f64> = (0..pt.len()).filter(|&i| pt.kind[i].is_fluid()).map(|i| pt.pos[i][0]).collect();
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    let gap = 2.0 * world.params.dx;
    // the body's part left of `start` does not matter, but `start` must lie in it
    let mut k = match start {
        Some(x0) => xs.partition_point(|&x| x < x0).min(xs.len() - 1),
        None => 0,
    };
    while k + 1 < xs.len() && xs[k + 1] - xs[k] <= gap {
        k += 1;
    }
    xs[k]
}

/// Per-particle turbulence diagnostics of the filtered fields (thesis 4.1): the SGS tensor,
/// the density-weighted turbulent kinetic energy, the dissipation rate and the vorticity.
/// Computed at output time (they allocate; the time loop itself does not need them).
#[derive(Clone, Debug, Default)]
pub struct Turbulence {
    /// ⟨H_h⟩ (4.15) as (xx, xy, yy), Pa
    pub sgs: Vec<[f64; 3]>,
    /// k̃_h (4.17), m²/s²
    pub tke: Vec<f64>,
    /// ε̃_h (4.18)–(4.19), m²/s³ (W/kg)
    pub dissipation: Vec<f64>,
    /// ω = ∂v/∂x − ∂u/∂y from the last evaluation's ∇u, 1/s
    pub vorticity: Vec<f64>,
}

/// Run totals of [`Turbulence`]: Σ m k̃ (J), Σ m ε̃ (W) and the enstrophy power
/// P_ω = −2μ ∫ ½|ω|² dV (7.22) (W), per metre of depth in 2D.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TurbulenceTotals {
    pub tke: f64,
    pub dissipation: f64,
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
pub fn turbulence(world: &World<2>, nu_t: Option<&[f64]>) -> Turbulence {
    use rayon::prelude::*;
    let pt = &world.particles;
    let prm = &world.params;
    let h = prm.h;
    let inv_hd = 1.0 / (h * h);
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
            let nu_j = prm.nu + nu_t.map_or(0.0, |v| v[j]);
            let mut acc = 0.0;
            for &l in nl.of(j) {
                let l = l as usize;
                if !fluid(l) {
                    continue;
                }
                let d = world.periodic.displacement(&pt.pos[j], &pt.pos[l]);
                let r = crate::kernel_table::pair_distance(d.norm(), h);
                let kv = world.table.eval(r / h);
                // r·∇φ / r² = φ'(r)/r
                let rdphi = kv.dphi * inv_hd1 / r;
                let du2 = (pt.vel_s[j] - pt.vel[l]).norm_squared();
                acc -= 0.5 * nu_j * (pt.rho_s[l] / pt.rho[j] + pt.rho_s[l] / pt.rho[l]) * du2 * rdphi * pt.mass[l] / pt.rho[l];
            }
            acc
        })
        .collect();
    let per_particle: Vec<([f64; 3], f64, f64, f64)> = (0..n)
        .into_par_iter()
        .map(|i| {
            if !fluid(i) {
                return ([0.0; 3], 0.0, 0.0, 0.0);
            }
            let ut = pt.vel_s[i];
            let self_w = w0 * pt.mass[i] / pt.rho[i];
            let du = pt.vel[i] - ut;
            let mut hxx = pt.rho[i] * du[0] * du[0] * self_w;
            let mut hxy = pt.rho[i] * du[0] * du[1] * self_w;
            let mut hyy = pt.rho[i] * du[1] * du[1] * self_w;
            let mut eps = pt.rho[i] * s[i] * self_w;
            for &j in nl.of(i) {
                let j = j as usize;
                if !fluid(j) {
                    continue;
                }
                let d = world.periodic.displacement(&pt.pos[i], &pt.pos[j]);
                let wv = world.table.eval(d.norm() / h).w * inv_hd * pt.mass[j] / pt.rho[j];
                let du = pt.vel[j] - ut;
                hxx += pt.rho[j] * du[0] * du[0] * wv;
                hxy += pt.rho[j] * du[0] * du[1] * wv;
                hyy += pt.rho[j] * du[1] * du[1] * wv;
                eps += pt.rho[j] * s[j] * wv;
            }
            let g = world.rates.grad_u.get(i).copied().unwrap_or_default();
            ([hxx, hxy, hyy], 0.5 * (hxx + hyy) / pt.rho_s[i], eps / pt.rho_s[i], g[(1, 0)] - g[(0, 1)])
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
pub fn turbulence_totals(world: &World<2>, t: &Turbulence) -> TurbulenceTotals {
    let pt = &world.particles;
    let mu = world.params.rho0 * world.params.nu;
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
    let pt = &world.particles;
    let prm = &world.params;
    let r = &world.rates;
    let ctx = crate::dit::Ctx::of(world);
    let body = prm.gravity + prm.body_force_at(world.eval_time);
    let mu = prm.rho0 * prm.nu;
    let omega = |i: usize| (r.grad_u[i] - r.grad_u[i].transpose()) * 0.5;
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
            let su_i = r.sigma[i] * u_i;
            for &j in world.neighbours.of(i) {
                let j = j as usize;
                if pt.dry[j] {
                    continue;
                }
                let q = ctx.pair(i, j);
                let (rho_j, rs_j, u_j) = (pt.rho[j], pt.rho_s[j], pt.vel[j]);
                // (7.25), (7.26)
                let pu = u_i * (pt.p[i] / rho_i * rs_j) + u_j * (pt.p[j] / rho_j * rs_i);
                nf -= vol_i * q.vol * pu.dot(&q.gphi);
                let su = su_i * (rs_j / rho_i) + (r.sigma[j] * u_j) * (rs_i / rho_j);
                vf += vol_i * q.vol * su.dot(&q.gphi);
                if pt.kind[j].is_fluid() {
                    div_omega += (omega(j) - om_i) * q.gphi * q.vol;
                }
            }
            let g = &r.grad_u[i];
            let w2: f64 = (0..D).flat_map(|a| (0..D).map(move |b| (a, b))).map(|(a, b)| g[(a, b)] * g[(a, b)] - g[(a, b)] * g[(b, a)]).sum();
            [
                pt.mass[i] * body.dot(&u_i),
                nf,
                vf,
                vol_i * r.dp_diffusion[i],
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
pub fn accessible_power<const D: usize>(world: &World<D>, lo: &[f64; D], hi: &[f64; D], swept: f64) -> f64 {
    let pt = &world.particles;
    let (mut m, mut mu) = (0.0, 0.0);
    for i in 0..pt.len() {
        if pt.kind[i].is_fluid() && (0..D).all(|k| pt.pos[i][k] >= lo[k] && pt.pos[i][k] <= hi[k]) {
            m += pt.mass[i];
            mu += pt.mass[i] * pt.vel[i][0];
        }
    }
    if m > 0.0 {
        0.5 * world.params.rho0 * swept * (mu / m).abs().powi(3)
    } else {
        0.0
    }
}

/// How far two water bodies flagged +1 and −1 have mixed (thesis 8.4).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mixing {
    /// M = Σ_cells n_c H(c_c) / (N ln 2) over square cells of the fluid, H(c) = −c ln c −
    /// (1 − c) ln(1 − c) the mixing entropy of the fraction c of +1 particles in the cell:
    /// 0 when every cell holds one body, 1 when every cell holds both in equal parts
    pub measure: f64,
    /// per fluid particle: 1 if a fluid particle of the other flag is within the kernel
    /// support (the interface), else 0
    pub interface: Vec<i32>,
    /// the interface's mean angle from the vertical (degrees) along its length, away from
    /// the walls: positive when the interface leans downstream (its upper end at larger x,
    /// the reservoir water over the bed water), 90 where the reservoir water lies flat on the
    /// bed water; NaN without such particles. See [`mixing`]
    pub tilt_deg: f64,
    pub interface_particles: usize,
}

/// The mixing diagnostics of the fluid particles flagged ±1 (others are ignored), with
/// mixing cells of side `cell`, at the state of the last [`World::evaluate`] (its neighbour
/// lists; before the first, only the measure).
///
/// The tilt is measured from the colour field c (1 on the +1 body, 0 on the −1 body): at
/// each interface particle i the gradient of c, corrected so that it is exact for linear
/// fields at truncated supports (the bed, the free surface),
///   ∇c_i = M_i⁻¹ Σ_j (c_j − c_i) ∇_i w_ij dΩ_j,  M_i = Σ_j ∇_i w_ij ⊗ (r_j − r_i) dΩ_j,
/// gives the interface normal m = −∇c (from the +1 body into the −1 body) and its local angle
/// from the vertical θ_i = atan2(−m_y, m_x): 0 for a vertical interface with the +1 body
/// upstream, θ for a straight interface leaning downstream by θ, 90° where +1 lies on top of
/// −1. Weighting by |∇c_i| dΩ_i (their sum is the interface length, ∫|∇c| dA) makes the tilt
/// the mean of θ along the interface. It counts the interface between particles away from
/// the walls only (i and a partner of the other flag without a boundary particle within
/// their supports): in the deep-bed runs the bed keeps a film of bed water one or two
/// particles thick under the advancing reservoir water, whose flat interface would otherwise
/// dominate the mean (docs/THEORY.md, "Gates and mixing"). A sum of the normals
/// instead (the mean normal) would give the chord from the interface's lowest to its highest
/// end, which a thin layer riding on top dominates.
pub fn mixing(world: &World<2>, cell: f64) -> Mixing {
    let pt = &world.particles;
    let body = |i: usize| pt.kind[i].is_fluid() && (pt.flag[i] == 1 || pt.flag[i] == -1);
    let mut out = Mixing { interface: vec![0; pt.len()], ..Default::default() };
    // the interface and the tilt read the neighbour lists and the packed state of the last
    // evaluation: none yet, none of them
    let evaluated = world.side.len() == pt.len();
    for i in (0..pt.len()).filter(|_| evaluated) {
        if body(i) && world.neighbours.of(i).iter().any(|&j| body(j as usize) && pt.flag[j as usize] != pt.flag[i]) {
            out.interface[i] = 1;
            out.interface_particles += 1;
        }
    }
    let ctx = crate::dit::Ctx::of(world);
    let colour = |i: usize| if pt.flag[i] == 1 { 1.0 } else { 0.0 };
    let (mut sum_theta, mut length) = (0.0, 0.0);
    // away from the walls: no boundary particle within the support; an interface particle
    // counts if it and one of its partners of the other flag are
    let free = |i: usize| !world.neighbours.of(i).iter().any(|&j| !pt.kind[j as usize].is_fluid());
    let counts = |i: usize| {
        free(i) && world.neighbours.of(i).iter().any(|&j| body(j as usize) && pt.flag[j as usize] != pt.flag[i] && free(j as usize))
    };
    for i in (0..pt.len()).filter(|&i| out.interface[i] == 1 && counts(i)) {
        let (mut g, mut m) = (Vector::<2>::zeros(), nalgebra::Matrix2::<f64>::zeros());
        for &j in world.neighbours.of(i) {
            let j = j as usize;
            if !body(j) {
                continue;
            }
            let q = ctx.pair(i, j);
            g += q.gw * ((colour(j) - colour(i)) * q.vol);
            m -= q.gw * q.dx.transpose() * q.vol; // dx = r_i − r_j
        }
        let Some(grad) = m.try_inverse().map(|mi| mi * g) else { continue };
        let w = grad.norm() * world.side[i].vol;
        if w > 0.0 && w.is_finite() {
            sum_theta += w * grad[1].atan2(-grad[0]).to_degrees(); // atan2(−m_y, m_x), m = −∇c
            length += w;
        }
    }
    out.tilt_deg = if length > 0.0 { sum_theta / length } else { f64::NAN };
    // cells: sort the particles' (cell, flag) keys and count runs
    let mut keys: Vec<(i64, i64, bool)> = (0..pt.len())
        .filter(|&i| body(i))
        .map(|i| ((pt.pos[i][0] / cell).floor() as i64, (pt.pos[i][1] / cell).floor() as i64, pt.flag[i] == 1))
        .collect();
    keys.sort_unstable();
    let total = keys.len();
    let mut k = 0;
    let mut acc = 0.0;
    while k < total {
        let (cx, cy) = (keys[k].0, keys[k].1);
        let mut m = k;
        let mut plus = 0usize;
        while m < total && keys[m].0 == cx && keys[m].1 == cy {
            plus += keys[m].2 as usize;
            m += 1;
        }
        let nc = (m - k) as f64;
        let c = plus as f64 / nc;
        let h = |c: f64| if c <= 0.0 || c >= 1.0 { 0.0 } else { -c * c.ln() - (1.0 - c) * (1.0 - c).ln() };
        acc += nc * h(c);
        k = m;
    }
    out.measure = if total > 0 { acc / (total as f64 * std::f64::consts::LN_2) } else { 0.0 };
    out
}
