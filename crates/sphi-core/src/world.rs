//! The simulation façade: particles, parameters, neighbour search and the time loop
//! {neighbours → boundary values → FIT → DIT → integrate}.
//!
//! Every per-particle quantity is a sum over that particle's sorted neighbour list,
//! evaluated in parallel over particles (rayon): the result does not depend on the
//! number of threads, bit for bit.

use crate::boundary;
use crate::dit;
use crate::fit;
use crate::kernel_table::KernelTable;
use crate::motion::Prescribed;
use crate::neighbours::{NeighbourList, NeighbourSearch, Periodicity, Skin};
use crate::params::{Motion, Params, PressureModel};
use crate::particles::{Kind, Particles, Vector};
use nalgebra::SMatrix;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// D×D matrix (velocity gradients, stresses).
pub type Matrix<const D: usize> = SMatrix<f64, D, D>;

/// Errors that stop a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    #[error("non-finite {field} at particle {particle} (position {pos:?}) at step {step}, t = {time:.6} s")]
    NonFinite { field: &'static str, particle: usize, pos: Vec<f64>, step: u64, time: f64 },
    #[error("time step collapsed to {dt:.3e} s (floor {min:.3e}) at step {step}, t = {time:.6} s")]
    DtCollapse { dt: f64, min: f64, step: u64, time: f64 },
    #[error("fluid particle {particle} left the domain (position {pos:?}) at step {step}, t = {time:.6} s (guards.escaped = \"stop\")")]
    Escaped { particle: usize, pos: Vec<f64>, step: u64, time: f64 },
    #[error("the guards have removed {removed} of {initial} fluid particles, more than guards.max_removed = {max} (the run has blown up) at step {step}, t = {time:.6} s")]
    TooManyRemoved { removed: u64, initial: usize, max: f64, step: u64, time: f64 },
    #[error("fluid particle {particle} has {neighbours} neighbours, fewer than guards.min_neighbours = {min} (position {pos:?}) at step {step}, t = {time:.6} s")]
    TooFewNeighbours { particle: usize, neighbours: usize, min: usize, pos: Vec<f64>, step: u64, time: f64 },
    #[error("fluid particle {particle} has density {rho:.1} kg/m³, outside guards.density_range ({min:.1}–{max:.1} kg/m³) (position {pos:?}) at step {step}, t = {time:.6} s")]
    DensityOut { particle: usize, rho: f64, min: f64, max: f64, pos: Vec<f64>, step: u64, time: f64 },
}

/// Why a guard removed a particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Guard {
    /// it left the domain box
    Escaped = 0,
    /// fewer than `guards.min_neighbours` neighbours
    TooFewNeighbours = 1,
    /// density outside `guards.density_range`
    DensityOut = 2,
}

/// A particle removed by a guard: its index before removal, position, step and time.
#[derive(Clone, Debug, PartialEq)]
pub struct Removal<const D: usize> {
    pub guard: Guard,
    pub particle: usize,
    pub pos: Vector<D>,
    pub step: u64,
    pub time: f64,
}

/// Derivative buffers of one right-hand-side evaluation.
#[derive(Clone, Debug, Default)]
pub struct Rates<const D: usize> {
    pub drho: Vec<f64>,
    pub dp: Vec<f64>,
    pub acc: Vec<Vector<D>>,
    /// D(u|φ) (5.21)
    pub div_u: Vec<f64>,
    /// ∇u, rows = components of u
    pub grad_u: Vec<Matrix<D>>,
    /// deviatoric stress σ (2.10); for boundary particles the fluid's, continued into the wall
    pub sigma: Vec<Matrix<D>>,
    /// scratch for the walls' σ (kept for its capacity)
    pub(crate) sigma_wall: Vec<Matrix<D>>,
    /// boundary force on each fluid particle (for the boundary work (6.12))
    pub wall_force: Vec<Vector<D>>,
    /// total force of the moving boundary particles on each fluid particle (pressure,
    /// viscous, artificial viscosity and boundary force)
    pub paddle_force: Vec<Vector<D>>,
    /// Σ_j F_ij·u_j over the moving boundary particles j: the power they deliver to i (W)
    pub paddle_power: Vec<f64>,
    /// the diffusion terms of the pressure equation (5.30) in dp/dt (Pa/s), for P_hf (7.27)
    pub dp_diffusion: Vec<f64>,
}

