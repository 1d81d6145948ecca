//! The simulation façade: the run state, the model (scheme, walls, forcing, time-step rule,
//! guards), the neighbour search and the workspaces, and the time loop
//! {neighbours → walls → FIT → DIT → integrate} that sequences the passes.
//!
//! Every per-particle quantity is a sum over that particle's sorted neighbour list,
//! evaluated in parallel over particles (rayon): the result does not depend on the
//! number of threads, bit for bit.

mod timing;

pub use timing::PhaseTimes;

use crate::boundary::{self, extrapolation::WallWork, WallModel};
use crate::case::Integrator;
use crate::filters::kernel_table::KernelTable;
use crate::neighbours::{NeighbourList, NeighbourSearch, Periodicity, Skin};
use crate::particles::{bytes_of, reorder::Reorder, Kind, Particles};
use crate::passes::dit::{self, Continuity, Fused, Momentum};
use crate::passes::rates::{Matrix, Rates};
use crate::passes::terms::Neighbourhood;
use crate::passes::density_gradient::DensityGradient;
use crate::passes::viscous_defilter::ViscousOffset;
use crate::passes::{self, Packed, PairKernel};
use crate::scheme::{shifting::ShiftWork, Forcing, Scheme};
use crate::time::guards::GuardWork;
use crate::time::{GuardRules, Stepper, Removal, RunState, SolverError, StepRule};
use rayon::prelude::*;
use std::time::Instant;

/// The model of a run: how its equations are discretised and what bounds and drives it.
#[derive(Clone, Debug)]
pub struct Model<const D: usize> {
    /// the method
    pub scheme: Scheme<D>,
    /// the walls
    pub wall: WallModel<D>,
    /// gravity and body forces
    pub forcing: Forcing<D>,
    /// the Δt rule
    pub step_rule: StepRule,
    /// the checks after every step
    pub guards: GuardRules<D>,
}

/// Each pass's buffers, kept to reuse their capacity (no allocation in the time loop).
#[derive(Clone, Debug, Default)]
struct Workspaces<const D: usize> {
    /// dΩ_j = m_j/ρ_j of every particle, set by each evaluation once the walls' ρ is known
    vol: Vec<f64>,
    /// the fields the DIT passes read, packed per particle
    packed: Vec<Packed<D>>,
    wall: WallWork,
    sigma_wall: Vec<Matrix<D>>,
    /// C_i of the corrected pressure gradient (`sph.pressure_gradient_correction`)
    correction: Vec<Matrix<D>>,
    /// β L(u)_i of the de-filtered Morris term (`viscosity.defilter`)
    viscous_offset: Vec<crate::particles::Vector<D>>,
    /// ⟨∇ρ⟩_i of δ-SPH in Antuono et al.'s form (`pressure.delta_gradients`)
    density_gradient: Vec<crate::particles::Vector<D>>,
    shifts: ShiftWork<D>,
    /// δ+-SPH's free surface at the evaluated state and whether each particle is at it or
    /// has it in its support (`sph.gradient_correction_free_surface`)
    surface: Vec<crate::scheme::free_surface::SurfacePoint<D>>,
    near_surface: Vec<bool>,
    guards: GuardWork<D>,
    reorder: Reorder<D>,
    /// the DIT pair loop's block buffers
    pairs: dit::PairBuffers,
}

