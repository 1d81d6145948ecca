//! `[physics]`: the fluid and the forcing.

use super::{check::*, invalid, CaseError};
use serde::{Deserialize, Serialize};

/// `[physics]`: the fluid's constants, gravity, body forces and the sound speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// reference density ρ0 (kg/m³)
    #[serde(default = "d_rho0")]
    pub rho0: f64,
    /// kinematic viscosity ν (m²/s)
    #[serde(default = "d_nu")]
    pub nu: f64,
    /// diffusivity α of the pressure equation (5.30) (m²/s)
    #[serde(default)]
    pub alpha: f64,
    /// dK_S/dP (2.33), also the Tait exponent (2.35)
    #[serde(default = "d_gamma")]
    pub gamma: f64,
    /// C_P/C_V in (2.32)/(5.30)
    #[serde(default = "one")]
    pub heat_capacity_ratio: f64,
    /// gravitational acceleration g (m/s²; default 9.81 down the last axis: y in 2D, z in 3D)
    #[serde(default)]
    pub gravity: Vec<f64>,
    /// a constant acceleration in addition to gravity (m/s²), e.g. to drive a channel flow
    #[serde(default)]
    pub body_force: Vec<f64>,
    /// a time-dependent acceleration added to `body_force`: rows [t, a_x, a_y(, a_z)], t
    /// increasing, interpolated linearly and held at the end values outside the table
    #[serde(default)]
    pub body_force_table: Vec<Vec<f64>>,
    /// sound speed c (m/s); or give `mach` and `u_ref` (2.40): c = u_ref / mach
    #[serde(default)]
    pub c: Option<f64>,
    /// Mach number of the Mach rule (2.40), with `u_ref`
    #[serde(default)]
    pub mach: Option<f64>,
    /// reference speed u_ref of the Mach rule (2.40) (m/s)
    #[serde(default)]
    pub u_ref: Option<f64>,
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            rho0: d_rho0(),
            nu: d_nu(),
            alpha: 0.0,
            gamma: d_gamma(),
            heat_capacity_ratio: 1.0,
            gravity: Vec::new(),
            body_force: Vec::new(),
            body_force_table: Vec::new(),
            c: None,
            mach: None,
            u_ref: None,
        }
    }
}

fn d_rho0() -> f64 {
    1000.0
}
fn d_nu() -> f64 {
    1e-6
}
fn d_gamma() -> f64 {
    7.0
}
fn one() -> f64 {
    1.0
}
/// Standard gravity (m/s²), down the last axis by default.
pub(crate) const G: f64 = 9.81;

impl Physics {
    /// |g| (m/s²).
    pub fn g(&self) -> f64 {
        self.gravity.iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    /// The body force and its table: finite, the table's times increasing (checked before the
    /// geometry, which a piston's stream-function design reads).
    pub(crate) fn validate_forcing(&self, dim: usize) -> Result<(), CaseError> {
        components("physics.gravity", &self.gravity, dim)?;
        components("physics.body_force", &self.body_force, dim)?;
        let table = &self.body_force_table;
        for (r, row) in table.iter().enumerate() {
            let key = format!("physics.body_force_table[{r}]");
            if row.len() != dim + 1 {
                return Err(invalid(key, format!("a row is [t, a_x, …]: {} numbers (dim = {dim}), got {}", dim + 1, row.len())));
            }
            for v in row {
                finite(&key, *v)?;
            }
            if r > 0 && row[0] <= table[r - 1][0] {
                return Err(invalid(format!("physics.body_force_table[{r}]"), "times must increase from row to row"));
            }
        }
        Ok(())
    }

    /// The fluid's constants and the sound speed (given, or from the Mach rule (2.40)).
    pub(crate) fn validate(&self) -> Result<(), CaseError> {
        let ph = self;
        positive("physics.rho0", ph.rho0)?;
        nonneg("physics.nu", ph.nu)?;
        nonneg("physics.alpha", ph.alpha)?;
        nonneg("physics.gamma", ph.gamma)?;
        positive("physics.heat_capacity_ratio", ph.heat_capacity_ratio)?;
        match (ph.c, ph.mach, ph.u_ref) {
            (Some(c), None, None) => positive("physics.c", c)?,
            (None, Some(m), Some(u)) => {
                positive("physics.mach", m)?;
                positive("physics.u_ref", u)?;
            }
            (None, _, _) => return Err(invalid("physics.c", "give the sound speed c, or both mach and u_ref (2.40)")),
            (Some(_), _, _) => return Err(invalid("physics.c", "give c or mach/u_ref, not both")),
        }
        Ok(())
    }
}
