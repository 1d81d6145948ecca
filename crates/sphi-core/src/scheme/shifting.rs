//! Particle shifting (Lind, Xu, Stansby & Rogers 2012; Skillen et al. 2013): after each
//! step every fluid particle moves by δr = −D ∇C, D = A h |u| Δt, down the gradient of the
//! particle concentration C = Σ_j w_ij dΩ_j, with the tensile-correction weight of Lind
//! et al. (1 + 0.2 (w_ij/w(Δx))⁴) in the sum. Lagrangian SPH particles in a shear flow
//! line up along streamlines and leave voids (the Taylor–Green vortex in a periodic box
//! loses 40% of its kinetic energy in 0.1 s at Re = 100 without shifting, against 15%
//! analytically; docs/THEORY.md, "Particle shifting"); shifting keeps the distribution
//! close to uniform. The fields are carried to the new position by a first-order Taylor
//! step: ψ += δr·∇ψ for u (with the ∇u of the last evaluation), p and ρ (gradients from
//! the same sum). Where the support is truncated (completeness below
//! `sph.shifting_surface`: a free surface) only the component along the surface is kept,
//! so the surface does not diffuse; particles with less than half a support (splash) are
//! not shifted. With `delta_plus` (δ+-SPH, Sun et al. 2017) the particles shifted along the
//! surface only are instead the free-surface particles of [`super::free_surface`] and
//! every particle with one of them in its support, the normal being the surface
//! particles' own (a kernel-weighted mean of them for the particles below, and also its
//! own where its support is truncated, λ ≤ 0.75, so a tongue's tip is not shifted ahead),
//! and these particles' fields are not Taylor-corrected (their gradients are biased): the
//! completeness rule lets the particles just under its threshold shift outwards, towards
//! the thinned layer above them, and that lifts the surface (docs/THEORY.md).
//!
//! A shift moves a particle but not its volume dΩ = m/ρ: the continuity equation sees only
//! u, so the arrangement can drift away from the volumes that should tile it (a shifted
//! wave's bulk spreads 4% in ten periods with C = Σ w dΩ at 0.96 and ρ unchanged). With
//! `volume_relaxation` κ > 0 (δ+ only) each particle whose support is full — neither it nor
//! a neighbour at the free surface — has its density relaxed towards the one its spacing
//! implies, ρ_i ← ρ_i (1 + κ (C_i/C_lattice − 1)), whose fixed point is the completeness of
//! the initial lattice (C_lattice: 1 but for the lattice sum's aliasing), i.e. the
//! summation density Σ m_j w_ij / C_lattice where ρ is uniform; the initial state of a
//! case is then at rest under it.

use super::free_surface::{self, SurfacePoint};
use crate::case::ShiftingVelocity;
use crate::filters::kernel_table::KernelTable;
use crate::neighbours::{NeighbourList, Periodicity};
use crate::particles::{Kind, Particles, Vector};
use crate::passes::pair_loop::{self, PairBuffers, PairSums};
use crate::passes::rates::ContinuityRate;
use rayon::prelude::*;

/// The shifting part: δr = −A h U Δt ∇C (U = |u_i|, the fluid's largest |u| or the support's), along the
/// surface below `surface` completeness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shifting {
    /// A (2 is the usual value)
    pub coefficient: f64,
    /// completeness below which a particle is shifted along the free surface only
    pub surface: f64,
    /// the free surface and its vicinity of δ+-SPH instead of the completeness rule
    pub delta_plus: bool,
    /// U: each particle's |u_i|, the fluid's largest |u| or the largest over its support
    pub velocity: ShiftingVelocity,
    /// κ: the fraction of C/C_lattice − 1 by which a full-support particle's density is relaxed per
    /// shift (0 = off; δ+ only)
    pub volume_relaxation: f64,
    /// smoothing length h (m)
    pub h: f64,
    /// initial spacing Δx (m): the tensile weight's reference distance
    pub dx: f64,
}

