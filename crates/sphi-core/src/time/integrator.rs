//! The time integrators: the predictor–corrector of Monaghan (1989), as (5.33)–(5.35):
//! y½ = y0 + Δt/2 f(y0), y½ = y0 + Δt/2 f(y½), y1 = 2 y½ − y0, r1 = r0 + Δt u½ (two
//! right-hand-side evaluations per step); and Verlet as DualSPHysics runs it (Monaghan
//! 1994), u^{n+1} = u^{n−1} + (Δt_{n−1} + Δt_n) a^n, ρ and p alike, x^{n+1} = x^n + Δt u^n +
//! ½Δt² a^n, with an Euler step u^{n+1} = u^n + Δt a^n every few steps (one evaluation per
//! step, at the state the step ends in). Both keep the state at the start of the step, to go
//! back to it when a step fails.

use crate::case::Motion;
use crate::neighbours::Periodicity;
use crate::particles::{bytes_of, Particles, Vector};
use crate::passes::rates::Rates;
use crate::scheme::motion;
use rayon::prelude::*;

/// The integrators' storage: the state at the start of the step (with Verlet's previous
/// state too).
#[derive(Clone, Debug, Default)]
pub struct Stepper<const D: usize> {
    pos: Vec<Vector<D>>,
    vel: Vec<Vector<D>>,
    rho: Vec<f64>,
    p: Vec<f64>,
    vel_prev: Vec<Vector<D>>,
    rho_prev: Vec<f64>,
    p_prev: Vec<f64>,
}

/// `f(i, u, ρ, p, r, ũ)` on every fluid particle's evolved state, in parallel (each
/// particle on its own: the same result for every thread count).
fn update_fluid<const D: usize, F>(p: &mut Particles<D>, f: F)
where
    F: Fn(usize, &mut Vector<D>, &mut f64, &mut f64, &mut Vector<D>, &Vector<D>) + Sync + Send,
{
    let (kind, vel_s) = (&p.kind, &p.vel_s);
    p.vel
        .par_iter_mut()
        .zip(p.rho.par_iter_mut())
        .zip(p.p.par_iter_mut().zip(p.pos.par_iter_mut()))
        .enumerate()
        .for_each(|(i, ((v, rho), (pr, x)))| {
            if kind[i].is_fluid() {
                f(i, v, rho, pr, x, &vel_s[i]);
            }
        });
}

impl<const D: usize> Stepper<D> {
    /// Keep the state at the start of the step (`history`: the previous state too, which
    /// Verlet changes).
    pub fn save(&mut self, p: &Particles<D>, history: bool) {
        self.pos.clone_from(&p.pos);
        self.vel.clone_from(&p.vel);
        self.rho.clone_from(&p.rho);
        self.p.clone_from(&p.p);
        if history {
            self.vel_prev.clone_from(&p.vel_prev);
            self.rho_prev.clone_from(&p.rho_prev);
            self.p_prev.clone_from(&p.p_prev);
        }
    }

    /// Positions at the start of the step.
    pub fn start_positions(&self) -> &[Vector<D>] {
        &self.pos
    }

    /// Back to the state at the start of the step (`history` as it was saved).
    pub fn restore(&self, p: &mut Particles<D>, history: bool) {
        p.pos.clone_from(&self.pos);
        p.vel.clone_from(&self.vel);
        p.rho.clone_from(&self.rho);
        p.p.clone_from(&self.p);
        if history {
            p.vel_prev.clone_from(&self.vel_prev);
            p.rho_prev.clone_from(&self.rho_prev);
            p.p_prev.clone_from(&self.p_prev);
        }
    }

    /// One Verlet step of length `dt` from the state n with its rates; `dt_prev` the step
    /// before; `euler` takes u^{n+1} = u^n + Δt a^n (ρ, p alike) instead of the leapfrog.
    /// The state n becomes the previous state.
    #[allow(clippy::too_many_arguments)]
    pub fn verlet(&self, pt: &mut Particles<D>, r: &Rates<D>, dt: f64, dt_prev: f64, euler: bool, motion: Motion, evolve_p: bool, per: &Periodicity<D>) {
        let periodic = per.is_periodic();
        let span = if euler { dt } else { dt_prev + dt };
        let kind = &pt.kind;
        let (vel_s, vp, rp, pp) = (&pt.vel_s, &mut pt.vel_prev, &mut pt.rho_prev, &mut pt.p_prev);
        pt.vel
            .par_iter_mut()
            .zip(pt.rho.par_iter_mut().zip(pt.p.par_iter_mut()))
            .zip(pt.pos.par_iter_mut())
            .zip(vp.par_iter_mut().zip(rp.par_iter_mut().zip(pp.par_iter_mut())))
            .enumerate()
            .for_each(|(i, (((v, (rho, pr)), x), (v_prev, (rho_prev, p_prev))))| {
                if !kind[i].is_fluid() {
                    return;
                }
                let (c, m) = (&r.continuity[i], &r.momentum[i]);
                if let Some(u) = motion::velocity(motion, v, &vel_s[i]) {
                    *x += u * dt + m.acc * (0.5 * dt * dt);
                    if periodic {
                        per.wrap(x);
                    }
                }
                let (v0, rho0, p0) = (*v, *rho, *pr);
                let (vb, rhob, pb) = if euler { (v0, rho0, p0) } else { (*v_prev, *rho_prev, *p_prev) };
                *v = vb + m.acc * span;
                *rho = rhob + c.drho * span;
                if evolve_p {
                    *pr = pb + c.dp * span;
                }
                (*v_prev, *rho_prev, *p_prev) = (v0, rho0, p0);
            });
    }

    /// Half step from the saved state, y = y0 + h f: velocity, density and (with the
    /// pressure equation) pressure from the rates, then the position with the velocity
    /// just obtained (for smoothed motion, the ũ of the last evaluation).
    pub fn advance(&self, pt: &mut Particles<D>, r: &Rates<D>, h: f64, motion: Motion, evolve_p: bool) {
        update_fluid(pt, |i, v, rho, pr, x, vs| {
            let (c, m) = (&r.continuity[i], &r.momentum[i]);
            *v = self.vel[i] + m.acc * h;
            *rho = self.rho[i] + c.drho * h;
            if evolve_p {
                *pr = self.p[i] + c.dp * h;
            }
            if let Some(u) = motion::velocity(motion, v, vs) {
                *x = self.pos[i] + u * h;
            }
        });
    }

    /// The corrector's end: y1 = 2 y½ − y0, r1 = r0 + Δt u½ (wrapped into a periodic box).
    pub fn finish(&self, pt: &mut Particles<D>, dt: f64, motion: Motion, evolve_p: bool, per: &Periodicity<D>) {
        let periodic = per.is_periodic();
        update_fluid(pt, |i, v, rho, pr, x, vs| {
            if let Some(u_half) = motion::velocity(motion, v, vs) {
                *x = self.pos[i] + u_half * dt;
            }
            *v = *v * 2.0 - self.vel[i];
            *rho = 2.0 * *rho - self.rho[i];
            if evolve_p {
                *pr = 2.0 * *pr - self.p[i];
            }
            if periodic {
                per.wrap(x);
            }
        });
    }

    /// Heap bytes of the storage.
    pub fn memory_bytes(&self) -> usize {
        bytes_of(&self.pos) + bytes_of(&self.vel) + bytes_of(&self.rho) + bytes_of(&self.p) + bytes_of(&self.vel_prev) + bytes_of(&self.rho_prev) + bytes_of(&self.p_prev)
    }
}
