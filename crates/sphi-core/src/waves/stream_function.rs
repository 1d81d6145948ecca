//! Steady nonlinear water waves by Fourier approximation (the stream-function method of
//! Rienecker & Fenton 1981, in the form of Fenton 1988), and the piston motion that makes
//! them: the paddle moves with the wave's depth-averaged velocity (Goring 1978).
//!
//! Why: the transfer function (8.4) is linear theory. In shallow water with a steep wave
//! (Table 8.2 case 2: H/h0 = 0.38, Ursell number H L²/h0³ ≈ 130) a sinusoidal paddle makes
//! the wave plus free harmonics that do not travel with it, and the height it makes is not
//! the target (docs/VALIDATION.md, "Waves"). A paddle that moves with the exact permanent
//! wave's mass flux makes that wave and nothing else, in the depth-uniform approximation of a
//! rigid piston. docs/THEORY.md, "Stream-function wavemaker", has the derivation.
//!
//! The wave is steady in a frame moving with the celerity c: X = x − c t, y up from the bed.
//! Stream function (u = ∂ψ/∂y, v = −∂ψ/∂X in that frame):
//!   ψ(X, y) = −U y + Σ_{j=1..N} B_j sinh(j k y)/cosh(j k D) cos(j k X),
//! with the surface η(X) (height above the bed) a streamline ψ = −Q and Bernoulli's
//! ½(u² + v²) + g η = R on it, at N + 1 nodes k X_m = m π/N over half a wavelength (the wave
//! is symmetric about its crest at X = 0). Closing conditions: mean depth D, crest-to-trough
//! height H, c = 2π/(k T), and no net mass flux (a closed flume): Q = c D.

use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// A steady periodic wave of period T, height H on mean depth D, from Fourier approximation.
#[derive(Clone, Debug, PartialEq)]
pub struct StreamWave {
    /// wave period T (s)
    pub period: f64,
    /// mean depth D (m): the still-water depth, since the flume is closed
    pub depth: f64,
    /// crest-to-trough height H (m)
    pub height: f64,
    /// wavenumber k = 2π/L (1/m)
    pub k: f64,
    /// celerity c = L/T (m/s), relative to the fixed flume (no net mass flux)
    pub celerity: f64,
    /// Ū, the mean fluid speed in the wave's frame; c − Ū is the Eulerian mean current (the
    /// closed flume's return flow under the crests' mass transport), so Ū is Stokes'
    /// first-definition celerity
    pub frame_speed: f64,
    /// cosine coefficients of the surface height above the bed: η(X) = Σ_{j=0..N} e_j cos(j k X)
    /// (e_0 = D)
    pub e: Vec<f64>,
    /// the stream function's coefficients B_1..B_N (m²/s)
    pub b: Vec<f64>,
    /// Bernoulli's constant R in the wave's frame (m²/s²)
    pub bernoulli: f64,
    /// the largest residual of the collocation equations at the solution
    pub residual: f64,
}

/// Why a steady wave could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StreamError {
    /// Newton's method did not reach a residual below 1e-9, or the solution is not a wave
    /// (k ≤ 0, a non-positive depth, or η not decreasing from crest to trough).
    #[error("the stream-function wave (T = {period} s, H = {height} m, h0 = {depth} m) did not converge (residual {residual:.1e}); H/h0 = {ratio:.2} may be above the breaking limit (about 0.78 in shallow water)")]
    NoConvergence {
        /// wave period T (s)
        period: f64,
        /// target height H (m)
        height: f64,
        /// still-water depth h0 (m)
        depth: f64,
        /// largest collocation residual reached
        residual: f64,
        /// H/h0
        ratio: f64,
    },
}

/// cosh(a)/cosh(b) and sinh(a)/cosh(b) for a, b ≥ 0 without overflow (deep water makes j k D
/// large).
fn ratios(a: f64, b: f64) -> (f64, f64) {
    let s = (a - b).exp() / (1.0 + (-2.0 * b).exp());
    let ea = (-2.0 * a).exp();
    (s * (1.0 + ea), s * (1.0 - ea))
}

