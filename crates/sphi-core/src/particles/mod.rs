//! Particle storage, structure of arrays (one Vec per field).
//!
//! The de-filtered fields {ρ, p, u} are the evolved state of SPH-i (ch. 5); the smoothed
//! fields {⟨ρ_h⟩, ⟨p_h⟩, ũ_h} are recomputed from them by the FIT (5.24)–(5.28) whenever the
//! right-hand side is evaluated. For n = 0 both coincide in spirit with standard SPH.

pub mod reorder;

use nalgebra::SVector;

/// Particles per parallel item of a reduction over the particles (the time step's maxima,
/// the guards' searches): serial within it, as a parallel item per particle costs more than
/// a test of one (docs/BENCHMARKS.md, twenty-second session).
pub const REDUCTION_CHUNK: usize = 4096;

/// Heap bytes of a Vec's buffer (its capacity).
pub fn bytes_of<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

/// A D-dimensional vector.
pub type Vector<const D: usize> = SVector<f64, D>;

/// What a particle is (Fig 8.22).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[repr(u8)]
pub enum Kind {
    /// 0: a fluid particle, evolved by the SPH-i equations
    Fluid = 0,
    /// 1: a boundary particle of a fixed wall
    FixedBoundary = 1,
    /// 2: a boundary particle of a wall with a prescribed motion (piston, gate)
    MovingBoundary = 2,
}

impl Kind {
    /// True for [`Kind::Fluid`].
    pub fn is_fluid(self) -> bool {
        self == Kind::Fluid
    }
    /// True for fixed and moving boundary particles.
    pub fn is_boundary(self) -> bool {
        matches!(self, Kind::FixedBoundary | Kind::MovingBoundary)
    }
    /// Every kind, in the order of their codes.
    pub const ALL: [Kind; 3] = [Kind::Fluid, Kind::FixedBoundary, Kind::MovingBoundary];
    /// Kebab-case name, the same as the serialised form.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Fluid => "fluid",
            Kind::FixedBoundary => "fixed-boundary",
            Kind::MovingBoundary => "moving-boundary",
        }
    }
}

/// All particles of a simulation.
#[derive(Clone, Debug, Default)]
pub struct Particles<const D: usize> {
    /// position r (m)
    pub pos: Vec<Vector<D>>,
    /// de-filtered velocity u
    pub vel: Vec<Vector<D>>,
    /// de-filtered density ρ
    pub rho: Vec<f64>,
    /// de-filtered pressure p
    pub p: Vec<f64>,
    /// particle mass m (kg; per metre of depth in 2D)
    pub mass: Vec<f64>,
    /// what the particle is
    pub kind: Vec<Kind>,
    /// integer flag / tracer (e.g. ±1 for two water bodies)
    pub flag: Vec<i32>,
    /// smoothed density ⟨ρ_h⟩ (5.24)
    pub rho_s: Vec<f64>,
    /// smoothed pressure ⟨p_h⟩ (5.26)
    pub p_s: Vec<f64>,
    /// smoothed (density-weighted) velocity ũ_h (5.28)
    pub vel_s: Vec<Vector<D>>,
    /// u at the previous step (the Verlet integrator's u^{n−1}; the current u otherwise)
    pub vel_prev: Vec<Vector<D>>,
    /// ρ at the previous step (Verlet's ρ^{n−1})
    pub rho_prev: Vec<f64>,
    /// p at the previous step (Verlet's p^{n−1})
    pub p_prev: Vec<f64>,
    /// the wall's outward unit normal (boundary particles; zero for fluid)
    pub normal: Vec<Vector<D>>,
    /// kernel completeness Σ_j w_ij dΩ_j (self included): ≈ 1 with a full support, less at a
    /// free surface (computed by the FIT)
    pub completeness: Vec<f64>,
    /// boundary particles above the free surface, left out of the sums
    /// (`boundary.dry_above_surface`); always false for fluid
    pub dry: Vec<bool>,
    /// the control-volume marker ψ of 8.3.3: set once a fluid particle has entered Ω_b
    pub psi: Vec<bool>,
    /// the particle's index at set-up: particles are reordered in memory for locality
    /// (`particles.reorder_every`), the id follows each one
    pub id: Vec<u32>,
}

/// Buffers for [`Particles::permute`], one per field type (kept to reuse their capacity).
#[derive(Clone, Debug, Default)]
pub struct PermuteScratch<const D: usize> {
    vec: Vec<Vector<D>>,
    f: Vec<f64>,
    i: Vec<i32>,
    kind: Vec<Kind>,
    b: Vec<bool>,
    u: Vec<u32>,
}

