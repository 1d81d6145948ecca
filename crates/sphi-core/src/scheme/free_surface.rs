//! Free-surface particles (Marrone, Colagrossi, Le Touzé & Graziani 2010): the smallest
//! eigenvalue λ_i of the moment matrix M_i = −Σ_j (r_i − r_j) ⊗ ∇_i w_ij dΩ_j (the identity
//! where the support is full, ≈ 0.5 on a flat surface, → 0 for a lone particle) sorts the
//! particles: λ ≤ 0.2 is at the surface, λ > 0.75 inside, and in between a particle is at
//! the surface if nothing (fluid or wall) lies in the "umbrella" above it along its normal
//! n_i = ν_i/|ν_i|, ν_i = −M_i⁻¹ Σ_j ∇_i w_ij dΩ_j (the outward normal of the renormalised
//! completeness gradient). The umbrella is the cone of half-angle 45° about n_i out to √2 h
//! and, beyond, the disc of radius h about r_i + h n_i (in 3D the same with the cone and the
//! ball). Particle shifting uses it to keep the free surface where the dynamics put it
//! (δ+-SPH, Sun, Colagrossi, Marrone & Zhang 2017): docs/THEORY.md, "Particle shifting".

use crate::filters::kernel_table::KernelTable;
use crate::neighbours::{NeighbourList, Periodicity};
use crate::particles::{Kind, Particles, Vector};
use crate::passes::pair_loop::{self, PairBuffers, PairSums};
use crate::passes::rates::Matrix;
use rayon::prelude::*;

/// λ at or below which a particle is at the free surface whatever its neighbours
/// (Marrone et al. 2010)
pub const LAMBDA_SURFACE: f64 = 0.2;
/// λ above which a particle is inside the fluid (Marrone et al. 2010)
pub const LAMBDA_INTERIOR: f64 = 0.75;

/// What the detection finds at one particle.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint<const D: usize> {
    /// the smallest eigenvalue of (the symmetric part of) M_i
    pub lambda: f64,
    /// the outward unit normal n_i (zero where ν_i vanishes)
    pub normal: Vector<D>,
    /// at the free surface
    pub surface: bool,
}

impl<const D: usize> Default for SurfacePoint<D> {
    fn default() -> Self {
        SurfacePoint { lambda: 1.0, normal: Vector::<D>::zeros(), surface: false }
    }
}

/// Mark the free-surface fluid particles into `out` (one entry per particle; walls and
/// other non-fluid particles are never at the surface but count as neighbours, so a wall
/// is not a free surface). `h` is the smoothing length; each pair of fluid particles in a
/// block of `block` indices is evaluated once ([`pair_loop::run`]: the gather's bits).
#[allow(clippy::too_many_arguments)]
pub fn detect<const D: usize>(p: &Particles<D>, nl: &NeighbourList, per: &Periodicity<D>, table: &KernelTable, h: f64, block: usize, buffers: &PairBuffers, out: &mut Vec<SurfacePoint<D>>) {
    out.resize(p.len(), SurfacePoint::default());
    // without a periodic axis the displacement is r_i − r_j: one test here, not one per
    // axis and pair (the same values)
    let l = Detect { p, nl, per, table, h, inv_hd1: 1.0 / h.powi(D as i32 + 1), wrap: per.is_periodic() };
    pair_loop::run(&l, p.len(), nl, block, buffers, out.par_iter_mut());
}

/// The detection's neighbour loop: M_i and Σ_j ∇_i w_ij dΩ_j.
struct Detect<'a, const D: usize> {
    p: &'a Particles<D>,
    nl: &'a NeighbourList,
    per: &'a Periodicity<D>,
    table: &'a KernelTable,
    h: f64,
    inv_hd1: f64,
    wrap: bool,
}

/// A pair's shared values: r_ij and (dw/dr)/r (0 for r = 0: the pair is left out).
#[derive(Clone, Copy, Debug)]
struct DetectPair<const D: usize> {
    dx: Vector<D>,
    dw_r: f64,
    coincident: bool,
}

impl<const D: usize> Default for DetectPair<D> {
    fn default() -> Self {
        DetectPair { dx: Vector::<D>::zeros(), dw_r: 0.0, coincident: false }
    }
}

impl<const D: usize> Detect<'_, D> {
    /// One side: r_ij and ∇_i w_ij = r_ij (dw/dr)/r, with dΩ_j.
    #[inline(always)]
    fn add(&self, s: &mut (Matrix<D>, Vector<D>), dx: Vector<D>, dw_r: f64, j: usize) {
        let gw = dx * dw_r;
        let vol = self.p.mass[j] / self.p.rho[j];
        s.0 -= dx * gw.transpose() * vol;
        s.1 += gw * vol;
    }
}