/// The 2N + 5 collocation equations for unknowns z = [η_0..η_N, B_1..B_N, U, Q, R, k].
fn residuals(z: &[f64], n: usize, period: f64, depth: f64, height: f64, g: f64, out: &mut [f64]) {
    let (eta, b) = (&z[..=n], &z[n + 1..2 * n + 1]);
    let (u0, q, r, k) = (z[2 * n + 1], z[2 * n + 2], z[2 * n + 3], z[2 * n + 4]);
    let c = 2.0 * PI / (k * period);
    for m in 0..=n {
        let (mut psi, mut u, mut v) = (-u0 * eta[m] + q, -u0, 0.0);
        for j in 1..=n {
            let jk = j as f64 * k;
            let (ch, sh) = ratios(jk * eta[m], jk * depth);
            let (sn, cs) = ((j * m) as f64 * PI / n as f64).sin_cos();
            psi += b[j - 1] * sh * cs;
            u += b[j - 1] * jk * ch * cs;
            v += b[j - 1] * jk * sh * sn;
        }
        out[m] = psi; // kinematic: the surface is the streamline ψ = −Q
        out[n + 1 + m] = 0.5 * (u * u + v * v) + g * eta[m] - r; // Bernoulli
    }
    // trapezoidal mean of η over half a wavelength
    let mean = (eta[1..n].iter().sum::<f64>() + 0.5 * (eta[0] + eta[n])) / n as f64;
    out[2 * n + 2] = mean - depth;
    out[2 * n + 3] = eta[0] - eta[n] - height;
    out[2 * n + 4] = q - c * depth; // no net mass flux in the fixed frame
}

impl StreamWave {
    /// Solve for the wave with `n` Fourier modes (24 is ample for H/D ≤ 0.5 in shallow
    /// water), by Newton's method with a finite-difference Jacobian, stepping the height up
    /// from linear theory in `steps` increments (Fenton 1988's continuation).
    pub fn solve(period: f64, depth: f64, height: f64, g: f64, n: usize) -> Result<StreamWave, StreamError> {
        let steps = 8;
        let k0 = 2.0 * PI / crate::waves::wavemaker::dispersion_wavelength(period, depth, g);
        let c0 = 2.0 * PI / (k0 * period);
        let dim = 2 * n + 5;
        let h1 = height / steps as f64;
        // linear theory for the first step: η = D + H/2 cos kX, B_1 = c H/(2 tanh kD)
        let mut z = vec![0.0; dim];
        for m in 0..=n {
            z[m] = depth + 0.5 * h1 * (m as f64 * PI / n as f64).cos();
        }
        z[n + 1] = c0 * 0.5 * h1 / (k0 * depth).tanh();
        z[2 * n + 1] = c0;
        z[2 * n + 2] = c0 * depth;
        z[2 * n + 3] = 0.5 * c0 * c0 + g * depth;
        z[2 * n + 4] = k0;
        let (mut f0, mut f1) = (vec![0.0; dim], vec![0.0; dim]);
        for s in 1..=steps {
            let hs = height * s as f64 / steps as f64;
            for _ in 0..50 {
                residuals(&z, n, period, depth, hs, g, &mut f0);
                let mut jac = DMatrix::<f64>::zeros(dim, dim);
                for i in 0..dim {
                    let dz = 1e-7 * z[i].abs().max(1e-3);
                    let keep = z[i];
                    z[i] = keep + dz;
                    residuals(&z, n, period, depth, hs, g, &mut f1);
                    z[i] = keep;
                    for r in 0..dim {
                        jac[(r, i)] = (f1[r] - f0[r]) / dz;
                    }
                }
                let Some(d) = jac.lu().solve(&DVector::from_iterator(dim, f0.iter().map(|f| -f))) else { break };
                let big = d.iter().zip(&z).map(|(d, z)| d.abs() / z.abs().max(1e-3)).fold(0.0, f64::max);
                for (zi, di) in z.iter_mut().zip(d.iter()) {
                    *zi += di;
                }
                if !big.is_finite() || big < 1e-13 {
                    break;
                }
            }
        }
        residuals(&z, n, period, depth, height, g, &mut f0);
        // (a NaN, from a Newton step that left the physical range, counts as infinite)
        let residual = f0.iter().map(|f| if f.is_finite() { f.abs() } else { f64::INFINITY }).fold(0.0, f64::max);
        let k = z[2 * n + 4];
        let eta = &z[..=n];
        // a genuine wave: converged, crest above trough, positive depth everywhere
        if !(residual < 1e-9) || !(k > 0.0) || eta.iter().any(|e| !(*e > 0.0)) || eta.windows(2).any(|w| w[1] > w[0]) {
            return Err(StreamError::NoConvergence { period, height, depth, residual, ratio: height / depth });
        }
        // cosine transform of the node values (trapezoidal rule on the half wavelength)
        let e = (0..=n)
            .map(|j| {
                let s: f64 = (0..=n)
                    .map(|m| {
                        let w = if m == 0 || m == n { 0.5 } else { 1.0 };
                        w * eta[m] * ((j * m) as f64 * PI / n as f64).cos()
                    })
                    .sum();
                s * if j == 0 || j == n { 1.0 } else { 2.0 } / n as f64
            })
            .collect();
        let b = z[n + 1..2 * n + 1].to_vec();
        Ok(StreamWave { period, depth, height, k, celerity: 2.0 * PI / (k * period), frame_speed: z[2 * n + 1], e, b, bernoulli: z[2 * n + 3], residual })
    }

