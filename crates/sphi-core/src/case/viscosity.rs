//! `[viscosity]`: physical, artificial and eddy viscosity.

use super::{check::*, invalid, CaseError};
use serde::{Deserialize, Serialize};

/// The discrete viscous term of ν (`physics.nu`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ViscousOperator {
    /// the stress σ (2.10) from pass A's ∇u, and D(μ,σ|φ) (5.22) in pass B (the thesis)
    #[default]
    Stress,
    /// Morris, Fox & Zhu (1997): ν∇²u from the kernel's first derivative, pair by pair
    Morris,
}

/// `[viscosity]`: the viscous operator, artificial and eddy viscosity (ν itself is
/// `physics.nu`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Viscosity {
    /// how ν enters the momentum equation
    #[serde(default)]
    pub operator: ViscousOperator,
    /// Monaghan's artificial viscosity α_Π (0 = off)
    #[serde(default)]
    pub artificial: f64,
    /// artificial viscosity on receding pairs too (a linear viscosity ν ≈ α_Π h c/8 that
    /// damps the grid-scale velocity modes the two-pass D(μ,σ|φ) cannot see)
    #[serde(default)]
    pub artificial_all_pairs: bool,
    /// artificial viscosity between fluid and boundary particles too (on by default; off,
    /// the walls feel no artificial friction)
    #[serde(default = "yes")]
    pub artificial_walls: bool,
    /// Smagorinsky constant C_s: an eddy viscosity (C_s Δx)² |S| added to ν (the
    /// explicit-LES baseline of Dalrymple & Rogers 2006, who use 0.12); 0 = off
    #[serde(default)]
    pub smagorinsky: f64,
    /// Morris's term divided by its moment on the particles' current arrangement
    /// (`scheme::LaminarViscosity`); needs `operator = "morris"`
    #[serde(default)]
    pub normalise: bool,
    /// Morris's term of the de-filtered velocity u − β L(u), β = M₂/(4D): its smoothing
    /// error β∇⁴u taken out (`scheme::LaminarViscosity`); needs `operator = "morris"`
    #[serde(default)]
    pub defilter: bool,
}

impl Default for Viscosity {
    fn default() -> Self {
        Viscosity { operator: ViscousOperator::Stress, artificial: 0.0, artificial_all_pairs: false, artificial_walls: true, smagorinsky: 0.0, normalise: false, defilter: false }
    }
}

impl Viscosity {
    /// C_s and α_Π ≥ 0, C_s not far above the usual values.
    pub(crate) fn validate(&self) -> Result<(), CaseError> {
        nonneg("viscosity.smagorinsky", self.smagorinsky)?;
        if self.smagorinsky > 1.0 {
            return Err(invalid("viscosity.smagorinsky", format!("{} is far above the usual 0.1–0.2", self.smagorinsky)));
        }
        if self.normalise && self.operator != ViscousOperator::Morris {
            return Err(invalid("viscosity.normalise", "normalises Morris's term: set viscosity.operator = \"morris\"".to_string()));
        }
        if self.defilter && self.operator != ViscousOperator::Morris {
            return Err(invalid("viscosity.defilter", "de-filters Morris's term: set viscosity.operator = \"morris\"".to_string()));
        }
        nonneg("viscosity.artificial", self.artificial)
    }
}