impl<const D: usize> PermuteScratch<D> {
    /// Heap bytes of the buffers (their capacities).
    pub fn memory_bytes(&self) -> usize {
        bytes_of(&self.vec) + bytes_of(&self.f) + bytes_of(&self.i) + bytes_of(&self.kind) + bytes_of(&self.b) + bytes_of(&self.u)
    }
}

impl<const D: usize> Particles<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    /// True if there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Append a particle; smoothed fields start equal to the de-filtered ones.
    #[allow(clippy::too_many_arguments)]
    pub fn push(&mut self, pos: Vector<D>, vel: Vector<D>, rho: f64, p: f64, mass: f64, kind: Kind, flag: i32) {
        self.pos.push(pos);
        self.vel.push(vel);
        self.rho.push(rho);
        self.p.push(p);
        self.mass.push(mass);
        self.kind.push(kind);
        self.flag.push(flag);
        self.rho_s.push(rho);
        self.p_s.push(p);
        self.vel_s.push(vel);
        self.vel_prev.push(vel);
        self.rho_prev.push(rho);
        self.p_prev.push(p);
        self.normal.push(Vector::<D>::zeros());
        self.completeness.push(1.0);
        self.dry.push(false);
        self.psi.push(false);
        self.id.push(self.id.len() as u32);
    }

    /// Put particle perm[k] at position k, for every field.
    pub fn permute(&mut self, perm: &[u32], s: &mut PermuteScratch<D>) {
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[u32], scratch: &mut Vec<T>) {
            scratch.clear();
            scratch.extend(perm.iter().map(|&k| v[k as usize]));
            std::mem::swap(v, scratch);
        }
        apply(&mut self.pos, perm, &mut s.vec);
        apply(&mut self.vel, perm, &mut s.vec);
        apply(&mut self.vel_s, perm, &mut s.vec);
        apply(&mut self.vel_prev, perm, &mut s.vec);
        apply(&mut self.rho_prev, perm, &mut s.f);
        apply(&mut self.p_prev, perm, &mut s.f);
        apply(&mut self.normal, perm, &mut s.vec);
        apply(&mut self.rho, perm, &mut s.f);
        apply(&mut self.p, perm, &mut s.f);
        apply(&mut self.mass, perm, &mut s.f);
        apply(&mut self.rho_s, perm, &mut s.f);
        apply(&mut self.p_s, perm, &mut s.f);
        apply(&mut self.completeness, perm, &mut s.f);
        apply(&mut self.kind, perm, &mut s.kind);
        apply(&mut self.flag, perm, &mut s.i);
        apply(&mut self.dry, perm, &mut s.b);
        apply(&mut self.psi, perm, &mut s.b);
        apply(&mut self.id, perm, &mut s.u);
    }

    /// Keep the particles with `keep[i]`, in order (no allocation: every field is
    /// compacted in place).
    pub fn retain(&mut self, keep: &[bool]) {
        fn compact<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut n = 0;
            for i in 0..v.len() {
                if keep[i] {
                    v[n] = v[i];
                    n += 1;
                }
            }
            v.truncate(n);
        }
        compact(&mut self.pos, keep);
        compact(&mut self.vel, keep);
        compact(&mut self.rho, keep);
        compact(&mut self.p, keep);
        compact(&mut self.mass, keep);
        compact(&mut self.kind, keep);
        compact(&mut self.flag, keep);
        compact(&mut self.rho_s, keep);
        compact(&mut self.p_s, keep);
        compact(&mut self.vel_s, keep);
        compact(&mut self.vel_prev, keep);
        compact(&mut self.rho_prev, keep);
        compact(&mut self.p_prev, keep);
        compact(&mut self.normal, keep);
        compact(&mut self.completeness, keep);
        compact(&mut self.dry, keep);
        compact(&mut self.psi, keep);
        compact(&mut self.id, keep);
    }

    /// Heap bytes held by the fields (their capacities).
    pub fn memory_bytes(&self) -> usize {
        bytes_of(&self.pos) + bytes_of(&self.vel) + bytes_of(&self.rho) + bytes_of(&self.p) + bytes_of(&self.mass) + bytes_of(&self.kind) + bytes_of(&self.flag)
            + bytes_of(&self.rho_s) + bytes_of(&self.p_s) + bytes_of(&self.vel_s) + bytes_of(&self.vel_prev) + bytes_of(&self.rho_prev) + bytes_of(&self.p_prev) + bytes_of(&self.normal) + bytes_of(&self.completeness)
            + bytes_of(&self.dry) + bytes_of(&self.psi) + bytes_of(&self.id)
    }

    /// Number of particles of each kind.
    pub fn count(&self, kind: Kind) -> usize {
        self.kind.iter().filter(|k| **k == kind).count()
    }
}
