//! `[pressure]`: the closure and its diffusion terms.

use super::{check::*, invalid, CaseError};
use serde::{Deserialize, Serialize};

/// How pressure is obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureModel {
    /// the de-filtered pressure equation (5.30), p evolved with ρ
    Equation,
    /// Tait / Monaghan (2.35): p = K0/γ ((ρ/ρ0)^γ − 1)
    Tait,
    /// linear (2.36): p = K0 (ρ/ρ0 − 1)
    Linear,
}

/// `[pressure]`: the pressure closure and its diffusion terms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pressure {
    /// equation (5.30), tait (2.35) or linear (2.36)
    #[serde(default = "d_pmodel")]
    pub model: PressureModel,
    /// the L terms of (5.30)
    #[serde(default = "yes")]
    pub diffusion: bool,
    /// use max(p, 0) in the pressure-gradient sum (no tension)
    #[serde(default)]
    pub clamp_tension: bool,
    /// δ of the Molteni–Colagrossi density diffusion (δ-SPH: 0.1; 0 = off)
    #[serde(default)]
    pub delta: f64,
    /// δ-SPH in Antuono et al.'s (2010) form: ψ_ij with the renormalised density gradients
    #[serde(default)]
    pub delta_gradients: bool,
    /// diffusion acts on the departure from the hydrostatic state (Fourtakas et al. 2019)
    #[serde(default = "yes")]
    pub hydrostatic_diffusion: bool,
}

impl Default for Pressure {
    fn default() -> Self {
        Pressure { model: d_pmodel(), diffusion: true, clamp_tension: false, delta: 0.0, delta_gradients: false, hydrostatic_diffusion: true }
    }
}

fn d_pmodel() -> PressureModel {
    PressureModel::Equation
}

impl Pressure {
    /// δ in [0, 1].
    pub(crate) fn validate(&self) -> Result<(), CaseError> {
        nonneg("pressure.delta", self.delta)?;
        if self.delta > 1.0 {
            return Err(invalid("pressure.delta", format!("must be in [0, 1], got {}", self.delta)));
        }
        if self.delta_gradients && self.delta == 0.0 {
            return Err(invalid("pressure.delta_gradients", "needs pressure.delta > 0 (it is a form of the δ-SPH term)"));
        }
        Ok(())
    }
}