/// The simulation: a run's state, its model, the neighbour search and the passes' workspaces.
pub struct World<const D: usize> {
    /// the run state: particles, clock, works, guard counters
    pub state: RunState<D>,
    /// the method
    pub scheme: Scheme<D>,
    /// the walls
    pub wall: WallModel<D>,
    /// gravity and body forces
    pub forcing: Forcing<D>,
    /// the Δt rule
    pub step_rule: StepRule,
    /// the checks after every step
    pub guards: GuardRules<D>,
    /// w, φ_n and their derivatives, tabulated
    pub table: KernelTable,
    /// the periodic axes of the box
    pub periodic: Periodicity<D>,
    /// the neighbour lists of the last evaluation
    pub neighbours: NeighbourList,
    /// the rates of the last evaluation
    pub rates: Rates<D>,
    /// the time of the state being evaluated (t, or t + Δt/2 in the predictor–corrector's
    /// middle evaluation): time-dependent forcing is taken there
    pub eval_time: f64,
    /// sort the particles by cell every this many steps (0 = never)
    pub reorder_every: u64,
    /// the neighbour lists' skin, a fraction of the support radius (`sph.neighbour_skin`;
    /// 0 = search at every evaluation)
    pub neighbour_skin: f64,
    /// particles per block of the DIT's pair loop ([`dit::run`]; the results do not depend on
    /// it, 1 is the gather: test `the_pair_loop_s_blocks_leave_every_rate_bit_for_bit`)
    pub pair_block: usize,
    /// where the time goes
    pub times: PhaseTimes,
    search: Box<dyn NeighbourSearch<D>>,
    skin: Skin<D>,
    integrator: Stepper<D>,
    work: Workspaces<D>,
    /// fluid particles at set-up (the guards' reference count)
    fluid0: usize,
}

impl<const D: usize> World<D> {
    /// A world at t = 0 with these particles and this model.
    pub fn new(particles: Particles<D>, model: Model<D>, table: KernelTable, periodic: Periodicity<D>, search: Box<dyn NeighbourSearch<D>>) -> Self {
        let n = particles.len();
        let fluid0 = particles.count(Kind::Fluid);
        let Model { scheme, wall, forcing, step_rule, guards } = model;
        let mut rates = Rates::default();
        rates.resize(n);
        World {
            state: RunState::new(particles),
            scheme,
            wall,
            forcing,
            step_rule,
            guards,
            table,
            periodic,
            neighbours: NeighbourList::default(),
            rates,
            eval_time: 0.0,
            reorder_every: 0,
            neighbour_skin: 0.0,
            pair_block: dit::BLOCK,
            times: PhaseTimes::default(),
            search,
            skin: Skin::default(),
            integrator: Stepper::default(),
            work: Workspaces::default(),
            fluid0,
        }
    }

    /// The particles (the run state's).
    pub fn particles(&self) -> &Particles<D> {
        &self.state.particles
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.state.clock.time
    }

    /// The packed fields of the last evaluation (empty before the first).
    pub fn packed(&self) -> &[Packed<D>] {
        &self.work.packed
    }