impl<const D: usize> Rates<D> {
    fn resize(&mut self, n: usize) {
        self.drho.resize(n, 0.0);
        self.dp.resize(n, 0.0);
        self.acc.resize(n, Vector::<D>::zeros());
        self.div_u.resize(n, 0.0);
        self.grad_u.resize(n, Matrix::<D>::zeros());
        self.sigma.resize(n, Matrix::<D>::zeros());
        self.sigma_wall.resize(n, Matrix::<D>::zeros());
        self.wall_force.resize(n, Vector::<D>::zeros());
        self.paddle_force.resize(n, Vector::<D>::zeros());
        self.paddle_power.resize(n, 0.0);
        self.dp_diffusion.resize(n, 0.0);
    }
}

/// Wall-clock time spent in each phase of the time loop since the world was built (read by
/// `sphi bench`; a few `Instant::now()` calls per evaluation, nothing measurable).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// neighbour lists: the Verlet filter and, when due, the search
    pub neighbours: Duration,
    /// the walls' extrapolated state (`boundary::update_wall_state`)
    pub walls: Duration,
    /// the FIT (`fit::smooth`)
    pub fit: Duration,
    /// DIT pass A: ∇u, σ, continuity and pressure (`dit::continuity_and_pressure`)
    pub continuity: Duration,
    /// DIT pass B: momentum (`dit::momentum`)
    pub momentum: Duration,
    /// whole steps (`World::step`), evaluations included
    pub steps: Duration,
    /// right-hand-side evaluations
    pub evaluations: u64,
    /// of which ran the neighbour search (the others only filtered the Verlet candidates)
    pub rebuilds: u64,
}

impl PhaseTimes {
    /// Time in steps outside the evaluations: Δt rule, integration, guards, shifting, reorder.
    pub fn integrate(&self) -> Duration {
        self.steps.saturating_sub(self.neighbours + self.walls + self.fit + self.continuity + self.momentum)
    }
}

/// Heap bytes of a Vec's buffer (its capacity).
pub fn bytes_of<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

/// Integrator storage: the state at the start of the step.
#[derive(Clone, Debug, Default)]
struct Saved<const D: usize> {
    pos: Vec<Vector<D>>,
    vel: Vec<Vector<D>>,
    rho: Vec<f64>,
    p: Vec<f64>,
}

pub struct World<const D: usize> {
    pub particles: Particles<D>,
    pub params: Params<D>,
    pub table: KernelTable,
    pub periodic: Periodicity<D>,
    pub neighbours: NeighbourList,
    pub rates: Rates<D>,
    /// prescribed motions of moving boundary groups, by the particle's flag
    pub motions: Vec<(i32, Prescribed<D>)>,
    search: Box<dyn NeighbourSearch<D>>,
    saved: Saved<D>,
    pub time: f64,
    /// the time of the state being evaluated (t, or t + Δt/2 in the predictor–corrector's
    /// middle evaluation): time-dependent forcing is taken there
    pub eval_time: f64,
    pub step: u64,
    /// the last Δt taken
    pub dt: f64,
    /// accumulated boundary work (6.12), J (per unit depth in 2D)
    pub boundary_work: f64,
    /// accumulated work of the moving boundaries on the fluid, J (per unit depth in 2D)
    pub paddle_work: f64,

    /// copies of ρ and p read by the wall update while it writes the walls' entries
    /// (kept to reuse their capacity: no allocation in the time loop)
    pub(crate) scratch: (Vec<f64>, Vec<f64>),
    /// particles removed by the guards since the caller last drained this
    pub removals: Vec<Removal<D>>,
    /// particles removed by each [`Guard`] over the whole run
    pub removed: [u64; 3],
    keep: Vec<bool>,
    /// fluid particles at set-up (the guards' reference count)
    fluid0: usize,
    /// per-particle shifts of the last step (kept for the capacity)
    pub(crate) shifts: Vec<crate::shifting::Shift<D>>,
    /// sort the particles by cell every this many steps (0 = never)
    pub reorder_every: u64,
    /// (cell, id, index) keys and the permutation of the last reorder, and the field buffers
    reorder_keys: Vec<(u64, u32, u32)>,
    reorder_perm: Vec<u32>,
    reorder_scratch: crate::particles::PermuteScratch<D>,
    /// where the time goes
    pub times: PhaseTimes,
    /// the neighbour lists' skin, a fraction of the support radius (`sph.neighbour_skin`;
    /// 0 = search at every evaluation)
    pub neighbour_skin: f64,
    skin: Skin<D>,
    /// dΩ_j = m_j/ρ_j of every particle, set by each evaluation once the walls' ρ is known
    /// (one division per particle instead of one per pair and pass)
    pub(crate) vol: Vec<f64>,
    /// the fields the DIT passes read, packed per particle (`dit::pack`)
    pub(crate) side: Vec<crate::dit::Side<D>>,
}

