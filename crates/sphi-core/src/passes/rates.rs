//! The derivative buffers one right-hand-side evaluation writes: per particle, pass A's
//! record (continuity, pressure, velocity gradient, stress) and pass B's (momentum, wall
//! and paddle forces), each an array of records (a pass writes one record per particle).

use crate::particles::Vector;
use nalgebra::SMatrix;

/// D×D matrix (velocity gradients, stresses).
pub type Matrix<const D: usize> = SMatrix<f64, D, D>;

/// Pass A's results for one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuityRate<const D: usize> {
    /// dρ/dt (5.29)
    pub drho: f64,
    /// dp/dt (5.30) with the pressure equation, else 0
    pub dp: f64,
    /// D(u|φ) (5.21)
    pub div_u: f64,
    /// ∇u, rows = components of u, where the scheme sums it in the pass (σ, shifting:
    /// `VelocityDivergence::gradient`), else 0: read it through
    /// [`crate::world::World::velocity_gradients`]
    pub grad_u: Matrix<D>,
    /// deviatoric stress σ (2.10); for boundary particles the fluid's, continued into the wall
    pub sigma: Matrix<D>,
    /// the diffusion terms of the pressure equation (5.30) in dp/dt (Pa/s), for P_hf (7.27)
    pub dp_diffusion: f64,
    /// the right-hand side of κ_s dp/dt (5.30) as the terms sum it (the closure makes dp/dt
    /// of it)
    pub dp_rhs: f64,
}

impl<const D: usize> Default for ContinuityRate<D> {
    fn default() -> Self {
        let z = Matrix::<D>::zeros();
        ContinuityRate { drho: 0.0, dp: 0.0, div_u: 0.0, grad_u: z, sigma: z, dp_diffusion: 0.0, dp_rhs: 0.0 }
    }
}

/// Pass B's results for one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumRate<const D: usize> {
    /// du/dt (5.31)
    pub acc: Vector<D>,
    /// the boundary force on the particle (for the boundary work (6.12))
    pub wall_force: Vector<D>,
    /// total force of the moving boundary particles on the particle (pressure, viscous,
    /// artificial viscosity and boundary force)
    pub paddle_force: Vector<D>,
    /// Σ_j F_ij·u_j over the moving boundary particles j: the power they deliver (W)
    pub paddle_power: f64,
}

impl<const D: usize> Default for MomentumRate<D> {
    fn default() -> Self {
        let z = Vector::<D>::zeros();
        MomentumRate { acc: z, wall_force: z, paddle_force: z, paddle_power: 0.0 }
    }
}

/// Every particle's rates of the last evaluation.
#[derive(Clone, Debug, Default)]
pub struct Rates<const D: usize> {
    /// pass A's records, by particle
    pub continuity: Vec<ContinuityRate<D>>,
    /// pass B's records, by particle
    pub momentum: Vec<MomentumRate<D>>,
}

impl<const D: usize> Rates<D> {
    /// One record per particle.
    pub fn resize(&mut self, n: usize) {
        self.continuity.resize(n, ContinuityRate::default());
        self.momentum.resize(n, MomentumRate::default());
    }

    /// Heap bytes of the buffers.
    pub fn memory_bytes(&self) -> usize {
        crate::particles::bytes_of(&self.continuity) + crate::particles::bytes_of(&self.momentum)
    }

    /// Σ_i of the power the moving boundaries deliver, in particle order (the same for every
    /// thread count).
    pub fn paddle_power(&self) -> f64 {
        self.momentum.iter().map(|m| m.paddle_power).sum()
    }
}
