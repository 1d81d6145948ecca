//! Terms of the DIT passes (the shape of PySPH's equations and SPHinXsys's local dynamics):
//! a term sums something over a particle's neighbours and says what its sum contributes.
//! A scheme part implements [`ContinuityTerm`] (the continuity, pressure and stress
//! equations of pass A) or [`MomentumTerm`] (the momentum equation of pass B), or both; a
//! pass runs a tuple of terms in one neighbour loop ([`super::dit`]), so a new part is a
//! new type and its place in the scheme's tuple, with no edit in the loops.

use super::rates::{ContinuityRate, Matrix};
use super::{Packed, Pair};
use crate::particles::Vector;

/// One pair (i, j) as a term sees it: the two particles' packed fields, the pair's kernel
/// values, and the neighbourhood for what is not packed (normals, pass A's stresses).
pub struct PairView<'a, const D: usize> {
    /// index of the particle whose sums these are
    pub i: usize,
    /// index of the neighbour
    pub j: usize,
    /// packed fields of i
    pub si: &'a Packed<D>,
    /// packed fields of j
    pub sj: &'a Packed<D>,
    /// the pair's kernel values and gradients
    pub q: &'a Pair<D>,
    /// what the pass reads besides the packed fields
    pub nb: &'a Neighbourhood<'a, D>,
}

/// What a pass reads besides the packed fields: the boundary particles' wall normals,
/// in pass B of a viscous scheme pass A's rates (σ), and the pressure gradient's
/// correction matrices.
pub struct Neighbourhood<'a, const D: usize> {
    /// the boundary particles' wall normals (zero for fluid)
    pub normal: &'a [Vector<D>],
    /// pass A's rates (empty in the fused inviscid pass, where σ ≡ 0)
    pub continuity: &'a [ContinuityRate<D>],
    /// C_i of [`crate::passes::correction`] (empty unless G(p|φ) is corrected)
    pub correction: &'a [Matrix<D>],
    /// β L(u)_i of [`crate::passes::viscous_defilter`] (empty unless Morris's term is
    /// de-filtered)
    pub viscous_offset: &'a [Vector<D>],
    /// ⟨∇ρ⟩_i of [`crate::passes::density_gradient`] (empty unless δ-SPH takes Antuono et
    /// al.'s form)
    pub density_gradient: &'a [Vector<D>],
}

impl<const D: usize> Neighbourhood<'static, D> {
    /// Nothing besides the packed fields (a pass before the DIT).
    pub const EMPTY: Self = Neighbourhood { normal: &[], continuity: &[], correction: &[], viscous_offset: &[], density_gradient: &[] };
}

/// A term of pass A: dρ/dt (5.29), the right-hand side of κ_s dp/dt (5.30), ∇u and σ.
/// Its `finish` runs in the tuple's order, each adding to the particle's rates.
pub trait ContinuityTerm<const D: usize>: Sync {
    /// the term's running sums for one particle
    type Sums: Copy + Send + 'static;
    /// The sums before the first pair.
    fn start(&self, si: &Packed<D>) -> Self::Sums;
    /// The pair (i, j), j not a dry boundary particle.
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>);
    /// Both sides of a pair of fluid particles, `v` as i sees it and `w` as j does: each as
    /// [`Self::pair`] gives it (a term may share what the sides have in common, bit for bit).
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        self.pair(si, v);
        self.pair(sj, w);
    }
    /// Add the term's results to the particle's rates.
    fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>);
}

/// Where a momentum term's sum goes in du_i/dt = F/ρ_i + b + a + f/m_i.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// a force per volume F (stress divergences: −G(p|φ), D(μ,σ|φ)), divided by ρ_i
    Stress,
    /// an acceleration a (artificial viscosity and other dissipation terms)
    Acceleration,
    /// a force f (the wall's), divided by m_i
    Force,
}

/// A pair's contributions by channel (the total force of a moving boundary particle on i,
/// the power a paddle delivers, is taken from them).
#[derive(Clone, Copy, Debug)]
pub struct Channels<const D: usize> {
    /// Σ of the stress divergences (force per volume, N/m³)
    pub stress: Vector<D>,
    /// Σ of the accelerations (m/s²)
    pub accel: Vector<D>,
    /// Σ of the forces (N; per unit depth in 2D)
    pub force: Vector<D>,
}

impl<const D: usize> Default for Channels<D> {
    fn default() -> Self {
        let z = Vector::<D>::zeros();
        Channels { stress: z, accel: z, force: z }
    }
}

