//! Solid boundaries (ch. 6) as one part, the wall model: boundary particles carry pressure
//! into the fluid's sums ([`extrapolation`]), their stress into the viscous sum
//! ([`stress`]), repel fluid particles ([`force`], a term of the momentum pass), are dry
//! above the free surface (left out of the sums) with `boundary.dry_above_surface`, and
//! move as prescribed ([`motion`]). A new wall model (mDBC, a Riemann wall) is a new file
//! giving the same update, stress and term.

pub mod extrapolation;
pub mod force;
pub mod motion;
pub mod stress;

pub use force::{wall_force, WallForceParams, WallTerm};
pub use motion::Prescribed;

use crate::case::{Case, WallPressure};
use crate::particles::{Kind, Particles, Vector};
use crate::scheme::Closure;

/// The wall model of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct WallModel<const D: usize> {
    /// the repulsive force, a term of the momentum pass
    pub term: WallTerm,
    /// how boundary particles get the pressure they carry into the fluid's sums
    pub pressure: WallPressure,
    /// boundary particles above the local free surface (no fluid neighbour higher than
    /// Δx/2 below them, against gravity) are "dry": left out of the fluid's sums, they only
    /// repel. Otherwise they act as fluid at p = 0, ρ0 next to the contact line.
    pub dry_above_surface: bool,
    /// initial particle spacing Δx (m): the dry rule's height margin
    pub dx: f64,
    /// gravity g (m/s²): the hydrostatic part of p_w and the dry rule's up
    pub gravity: Vector<D>,
    /// the closure's inverse equation of state gives the walls' density
    pub closure: Closure,
    /// prescribed motions of moving boundary groups, by the particle's flag
    pub motions: Vec<(i32, Prescribed<D>)>,
}

impl<const D: usize> WallModel<D> {
    /// The wall model a (validated) case describes; `w0` = w(0) of the kernel table.
    pub fn from_case(case: &Case, closure: Closure, w0: f64, motions: Vec<(i32, Prescribed<D>)>) -> Self {
        let (b, dx, nu) = (&case.boundary, case.particles.spacing, case.physics.nu);
        let r0 = case.boundary_r0();
        let mb = crate::setup::cell_mass::<D>(case.physics.rho0, dx);
        let params = WallForceParams {
            force: b.force,
            ks: b.ks,
            // (6.14): k^d = m_B ν / Δr_B², Δr_B the range r0 of the boundary force
            kd: b.kd.unwrap_or(mb * nu / (r0 * r0)),
            r0,
            spacing: dx,
            strength: b.strength,
        };
        WallModel {
            term: WallTerm { params, w0 },
            pressure: b.pressure,
            dry_above_surface: b.dry_above_surface,
            dx,
            gravity: crate::scheme::vector::<D>(&case.physics.gravity),
            closure,
            motions,
        }
    }

    /// Put the moving boundary particles where their motions have them at time `t`, from
    /// their positions `start` at the step's start time `t0`.
    pub fn place_moving(&self, pt: &mut Particles<D>, start: &[Vector<D>], t0: f64, t: f64) {
        if self.motions.is_empty() {
            return;
        }
        for i in 0..pt.len() {
            if pt.kind[i] != Kind::MovingBoundary {
                continue;
            }
            let flag = pt.flag[i];
            if let Some((_, m)) = self.motions.iter().find(|(f, _)| *f == flag) {
                let (disp, vel) = m.at(t);
                pt.pos[i] = start[i] + disp - m.at(t0).0;
                pt.vel[i] = vel;
            }
        }
    }
}
