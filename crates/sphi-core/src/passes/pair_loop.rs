//! Each pair once, in the gather's order: the neighbour loop of the DIT passes
//! ([`super::dit::run`]), the FIT ([`super::fit`]), the δ+ free-surface detection and the particle shift
//! ([`crate::scheme::free_surface`], [`crate::scheme::shifting`]). A loop says what a pair
//! shares between its two sides (the square root, the division, the table read) and what
//! each side adds to its particle's sums ([`PairSums`]); [`run`] visits each pair of
//! particles with sums in one block of consecutive indices once, and every sum still takes
//! its terms in its neighbour list's order: the gather's bits, whatever the block's length
//! and the number of threads (docs/THEORY.md, "Each pair once, in the gather's order").

use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use rayon::prelude::*;
use std::any::{Any, TypeId};
use std::sync::Mutex;

/// Neighbours whose pair values are evaluated together ([`run`]).
const CHUNK: usize = 16;

/// Particles per block of [`run`] by default (the results do not depend on it).
pub const BLOCK: usize = 4096;

/// What a neighbour j is to the particle i whose pair (i, j) [`run`] takes in i's turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Partner {
    /// j has sums and takes the pair with i's values ([`PairSums::both`])
    Both,
    /// j has sums, but the two sides are apart (j is left out of i's sums as a neighbour: a
    /// dry particle): each side on its own ([`PairSums::one`])
    Apart,
    /// j has no sums: i's side only
    Neighbour,
}

/// A neighbour loop's work: per particle with sums (a fluid particle), sums started, fed
/// every pair of its list, finished into the particle's output.
pub trait PairSums: Sync {
    /// what the two sides of a pair share (distance, kernel values)
    type Pair: Copy + Default + Send + 'static;
    /// one particle's running sums
    type Sums: Copy + Send + 'static;
    /// one particle's output record(s)
    type Out<'o>: Send;
    /// Particle i's kind and whether it is dry: the fluid particles have sums (the others
    /// only add their pairs to their neighbours' sums), and the dry ones are left out of them.
    fn particle(&self, i: usize) -> (Kind, bool);
    /// Particle i has sums.
    #[inline(always)]
    fn has_sums(&self, i: usize) -> bool {
        self.particle(i).0.is_fluid()
    }
    /// What j is to a particle with sums below it in its block.
    #[inline(always)]
    fn partner(&self, j: usize) -> Partner {
        match self.particle(j) {
            (kind, false) if kind.is_fluid() => Partner::Both,
            (kind, true) if kind.is_fluid() => Partner::Apart,
            _ => Partner::Neighbour,
        }
    }
    /// The sums of particle i before its first pair.
    fn start(&self, i: usize) -> Self::Sums;
    /// The pair (i, j)'s shared values, computed from i's side.
    fn pair(&self, i: usize, j: usize) -> Self::Pair;
    /// i's side of the pair (i, j), as the gather takes it.
    fn one(&self, s: &mut Self::Sums, i: usize, j: usize, q: &Self::Pair);
    /// Both sides of the pair (i, j) from its values `q` as i computed them, j sharing:
    /// each side with the bits [`Self::one`] gives it.
    fn both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, i: usize, j: usize, q: &Self::Pair);
    /// Write particle i's output from its sums.
    fn finish(&self, s: Self::Sums, i: usize, out: Self::Out<'_>);
    /// The output of a particle without sums.
    fn zero(&self, out: Self::Out<'_>);
}

/// Run `l` over the `n` particles into `outs`, one output per particle, each particle's sums
/// in its neighbour list's order: the gather's bits, whatever the number of threads and the
/// block's length (the lists must be sorted and symmetric, as a search's are).
///
/// Each pair of particles with sums in one block of `block` indices is evaluated once, for
/// both sides ([`PairSums::both`]). That keeps the gather's order of every sum: the lists are
/// sorted, so particle i's sum takes j < i before j > i, ascending; the block's particles are
/// taken in ascending order, so the contributions of its particles below i reach i's sum in
/// ascending order before i adds its own pairs above it. What comes from below the block (its
/// particles' pairs with lower blocks) is summed first, from i's side, when i's sums are
/// started; pairs that reach above the block are i's side only, as they are the upper
/// block's from below. A particle without sums (a boundary particle) adds its pairs to its
/// neighbours above it in the block when its turn comes, from their side.
pub fn run<'o, L: PairSums>(l: &L, n: usize, nl: &NeighbourList, block: usize, buffers: &PairBuffers, outs: impl IndexedParallelIterator<Item = L::Out<'o>>) {
    let block = block.max(1);
    outs.enumerate()
        .fold_chunks(
            block,
            || buffers.take::<L::Sums, L::Pair>(),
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
                    b.sums.push(l.start(m));
                    if l.has_sums(m) {
                        let s = b.sums.last_mut().expect("just pushed");
                        for &j in nl.of(m).iter().take_while(|&&j| (j as usize) < b0) {
                            let j = j as usize;
                            l.one(s, m, j, &l.pair(m, j));
                        }
                    }
                }
                if !l.has_sums(k) {
                    l.zero(out);
                    for &j in &upper[..inside] {
                        let j = j as usize;
                        if l.has_sums(j) {
                            l.one(&mut b.sums[j - b0], j, k, &l.pair(j, k));
                        }
                    }
                    return b;
                }
                // k's sums and those above it, which its pairs reach
                let (own, above) = b.sums.split_at_mut(k - b0 + 1);
                let s = &mut own[k - b0];
                // the pairs' values a chunk at a time, then the sums over them: the square
                // roots, divisions and table reads of one chunk overlap instead of each
                // standing in the chain of the running sums (the same operations in the same
                // order: the same bits)
                for (c, chunk) in upper.chunks(CHUNK).enumerate() {
                    for (q, &j) in b.pairs.iter_mut().zip(chunk) {
                        *q = l.pair(k, j as usize);
                    }
                    for (t, (q, &j)) in b.pairs.iter().zip(chunk).enumerate() {
                        let j = j as usize;
                        match if c * CHUNK + t < inside { l.partner(j) } else { Partner::Neighbour } {
                            Partner::Both => l.both(s, &mut above[j - k - 1], k, j, q),
                            Partner::Neighbour => l.one(s, k, j, q),
                            Partner::Apart => {
                                l.one(s, k, j, q);
                                l.one(&mut above[j - k - 1], j, k, &l.pair(j, k));
                            }
                        }
                    }
                }
                l.finish(*s, k, out);
                b
            },
        )
        .for_each(|b| buffers.give_back(b));
}