    /// The wave of wavelength L (a periodic flume's length over the number of waves in it),
    /// depth and height: the period found by the secant method on ln L(ln T), starting from
    /// linear dispersion ω² = g k tanh kD (L grows with T, as T² in deep and T in shallow
    /// water, so ln L is nearly linear in ln T and a few iterations reach 1e-11).
    pub fn solve_for_wavelength(wavelength: f64, depth: f64, height: f64, g: f64, n: usize) -> Result<StreamWave, StreamError> {
        let k = 2.0 * PI / wavelength;
        let t0 = 2.0 * PI / (g * k * (k * depth).tanh()).sqrt();
        let fail = |period: f64, residual: f64| StreamError::NoConvergence { period, height, depth, residual, ratio: height / depth };
        let miss = |t: f64| -> Result<(f64, StreamWave), StreamError> {
            let w = StreamWave::solve(t, depth, height, g, n)?;
            Ok(((w.wavelength() / wavelength).ln(), w))
        };
        let (mut a, mut b) = (t0.ln(), (1.02 * t0).ln());
        let (mut fa, _) = miss(a.exp())?;
        let (mut fb, mut wb) = miss(b.exp())?;
        for _ in 0..40 {
            // the Newton solve itself fixes k to about 1e-12
            if fb.abs() < 1e-11 {
                return Ok(wb);
            }
            let slope = (fb - fa) / (b - a);
            if !(slope > 0.0) {
                break;
            }
            (a, fa) = (b, fb);
            b -= fb / slope;
            (fb, wb) = miss(b.exp())?;
        }
        Err(fail(b.exp(), fb.abs()))
    }

    /// Wavelength L = 2π/k (m).
    pub fn wavelength(&self) -> f64 {
        2.0 * PI / self.k
    }

    /// Surface height above the bed η(X) and its slope dη/dX.
    pub fn surface(&self, x: f64) -> (f64, f64) {
        let (mut eta, mut slope) = (self.e[0], 0.0);
        for (j, ej) in self.e.iter().enumerate().skip(1) {
            let jk = j as f64 * self.k;
            let (s, c) = (jk * x).sin_cos();
            eta += ej * c;
            slope -= ej * jk * s;
        }
        (eta, slope)
    }

    /// Velocity (u, v) in the fixed flume at X (from a crest) and y above the bed, inside the
    /// water: the wave-frame velocity (∂ψ/∂y, −∂ψ/∂X) plus the celerity.
    pub fn velocity(&self, x: f64, y: f64) -> (f64, f64) {
        let (mut u, mut v) = (-self.frame_speed, 0.0);
        for (j, bj) in self.b.iter().enumerate() {
            let jk = (j + 1) as f64 * self.k;
            let (ch, sh) = ratios(jk * y, jk * self.depth);
            let (sn, cs) = (jk * x).sin_cos();
            u += bj * jk * ch * cs;
            v += bj * jk * sh * sn;
        }
        (u + self.celerity, v)
    }

    /// Pressure over density p/ρ (m²/s², gauge) at X and y: Bernoulli in the wave's frame,
    /// where the flow is steady, R − g y − ½|u − c|².
    pub fn pressure_over_density(&self, x: f64, y: f64, g: f64) -> f64 {
        let (u, v) = self.velocity(x, y);
        let uf = u - self.celerity;
        self.bernoulli - g * y - 0.5 * (uf * uf + v * v)
    }

