//! Case files (TOML): what a user writes to describe a run. Parsing and validation only
//! (no I/O); docs/CASES.md documents every key. Unknown keys and invalid values are errors
//! that name the key; `--set key=value` overrides are applied to the TOML tree first.

mod boundary;
mod check;
mod control_volume;
mod domain;
mod fluid;
mod flume;
mod guards;
mod initial;
mod keys;
mod mixing;
mod output;
mod particles;
mod physics;
mod pressure;
mod probe;
pub mod schemes;
mod sph;
mod time;
mod viscosity;
mod wall;

pub use boundary::{Boundary, BoundaryLayout, WallForce, WallPressure};
pub use control_volume::ControlVolume;
pub use domain::Domain;
pub use fluid::{FluidBlock, InitialPressure};
pub use flume::{Breaker, Flume};
pub use guards::{GuardAction, GuardSpec};
pub use initial::{Initial, InitialField};
pub use keys::{apply_override, key_line, locate};
pub use mixing::MixingSpec;
pub use output::Output;
pub use particles::ParticleSpec;
pub use physics::Physics;
pub use pressure::{Pressure, PressureModel};
pub use probe::{Probe, ProbeKind};
pub use sph::{Divergence, FallbackPair, Motion, ShiftingFreeSurface, ShiftingVelocity, Sph, WallDivergence};
pub use time::{Integrator, Time};
pub use viscosity::{ViscousOperator, Viscosity};
pub use wall::{BoxSolid, MotionKind, PistonProfile, Wall, WallBox, WallMesh, WallMotion, WallPlane, WallSide};

use keys::{line_of, located, one_line};
use serde::{Deserialize, Serialize};

/// A validation error: the dotted key and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// The TOML text or tree does not parse, or does not fit the schema (unknown key, wrong type).
    #[error("{0}")]
    Parse(String),
    /// A value is out of range or inconsistent with another.
    #[error("`{key}`: {msg}")]
    Invalid {
        /// dotted key, e.g. `particles.spacing` or `fluid[0].max`
        key: String,
        /// what is wrong with its value
        msg: String,
    },
    /// A `--set` override is malformed: not `key=value` with a dotted key, or a bad array index.
    #[error("override `{0}`: expected key=value with a dotted key")]
    BadOverride(String),
    /// an error located in the case text (1-based line)
    #[error("line {line}: {source}")]
    AtLine {
        /// 1-based line in the case text
        line: usize,
        /// the error found there
        source: Box<CaseError>,
    },
}

pub(crate) fn invalid(key: impl Into<String>, msg: impl Into<String>) -> CaseError {
    CaseError::Invalid { key: key.into(), msg: msg.into() }
}

/// A run as the case file describes it: one field per TOML table (docs/CASES.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// run name (default: the file name)
    #[serde(default)]
    pub name: Option<String>,
    /// space dimensions: 2 (default) or 3; every point and vector key has this many
    /// components (the vertical is the last axis: y in 2D, z in 3D)
    #[serde(default = "two")]
    pub dim: usize,
    /// `[domain]`: the bounding box and periodic axes
    pub domain: Domain,
    /// `[particles]`: the initial spacing Δx
    pub particles: ParticleSpec,
    /// `[[fluid]]`: rectangles of fluid particles
    #[serde(default)]
    pub fluid: Vec<FluidBlock>,
    /// `[[wall]]`: polyline walls, optionally moving
    #[serde(default)]
    pub wall: Vec<Wall>,
    /// `[physics]`: the fluid's constants, gravity and forcing
    #[serde(default)]
    pub physics: Physics,
    /// `[sph]`: kernel, deconvolution order n and the method's options
    #[serde(default)]
    pub sph: Sph,
    /// `[pressure]`: the closure (5.30)/(2.35)/(2.36) and its diffusion terms
    #[serde(default)]
    pub pressure: Pressure,
    /// `[viscosity]`: artificial and eddy viscosity
    #[serde(default)]
    pub viscosity: Viscosity,
    /// `[boundary]`: the wall model (ch. 6)
    #[serde(default)]
    pub boundary: Boundary,
    /// `[time]`: end time and Δt rule
    pub time: Time,
    /// `[[probe]]`: sampled quantities written to probes.csv
    #[serde(default)]
    pub probe: Vec<Probe>,
    /// `[output]`: output directory and intervals
    #[serde(default)]
    pub output: Output,
    /// `[guards]`: checks after every step
    #[serde(default)]
    pub guards: GuardSpec,
    /// `[initial]`: initial fields or layout from a file
    #[serde(default)]
    pub initial: Initial,
    /// a wave flume: flat bed, plane slope, optional breaker bump, filled to a still depth
    #[serde(default)]
    pub flume: Option<Flume>,
    /// the control volume Ω_b of 8.3.3 (power and kinetic energy of the water that enters it)
    #[serde(default)]
    pub control_volume: Option<ControlVolume>,
    /// mixing diagnostics of two water bodies flagged +1 and −1 (8.4)
    #[serde(default)]
    pub mixing: Option<MixingSpec>,
}



