//! Lattice consistency of the discrete gradient: B = Σ_j dΩ_j ∇φ_ij ⊗ (r_j − r_i) should be 1.
//! `cargo run --release --example consistency [3]`: on the square (2D) or cubic (3D) lattice.
use sphi_core::setup::lattice::{smoothing_length_in, table};
use sphi_core::KernelSpec;
fn main() {
    let dim: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(2);
    let nns: &[f64] = if dim == 3 { &[30.0, 50.0, 91.0, 150.0, 250.0] } else { &[19.0, 30.0, 40.0, 91.0] };
    for spec in [KernelSpec::Rational { p: 3 }, KernelSpec::Rational { p: 4 }, KernelSpec::Rational { p: 5 }, KernelSpec::Rational { p: 9 }, KernelSpec::WendlandC4, KernelSpec::WendlandC6, KernelSpec::WendlandC2, KernelSpec::CubicSpline, KernelSpec::QuinticSpline, KernelSpec::Polynomial] {
        for &nn in nns {
            let mut line = format!("{spec:?} N_n {nn}:");
            for n in 0..=2usize {
                let Ok(t) = table(&spec, dim, n) else { continue };
                let h = smoothing_length_in(dim, nn, 1.0);
                let (_, b) = if dim == 3 { t.lattice_beta_in::<3>(h) } else { t.lattice_beta(h) };
                line += &format!("  n={n}: B-1 = {:+.2e}", b - 1.0);
            }
            println!("{line}");
        }
    }
}
