//! Case files (TOML): what a user writes to describe a run. Parsing and validation only
//! (no I/O); docs/CASES.md documents every key. Unknown keys and invalid values are errors
//! that name the key; `--set key=value` overrides are applied to the TOML tree first.

use serde::{Deserialize, Serialize};

/// A validation error: the dotted key and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error("{0}")]
    Parse(String),
    #[error("`{key}`: {msg}")]
    Invalid { key: String, msg: String },
    #[error("override `{0}`: expected key=value with a dotted key")]
    BadOverride(String),
    /// an error located in the case text (1-based line)
    #[error("line {line}: {source}")]
    AtLine { line: usize, source: Box<CaseError> },
}

fn invalid(key: impl Into<String>, msg: impl Into<String>) -> CaseError {
    CaseError::Invalid { key: key.into(), msg: msg.into() }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// run name (default: the file name)
    #[serde(default)]
    pub name: Option<String>,
    /// space dimensions (2)
    #[serde(default = "two")]
    pub dim: usize,
    pub domain: Domain,
    pub particles: ParticleSpec,
    #[serde(default)]
    pub fluid: Vec<FluidBlock>,
    #[serde(default)]
    pub wall: Vec<Wall>,
    #[serde(default)]
    pub physics: Physics,
    #[serde(default)]
    pub sph: Sph,
    #[serde(default)]
    pub pressure: Pressure,
    #[serde(default)]
    pub viscosity: Viscosity,
    #[serde(default)]
    pub boundary: Boundary,
    pub time: Time,
    #[serde(default)]
    pub probe: Vec<Probe>,
    #[serde(default)]
    pub output: Output,
    #[serde(default)]
    pub guards: GuardSpec,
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

/// `[mixing]`: energy.csv gets the mixing measure, the interface tilt and the number of
/// interface particles; snapshots get the per-particle `interface` marker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MixingSpec {
    /// side of the square mixing cells (m); default 4 Δx
    #[serde(default)]
    pub cell: Option<f64>,
}

/// A box Ω_b: fluid particles that enter it are marked ψ = 1 for good (8.3.3); energy.csv
/// reports their kinetic energy and the power delivered to them, and the accessible power
/// (8.1) of the water inside the box now.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlVolume {
    pub min: [f64; 2],
    pub max: [f64; 2],
    /// height S swept by a converter's blades (m; the area per metre of crest in 2D) for (8.1)
    #[serde(default)]
    pub swept_height: Option<f64>,
}

/// A wave flume (thesis 8.3): a bed wall from `start` to `end`, flat up to the `toe`, then a
/// plane slope tan α = `slope`, with an optional smooth breaker bump (8.3.4); water fills
/// everything above the bed and below `depth` that lies on the open side of every wall (a
/// piston [[wall]] placed in it bounds it on the left).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flume {
    /// still-water depth h0 over the flat bed (m); the bed is at y = 0
    pub depth: f64,
    /// x where the bed begins (m): behind the paddle, by at least its stroke
    pub start: f64,
    /// x where the slope begins (m)
    pub toe: f64,
    /// beach slope tan α
    pub slope: f64,
    /// x where the bed ends (m); the beach must rise above the still water
    pub end: f64,
    /// optional smooth bump on the bed
    #[serde(default)]
    pub breaker: Option<Breaker>,
    /// flag of the water
    #[serde(default)]
    pub flag: i32,
}

/// A smooth artificial breaker (8.3.4): y += height · cos²(π (x − x_c)/width) for
/// |x − x_c| < width/2.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Breaker {
    /// centre x_c (m)
    pub x: f64,
    pub height: f64,
    pub width: f64,
}

impl Flume {
    /// Bed elevation at x.
    pub fn bed(&self, x: f64) -> f64 {
        let mut y = if x > self.toe { self.slope * (x - self.toe) } else { 0.0 };
        if let Some(b) = &self.breaker {
            let s = (x - b.x) / b.width;
            if s.abs() < 0.5 {
                y += b.height * (std::f64::consts::PI * s).cos().powi(2);
            }
        }
        y
    }

    /// The bed as a polyline (solid below): vertices at the start, the toe, the end, and
    /// every Δx/2 over the bump.
    pub fn bed_points(&self, dx: f64) -> Vec<[f64; 2]> {
        let mut xs = vec![self.start, self.toe, self.end];
        if let Some(b) = &self.breaker {
            let n = ((b.width / (0.5 * dx)).ceil() as usize).max(8);
            for k in 0..=n {
                xs.push(b.x - 0.5 * b.width + b.width * k as f64 / n as f64);
            }
        }
        xs.retain(|x| *x >= self.start && *x <= self.end);
        xs.sort_by(|a, b| a.total_cmp(b));
        xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        xs.iter().map(|&x| [x, self.bed(x)]).collect()
    }
}

/// User-defined initial fields or particle layout, from a file (CSV with a header row, or
/// HDF5 with one 1-D dataset per column): columns `u`, `v`, `p`, `rho`, `flag` set those
/// fields of the fluid particles the blocks create, in set-up order; with columns `x` and
/// `y` the file is the fluid particle layout itself (then no [[fluid]] blocks).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// path, relative to the case file's directory
    #[serde(default)]
    pub file: Option<String>,
}

fn two() -> usize {
    2
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// lower-left corner (m); particles leaving the box are reported
    pub min: [f64; 2],
    pub max: [f64; 2],
    #[serde(default)]
    pub periodic: [bool; 2],
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// initial particle spacing Δx (m)
    pub spacing: f64,
    /// sort the particles in memory by cell every this many steps (0 = never): neighbours
    /// then sit close in memory, which keeps the sums fast as the particles mix
    #[serde(default = "d_reorder")]
    pub reorder_every: u64,
}

