//! Resolved run parameters: what the equations need, in SI units, after the case file's
//! defaults and rules (h from N_n, c from the Mach rule, k^d from (6.14)) are applied.

use crate::particles::Vector;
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

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallParams {
    pub force: WallForce,
    /// k^s (N/m) of (6.11)
    pub ks: f64,
    /// k^d (N s/m) of (6.11)
    pub kd: f64,
    /// cut-off r0 (m)
    pub r0: f64,
    /// boundary particle spacing Δb (m): the width of `DampedNormal`'s window along the wall
    pub spacing: f64,
    /// D of (6.1) or K of (6.2)
    pub strength: f64,
    pub pressure: WallPressure,
    /// boundary particles above the local free surface (no fluid neighbour higher than
    /// Δx/2 below them, against gravity) are "dry": left out of the fluid's sums, they only
    /// repel. Otherwise they act as fluid at p = 0, ρ0 next to the contact line.
    pub dry_above_surface: bool,
}

/// Time-step rule: fixed, or the minimum of the criteria.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStep {
    pub fixed: Option<f64>,
    /// acoustic: Δt ≤ C Δx/(c + |u|max)
    pub cfl: f64,
    /// viscous: Δt ≤ C Δx²/ν
    pub viscous: f64,
    /// thermal (2.52): Δt ≤ C h²/(γ α)
    pub thermal: f64,
    /// force: Δt ≤ C √(Δx/|a|max)
    pub force: f64,
    /// below this the run stops (Δt collapse)
    pub min: f64,
}

/// What to do with a particle a guard catches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GuardAction {
    /// take it out of the simulation and count it
    Remove,
    /// end the run at the last good state
    Stop,
}

/// Checks made after every step (issue 9): fluid particles outside the domain box, fluid
/// particles with fewer than `min_neighbours` neighbours, and fluid particles whose density
/// is outside `density`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guards<const D: usize> {
    /// the domain box; a fluid particle outside it (on a non-periodic axis) has escaped
    pub lo: Vector<D>,
    pub hi: Vector<D>,
    pub escaped: GuardAction,
    /// 0 = no check
    pub min_neighbours: usize,
    pub too_few_neighbours: GuardAction,
    /// [min, max] density (kg/m³) of a fluid particle
    pub density: [f64; 2],
    pub density_out: GuardAction,
    /// the run stops once the guards have removed more than this fraction of the fluid
    pub max_removed: f64,
}

