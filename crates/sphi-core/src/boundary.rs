//! Solid boundaries (ch. 6): boundary particles carry pressure into the fluid's sums and
//! exert a repulsive force.
//!
//! The published spring coefficients cannot hold a water column by force alone (k^s =
//! 0.06065 N/m against the weight of a 0.3 m column, docs/THEORY.md), so the pressure that
//! supports the fluid comes from the boundary particles taking part in every FIT/DIT sum
//! with a pressure extrapolated from the fluid (Adami, Hu & Adams 2012):
//!   p_w = (Σ_f p_f w_wf + (g − a_w)·Σ_f ρ_f (r_w − r_f) w_wf) / Σ_f w_wf,
//! ρ_w from the inverse equation of state, and the no-slip ghost velocity
//! 2u_w − Σ_f u_f w_wf / Σ_f w_wf for the velocity gradient. The damped force (6.11) (or
//! (6.1), (6.2)) only prevents penetration.

use crate::params::{WallForce, WallParams, WallPressure};
use crate::particles::{Kind, Vector};
use crate::world::World;
use rayon::prelude::*;

pub fn update_wall_state<const D: usize>(world: &mut World<D>) {
    let h = world.params.h;
    let inv_h = 1.0 / h;
    let inv_hd = 1.0 / h.powi(D as i32);
    let prm = &world.params;
    let table = &world.table;
    let per = &world.periodic;
    let nl = &world.neighbours;
    let pt = &mut world.particles;
    let (pos, vel, kind, flag) = (&pt.pos, &pt.vel, &pt.kind, &pt.flag);
    let (motions, t) = (&world.motions, world.eval_time);
    world.scratch.0.clone_from(&pt.rho);
    world.scratch.1.clone_from(&pt.p);
    let (rho_in, p_in) = (&world.scratch.0, &world.scratch.1);
    let g = prm.gravity.norm();
    let up = if g > 0.0 { -prm.gravity / g } else { Vector::<D>::zeros() };
    pt.rho
        .par_iter_mut()
        .zip(pt.p.par_iter_mut())
        .zip(pt.rho_s.par_iter_mut().zip(pt.p_s.par_iter_mut()))
        .zip(pt.vel_s.par_iter_mut().zip(pt.dry.par_iter_mut()))
        .enumerate()
        .for_each(|(i, (((rho, p), (rho_s, p_s)), (vel_s, dry)))| {
            if !kind[i].is_boundary() {
                return;
            }
            let mut sw = 0.0;
            let mut sp = 0.0;
            let mut sr = Vector::<D>::zeros();
            let mut su = Vector::<D>::zeros();
            let mut highest = f64::NEG_INFINITY;
            for &j in nl.of(i) {
                let j = j as usize;
                if !kind[j].is_fluid() {
                    continue;
                }
                let dx = per.displacement(&pos[i], &pos[j]);
                let w = table.eval(dx.norm() * inv_h).w * inv_hd;
                sw += w;
                highest = highest.max(-dx.dot(&up));
                sp += p_in[j] * w;
                sr += dx * (rho_in[j] * w);
                su += vel[j] * w;
            }
            let (pw, ghost) = if sw > 0.0 && prm.wall.pressure == WallPressure::Extrapolated {
                // a_w from the wall's prescribed motion at the evaluated state's time (0 for
                // fixed walls). Not below zero: boundary particles above the free surface
                // would otherwise get the negative hydrostatic correction and pull fluid up
                // the wall.
                let a_w = if kind[i] == Kind::MovingBoundary {
                    motions.iter().find(|(f, _)| *f == flag[i]).map_or(Vector::<D>::zeros(), |(_, m)| m.acceleration(t))
                } else {
                    Vector::<D>::zeros()
                };
                (((sp + (prm.gravity - a_w).dot(&sr)) / sw).max(0.0), vel[i] * 2.0 - su / sw)
            } else {
                (0.0, vel[i])
            };
            // above the free surface: no fluid neighbour within Δx/2 of its height or higher
            // (one without fluid neighbours is in no fluid particle's support either)
            *dry = prm.wall.dry_above_surface && highest.is_finite() && highest < -0.5 * prm.dx;
            *p = pw;
            *rho = if prm.wall.pressure == WallPressure::Extrapolated { prm.density_of(pw) } else { prm.rho0 };
            *p_s = *p;
            *rho_s = *rho;
            *vel_s = ghost;
        });
}

/// Force on fluid particle i from boundary particle j at displacement dx = r_i − r_j,
/// relative velocity du = u_i − u_j, j's wall normal `n_j` (unit, into the solid; zero
/// when j has none); masses for (6.2); `w_rel` = w(q)/w(0).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn wall_force<const D: usize>(wall: &WallParams, dx: &Vector<D>, r: f64, du: &Vector<D>, n_j: &Vector<D>, mi: f64, mj: f64, w_rel: f64) -> Vector<D> {
    if wall.force == WallForce::DampedNormal && *n_j != Vector::<D>::zeros() {
        return damped_normal(wall, dx, du, n_j);
    }
    if r >= wall.r0 || r <= 0.0 {
        return Vector::<D>::zeros();
    }
    match wall.force {
        // (6.11): −k^s (r − r0) r̂ − k^d (u_ij·r_ij)/r² r_ij; also DampedNormal's fallback
        // for a boundary particle without a normal
        WallForce::Damped | WallForce::DampedNormal => dx * (-wall.ks * (r - wall.r0) / r) - dx * (wall.kd * du.dot(dx) / (r * r)),
        // (6.1), a force per unit mass in Monaghan's form: scale by m_i
        WallForce::LennardJones => {
            let s = wall.r0 / r;
            dx * (mi * wall.strength * (s.powi(12) - s.powi(4)) / (r * r))
        }
        // (6.2) with β = 1 (boundary spacing = fluid spacing), force per unit mass
        WallForce::MonaghanKajtar => dx * (mi * wall.strength / (r * r) * w_rel * 2.0 * mi / (mi + mj)),
        WallForce::None => Vector::<D>::zeros(),
    }
}

/// (6.11) with r the distance d = r_ij·e along the outward wall normal e = −n_j, pointing
/// along e, times Monaghan's (2005, Rep. Prog. Phys. 68, §5.1) window P(t) = ½(1 + cos(π
/// t/Δb)) of the distance t along the wall. The radial (6.11) from a row of particles Δb
/// apart has a notch between each two: at a height 0.6 Δx over a bed of spacing Δx with
/// r0 = Δx it pushes up to 6 m/s² along the wall towards the notch, six times gravity's
/// pull along a 1:10 beach, so a thin film cannot drain and its particles pile up in
/// the notches, two to a notch, until they coincide (docs/THEORY.md, "Chapter 6 — walls").
/// The windows of a straight row sum to 1 at every t (½(1 + cos πs) + ½(1 + cos π(s − 1))
/// = 1), so this force depends on the distance from the wall only.
#[inline]
fn damped_normal<const D: usize>(wall: &WallParams, dx: &Vector<D>, du: &Vector<D>, n_j: &Vector<D>) -> Vector<D> {
    let d = -dx.dot(n_j);
    if d >= wall.r0 {
        return Vector::<D>::zeros();
    }
    let t = (dx + n_j * d).norm();
    if t >= wall.spacing {
        return Vector::<D>::zeros();
    }
    let window = 0.5 * (1.0 + (std::f64::consts::PI * t / wall.spacing).cos());
    // spring −k^s (d − r0) and dashpot −k^d u_ij·e, both along e
    n_j * (-window * (wall.ks * (wall.r0 - d) + wall.kd * du.dot(n_j)))
}
