//! Property tests of the filter library: operator identities over random kernels,
//! parameters and dimensions (issue: foundation, item 6).

use proptest::prelude::*;
use sphi_core::filters::filter::{
    deconvolution_coefficient_det, invert_series, laplacian_moment_factor, theta, ConvolutionFilter, Deconvolution,
    DeconvolutionFilter, OperatorSeries,
};
use sphi_core::filters::kernel::max_order;
use sphi_core::filters::spectrum;
use sphi_core::KernelSpec;

fn any_kernel() -> impl Strategy<Value = KernelSpec> {
    prop_oneof![
        (2.0f64..5.0).prop_map(|cutoff| KernelSpec::Gaussian { cutoff }),
        (1u32..=16).prop_map(|p| KernelSpec::Rational { p }),
        Just(KernelSpec::Polynomial),
        Just(KernelSpec::WendlandC2),
        Just(KernelSpec::WendlandC4),
        Just(KernelSpec::WendlandC6),
        Just(KernelSpec::CubicSpline),
        Just(KernelSpec::QuinticSpline),
    ]
}

fn dims() -> impl Strategy<Value = usize> {
    prop_oneof![Just(2usize), Just(3usize)]
}

/// Composite Simpson on [0, R] with many points: an integrator independent of the library's
/// Gauss–Legendre rule.
fn simpson(r: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let n = n + n % 2;
    let h = r / n as f64;
    let mut s = f(0.0) + f(r);
    for i in 1..n {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

fn sphere(dim: usize) -> f64 {
    if dim == 2 {
        2.0 * std::f64::consts::PI
    } else {
        4.0 * std::f64::consts::PI
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    /// ∫ w d^νr = 1, by an independent radial Simpson rule.
    #[test]
    fn normalised(spec in any_kernel(), dim in dims()) {
        let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
        let e = dim as i32 - 1;
        // the left limit at q = R (the truncated Gaussian jumps there)
        let r = w.support();
        let total = sphere(dim) * simpson(r, 6000, |q| q.powi(e) * w.w(q.min(r * (1.0 - 1e-12))));
        prop_assert!((total - 1.0).abs() < 1e-6, "{spec:?} dim {dim}: {total}");
    }

    /// The exact radial derivative w' agrees with a Richardson-extrapolated central
    /// difference of w (a test oracle only: the library differentiates exactly), and w peaks
    /// at the origin. (w is a function of |q| by construction, so its evenness is not a
    /// property to test; the oddness of the pair gradient that momentum conservation rests on
    /// is tested where it matters, in periodic.rs's momentum_is_conserved_in_a_periodic_box.)
    #[test]
    fn exact_derivative_matches_differences(spec in any_kernel(), dim in dims(), frac in 0.02f64..0.98) {
        let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
        let q = frac * w.support();
        let d = w.dw_dq(q);
        let h = 1e-3;
        let fd = |h: f64| (w.w(q + h) - w.w(q - h)) / (2.0 * h);
        let rich = (4.0 * fd(h / 2.0) - fd(h)) / 3.0;
        let scale = w.w(0.0).abs() + 1.0;
        prop_assert!((d - rich).abs() < 1e-6 * scale, "{spec:?}: w' {d} vs fd {rich}");
        // the sign of w' at small q is ≤ 0: w peaks at the origin
        prop_assert!(w.dw_dq(0.01 * w.support()) <= 1e-12);
    }

    /// (3.81): moments of the pointwise φ_n equal the exact L_k = M_k/Θ_k for k ≤ n; checked
    /// by quadrature of φ_n, independently of the by-parts moment identity.
    #[test]
    fn phi_moments_match_exact(spec in any_kernel(), dim in dims(), n_raw in 0usize..5) {
        let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
        let n = n_raw.min(max_order(w.kernel()));
        let series = OperatorSeries::new(&w, n).unwrap();
        let phi = DeconvolutionFilter::new(w, n, Deconvolution::Exact).unwrap();
        // the truncated Gaussian's allowed orders are chosen for edge terms ≲ 1e-6
        let tol = if matches!(spec, KernelSpec::Gaussian { .. }) { 1e-6 } else { 1e-8 };
        for k in 0..=n {
            let quad = phi.moment_quadrature(k);
            let exact = series.l_exact[k];
            prop_assert!((quad - exact).abs() < tol * exact.abs().max(1e-3), "{spec:?} dim {dim} n {n} k {k}: {quad} vs {exact}");
        }
    }

    /// C(s)·D(s) = 1 to the truncation order, and the determinant form (3.59) agrees with
    /// the series inversion.
    #[test]
    fn c_times_d_is_one(spec in any_kernel(), dim in dims()) {
        let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
        let s = OperatorSeries::new(&w, 8).unwrap();
        for k in 0..=8usize {
            let mut prod = 0.0;
            let mut scale = 0.0;
            for j in 0..=k {
                let b = binom(2 * k, 2 * j);
                prod += b * s.c[j] * s.m[k - j];
                scale += (b * s.c[j] * s.m[k - j]).abs();
            }
            let expect = if k == 0 { 1.0 } else { 0.0 };
            prop_assert!((prod - expect).abs() < 1e-12 * scale.max(1.0), "k {k}: {prod}");
            let det = deconvolution_coefficient_det(&s.c, k);
            prop_assert!((det - s.m[k]).abs() < 1e-9 * s.m[k].abs().max(1e-12), "k {k}: det {det} vs {}", s.m[k]);
        }
    }

    /// Random series: determinant and recursion agree (beyond kernel moments).
    #[test]
    fn determinant_equals_recursion(a in prop::collection::vec(-1.0f64..1.0, 7)) {
        let mut a = a;
        a[0] = 1.0;
        let m = invert_series(&a);
        for k in 0..7usize {
            let d = deconvolution_coefficient_det(&a, k);
            prop_assert!((d - m[k]).abs() < 1e-8 * m[k].abs().max(1.0));
        }
    }

    /// φ̂_n ŵ → 1 at low k* as n grows: |1 − φ̂_n ŵ| at k* = 0.6 shrinks with n.
    #[test]
    fn identity_spectrum_converges(spec in any_kernel(), dim in dims()) {
        let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
        let nmax = max_order(w.kernel()).min(4);
        prop_assume!(nmax >= 1);
        let mut last = f64::INFINITY;
        for n in 0..=nmax {
            let phi = DeconvolutionFilter::new(w.clone(), n, Deconvolution::Exact).unwrap();
            let err = (1.0 - spectrum::identity_spectrum(&phi, 0.6)).abs();
            prop_assert!(err < last, "{spec:?} n {n}: {err} !< {last}");
            last = err;
        }
        prop_assert!(last < 0.02);
    }

    /// Σ_j w_h(r_i − r_j) Δx^ν ≈ 1 on square/cubic lattices (any offset) once the kernel
    /// is wide enough for the spacing. The condition is on the kernel's standard deviation
    /// σ_q (per axis, in units of h), not on h/Δx alone: the rational kernel with p = 9 has
    /// σ_q = 0.33 and errs by 50% at h = Δx (docs/THEORY.md). Here h σ_q ≥ 0.6 Δx.
    #[test]
    fn lattice_sums(spec in any_kernel(), dim in dims(), extra in 0.0f64..1.5, ox in 0.0f64..1.0, oy in 0.0f64..1.0, oz in 0.0f64..1.0) {
        let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
        let sigma = (sphere(dim) * w.moment(1) / dim as f64).sqrt();
        let ratio = (0.6 / sigma).max(1.0) + extra;
        let sum = lattice_sum(&w, ratio, [ox, oy, oz]);
        prop_assert!((sum - 1.0).abs() < 0.03, "{spec:?} dim {dim} h/dx {ratio} σ_q {sigma}: {sum}");
    }
}

/// Σ_j w_h(x0 − x_j) Δx^ν on the unit lattice with h = ratio.
fn lattice_sum(w: &ConvolutionFilter, ratio: f64, off: [f64; 3]) -> f64 {
    let dim = w.dim();
    let h = ratio;
    let reach = (w.support() * h).ceil() as i32 + 1;
    let zr = if dim == 3 { reach } else { 0 };
    let mut sum = 0.0;
    for i in -reach..=reach {
        for j in -reach..=reach {
            for k in -zr..=zr {
                let p = [i as f64 - off[0], j as f64 - off[1], if dim == 3 { k as f64 - off[2] } else { 0.0 }];
                sum += w.w_h((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt(), h);
            }
        }
    }
    sum
}

/// Poisson summation, an exact identity for the lattice sums:
/// Σ_j w_h(x0 − j Δx) Δx^ν = Σ_{n ∈ Z^ν} ŵ(2π|n| h/Δx) cos(2π n·x0/Δx).
#[test]
fn lattice_sums_obey_poisson_summation() {
    for spec in [KernelSpec::Rational { p: 9 }, KernelSpec::Rational { p: 5 }, KernelSpec::WendlandC6, KernelSpec::Polynomial] {
        for dim in [2usize, 3] {
            let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
            for (ratio, off) in [(1.0, [0.0, 0.0, 0.0]), (1.3, [0.25, 0.5, 0.1]), (1.74, [0.4, 0.3, 0.2])] {
                let direct = lattice_sum(&w, ratio, off);
                let nmax = if dim == 2 { 8 } else { 5 };
                let zr = if dim == 3 { nmax } else { 0 };
                let mut cache = std::collections::HashMap::new();
                let mut dual = 0.0;
                for a in -nmax..=nmax {
                    for b in -nmax..=nmax {
                        for c in -zr..=zr {
                            let n2 = a * a + b * b + c * c;
                            let wh = *cache.entry(n2).or_insert_with(|| {
                                spectrum::fourier(&w, 2.0 * std::f64::consts::PI * (n2 as f64).sqrt() * ratio)
                            });
                            let phase = 2.0 * std::f64::consts::PI * (a as f64 * off[0] + b as f64 * off[1] + c as f64 * off[2]);
                            dual += wh * phase.cos();
                        }
                    }
                }
                assert!((direct - dual).abs() < 2e-6, "{spec:?} dim {dim} h/dx {ratio}: direct {direct} vs Poisson {dual}");
            }
        }
    }
}

fn binom(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |a, i| a * (n - i) as f64 / (i + 1) as f64)
}

fn factorial(n: usize) -> f64 {
    (1..=n).fold(1.0, |a, i| a * i as f64)
}

/// Gaussian closed forms (3.66)–(3.68) in 2D and their ν-dimensional generalisation:
/// Θ_k J_k = (2k)!/(4^k k!), M_k = (−1)^k (2k)!/(4^k k!), J_k = Γ(k+1)/(2π) in 2D.
#[test]
fn gaussian_closed_forms() {
    for dim in [2usize, 3] {
        let w = ConvolutionFilter::from_spec(&KernelSpec::Gaussian { cutoff: 9.0 }, dim).unwrap();
        let s = OperatorSeries::new(&w, 8).unwrap();
        for k in 0..=8usize {
            let c = factorial(2 * k) / (4f64.powi(k as i32) * factorial(k));
            assert!((s.c[k] - c).abs() < 1e-11 * c, "dim {dim} ΘJ_{k} {} vs {c}", s.c[k]);
            let m = if k % 2 == 0 { c } else { -c };
            assert!((s.m[k] - m).abs() < 1e-10 * c, "dim {dim} M_{k} {} vs {m}", s.m[k]);
            if dim == 2 {
                let j = factorial(k) / (2.0 * std::f64::consts::PI);
                assert!((s.j[k] - j).abs() < 1e-11 * j);
            }
        }
        // (3.67)/(3.68) as Fourier multipliers: ŵ = e^{−k²/4}, and with D² = e^{−s/2} the
        // Gaussian series (B.10) and the exact series coincide.
        for k in [0.0, 0.5, 1.0, 2.0, 4.0] {
            let wh = spectrum::fourier(&w, k);
            assert!((wh - (-k * k / 4.0f64).exp()).abs() < 1e-12, "dim {dim} ŵ({k}) = {wh}");
        }
        let ex = DeconvolutionFilter::new(w.clone(), 5, Deconvolution::Exact).unwrap();
        let gs = DeconvolutionFilter::new(w.clone(), 5, Deconvolution::GaussianSeries).unwrap();
        for (a, b) in ex.coefficients().iter().zip(gs.coefficients()) {
            assert!((a - b).abs() < 1e-10 * a.abs());
        }
    }
}

/// ∇^{2k} e^{−q²} = (−4)^k k! L_k^{(ν/2−1)}(q²) e^{−q²} (generalised Laguerre polynomials):
/// an analytic check of the Taylor-mode Laplacians, value and gradient.
#[test]
fn gaussian_iterated_laplacian_is_laguerre() {
    fn laguerre(k: usize, a: f64, x: f64) -> (f64, f64) {
        // value and derivative by the three-term recurrence; L_k' = −L_{k−1}^{(a+1)}
        let val = |k: usize, a: f64| {
            let (mut l0, mut l1) = (1.0, 1.0 + a - x);
            if k == 0 {
                return 1.0;
            }
            for n in 1..k {
                let n = n as f64;
                let l2 = ((2.0 * n + 1.0 + a - x) * l1 - (n + a) * l0) / (n + 1.0);
                l0 = l1;
                l1 = l2;
            }
            l1
        };
        let d = if k == 0 { 0.0 } else { -val(k - 1, a + 1.0) };
        (val(k, a), d)
    }
    for dim in [2usize, 3] {
        let w = ConvolutionFilter::from_spec(&KernelSpec::Gaussian { cutoff: 7.0 }, dim).unwrap();
        let a = dim as f64 / 2.0 - 1.0;
        for k in 0..=6usize {
            for q in [0.0, 0.3, 1.0, 1.7, 2.5] {
                let s = q * q;
                let (l, dl) = laguerre(k, a, s);
                let c = (-4f64).powi(k as i32) * factorial(k) * w.alpha();
                let expect = c * l * (-s).exp();
                // d/dq = 2q d/ds of L(s) e^{−s}
                let dexpect = c * 2.0 * q * (dl - l) * (-s).exp();
                let (v, d) = w.laplacian_pow(q, k);
                let scale = c.abs();
                assert!((v - expect).abs() < 1e-11 * scale, "dim {dim} k {k} q {q}: {v} vs {expect}");
                assert!((d - dexpect).abs() < 1e-10 * scale, "dim {dim} k {k} q {q}: d {d} vs {dexpect}");
            }
        }
    }
}

/// The Wendland functions are positive definite (their ŵ > 0); the rational kernel's ŵ
/// is not, for odd p as well as even (docs/THEORY.md, app. B).
#[test]
fn fourier_positivity() {
    for spec in [KernelSpec::WendlandC2, KernelSpec::WendlandC4] {
        let w = ConvolutionFilter::from_spec(&spec, 2).unwrap();
        assert!(spectrum::positivity(&w, 30.0, 0.05).positive_definite, "{spec:?}");
    }
    for p in [3u32, 4, 5] {
        let w = ConvolutionFilter::from_spec(&KernelSpec::Rational { p }, 2).unwrap();
        let r = spectrum::positivity(&w, 20.0, 0.05);
        assert!(!r.positive_definite && r.min_value < -1e-8, "p {p}: {r:?}");
    }
}

/// Cartesian-grid check of the ν-dimensional normalisation (independent of the radial
/// reduction and of S_ν).
#[test]
fn cartesian_normalisation() {
    for spec in [KernelSpec::Rational { p: 9 }, KernelSpec::WendlandC2, KernelSpec::QuinticSpline] {
        for dim in [2usize, 3] {
            let w = ConvolutionFilter::from_spec(&spec, dim).unwrap();
            let n = if dim == 2 { 400 } else { 90 };
            let r = w.support();
            let h = 2.0 * r / n as f64;
            let mut sum = 0.0;
            let nz = if dim == 3 { n } else { 1 };
            for i in 0..n {
                for j in 0..n {
                    for k in 0..nz {
                        let x = -r + (i as f64 + 0.5) * h;
                        let y = -r + (j as f64 + 0.5) * h;
                        let z = if dim == 3 { -r + (k as f64 + 0.5) * h } else { 0.0 };
                        sum += w.w((x * x + y * y + z * z).sqrt());
                    }
                }
            }
            sum *= h.powi(dim as i32);
            assert!((sum - 1.0).abs() < 2e-3, "{spec:?} dim {dim}: {sum}");
        }
    }
}

/// The by-parts moment identity against quadrature of ∇^{2m} w directly.
#[test]
fn laplacian_moments_by_parts() {
    let w = ConvolutionFilter::from_spec(&KernelSpec::Rational { p: 11 }, 3).unwrap();
    for m in 0..=4usize {
        for k in 0..=6usize {
            let quad = w.radial_moment(k, |q| w.laplacian_pow(q, m).0);
            let expect = if m > k { 0.0 } else { laplacian_moment_factor(k, m, 3) * w.moment(k - m) };
            assert!((quad - expect).abs() < 1e-9 * expect.abs().max(1.0), "m {m} k {k}: {quad} vs {expect}");
        }
    }
    assert!((theta(2, 3) - 4.0 * std::f64::consts::PI / 5.0).abs() < 1e-14); // ∫ (n·∇)^4 = 3·4π/15 ∇^4
}

/// The truncated Gaussian's allowed orders: at the largest allowed n the pointwise φ_n
/// reproduces L_0..L_n to 1e-5 (the criterion is conservative); at the default cut R = 3
/// φ_1 already misses them by more than 1e-3 (the cut's delta layers).
#[test]
fn truncated_gaussian_order_limit_is_where_moments_fail() {
    let worst = |w: &ConvolutionFilter, n: usize| {
        let s = OperatorSeries::new(w, n).unwrap();
        let phi = DeconvolutionFilter::new_unchecked(w.clone(), n, Deconvolution::Exact);
        (0..=n).map(|k| ((phi.moment_quadrature(k) - s.l_exact[k]) / s.l_exact[k]).abs()).fold(0.0, f64::max)
    };
    for cutoff in [3.0, 5.0, 6.0, 7.0] {
        let w = ConvolutionFilter::from_spec(&KernelSpec::Gaussian { cutoff }, 2).unwrap();
        let n = max_order(w.kernel());
        assert!(worst(&w, n) < 1e-5, "R {cutoff} n {n}: {}", worst(&w, n));
    }
    let w = ConvolutionFilter::from_spec(&KernelSpec::Gaussian { cutoff: 3.0 }, 2).unwrap();
    assert!(worst(&w, 1) > 1e-3, "R 3 n 1: {}", worst(&w, 1));
}