impl<const D: usize> World<D> {
    pub fn new(
        particles: Particles<D>,
        params: Params<D>,
        table: KernelTable,
        periodic: Periodicity<D>,
        search: Box<dyn NeighbourSearch<D>>,
    ) -> Self {
        let n = particles.len();
        let mut w = World {
            particles,
            params,
            table,
            periodic,
            neighbours: NeighbourList::default(),
            rates: Rates::default(),
            motions: Vec::new(),
            search,
            saved: Saved::default(),
            time: 0.0,
            eval_time: 0.0,
            step: 0,
            dt: 0.0,
            boundary_work: 0.0,
            paddle_work: 0.0,
            scratch: (Vec::new(), Vec::new()),
            removals: Vec::new(),
            removed: [0; 3],
            keep: Vec::new(),
            shifts: Vec::new(),
            fluid0: 0,
            reorder_every: 0,
            reorder_keys: Vec::new(),
            reorder_perm: Vec::new(),
            reorder_scratch: Default::default(),
            times: PhaseTimes::default(),
            vol: Vec::new(),
            side: Vec::new(),
            neighbour_skin: 0.0,
            skin: Skin::default(),
        };
        w.fluid0 = w.particles.count(Kind::Fluid);
        w.rates.resize(n);
        w
    }

    /// Heap bytes the world holds: every per-particle buffer (by capacity), the neighbour
    /// lists and the search's own arrays; the kernel table and the motions are not counted
    /// (they do not grow with the particles).
    pub fn memory_bytes(&self) -> usize {
        let r = &self.rates;
        let rates = bytes_of(&r.drho) + bytes_of(&r.dp) + bytes_of(&r.acc) + bytes_of(&r.div_u) + bytes_of(&r.grad_u)
            + bytes_of(&r.sigma) + bytes_of(&r.sigma_wall) + bytes_of(&r.wall_force) + bytes_of(&r.paddle_force)
            + bytes_of(&r.paddle_power) + bytes_of(&r.dp_diffusion);
        let s = &self.saved;
        let saved = bytes_of(&s.pos) + bytes_of(&s.vel) + bytes_of(&s.rho) + bytes_of(&s.p);
        let other = bytes_of(&self.vol) + bytes_of(&self.side) + bytes_of(&self.scratch.0) + bytes_of(&self.scratch.1) + bytes_of(&self.keep) + bytes_of(&self.shifts)
            + bytes_of(&self.reorder_keys) + bytes_of(&self.reorder_perm) + self.reorder_scratch.memory_bytes();
        self.particles.memory_bytes() + rates + saved + other + self.neighbours.memory_bytes() + self.skin.memory_bytes() + self.search.memory_bytes()
    }

    /// Kernel support radius in metres.
    pub fn radius(&self) -> f64 {
        self.table.support() * self.params.h
    }

