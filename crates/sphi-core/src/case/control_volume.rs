//! `[control_volume]`: the box Ω_b of 8.3.3.

use super::{check::*, invalid, CaseError};
use serde::{Deserialize, Serialize};

/// A box Ω_b: fluid particles that enter it are marked ψ = 1 for good (8.3.3); energy.csv
/// reports their kinetic energy and the power delivered to them, and the accessible power
/// (8.1) of the water inside the box now.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlVolume {
    /// lower-left corner of Ω_b (m)
    pub min: Vec<f64>,
    /// upper-right corner of Ω_b (m)
    pub max: Vec<f64>,
    /// height S swept by a converter's blades (m; the area per metre of crest in 2D) for (8.1)
    #[serde(default)]
    pub swept_height: Option<f64>,
}

impl ControlVolume {
    /// A finite box with max > min, a positive swept height.
    pub(crate) fn validate(&self, dim: usize) -> Result<(), CaseError> {
        components("control_volume.min", &self.min, dim)?;
        components("control_volume.max", &self.max, dim)?;
        for k in 0..dim {
            if self.max[k] <= self.min[k] {
                return Err(invalid("control_volume.max", "must exceed min on every axis"));
            }
        }
        if let Some(s) = self.swept_height {
            positive("control_volume.swept_height", s)?;
        }
        Ok(())
    }
}
