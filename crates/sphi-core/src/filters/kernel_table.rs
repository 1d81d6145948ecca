//! Tabulated w, w', φ_n, φ_n' for the particle loops.
//!
//! The exact evaluation (jets, Laurent polynomials) costs far more than a table lookup; the
//! particle sums use a uniform table in q with linear interpolation, Δq = 1/4096 (8192
//! intervals over a support of 2). The interpolation error is ≤ Δq²/8 max|f''|; the test below
//! measures it against the exact functions (below 2e-7 of the peak for every kernel tested;
//! the largest, 1.6e-7, is φ_2 of the rational p = 9 kernel).

use crate::filters::filter::{ConvolutionFilter, DeconvolutionFilter};

/// Table resolution: Δq = 1/4096, so integer knots (B-splines) fall on nodes.
const PER_UNIT_Q: f64 = 4096.0;

/// Values of w, φ and their radial derivatives, in units of h (multiply by h^{−ν}, h^{−ν−1}).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KernelValues {
    /// w(q), normalised kernel.
    pub w: f64,
    /// dw/dq.
    pub dw: f64,
    /// φ_n(q), deconvolution filter (3.78).
    pub phi: f64,
    /// dφ_n/dq.
    pub dphi: f64,
}

/// q at which a pair of particles on one point (r = 0; a pair can collapse, e.g. in the
/// notch of a wall force) is evaluated: ∇w_ij = r_ij (dw/dr)/r is 0 there and (dw/dr)/r
/// takes its limit w''(0) (the first table interval's slope) instead of 0/0 = NaN.
pub const Q_COINCIDENT: f64 = 1e-12;

/// The distance at which to evaluate a pair r apart: r itself, or for r = 0 the
/// [`Q_COINCIDENT`] one.
#[inline(always)]
pub fn pair_distance(r: f64, h: f64) -> f64 {
    if r > 0.0 {
        r
    } else {
        Q_COINCIDENT * h
    }
}

/// Per interval, the one-sided values at its two ends, so that a jump of a derivative at a
/// node (the knots of the B-splines, the cone of ∇²w at q = 0) is not smeared across the
/// neighbouring interval.
#[derive(Clone, Debug)]
pub struct KernelTable {
    support: f64,
    inv_dq: f64,
    table: Vec<[KernelValues; 2]>,
    /// φ_n ≡ w and φ_n' ≡ w' at every node (order 0): [`Self::eval_w`] gives every value
    same: bool,
}

impl KernelTable {
    /// Tabulate w, w', φ_n, φ_n' of `phi` and its convolution filter on [0, support).
    pub fn new(phi: &DeconvolutionFilter) -> Self {
        let w: &ConvolutionFilter = phi.convolution();
        let support = w.support();
        let intervals = (support * PER_UNIT_Q).ceil() as usize;
        let dq = 1.0 / PER_UNIT_Q;
        let at = |q: f64| {
            if q >= support {
                return KernelValues::default();
            }
            let (pv, pd) = phi.phi_and_derivative(q);
            KernelValues { w: w.w(q), dw: w.dw_dq(q), phi: pv, dphi: pd }
        };
        let eps = 1e-12 * dq;
        let table = (0..intervals)
            .map(|i| [at(i as f64 * dq), at(((i + 1) as f64 * dq - eps).max(0.0))])
            .collect();
        let mut t = KernelTable { support, inv_dq: PER_UNIT_Q, table, same: false };
        t.same = t.phi_is_w();
        t
    }

    /// Whether every tabulated φ_n, φ_n' equals w, w' (bit for bit: order 0).
    fn phi_is_w(&self) -> bool {
        self.table.iter().flatten().all(|v| v.phi.to_bits() == v.w.to_bits() && v.dphi.to_bits() == v.dw.to_bits())
    }

    /// φ_n ≡ w: the de-filtering is the identity (order 0), and the pair kernel needs w
    /// and w' only.
    pub fn phi_is_w_everywhere(&self) -> bool {
        self.same
    }

    /// The lattice moments β = Σ_j dΩ_j ∂_x f(r_i − r_j) (x_j − x_i) of ∇w and ∇φ_n on the
    /// 2D square lattice of spacing Δx = h/`h_over_dx` (1 in the continuum): a discrete
    /// gradient of a linear field on that lattice is β times the exact one.
    pub fn lattice_beta(&self, h_over_dx: f64) -> (f64, f64) {
        let h = h_over_dx; // in units of Δx
        let reach = (self.support * h).ceil() as i32 + 1;
        let (mut bw, mut bphi) = (0.0, 0.0);
        for i in -reach..=reach {
            for j in -reach..=reach {
                let (x, y) = (i as f64, j as f64);
                let r = x.hypot(y);
                if r == 0.0 {
                    continue;
                }
                let kv = self.eval(r / h);
                // ∇_i f(r_i − r_j) at r_i = 0, r_j = (x, y): f'(r) (−x/r), times (x_j − x_i) = x
                bw += kv.dw / h.powi(3) * (-x / r) * x;
                bphi += kv.dphi / h.powi(3) * (-x / r) * x;
            }
        }
        (bw, bphi)
    }