impl<const D: usize> Guards<D> {
    /// No box (nothing escapes), no neighbour or density check.
    pub fn none() -> Self {
        Guards {
            lo: Vector::<D>::repeat(f64::NEG_INFINITY),
            hi: Vector::<D>::repeat(f64::INFINITY),
            escaped: GuardAction::Remove,
            min_neighbours: 0,
            too_few_neighbours: GuardAction::Stop,
            density: [0.0, f64::INFINITY],
            density_out: GuardAction::Stop,
            max_removed: 1.0,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Params<const D: usize> {
    /// initial particle spacing Δx
    pub dx: f64,
    /// smoothing length h
    pub h: f64,
    pub rho0: f64,
    /// reference sound speed c0
    pub c: f64,
    /// K_{S,0} = ρ0 c² (2.33)
    pub k0: f64,
    /// dK_S/dP in K_S = K_{S,0} + γ_K P (2.33); also the Tait exponent
    pub gamma_k: f64,
    /// ratio of heat capacities γ = C_P/C_V in (2.32)/(5.30)
    pub heat_ratio: f64,
    /// diffusivity α in (5.30) (thermal diffusivity in the thesis, a numerical diffusion here)
    pub alpha: f64,
    /// kinematic viscosity ν
    pub nu: f64,
    pub gravity: Vector<D>,
    pub pressure: PressureModel,
    /// include the L terms of (5.30)
    pub pressure_diffusion: bool,
    /// δ of the Molteni–Colagrossi (2009) density diffusion δ h c Σ_j 2(ρ_j − ρ_i)
    /// (r_ji·∇_i w_ij)/r_ij² dΩ_j added to dρ/dt (0 = off; δ-SPH uses 0.1)
    pub density_diffusion: f64,
    /// the diffusion terms (δ-SPH and the L terms of (5.30)) act on the departure from the
    /// hydrostatic state ρ0 g·r (Fourtakas et al. 2019): exact zero on a column at rest,
    /// also where the support is truncated (free surface, walls)
    pub hydrostatic_diffusion: bool,
    /// use max(p, 0) in the pressure-gradient sum G(p|φ) (no tension: a free-surface
    /// stabiliser against the tensile instability; the pressure field itself is unchanged)
    pub clamp_tension: bool,
    /// Smagorinsky constant C_s of the explicit-LES baseline (0 = off)
    pub smagorinsky: f64,
    /// Monaghan's artificial viscosity α_Π (0 = off)
    pub artificial_viscosity: f64,
    /// apply it to receding pairs too (`viscosity.artificial_all_pairs`)
    pub artificial_all_pairs: bool,
    /// apply it to fluid–boundary pairs too (`viscosity.artificial_walls`)
    pub artificial_walls: bool,
    pub motion: Motion,
    /// the neighbour velocity in D(u|φ) (5.21)
    pub divergence: Divergence,
    /// run the FIT (false: order 0 without it, ⟨ρ_h⟩ = ρ, ⟨p_h⟩ = p, ũ = u)
    pub fit: bool,
    /// particles whose kernel completeness is below this use φ_0 = w instead of φ_n
    /// (0 = never): the deconvolution assumes a full support (the surface term of (5.15))
    pub surface_fallback: f64,
    /// the pair weight of that fallback
    pub fallback_pair: FallbackPair,
    /// particle shifting coefficient A (0 = off), see [`crate::shifting`]
    pub shifting: f64,
    /// completeness below which shifting is along the free surface only
    pub shifting_surface: f64,
    pub wall: WallParams,
    pub dt: TimeStep,
    pub guards: Guards<D>,
    /// constant acceleration in addition to gravity
    pub body_force: Vector<D>,
    /// time-dependent acceleration added to it: (t, a), t increasing
    pub body_force_table: Vec<(f64, Vector<D>)>,
}

impl<const D: usize> Params<D> {
    /// The body force (acceleration besides gravity) at time t: the constant part plus the
    /// table interpolated linearly, held at its end values outside it.
    pub fn body_force_at(&self, t: f64) -> Vector<D> {
        let tab = &self.body_force_table;
        let var = match (tab.first(), tab.last()) {
            (Some(first), _) if t <= first.0 => first.1,
            (_, Some(last)) if t >= last.0 => last.1,
            (Some(_), Some(_)) => {
                let k = tab.partition_point(|r| r.0 <= t);
                let ((t0, a0), (t1, a1)) = (tab[k - 1], tab[k]);
                a0 + (a1 - a0) * ((t - t0) / (t1 - t0))
            }
            _ => Vector::<D>::zeros(),
        };
        self.body_force + var
    }

    /// Pressure from density for the EOS models.
    pub fn eos(&self, rho: f64) -> f64 {
        match self.pressure {
            PressureModel::Tait => self.k0 / self.gamma_k * ((rho / self.rho0).powf(self.gamma_k) - 1.0),
            PressureModel::Linear | PressureModel::Equation => self.k0 * (rho / self.rho0 - 1.0),
        }
    }

    /// Density from pressure (inverse EOS), used for boundary particles.
    pub fn density_of(&self, p: f64) -> f64 {
        match self.pressure {
            PressureModel::Tait => self.rho0 * (1.0 + self.gamma_k * p / self.k0).max(1e-6).powf(1.0 / self.gamma_k),
            PressureModel::Linear | PressureModel::Equation => self.rho0 * (1.0 + p / self.k0),
        }
    }

    /// Adiabatic incompressibility modulus K_S(p) = K_{S,0} + γ_K p (2.33).
    pub fn bulk_modulus(&self, p: f64) -> f64 {
        (self.k0 + self.gamma_k * p).max(1e-3 * self.k0)
    }
}