/// One particle's shift and the Taylor corrections of its fields.
#[derive(Clone, Copy, Debug)]
pub struct Shift<const D: usize> {
    /// the shift δr (m)
    pub dr: Vector<D>,
    /// the velocity's Taylor correction δr·∇u (m/s)
    pub du: Vector<D>,
    /// the pressure's δr·∇p (Pa)
    pub dp: f64,
    /// the density's δr·∇ρ (kg/m³)
    pub drho: f64,
}

impl<const D: usize> Default for Shift<D> {
    fn default() -> Self {
        Shift { dr: Vector::<D>::zeros(), du: Vector::<D>::zeros(), dp: 0.0, drho: 0.0 }
    }
}

/// The shifting's buffers (kept between steps: no allocation in the time loop).
#[derive(Clone, Debug, Default)]
pub struct ShiftWork<const D: usize> {
    /// each particle's shift
    pub shifts: Vec<Shift<D>>,
    /// the free-surface detection (δ+-SPH only)
    pub surface: Vec<SurfacePoint<D>>,
    /// the pair loop's block buffers
    pub pairs: PairBuffers,
}

impl<const D: usize> ShiftWork<D> {
    /// Heap bytes.
    pub fn memory_bytes(&self) -> usize {
        crate::particles::bytes_of(&self.shifts) + crate::particles::bytes_of(&self.surface) + self.pairs.memory_bytes()
    }
}

impl Shifting {
    /// Shift the fluid particles after a step of length `dt`, with the ∇u of the last
    /// evaluation (`rates`); `work` is the workspace. Each pair of fluid particles in a block
    /// of `block` indices is evaluated once ([`pair_loop::run`]: the gather's bits).
    #[allow(clippy::too_many_arguments)]
    pub fn shift<const D: usize>(&self, p: &mut Particles<D>, nl: &NeighbourList, per: &Periodicity<D>, table: &KernelTable, rates: &[ContinuityRate<D>], work: &mut ShiftWork<D>, dt: f64, block: usize) {
        let ShiftWork { shifts, surface, pairs } = work;
        if self.delta_plus {
            free_surface::detect(p, nl, per, table, self.h, block, pairs, surface);
        }
        let h = self.h;
        let pt = &*p;
        let n = pt.len();
        let inv_hd = 1.0 / h.powi(D as i32);
        let l = ShiftLoop {
            s: self,
            p: pt,
            per,
            table,
            rates,
            surf: if self.delta_plus { surface } else { &[] },
            inv_hd1: 1.0 / h.powi(D as i32 + 1),
            inv_hd,
            w0: table.eval(0.0).w * inv_hd,
            w_dx: table.eval(self.dx / h).w,
            c_lattice: if self.volume_relaxation > 0.0 { table.lattice_completeness::<D>(h / self.dx) } else { 1.0 },
            // the fluid's largest |u| (a maximum: the same in any order)
            umax: if self.velocity == ShiftingVelocity::Max { (0..n).filter(|&i| pt.kind[i].is_fluid()).map(|i| pt.vel[i].norm()).fold(0.0, f64::max) } else { 0.0 },
            dt,
            // without a periodic axis the displacement is r_i − r_j: one test here, not one
            // per axis and pair (the same values)
            wrap: per.is_periodic(),
        };
        shifts.resize(n, Shift::default());
        pair_loop::run(&l, n, nl, block, pairs, shifts.par_iter_mut());
        for (i, s) in shifts.iter().enumerate() {
            if !p.kind[i].is_fluid() {
                continue;
            }
            p.pos[i] += s.dr;
            if per.is_periodic() {
                per.wrap(&mut p.pos[i]);
            }
            p.vel[i] += s.du;
            p.p[i] += s.dp;
            p.rho[i] += s.drho;
            // the previous state (Verlet's) is carried to the new position the same way
            p.vel_prev[i] += s.du;
            p.p_prev[i] += s.dp;
            p.rho_prev[i] += s.drho;
        }
    }
}

