//! `[domain]`: the box, its periodic axes.

use super::{check::*, invalid, CaseError};
use serde::{Deserialize, Serialize};

/// `[domain]`: the bounding box of the run and its periodic axes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// lower corner (m), one component per axis; particles leaving the box are reported
    pub min: Vec<f64>,
    /// upper corner (m)
    pub max: Vec<f64>,
    /// periodic axes (x, y[, z]; default none): minimum image in every sum, positions
    /// wrapped; each a whole number of spacings long
    #[serde(default)]
    pub periodic: Vec<bool>,
}

impl Domain {
    /// A finite box with max > min.
    pub(crate) fn validate(&self, dim: usize) -> Result<(), CaseError> {
        components("domain.min", &self.min, dim)?;
        components("domain.max", &self.max, dim)?;
        if self.periodic.len() != dim {
            return Err(invalid("domain.periodic", format!("needs {dim} flags (dim = {dim}), got {}", self.periodic.len())));
        }
        for k in 0..dim {
            if self.max[k] <= self.min[k] {
                return Err(invalid("domain.max", format!("must exceed domain.min on every axis ({:?} vs {:?})", self.max, self.min)));
            }
        }
        Ok(())
    }

    /// Each periodic axis a whole number of spacings long: the lattice domain.min + (i + ½)Δx
    /// must close up across the seam.
    pub(crate) fn validate_periodic(&self, dx: f64) -> Result<(), CaseError> {
        for k in 0..self.min.len() {
            if self.periodic[k] {
                let cells = (self.max[k] - self.min[k]) / dx;
                if (cells - cells.round()).abs() > 1e-6 * cells.max(1.0) {
                    return Err(invalid(
                        "domain.periodic",
                        format!("a periodic axis must be a whole number of spacings long: {} m / {dx} m = {cells}", self.max[k] - self.min[k]),
                    ));
                }
            }
        }
        Ok(())
    }
}
