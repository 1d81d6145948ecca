//! Lattice consistency of the discrete gradient: B = Σ_j dΩ_j ∇φ_ij ⊗ (r_j − r_i) should be 1.
use sphi_core::lattice::{smoothing_length, table};
use sphi_core::KernelSpec;
fn main() {
    for spec in [KernelSpec::Rational { p: 3 }, KernelSpec::Rational { p: 4 }, KernelSpec::Rational { p: 5 }, KernelSpec::Rational { p: 9 }, KernelSpec::WendlandC4, KernelSpec::WendlandC6, KernelSpec::WendlandC2, KernelSpec::CubicSpline, KernelSpec::QuinticSpline, KernelSpec::Polynomial] {
        for nn in [19.0, 30.0, 40.0, 91.0] {
            let mut line = format!("{spec:?} N_n {nn}:");
            for n in 0..=2usize {
                let Ok(t) = table(&spec, 2, n) else { continue };
                let h = smoothing_length(nn, 1.0);
                let reach = (t.support() * h).ceil() as i32 + 1;
                let mut b = 0.0;
                for i in -reach..=reach { for j in -reach..=reach {
                    let (x, y) = (i as f64, j as f64);
                    let r = (x*x+y*y).sqrt(); if r == 0.0 { continue; }
                    let kv = t.eval(r / h);
                    // ∇_i φ(r_i - r_j) with r_i = 0, r_j = (x,y): direction (−x,−y)/r
                    let gx = kv.dphi / h.powi(3) * (-x / r);
                    b += gx * x; // (r_j − r_i)_x
                }}
                line += &format!("  n={n}: B-1 = {:+.2e}", b - 1.0);
            }
            println!("{line}");
        }
    }
}