    /// [`KernelTable::lattice_beta`] on the D-dimensional cubic lattice (the 2D sum itself
    /// for D = 2, so that 2D runs keep their bits).
    pub fn lattice_beta_in<const D: usize>(&self, h_over_dx: f64) -> (f64, f64) {
        if D == 2 {
            return self.lattice_beta(h_over_dx);
        }
        let h = h_over_dx;
        let reach = (self.support * h).ceil() as i64 + 1;
        let side = (2 * reach + 1) as usize;
        let (mut bw, mut bphi) = (0.0, 0.0);
        for k in 0..side.pow(D as u32) {
            let (mut rest, mut r2, mut x0) = (k, 0.0, 0.0);
            for a in 0..D {
                let x = (rest % side) as f64 - reach as f64;
                rest /= side;
                r2 += x * x;
                if a == 0 {
                    x0 = x;
                }
            }
            if r2 == 0.0 {
                continue;
            }
            let r = r2.sqrt();
            let kv = self.eval(r / h);
            // as in 2D: ∂_x f(r_i − r_j) (x_j − x_i) summed, dΩ = Δx^D = 1, f' in h^{−D−1}
            bw += kv.dw / h.powi(D as i32 + 1) * (-x0 / r) * x0;
            bphi += kv.dphi / h.powi(D as i32 + 1) * (-x0 / r) * x0;
        }
        (bw, bphi)
    }

    /// The completeness Σ_j w(|r_j|/h) dΩ of a particle on the D-dimensional square lattice
    /// of spacing Δx = h/`h_over_dx` (self included, dΩ = Δx^D): 1 in the continuum, the
    /// lattice's aliasing error otherwise (1.0022 for Wendland C2 at N_n = 40 in 2D).
    pub fn lattice_completeness<const D: usize>(&self, h_over_dx: f64) -> f64 {
        let h = h_over_dx; // in units of Δx
        let reach = (self.support * h).ceil() as i64 + 1;
        let side = (2 * reach + 1) as usize;
        let mut sum = 0.0;
        for k in 0..side.pow(D as u32) {
            // the lattice point of index k, each coordinate in −reach..=reach
            let (mut rest, mut r2) = (k, 0.0);
            for _ in 0..D {
                let x = (rest % side) as f64 - reach as f64;
                rest /= side;
                r2 += x * x;
            }
            sum += self.eval(r2.sqrt() / h).w;
        }
        sum / h.powi(D as i32)
    }

    /// Divide the tabulated ∇w by `bw` and ∇φ_n by `bphi` (the lattice correction: the
    /// discrete gradients become exact for linear fields on the initial lattice).
    pub fn renormalise(&mut self, bw: f64, bphi: f64) {
        for pair in &mut self.table {
            for v in pair {
                v.dw /= bw;
                v.dphi /= bphi;
            }
        }
        self.same = self.phi_is_w();
    }

    /// ∫ g(q, w, w') d^Dq over the support in units of h (S_D ∫ q^{D−1} g dq, the midpoint
    /// rule on 10 points per table interval): the moments the scheme parts take their
    /// constants from.
    pub fn radial_integral<const D: usize>(&self, g: impl Fn(f64, &KernelValues) -> f64) -> f64 {
        let n = self.table.len() * 10;
        let dq = self.table.len() as f64 / self.inv_dq / n as f64;
        let sum: f64 = (0..n)
            .map(|k| {
                let q = (k as f64 + 0.5) * dq;
                q.powi(D as i32 - 1) * g(q, &self.eval(q))
            })
            .sum();
        crate::filters::filter::sphere_area(D) * sum * dq
    }

    /// Support radius in units of h.
    pub fn support(&self) -> f64 {
        self.support
    }

    /// The interval q falls in (its two ends' values) and q's fraction t of it; None beyond
    /// the table.
    #[inline(always)]
    fn interval(&self, q: f64) -> Option<(f64, &[KernelValues; 2])> {
        let x = q * self.inv_dq;
        // through i32, a cheaper saturating conversion than to usize: the same index for
        // −1 < x < 2³¹ and NaN (0); beyond, past the table (None) as before; q = r/h is never
        // negative
        let i = x as i32 as usize;
        if i >= self.table.len() {
            return None;
        }
        Some((x - i as f64, &self.table[i]))
    }

