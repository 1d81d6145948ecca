//! The de-filtering integral transforms (5.20)–(5.23) as particle sums with dΩ_j = m_j/ρ_j
//! and ∇φ_ij = ∇_i φ_h(r_i − r_j): one neighbour loop ([`run`]) over a [`Pass`], which is
//! pass A (a tuple of [`ContinuityTerms`]), pass B ([`MomentumTerms`]) or both fused into
//! one loop when σ ≡ 0 (B then reads nothing A writes). Every sum runs over the particle's
//! sorted neighbour list in its order: the results do not depend on the number of threads,
//! and the fused pass gives the same bits as the two passes. Within a block of particles
//! each pair of fluid particles is evaluated once for both sides, which keeps that order
//! ([`run`]; docs/BENCHMARKS.md, "Each pair once").

use super::pair_loop::{self, PairSums};
use super::rates::{ContinuityRate, MomentumRate};
use super::terms::{Channels, ContinuityTerms, MomentumTerms, Neighbourhood, PairView};
use super::{Packed, Pair, PairKernel};
use crate::neighbours::NeighbourList;
use crate::particles::{Kind, Vector};
use rayon::prelude::*;

/// A neighbour loop's work for one particle i: sums started, fed every pair, finished into
/// the particle's output record(s).
pub trait Pass<const D: usize>: Sync {
    /// the particle's running sums
    type Sums: Copy + Send + 'static;
    /// the particle's output record(s)
    type Out<'o>: Send;
    /// The sums of particle i before its first pair.
    fn start(&self, si: &Packed<D>) -> Self::Sums;
    /// j not a dry boundary particle
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>);
    /// j a dry boundary particle
    fn dry_pair(&self, s: &mut Self::Sums, v: &PairView<D>);
    /// Both sides of a pair of fluid particles: `v` as i sees it, `w` as j does (the same
    /// pair from j, [`PairKernel::mirror`]). Each side as [`Self::pair`] gives it, by default;
    /// a pass may share what the two sides have in common if it keeps their bits.
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        self.pair(si, v);
        self.pair(sj, w);
    }
    /// Write the particle's rates from its sums.
    fn finish(&self, s: Self::Sums, si: &Packed<D>, out: Self::Out<'_>);
    /// A particle that is not fluid has no rates.
    fn zero(out: Self::Out<'_>);
}

/// Pass A: D(u|φ) (5.21), ∇u, the continuity equation (5.29), the pressure equation (5.30)
/// and σ (2.10), as the terms give them.
pub struct Continuity<C>(pub C);

impl<const D: usize, C: ContinuityTerms<D>> Pass<D> for Continuity<C> {
    type Sums = C::Sums;
    type Out<'o> = &'o mut ContinuityRate<D>;
    #[inline(always)]
    fn start(&self, si: &Packed<D>) -> C::Sums {
        self.0.start(si)
    }
    #[inline(always)]
    fn pair(&self, s: &mut C::Sums, v: &PairView<D>) {
        self.0.pair(s, v)
    }
    #[inline(always)]
    fn dry_pair(&self, _s: &mut C::Sums, _v: &PairView<D>) {}
    #[inline(always)]
    fn pair_both(&self, si: &mut C::Sums, sj: &mut C::Sums, v: &PairView<D>, w: &PairView<D>) {
        self.0.pair_both(si, sj, v, w)
    }
    #[inline(always)]
    fn finish(&self, s: C::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>) {
        *r = ContinuityRate::default();
        self.0.finish(s, si, r)
    }
    fn zero(r: &mut ContinuityRate<D>) {
        *r = ContinuityRate::default();
    }
}

/// Pass B: the momentum equation (5.31), ρ du/dt = −G(p|φ) + D(μ,σ|φ) + ρ b + the wall's
/// and the dissipation terms' forces; and the force and power of the moving boundary
/// particles on each fluid particle.
pub struct Momentum<M: MomentumTerms<D>, const D: usize> {
    /// the terms of (5.31), in the order their sums combine
    pub terms: M,
    /// the body acceleration b (gravity and body force) at the evaluated time
    pub body: Vector<D>,
}

/// Pass B's sums for one particle: the terms' own, and the moving boundaries' force and power.
#[derive(Clone, Copy)]
pub struct MomentumSums<S, const D: usize> {
    terms: S,
    paddle_force: Vector<D>,
    paddle_power: f64,
}

impl<const D: usize, M: MomentumTerms<D>> Momentum<M, D> {
    /// A moving boundary particle's whole force on i: its power F·u_j is what a paddle
    /// delivers to the water.
    #[inline(always)]
    fn paddle(s: &mut MomentumSums<M::Sums, D>, v: &PairView<D>, c: &Channels<D>) {
        if v.sj.kind == Kind::MovingBoundary {
            let f = (c.stress / v.si.rho + c.accel) * v.si.mass + c.force;
            s.paddle_force += f;
            s.paddle_power += f.dot(&v.sj.vel);
        }
    }
}

impl<const D: usize, M: MomentumTerms<D>> Pass<D> for Momentum<M, D> {
    type Sums = MomentumSums<M::Sums, D>;
    type Out<'o> = &'o mut MomentumRate<D>;
    #[inline(always)]
    fn start(&self, _si: &Packed<D>) -> Self::Sums {
        MomentumSums { terms: self.terms.zero(), paddle_force: Vector::<D>::zeros(), paddle_power: 0.0 }
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        let mut c = Channels::default();
        self.terms.pair(&mut s.terms, v, &mut c);
        Self::paddle(s, v, &c);
    }
    #[inline(always)]
    fn dry_pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        let mut c = Channels::default();
        self.terms.dry_pair(&mut s.terms, v, &mut c);
        Self::paddle(s, v, &c);
    }
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        self.terms.pair_both(&mut si.terms, &mut sj.terms, v, w);
    }
    #[inline(always)]
    fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut MomentumRate<D>) {
        let mut c = Channels::default();
        self.terms.finish(s.terms, &mut c);
        r.acc = c.stress / si.rho + self.body + c.accel + c.force / si.mass;
        r.wall_force = c.force;
        r.paddle_force = s.paddle_force;
        r.paddle_power = s.paddle_power;
    }
    fn zero(r: &mut MomentumRate<D>) {
        *r = MomentumRate::default();
    }
}