    /// The pair kernel over the last evaluation's packed fields.
    pub fn pair_kernel(&self) -> PairKernel<'_, D> {
        PairKernel::new(&self.work.packed, &self.periodic, &self.table, self.scheme.h, self.scheme.surface.pair)
    }

    /// ∇u of every particle at the last evaluation: the pass's own where the scheme sums it
    /// (σ, shifting: [`crate::scheme::VelocityDivergence::gradient`]), else summed now by
    /// [`Self::sum_velocity_gradients`] (only diagnostics read it then).
    pub fn velocity_gradients(&self) -> Vec<Matrix<D>> {
        if self.scheme.divergence.gradient {
            self.rates.continuity.iter().map(|r| r.grad_u).collect()
        } else {
            self.sum_velocity_gradients()
        }
    }

    /// ∇u of the last evaluation summed again: the divergence term's pass over the same
    /// packed fields and neighbour lists, so the same operations in the same order as the
    /// evaluation's pass would have taken (the same bits; test
    /// `velocity_gradients_on_demand_are_the_pass_s_bit_for_bit`). Zero before a first evaluation.
    pub fn sum_velocity_gradients(&self) -> Vec<Matrix<D>> {
        let n = self.rates.continuity.len();
        let mut out = vec![crate::passes::rates::ContinuityRate::<D>::default(); n];
        if self.work.packed.len() == n && self.neighbours.lists.len() == n {
            let div = crate::scheme::VelocityDivergence { gradient: true, ..self.scheme.divergence };
            let nb = Neighbourhood { normal: &self.state.particles.normal, ..Neighbourhood::EMPTY };
            dit::run(&Continuity(&div), &self.pair_kernel(), &nb, &self.neighbours, self.pair_block, &self.work.pairs, out.par_iter_mut());
        }
        out.into_iter().map(|r| r.grad_u).collect()
    }

    /// The particles removed by the guards since the last call.
    pub fn drain_removals(&mut self) -> std::vec::Drain<'_, Removal<D>> {
        self.work.guards.removals.drain(..)
    }

    /// Heap bytes the world holds: every per-particle buffer (by capacity), the neighbour
    /// lists and the search's own arrays; the kernel table and the motions are not counted
    /// (they do not grow with the particles).
    pub fn memory_bytes(&self) -> usize {
        let w = &self.work;
        let work = bytes_of(&w.vol) + bytes_of(&w.packed) + w.wall.memory_bytes() + bytes_of(&w.sigma_wall) + bytes_of(&w.correction) + bytes_of(&w.viscous_offset) + bytes_of(&w.density_gradient) + w.shifts.memory_bytes() + bytes_of(&w.surface) + bytes_of(&w.near_surface) + w.guards.memory_bytes() + w.reorder.memory_bytes() + w.pairs.memory_bytes();
        self.state.particles.memory_bytes()
            + self.rates.memory_bytes()
            + self.integrator.memory_bytes()
            + work
            + self.neighbours.memory_bytes()
            + self.skin.memory_bytes()
            + self.search.memory_bytes()
    }

    /// Kernel support radius in metres.
    pub fn radius(&self) -> f64 {
        self.table.support() * self.scheme.h
    }

    /// The neighbour-search backend's name.
    pub fn neighbour_search_name(&self) -> &'static str {
        self.search.name()
    }

    /// One right-hand-side evaluation at the current state.
    pub fn evaluate(&mut self) {
        let n = self.state.particles.len();
        self.rates.resize(n);
        let radius = self.radius();
        let (scheme, h, block) = (&self.scheme, self.scheme.h, self.pair_block);
        let pt = &mut self.state.particles;
        if !scheme.closure.evolves_pressure() {
            let (closure, kind, rho) = (&scheme.closure, &pt.kind, &pt.rho);
            pt.p.par_iter_mut().enumerate().for_each(|(i, pr)| {
                if kind[i].is_fluid() {
                    *pr = closure.eos(rho[i]);
                }
            });
        }
        let t0 = Instant::now();
        if self.skin.update(self.search.as_mut(), self.neighbour_skin, &pt.pos, radius, &self.periodic, &mut self.neighbours) {
            self.times.rebuilds += 1;
        }
        let t1 = Instant::now();
        let (nl, per, table, w) = (&self.neighbours, &self.periodic, &self.table, &mut self.work);
        boundary::extrapolation::update(&self.wall, pt, nl, per, table, h, self.eval_time, &mut w.wall);
        w.vol.resize(n, 0.0);
        w.vol.par_iter_mut().enumerate().for_each(|(i, v)| *v = pt.mass[i] / pt.rho[i]);
        let t2 = Instant::now();
        passes::fit::smooth(pt, &w.vol, nl, per, table, h, scheme.fit, block, &w.pairs);
        if scheme.divergence.correction && scheme.divergence.free_surface {
            crate::scheme::free_surface::detect(pt, nl, per, table, h, block, &w.pairs, &mut w.surface);
            let surf = &w.surface;
            w.near_surface.resize(n, false);
            w.near_surface.par_iter_mut().enumerate().for_each(|(i, near)| {
                *near = surf[i].surface || nl.of(i).iter().any(|&j| surf[j as usize].surface);
            });
        }
        let near: &[bool] = if scheme.divergence.correction && scheme.divergence.free_surface { &w.near_surface } else { &[] };
        let (surface, gradient) = (&scheme.surface, &scheme.pressure_gradient);
        passes::pack(pt, &w.vol, scheme.divergence.full_support, near, |c| surface.theta(c), |p, rho| gradient.p_over_rho(p, rho), &mut w.packed);
        let t3 = Instant::now();
        let kernel = PairKernel::new(&w.packed, per, table, h, scheme.surface.pair);
        if scheme.pressure_gradient.corrected {
            passes::correction::inverse_moments(&kernel, nl, &pt.completeness, &mut w.correction);
        }
        let correction: &[Matrix<D>] = if scheme.pressure_gradient.corrected { &w.correction } else { &[] };
        // the fields the DIT reads of the neighbours: one loop before it for all that are asked
        let defilter = scheme.laminar.as_ref().filter(|l| l.beta > 0.0).map(|l| ViscousOffset::new(l, &kernel));
        let antuono = scheme.density_diffusion.as_ref().filter(|d| d.gradients).map(|d| DensityGradient::new(d, &kernel));
        let (offsets, gradients) = (defilter.is_some(), antuono.is_some());
        let empty = &Neighbourhood::EMPTY;
        for (asked, v) in [(offsets, &mut w.viscous_offset), (gradients, &mut w.density_gradient)] {
            if asked {
                v.resize(n, crate::particles::Vector::<D>::zeros());
            }
        }
        match (defilter, antuono) {
            (Some(a), Some(b)) => dit::run(&Fused(a, b), &kernel, empty, nl, block, &w.pairs, w.viscous_offset.par_iter_mut().zip(w.density_gradient.par_iter_mut())),
            (Some(a), None) => dit::run(&a, &kernel, empty, nl, block, &w.pairs, w.viscous_offset.par_iter_mut()),
            (None, Some(b)) => dit::run(&b, &kernel, empty, nl, block, &w.pairs, w.density_gradient.par_iter_mut()),
            (None, None) => {}
        }
        let viscous_offset: &[crate::particles::Vector<D>] = if offsets { &w.viscous_offset } else { &[] };
        let density_gradient: &[crate::particles::Vector<D>] = if gradients { &w.density_gradient } else { &[] };
        let momentum = Momentum { terms: scheme.momentum_terms(&self.wall.term), body: self.forcing.at(self.eval_time) };
        let rates = &mut self.rates;
        let t4;
        if scheme.viscosity.is_none() {
            // σ ≡ 0: pass B reads nothing pass A writes, one loop over the pairs for both
            let nb = Neighbourhood { normal: &pt.normal, continuity: &[], correction, viscous_offset, density_gradient };
            let pass = Fused(Continuity(scheme.continuity_terms()), momentum);
            dit::run(&pass, &kernel, &nb, nl, block, &w.pairs, rates.continuity.par_iter_mut().zip(rates.momentum.par_iter_mut()));
            t4 = Instant::now();
        } else {
            let nb = Neighbourhood { normal: &pt.normal, continuity: &[], correction, viscous_offset, density_gradient };
            dit::run(&Continuity(scheme.continuity_terms()), &kernel, &nb, nl, block, &w.pairs, rates.continuity.par_iter_mut());
            boundary::stress::continue_into_walls(pt, nl, per, table, h, &mut rates.continuity, &mut w.sigma_wall);
            t4 = Instant::now();
            let nb = Neighbourhood { normal: &pt.normal, continuity: &rates.continuity, correction, viscous_offset, density_gradient };
            dit::run(&momentum, &kernel, &nb, nl, block, &w.pairs, rates.momentum.par_iter_mut());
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

    /// The time step the rule allows now (needs a prior [`World::evaluate`]).
    pub fn allowed_dt(&self) -> f64 {
        self.step_rule.allowed(&self.scheme, &self.state.particles, &self.rates)
    }

    /// One step of the case's integrator (the predictor–corrector (5.33)–(5.35) or Verlet,
    /// `time.integrator`); returns Δt.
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
        let clock = self.state.clock;
        if clock.step == 0 && clock.dt == 0.0 {
            self.evaluate();
        }
        let dt = self.allowed_dt();
        if dt.is_nan() || dt < self.step_rule.min {
            return Err(SolverError::DtCollapse { dt, min: self.step_rule.min, step: clock.step, time: clock.time });
        }
        let history = self.step_rule.integrator == Integrator::Verlet;
        self.integrator.save(&self.state.particles, history);
        let t0 = clock.time;
        let (wdot, pdot) = match self.step_rule.integrator {
            Integrator::PredictorCorrector => self.advance_predictor_corrector(t0, dt),
            Integrator::Verlet => self.advance_verlet(t0, dt),
        };
        let (clock0, works0) = (self.state.clock, self.state.works);
        self.state.works.boundary += wdot * dt;
        self.state.works.paddle += pdot * dt;
        self.state.clock.time = t0 + dt;
        self.state.clock.step += 1;
        self.state.clock.dt = dt;
        self.state.clock.verlet_steps = if history { clock.verlet_steps + 1 } else { 0 };
        if let Err(e) = self.guards.check_finite(&self.state) {
            // back to the state saved at the start of the step, clock and works included
            self.integrator.restore(&mut self.state.particles, history);
            (self.state.clock, self.state.works) = (clock0, works0);
            self.eval_time = t0;
            self.evaluate();
            return Err(e);
        }
        if let Some(s) = &self.scheme.shifting {
            s.shift(&mut self.state.particles, &self.neighbours, &self.periodic, &self.table, &self.rates.continuity, &mut self.work.shifts, dt, self.pair_block);
        }
        self.eval_time = self.state.clock.time;
        self.consistent_on_error(|w| {
            w.guard_density()?;
            w.guard_escaped()?;
            w.guards.removed(&w.state, w.fluid0)
        })?;
        if self.reorder_every > 0 && self.state.clock.step % self.reorder_every == 0 {
            self.reorder();
        }
        // rates at the new state: the next step's predictor and the diagnostics use them
        self.evaluate();
        self.consistent_on_error(|w| {
            if w.guard_neighbours()? {
                w.guards.removed(&w.state, w.fluid0)?;
                w.evaluate();
            }
            Ok(())
        })?;
        Ok(dt)
    }

    /// The predictor–corrector's step from t0 to t0 + Δt (5.33)–(5.35), with the boundary
    /// work rate (6.12) and the moving boundaries' power at the half step.
    fn advance_predictor_corrector(&mut self, t0: f64, dt: f64) -> (f64, f64) {
        let (motion, evolve_p) = (self.scheme.motion, self.scheme.closure.evolves_pressure());
        // predictor: y½ = y0 + Δt/2 f(y0)   (rates of the last evaluation are f(y0))
        self.integrator.advance(&mut self.state.particles, &self.rates, 0.5 * dt, motion, evolve_p);
        self.wall.place_moving(&mut self.state.particles, self.integrator.start_positions(), t0, t0 + 0.5 * dt);
        self.eval_time = t0 + 0.5 * dt;
        self.evaluate();
        // corrector: y½ = y0 + Δt/2 f(y½)
        self.integrator.advance(&mut self.state.particles, &self.rates, 0.5 * dt, motion, evolve_p);
        let powers = self.wall_powers();
        // final: y1 = 2 y½ − y0, r1 = r0 + Δt u½
        self.integrator.finish(&mut self.state.particles, dt, motion, evolve_p, &self.periodic);
        self.wall.place_moving(&mut self.state.particles, self.integrator.start_positions(), t0, t0 + dt);
        powers
    }

    /// The Verlet step from t0 to t0 + Δt with the rates of the state at t0 (one evaluation
    /// per step: the one at the end of the step); the wall powers at t0.
    fn advance_verlet(&mut self, t0: f64, dt: f64) -> (f64, f64) {
        let (motion, evolve_p) = (self.scheme.motion, self.scheme.closure.evolves_pressure());
        let clock = self.state.clock;
        // the first step after a start or a predictor–corrector step has no u^{n−1}
        let euler = clock.verlet_steps % self.step_rule.euler_every == 0;
        let powers = self.wall_powers();
        self.integrator.verlet(&mut self.state.particles, &self.rates, dt, clock.dt, euler, motion, evolve_p, &self.periodic);
        self.wall.place_moving(&mut self.state.particles, self.integrator.start_positions(), t0, t0 + dt);
        powers
    }

    /// The boundary work rate (6.12), Σ_fluid f_wall·u, and the moving boundaries' power on
    /// the fluid, of the last evaluation's rates and the current velocities (serial sums:
    /// the same for every thread count).
    fn wall_powers(&self) -> (f64, f64) {
        let pt = &self.state.particles;
        let mut wdot = 0.0;
        for i in 0..pt.len() {
            if pt.kind[i].is_fluid() {
                wdot += self.rates.momentum[i].wall_force.dot(&pt.vel[i]);
            }
        }
        (wdot, self.rates.paddle_power())
    }

    /// Run guards; if one stops the run after another removed particles in this step, the
    /// neighbour lists and rates still index the removed particles: evaluate again, so that
    /// the stopped state (which the caller writes out, diagnostics included) is consistent.
    fn consistent_on_error(&mut self, guards: impl FnOnce(&mut Self) -> Result<(), SolverError>) -> Result<(), SolverError> {
        let before = self.state.removed;
        let r = guards(self);
        if r.is_err() && self.state.removed != before {
            self.evaluate();
        }
        r
    }

    /// A guard's removals invalidate the neighbour candidates.
    fn removed_some(&mut self, removed: bool) -> bool {
        if removed {
            self.skin.invalidate();
        }
        removed
    }

    fn guard_density(&mut self) -> Result<(), SolverError> {
        let r = self.guards.density(&mut self.state, &mut self.work.guards)?;
        self.removed_some(r);
        Ok(())
    }

    fn guard_escaped(&mut self) -> Result<(), SolverError> {
        let r = self.guards.escaped(&mut self.state, &self.periodic, &mut self.work.guards)?;
        self.removed_some(r);
        Ok(())
    }

    fn guard_neighbours(&mut self) -> Result<bool, SolverError> {
        let r = self.guards.neighbours(&mut self.state, &self.neighbours, &mut self.work.guards)?;
        Ok(self.removed_some(r))
    }

    /// Total kinetic energy ½ Σ m u² of the fluid.
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.state.particles;
        (0..p.len()).filter(|&i| p.kind[i].is_fluid()).map(|i| 0.5 * p.mass[i] * p.vel[i].norm_squared()).sum()
    }

    /// Sort the particles in memory by the cell (of the support radius) they are in, then
    /// by id: a deterministic order in which a particle's neighbours are close in memory.
    /// The rates of the next evaluation follow the order.
    pub fn reorder(&mut self) {
        let size = self.radius();
        self.work.reorder.apply(&mut self.state.particles, size);
        self.skin.invalidate();
    }

    /// Mark (ψ = 1, for good) the fluid particles inside the box [lo, hi] (8.3.3).
    pub fn mark_control_volume(&mut self, lo: &[f64], hi: &[f64]) {
        let p = &mut self.state.particles;
        for i in 0..p.len() {
            if p.kind[i].is_fluid() && !p.psi[i] && (0..D).all(|k| p.pos[i][k] >= lo[k] && p.pos[i][k] <= hi[k]) {
                p.psi[i] = true;
            }
        }
    }

    /// Potential energy −Σ m g·r of the fluid.
    pub fn potential_energy(&self) -> f64 {
        let p = &self.state.particles;
        (0..p.len()).filter(|&i| p.kind[i].is_fluid()).map(|i| -p.mass[i] * self.forcing.gravity.dot(&p.pos[i])).sum()
    }
}
