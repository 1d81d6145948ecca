//! `[sph]`: the kernel, the order n of SPH-i and the method's options.

use super::{check::*, invalid, Case, CaseError};
use serde::{Deserialize, Serialize};

/// The velocity scale of particle shifting (`sph.shifting_velocity`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ShiftingVelocity {
    /// the particle's own |u_i|
    #[default]
    Local,
    /// the largest |u| of the fluid
    Max,
    /// the largest |u_j| over the particle's support (itself included): at a stagnation
    /// point of a moving flow the neighbours' speed, in fluid at rest none
    Neighbours,
}

/// Which particles shifting moves along the free surface only (`sph.shifting_free_surface`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ShiftingFreeSurface {
    /// those whose completeness is below `sph.shifting_surface` (the surface normal along ∇C)
    #[default]
    Completeness,
    /// δ+-SPH (Sun et al. 2017): the free-surface particles of Marrone et al. (2010) and
    /// every particle with one of them in its support (normal: theirs)
    DeltaPlus,
}

/// What velocity moves the particles (5.32).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// dr/dt = u, the de-filtered velocity (5.32), as in the thesis
    Defiltered,
    /// dr/dt = ũ_h, the smoothed velocity (a stabiliser; standard SPH's choice, 5.3 (4))
    Smoothed,
    /// particles do not move (an Eulerian diagnostic for stability studies only: it removes
    /// the particle-disorder feedback and leaves the operators' own spectrum)
    Frozen,
}

/// The neighbour's velocity in the divergence D(u|φ) (5.21) of the continuity and pressure
/// equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Divergence {
    /// u_i − ũ_j, as (5.21) prints it
    #[default]
    Smoothed,
    /// u_i − u_j: the partner of G(p|φ) (5.20) that conserves energy exactly, pair by pair.
    /// (5.20) is derived from (5.19) by dropping the term in the fluctuation û = u − ũ
    /// ("momentum transfer due to turbulent fluctuations"); this drops it from (5.21) too
    /// (docs/THEORY.md, "Energy and the divergence's neighbour velocity").
    Defiltered,
}

/// A wall's part of the velocity jump u_i − u_w in D(u|φ) (5.21) (`sph.wall_divergence`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WallDivergence {
    /// u_i − u_w, as (5.21) prints it with the wall's velocity for ũ_j
    #[default]
    Full,
    /// its component along the wall's normal, n (n·(u_i − u_w)): a free-slip ghost, so
    /// fluid sliding along a wall is not compressed by the slip (at n = 1 the full jump puts
    /// it into D through ∇φ_1's sums on a disordered arrangement; docs/THEORY.md,
    /// "Per-particle gradient correction")
    Normal,
}

/// Which weight θ_ij a pair (i, j) takes where the surface fallback blends ∇φ_n into ∇w,
/// ∇φ_ij = ∇w + θ_ij (∇φ_n − ∇w) (`sph.surface_fallback_pair`; docs/THEORY.md, "The
/// surface fallback's pair weight").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FallbackPair {
    /// min(θ_i, θ_j): ∇φ_ij = −∇φ_ji, so the pair forces stay equal and opposite (momentum
    /// is conserved), but a particle with a full support next to the blending zone sums a
    /// mixture of ∇w and ∇φ_n, which is not consistent: on a column at rest it feels up to
    /// ~g. What runs the dam break with n = 1.
    #[default]
    Min,
    /// θ_i: each particle sums one operator, ∇φ_n alone with a full support, so a column at
    /// rest stays at rest under the blending zone; the pair forces of two particles with
    /// different θ are not equal and opposite. What holds the hydrostatic tank with n = 1.
    Particle,
}