impl<const D: usize> Channels<D> {
    #[inline(always)]
    fn add(&mut self, channel: Channel, v: Vector<D>) {
        match channel {
            Channel::Stress => self.stress += v,
            Channel::Acceleration => self.accel += v,
            Channel::Force => self.force += v,
        }
    }
}

/// A term of pass B: its pair term, a vector summed into its channel.
pub trait MomentumTerm<const D: usize>: Sync {
    /// the channel the term's sum goes to
    const CHANNEL: Channel;
    /// The pair (i, j), j not a dry boundary particle.
    fn pair(&self, v: &PairView<D>) -> Vector<D>;
    /// The pair with a dry boundary particle j (which only repels): none by default.
    fn dry_pair(&self, _v: &PairView<D>) -> Option<Vector<D>> {
        None
    }
    /// Both sides of a pair of fluid particles, `v` as i sees it and `w` as j does: each as
    /// [`Self::pair`] gives it (a term may share what the sides have in common, bit for bit).
    #[inline(always)]
    fn pair_both(&self, v: &PairView<D>, w: &PairView<D>) -> (Vector<D>, Vector<D>) {
        (self.pair(v), self.pair(w))
    }
}

/// A tuple of continuity terms run together (implemented for terms, `Option`s of terms and
/// tuples of those).
pub trait ContinuityTerms<const D: usize>: Sync {
    /// each term's running sums, in the tuple's order
    type Sums: Copy + Send + 'static;
    /// Every member's sums before the first pair.
    fn start(&self, si: &Packed<D>) -> Self::Sums;
    /// Add the pair to every member's sums.
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>);
    /// Both sides of a pair of fluid particles into every member's sums.
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>);
    /// Every member's results, in the tuple's order.
    fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>);
}

/// A tuple of momentum terms run together: each keeps its own sum (in neighbour order), and
/// a pair's contributions also go to the pair's [`Channels`].
pub trait MomentumTerms<const D: usize>: Sync {
    /// each term's running sum, in the tuple's order
    type Sums: Copy + Send + 'static;
    /// Every term's sum at zero.
    fn zero(&self) -> Self::Sums;
    /// Add the pair's term of each member to its sum and to the pair's channels.
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>, c: &mut Channels<D>);
    /// The same for a dry boundary particle j.
    fn dry_pair(&self, s: &mut Self::Sums, v: &PairView<D>, c: &mut Channels<D>);
    /// Both sides of a pair of fluid particles into every term's sums (no channels: a fluid
    /// j is no paddle).
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>);
    /// Add each term's sum to its channel, in the tuple's order.
    fn finish(&self, s: Self::Sums, c: &mut Channels<D>);
}

impl<const D: usize, T: ContinuityTerm<D>> ContinuityTerms<D> for &T {
    type Sums = T::Sums;
    #[inline(always)]
    fn start(&self, si: &Packed<D>) -> Self::Sums {
        ContinuityTerm::start(*self, si)
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        ContinuityTerm::pair(*self, s, v)
    }
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        ContinuityTerm::pair_both(*self, si, sj, v, w)
    }
    #[inline(always)]
    fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>) {
        ContinuityTerm::finish(*self, s, si, r)
    }
}

impl<const D: usize, T: ContinuityTerm<D>> ContinuityTerms<D> for Option<&T> {
    type Sums = Option<T::Sums>;
    #[inline(always)]
    fn start(&self, si: &Packed<D>) -> Self::Sums {
        self.map(|t| t.start(si))
    }
    #[inline(always)]
    fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
        if let (Some(t), Some(s)) = (self, s) {
            t.pair(s, v)
        }
    }
    #[inline(always)]
    fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
        if let (Some(t), Some(si), Some(sj)) = (self, si, sj) {
            t.pair_both(si, sj, v, w)
        }
    }
    #[inline(always)]
    fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>) {
        if let (Some(t), Some(s)) = (self, s) {
            t.finish(s, si, r)
        }
    }
}