fn two() -> usize {
    2
}

impl Case {
    /// Parse TOML text with `key=value` overrides applied, and validate.
    pub fn from_toml_str(text: &str, overrides: &[String]) -> Result<Case, CaseError> {
        let mut value: toml::Table = text.parse::<toml::Table>().map_err(|e| located(text, &e, "invalid TOML: "))?;
        for o in overrides {
            apply_override(&mut value, o)?;
        }
        // a named scheme's keys, where the case does not set them itself (or, named by an
        // override, wherever no other override sets them)
        let set: Vec<&str> = overrides.iter().filter_map(|o| o.split_once('=')).map(|(k, _)| k.trim()).collect();
        schemes::apply(&mut value, &set).map_err(|e| locate(text, e))?;
        let case: Case = toml::Value::Table(value).try_into().map_err(|e: toml::de::Error| {
            // the tree has no positions; the text alone, deserialized with spans, tells
            // the line (unless an override caused the error)
            // (this one's message keeps the key path: "… in `sph.order`")
            let msg = CaseError::Parse(one_line(&e.to_string()));
            match toml::from_str::<Case>(text).err().and_then(|e| e.span()) {
                Some(span) => CaseError::AtLine { line: line_of(text, span.start), source: Box::new(msg) },
                None => msg,
            }
        })?;
        let mut case = case;
        case.fill_dimension_defaults();
        case.validate().map_err(|e| locate(text, e))?;
        Ok(case)
    }

    /// The vector keys a case may leave out, filled for its dimension: no periodic axis,
    /// gravity 9.81 m/s² down the last axis, no body force, blocks at rest, pistons along +x.
    /// (A key given with the wrong number of components is left for [`Case::validate`].)
    pub fn fill_dimension_defaults(&mut self) {
        let dim = self.dim;
        if !(2..=3).contains(&dim) {
            return;
        }
        let fill = |v: &mut Vec<f64>, f: &dyn Fn(usize) -> f64| {
            if v.is_empty() {
                *v = (0..dim).map(f).collect();
            }
        };
        if self.domain.periodic.is_empty() {
            self.domain.periodic = vec![false; dim];
        }
        fill(&mut self.physics.gravity, &|k| if k + 1 == dim { -physics::G } else { 0.0 });
        fill(&mut self.physics.body_force, &|_| 0.0);
        for f in &mut self.fluid {
            fill(&mut f.velocity, &|_| 0.0);
        }
        for w in &mut self.wall {
            if let Some(m) = &mut w.motion {
                fill(&mut m.direction, &|k| if k == 0 { 1.0 } else { 0.0 });
            }
        }
    }

