//! Checks after every step: fluid particles outside the domain box, with fewer
//! than `guards.min_neighbours` neighbours, or with a density outside `guards.density_range`
//! are removed (and counted) or stop the run; non-finite fields and a collapsing Δt always
//! stop it.

use super::state::RunState;
use crate::case::GuardAction;
use crate::neighbours::{NeighbourList, Periodicity};
use crate::particles::{Vector, REDUCTION_CHUNK};
use rayon::prelude::*;

/// The first index in 0..n with `hit`, whatever the thread count: the first hit of the
/// first chunk that has one ([`REDUCTION_CHUNK`] particles per parallel item).
fn first_index(n: usize, hit: impl Fn(usize) -> bool + Sync) -> Option<usize> {
    const CHUNK: usize = REDUCTION_CHUNK;
    (0..n.div_ceil(CHUNK)).into_par_iter().find_map_first(|c| (c * CHUNK..n.min((c + 1) * CHUNK)).find(|&i| hit(i)))
}

/// Errors that stop a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// A fluid particle has a non-finite position, velocity, density or pressure (or ρ ≤ 0
    /// where the density guard does not remove it).
    #[error("non-finite {field} at particle {particle} (position {pos:?}) at step {step}, t = {time:.6} s")]
    NonFinite {
        /// which field: position, velocity, density or pressure
        field: &'static str,
        /// particle index
        particle: usize,
        /// its position (m)
        pos: Vec<f64>,
        /// step number
        step: u64,
        /// simulated time (s)
        time: f64,
    },
    /// The allowed Δt fell below `time.min_dt` (or is NaN).
    #[error("time step collapsed to {dt:.3e} s (floor {min:.3e}) at step {step}, t = {time:.6} s")]
    DtCollapse {
        /// the allowed Δt (s)
        dt: f64,
        /// the floor `time.min_dt` (s)
        min: f64,
        /// step number
        step: u64,
        /// simulated time (s)
        time: f64,
    },
    /// A fluid particle left the domain box, with `guards.escaped = "stop"`.
    #[error("fluid particle {particle} left the domain (position {pos:?}) at step {step}, t = {time:.6} s (guards.escaped = \"stop\")")]
    Escaped {
        /// particle index
        particle: usize,
        /// its position (m)
        pos: Vec<f64>,
        /// step number
        step: u64,
        /// simulated time (s)
        time: f64,
    },
    /// The guards have removed more than `guards.max_removed` of the fluid particles.
    #[error("the guards have removed {removed} of {initial} fluid particles, more than guards.max_removed = {max} (the run has blown up) at step {step}, t = {time:.6} s")]
    TooManyRemoved {
        /// fluid particles removed so far, by every guard
        removed: u64,
        /// fluid particles at set-up
        initial: usize,
        /// the fraction `guards.max_removed`
        max: f64,
        /// step number
        step: u64,
        /// simulated time (s)
        time: f64,
    },
    /// A fluid particle has fewer than `guards.min_neighbours` neighbours, with
    /// `guards.too_few_neighbours = "stop"`.
    #[error("fluid particle {particle} has {neighbours} neighbours, fewer than guards.min_neighbours = {min} (position {pos:?}) at step {step}, t = {time:.6} s")]
    TooFewNeighbours {
        /// particle index
        particle: usize,
        /// its neighbour count
        neighbours: usize,
        /// `guards.min_neighbours`
        min: usize,
        /// its position (m)
        pos: Vec<f64>,
        /// step number
        step: u64,
        /// simulated time (s)
        time: f64,
    },
    /// A fluid particle's density is outside `guards.density_range`, with
    /// `guards.density_out = "stop"`.
    #[error("fluid particle {particle} has density {rho:.1} kg/m³, outside guards.density_range ({min:.1}–{max:.1} kg/m³) (position {pos:?}) at step {step}, t = {time:.6} s")]
    DensityOut {
        /// particle index
        particle: usize,
        /// its de-filtered density ρ (kg/m³)
        rho: f64,
        /// lower bound of the density range (kg/m³)
        min: f64,
        /// upper bound of the density range (kg/m³)
        max: f64,
        /// its position (m)
        pos: Vec<f64>,
        /// step number
        step: u64,
        /// simulated time (s)
        time: f64,
    },
}