    /// F(X) = ∫_0^X (η − D) dX: the wave's volume above the mean level from the crest to X.
    fn excess_volume(&self, x: f64) -> f64 {
        self.e.iter().enumerate().skip(1).map(|(j, ej)| ej * (j as f64 * self.k * x).sin() / (j as f64 * self.k)).sum()
    }

    /// X of the surface's up-crossing of the mean level between trough (X = L/2) and crest:
    /// where the paddle is furthest back and at rest, the phase at the paddle at t = 0. Far
    /// from the paddle the surface at x (from the paddle's start) is η(x − c t + X_up).
    pub fn up_crossing(&self) -> f64 {
        // η decreases monotonically from crest to trough: bisection on (0, L/2)
        let (mut a, mut b) = (0.0, 0.5 * self.wavelength());
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if self.surface(m).0 > self.depth {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    }

    /// The paddle that makes this wave, starting at rest at its rearmost position.
    pub fn paddle(&self) -> StreamPaddle {
        StreamPaddle { wave: self.clone(), x_up: self.up_crossing() }
    }
}

/// A piston moving with the depth-averaged velocity of a [`StreamWave`] at its face
/// (Goring 1978): U_p = q/η = c (η − D)/η, since in a wave of permanent form with no net
/// mass flux the flux under the surface is q = c (η − D) exactly (continuity). With the
/// phase X = x_p − c t at the paddle, dX/dt = −c D/η, so the motion is explicit in X:
/// t = [G(X_up) − G(X)]/c with G(X) = X + F(X)/D, and x_p = [F(X_up) − F(X)]/D. Over one
/// period x_p returns exactly to its start (F is periodic), so the paddle does not drift.
#[derive(Clone, Debug, PartialEq)]
pub struct StreamPaddle {
    /// The permanent wave the paddle makes.
    pub wave: StreamWave,
    x_up: f64,
}

impl StreamPaddle {
    /// The phase X at the paddle at time t: solve G(X) = G(X_up) − c t by Newton (G' = η/D > 0).
    fn phase(&self, t: f64) -> f64 {
        let w = &self.wave;
        let g = |x: f64| x + w.excess_volume(x) / w.depth;
        let target = g(self.x_up) - w.celerity * t;
        let mut x = self.x_up - w.celerity * t;
        for _ in 0..50 {
            let dx = (g(x) - target) / (w.surface(x).0 / w.depth);
            x -= dx;
            if dx.abs() < 1e-14 * (1.0 + x.abs()) {
                break;
            }
        }
        x
    }

    /// Displacement from the start, velocity and acceleration along the stroke at time t.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let w = &self.wave;
        let x = self.phase(t);
        let (eta, slope) = w.surface(x);
        let disp = (w.excess_volume(self.x_up) - w.excess_volume(x)) / w.depth;
        let vel = w.celerity * (eta - w.depth) / eta;
        // d/dt of c (1 − D/η) with dX/dt = −c D/η
        let acc = -w.celerity * w.celerity * w.depth * w.depth * slope / (eta * eta * eta);
        (disp, vel, acc)
    }

