//! `[time]`: the end and the time-step rule.

use super::{check::*, invalid, CaseError};
use serde::{Deserialize, Serialize};

/// The time integrator (`time.integrator`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Monaghan's (1989) predictor–corrector (5.33)–(5.35): two right-hand-side evaluations
    /// per step
    #[default]
    PredictorCorrector,
    /// Verlet as DualSPHysics runs it (Monaghan 1994): u^{n+1} = u^{n−1} + (Δt_{n−1} + Δt_n) a^n,
    /// x^{n+1} = x^n + Δt u^n + ½Δt² a^n, one evaluation per step, with an Euler step every
    /// `time.verlet_euler_every` steps against the odd–even decoupling of leapfrog
    Verlet,
}

/// `[time]`: the end time, the integrator and the adaptive time-step rule's coefficients.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// simulated end time (s)
    pub end: f64,
    /// fixed Δt (s); default adaptive
    #[serde(default)]
    pub dt: Option<f64>,
    /// C of the acoustic limit Δt ≤ C Δx/(c + |u|max)
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// C of the viscous limit Δt ≤ C Δx²/ν
    #[serde(default = "d_visc")]
    pub viscous: f64,
    /// C of the thermal limit (2.52) Δt ≤ C h²/(γα)
    #[serde(default = "d_quarter")]
    pub thermal: f64,
    /// C of the force limit Δt ≤ C √(Δx/|a|max)
    #[serde(default = "d_quarter")]
    pub force: f64,
    /// Δt floor: below it the run stops (s)
    #[serde(default = "d_dtmin")]
    pub min_dt: f64,
    /// the time integrator
    #[serde(default)]
    pub integrator: Integrator,
    /// with the Verlet integrator, an Euler step every this many steps (DualSPHysics has 40;
    /// 10 here: with 40 the dam break's water leaks through the bed after the impact,
    /// docs/THEORY.md, "Time integration")
    #[serde(default = "d_euler_every")]
    pub verlet_euler_every: u64,
}

fn d_euler_every() -> u64 {
    10
}

fn d_cfl() -> f64 {
    0.1
}
fn d_visc() -> f64 {
    0.125
}
fn d_quarter() -> f64 {
    0.25
}
fn d_dtmin() -> f64 {
    1e-9
}

impl Time {
    /// A positive end, a fixed Δt within it, coefficients of explicit schemes.
    pub(crate) fn validate(&self) -> Result<(), CaseError> {
        let t = self;
        positive("time.end", t.end)?;
        if let Some(dt) = t.dt {
            positive("time.dt", dt)?;
            if dt > t.end {
                return Err(invalid("time.dt", format!("{dt} exceeds time.end ({})", t.end)));
            }
            if t.end / dt > 1e9 {
                return Err(invalid("time.dt", format!("{dt} needs more than 1e9 steps")));
            }
        }
        for (k, v) in [("time.cfl", t.cfl), ("time.viscous", t.viscous), ("time.thermal", t.thermal), ("time.force", t.force)] {
            positive(k, v)?;
            if v > 2.0 {
                return Err(invalid(k, format!("coefficient {v} is above 2; explicit schemes need < 1")));
            }
        }
        positive("time.min_dt", t.min_dt)?;
        if t.verlet_euler_every == 0 {
            return Err(invalid("time.verlet_euler_every", "must be at least 1 (1: every step is an Euler step)"));
        }
        Ok(())
    }
}