/// Why a guard removed a particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Guard {
    /// it left the domain box
    Escaped,
    /// fewer than `guards.min_neighbours` neighbours
    TooFewNeighbours,
    /// density outside `guards.density_range`
    DensityOut,
}

/// A particle removed by a guard: its index before removal, position, step and time.
#[derive(Clone, Debug, PartialEq)]
pub struct Removal<const D: usize> {
    /// the guard that removed it
    pub guard: Guard,
    /// its index before removal
    pub particle: usize,
    /// its position (m)
    pub pos: Vector<D>,
    /// step number
    pub step: u64,
    /// simulated time (s)
    pub time: f64,
}

/// The guards' settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuardRules<const D: usize> {
    /// the domain box; a fluid particle outside it (on a non-periodic axis) has escaped
    pub lo: Vector<D>,
    /// upper corner of the domain box (m)
    pub hi: Vector<D>,
    /// what happens to a particle that escaped
    pub escaped: GuardAction,
    /// 0 = no check
    pub min_neighbours: usize,
    /// what happens to a particle with fewer than `min_neighbours` neighbours
    pub too_few_neighbours: GuardAction,
    /// [min, max] density (kg/m³) of a fluid particle
    pub density: [f64; 2],
    /// what happens to a particle whose density is outside `density`
    pub density_out: GuardAction,
    /// the run stops once the guards have removed more than this fraction of the fluid
    pub max_removed: f64,
}

impl<const D: usize> GuardRules<D> {
    /// No box (nothing escapes), no neighbour or density check.
    pub fn none() -> Self {
        GuardRules {
            lo: Vector::<D>::repeat(f64::NEG_INFINITY),
            hi: Vector::<D>::repeat(f64::INFINITY),
            escaped: GuardAction::Remove,
            min_neighbours: 0,
            too_few_neighbours: GuardAction::Stop,
            density: [0.0, f64::INFINITY],
            density_out: GuardAction::Stop,
            max_removed: 1.0,
        }
    }

    /// The first fluid particle (by index, whatever the thread count) with a non-finite
    /// field (a finite ρ ≤ 0 is for the density guard to remove, when it removes).
    pub fn check_finite(&self, st: &RunState<D>) -> Result<(), SolverError> {
        let p = &st.particles;
        let guarded = self.density_out == GuardAction::Remove && self.density[0] > 0.0;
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
        match first_index(p.len(), |i| bad(i).is_some()) {
            None => Ok(()),
            Some(i) => Err(SolverError::NonFinite {
                field: bad(i).unwrap_or("state"),
                particle: i,
                pos: p.pos[i].iter().copied().collect(),
                step: st.clock.step,
                time: st.clock.time,
            }),
        }
    }

    /// Remove (or stop at) fluid particles outside the domain box on its non-periodic axes.
    pub fn escaped(&self, st: &mut RunState<D>, per: &Periodicity<D>, work: &mut GuardWork<D>) -> Result<bool, SolverError> {
        let (lo, hi) = (self.lo, self.hi);
        let hit = |st: &RunState<D>, i: usize| {
            let x = &st.particles.pos[i];
            st.particles.kind[i].is_fluid() && (0..D).any(|k| per.period[k].is_none() && (x[k] < lo[k] || x[k] > hi[k]))
        };
        let stop = |st: &RunState<D>, i: usize| SolverError::Escaped { particle: i, pos: st.particles.pos[i].iter().copied().collect(), step: st.clock.step, time: st.clock.time };
        work.guard(st, Guard::Escaped, self.escaped, hit, stop)
    }

    /// Remove (or stop at) fluid particles whose density is outside the range.
    pub fn density(&self, st: &mut RunState<D>, work: &mut GuardWork<D>) -> Result<bool, SolverError> {
        let [min, max] = self.density;
        let hit = |st: &RunState<D>, i: usize| st.particles.kind[i].is_fluid() && !(st.particles.rho[i] >= min && st.particles.rho[i] <= max);
        let stop = |st: &RunState<D>, i: usize| {
            let (rho, pos) = (st.particles.rho[i], st.particles.pos[i].iter().copied().collect());
            SolverError::DensityOut { particle: i, rho, min, max, pos, step: st.clock.step, time: st.clock.time }
        };
        work.guard(st, Guard::DensityOut, self.density_out, hit, stop)
    }

