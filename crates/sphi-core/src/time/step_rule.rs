//! The time-step rule: fixed, or the minimum of the acoustic, viscous, thermal and force
//! limits (docs/THEORY.md, "Stability"); each part gives its own limit.

use crate::case::{Integrator, Time};
use crate::particles::{Particles, REDUCTION_CHUNK as CHUNK};
use crate::passes::rates::Rates;
use crate::scheme::Scheme;
use rayon::prelude::*;

/// The coefficients of the limits, the floor below which the run stops, and the integrator
/// the steps are taken with (the `[time]` table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRule {
    /// the time integrator
    pub integrator: Integrator,
    /// with Verlet, an Euler step every this many steps
    pub euler_every: u64,
    /// a fixed Δt (s), if the case gives one
    pub fixed: Option<f64>,
    /// acoustic: Δt ≤ C Δx/(c + |u|max)
    pub cfl: f64,
    /// viscous: Δt ≤ C Δx²/ν
    pub viscous: f64,
    /// thermal (2.52): Δt ≤ C h²/(γ α)
    pub thermal: f64,
    /// force: Δt ≤ C √(Δx/|a|max)
    pub force: f64,
    /// below this the run stops (Δt collapse)
    pub min: f64,
}

impl StepRule {
    /// The rule of a case's `[time]` table.
    pub fn from_case(t: &Time) -> Self {
        StepRule {
            integrator: t.integrator,
            euler_every: t.verlet_euler_every,
            fixed: t.dt,
            cfl: t.cfl,
            viscous: t.viscous,
            thermal: t.thermal,
            force: t.force,
            min: t.min_dt,
        }
    }

    /// The time step the rule allows for the state `pt` with the rates of its evaluation.
    pub fn allowed<const D: usize>(&self, scheme: &Scheme<D>, pt: &Particles<D>, rates: &Rates<D>) -> f64 {
        if let Some(dt) = self.fixed {
            return dt;
        }
        // maxima are exact whatever the grouping: the same Δt for every thread count. The
        // largest |u|² and |a|², then their roots: √ is correctly rounded and monotone, so
        // √(max |u|²) is max √|u|², the same bits, with two roots instead of two per particle;
        // a chunk at a time
        let (u2, a2) = pt
            .vel
            .par_chunks(CHUNK)
            .zip(rates.momentum.par_chunks(CHUNK))
            .zip(pt.kind.par_chunks(CHUNK))
            .map(|((v, m), k)| {
                let (mut u2, mut a2) = (0.0f64, 0.0f64);
                for ((v, m), k) in v.iter().zip(m).zip(k) {
                    if k.is_fluid() {
                        u2 = u2.max(v.norm_squared());
                        a2 = a2.max(m.acc.norm_squared());
                    }
                }
                (u2, a2)
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        let (umax, amax) = (u2.sqrt(), a2.sqrt());
        let dx = scheme.dx;
        // acoustic limit on the particle spacing (docs/THEORY.md, "stability")
        let mut dt = self.cfl * dx / (scheme.c + umax);
        // the largest viscosity, with the eddy viscosity of an LES run
        let nu = scheme.max_viscosity(pt, rates);
        if nu > 0.0 {
            dt = dt.min(self.viscous * dx * dx / nu);
        }
        if let Some(p) = &scheme.pressure_diffusion {
            dt = dt.min(p.dt_limit(self.thermal, scheme.h));
        }
        if amax > 0.0 {
            dt = dt.min(self.force * (dx / amax).sqrt());
        }
        dt
    }
}
