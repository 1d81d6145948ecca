//! A method is a scheme of small parts, built once from the case: the closure (an equation
//! of state or the pressure equation (5.30)), the velocity divergence (5.21), density
//! diffusion (δ-SPH), the pressure equation's diffusion terms, the pressure gradient
//! (5.20), the viscosity (none, laminar, Smagorinsky), artificial viscosity, the surface
//! fallback, the FIT on or off, the particle motion (5.32) and shifting. Each part holds its
//! own constants and gives its pair term (through [`crate::passes::terms`]) and its Δt
//! limit. Adding a part is adding its file, its field here and its place in the tuple of
//! [`Scheme::continuity_terms`] or [`Scheme::momentum_terms`]; the pass loops do not change.

pub mod artificial_viscosity;
pub mod closure;
pub mod density_diffusion;
pub mod divergence;
pub mod forcing;
pub mod free_surface;
pub mod laminar_viscosity;
pub mod motion;
pub mod pressure_diffusion;
pub mod pressure_gradient;
pub mod shifting;
pub mod surface_fallback;
pub mod viscosity;

pub use artificial_viscosity::ArtificialViscosity;
pub use closure::Closure;
pub use density_diffusion::DensityDiffusion;
pub use divergence::VelocityDivergence;
pub use forcing::Forcing;
pub use laminar_viscosity::LaminarViscosity;
pub use pressure_diffusion::PressureDiffusion;
pub use pressure_gradient::PressureGradient;
pub use shifting::Shifting;
pub use surface_fallback::SurfaceFallback;
pub use viscosity::Viscosity;

use crate::case::{Case, Motion, PressureModel, ShiftingFreeSurface, ShiftingVelocity, ViscousOperator};
use crate::particles::Vector;
use crate::passes::terms::{ContinuityTerms, MomentumTerm, MomentumTerms};

/// The method of a run: every part, with the discretisation (Δx, h) and the reference fluid
/// (ρ0, c) they share.
#[derive(Clone, Debug, PartialEq)]
pub struct Scheme<const D: usize> {
    /// the named scheme the case chose (`sph.scheme`), or "custom"
    pub name: String,
    /// initial particle spacing Δx
    pub dx: f64,
    /// smoothing length h
    pub h: f64,
    /// reference density ρ0 (kg/m³)
    pub rho0: f64,
    /// reference sound speed c0
    pub c: f64,
    /// pressure from an equation of state, or the pressure equation (5.30)
    pub closure: Closure,
    /// run the FIT (false: order 0 without it, ⟨ρ_h⟩ = ρ, ⟨p_h⟩ = p, ũ = u)
    pub fit: bool,
    /// D(u|φ) (5.21) and ∇u
    pub divergence: VelocityDivergence,
    /// δ-SPH density diffusion (`pressure.delta`)
    pub density_diffusion: Option<DensityDiffusion<D>>,
    /// the diffusion terms of (5.30) (`pressure.diffusion`, `physics.alpha`)
    pub pressure_diffusion: Option<PressureDiffusion<D>>,
    /// G(p|φ) (5.20)
    pub pressure_gradient: PressureGradient,
    /// the stress σ (2.10) and its divergence (5.22); None: σ ≡ 0
    pub viscosity: Option<Viscosity>,
    /// ν as Morris's pair term (`viscosity.operator = "morris"`)
    pub laminar: Option<LaminarViscosity>,
    /// Monaghan's artificial viscosity (`viscosity.artificial`)
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// the blend of ∇φ_n into ∇w where the support is truncated
    pub surface: SurfaceFallback,
    /// the velocity that moves the particles (5.32)
    pub motion: Motion,
    /// particle shifting (`sph.shifting`)
    pub shifting: Option<Shifting>,
}

/// The first D components of a case's coordinate array (missing ones 0; the case has checked
/// their number against `dim`).
pub(crate) fn vector<const D: usize>(a: &[f64]) -> Vector<D> {
    Vector::<D>::from_fn(|k, _| a.get(k).copied().unwrap_or(0.0))
}

impl<const D: usize> Scheme<D> {
    /// The scheme a (validated) case describes, with its smoothing length h.
    pub fn from_case(case: &Case, h: f64, table: &crate::filters::kernel_table::KernelTable) -> Self {
        let c = case.sound_speed();
        let (ph, s, pr, vi) = (&case.physics, &case.sph, &case.pressure, &case.viscosity);
        let dx = case.particles.spacing;
        let gravity = vector::<D>(&ph.gravity);
        let closure = Closure::of(case);
        // the diffusion terms see only the departure from rest (Fourtakas et al. 2019)
        let hydro = if pr.hydrostatic_diffusion { ph.rho0 } else { 0.0 };
        // with Morris's operator ν is its pair term, and σ carries an eddy viscosity only
        let viscosity = Viscosity::new(if vi.operator == ViscousOperator::Morris { 0.0 } else { ph.nu }, vi.smagorinsky, dx);
        // ∇u is read by σ (2.10) and the shift's correction of u; else only by diagnostics
        let viscous = viscosity.is_some();
        Scheme {
            name: s.scheme.clone().unwrap_or_else(|| "custom".into()),
            dx,
            h,
            rho0: ph.rho0,
            c,
            closure,
            fit: s.fit,
            divergence: VelocityDivergence { neighbour: s.divergence, correction: s.gradient_correction, full_support: s.gradient_correction_support, free_surface: s.gradient_correction_free_surface, wall: s.wall_divergence, gradient: s.shifting > 0.0 || viscous, fluid_velocity: s.divergence == crate::case::Divergence::Defiltered || !s.fit },
            density_diffusion: (pr.delta > 0.0).then_some(DensityDiffusion { delta: pr.delta, h, c, inv_c2: 1.0 / (c * c), hydro, gravity, gradients: pr.delta_gradients }),
            pressure_diffusion: (pr.model == PressureModel::Equation && pr.diffusion && ph.alpha > 0.0)
                .then_some(PressureDiffusion { alpha: ph.alpha, heat_ratio: ph.heat_capacity_ratio, closure, hydro, gravity }),
            pressure_gradient: PressureGradient { clamp_tension: pr.clamp_tension, corrected: s.pressure_gradient_correction },
            viscosity,
            laminar: (vi.operator == ViscousOperator::Morris && ph.nu > 0.0).then(|| LaminarViscosity::new::<D>(ph.nu, vi.normalise, vi.defilter, table, h)),
            artificial_viscosity: (vi.artificial > 0.0).then_some(ArtificialViscosity {
                alpha: vi.artificial,
                c,
                h,
                all_pairs: vi.artificial_all_pairs,
                walls: vi.artificial_walls,
            }),
            surface: SurfaceFallback { threshold: s.surface_fallback, pair: s.surface_fallback_pair },
            motion: s.motion,
            shifting: (s.shifting > 0.0).then_some(Shifting {
                coefficient: s.shifting,
                surface: s.shifting_surface,
                delta_plus: s.shifting_free_surface == ShiftingFreeSurface::DeltaPlus,
                velocity: s.shifting_velocity,
                volume_relaxation: s.shifting_volume_relaxation,
                h,
                dx,
            }),
        }
    }