    pub fn neighbour_search_name(&self) -> &'static str {
        self.search.name()
    }

    /// One right-hand-side evaluation at the current state.
    pub fn evaluate(&mut self) {
        let n = self.particles.len();
        self.rates.resize(n);
        if self.params.pressure != PressureModel::Equation {
            let prm = &self.params;
            let p = &mut self.particles;
            let (kind, rho) = (&p.kind, &p.rho);
            p.p.par_iter_mut().enumerate().for_each(|(i, pr)| {
                if kind[i].is_fluid() {
                    *pr = prm.eos(rho[i]);
                }
            });
        }
        let radius = self.radius();
        let t0 = Instant::now();
        if self.skin.update(self.search.as_mut(), self.neighbour_skin, &self.particles.pos, radius, &self.periodic, &mut self.neighbours) {
            self.times.rebuilds += 1;
        }
        let t1 = Instant::now();
        boundary::update_wall_state(self);
        let (pt, vol) = (&self.particles, &mut self.vol);
        vol.resize(n, 0.0);
        vol.par_iter_mut().enumerate().for_each(|(i, v)| *v = pt.mass[i] / pt.rho[i]);
        let t2 = Instant::now();
        fit::smooth(self);
        dit::pack(self);
        let t3 = Instant::now();
        let t4;
        if dit::inviscid(&self.params) {
            // σ ≡ 0: one loop over the pairs for both passes (same results)
            dit::continuity_and_momentum(self);
            t4 = Instant::now();
        } else {
            dit::continuity_and_pressure(self);
            t4 = Instant::now();
            dit::momentum(self);
        }
        let t5 = Instant::now();
        let tm = &mut self.times;
        tm.neighbours += t1 - t0;
        tm.walls += t2 - t1;
        tm.fit += t3 - t2;
        tm.continuity += t4 - t3;
        tm.momentum += t5 - t4;
        tm.evaluations += 1;
    }

    /// The time step the rules allow now (needs a prior [`World::evaluate`]).
    pub fn allowed_dt(&self) -> f64 {
        let prm = &self.params;
        if let Some(dt) = prm.dt.fixed {
            return dt;
        }
        // maxima are exact whatever the grouping: the same Δt for every thread count
        let p = &self.particles;
        let (umax, amax) = (0..p.len())
            .into_par_iter()
            .filter(|&i| p.kind[i].is_fluid())
            .map(|i| (p.vel[i].norm(), self.rates.acc[i].norm()))
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        // acoustic limit on the particle spacing (docs/THEORY.md, "stability")
        let mut dt = prm.dt.cfl * prm.dx / (prm.c + umax);
        // the largest viscosity, with the eddy viscosity of an LES run
        let mut nu = prm.nu;
        if prm.smagorinsky > 0.0 {
            nu = (0..p.len())
                .into_par_iter()
                .filter(|&i| p.kind[i].is_fluid())
                .map(|i| prm.nu + crate::dit::eddy_viscosity(prm, &self.rates.grad_u[i]))
                .reduce(|| nu, f64::max);
        }
        if nu > 0.0 {
            dt = dt.min(prm.dt.viscous * prm.dx * prm.dx / nu);
        }
        if prm.pressure == PressureModel::Equation && prm.pressure_diffusion && prm.alpha > 0.0 {
            dt = dt.min(prm.dt.thermal * prm.h * prm.h / (prm.heat_ratio.max(1.0) * prm.alpha));
        }
        if amax > 0.0 {
            dt = dt.min(prm.dt.force * (prm.dx / amax).sqrt());
        }
        dt
    }

    fn save(&mut self) {
        let p = &self.particles;
        self.saved.pos.clone_from(&p.pos);
        self.saved.vel.clone_from(&p.vel);
        self.saved.rho.clone_from(&p.rho);
        self.saved.p.clone_from(&p.p);
    }

    /// The velocity that moves a particle (5.32): u, or ũ with `sph.motion = "smoothed"`;
    /// `None` when particles are frozen.
    #[inline(always)]
    fn motion_velocity(motion: Motion, u: &Vector<D>, u_s: &Vector<D>) -> Option<Vector<D>> {
        match motion {
            Motion::Defiltered => Some(*u),
            Motion::Smoothed => Some(*u_s),
            Motion::Frozen => None,
        }
    }

    /// `f(i, u, ρ, p, r, ũ)` on every fluid particle's evolved state, in parallel (each
    /// particle on its own: the same result for every thread count).
    fn update_fluid<F>(p: &mut Particles<D>, f: F)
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

    /// Half step from the saved state, y = y0 + h f: velocity, density and pressure from
    /// the last rates, then the position with the velocity just obtained (for smoothed
    /// motion, the ũ of the last evaluation).
    fn advance_from_saved(&mut self, h: f64) {
        let evolve_p = self.params.pressure == PressureModel::Equation;
        let motion = self.params.motion;
        let (sv, r) = (&self.saved, &self.rates);
        Self::update_fluid(&mut self.particles, |i, v, rho, pr, x, vs| {
            *v = sv.vel[i] + r.acc[i] * h;
            *rho = sv.rho[i] + r.drho[i] * h;
            if evolve_p {
                *pr = sv.p[i] + r.dp[i] * h;
            }
            if let Some(u) = Self::motion_velocity(motion, v, vs) {
                *x = sv.pos[i] + u * h;
            }
        });
    }

    /// The corrector's end: y1 = 2 y½ − y0, r1 = r0 + Δt u½.
    fn finish_from_saved(&mut self, dt: f64) {
        let evolve_p = self.params.pressure == PressureModel::Equation;
        let motion = self.params.motion;
        let (sv, per) = (&self.saved, &self.periodic);
        let periodic = per.is_periodic();
        Self::update_fluid(&mut self.particles, |i, v, rho, pr, x, vs| {
            if let Some(u_half) = Self::motion_velocity(motion, v, vs) {
                *x = sv.pos[i] + u_half * dt;
            }
            *v = *v * 2.0 - sv.vel[i];
            *rho = 2.0 * *rho - sv.rho[i];
            if evolve_p {
                *pr = 2.0 * *pr - sv.p[i];
            }
            if periodic {
                per.wrap(x);
            }
        });
    }

    fn place_moving_boundaries(&mut self, t: f64) {
        if self.motions.is_empty() {
            return;
        }

        for i in 0..self.particles.len() {
            if self.particles.kind[i] != Kind::MovingBoundary {
                continue;
            }
            let flag = self.particles.flag[i];
            if let Some((_, m)) = self.motions.iter().find(|(f, _)| *f == flag) {
                let (disp, vel) = m.at(t);
                self.particles.pos[i] = self.saved.pos[i] + disp - m.at(self.time).0;
                self.particles.vel[i] = vel;
            }
        }
    }

    /// One predictor–corrector step (Monaghan 1989, as (5.33)–(5.35)); returns Δt.
    ///
    /// On a non-finite field the world is put back to the state at the start of the step
    /// (the last good state) before the error is returned; a guard that stops the run
    /// leaves the state that tripped it (finite, for the user to inspect).
    pub fn step(&mut self) -> Result<f64, SolverError> {
        let started = Instant::now();
        let r = self.step_inner();
        self.times.steps += started.elapsed();
        r
    }

    fn step_inner(&mut self) -> Result<f64, SolverError> {
        if self.step == 0 && self.dt == 0.0 {
            self.evaluate();
        }
        let dt = self.allowed_dt();
        if dt.is_nan() || dt < self.params.dt.min {
            return Err(SolverError::DtCollapse { dt, min: self.params.dt.min, step: self.step, time: self.time });
        }
        self.save();
        let t0 = self.time;
        // predictor: y½ = y0 + Δt/2 f(y0)   (rates of the last evaluation are f(y0))
        self.advance_from_saved(0.5 * dt);
        self.place_moving_boundaries(t0 + 0.5 * dt);
        self.eval_time = t0 + 0.5 * dt;
        self.evaluate();
        // corrector: y½ = y0 + Δt/2 f(y½)
        self.advance_from_saved(0.5 * dt);
        // boundary work rate (6.12) at the half step
        let mut wdot = 0.0;
        for i in 0..self.particles.len() {
            if self.particles.kind[i].is_fluid() {
                wdot += self.rates.wall_force[i].dot(&self.particles.vel[i]);
            }
        }
        // the moving boundaries' power on the fluid at the half step (serial sum: the same
        // for every thread count)
        let pdot: f64 = self.rates.paddle_power.iter().sum();
        // final: y1 = 2 y½ − y0, r1 = r0 + Δt u½
        self.finish_from_saved(dt);
        self.place_moving_boundaries(t0 + dt);
        let (work0, dt0) = (self.boundary_work, self.dt);
        let pwork0 = self.paddle_work;
        self.boundary_work += wdot * dt;
        self.paddle_work += pdot * dt;
        self.time = t0 + dt;
        self.step += 1;
        self.dt = dt;
        if let Err(e) = self.check_finite() {
            self.paddle_work = pwork0;
            self.restore_saved(t0, work0, dt0);
            return Err(e);
        }
        crate::shifting::shift(self, dt);
        self.eval_time = self.time;
        self.consistent_on_error(|w| {
            w.guard_density()?;
            w.guard_escaped()?;
            w.guard_removed()
        })?;
        if self.reorder_every > 0 && self.step % self.reorder_every == 0 {
            self.reorder();
        }
        // rates at the new state: the next step's predictor and the diagnostics use them
        self.evaluate();
        self.consistent_on_error(|w| {
            if w.guard_neighbours()? {
                w.guard_removed()?;
                w.evaluate();
            }
            Ok(())
        })?;
        Ok(dt)
    }

    /// Run guards; if one stops the run after another removed particles in this step, the
    /// neighbour lists and rates still index the removed particles: evaluate again, so that
    /// the stopped state (which the caller writes out, diagnostics included) is consistent.
    fn consistent_on_error(&mut self, guards: impl FnOnce(&mut Self) -> Result<(), SolverError>) -> Result<(), SolverError> {
        let before = self.removed;
        let r = guards(self);
        if r.is_err() && self.removed != before {
            self.evaluate();
        }
        r
    }

    /// Back to the state saved at the start of the step.
    fn restore_saved(&mut self, t0: f64, work0: f64, dt0: f64) {
        let p = &mut self.particles;
        p.pos.clone_from(&self.saved.pos);
        p.vel.clone_from(&self.saved.vel);
        p.rho.clone_from(&self.saved.rho);
        p.p.clone_from(&self.saved.p);
        self.time = t0;
        self.step -= 1;
        self.boundary_work = work0;
        self.dt = dt0;
        self.eval_time = t0;
        self.evaluate();
    }

    /// One guard: with `Stop`, the error for the first particle (by index) that `hit`s;
    /// with `Remove`, remove every particle that hits. True if any was removed.
    fn guard(
        &mut self,
        guard: Guard,
        action: crate::params::GuardAction,
        hit: impl Fn(&Self, usize) -> bool + Sync,
        stop: impl FnOnce(&Self, usize) -> SolverError,
    ) -> Result<bool, SolverError> {
        let n = self.particles.len();
        if action == crate::params::GuardAction::Stop {
            return match (0..n).find(|&i| hit(self, i)) {
                Some(i) => Err(stop(self, i)),
                None => Ok(false),
            };
        }
        if !(0..n).into_par_iter().any(|i| hit(self, i)) {
            return Ok(false);
        }
        let mut keep = std::mem::take(&mut self.keep);
        keep.clear();
        keep.extend((0..n).map(|i| !hit(self, i)));
        self.keep = keep;
        Ok(self.remove_unkept(guard))
    }

    /// Remove (or stop at) fluid particles outside the domain box on its non-periodic axes.
    fn guard_escaped(&mut self) -> Result<(), SolverError> {
        let g = self.params.guards;
        let hit = |w: &Self, i: usize| {
            let x = &w.particles.pos[i];
            w.particles.kind[i].is_fluid() && (0..D).any(|k| w.periodic.period[k].is_none() && (x[k] < g.lo[k] || x[k] > g.hi[k]))
        };
        let stop = |w: &Self, i: usize| SolverError::Escaped { particle: i, pos: w.particles.pos[i].iter().copied().collect(), step: w.step, time: w.time };
        self.guard(Guard::Escaped, g.escaped, hit, stop).map(|_| ())
    }

    /// Remove (or stop at) fluid particles whose density is outside `guards.density`.
    fn guard_density(&mut self) -> Result<(), SolverError> {
        let g = self.params.guards;
        let [min, max] = g.density;
        let hit = |w: &Self, i: usize| w.particles.kind[i].is_fluid() && !(w.particles.rho[i] >= min && w.particles.rho[i] <= max);
        let stop = |w: &Self, i: usize| {
            let (rho, pos) = (w.particles.rho[i], w.particles.pos[i].iter().copied().collect());
            SolverError::DensityOut { particle: i, rho, min, max, pos, step: w.step, time: w.time }
        };
        self.guard(Guard::DensityOut, g.density_out, hit, stop).map(|_| ())
    }

    /// Stop once the guards have removed more than `guards.max_removed` of the fluid.
    fn guard_removed(&self) -> Result<(), SolverError> {
        let removed: u64 = self.removed.iter().sum();
        let max = self.params.guards.max_removed;
        if removed as f64 > max * self.fluid0 as f64 {
            return Err(SolverError::TooManyRemoved { removed, initial: self.fluid0, max, step: self.step, time: self.time });
        }
        Ok(())
    }

    /// Remove (or stop at) fluid particles with too few neighbours; true if any was removed.
    fn guard_neighbours(&mut self) -> Result<bool, SolverError> {
        let g = self.params.guards;
        if g.min_neighbours == 0 {
            return Ok(false);
        }
        let hit = |w: &Self, i: usize| w.particles.kind[i].is_fluid() && w.neighbours.of(i).len() < g.min_neighbours;
        let stop = |w: &Self, i: usize| SolverError::TooFewNeighbours {
            particle: i,
            neighbours: w.neighbours.of(i).len(),
            min: g.min_neighbours,
            pos: w.particles.pos[i].iter().copied().collect(),
            step: w.step,
            time: w.time,
        };
        self.guard(Guard::TooFewNeighbours, g.too_few_neighbours, hit, stop)
    }

    /// Record and remove the particles not marked in `self.keep`; true if any.
    fn remove_unkept(&mut self, guard: Guard) -> bool {
        let before = self.removals.len();
        for (i, &k) in self.keep.iter().enumerate() {
            if !k {
                self.removals.push(Removal { guard, particle: i, pos: self.particles.pos[i], step: self.step, time: self.time });
            }
        }
        let n = (self.removals.len() - before) as u64;
        if n == 0 {
            return false;
        }
        self.removed[guard as usize] += n;
        self.particles.retain(&self.keep);
        self.skin.invalidate();
        true
    }

    fn check_finite(&self) -> Result<(), SolverError> {
        let p = &self.particles;
        // a finite ρ ≤ 0 is for the density guard to remove, when it removes
        let g = self.params.guards;
        let guarded = g.density_out == crate::params::GuardAction::Remove && g.density[0] > 0.0;
        let bad = |i: usize| -> Option<&'static str> {
            if !p.kind[i].is_fluid() {
                None
            } else if !p.pos[i].iter().all(|x| x.is_finite()) {
                Some("position")
            } else if !p.vel[i].iter().all(|x| x.is_finite()) {
                Some("velocity")
            } else if !p.rho[i].is_finite() || (p.rho[i] <= 0.0 && !guarded) {
                Some("density")
            } else if !p.p[i].is_finite() {
                Some("pressure")
            } else {
                None
            }
        };
        // the first bad particle by index, whatever the thread count
        match (0..p.len()).into_par_iter().find_first(|&i| bad(i).is_some()) {
            None => Ok(()),
            Some(i) => Err(SolverError::NonFinite {
                field: bad(i).unwrap_or("state"),
                particle: i,
                pos: p.pos[i].iter().copied().collect(),
                step: self.step,
                time: self.time,
            }),
        }
    }

    /// Total kinetic energy ½ Σ m u² of the fluid.
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len()).filter(|&i| p.kind[i].is_fluid()).map(|i| 0.5 * p.mass[i] * p.vel[i].norm_squared()).sum()
    }

    /// Sort the particles in memory by the cell (of the support radius) they are in, then
    /// by id: a deterministic order, whatever the thread count, in which a particle's
    /// neighbours are close in memory. The rates of the next evaluation follow the order.
    pub fn reorder(&mut self) {
        let n = self.particles.len();
        if n == 0 {
            return;
        }
        let size = self.radius();
        let mut lo = self.particles.pos[0];
        let mut hi = lo;
        for x in &self.particles.pos {
            for k in 0..D {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let cells = |k: usize| (((hi[k] - lo[k]) / size).floor() as u64) + 1;
        let p = &self.particles;
        self.reorder_keys.clear();
        self.reorder_keys.extend((0..n).map(|i| {
            // row-major over the cells, the last axis slowest
            let mut key = 0u64;
            for k in (0..D).rev() {
                key = key * cells(k) + ((p.pos[i][k] - lo[k]) / size).floor() as u64;
            }
            (key, p.id[i], i as u32)
        }));
        self.reorder_keys.sort_unstable();
        self.reorder_perm.clear();
        self.reorder_perm.extend(self.reorder_keys.iter().map(|k| k.2));
        self.particles.permute(&self.reorder_perm, &mut self.reorder_scratch);
        self.skin.invalidate();
    }

    /// Mark (ψ = 1, for good) the fluid particles inside the box [lo, hi] (8.3.3).
    pub fn mark_control_volume(&mut self, lo: &[f64; D], hi: &[f64; D]) {
        let p = &mut self.particles;
        for i in 0..p.len() {
            if p.kind[i].is_fluid() && !p.psi[i] && (0..D).all(|k| p.pos[i][k] >= lo[k] && p.pos[i][k] <= hi[k]) {
                p.psi[i] = true;
            }
        }
    }

    /// Potential energy −Σ m g·r of the fluid.
    pub fn potential_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len()).filter(|&i| p.kind[i].is_fluid()).map(|i| -p.mass[i] * self.params.gravity.dot(&p.pos[i])).sum()
    }
}