fn d_reorder() -> u64 {
    50
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InitialPressure {
    /// p = 0, ρ = ρ0 (8.1: "pressure and velocity initially set to zero")
    Zero,
    /// p = ρ0 g (surface − y) below the block's top, ρ from the equation of state
    #[default]
    Hydrostatic,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    pub min: [f64; 2],
    pub max: [f64; 2],
    #[serde(default)]
    pub velocity: [f64; 2],
    #[serde(default)]
    pub flag: i32,
    #[serde(default)]
    pub initial_pressure: InitialPressure,
    /// drop the block's particles that lie on the solid side of a wall instead of reporting
    /// an overlap (fills a flume with a sloping bed or a tank of any shape from a rectangle)
    #[serde(default)]
    pub trim: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    Left,
    #[default]
    Right,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// polyline vertices (m), at least two
    pub points: Vec<[f64; 2]>,
    /// which side of the direction of travel is solid (default right: a tank drawn
    /// counter-clockwise … down the left wall, along the bottom, up the right wall)
    #[serde(default)]
    pub solid: Side,
    /// layers of boundary particles (default: enough to cover the kernel support)
    #[serde(default)]
    pub layers: Option<usize>,
    /// a prescribed motion: the wall's particles are moving boundaries (piston, gate)
    #[serde(default)]
    pub motion: Option<WallMotion>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionKind {
    /// a piston wavemaker: x(t) along `direction` from (8.6) or (8.3)
    Piston,
    /// piecewise-linear displacement through the rows of `t` and `x`
    Table,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PistonProfile {
    /// x = S/2 (1 − cos ωt) (8.6): starts at rest, the thesis's choice
    #[default]
    Cosine,
    /// x = S/2 sin ωt (8.3)
    Sine,
    /// the paddle moves with the depth-averaged velocity of the steady nonlinear wave of
    /// height H (Fourier approximation, `stream_function`): for steep shallow-water waves
    StreamFunction,
}

/// The prescribed motion of a [[wall]]: one mechanism for pistons and gates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallMotion {
    pub kind: MotionKind,
    /// piston: wave period T (s)
    #[serde(default)]
    pub period: Option<f64>,
    /// piston: target wave height H (m); the stroke follows from (8.4)–(8.5)
    #[serde(default)]
    pub height: Option<f64>,
    /// piston: the stroke S (m) instead of `height`
    #[serde(default)]
    pub stroke: Option<f64>,
    /// piston: still-water depth at the paddle h0 (m); default `flume.depth`
    #[serde(default)]
    pub depth: Option<f64>,
    /// piston: `cosine` (8.6), `sine` (8.3) or `stream-function` (a nonlinear wave's motion)
    #[serde(default)]
    pub profile: PistonProfile,
    /// piston: direction of the stroke
    #[serde(default = "d_direction")]
    pub direction: [f64; 2],
    /// table: times (s), increasing
    #[serde(default)]
    pub t: Vec<f64>,
    /// table: displacement from the initial position at each time (m)
    #[serde(default)]
    pub x: Vec<[f64; 2]>,
}

fn d_direction() -> [f64; 2] {
    [1.0, 0.0]
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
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
    #[serde(default = "d_gravity")]
    pub gravity: [f64; 2],
    /// a constant acceleration in addition to gravity (m/s²), e.g. to drive a channel flow
    #[serde(default)]
    pub body_force: [f64; 2],
    /// a time-dependent acceleration added to `body_force`: rows [t, a_x, a_y], t
    /// increasing, interpolated linearly and held at the end values outside the table
    #[serde(default)]
    pub body_force_table: Vec<[f64; 3]>,
    /// sound speed c (m/s); or give `mach` and `u_ref` (2.40): c = u_ref / mach
    #[serde(default)]
    pub c: Option<f64>,
    #[serde(default)]
    pub mach: Option<f64>,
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
            gravity: d_gravity(),
            body_force: [0.0; 2],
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
fn d_gravity() -> [f64; 2] {
    [0.0, -9.81]
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sph {
    /// convolution filter: gaussian, rational, polynomial, wendland-c2/c4/c6, cubic-spline, quintic-spline
    #[serde(default = "d_kernel")]
    pub kernel: String,
    /// exponent of the rational kernel
    #[serde(default)]
    pub p: Option<u32>,
    /// cut-off of the gaussian kernel (units of h)
    #[serde(default)]
    pub cutoff: Option<f64>,
    /// deconvolution order n (0 = standard SPH)
    #[serde(default)]
    pub order: usize,
    /// exact (3.78) or gaussian-series (B.10)
    #[serde(default = "d_deconv")]
    pub deconvolution: crate::filter::Deconvolution,
    /// mean neighbour count N_n: h = √(N_n/4π) Δx (3.88)
    #[serde(default)]
    pub neighbours: Option<f64>,
    /// or the smoothing length h (m) directly
    #[serde(default)]
    pub h: Option<f64>,
    #[serde(default)]
    pub neighbour_search: crate::neighbours::Backend,
    /// the FIT (5.24)–(5.28) at every evaluation; `false` (order 0 only) is textbook WCSPH:
    /// ⟨ρ_h⟩ = ρ, ⟨p_h⟩ = p, ũ = u
    #[serde(default = "yes")]
    pub fit: bool,
    /// Verlet skin of the neighbour lists, a fraction of the support radius (0 = a fresh
    /// search at every evaluation; results are the same either way)
    #[serde(default = "d_skin")]
    pub neighbour_skin: f64,
    /// particle velocity: defiltered (5.32) or smoothed
    #[serde(default = "d_motion")]
    pub motion: crate::params::Motion,
    /// the neighbour velocity in D(u|φ) (5.21): smoothed (u_i − ũ_j, as printed) or
    /// defiltered (u_i − u_j: energy-conserving with (5.20))
    #[serde(default)]
    pub divergence: crate::params::Divergence,
    /// particles with kernel completeness Σ w dΩ below this use φ_0 = w (0 = never)
    #[serde(default)]
    pub surface_fallback: f64,
    /// the pair weight of that fallback: min(θ_i, θ_j) or θ_i ("particle")
    #[serde(default)]
    pub surface_fallback_pair: crate::params::FallbackPair,
    /// divide ∇w and ∇φ_n by their moments on the initial lattice (linear fields exact)
    #[serde(default)]
    pub lattice_correction: bool,
    /// particle shifting coefficient A of δr = −A h |u| Δt ∇C (Lind et al. 2012,
    /// Skillen et al. 2013); 0 = off, 2 is the usual value
    #[serde(default)]
    pub shifting: f64,
    /// completeness below which a particle (at a free surface) is shifted along the
    /// surface only
    #[serde(default = "d_shift_surface")]
    pub shifting_surface: f64,
}

fn d_skin() -> f64 {
    0.1
}

fn d_shift_surface() -> f64 {
    0.95
}

impl Default for Sph {
    fn default() -> Self {
        Sph {
            kernel: d_kernel(),
            p: None,
            cutoff: None,
            order: 0,
            deconvolution: d_deconv(),
            neighbours: None,
            h: None,
            neighbour_search: Default::default(),
            neighbour_skin: d_skin(),
            fit: true,
            motion: d_motion(),
            divergence: Default::default(),
            surface_fallback: 0.0,
            surface_fallback_pair: Default::default(),
            lattice_correction: false,
            shifting: 0.0,
            shifting_surface: d_shift_surface(),
        }
    }
}

fn d_kernel() -> String {
    "wendland-c2".into()
}
fn d_deconv() -> crate::filter::Deconvolution {
    crate::filter::Deconvolution::Exact
}
fn d_motion() -> crate::params::Motion {
    crate::params::Motion::Defiltered
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pressure {
    /// equation (5.30), tait (2.35) or linear (2.36)
    #[serde(default = "d_pmodel")]
    pub model: crate::params::PressureModel,
    /// the L terms of (5.30)
    #[serde(default = "yes")]
    pub diffusion: bool,
    /// use max(p, 0) in the pressure-gradient sum (no tension)
    #[serde(default)]
    pub clamp_tension: bool,
    /// δ of the Molteni–Colagrossi density diffusion (δ-SPH: 0.1; 0 = off)
    #[serde(default)]
    pub delta: f64,
    /// diffusion acts on the departure from the hydrostatic state (Fourtakas et al. 2019)
    #[serde(default = "yes")]
    pub hydrostatic_diffusion: bool,
}

impl Default for Pressure {
    fn default() -> Self {
        Pressure { model: d_pmodel(), diffusion: true, clamp_tension: false, delta: 0.0, hydrostatic_diffusion: true }
    }
}

fn d_pmodel() -> crate::params::PressureModel {
    crate::params::PressureModel::Equation
}
fn yes() -> bool {
    true
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Viscosity {
    /// Monaghan's artificial viscosity α_Π (0 = off)
    #[serde(default)]
    pub artificial: f64,
    /// artificial viscosity on receding pairs too (a linear viscosity ν ≈ α_Π h c/8 that
    /// damps the grid-scale velocity modes the two-pass D(μ,σ|φ) cannot see)
    #[serde(default)]
    pub artificial_all_pairs: bool,
    /// artificial viscosity between fluid and boundary particles too (on by default, as
    /// before; off, the walls feel no artificial friction)
    #[serde(default = "yes")]
    pub artificial_walls: bool,
    /// Smagorinsky constant C_s: an eddy viscosity (C_s Δx)² |S| added to ν (the
    /// explicit-LES baseline of Dalrymple & Rogers 2006, who use 0.12); 0 = off
    #[serde(default)]
    pub smagorinsky: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Boundary {
    /// damped (6.11), damped-normal ((6.11) along the wall normal), lennard-jones (6.1),
    /// monaghan-kajtar (6.2) or none
    #[serde(default = "d_force")]
    pub force: crate::params::WallForce,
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
    pub pressure: crate::params::WallPressure,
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

impl Default for Viscosity {
    fn default() -> Self {
        Viscosity { artificial: 0.0, artificial_all_pairs: false, artificial_walls: true, smagorinsky: 0.0 }
    }
}

fn d_force() -> crate::params::WallForce {
    crate::params::WallForce::Damped
}
fn d_wallp() -> crate::params::WallPressure {
    crate::params::WallPressure::Extrapolated
}

/// Checks after every step: what happens to a fluid particle that leaves the domain box, has
/// too few neighbours, or whose density leaves `density_range` (`remove` it and count it, or
/// `stop` the run at the last good state). Non-finite fields and a collapsing Δt always stop
/// the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardSpec {
    #[serde(default = "d_remove")]
    pub escaped: crate::params::GuardAction,
    /// fewer neighbours than this (fluid and boundary, within the support) trips the guard;
    /// 0 = no check (an isolated splash particle is legitimate SPH)
    #[serde(default)]
    pub min_neighbours: usize,
    #[serde(default = "d_stop")]
    pub too_few_neighbours: crate::params::GuardAction,
    /// [min, max] of ρ/ρ0 for a fluid particle (DualSPHysics's RhopOut, 700–1300 kg/m³ for
    /// water): a weakly compressible fluid 30% off its reference density is a collapsing
    /// cluster, not flow; `[0.0, inf]` = no check
    #[serde(default = "d_density_range")]
    pub density_range: [f64; 2],
    #[serde(default = "d_remove")]
    pub density_out: crate::params::GuardAction,
    /// the run stops (it has blown up) once the guards have removed more than this
    /// fraction of the fluid particles
    #[serde(default = "d_max_removed")]
    pub max_removed: f64,
}

impl Default for GuardSpec {
    fn default() -> Self {
        GuardSpec {
            escaped: d_remove(),
            min_neighbours: 0,
            too_few_neighbours: d_stop(),
            density_range: d_density_range(),
            density_out: d_remove(),
            max_removed: d_max_removed(),
        }
    }
}

fn d_max_removed() -> f64 {
    0.05
}

fn d_density_range() -> [f64; 2] {
    [0.7, 1.3]
}

fn d_remove() -> crate::params::GuardAction {
    crate::params::GuardAction::Remove
}
fn d_stop() -> crate::params::GuardAction {
    crate::params::GuardAction::Stop
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// simulated end time (s)
    pub end: f64,
    /// fixed Δt (s); default adaptive
    #[serde(default)]
    pub dt: Option<f64>,
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    #[serde(default = "d_visc")]
    pub viscous: f64,
    #[serde(default = "d_quarter")]
    pub thermal: f64,
    #[serde(default = "d_quarter")]
    pub force: f64,
    /// Δt floor: below it the run stops (s)
    #[serde(default = "d_dtmin")]
    pub min_dt: f64,
}

fn d_cfl() -> f64 {
    0.1
}
fn d_visc() -> f64 {
    0.125
}
fn d_quarter() -> f64 {
    0.25
}
fn d_dtmin() -> f64 {
    1e-9
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProbeKind {
    /// pressure at a point
    Point,
    /// pressure averaged over a wall segment
    Wall,
    /// free-surface elevation at x
    Gauge,
    /// the leading edge (largest x) of the fluid body that contains x (default: the
    /// leftmost fluid particle), robust to detached splash (see `diagnostics::front`)
    Front,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    pub name: String,
    pub kind: ProbeKind,
    /// point probe position (m)
    #[serde(default)]
    pub at: Option<[f64; 2]>,
    /// wall probe segment (m)
    #[serde(default)]
    pub from: Option<[f64; 2]>,
    #[serde(default)]
    pub to: Option<[f64; 2]>,
    /// gauge abscissa (m)
    #[serde(default)]
    pub x: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// run directory (default runs/<name>)
    #[serde(default)]
    pub dir: Option<String>,
    /// snapshot interval (s); default end/50
    #[serde(default)]
    pub snapshot_every: Option<f64>,
    /// probe and energy sampling interval (s); default end/1000
    #[serde(default)]
    pub probe_every: Option<f64>,
    /// a length scale H: probes.csv also gets t√(g/H) and every probe made
    /// non-dimensional (pressure / ρ0 g H, lengths / H)
    #[serde(default)]
    pub reference_length: Option<f64>,
    /// write checkpoint.h5 every this many steps (default: by wall time only)
    #[serde(default)]
    pub checkpoint_every_steps: Option<u64>,
    /// write checkpoint.h5 every this many minutes of wall time (default 10); a
    /// checkpoint is also written when the run ends, however it ends
    #[serde(default)]
    pub checkpoint_every_minutes: Option<f64>,
}

impl Case {
    /// Parse TOML text with `key=value` overrides applied, and validate.
    pub fn from_toml_str(text: &str, overrides: &[String]) -> Result<Case, CaseError> {
        let mut value: toml::Table = text.parse::<toml::Table>().map_err(|e| located(text, &e, "invalid TOML: "))?;
        for o in overrides {
            apply_override(&mut value, o)?;
        }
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
        case.validate().map_err(|e| locate(text, e))?;
        Ok(case)
    }

    /// The case as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Check every value; errors name the key.
    pub fn validate(&self) -> Result<(), CaseError> {
        let finite = |key: &str, v: f64| if v.is_finite() { Ok(()) } else { Err(invalid(key, format!("must be a finite number, got {v}"))) };
        let positive = |key: &str, v: f64| {
            finite(key, v)?;
            if v > 0.0 {
                Ok(())
            } else {
                Err(invalid(key, format!("must be positive, got {v}")))
            }
        };
        let nonneg = |key: &str, v: f64| {
            finite(key, v)?;
            if v >= 0.0 {
                Ok(())
            } else {
                Err(invalid(key, format!("must be ≥ 0, got {v}")))
            }
        };
        if self.dim != 2 {
            return Err(invalid("dim", format!("only 2 is supported, got {}", self.dim)));
        }
        let d = &self.domain;
        for k in 0..2 {
            finite("domain.min", d.min[k])?;
            finite("domain.max", d.max[k])?;
            if d.max[k] <= d.min[k] {
                return Err(invalid("domain.max", format!("must exceed domain.min on every axis ({:?} vs {:?})", d.max, d.min)));
            }
        }
        positive("particles.spacing", self.particles.spacing)?;
        let dx = self.particles.spacing;
        let span = (d.max[0] - d.min[0]).max(d.max[1] - d.min[1]);
        if span / dx > 1e5 {
            return Err(invalid("particles.spacing", format!("{dx} gives more than 1e5 particles along the domain")));
        }
        for k in 0..2 {
            if d.periodic[k] {
                // the lattice domain.min + (i + ½)Δx must close up across the seam
                let cells = (d.max[k] - d.min[k]) / dx;
                if (cells - cells.round()).abs() > 1e-6 * cells.max(1.0) {
                    return Err(invalid(
                        "domain.periodic",
                        format!("a periodic axis must be a whole number of spacings long: {} m / {dx} m = {cells}", d.max[k] - d.min[k]),
                    ));
                }
            }
        }
        if let Some(f) = &self.flume {
            for (k, v) in [("depth", f.depth), ("start", f.start), ("toe", f.toe), ("end", f.end)] {
                finite(&format!("flume.{k}"), v)?;
            }
            positive("flume.depth", f.depth)?;
            positive("flume.slope", f.slope)?;
            if !(f.start < f.toe && f.toe < f.end) {
                return Err(invalid("flume.toe", format!("need start < toe < end, got {} < {} < {}", f.start, f.toe, f.end)));
            }
            if f.slope * (f.end - f.toe) <= f.depth {
                return Err(invalid("flume.end", format!("the beach rises to {:.4} m at x = {}, below the still water depth {}: extend it", f.slope * (f.end - f.toe), f.end, f.depth)));
            }
            if f.start < d.min[0] || f.end > d.max[0] || f.slope * (f.end - f.toe) > d.max[1] || d.min[1] >= 0.0 {
                return Err(invalid("flume", format!("the flume (x {}–{}, bed at y = 0 rising to {:.4}) must lie inside the domain with room below the bed", f.start, f.end, f.slope * (f.end - f.toe))));
            }
            if let Some(b) = &f.breaker {
                finite("flume.breaker.x", b.x)?;
                positive("flume.breaker.width", b.width)?;
                nonneg("flume.breaker.height", b.height)?;
                if b.height >= f.depth {
                    return Err(invalid("flume.breaker.height", format!("{} reaches the still water surface ({} m)", b.height, f.depth)));
                }
                if b.x - 0.5 * b.width < f.start || b.x + 0.5 * b.width > f.end {
                    return Err(invalid("flume.breaker", format!("the bump {}–{} must lie on the bed ({}–{})", b.x - 0.5 * b.width, b.x + 0.5 * b.width, f.start, f.end)));
                }
            }
        }
        if let Some(c) = self.mixing.as_ref().and_then(|m| m.cell) {
            positive("mixing.cell", c)?;
            if c < dx {
                return Err(invalid("mixing.cell", format!("{c} is smaller than the particle spacing {dx}")));
            }
        }
        if let Some(cv) = &self.control_volume {
            for k in 0..2 {
                finite("control_volume.min", cv.min[k])?;
                finite("control_volume.max", cv.max[k])?;
                if cv.max[k] <= cv.min[k] {
                    return Err(invalid("control_volume.max", "must exceed min on every axis"));
                }
            }
            if let Some(s) = cv.swept_height {
                positive("control_volume.swept_height", s)?;
            }
        }
        match &self.initial.file {
            None if self.fluid.is_empty() && self.flume.is_none() => {
                return Err(invalid("fluid", "at least one [[fluid]] block (or an initial.file with x, y) is needed"));
            }
            Some(f) if f.trim().is_empty() => return Err(invalid("initial.file", "is empty")),
            _ => {}
        }
        for k in 0..2 {
            finite("physics.body_force", self.physics.body_force[k])?;
        }
        let table = &self.physics.body_force_table;
        for (r, row) in table.iter().enumerate() {
            for v in row {
                finite(&format!("physics.body_force_table[{r}]"), *v)?;
            }
            if r > 0 && row[0] <= table[r - 1][0] {
                return Err(invalid(format!("physics.body_force_table[{r}]"), "times must increase from row to row"));
            }
        }
        for (b, f) in self.fluid.iter().enumerate() {
            let key = format!("fluid[{b}]");
            for k in 0..2 {
                finite(&format!("{key}.min"), f.min[k])?;
                finite(&format!("{key}.max"), f.max[k])?;
                finite(&format!("{key}.velocity"), f.velocity[k])?;
                if f.max[k] <= f.min[k] {
                    return Err(invalid(format!("{key}.max"), "must exceed min on every axis (empty block)"));
                }
                if f.min[k] < d.min[k] - 1e-12 || f.max[k] > d.max[k] + 1e-12 {
                    return Err(invalid(key.clone(), format!("block {:?}–{:?} lies outside the domain {:?}–{:?}", f.min, f.max, d.min, d.max)));
                }
            }
            if (f.max[0] - f.min[0]) < dx || (f.max[1] - f.min[1]) < dx {
                return Err(invalid(key, format!("block is thinner than one particle spacing ({dx})")));
            }
        }
        for (w, wall) in self.wall.iter().enumerate() {
            let key = format!("wall[{w}].points");
            if wall.points.len() < 2 {
                return Err(invalid(key, "a wall needs at least two points"));
            }
            for p in &wall.points {
                finite(&key, p[0])?;
                finite(&key, p[1])?;
            }
            for s in wall.points.windows(2) {
                if (s[0][0] - s[1][0]).hypot(s[0][1] - s[1][1]) < 1e-12 {
                    return Err(invalid(key, "repeated point (zero-length segment)"));
                }
            }
            if let Some(l) = wall.layers {
                if l == 0 || l > 50 {
                    return Err(invalid(format!("wall[{w}].layers"), format!("must be in 1..=50, got {l}")));
                }
            }
            if let Some(m) = &wall.motion {
                let key = format!("wall[{w}].motion");
                match m.kind {
                    MotionKind::Piston => {
                        let t = m.period.ok_or_else(|| invalid(format!("{key}.period"), "a piston needs its wave period"))?;
                        positive(&format!("{key}.period"), t)?;
                        match (m.height, m.stroke) {
                            (Some(h), None) => positive(&format!("{key}.height"), h)?,
                            (None, Some(st)) => positive(&format!("{key}.stroke"), st)?,
                            _ => return Err(invalid(format!("{key}.height"), "give the target wave height or the stroke, one of them")),
                        }
                        let depth = match (m.depth, &self.flume) {
                            (Some(h), _) => {
                                positive(&format!("{key}.depth"), h)?;
                                h
                            }
                            (None, Some(f)) => f.depth,
                            (None, None) => return Err(invalid(format!("{key}.depth"), "needed (the still-water depth at the paddle), unless a [flume] gives it")),
                        };
                        if m.profile == PistonProfile::StreamFunction {
                            let h = m.height.ok_or_else(|| invalid(format!("{key}.stroke"), "profile = \"stream-function\" designs the stroke from the target `height`; give `height`"))?;
                            let g = self.physics.gravity[0].hypot(self.physics.gravity[1]);
                            // (a bad gravity is reported below, under its own key)
                            if g.is_finite() && g > 0.0 {
                                crate::stream_function::StreamWave::solve(t, depth, h, g, crate::wavemaker::STREAM_MODES).map_err(|e| invalid(format!("{key}.height"), e.to_string()))?;
                            }
                        }
                        finite(&format!("{key}.direction"), m.direction[0])?;
                        finite(&format!("{key}.direction"), m.direction[1])?;
                        if m.direction[0].hypot(m.direction[1]) < 1e-12 {
                            return Err(invalid(format!("{key}.direction"), "must not be zero"));
                        }
                        if !m.t.is_empty() || !m.x.is_empty() {
                            return Err(invalid(format!("{key}.t"), "`t` and `x` belong to kind = \"table\""));
                        }
                    }
                    MotionKind::Table => {
                        if m.t.len() < 2 || m.t.len() != m.x.len() {
                            return Err(invalid(format!("{key}.t"), format!("a table needs ≥ 2 times and as many displacements (got {} and {})", m.t.len(), m.x.len())));
                        }
                        for (r, (t, x)) in m.t.iter().zip(&m.x).enumerate() {
                            finite(&format!("{key}.t"), *t)?;
                            finite(&format!("{key}.x"), x[0])?;
                            finite(&format!("{key}.x"), x[1])?;
                            if r > 0 && *t <= m.t[r - 1] {
                                return Err(invalid(format!("{key}.t"), "times must increase"));
                            }
                        }
                        if m.period.is_some() || m.height.is_some() || m.stroke.is_some() || m.depth.is_some() {
                            return Err(invalid(format!("{key}.kind"), "period/height/stroke/depth belong to kind = \"piston\""));
                        }
                    }
                }
            }
        }
        let ph = &self.physics;
        positive("physics.rho0", ph.rho0)?;
        nonneg("physics.nu", ph.nu)?;
        nonneg("physics.alpha", ph.alpha)?;
        nonneg("physics.gamma", ph.gamma)?;
        positive("physics.heat_capacity_ratio", ph.heat_capacity_ratio)?;
        finite("physics.gravity", ph.gravity[0])?;
        finite("physics.gravity", ph.gravity[1])?;
        match (ph.c, ph.mach, ph.u_ref) {
            (Some(c), None, None) => positive("physics.c", c)?,
            (None, Some(m), Some(u)) => {
                positive("physics.mach", m)?;
                positive("physics.u_ref", u)?;
            }
            (None, _, _) => return Err(invalid("physics.c", "give the sound speed c, or both mach and u_ref (2.40)")),
            (Some(_), _, _) => return Err(invalid("physics.c", "give c or mach/u_ref, not both")),
        }
        let s = &self.sph;
        crate::kernel::KernelSpec::from_name(&s.kernel, s.p, s.cutoff).map_err(|e| invalid("sph.kernel", e.to_string()))?;
        match (s.neighbours, s.h) {
            (Some(n), None) => {
                positive("sph.neighbours", n)?;
                if !(4.0..=400.0).contains(&n) {
                    return Err(invalid("sph.neighbours", format!("must be in 4..=400, got {n}")));
                }
            }
            (None, Some(h)) => {
                positive("sph.h", h)?;
                if h < 0.5 * dx || h > 20.0 * dx {
                    return Err(invalid("sph.h", format!("{h} is outside 0.5–20 particle spacings")));
                }
            }
            (None, None) => {}
            (Some(_), Some(_)) => return Err(invalid("sph.h", "give sph.neighbours or sph.h, not both")),
        }
        if s.order > 7 {
            return Err(invalid("sph.order", format!("must be at most 7, got {}", s.order)));
        }
        nonneg("viscosity.smagorinsky", self.viscosity.smagorinsky)?;
        if self.viscosity.smagorinsky > 1.0 {
            return Err(invalid("viscosity.smagorinsky", format!("{} is far above the usual 0.1–0.2", self.viscosity.smagorinsky)));
        }
        nonneg("sph.shifting", s.shifting)?;
        if s.shifting > 20.0 {
            return Err(invalid("sph.shifting", format!("{} is far above the usual 1–5", s.shifting)));
        }
        nonneg("sph.shifting_surface", s.shifting_surface)?;
        nonneg("sph.neighbour_skin", s.neighbour_skin)?;
        if s.neighbour_skin > 1.0 {
            return Err(invalid("sph.neighbour_skin", format!("must be in [0, 1] (a fraction of the support radius), got {}", s.neighbour_skin)));
        }
        if s.shifting_surface > 1.0 {
            return Err(invalid("sph.shifting_surface", format!("must be in [0, 1], got {}", s.shifting_surface)));
        }
        nonneg("sph.surface_fallback", s.surface_fallback)?;
        if s.surface_fallback > 1.0 {
            return Err(invalid("sph.surface_fallback", format!("must be in [0, 1], got {}", s.surface_fallback)));
        }
        if !s.fit && s.order > 0 {
            return Err(invalid("sph.fit", format!("false (standard SPH without the FIT) needs sph.order = 0, got {}: SPH-i de-filters the FIT's fields", s.order)));
        }
        if !s.fit && s.surface_fallback > 0.0 {
            return Err(invalid("sph.fit", "false needs sph.surface_fallback = 0 (the fallback to φ_0 = w is what order 0 already is)"));
        }
        nonneg("pressure.delta", self.pressure.delta)?;
        if self.pressure.delta > 1.0 {
            return Err(invalid("pressure.delta", format!("must be in [0, 1], got {}", self.pressure.delta)));
        }
        nonneg("viscosity.artificial", self.viscosity.artificial)?;
        let b = &self.boundary;
        nonneg("boundary.ks", b.ks)?;
        if let Some(kd) = b.kd {
            nonneg("boundary.kd", kd)?;
        }
        if let Some(r0) = b.r0 {
            positive("boundary.r0", r0)?;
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
        nonneg("boundary.strength", b.strength)?;
        let t = &self.time;
        positive("time.end", t.end)?;
        if let Some(dt) = t.dt {
            positive("time.dt", dt)?;
            if dt > t.end {
                return Err(invalid("time.dt", format!("{dt} exceeds time.end ({})", t.end)));
            }
            if t.end / dt > 1e9 {
                return Err(invalid("time.dt", format!("{dt} needs more than 1e9 steps")));
            }
        }
        for (k, v) in [("time.cfl", t.cfl), ("time.viscous", t.viscous), ("time.thermal", t.thermal), ("time.force", t.force)] {
            positive(k, v)?;
            if v > 2.0 {
                return Err(invalid(k, format!("coefficient {v} is above 2; explicit schemes need < 1")));
            }
        }
        positive("time.min_dt", t.min_dt)?;
        for (k, p) in self.probe.iter().enumerate() {
            let key = format!("probe[{k}]");
            let inside = |x: [f64; 2]| x[0] >= d.min[0] && x[0] <= d.max[0] && x[1] >= d.min[1] && x[1] <= d.max[1];
            match p.kind {
                ProbeKind::Point => {
                    let a = p.at.ok_or_else(|| invalid(format!("{key}.at"), "a point probe needs `at`"))?;
                    if !inside(a) {
                        return Err(invalid(format!("{key}.at"), format!("{a:?} is outside the domain")));
                    }
                }
                ProbeKind::Wall => {
                    let f = p.from.ok_or_else(|| invalid(format!("{key}.from"), "a wall probe needs `from` and `to`"))?;
                    let t = p.to.ok_or_else(|| invalid(format!("{key}.to"), "a wall probe needs `from` and `to`"))?;
                    if !inside(f) || !inside(t) {
                        return Err(invalid(key, "segment outside the domain"));
                    }
                }
                ProbeKind::Gauge => {
                    let x = p.x.ok_or_else(|| invalid(format!("{key}.x"), "a gauge needs `x`"))?;
                    if !(x >= d.min[0] && x <= d.max[0]) {
                        return Err(invalid(format!("{key}.x"), format!("{x} is outside the domain")));
                    }
                }
                ProbeKind::Front => {
                    if let Some(x) = p.x {
                        if !(x >= d.min[0] && x <= d.max[0]) {
                            return Err(invalid(format!("{key}.x"), format!("{x} is outside the domain")));
                        }
                    }
                }
            }
            if self.probe[..k].iter().any(|q| q.name == p.name) {
                return Err(invalid(format!("{key}.name"), format!("duplicate probe name `{}`", p.name)));
            }
        }
        let o = &self.output;
        if let Some(v) = o.snapshot_every {
            positive("output.snapshot_every", v)?;
        }
        if let Some(v) = o.probe_every {
            positive("output.probe_every", v)?;
        }
        let mr = self.guards.max_removed;
        if !(0.0..=1.0).contains(&mr) {
            return Err(invalid("guards.max_removed", format!("must be a fraction in [0, 1], got {mr}")));
        }
        let [lo, hi] = self.guards.density_range;
        if !(lo >= 0.0 && lo < 1.0 && hi > 1.0) {
            return Err(invalid(
                "guards.density_range",
                format!("must be [min, max] of ρ/ρ0 with 0 ≤ min < 1 < max (the reference density inside), got [{lo}, {hi}]"),
            ));
        }
        if let Some(v) = o.reference_length {
            positive("output.reference_length", v)?;
            if self.physics.gravity == [0.0, 0.0] {
                return Err(invalid("output.reference_length", "non-dimensional columns (t√(g/H), p/ρ0gH) need gravity"));
            }
        }
        if o.checkpoint_every_steps == Some(0) {
            return Err(invalid("output.checkpoint_every_steps", "must be at least 1"));
        }
        if let Some(v) = o.checkpoint_every_minutes {
            positive("output.checkpoint_every_minutes", v)?;
        }
        Ok(())
    }

    /// The piston's wave design (T, L, S, H/S, …) and, with a flume, its Iribarren number:
    /// `(wall index, design, ξ0)` for the first piston.
    pub fn wave_design(&self) -> Option<(usize, crate::wavemaker::WaveDesign, Option<f64>)> {
        self.wall.iter().enumerate().find_map(|(k, w)| {
            let (d, _) = self.piston(w.motion.as_ref()?)?;
            let xi = self.flume.as_ref().map(|f| d.iribarren(f.slope));
            Some((k, d, xi))
        })
    }

    /// The design of a piston motion, and with `profile = "stream-function"` the paddle
    /// that makes the nonlinear wave (its stroke is then the design's). None for other
    /// motions, or (after validation, never) for a wave that cannot be computed.
    pub fn piston(&self, m: &WallMotion) -> Option<(crate::wavemaker::WaveDesign, Option<crate::stream_function::StreamPaddle>)> {
        if m.kind != MotionKind::Piston {
            return None;
        }
        let g = self.physics.gravity[0].hypot(self.physics.gravity[1]);
        let depth = m.depth.or(self.flume.as_ref().map(|f| f.depth))?;
        let d = crate::wavemaker::WaveDesign::new(m.period?, depth, m.height, m.stroke, g, self.physics.rho0);
        match m.profile {
            PistonProfile::StreamFunction => {
                let wave = crate::stream_function::StreamWave::solve(d.period, depth, m.height?, g, crate::wavemaker::STREAM_MODES).ok()?;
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
            walls.push(Wall { points: f.bed_points(self.particles.spacing), solid: Side::Right, layers: None, motion: None });
            fluid.push(FluidBlock {
                min: [f.start, 0.0],
                max: [f.end, f.depth],
                velocity: [0.0, 0.0],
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

/// Add the line of the key a validation error names (see [`key_line`]), if it is in `text`.
pub fn locate(text: &str, e: CaseError) -> CaseError {
    match &e {
        CaseError::Invalid { key, .. } => match key_line(text, key) {
            Some(line) => CaseError::AtLine { line, source: Box::new(e) },
            None => e,
        },
        _ => e,
    }
}

/// A TOML error with its line.
fn located(text: &str, e: &toml::de::Error, prefix: &str) -> CaseError {
    let mut m = format!("{prefix}{}", one_line(e.message()));
    if let Some(at) = e.span().and_then(|r| text.get(r)).filter(|t| !t.is_empty() && t.len() <= 40 && !t.contains('\n')) {
        m.push_str(&format!(" (at `{at}`)"));
    }
    let msg = CaseError::Parse(m);
    match e.span() {
        Some(span) => CaseError::AtLine { line: line_of(text, span.start), source: Box::new(msg) },
        None => msg,
    }
}

/// 1-based line of byte offset `at`.
fn line_of(text: &str, at: usize) -> usize {
    text.as_bytes()[..at.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// The line where the dotted `key` (`particles.spacing`, `fluid[1].max`) is set in the
/// case text, or where its nearest enclosing table starts; `None` if it is not in the
/// text (a default, or an override). A line scanner for the subset of TOML case files
/// use (tables, arrays of tables, `key = value`), not a TOML parser.
pub fn key_line(text: &str, key: &str) -> Option<usize> {
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut best: Option<(usize, usize)> = None; // (matched length, line)
    let mut consider = |full: &str, line: usize| {
        let matches = full == key || (key.starts_with(full) && key[full.len()..].starts_with(['.', '[']));
        if matches && best.is_none_or(|(len, _)| full.len() > len) {
            best = Some((full.len(), line));
        }
    };
    let mut in_multiline = false;
    for (k, raw) in text.lines().enumerate() {
        let line = raw.trim();
        // skip the continuation lines of multi-line arrays: `]` closes them
        if in_multiline {
            if line.starts_with(']') || line.ends_with(']') {
                in_multiline = false;
            }
            continue;
        }
        if let Some(name) = line.strip_prefix("[[").and_then(|l| l.split("]]").next()) {
            let name = name.trim().to_string();
            let c = counts.entry(name.clone()).or_insert(0);
            table = format!("{name}[{c}]");
            *c += 1;
            consider(&table, k + 1);
        } else if let Some(name) = line.strip_prefix('[').and_then(|l| l.split(']').next()) {
            let name = name.trim();
            // `[wall.motion]` after `[[wall]]` is a sub-table of the last wall
            table = match name.split_once('.') {
                Some((head, rest)) if counts.get(head).is_some_and(|&c| c > 0) => format!("{head}[{}].{rest}", counts[head] - 1),
                _ => name.to_string(),
            };
            consider(&table, k + 1);
        } else if let Some((lhs, rhs)) = line.split_once('=') {
            if line.starts_with('#') {
                continue;
            }
            let name = lhs.trim().trim_matches('"');
            let full = if table.is_empty() { name.to_string() } else { format!("{table}.{name}") };
            consider(&full, k + 1);
            let rhs = rhs.split('#').next().unwrap_or("").trim();
            if rhs.starts_with('[') && rhs.matches('[').count() > rhs.matches(']').count() {
                in_multiline = true;
            }
        }
    }
    best.map(|(_, line)| line)
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Apply `a.b.c=value` to the TOML tree; the value is parsed as TOML (number, bool,
/// array, quoted string) and taken as a bare string otherwise. Array elements are
/// addressed as `probe.0.at`.
pub fn apply_override(root: &mut toml::Table, o: &str) -> Result<(), CaseError> {
    let (key, raw) = o.split_once('=').ok_or_else(|| CaseError::BadOverride(o.to_string()))?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
        return Err(CaseError::BadOverride(o.to_string()));
    }
    let raw = raw.trim();
    let value = format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur = root;
    for (k, part) in parts.iter().enumerate() {
        let last = k == parts.len() - 1;
        if last {
            cur.insert(part.to_string(), value);
            return Ok(());
        }
        let entry = cur.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        // arrays of tables: the next part is an index
        if let toml::Value::Array(arr) = entry {
            let idx: usize = parts[k + 1].parse().map_err(|_| CaseError::BadOverride(o.to_string()))?;
            let len = arr.len();
            let item = arr.get_mut(idx).ok_or_else(|| invalid(key, format!("index {idx} out of range ({len} entries)")))?;
            if k + 1 == parts.len() - 1 {
                *item = value;
                return Ok(());
            }
            let toml::Value::Table(t) = item else { return Err(CaseError::BadOverride(o.to_string())) };
            // skip the index part
            return apply_override(t, &format!("{}={raw}", parts[k + 2..].join(".")));
        }
        match entry {
            toml::Value::Table(t) => cur = t,
            _ => return Err(invalid(key, format!("`{part}` is not a table"))),
        }
    }
    Ok(())
}