    /// Pass A's terms, in the order their results combine: D(u|φ) and ∇u, δ-SPH, the
    /// diffusion of (5.30), the closure's dp/dt, σ.
    pub fn continuity_terms(&self) -> impl ContinuityTerms<D> + '_ {
        (&self.divergence, self.density_diffusion.as_ref(), self.pressure_diffusion.as_ref(), &self.closure, self.viscosity.as_ref())
    }

    /// Pass B's terms with the wall's: D(μ,σ|φ), −G(p|φ), artificial viscosity, the wall
    /// force, Morris's viscosity.
    pub fn momentum_terms<'a, W: MomentumTerm<D>>(&'a self, wall: &'a W) -> impl MomentumTerms<D> + 'a {
        (self.viscosity.as_ref(), &self.pressure_gradient, self.artificial_viscosity.as_ref(), wall, self.laminar.as_ref())
    }

    /// The largest kinematic viscosity of the fluid now (ν, with the eddy viscosity of an
    /// LES), for the viscous Δt limit; 0 for an inviscid scheme.
    pub fn max_viscosity(&self, pt: &crate::particles::Particles<D>, rates: &crate::passes::rates::Rates<D>) -> f64 {
        use rayon::prelude::*;
        // de-filtered, Morris's operator is stiffer by its factor
        let laminar = self.laminar.map_or(0.0, |l| l.nu * l.stiffness);
        let Some(v) = &self.viscosity else { return laminar };
        let mut nu = v.nu;
        if v.smagorinsky > 0.0 {
            nu = (0..pt.len())
                .into_par_iter()
                .filter(|&i| pt.kind[i].is_fluid())
                .map(|i| v.nu + v.eddy(&rates.continuity[i].grad_u))
                .reduce(|| nu, f64::max);
        }
        nu + laminar
    }

    /// The parts in words, for summary.json.
    pub fn describe(&self) -> Vec<String> {
        let mut v = vec![
            format!("closure: {:?} (c = {} m/s)", self.closure.model, self.c),
            format!("FIT: {}", if self.fit { "on" } else { "off" }),
            format!(
                "divergence: neighbour velocity {:?}, walls {:?}{}",
                self.divergence.neighbour,
                self.divergence.wall,
                if self.divergence.correction { ", corrected" } else { "" }
            ),
            format!(
                "pressure gradient{}{}",
                if self.pressure_gradient.corrected { ", corrected" } else { "" },
                if self.pressure_gradient.clamp_tension { ", no tension" } else { "" }
            ),
            format!("motion: {:?}", self.motion),
        ];
        if let Some(d) = &self.density_diffusion {
            v.push(format!("density diffusion: δ = {}{}", d.delta, if d.hydro > 0.0 { ", hydrostatic" } else { "" }));
        }
        if let Some(p) = &self.pressure_diffusion {
            v.push(format!("pressure diffusion: α = {} m²/s, γ = {}", p.alpha, p.heat_ratio));
        }
        if let Some(l) = &self.laminar {
            v.push(format!(
                "viscosity: ν = {} m²/s, Morris's operator{}{}",
                l.nu,
                if l.normalised { ", normalised" } else { "" },
                if l.beta > 0.0 { format!(", de-filtered (β = {:.4e} m²)", l.beta) } else { String::new() }
            ));
        }
        if let Some(vi) = &self.viscosity {
            v.push(format!("viscosity: ν = {} m²/s{}", vi.nu, if vi.smagorinsky > 0.0 { format!(", Smagorinsky C_s = {}", vi.smagorinsky) } else { String::new() }));
        }
        if let Some(a) = &self.artificial_viscosity {
            v.push(format!("artificial viscosity: α = {}{}{}", a.alpha, if a.all_pairs { ", all pairs" } else { "" }, if a.walls { ", walls" } else { "" }));
        }
        if self.surface.threshold > 0.0 {
            v.push(format!("surface fallback: below completeness {}, pair weight {:?}", self.surface.threshold, self.surface.pair));
        }
        if let Some(s) = &self.shifting {
            v.push(format!("shifting: A = {}{}", s.coefficient, match s.velocity {
                ShiftingVelocity::Local => "",
                ShiftingVelocity::Max => ", U = max |u|",
                ShiftingVelocity::Neighbours => ", U = max |u| over the support",
            }));
        }
        v
    }
}
