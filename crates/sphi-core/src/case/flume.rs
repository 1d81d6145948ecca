//! `[flume]`: a wave flume with a sloping beach (thesis 8.3).

use super::{check::*, invalid, Case, CaseError};
use serde::{Deserialize, Serialize};

/// A wave flume (thesis 8.3): a bed wall from `start` to `end`, flat up to the `toe`, then a
/// plane slope tan α = `slope`, with an optional smooth breaker bump (8.3.4); water fills
/// everything above the bed and below `depth` that lies on the open side of every wall (a
/// piston [[wall]] placed in it bounds it on the left).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flume {
    /// still-water depth h0 over the flat bed (m); the bed is at y = 0
    pub depth: f64,
    /// x where the bed begins (m): behind the paddle, by at least its stroke
    pub start: f64,
    /// x where the slope begins (m)
    pub toe: f64,
    /// beach slope tan α
    pub slope: f64,
    /// x where the bed ends (m); the beach must rise above the still water
    pub end: f64,
    /// optional smooth bump on the bed
    #[serde(default)]
    pub breaker: Option<Breaker>,
    /// flag of the water
    #[serde(default)]
    pub flag: i32,
}

/// A smooth artificial breaker (8.3.4): y += height · cos²(π (x − x_c)/width) for
/// |x − x_c| < width/2.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Breaker {
    /// centre x_c (m)
    pub x: f64,
    /// height of the bump's crest above the bed (m)
    pub height: f64,
    /// width of the bump (m)
    pub width: f64,
}

impl Flume {
    /// Bed elevation at x.
    pub fn bed(&self, x: f64) -> f64 {
        let mut y = if x > self.toe { self.slope * (x - self.toe) } else { 0.0 };
        if let Some(b) = &self.breaker {
            let s = (x - b.x) / b.width;
            if s.abs() < 0.5 {
                y += b.height * (std::f64::consts::PI * s).cos().powi(2);
            }
        }
        y
    }

    /// The bed as a polyline (solid below): vertices at the start, the toe, the end, and
    /// every Δx/2 over the bump.
    pub fn bed_points(&self, dx: f64) -> Vec<Vec<f64>> {
        let mut xs = vec![self.start, self.toe, self.end];
        if let Some(b) = &self.breaker {
            let n = ((b.width / (0.5 * dx)).ceil() as usize).max(8);
            for k in 0..=n {
                xs.push(b.x - 0.5 * b.width + b.width * k as f64 / n as f64);
            }
        }
        xs.retain(|x| *x >= self.start && *x <= self.end);
        xs.sort_by(|a, b| a.total_cmp(b));
        xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        xs.iter().map(|&x| vec![x, self.bed(x)]).collect()
    }
}

impl Flume {
    /// A bed inside the domain that rises above the still water, a bump on the bed.
    pub(crate) fn validate(&self, case: &Case) -> Result<(), CaseError> {
        let (f, d) = (self, &case.domain);
        for (k, v) in [("depth", f.depth), ("start", f.start), ("toe", f.toe), ("end", f.end)] {
            finite(&format!("flume.{k}"), v)?;
        }
        positive("flume.depth", f.depth)?;
        positive("flume.slope", f.slope)?;
        if !(f.start < f.toe && f.toe < f.end) {
            return Err(invalid("flume.toe", format!("need start < toe < end, got {} < {} < {}", f.start, f.toe, f.end)));
        }
        if f.slope * (f.end - f.toe) <= f.depth {
            return Err(invalid("flume.end", format!("the beach rises to {:.4} m at x = {}, below the still water depth {}: extend it", f.slope * (f.end - f.toe), f.end, f.depth)));
        }
        if f.start < d.min[0] || f.end > d.max[0] || f.slope * (f.end - f.toe) > d.max[1] || d.min[1] >= 0.0 {
            return Err(invalid("flume", format!("the flume (x {}–{}, bed at y = 0 rising to {:.4}) must lie inside the domain with room below the bed", f.start, f.end, f.slope * (f.end - f.toe))));
        }
        if let Some(b) = &f.breaker {
            finite("flume.breaker.x", b.x)?;
            positive("flume.breaker.width", b.width)?;
            nonneg("flume.breaker.height", b.height)?;
            if b.height >= f.depth {
                return Err(invalid("flume.breaker.height", format!("{} reaches the still water surface ({} m)", b.height, f.depth)));
            }
            if b.x - 0.5 * b.width < f.start || b.x + 0.5 * b.width > f.end {
                return Err(invalid("flume.breaker", format!("the bump {}–{} must lie on the bed ({}–{})", b.x - 0.5 * b.width, b.x + 0.5 * b.width, f.start, f.end)));
            }
        }
        Ok(())
    }
}
