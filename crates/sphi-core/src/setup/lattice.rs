//! Regular particle lattices for verification runs (operator tests, the stability study):
//! a case of a quiet fluid whose keys a test changes, and a lattice of particles with the
//! model that case describes (the same parts the case-file set-up builds).

use crate::case::Case;
use crate::filters::filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter, FilterError};
use crate::filters::kernel::KernelSpec;
use crate::filters::kernel_table::KernelTable;
use crate::neighbours::{Backend, Periodicity};
use crate::particles::{Kind, Particles, Vector};
use crate::time::GuardRules;
use crate::world::World;

/// h = ξ Δx with ξ = √(N_n/4π) (3.88); see docs/THEORY.md for Δr.
pub fn smoothing_length(neighbours: f64, dx: f64) -> f64 {
    (neighbours / (4.0 * std::f64::consts::PI)).sqrt() * dx
}

/// h for N_n neighbours within 2h in `dim` dimensions: (3.88) in 2D (N_n = π (2ξ)²); in
/// 3D N_n = (4/3) π (2ξ)³, ξ = ½ (3 N_n / 4π)^{1/3} (docs/THEORY.md, "Three dimensions").
pub fn smoothing_length_in(dim: usize, neighbours: f64, dx: f64) -> f64 {
    match dim {
        3 => 0.5 * (3.0 * neighbours / (4.0 * std::f64::consts::PI)).cbrt() * dx,
        _ => smoothing_length(neighbours, dx),
    }
}

/// The case of a fluid at rest: ρ0 = 1000, sound speed `c`, linear EOS, no viscosity, no
/// diffusion, no gravity, no walls; Δt = 0.1 Δx/c fixed. A test changes its keys, then
/// builds a lattice with [`periodic_box`] (the case's domain and fluid blocks are not used).
pub fn quiet_case(dx: f64, c: f64) -> Case {
    let text = format!(
        r#"
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
[particles]
spacing = {dx:e}
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.0]
[physics]
rho0 = 1000.0
c = {c:e}
nu = 0.0
gamma = 0.0
gravity = [0.0, 0.0]
[pressure]
model = "linear"
diffusion = false
[boundary]
force = "none"
pressure = "none"
[time]
end = 1.0e3
dt = {dt:e}
"#,
        dt = 0.1 * dx / c
    );
    Case::from_toml_str(&text, &[]).expect("the quiet case is valid")
}

/// The kernel table for a kernel and deconvolution order.
pub fn table(spec: &KernelSpec, dim: usize, n: usize) -> Result<KernelTable, FilterError> {
    let w = ConvolutionFilter::from_spec(spec, dim)?;
    let phi = DeconvolutionFilter::new(w, n, Deconvolution::Exact)?;
    Ok(KernelTable::new(&phi))
}

/// A 2D `nx × ny` square lattice of spacing `dx` filling [0, nx dx) × [0, ny dx), fluid at
/// rest with density ρ0, periodic in the axes asked for, with the model `case` describes
/// at smoothing length h and kernel `table`, and no guards.
pub fn periodic_box(nx: usize, ny: usize, dx: f64, case: &Case, h: f64, table: KernelTable, periodic: [bool; 2]) -> World<2> {
    periodic_lattice([nx, ny], dx, case, h, table, periodic)
}

/// [`periodic_box`] in D dimensions: `n[a]` particles along axis a, x fastest.
pub fn periodic_lattice<const D: usize>(n: [usize; D], dx: f64, case: &Case, h: f64, table: KernelTable, periodic: [bool; D]) -> World<D> {
    let mut model = crate::setup::model::<D>(case, h, &table, Vec::new());
    model.guards = GuardRules::none();
    let rho0 = model.scheme.rho0;
    let mut p = Particles::<D>::default();
    let mass = crate::setup::cell_mass::<D>(rho0, dx);
    let total: usize = n.iter().product();
    for k in 0..total {
        let mut rest = k;
        let x = Vector::<D>::from_fn(|a, _| {
            let i = rest % n[a];
            rest /= n[a];
            (i as f64 + 0.5) * dx
        });
        p.push(x, Vector::<D>::zeros(), rho0, 0.0, mass, Kind::Fluid, 0);
    }
    let per = Periodicity { lo: Vector::<D>::zeros(), period: std::array::from_fn(|a| if periodic[a] { Some(n[a] as f64 * dx) } else { None }) };
    World::new(p, model, table, per, Backend::CellList.build())
}

/// The particles of a square box [0, `side`)² farther than `margin` from its edges (the
/// operator tests' interior, where the supports are full).
pub fn inside<const D: usize>(w: &World<D>, side: f64, margin: f64) -> Vec<usize> {
    let pos = &w.state.particles.pos;
    (0..pos.len()).filter(|&i| (0..D).all(|a| pos[i][a] > margin && pos[i][a] < side - margin)).collect()
}

/// Deterministic pseudo-random numbers in [−1, 1) (SplitMix64), for perturbations.
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next number in [−1, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}