impl<const D: usize, T: MomentumTerm<D>> MomentumTerms<D> for &T {
    type Sums = Vector<D>;
    #[inline(always)]
    fn zero(&self) -> Vector<D> {
        Vector::<D>::zeros()
    }
    #[inline(always)]
    fn pair(&self, s: &mut Vector<D>, v: &PairView<D>, c: &mut Channels<D>) {
        let f = MomentumTerm::pair(*self, v);
        *s += f;
        c.add(T::CHANNEL, f);
    }
    #[inline(always)]
    fn dry_pair(&self, s: &mut Vector<D>, v: &PairView<D>, c: &mut Channels<D>) {
        if let Some(f) = MomentumTerm::dry_pair(*self, v) {
            *s += f;
            c.add(T::CHANNEL, f);
        }
    }
    #[inline(always)]
    fn pair_both(&self, si: &mut Vector<D>, sj: &mut Vector<D>, v: &PairView<D>, w: &PairView<D>) {
        let (fi, fj) = MomentumTerm::pair_both(*self, v, w);
        *si += fi;
        *sj += fj;
    }
    #[inline(always)]
    fn finish(&self, s: Vector<D>, c: &mut Channels<D>) {
        c.add(T::CHANNEL, s);
    }
}

impl<const D: usize, T: MomentumTerm<D>> MomentumTerms<D> for Option<&T> {
    type Sums = Vector<D>;
    #[inline(always)]
    fn zero(&self) -> Vector<D> {
        Vector::<D>::zeros()
    }
    #[inline(always)]
    fn pair(&self, s: &mut Vector<D>, v: &PairView<D>, c: &mut Channels<D>) {
        if let Some(t) = self {
            t.pair(s, v, c)
        }
    }
    #[inline(always)]
    fn dry_pair(&self, s: &mut Vector<D>, v: &PairView<D>, c: &mut Channels<D>) {
        if let Some(t) = self {
            t.dry_pair(s, v, c)
        }
    }
    #[inline(always)]
    fn pair_both(&self, si: &mut Vector<D>, sj: &mut Vector<D>, v: &PairView<D>, w: &PairView<D>) {
        if let Some(t) = self {
            t.pair_both(si, sj, v, w)
        }
    }
    #[inline(always)]
    fn finish(&self, s: Vector<D>, c: &mut Channels<D>) {
        if let Some(t) = self {
            t.finish(s, c)
        }
    }
}

/// Tuples of terms: each member in order.
macro_rules! tuple_terms {
    ($($t:ident $k:tt),+) => {
        impl<const D: usize, $($t: ContinuityTerms<D>),+> ContinuityTerms<D> for ($($t,)+) {
            type Sums = ($($t::Sums,)+);
            #[inline(always)]
            fn start(&self, si: &Packed<D>) -> Self::Sums {
                ($(self.$k.start(si),)+)
            }
            #[inline(always)]
            fn pair(&self, s: &mut Self::Sums, v: &PairView<D>) {
                $(self.$k.pair(&mut s.$k, v);)+
            }
            #[inline(always)]
            fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
                $(self.$k.pair_both(&mut si.$k, &mut sj.$k, v, w);)+
            }
            #[inline(always)]
            fn finish(&self, s: Self::Sums, si: &Packed<D>, r: &mut ContinuityRate<D>) {
                $(self.$k.finish(s.$k, si, r);)+
            }
        }
        impl<const D: usize, $($t: MomentumTerms<D>),+> MomentumTerms<D> for ($($t,)+) {
            type Sums = ($($t::Sums,)+);
            #[inline(always)]
            fn zero(&self) -> Self::Sums {
                ($(self.$k.zero(),)+)
            }
            #[inline(always)]
            fn pair(&self, s: &mut Self::Sums, v: &PairView<D>, c: &mut Channels<D>) {
                $(self.$k.pair(&mut s.$k, v, c);)+
            }
            #[inline(always)]
            fn dry_pair(&self, s: &mut Self::Sums, v: &PairView<D>, c: &mut Channels<D>) {
                $(self.$k.dry_pair(&mut s.$k, v, c);)+
            }
            #[inline(always)]
            fn pair_both(&self, si: &mut Self::Sums, sj: &mut Self::Sums, v: &PairView<D>, w: &PairView<D>) {
                $(self.$k.pair_both(&mut si.$k, &mut sj.$k, v, w);)+
            }
            #[inline(always)]
            fn finish(&self, s: Self::Sums, c: &mut Channels<D>) {
                $(self.$k.finish(s.$k, c);)+
            }
        }
    };
}

tuple_terms!(A 0);
tuple_terms!(A 0, B 1);
tuple_terms!(A 0, B 1, C 2);
tuple_terms!(A 0, B 1, C 2, E 3);
tuple_terms!(A 0, B 1, C 2, E 3, F 4);
tuple_terms!(A 0, B 1, C 2, E 3, F 4, G 5);
tuple_terms!(A 0, B 1, C 2, E 3, F 4, G 5, H 6);
tuple_terms!(A 0, B 1, C 2, E 3, F 4, G 5, H 6, I 7);