/// `[sph]`: the kernel, the deconvolution order n of SPH-i, h, and the method's options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sph {
    /// a named method (`case::schemes`): its keys apply where the case does not set them
    #[serde(default)]
    pub scheme: Option<String>,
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
    pub deconvolution: crate::filters::filter::Deconvolution,
    /// mean neighbour count N_n: h = √(N_n/4π) Δx (3.88)
    #[serde(default)]
    pub neighbours: Option<f64>,
    /// or the smoothing length h (m) directly
    #[serde(default)]
    pub h: Option<f64>,
    /// neighbour search: cell-list (default) or kd-tree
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
    pub motion: Motion,
    /// the neighbour velocity in D(u|φ) (5.21): smoothed (u_i − ũ_j, as printed) or
    /// defiltered (u_i − u_j: energy-conserving with (5.20))
    #[serde(default)]
    pub divergence: Divergence,
    /// a wall's part of u_i − u_w in D(u|φ): full, or along the wall's normal only
    #[serde(default)]
    pub wall_divergence: WallDivergence,
    /// particles with kernel completeness Σ w dΩ below this use φ_0 = w (0 = never)
    #[serde(default)]
    pub surface_fallback: f64,
    /// the pair weight of that fallback: min(θ_i, θ_j) or θ_i ("particle")
    #[serde(default)]
    pub surface_fallback_pair: FallbackPair,
    /// divide ∇w and ∇φ_n by their moments on the initial lattice (linear fields exact)
    #[serde(default)]
    pub lattice_correction: bool,
    /// correct D(u|φ) and ∇u per particle by the inverse of the operator's moment matrix
    /// B_i on the current arrangement (linear velocities exact on any arrangement)
    #[serde(default)]
    pub gradient_correction: bool,
    /// the completeness Σ_j w_ij dΩ_j from which that correction applies (below it the
    /// support is cut by a free surface)
    #[serde(default = "d_gc_support")]
    pub gradient_correction_support: f64,
    /// and not for δ+-SPH's free-surface particles (Marrone et al. 2010) nor any particle
    /// with one in its support
    #[serde(default)]
    pub gradient_correction_free_surface: bool,
    /// correct ∇φ_ij in G(p|φ) (5.20) by each particle's inverse moment matrix, pair by pair
    /// (p_i C_i + p_j C_j), where the support is clear of a free surface: momentum-conserving,
    /// and with `gradient_correction` the energy-conserving partner of the corrected divergence
    #[serde(default)]
    pub pressure_gradient_correction: bool,
    /// particle shifting coefficient A of δr = −A h |u| Δt ∇C (Lind et al. 2012,
    /// Skillen et al. 2013); 0 = off, 2 is the usual value
    #[serde(default)]
    pub shifting: f64,
    /// the velocity scale U of the shift δr = −A h U Δt ∇C: each particle's |u| (Lind et
    /// al. 2012) or the largest |u| of the fluid (δ+-SPH, Sun et al. 2017: stagnation
    /// points, where |u| = 0 and the flow stretches the arrangement most, are shifted too)
    #[serde(default)]
    pub shifting_velocity: ShiftingVelocity,
    /// completeness below which a particle (at a free surface) is shifted along the
    /// surface only
    #[serde(default = "d_shift_surface")]
    pub shifting_surface: f64,
    /// how the particles shifted along the surface only are found
    #[serde(default)]
    pub shifting_free_surface: ShiftingFreeSurface,
    /// κ: with δ+ shifting, the density of a particle with a full support is relaxed by
    /// ρ ← ρ (1 + κ (C/C_lattice − 1)) at each shift, so that its volume m/ρ follows its spacing
    /// (0 = off)
    #[serde(default)]
    pub shifting_volume_relaxation: f64,
}

fn d_skin() -> f64 {
    0.1
}

fn d_gc_support() -> f64 {
    crate::passes::FULL_SUPPORT
}

fn d_shift_surface() -> f64 {
    0.95
}

impl Default for Sph {
    fn default() -> Self {
        Sph {
            scheme: None,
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
            wall_divergence: Default::default(),
            surface_fallback: 0.0,
            surface_fallback_pair: Default::default(),
            lattice_correction: false,
            gradient_correction: false,
            gradient_correction_support: d_gc_support(),
            gradient_correction_free_surface: false,
            pressure_gradient_correction: false,
            shifting: 0.0,
            shifting_velocity: ShiftingVelocity::Local,
            shifting_surface: d_shift_surface(),
            shifting_free_surface: ShiftingFreeSurface::Completeness,
            shifting_volume_relaxation: 0.0,
        }
    }
}