    /// The full excursion S = 2 F(X_up)/D (F is odd, the down-crossing is at −X_up).
    pub fn stroke(&self) -> f64 {
        2.0 * self.wave.excess_volume(self.x_up) / self.wave.depth
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::wavemaker::{dispersion_wavelength, piston_transfer};

    const G: f64 = 9.81;

    /// A small wave is the linear one: the dispersion relation, a cosine surface, and a
    /// paddle stroke that matches the transfer function (8.4) (the piston's evanescent modes
    /// carry almost no flux in shallow water).
    #[test]
    fn small_waves_are_linear() {
        for (t, s84_tol) in [(1.8, 0.01), (2.7, 0.005), (1.14, 0.015)] {
            let h = 1e-4;
            let w = StreamWave::solve(t, 0.2, h, G, 16).unwrap();
            let l = dispersion_wavelength(t, 0.2, G);
            assert!((w.wavelength() / l - 1.0).abs() < 1e-6, "T = {t}: L {} vs {l}", w.wavelength());
            assert!((w.e[1] / (0.5 * h) - 1.0).abs() < 1e-3 && w.e[2].abs() < 1e-3 * h, "{:?}", &w.e[..3]);
            let p = w.paddle();
            // mass balance of a depth-uniform paddle: S = H/(kD) for a linear wave
            assert!((p.stroke() * w.k * 0.2 / h - 1.0).abs() < 1e-3);
            let s84 = h / piston_transfer(w.k, 0.2);
            assert!((p.stroke() / s84 - 1.0).abs() < s84_tol, "T = {t}: {} vs (8.4) {s84}", p.stroke());
        }
    }

    /// Deep water: Stokes' celerity c²k/g = (1 + ε²/2 + ε⁴/8)², ε = kH/2, to fifth order
    /// (Fenton 1985), which the Fourier solution must reproduce to O(ε⁶). Stokes' celerity is
    /// relative to the Eulerian mean current (his first definition), i.e. Ū here; the flume's
    /// zero-flux celerity c is lower by the return flow, ε² c/(2kD) to leading order.
    #[test]
    fn deep_water_celerity_is_stokes() {
        for h in [0.02, 0.06, 0.1] {
            let w = StreamWave::solve(1.0, 10.0, h, G, 24).unwrap();
            let eps = 0.5 * w.k * h;
            let stokes = (1.0 + 0.5 * eps * eps + eps.powi(4) / 8.0).powi(2);
            let got = w.frame_speed * w.frame_speed * w.k / G;
            assert!((got - stokes).abs() < 2.0 * eps.powi(6), "H = {h}, ε = {eps}: {got} vs {stokes}");
            let drift = w.frame_speed - w.celerity;
            let expect = eps * eps * w.celerity / (2.0 * w.k * 10.0);
            assert!((drift / expect - 1.0).abs() < 0.05, "return flow {drift} vs {expect}");
            // and a crest sharper than the trough (second harmonic in phase with the first)
            assert!(w.e[2] > 0.0);
        }
    }

    /// Given the wavelength, the period is the one whose wave has it: case 2's wave found
    /// back from its own wavelength, and a linear wave's period from ω² = g k tanh kD.
    #[test]
    fn the_period_of_a_given_wavelength() {
        let a = StreamWave::solve(2.7, 0.2, 0.0758, G, 24).unwrap();
        let b = StreamWave::solve_for_wavelength(a.wavelength(), 0.2, 0.0758, G, 24).unwrap();
        assert!((b.period / 2.7 - 1.0).abs() < 1e-10 && (b.wavelength() / a.wavelength() - 1.0).abs() < 1e-11, "{}", b.period);
        let (l, d) = (std::f64::consts::PI, 0.5);
        let w = StreamWave::solve_for_wavelength(l, d, 1e-5, G, 16).unwrap();
        let k = 2.0 * PI / l;
        let linear = 2.0 * PI / (G * k * (k * d).tanh()).sqrt();
        assert!((w.period / linear - 1.0).abs() < 1e-6, "{} vs {linear}", w.period);
        assert!(StreamWave::solve_for_wavelength(l, d, 0.45, G, 24).is_err(), "H/h = 0.9 is beyond breaking");
    }

    /// The steep shallow-water wave of Table 8.2 case 2 is resolved: 24 and 32 modes agree.
    #[test]
    fn case_2_converges_in_the_number_of_modes() {
        let a = StreamWave::solve(2.7, 0.2, 0.0758, G, 24).unwrap();
        let b = StreamWave::solve(2.7, 0.2, 0.0758, G, 32).unwrap();
        assert!((a.celerity / b.celerity - 1.0).abs() < 1e-8);
        let (pa, pb) = (a.paddle(), b.paddle());
        assert!((pa.stroke() / pb.stroke() - 1.0).abs() < 1e-5, "{} vs {}", pa.stroke(), pb.stroke());
        // crest to trough is the height asked for, and the mean is the still depth
        let (crest, trough) = (a.surface(0.0).0, a.surface(0.5 * a.wavelength()).0);
        assert!((crest - trough - 0.0758).abs() < 1e-9 && crest - 0.2 > 0.0758 * 0.6);
        // nonlinearity lengthens the wave (linear L = 3.71 m)
        assert!(a.wavelength() > 1.05 * dispersion_wavelength(2.7, 0.2, G));
    }

    /// The paddle starts at rest at its rearmost point, is periodic with period T, moves
    /// between 0 and S, and its velocity and acceleration are the derivatives of its
    /// displacement; its flux U_p η is the wave's c (η − D).
    #[test]
    fn the_paddle_is_periodic_and_consistent() {
        let w = StreamWave::solve(2.7, 0.2, 0.0758, G, 24).unwrap();
        let p = w.paddle();
        let (x0, v0, _) = p.at(0.0);
        assert!(x0.abs() < 1e-14 && v0.abs() < 1e-12);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..2000 {
            let t = 2.7 * i as f64 / 2000.0;
            let (x, v, a) = p.at(t);
            lo = lo.min(x);
            hi = hi.max(x);
            let (x1, _, _) = p.at(t + 2.7);
            assert!((x1 - x).abs() < 1e-12, "not periodic at {t}");
            let e = 1e-5;
            let ((xp, vp, _), (xm, vm, _)) = (p.at(t + e), p.at(t - e));
            assert!(((xp - xm) / (2.0 * e) - v).abs() < 1e-7 && ((vp - vm) / (2.0 * e) - a).abs() < 1e-5, "t = {t}");
        }
        assert!(lo > -1e-12 && (hi - p.stroke()).abs() < 1e-6, "{lo} {hi} {}", p.stroke());
    }

    #[test]
    fn the_kinematics_satisfy_the_wave_equations() {
        // Table 8.2 case 2; checked off the collocation nodes, where nothing was imposed
        let g = 9.81;
        let w = StreamWave::solve(2.7, 0.2, 0.0758, g, 24).unwrap();
        let eps = 1e-6;
        for i in 0..40 {
            let x = 0.013 + i as f64 * w.wavelength() / 40.0;
            let top = w.surface(x).0;
            for f in [0.0, 0.3, 0.7, 1.0] {
                let y = f * top;
                let (u, v) = w.velocity(x, y);
                // incompressible and irrotational (central differences)
                let (ux, _) = w.velocity(x + eps, y);
                let (ux0, _) = w.velocity(x - eps, y);
                let (_, vy) = w.velocity(x, y + eps);
                let (_, vy0) = w.velocity(x, y - eps);
                let (uy, _) = w.velocity(x, y + eps);
                let (uy0, _) = w.velocity(x, y - eps);
                let (_, vx) = w.velocity(x + eps, y);
                let (_, vx0) = w.velocity(x - eps, y);
                let div = (ux - ux0 + vy - vy0) / (2.0 * eps);
                let curl = (vx - vx0 - uy + uy0) / (2.0 * eps);
                assert!(div.abs() < 1e-5 && curl.abs() < 1e-5, "x {x}, y {y}: div {div}, curl {curl}");
                if f == 0.0 {
                    assert!(v.abs() < 1e-12, "flow through the bed: {v}");
                }
                if f == 1.0 {
                    // the surface is a streamline in the wave's frame, at atmospheric pressure
                    // (imposed at the nodes; between them to the truncated series' accuracy)
                    let slope = w.surface(x).1;
                    let uf = u - w.celerity;
                    assert!((v - uf * slope).abs() < 1e-4 * w.celerity, "x {x}: v {v} vs (u − c) η' {}", uf * slope);
                    let p = w.pressure_over_density(x, y, g);
                    assert!(p.abs() < 1e-4 * g * w.depth, "x {x}: p/ρ at the surface {p}");
                }
            }
        }
        // no net mass flux through a section: ∫_0^η u dy averaged over a wavelength is 0
        let (nx, ny) = (64, 200);
        let mut q = 0.0;
        for i in 0..nx {
            let x = i as f64 * w.wavelength() / nx as f64;
            let top = w.surface(x).0;
            let col: f64 = (0..ny).map(|j| w.velocity(x, (j as f64 + 0.5) * top / ny as f64).0).sum::<f64>() * top / ny as f64;
            q += col / nx as f64;
        }
        assert!(q.abs() < 1e-6 * w.celerity * w.depth, "mean flux {q}");
        // the crest's particle speed is below the celerity (the wave does not break)
        let (uc, _) = w.velocity(0.0, w.surface(0.0).0);
        assert!(uc > 0.0 && uc < w.celerity, "crest speed {uc}, c {}", w.celerity);
    }

    #[test]
    fn a_wave_above_breaking_is_an_error() {
        let e = StreamWave::solve(2.7, 0.2, 0.3, G, 24).unwrap_err();
        assert!(e.to_string().contains("breaking limit"), "{e}");
    }
}
