//! `[boundary]`: the wall model.

use super::{check::*, invalid, CaseError};
use serde::{Deserialize, Serialize};

/// Repulsive wall force between a fluid and a boundary particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallForce {
    /// damped spring–dashpot (6.11), radial from each boundary particle
    Damped,
    /// (6.11) along the boundary particle's wall normal, windowed along the wall by
    /// Monaghan's (2005) ½(1 + cos(π t/Δb)): a straight row of boundary particles then
    /// pushes the same everywhere, with no notches between particles to trap fluid
    DampedNormal,
    /// Lennard-Jones (6.1) with D = `strength`
    LennardJones,
    /// Monaghan–Kajtar (6.2) with K = `strength`
    MonaghanKajtar,
    /// no wall force: boundary particles act only through the SPH sums
    None,
}

/// How boundary particles get the pressure they carry into the fluid's sums.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallPressure {
    /// extrapolated from the fluid with the hydrostatic correction (Adami, Hu & Adams 2012)
    Extrapolated,
    /// boundary particles carry ρ0 and p = 0 and only exert the repulsive force (ch. 6)
    None,
}

/// `[boundary]`: the wall model of ch. 6 (repulsive force and boundary pressure).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Boundary {
    /// damped (6.11), damped-normal ((6.11) along the wall normal), lennard-jones (6.1),
    /// monaghan-kajtar (6.2) or none
    #[serde(default = "d_force")]
    pub force: WallForce,
    /// k^s (N/m)
    #[serde(default)]
    pub ks: f64,
    /// k^d (N s/m); default m_B ν/Δr_B² (6.14)
    #[serde(default)]
    pub kd: Option<f64>,
    /// cut-off r0 (m); default 0.5 Δx (or `r0_spacings` Δx)
    #[serde(default)]
    pub r0: Option<f64>,
    /// r0 in particle spacings instead (follows `particles.spacing` when it is overridden)
    #[serde(default)]
    pub r0_spacings: Option<f64>,
    /// D of (6.1) or K of (6.2)
    #[serde(default)]
    pub strength: f64,
    /// extrapolated (boundary particles carry the fluid's pressure) or none
    #[serde(default = "d_wallp")]
    pub pressure: WallPressure,
    /// boundary particles above the free surface are left out of the fluid's sums
    #[serde(default)]
    pub dry_above_surface: bool,
    /// where the boundary particles sit: on the lattice (a sloping wall is a staircase) or
    /// in rows parallel to each wall
    #[serde(default)]
    pub layout: BoundaryLayout,
}

/// How the boundary particles of the walls are laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryLayout {
    /// the fluid's square lattice points on the wall's solid side (a sloping wall becomes a
    /// staircase)
    #[default]
    Lattice,
    /// rows parallel to the wall at (l + ½) Δx behind it, spaced ≈ Δx along it; corners and
    /// the walls' ends filled from the lattice (docs/THEORY.md, "Chapter 6 — walls")
    Rows,
}

impl Default for Boundary {
    fn default() -> Self {
        Boundary { force: d_force(), ks: 0.0, kd: None, r0: None, r0_spacings: None, strength: 0.0, pressure: d_wallp(), dry_above_surface: false, layout: BoundaryLayout::Lattice }
    }
}

fn d_force() -> WallForce {
    WallForce::Damped
}
fn d_wallp() -> WallPressure {
    WallPressure::Extrapolated
}

impl Boundary {
    /// Spring constants ≥ 0; r0 as a length or in spacings (at most 5 Δx), not both.
    pub(crate) fn validate(&self, dx: f64) -> Result<(), CaseError> {
        let b = self;
        nonneg("boundary.ks", b.ks)?;
        if let Some(kd) = b.kd {
            nonneg("boundary.kd", kd)?;
        }
        if let Some(r0) = b.r0 {
            positive("boundary.r0", r0)?;
            // as for r0_spacings: a range of many spacings reaches across the fluid (and
            // r0 = 1e308 made the walls fling the particles to infinity)
            if r0 > 5.0 * dx {
                return Err(invalid("boundary.r0", format!("{r0} m is more than 5 particle spacings ({dx} m): far beyond the wall's first layer")));
            }
        }
        if let Some(r) = b.r0_spacings {
            positive("boundary.r0_spacings", r)?;
            if r > 5.0 {
                return Err(invalid("boundary.r0_spacings", format!("{r} spacings is far beyond the wall's first layer")));
            }
            if b.r0.is_some() {
                return Err(invalid("boundary.r0_spacings", "give boundary.r0 or boundary.r0_spacings, not both"));
            }
        }
        nonneg("boundary.strength", b.strength)
    }
}