/// The shift's neighbour loop: C_i, ∇C_i (with the tensile weight), ∇p_i, ∇ρ_i, and δ+'s
/// normals of the surface particles in the support.
struct ShiftLoop<'a, const D: usize> {
    s: &'a Shifting,
    p: &'a Particles<D>,
    per: &'a Periodicity<D>,
    table: &'a KernelTable,
    rates: &'a [ContinuityRate<D>],
    /// the free-surface detection (δ+ only; else empty)
    surf: &'a [SurfacePoint<D>],
    inv_hd1: f64,
    inv_hd: f64,
    /// w(0) h^−D: the particle's own term of C_i
    w0: f64,
    /// w(Δx): the tensile weight's reference
    w_dx: f64,
    c_lattice: f64,
    umax: f64,
    dt: f64,
    wrap: bool,
}

/// A pair's shared values: r_ij, w_ij, (dw/dr)/r and the tensile weight (r = 0: left out).
#[derive(Clone, Copy, Debug)]
struct ShiftPair<const D: usize> {
    dx: Vector<D>,
    w: f64,
    dw_r: f64,
    tensile: f64,
    coincident: bool,
}

impl<const D: usize> Default for ShiftPair<D> {
    fn default() -> Self {
        ShiftPair { dx: Vector::<D>::zeros(), w: 0.0, dw_r: 0.0, tensile: 0.0, coincident: false }
    }
}

/// One particle's running sums of the shift.
#[derive(Clone, Copy, Debug)]
struct ShiftSums<const D: usize> {
    /// the completeness C_i = Σ_j w_ij dΩ_j (self included) at the positions being shifted
    c: f64,
    grad_c: Vector<D>,
    grad_p: Vector<D>,
    grad_rho: Vector<D>,
    /// δ+-SPH: the normals of the surface particles in the support, kernel-weighted
    n_near: Vector<D>,
    near_surface: bool,
    /// the largest |u| over the support (`ShiftingVelocity::Neighbours`)
    u_support: f64,
}

impl<const D: usize> ShiftLoop<'_, D> {
    /// i's side of the pair (i, j): r_ij, and the shared w_ij, (dw/dr)/r and tensile weight.
    #[inline(always)]
    fn add(&self, s: &mut ShiftSums<D>, i: usize, j: usize, dx: Vector<D>, q: &ShiftPair<D>) {
        let pt = self.p;
        let gw = dx * q.dw_r;
        let vol = pt.mass[j] / pt.rho[j];
        s.c += q.w * self.inv_hd * vol;
        s.grad_c += gw * (q.tensile * vol);
        s.grad_p += gw * ((pt.p[j] - pt.p[i]) * vol);
        s.grad_rho += gw * ((pt.rho[j] - pt.rho[i]) * vol);
        if self.s.velocity == ShiftingVelocity::Neighbours && pt.kind[j].is_fluid() {
            s.u_support = s.u_support.max(pt.vel[j].norm());
        }
        if self.s.delta_plus && self.surf[j].surface {
            s.n_near += self.surf[j].normal * q.w;
            s.near_surface = true;
        }
    }
}