fn d_kernel() -> String {
    "wendland-c2".into()
}
fn d_deconv() -> crate::filters::filter::Deconvolution {
    crate::filters::filter::Deconvolution::Exact
}
fn d_motion() -> Motion {
    Motion::Defiltered
}

impl Sph {
    /// The kernel and its parameters, N_n or h, the order, and the options' ranges and
    /// combinations.
    pub(crate) fn validate(&self, case: &Case) -> Result<(), CaseError> {
        let (s, dx) = (self, case.particles.spacing);
        crate::filters::kernel::KernelSpec::from_name(&s.kernel, s.p, s.cutoff).map_err(|e| invalid("sph.kernel", e.to_string()))?;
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
        nonneg("sph.shifting", s.shifting)?;
        if s.shifting > 20.0 {
            return Err(invalid("sph.shifting", format!("{} is far above the usual 1–5", s.shifting)));
        }
        nonneg("sph.shifting_surface", s.shifting_surface)?;
        nonneg("sph.shifting_volume_relaxation", s.shifting_volume_relaxation)?;
        if s.shifting_volume_relaxation > 1.0 {
            return Err(invalid("sph.shifting_volume_relaxation", format!("must be in [0, 1] (a fraction per step; 0.01 is measured, 0.05 unstable), got {}", s.shifting_volume_relaxation)));
        }
        if s.shifting_volume_relaxation > 0.0 && (s.shifting == 0.0 || s.shifting_free_surface != ShiftingFreeSurface::DeltaPlus) {
            return Err(invalid("sph.shifting_volume_relaxation", "needs sph.shifting > 0 and sph.shifting_free_surface = \"delta-plus\" (its free surface says which supports are full)"));
        }
        if s.shifting_volume_relaxation > 0.0 && case.pressure.model == crate::case::PressureModel::Equation {
            return Err(invalid("sph.shifting_volume_relaxation", "acts through the equation of state (p from ρ); with pressure.model = \"equation\" p is evolved apart from ρ and would not see it: use \"tait\" or \"linear\""));
        }
        nonneg("sph.neighbour_skin", s.neighbour_skin)?;
        if s.neighbour_skin > 1.0 {
            return Err(invalid("sph.neighbour_skin", format!("must be in [0, 1] (a fraction of the support radius), got {}", s.neighbour_skin)));
        }
        if s.shifting_surface > 1.0 {
            return Err(invalid("sph.shifting_surface", format!("must be in [0, 1], got {}", s.shifting_surface)));
        }
        nonneg("sph.gradient_correction_support", s.gradient_correction_support)?;
        if s.gradient_correction_support > 1.0 {
            return Err(invalid("sph.gradient_correction_support", format!("must be in [0, 1] (a completeness), got {}", s.gradient_correction_support)));
        }
        if s.gradient_correction_support != d_gc_support() && !s.gradient_correction {
            return Err(invalid("sph.gradient_correction_support", "says where sph.gradient_correction applies: it needs sph.gradient_correction = true"));
        }
        if s.gradient_correction_free_surface && !s.gradient_correction {
            return Err(invalid("sph.gradient_correction_free_surface", "says where sph.gradient_correction is not applied: it needs sph.gradient_correction = true"));
        }
        nonneg("sph.surface_fallback", s.surface_fallback)?;
        if s.surface_fallback > 1.0 {
            return Err(invalid("sph.surface_fallback", format!("must be in [0, 1], got {}", s.surface_fallback)));
        }
        if !s.fit && s.order > 0 {
            return Err(invalid("sph.fit", format!("false (standard SPH without the FIT) needs sph.order = 0, got {}: SPH-i de-filters the FIT's fields", s.order)));
        }
        if !s.fit && s.pressure_gradient_correction {
            return Err(invalid(
                "sph.pressure_gradient_correction",
                "needs the FIT (sph.fit = true): its completeness tells the particles with a truncated support (a free surface), which are left uncorrected",
            ));
        }
        if !s.fit && s.surface_fallback > 0.0 {
            return Err(invalid("sph.fit", "false needs sph.surface_fallback = 0 (the fallback to φ_0 = w is what order 0 already is)"));
        }
        Ok(())
    }
}