/// One block's state in [`run`]: its first index, the sums of its particles started so far,
/// and the buffer of a chunk's pair values.
struct Block<S, P> {
    start: usize,
    sums: Vec<S>,
    pairs: Vec<P>,
}

/// The blocks' buffers of [`run`], kept from one evaluation to the next (no allocation in
/// the time loop once warm), one pool per kind of sums and pair values (each loop has its own).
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
    /// A block's buffers for sums of type `S` and pairs of type `P`: a kept one, emptied, or a new one.
    fn take<S: Send + 'static, P: Copy + Default + Send + 'static>(&self) -> Box<Block<S, P>> {
        let id = TypeId::of::<Block<S, P>>();
        let kept = self.pools.lock().ok().and_then(|mut p| p.iter_mut().find(|q| q.id == id).and_then(|q| q.blocks.pop()));
        match kept.and_then(|(b, _)| b.downcast::<Block<S, P>>().ok()) {
            Some(mut b) => {
                b.start = usize::MAX;
                b.sums.clear();
                b
            }
            None => Box::new(Block { start: usize::MAX, sums: Vec::new(), pairs: vec![P::default(); CHUNK] }),
        }
    }
    /// Keep a block's buffers for the next evaluation.
    fn give_back<S: Send + 'static, P: Send + 'static>(&self, b: Box<Block<S, P>>) {
        let id = TypeId::of::<Block<S, P>>();
        let bytes = std::mem::size_of::<Block<S, P>>() + b.sums.capacity() * std::mem::size_of::<S>() + b.pairs.capacity() * std::mem::size_of::<P>();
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