    /// w, w', φ_n, φ_n' at q by linear interpolation within its interval; zero beyond the table.
    #[inline(always)]
    pub fn eval(&self, q: f64) -> KernelValues {
        let Some((t, [a, b])) = self.interval(q) else {
            return KernelValues::default();
        };
        KernelValues {
            w: a.w + t * (b.w - a.w),
            dw: a.dw + t * (b.dw - a.dw),
            phi: a.phi + t * (b.phi - a.phi),
            dphi: a.dphi + t * (b.dphi - a.dphi),
        }
    }

    /// [`Self::eval`] of a table with φ_n ≡ w ([`Self::phi_is_w_everywhere`]): the same
    /// values, bit for bit, from two interpolations instead of four.
    #[inline(always)]
    pub fn eval_w(&self, q: f64) -> KernelValues {
        let Some((t, [a, b])) = self.interval(q) else {
            return KernelValues::default();
        };
        let (w, dw) = (a.w + t * (b.w - a.w), a.dw + t * (b.dw - a.dw));
        KernelValues { w, dw, phi: w, dphi: dw }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filters::filter::Deconvolution;
    use crate::KernelSpec;

    #[test]
    fn the_radial_integral_gives_the_kernels_moments() {
        // ∫ w = 1 (normalised), ∫ q² w = S_D J_1 of the filter (3.56), ∫ q w' = −D (by parts)
        for spec in [KernelSpec::QuinticSpline, KernelSpec::WendlandC2] {
            let w = ConvolutionFilter::from_spec(&spec, 2).unwrap();
            let m2 = crate::filters::filter::sphere_area(2) * w.moment(1);
            let t = KernelTable::new(&DeconvolutionFilter::new(w, 0, Deconvolution::Exact).unwrap());
            assert!((t.radial_integral::<2>(|_, v| v.w) - 1.0).abs() < 1e-6);
            assert!((t.radial_integral::<2>(|q, v| q * q * v.w) / m2 - 1.0).abs() < 1e-6);
            assert!((t.radial_integral::<2>(|q, v| q * v.dw) + 2.0).abs() < 1e-6);
        }
    }

    #[test]
    fn order_zero_tables_take_the_two_value_path_with_the_same_bits() {
        // (the rational kernel's φ_0 comes from its jets, not bit for bit its w: the table
        // then keeps the four-value path)
        for (spec, n) in [(KernelSpec::WendlandC2, 0usize), (KernelSpec::QuinticSpline, 0), (KernelSpec::CubicSpline, 0), (KernelSpec::WendlandC2, 1)] {
            let w = ConvolutionFilter::from_spec(&spec, 2).unwrap();
            let phi = DeconvolutionFilter::new(w.clone(), n, Deconvolution::Exact).unwrap();
            let mut t = KernelTable::new(&phi);
            assert_eq!(t.phi_is_w_everywhere(), n == 0, "{spec:?} n = {n}");
            if n > 0 {
                continue;
            }
            let (bw, bphi) = t.lattice_beta(1.3);
            t.renormalise(bw, bphi);
            assert!(t.phi_is_w_everywhere(), "{spec:?}: the lattice correction keeps φ_0 = w");
            for i in 0..20011 {
                let q = i as f64 * 1.1 * w.support() / 20011.0;
                let (a, b) = (t.eval(q), t.eval_w(q));
                let bits = |v: KernelValues| [v.w, v.dw, v.phi, v.dphi].map(f64::to_bits);
                assert_eq!(bits(a), bits(b), "{spec:?} at q = {q}");
            }
        }
    }

    #[test]
    fn interpolation_error_is_small() {
        for (spec, n) in [
            (KernelSpec::Rational { p: 9 }, 2usize),
            (KernelSpec::WendlandC2, 1),
            (KernelSpec::WendlandC4, 2),
            (KernelSpec::CubicSpline, 1),
            (KernelSpec::QuinticSpline, 2),
        ] {
            let w = ConvolutionFilter::from_spec(&spec, 2).unwrap();
            let phi = DeconvolutionFilter::new(w.clone(), n, Deconvolution::Exact).unwrap();
            let t = KernelTable::new(&phi);
            let peak = w.w(0.0).abs().max(phi.phi(0.0).abs());
            let peak_d = (0..1000).map(|i| phi.dphi_dq(i as f64 * w.support() / 1000.0).abs()).fold(0.0, f64::max);
            let mut worst: f64 = 0.0;
            let mut worst_d: f64 = 0.0;
            for i in 0..7919 {
                let q = (i as f64 + 0.37) * w.support() / 7919.0;
                let v = t.eval(q);
                worst = worst.max((v.w - w.w(q)).abs()).max((v.phi - phi.phi(q)).abs());
                worst_d = worst_d.max((v.dphi - phi.dphi_dq(q)).abs());
            }
            assert!(worst < 2e-7 * peak, "{spec:?}: {worst:e} of {peak}");
            // derivative tables of C²-only kernels have kinks (second derivative jumps)
            assert!(worst_d < 1e-4 * peak_d, "{spec:?}: d {worst_d:e} of {peak_d}");
        }
    }
}
