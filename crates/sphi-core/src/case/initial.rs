//! `[initial]`: user-defined initial fields or particle layout.

use super::{check::positive, invalid, Case, CaseError};
use serde::{Deserialize, Serialize};

/// User-defined initial fields or particle layout, from a file (CSV with a header row, or
/// HDF5 with one 1-D dataset per column): columns `u`, `v`, `p`, `rho`, `flag` set those
/// fields of the fluid particles the blocks create, in set-up order; with columns `x` and
/// `y` the file is the fluid particle layout itself (then no [[fluid]] blocks).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// path, relative to the case file's directory
    #[serde(default)]
    pub file: Option<String>,
    /// an analytic initial field for the fluid particles the blocks create
    #[serde(default)]
    pub field: Option<InitialField>,
    /// its velocity amplitude U (m/s) (`"taylor-green"`)
    #[serde(default = "one")]
    pub amplitude: f64,
    /// the wave's crest-to-trough height H (m) (`"stream-wave"`)
    #[serde(default)]
    pub height: Option<f64>,
    /// the still-water depth h0 (m) over the bed at y = 0 (`"stream-wave"`)
    #[serde(default)]
    pub depth: Option<f64>,
    /// how many wavelengths the periodic box holds (`"stream-wave"`; default 1)
    #[serde(default)]
    pub waves: Option<u32>,
}

fn one() -> f64 {
    1.0
}

impl Default for Initial {
    fn default() -> Self {
        Initial { file: None, field: None, amplitude: one(), height: None, depth: None, waves: None }
    }
}

/// Analytic initial fields (`initial.field`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialField {
    /// the Taylor–Green vortex in a periodic square box of side L, k = 2π/L:
    /// u = −U cos kx sin ky, v = U sin kx cos ky, p = −ρ0 U²/4 (cos 2kx + cos 2ky) (x, y from
    /// `domain.min`), the exact decaying solution of the Navier–Stokes equations with
    /// u ∝ exp(−2νk²t)
    TaylorGreen,
    /// a steady nonlinear wave (the stream-function solution, `crate::waves::stream_function`)
    /// of height `initial.height` on still depth `initial.depth` over a bed at y = 0, its
    /// wavelength the box's x period over `initial.waves`: the fluid particles below its
    /// surface (the others are left out), with its velocity and Bernoulli pressure; at t = 0
    /// the mean level's up-crossing sits at `domain.min` x, as in `sphi.stream_wave`'s
    /// x = 0 at t = 0
    StreamWave,
    /// the Arnold–Beltrami–Childress flow in a periodic cube of side L, k = 2π/L (3D):
    /// u = U (sin kz + cos ky, sin kx + cos kz, sin ky + cos kx) (x, y, z from `domain.min`),
    /// with ∇×u = k u, so u·∇u = ∇(|u|²/2) and p = −ρ0 (|u|² − 3U²)/2 balances it: the exact
    /// decaying solution of the Navier–Stokes equations with u ∝ exp(−νk²t), p ∝
    /// exp(−2νk²t) (docs/THEORY.md, "Three dimensions")
    Beltrami,
}

impl Initial {
    /// Some fluid: blocks, a flume, or a layout file (a named file).
    pub(crate) fn validate(&self, case: &Case) -> Result<(), CaseError> {
        match &self.file {
            None if case.fluid.is_empty() && case.flume.is_none() => {
                Err(invalid("fluid", "at least one [[fluid]] block (or an initial.file with x, y) is needed"))
            }
            Some(f) if f.trim().is_empty() => Err(invalid("initial.file", "is empty")),
            _ => Ok(()),
        }?;
        positive("initial.amplitude", self.amplitude)?;
        if let Some(InitialField::TaylorGreen) = self.field {
            let d = &case.domain;
            let (lx, ly) = (d.max[0] - d.min[0], d.max[1] - d.min[1]);
            if !(d.periodic[0] && d.periodic[1]) || (lx - ly).abs() > 1e-9 * lx {
                return Err(invalid("initial.field", "\"taylor-green\" needs a square box periodic on both axes"));
            }
        }
        if let Some(InitialField::Beltrami) = self.field {
            let d = &case.domain;
            let l = d.max[0] - d.min[0];
            let cube = case.dim == 3 && (0..3).all(|k| d.periodic[k] && (d.max[k] - d.min[k] - l).abs() <= 1e-9 * l);
            if !cube {
                return Err(invalid("initial.field", "\"beltrami\" needs dim = 3 and a cube periodic on all three axes"));
            }
        }
        if self.field.is_some() && self.file.is_some() {
            return Err(invalid("initial.field", "give initial.file or initial.field, not both"));
        }
        let wave_keys = [("initial.height", self.height), ("initial.depth", self.depth)];
        if let Some(InitialField::StreamWave) = self.field {
            let d = &case.domain;
            if !d.periodic[0] || d.periodic[1] {
                return Err(invalid("initial.field", "\"stream-wave\" needs a box periodic in x (its wavelength) and not in y"));
            }
            if !(case.physics.gravity[1] < 0.0) || case.physics.gravity[0] != 0.0 {
                return Err(invalid("initial.field", "\"stream-wave\" needs gravity along −y (physics.gravity = [0, −g])"));
            }
            for (key, v) in wave_keys {
                positive(key, v.ok_or_else(|| invalid(key, "is needed by initial.field = \"stream-wave\""))?)?;
            }
            let (h, depth) = (self.height.unwrap_or(0.0), self.depth.unwrap_or(0.0));
            // beyond about 0.8 h0 no steady wave exists (the breaking limit is 0.78 in
            // shallow water); the solve would fail anyway, this says why
            if h >= 0.8 * depth {
                return Err(invalid("initial.height", format!("{h} m is above the breaking limit of a wave on {depth} m of water (about 0.78 h0)")));
            }
            if !(d.min[1] < 0.0 && d.max[1] > depth + h) {
                return Err(invalid("domain", format!("the box must reach below the bed (y = 0) and above the crest (y = {:.4} m at most)", depth + h)));
            }
            if self.waves == Some(0) {
                return Err(invalid("initial.waves", "must be at least 1"));
            }
        } else {
            for (key, v) in wave_keys.iter().map(|(k, v)| (*k, v.is_some())).chain([("initial.waves", self.waves.is_some())]) {
                if v {
                    return Err(invalid(key, "is a key of initial.field = \"stream-wave\""));
                }
            }
        }
        Ok(())
    }
}
