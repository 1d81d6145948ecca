//! Prescribed motion of boundary particle groups (gates, pistons): displacement and
//! velocity as functions of time. One mechanism for every moving boundary.

use crate::particles::Vector;

#[derive(Clone, Debug, PartialEq)]
pub enum Prescribed<const D: usize> {
    /// piecewise-linear displacement through (t_k, x_k); constant before the first and after
    /// the last point
    Table { t: Vec<f64>, x: Vec<Vector<D>> },
    /// x(t) = S/2 (1 − cos ωt) along `dir` (piston, (8.6))
    Cosine { stroke: f64, omega: f64, dir: Vector<D> },
    /// x(t) = S/2 sin ωt along `dir` (piston, (8.3))
    Sine { stroke: f64, omega: f64, dir: Vector<D> },
}

impl<const D: usize> Prescribed<D> {
    /// Displacement from the initial position and velocity at time t.
    pub fn at(&self, t: f64) -> (Vector<D>, Vector<D>) {
        match self {
            Prescribed::Table { t: ts, x } => {
                if ts.is_empty() {
                    return (Vector::<D>::zeros(), Vector::<D>::zeros());
                }
                if t <= ts[0] {
                    return (x[0], Vector::<D>::zeros());
                }
                for k in 1..ts.len() {
                    if t <= ts[k] {
                        let s = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
                        let v = (x[k] - x[k - 1]) / (ts[k] - ts[k - 1]);
                        return (x[k - 1] + (x[k] - x[k - 1]) * s, v);
                    }
                }
                (x[x.len() - 1], Vector::<D>::zeros())
            }
            Prescribed::Cosine { stroke, omega, dir } => {
                let d = 0.5 * stroke * (1.0 - (omega * t).cos());
                let v = 0.5 * stroke * omega * (omega * t).sin();
                (dir * d, dir * v)
            }
            Prescribed::Sine { stroke, omega, dir } => {
                let d = 0.5 * stroke * (omega * t).sin();
                let v = 0.5 * stroke * omega * (omega * t).cos();
                (dir * d, dir * v)
            }
        }
    }
}