/// Passes A and B in one loop over the pairs (for σ ≡ 0): each pair is evaluated once.
pub struct Fused<A, B>(pub A, pub B);

impl<const D: usize, A: Pass<D>, B: Pass<D>> Pass<D> for Fused<A, B> {
    type Sums = (A::Sums, B::Sums);
    type Out<'o> = (A::Out<'o>, B::Out<'o>);
    #[inline(always)]
    fn start(&self, si: &Packed<D>) -> Self::Sums {
        (self.0.start(si), self.1.start(si))
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        self.0.pair(&mut s.0, v);
        self.1.pair(&mut s.1, v);
    }
    #[inline(always)]
    fn dry_pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        self.0.dry_pair(&mut s.0, v);
        self.1.dry_pair(&mut s.1, v);
    }
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        self.0.pair_both(&mut si.0, &mut sj.0, v, w);
        self.1.pair_both(&mut si.1, &mut sj.1, v, w);
    }
    #[inline(always)]
    fn finish(&self, s: Self::Sums, si: &Packed<D>, out: Self::Out<'_>) {
        self.0.finish(s.0, si, out.0);
        self.1.finish(s.1, si, out.1);
    }
    fn zero(out: Self::Out<'_>) {
        A::zero(out.0);
        B::zero(out.1);
    }
}

pub use super::pair_loop::{PairBuffers, BLOCK};

/// Run a pass over every particle into `outs`, one output per particle, each particle's sums
/// in its neighbour list's order: the gather's bits, whatever the number of threads and the
/// block's length (the lists must be symmetric, as a search's are). Each pair of fluid
/// particles in one block of `block` indices is evaluated once, for both sides
/// (`Pass::pair_both`, the j side from [`PairKernel::mirror`]): [`pair_loop::run`].
pub fn run<'o, const D: usize, P: Pass<D>>(
    pass: &P,
    kernel: &PairKernel<D>,
    nb: &Neighbourhood<D>,
    nl: &NeighbourList,
    block: usize,
    buffers: &PairBuffers,
    outs: impl IndexedParallelIterator<Item = P::Out<'o>>,
) {
    pair_loop::run(&Dit { pass, kernel, nb }, kernel.side.len(), nl, block, buffers, outs);
}

/// A pass over the packed fields as a [`PairSums`] loop.
struct Dit<'a, 'k, P, const D: usize> {
    pass: &'a P,
    kernel: &'a PairKernel<'k, D>,
    nb: &'a Neighbourhood<'a, D>,
}

impl<const D: usize> Default for Pair<D> {
    fn default() -> Self {
        Pair::ZERO
    }
}

impl<const D: usize, P: Pass<D>> PairSums for Dit<'_, '_, P, D> {
    type Pair = Pair<D>;
    type Sums = P::Sums;
    type Out<'o> = P::Out<'o>;
    #[inline(always)]
    fn particle(&self, i: usize) -> (Kind, bool) {
        let si = &self.kernel.side[i];
        (si.kind, si.dry)
    }
    #[inline(always)]
    fn start(&self, i: usize) -> P::Sums {
        self.pass.start(&self.kernel.side[i])
    }
    #[inline(always)]
    fn pair(&self, i: usize, j: usize) -> Pair<D> {
        self.kernel.pair(i, j)
    }
    #[inline(always)]
    fn one(&self, s: &mut P::Sums, i: usize, j: usize, q: &Pair<D>) {
        let side = self.kernel.side;
        if side[j].dry {
            self.pass.dry_pair(s, &view(side, self.nb, i, j, q));
        } else {
            self.pass.pair(s, &view(side, self.nb, i, j, q));
        }
    }
    #[inline(always)]
    fn both(&self, si: &mut P::Sums, sj: &mut P::Sums, i: usize, j: usize, q: &Pair<D>) {
        let side = self.kernel.side;
        let m = self.kernel.mirror(q, i, j);
        self.pass.pair_both(si, sj, &view(side, self.nb, i, j, q), &view(side, self.nb, j, i, &m));
    }
    #[inline(always)]
    fn finish(&self, s: P::Sums, i: usize, out: P::Out<'_>) {
        self.pass.finish(s, &self.kernel.side[i], out)
    }
    #[inline(always)]
    fn zero(&self, out: P::Out<'_>) {
        P::zero(out)
    }
}

/// The pair (i, j) as i sees it.
#[inline(always)]
fn view<'a, const D: usize>(side: &'a [Packed<D>], nb: &'a Neighbourhood<'a, D>, i: usize, j: usize, q: &'a Pair<D>) -> PairView<'a, D> {
    PairView { i, j, si: &side[i], sj: &side[j], q, nb }
}
