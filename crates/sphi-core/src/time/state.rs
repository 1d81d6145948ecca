//! The run state: what a run advances and a checkpoint must hold, in one value. The
//! particles (every field), the clock, the accumulated works and the guards' counters; the
//! scalars serialise by name (serde), so a checkpoint writes and reads whatever fields
//! there are and a resume cannot miss one.

use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// Time, step count and the last Δt.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// simulated time t (s)
    pub time: f64,
    /// steps taken
    pub step: u64,
    /// the last Δt taken
    pub dt: f64,
    /// Verlet steps taken in a row (0 at the start and after a predictor–corrector step):
    /// the particles' previous state is Verlet's u^{n−1} only when this is > 0
    #[serde(default)]
    pub verlet_steps: u64,
}

/// Works accumulated over the run (J, per unit depth in 2D): rolled back with the clock
/// when a step fails.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Works {
    /// the boundary work (6.12)
    #[serde(rename = "boundary_work", default)]
    pub boundary: f64,
    /// the work of the moving boundaries on the fluid
    #[serde(rename = "paddle_work", default)]
    pub paddle: f64,
}

/// Particles removed by each guard over the whole run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Removed {
    /// fluid particles that left the domain box
    #[serde(rename = "removed_escaped", default)]
    pub escaped: u64,
    /// fluid particles with too few neighbours
    #[serde(rename = "removed_too_few_neighbours", default)]
    pub too_few_neighbours: u64,
    /// fluid particles with a density outside the range
    #[serde(rename = "removed_density_out", default)]
    pub density_out: u64,
}

impl Removed {
    /// Particles removed by all guards together.
    pub fn total(&self) -> u64 {
        self.escaped + self.too_few_neighbours + self.density_out
    }
}

/// The state of a run.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RunState<const D: usize> {
    /// written to checkpoints field by field (`sphi_cli::checkpoint`), not by serde
    #[serde(skip)]
    pub particles: Particles<D>,
    /// time, step and last Δt
    #[serde(flatten)]
    pub clock: Clock,
    /// works accumulated over the run
    #[serde(flatten)]
    pub works: Works,
    /// particles removed by each guard
    #[serde(flatten)]
    pub removed: Removed,
}

impl<const D: usize> RunState<D> {
    /// A run at t = 0 with these particles.
    pub fn new(particles: Particles<D>) -> Self {
        RunState { particles, ..Default::default() }
    }
}