impl<const D: usize> PairSums for Detect<'_, D> {
    type Pair = DetectPair<D>;
    type Sums = (Matrix<D>, Vector<D>);
    type Out<'o> = &'o mut SurfacePoint<D>;
    #[inline(always)]
    fn particle(&self, i: usize) -> (Kind, bool) {
        (self.p.kind[i], self.p.dry[i])
    }
    #[inline(always)]
    fn start(&self, _i: usize) -> Self::Sums {
        (Matrix::<D>::zeros(), Vector::<D>::zeros())
    }
    #[inline(always)]
    fn pair(&self, i: usize, j: usize) -> DetectPair<D> {
        let dx = self.per.displacement_if(self.wrap, &self.p.pos[i], &self.p.pos[j]);
        let r = dx.norm();
        if r <= 0.0 {
            return DetectPair { dx, dw_r: 0.0, coincident: true };
        }
        DetectPair { dx, dw_r: self.table.eval(r / self.h).dw * self.inv_hd1 / r, coincident: false }
    }
    #[inline(always)]
    fn one(&self, s: &mut Self::Sums, _i: usize, j: usize, q: &DetectPair<D>) {
        if !self.p.dry[j] && !q.coincident {
            self.add(s, q.dx, q.dw_r, j);
        }
    }
    #[inline(always)]
    fn both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, i: usize, j: usize, q: &DetectPair<D>) {
        if q.coincident {
            return;
        }
        self.add(si, q.dx, q.dw_r, j);
        // r_ji as r_j − r_i (the gather's bits), |r_ji| = |r_ij| and the kernel's value the same
        self.add(sj, self.per.displacement_if(self.wrap, &self.p.pos[j], &self.p.pos[i]), q.dw_r, i);
    }
    fn finish(&self, (m, g): Self::Sums, i: usize, out: &mut SurfacePoint<D>) {
        let lambda = min_eigenvalue(&(0.5 * (m + m.transpose())));
        let nu = -m.try_inverse().map_or(g, |mi| mi * g);
        let len = nu.norm();
        let normal = if len > 0.0 && len.is_finite() { nu / len } else { Vector::<D>::zeros() };
        let surface = lambda <= LAMBDA_SURFACE || (lambda <= LAMBDA_INTERIOR && (len == 0.0 || umbrella_is_empty(self.p, self.nl, self.per, i, &normal, self.h)));
        *out = SurfacePoint { lambda, normal, surface };
    }
    #[inline(always)]
    fn zero(&self, out: &mut SurfacePoint<D>) {
        *out = SurfacePoint::default();
    }
}

/// True if no neighbour of `i` lies in its umbrella along `n` (module comment).
fn umbrella_is_empty<const D: usize>(p: &Particles<D>, nl: &NeighbourList, per: &Periodicity<D>, i: usize, n: &Vector<D>, h: f64) -> bool {
    let (r_cone2, h2) = (2.0 * h * h, h * h);
    let wrap = per.is_periodic();
    !nl.of(i).iter().any(|&j| {
        let j = j as usize;
        if p.dry[j] {
            return false;
        }
        let x = per.displacement_if(wrap, &p.pos[j], &p.pos[i]); // r_j − r_i
        let r2 = x.norm_squared();
        if r2 < r_cone2 {
            // within 45° of n: the normal part exceeds the tangential part
            let a = n.dot(&x);
            a > 0.0 && a * a > r2 - a * a
        } else {
            (x - n * h).norm_squared() < h2
        }
    })
}

/// The smallest eigenvalue of a symmetric D × D matrix (D ≤ 3, closed forms).
pub fn min_eigenvalue<const D: usize>(a: &Matrix<D>) -> f64 {
    match D {
        1 => a[(0, 0)],
        2 => {
            let (t, d) = (0.5 * (a[(0, 0)] + a[(1, 1)]), 0.5 * (a[(0, 0)] - a[(1, 1)]));
            t - d.hypot(a[(0, 1)])
        }
        3 => {
            // the trigonometric solution of the characteristic cubic (Smith 1961)
            let q = a.trace() / 3.0;
            let p1 = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
            let p2 = (a[(0, 0)] - q).powi(2) + (a[(1, 1)] - q).powi(2) + (a[(2, 2)] - q).powi(2) + 2.0 * p1;
            if p2 <= 0.0 {
                return q;
            }
            let pp = (p2 / 6.0).sqrt();
            let b = (a - Matrix::<D>::identity() * q) / pp;
            let det = b[(0, 0)] * (b[(1, 1)] * b[(2, 2)] - b[(1, 2)] * b[(2, 1)]) - b[(0, 1)] * (b[(1, 0)] * b[(2, 2)] - b[(1, 2)] * b[(2, 0)])
                + b[(0, 2)] * (b[(1, 0)] * b[(2, 1)] - b[(1, 1)] * b[(2, 0)]);
            let r: f64 = (0.5 * det).clamp(-1.0, 1.0);
            let phi = r.acos() / 3.0;
            q + 2.0 * pp * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos()
        }
        _ => unimplemented!("free-surface detection is for 1, 2 and 3 dimensions"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_eigenvalue_matches_the_characteristic_roots() {
        let a2 = Matrix::<2>::new(2.0, 1.0, 1.0, 2.0); // eigenvalues 1, 3
        assert!((min_eigenvalue(&a2) - 1.0).abs() < 1e-14);
        // Q diag(0.3, 1, 2) Qᵀ with a rotation Q
        let (c, s) = (0.6f64, 0.8f64);
        let q = Matrix::<3>::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0) * Matrix::<3>::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
        let a3 = q * Matrix::<3>::from_diagonal(&Vector::<3>::new(1.0, 0.3, 2.0)) * q.transpose();
        assert!((min_eigenvalue(&a3) - 0.3).abs() < 1e-12, "{}", min_eigenvalue(&a3));
        assert_eq!(min_eigenvalue(&Matrix::<3>::identity()), 1.0);
    }
}
