//! Regular particle lattices and parameter sets for verification runs (operator tests,
//! the stability study). Used by tests and benchmarks; the case-file set-up builds its own.

use crate::filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter, FilterError};
use crate::kernel::KernelSpec;
use crate::kernel_table::KernelTable;
use crate::neighbours::{Backend, Periodicity};
use crate::params::{Motion, Params, PressureModel, TimeStep, WallForce, WallParams, WallPressure};
use crate::particles::{Kind, Particles, Vector};
use crate::world::World;

/// h = ξ Δx with ξ = √(N_n/4π) (3.88); see docs/THEORY.md for Δr.
pub fn smoothing_length(neighbours: f64, dx: f64) -> f64 {
    (neighbours / (4.0 * std::f64::consts::PI)).sqrt() * dx
}

/// Parameters of a fluid at rest: ρ0 = 1000, sound speed `c`, linear EOS, no viscosity,
/// no diffusion, no gravity, no walls; Δt = 0.1 Δx/c.
pub fn quiet_params<const D: usize>(dx: f64, h: f64, c: f64) -> Params<D> {
    let rho0 = 1000.0;
    Params {
        dx,
        h,
        rho0,
        c,
        k0: rho0 * c * c,
        gamma_k: 0.0,
        heat_ratio: 1.0,
        alpha: 0.0,
        nu: 0.0,
        gravity: Vector::<D>::zeros(),
        pressure: PressureModel::Linear,
        pressure_diffusion: false,
        clamp_tension: false,
        density_diffusion: 0.0,
        hydrostatic_diffusion: true,
        artificial_viscosity: 0.0,
        smagorinsky: 0.0,
        artificial_all_pairs: false,
        artificial_walls: true,
        motion: Motion::Defiltered,
        fit: true,
        divergence: Default::default(),
        surface_fallback: 0.0,
        fallback_pair: Default::default(),
        shifting: 0.0,
        shifting_surface: 0.95,
        wall: WallParams {
            force: WallForce::None,
            ks: 0.0,
            kd: 0.0,
            r0: 0.0,
            spacing: 0.0,
            strength: 0.0,
            pressure: WallPressure::None,
            dry_above_surface: false,
        },
        dt: TimeStep { fixed: Some(0.1 * dx / c), cfl: 0.1, viscous: 0.125, thermal: 0.25, force: 0.25, min: 0.0 },
        guards: crate::params::Guards::none(),
        body_force: Vector::<D>::zeros(),
        body_force_table: Vec::new(),
    }
}

/// The kernel table for a kernel and deconvolution order.
pub fn table(spec: &KernelSpec, dim: usize, n: usize) -> Result<KernelTable, FilterError> {
    let w = ConvolutionFilter::from_spec(spec, dim)?;
    let phi = DeconvolutionFilter::new(w, n, Deconvolution::Exact)?;
    Ok(KernelTable::new(&phi))
}

/// A 2D `nx × ny` square lattice of spacing `dx` filling [0, nx dx) × [0, ny dx), fluid at
/// rest with density ρ0, periodic in the axes asked for.
pub fn periodic_box(nx: usize, ny: usize, dx: f64, params: Params<2>, table: KernelTable, periodic: [bool; 2]) -> World<2> {
    let mut p = Particles::<2>::default();
    let mass = params.rho0 * dx * dx;
    for j in 0..ny {
        for i in 0..nx {
            let x = Vector::<2>::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            p.push(x, Vector::<2>::zeros(), params.rho0, 0.0, mass, Kind::Fluid, 0);
        }
    }
    let per = Periodicity {
        lo: Vector::<2>::zeros(),
        period: [
            if periodic[0] { Some(nx as f64 * dx) } else { None },
            if periodic[1] { Some(ny as f64 * dx) } else { None },
        ],
    };
    World::new(p, params, table, per, Backend::CellList.build())
}

/// Deterministic pseudo-random numbers in [−1, 1) (SplitMix64), for perturbations.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}
