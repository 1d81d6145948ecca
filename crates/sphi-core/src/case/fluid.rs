//! `[[fluid]]`: blocks of water on the lattice.

use super::{check::*, invalid, Case, CaseError};
use serde::{Deserialize, Serialize};

/// Initial pressure and density of a fluid block.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InitialPressure {
    /// p = 0, ρ = ρ0 (8.1: "pressure and velocity initially set to zero")
    Zero,
    /// p = ρ0 g (surface − y) below the block's top, ρ from the equation of state
    #[default]
    Hydrostatic,
}

/// `[[fluid]]`: a rectangle (a box in 3D) of fluid particles on the lattice domain.min + (i + ½)Δx.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    /// lower corner (m)
    pub min: Vec<f64>,
    /// upper corner (m)
    pub max: Vec<f64>,
    /// initial velocity (m/s; default at rest)
    #[serde(default)]
    pub velocity: Vec<f64>,
    /// integer tracer written to every snapshot (±1 marks the two bodies of the mixing
    /// diagnostics, 8.4)
    #[serde(default)]
    pub flag: i32,
    /// initial pressure: hydrostatic (default) or zero
    #[serde(default)]
    pub initial_pressure: InitialPressure,
    /// drop the block's particles that lie on the solid side of a wall instead of reporting
    /// an overlap (fills a flume with a sloping bed or a tank of any shape from a rectangle)
    #[serde(default)]
    pub trim: bool,
}

impl FluidBlock {
    /// Block `b`: finite, not empty, inside the domain, at least a spacing thick.
    pub(crate) fn validate(&self, b: usize, case: &Case) -> Result<(), CaseError> {
        let (f, d, dx) = (self, &case.domain, case.particles.spacing);
        let key = format!("fluid[{b}]");
        components(&format!("{key}.min"), &f.min, case.dim)?;
        components(&format!("{key}.max"), &f.max, case.dim)?;
        components(&format!("{key}.velocity"), &f.velocity, case.dim)?;
        for k in 0..case.dim {
            if f.max[k] <= f.min[k] {
                return Err(invalid(format!("{key}.max"), "must exceed min on every axis (empty block)"));
            }
            if f.min[k] < d.min[k] - 1e-12 || f.max[k] > d.max[k] + 1e-12 {
                return Err(invalid(key.clone(), format!("block {:?}–{:?} lies outside the domain {:?}–{:?}", f.min, f.max, d.min, d.max)));
            }
        }
        if (0..case.dim).any(|k| f.max[k] - f.min[k] < dx) {
            return Err(invalid(key, format!("block is thinner than one particle spacing ({dx})")));
        }
        Ok(())
    }
}