    /// The case as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Check every value, table by table; errors name the key.
    pub fn validate(&self) -> Result<(), CaseError> {
        if !(2..=3).contains(&self.dim) {
            return Err(invalid("dim", format!("must be 2 or 3, got {}", self.dim)));
        }
        if self.dim == 3 {
            // what is not built in 3D yet (issue 30) is an error, not a silent 2D run
            let two_d_only = [
                ("flume", self.flume.is_some()),
                ("mixing", self.mixing.is_some()),
                ("control_volume", self.control_volume.is_some()),
                ("initial.file", self.initial.file.is_some()),
                ("initial.field", self.initial.field.is_some_and(|f| f != InitialField::Beltrami)),
                ("boundary.layout", self.boundary.layout == BoundaryLayout::Rows),
            ];
            if let Some((key, _)) = two_d_only.iter().find(|(_, set)| *set) {
                return Err(invalid(*key, "is implemented in 2D only so far (dim = 3)"));
            }
        }
        self.domain.validate(self.dim)?;
        self.particles.validate(self)?;
        self.domain.validate_periodic(self.particles.spacing)?;
        if let Some(f) = &self.flume {
            f.validate(self)?;
        }
        if let Some(m) = &self.mixing {
            m.validate(self)?;
        }
        if let Some(cv) = &self.control_volume {
            cv.validate(self.dim)?;
        }
        // the forcing's lengths before the initial fields, which read gravity's components
        self.physics.validate_forcing(self.dim)?;
        self.initial.validate(self)?;
        for (b, f) in self.fluid.iter().enumerate() {
            f.validate(b, self)?;
        }
        for (w, wall) in self.wall.iter().enumerate() {
            wall.validate(w, self)?;
        }
        self.physics.validate()?;
        self.sph.validate(self)?;
        self.viscosity.validate()?;
        self.pressure.validate()?;
        self.boundary.validate(self.particles.spacing)?;
        self.time.validate()?;
        for (k, p) in self.probe.iter().enumerate() {
            p.validate(k, self)?;
        }
        self.output.validate(self)?;
        self.guards.validate()
    }

    /// The piston's wave design (T, L, S, H/S, …) and, with a flume, its Iribarren number:
    /// `(wall index, design, ξ0)` for the first piston.
    pub fn wave_design(&self) -> Option<(usize, crate::waves::wavemaker::WaveDesign, Option<f64>)> {
        self.wall.iter().enumerate().find_map(|(k, w)| {
            let (d, _) = self.piston(w.motion.as_ref()?)?;
            let xi = self.flume.as_ref().map(|f| d.iribarren(f.slope));
            Some((k, d, xi))
        })
    }

    /// The design of a piston motion, and with `profile = "stream-function"` the paddle
    /// that makes the nonlinear wave (its stroke is then the design's). None for other
    /// motions, or (after validation, never) for a wave that cannot be computed.
    pub fn piston(&self, m: &WallMotion) -> Option<(crate::waves::wavemaker::WaveDesign, Option<crate::waves::stream_function::StreamPaddle>)> {
        if m.kind != MotionKind::Piston {
            return None;
        }
        let g = self.physics.g();
        let depth = m.depth.or(self.flume.as_ref().map(|f| f.depth))?;
        let d = crate::waves::wavemaker::WaveDesign::new(m.period?, depth, m.height, m.stroke, g, self.physics.rho0);
        match m.profile {
            PistonProfile::StreamFunction => {
                let wave = crate::waves::stream_function::StreamWave::solve(d.period, depth, m.height?, g, crate::waves::wavemaker::STREAM_MODES).ok()?;
                let paddle = wave.paddle();
                Some((d.with_paddle(&paddle), Some(paddle)))
            }
            _ => Some((d, None)),
        }
    }

    /// The walls and fluid blocks the case describes, with the flume's bed and water
    /// appended after the user's own.
    pub fn walls_and_fluid(&self) -> (Vec<Wall>, Vec<FluidBlock>) {
        let (mut walls, mut fluid) = (self.wall.clone(), self.fluid.clone());
        if let Some(f) = &self.flume {
            walls.push(Wall { points: f.bed_points(self.particles.spacing), shape_box: None, stl: None, plane: None, solid: WallSide::Right, layers: None, motion: None });
            fluid.push(FluidBlock {
                min: vec![f.start, 0.0],
                max: vec![f.end, f.depth],
                velocity: vec![0.0, 0.0],
                flag: f.flag,
                initial_pressure: InitialPressure::Hydrostatic,
                trim: true,
            });
        }
        (walls, fluid)
    }

    /// The boundary force's range r0 (m).
    pub fn boundary_r0(&self) -> f64 {
        let dx = self.particles.spacing;
        self.boundary.r0.unwrap_or(self.boundary.r0_spacings.unwrap_or(0.5) * dx)
    }

    /// The sound speed c (given, or u_ref/mach by (2.40)).
    pub fn sound_speed(&self) -> f64 {
        self.physics.c.unwrap_or_else(|| self.physics.u_ref.unwrap_or(1.0) / self.physics.mach.unwrap_or(1.0))
    }
}