impl<const D: usize> PairSums for ShiftLoop<'_, D> {
    type Pair = ShiftPair<D>;
    type Sums = ShiftSums<D>;
    type Out<'o> = &'o mut Shift<D>;
    #[inline(always)]
    fn particle(&self, i: usize) -> (Kind, bool) {
        (self.p.kind[i], self.p.dry[i])
    }
    #[inline(always)]
    fn start(&self, i: usize) -> ShiftSums<D> {
        let z = Vector::<D>::zeros();
        let pt = self.p;
        ShiftSums { c: self.w0 * pt.mass[i] / pt.rho[i], grad_c: z, grad_p: z, grad_rho: z, n_near: z, near_surface: false, u_support: pt.vel[i].norm() }
    }
    #[inline(always)]
    fn pair(&self, i: usize, j: usize) -> ShiftPair<D> {
        let dx = self.per.displacement_if(self.wrap, &self.p.pos[i], &self.p.pos[j]);
        let r = dx.norm();
        if r <= 0.0 {
            return ShiftPair { dx, coincident: true, ..ShiftPair::default() };
        }
        let kv = self.table.eval(r / self.s.h);
        ShiftPair { dx, w: kv.w, dw_r: kv.dw * self.inv_hd1 / r, tensile: 1.0 + 0.2 * (kv.w / self.w_dx).powi(4), coincident: false }
    }
    #[inline(always)]
    fn one(&self, s: &mut ShiftSums<D>, i: usize, j: usize, q: &ShiftPair<D>) {
        if !self.p.dry[j] && !q.coincident {
            self.add(s, i, j, q.dx, q);
        }
    }
    #[inline(always)]
    fn both(&self, si: &mut ShiftSums<D>, sj: &mut ShiftSums<D>, i: usize, j: usize, q: &ShiftPair<D>) {
        if q.coincident {
            return;
        }
        self.add(si, i, j, q.dx, q);
        // r_ji as r_j − r_i (the gather's bits), |r_ji| = |r_ij| and the kernel's values the same
        self.add(sj, j, i, self.per.displacement_if(self.wrap, &self.p.pos[j], &self.p.pos[i]), q);
    }
    fn finish(&self, s: ShiftSums<D>, i: usize, out: &mut Shift<D>) {
        let (sh, pt, surf) = (self.s, self.p, self.surf);
        let ShiftSums { c, grad_c, grad_p, grad_rho, n_near, near_surface, u_support } = s;
        *out = Shift::default();
        if c < 0.5 {
            return; // splash: less than half a support
        }
        let u = match sh.velocity {
            ShiftingVelocity::Local => pt.vel[i].norm(),
            ShiftingVelocity::Max => self.umax,
            ShiftingVelocity::Neighbours => u_support,
        };
        let mut dr = -grad_c * (sh.coefficient * sh.h * u * self.dt);
        if sh.delta_plus {
            // at the surface or near it: keep the part along the surface
            let n = if surf[i].surface { surf[i].normal } else { n_near.try_normalize(0.0).unwrap_or(n_near) };
            if surf[i].surface || near_surface {
                dr -= n * n.dot(&dr);
                if n == Vector::<D>::zeros() {
                    dr = Vector::<D>::zeros(); // no normal (a lone particle, or normals that cancel)
                }
                // a truncated support of its own (λ ≤ 0.75, the umbrella not empty): along
                // its own normal too — at a tongue's tip the neighbours' normal is the top's
                // (up) and keeps the forward shift into the void ahead (docs/THEORY.md,
                // "Particle shifting")
                if !surf[i].surface && surf[i].lambda <= free_surface::LAMBDA_INTERIOR {
                    let m = surf[i].normal;
                    dr -= m * m.dot(&dr);
                }
            }
        } else if c < sh.surface {
            // keep the tangential part: the surface normal is along ∇C
            let g2 = grad_c.norm_squared();
            if g2 > 0.0 {
                dr -= grad_c * (dr.dot(&grad_c) / g2);
            }
        }
        if sh.delta_plus && (surf[i].surface || near_surface) {
            // no Taylor step: ∇u, ∇p, ∇ρ from a truncated support are biased, and at a
            // tongue's tip large (the dam break lost 17 particles to the density guard
            // at Δx = 0.01 with it, none without: docs/THEORY.md, "Particle shifting")
            *out = Shift { dr, ..Shift::default() };
            return;
        }
        let mut drho = grad_rho.dot(&dr);
        if sh.delta_plus {
            // a full support: the volume follows the space the particle occupies
            drho += sh.volume_relaxation * pt.rho[i] * (c / self.c_lattice - 1.0);
        }
        *out = Shift { dr, du: self.rates[i].grad_u * dr, dp: grad_p.dot(&dr), drho };
    }
    #[inline(always)]
    fn zero(&self, out: &mut Shift<D>) {
        *out = Shift::default();
    }
}
