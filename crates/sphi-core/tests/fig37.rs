//! Figure 3.7 of the thesis: moments of the deconvolution filter of the rational kernel.
//! The caption says p = 5; the numbers are those of p = 9 in 2D (docs/THEORY.md, "Figure 3.7").

use sphi_core::filters::table::MomentTable;
use sphi_core::{Deconvolution, KernelSpec};

/// The "Exact φ_h" column as printed.
const PRINTED_EXACT: [f64; 5] = [0.15915494, -0.0347461, 0.0154226, -0.0103981, 0.00942152];
/// The φ_{h,1..4} columns as printed (row k, column n−1).
const PRINTED_APPROX: [[f64; 4]; 5] = [
    [0.15915494, 0.15915494, 0.15915494, 0.15915494],
    [-0.0347461, -0.0347461, -0.0347469, -0.0347455],
    [-0.0457652, 0.015423, 0.0154208, 0.015424],
    [-0.0492201, 0.0578682, -0.0104030, -0.010395],
    [-0.0580177, 0.440901, -0.13588, 0.00943111],
];

fn table(p: u32) -> MomentTable {
    MomentTable::new(&KernelSpec::Rational { p }, 2, 4, Deconvolution::Exact).unwrap()
}

/// Half a unit in the last printed digit of `x` as printed with `decimals` decimals.
fn half_ulp(decimals: i32) -> f64 {
    0.5 * 10f64.powi(-decimals)
}

#[test]
fn exact_column_is_p9_to_1e6() {
    let t = table(9);
    // L_0, L_1, L_3 agree to 1e-6 relative.
    for k in [0usize, 1, 3] {
        let rel = (t.l_exact[k] - PRINTED_EXACT[k]).abs() / PRINTED_EXACT[k].abs();
        assert!(rel < 1e-6, "L_{k}: {} vs printed {} (rel {rel:.2e})", t.l_exact[k], PRINTED_EXACT[k]);
    }
    // L_2 is printed with 6 significant digits (0.0154226): it agrees to that rounding
    // (half a unit in the last place is 3.2e-6 relative, so 1e-6 cannot be asked of it).
    assert!((t.l_exact[2] - PRINTED_EXACT[2]).abs() <= half_ulp(7));
    // L_4 printed 0.00942152 is 2.5e-5 from exact arithmetic (0.009421281); the thesis's
    // own φ_4 column gives 0.00943111, so its L_4 carries a numerical error of that size.
    // The bound 3e-5 is that gap with a 20% margin: it records how far the printed figure is
    // from exact arithmetic, not how exact ours is — that is checked against a quadrature
    // of φ_n to 1e-8 for every kernel and order in properties.rs (phi_moments_match_exact).
    let rel4 = (t.l_exact[4] - PRINTED_EXACT[4]).abs() / PRINTED_EXACT[4];
    assert!(rel4 < 3e-5, "L_4 rel {rel4:.2e}");
}

#[test]
fn caption_p5_does_not_reproduce_the_table() {
    // p = 5 (the caption) misses L_1 by 74%; p = 8 and p = 10 miss it by > 9%.
    for p in [5u32, 7, 8, 10, 11] {
        let t = table(p);
        let rel = (t.l_exact[1] - PRINTED_EXACT[1]).abs() / PRINTED_EXACT[1].abs();
        assert!(rel > 0.09, "p = {p} unexpectedly matches L_1 (rel {rel:.2e})");
    }
}

#[test]
fn approximate_columns() {
    let t = table(9);
    for n in 1..=4usize {
        for k in 0..=4usize {
            let mine = t.l_approx[n - 1][k];
            if k <= n {
                // (3.81): exact arithmetic reproduces L_k for k ≤ n to round-off
                assert!((mine - t.l_exact[k]).abs() < 1e-13, "φ_{n} L_{k}");
            }
        }
    }
    // The printed approximate entries agree with exact arithmetic to 1e-3 relative, except
    // the two starred φ_2 entries (L_3, L_4), which match no p (docs/THEORY.md).
    for n in 1..=4usize {
        for k in 0..=4usize {
            if n == 2 && k >= 3 {
                continue;
            }
            let printed = PRINTED_APPROX[k][n - 1];
            let rel = (t.l_approx[n - 1][k] - printed).abs() / printed.abs();
            assert!(rel < 1.1e-3, "φ_{n} L_{k}: {} vs printed {printed} (rel {rel:.1e})", t.l_approx[n - 1][k]);
        }
    }
    let r3 = t.l_approx[1][3] / PRINTED_APPROX[3][1];
    assert!((r3 - 1.0).abs() > 0.2, "φ_2 L_3 ratio {r3}");
}
