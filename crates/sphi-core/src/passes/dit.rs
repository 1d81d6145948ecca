//! The de-filtering integral transforms (5.20)–(5.23) as particle sums with dΩ_j = m_j/ρ_j
//! and ∇φ_ij = ∇_i φ_h(r_i − r_j): one neighbour loop ([`run`]) over a [`Pass`], which is
//! pass A (a tuple of [`ContinuityTerms`]), pass B ([`MomentumTerms`]) or both fused into
//! one loop when σ ≡ 0 (B then reads nothing A writes). Every sum runs over the particle's
//! sorted neighbour list in its order: the results do not depend on the number of threads,
//! and the fused pass gives the same bits as the two passes. Within a block of particles
//! each pair of fluid particles is evaluated once for both sides, which keeps that order
//! ([`run`]; docs/BENCHMARKS.md, "Each pair once").

use super::rates::{ContinuityRate, MomentumRate};
use super::terms::{Channels, ContinuityTerms, MomentumTerms, Neighbourhood, PairView};
use super::{Packed, Pair, PairKernel};
use crate::neighbours::NeighbourList;
use crate::particles::{Kind, Vector};
use rayon::prelude::*;
use std::any::{Any, TypeId};
use std::sync::Mutex;

/// Neighbours whose pair kernels are evaluated together ([`run`]).
const CHUNK: usize = 16;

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

/// Particles per block of [`run`] by default (the results do not depend on it).
pub const BLOCK: usize = 4096;

/// Run a pass over every particle into `outs`, one output per particle, each particle's sums
/// in its neighbour list's order: the gather's bits, whatever the number of threads and the
/// block's length (the lists must be symmetric, as a search's are).
///
/// Each pair of fluid particles in one block of `block` indices is evaluated once, for both
/// sides (`Pass::pair_both`). That keeps the gather's order of every sum: the lists are
/// sorted, so particle i's sum takes j < i before j > i, ascending; the block's particles are
/// taken in ascending order, so the contributions of its particles below i reach i's sum in
/// ascending order before i adds its own pairs above it. What comes from below the block (its
/// particles' pairs with lower blocks, fluid or wall) is summed first, from i's side, when i's
/// sums are started; pairs that reach above the block are i's side only, as they are the
/// upper block's from below. A boundary particle has no sums: its pairs with the fluid above
/// it are added to theirs when its turn comes, from their side.
pub fn run<'o, const D: usize, P: Pass<D>>(
    pass: &P,
    kernel: &PairKernel<D>,
    nb: &Neighbourhood<D>,
    nl: &NeighbourList,
    block: usize,
    buffers: &PairBuffers,
    outs: impl IndexedParallelIterator<Item = P::Out<'o>>,
) {
    let side = kernel.side;
    let n = side.len();
    let block = block.max(1);
    // i's sum of a pair as the gather takes it
    let one = |s: &mut P::Sums, i: usize, j: usize, q: &Pair<D>| {
        if side[j].dry {
            pass.dry_pair(s, &view(side, nb, i, j, q));
        } else {
            pass.pair(s, &view(side, nb, i, j, q));
        }
    };
    outs.enumerate()
        .fold_chunks(
            block,
            || buffers.take::<P::Sums, D>(),
            |mut b, (k, out)| {
                if b.start == usize::MAX {
                    b.start = k;
                    b.sums.reserve(block.min(n - k));
                }
                let (b0, b1) = (b.start, (b.start + block).min(n));
                let list = nl.of(k);
                let upper = &list[list.partition_point(|&j| j as usize <= k)..];
                let inside = upper.partition_point(|&j| (j as usize) < b1);
                // start the sums of every particle up to the last one k reaches in the block
                let reach = upper[..inside].last().map_or(k, |&j| j as usize);
                while b0 + b.sums.len() <= reach {
                    let m = b0 + b.sums.len();
                    b.sums.push(pass.start(&side[m]));
                    if side[m].kind.is_fluid() {
                        let s = b.sums.last_mut().expect("just pushed");
                        for &j in nl.of(m).iter().take_while(|&&j| (j as usize) < b0) {
                            let j = j as usize;
                            one(s, m, j, &kernel.pair(m, j));
                        }
                    }
                }
                let sk = &side[k];
                if !sk.kind.is_fluid() {
                    P::zero(out);
                    for &j in &upper[..inside] {
                        let j = j as usize;
                        if side[j].kind.is_fluid() {
                            one(&mut b.sums[j - b0], j, k, &kernel.pair(j, k));
                        }
                    }
                    return b;
                }
                // k's sums and those above it, which its pairs reach
                let (own, above) = b.sums.split_at_mut(k - b0 + 1);
                let s = &mut own[k - b0];
                // the pairs' kernel values a chunk at a time, then the terms over them: the
                // square roots, divisions and table reads of one chunk overlap instead of each
                // standing in the chain of the running sums (the same operations in the same
                // order: the same bits)
                for (c, chunk) in upper.chunks(CHUNK).enumerate() {
                    for (q, &j) in b.pairs.iter_mut().zip(chunk) {
                        *q = kernel.pair(k, j as usize);
                    }
                    for (t, (q, &j)) in b.pairs.iter().zip(chunk).enumerate() {
                        let j = j as usize;
                        let sj = &side[j];
                        if c * CHUNK + t < inside && sj.kind.is_fluid() && !sj.dry {
                            let m = kernel.mirror(q, k, j);
                            pass.pair_both(s, &mut above[j - k - 1], &view(side, nb, k, j, q), &view(side, nb, j, k, &m));
                        } else {
                            one(s, k, j, q);
                        }
                    }
                }
                pass.finish(*s, sk, out);
                b
            },
        )
        .for_each(|b| buffers.give_back(b));
}