    /// Remove (or stop at) fluid particles with too few neighbours in `nl`.
    pub fn neighbours(&self, st: &mut RunState<D>, nl: &NeighbourList, work: &mut GuardWork<D>) -> Result<bool, SolverError> {
        let min = self.min_neighbours;
        if min == 0 {
            return Ok(false);
        }
        let hit = |st: &RunState<D>, i: usize| st.particles.kind[i].is_fluid() && nl.of(i).len() < min;
        let stop = |st: &RunState<D>, i: usize| SolverError::TooFewNeighbours {
            particle: i,
            neighbours: nl.of(i).len(),
            min,
            pos: st.particles.pos[i].iter().copied().collect(),
            step: st.clock.step,
            time: st.clock.time,
        };
        work.guard(st, Guard::TooFewNeighbours, self.too_few_neighbours, hit, stop)
    }

    /// Stop once the guards have removed more than `max_removed` of the `fluid0` fluid
    /// particles of the set-up.
    pub fn removed(&self, st: &RunState<D>, fluid0: usize) -> Result<(), SolverError> {
        let removed = st.removed.total();
        if removed as f64 > self.max_removed * fluid0 as f64 {
            return Err(SolverError::TooManyRemoved { removed, initial: fluid0, max: self.max_removed, step: st.clock.step, time: st.clock.time });
        }
        Ok(())
    }
}

/// The guards' workspace and their log: which particles to keep, and the removals since
/// the caller last drained them.
#[derive(Clone, Debug, Default)]
pub struct GuardWork<const D: usize> {
    keep: Vec<bool>,
    /// the removals since the caller last drained the log
    pub removals: Vec<Removal<D>>,
}

impl<const D: usize> GuardWork<D> {
    /// One guard: with `Stop`, the error for the first particle (by index) that `hit`s;
    /// with `Remove`, remove every particle that hits. True if any was removed.
    fn guard(
        &mut self,
        st: &mut RunState<D>,
        guard: Guard,
        action: GuardAction,
        hit: impl Fn(&RunState<D>, usize) -> bool + Sync,
        stop: impl FnOnce(&RunState<D>, usize) -> SolverError,
    ) -> Result<bool, SolverError> {
        let n = st.particles.len();
        if action == GuardAction::Stop {
            return match (0..n).find(|&i| hit(st, i)) {
                Some(i) => Err(stop(st, i)),
                None => Ok(false),
            };
        }
        if first_index(n, |i| hit(st, i)).is_none() {
            return Ok(false);
        }
        self.keep.clear();
        self.keep.extend((0..n).map(|i| !hit(st, i)));
        Ok(self.remove_unkept(st, guard))
    }

    /// Record and remove the particles not marked to keep; true if any.
    fn remove_unkept(&mut self, st: &mut RunState<D>, guard: Guard) -> bool {
        let before = self.removals.len();
        for (i, &k) in self.keep.iter().enumerate() {
            if !k {
                self.removals.push(Removal { guard, particle: i, pos: st.particles.pos[i], step: st.clock.step, time: st.clock.time });
            }
        }
        let n = (self.removals.len() - before) as u64;
        if n == 0 {
            return false;
        }
        match guard {
            Guard::Escaped => st.removed.escaped += n,
            Guard::TooFewNeighbours => st.removed.too_few_neighbours += n,
            Guard::DensityOut => st.removed.density_out += n,
        }
        st.particles.retain(&self.keep);
        true
    }

    /// Heap bytes of the workspace.
    pub fn memory_bytes(&self) -> usize {
        crate::particles::bytes_of(&self.keep)
    }
}

#[cfg(test)]
mod tests {
    use super::first_index;

    #[test]
    fn first_index_is_the_lowest_hit_whatever_the_chunks_and_threads() {
        // hits on both sides of a chunk edge and in a later chunk: the lowest is found, not
        // the first a thread reaches
        for hits in [vec![4095, 4096, 9000], vec![4096, 9000], vec![9000, 12_287], vec![0], vec![]] {
            for threads in [1, 2] {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
                for n in [1, 4096, 9001, 12_288] {
                    let want = hits.iter().copied().find(|&i| i < n);
                    let got = pool.install(|| first_index(n, |i| hits.contains(&i)));
                    assert_eq!(got, want, "hits {hits:?}, n {n}, {threads} threads");
                }
            }
        }
        assert_eq!(first_index(0, |_| true), None);
    }
}