/// The pair (i, j) as i sees it.
#[inline(always)]
fn view<'a, const D: usize>(side: &'a [Packed<D>], nb: &'a Neighbourhood<'a, D>, i: usize, j: usize, q: &'a Pair<D>) -> PairView<'a, D> {
    PairView { i, j, si: &side[i], sj: &side[j], q, nb }
}

/// One block's state in [`run`]: its first index, the sums of its particles started so far,
/// and the buffer of a chunk's pair kernels.
struct Block<S, const D: usize> {
    start: usize,
    sums: Vec<S>,
    pairs: Vec<Pair<D>>,
}

/// The blocks' buffers of [`run`], kept from one evaluation to the next (no allocation in
/// the time loop once warm), one pool per kind of sums (each pass has its own).
#[derive(Default)]
pub struct PairBuffers {
    pools: Mutex<Vec<Pool>>,
}

/// The kept blocks of one kind of sums, with their heap bytes.
struct Pool {
    id: TypeId,
    blocks: Vec<(Box<dyn Any + Send>, usize)>,
}

/// A copy starts with no kept buffers (they are a cache of capacity, not state).
impl Clone for PairBuffers {
    fn clone(&self) -> Self {
        PairBuffers::default()
    }
}

impl std::fmt::Debug for PairBuffers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PairBuffers({} bytes)", self.memory_bytes())
    }
}

impl PairBuffers {
    /// A block's buffers for sums of type `S`: a kept one, emptied, or a new one.
    fn take<S: Send + 'static, const D: usize>(&self) -> Box<Block<S, D>> {
        let id = TypeId::of::<Block<S, D>>();
        let kept = self.pools.lock().ok().and_then(|mut p| p.iter_mut().find(|q| q.id == id).and_then(|q| q.blocks.pop()));
        match kept.and_then(|(b, _)| b.downcast::<Block<S, D>>().ok()) {
            Some(mut b) => {
                b.start = usize::MAX;
                b.sums.clear();
                b
            }
            None => Box::new(Block { start: usize::MAX, sums: Vec::new(), pairs: vec![Pair::ZERO; CHUNK] }),
        }
    }
    /// Keep a block's buffers for the next evaluation.
    fn give_back<S: Send + 'static, const D: usize>(&self, b: Box<Block<S, D>>) {
        let id = TypeId::of::<Block<S, D>>();
        let bytes = std::mem::size_of::<Block<S, D>>() + b.sums.capacity() * std::mem::size_of::<S>() + b.pairs.capacity() * std::mem::size_of::<Pair<D>>();
        if let Ok(mut p) = self.pools.lock() {
            match p.iter_mut().find(|q| q.id == id) {
                Some(q) => q.blocks.push((b, bytes)),
                None => p.push(Pool { id, blocks: vec![(b, bytes)] }),
            }
        }
    }
    /// Heap bytes of the kept blocks.
    pub fn memory_bytes(&self) -> usize {
        self.pools.lock().map_or(0, |p| p.iter().flat_map(|q| q.blocks.iter().map(|b| b.1)).sum())
    }
}
