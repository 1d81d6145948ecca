//! `[[probe]]`: point, wall, gauge and front probes.

use super::{check::components, invalid, Case, CaseError};
use serde::{Deserialize, Serialize};

/// What a probe measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProbeKind {
    /// pressure at a point
    Point,
    /// pressure averaged over a wall segment
    Wall,
    /// free-surface elevation at x
    Gauge,
    /// the leading edge (largest x) of the fluid body that contains x (default: the
    /// leftmost fluid particle), robust to detached splash (see `diagnostics::front`)
    Front,
}

/// `[[probe]]`: one column of probes.csv.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// column name in probes.csv, unique among the probes
    pub name: String,
    /// point, wall, gauge or front
    pub kind: ProbeKind,
    /// point probe position (m); a 3D gauge's [x, y]
    #[serde(default)]
    pub at: Option<Vec<f64>>,
    /// wall probe segment: its first end (m)
    #[serde(default)]
    pub from: Option<Vec<f64>>,
    /// wall probe segment: its other end (m)
    #[serde(default)]
    pub to: Option<Vec<f64>>,
    /// gauge abscissa (m, 2D); the front's starting x
    #[serde(default)]
    pub x: Option<f64>,
}

impl Probe {
    /// Probe `k`: the coordinates its kind needs, inside the domain; a name not used before.
    pub(crate) fn validate(&self, k: usize, case: &Case) -> Result<(), CaseError> {
        let (p, d) = (self, &case.domain);
        let key = format!("probe[{k}]");
        let inside = |x: &[f64]| (0..case.dim).all(|a| x[a] >= d.min[a] && x[a] <= d.max[a]);
        match p.kind {
            ProbeKind::Point => {
                let a = p.at.as_deref().ok_or_else(|| invalid(format!("{key}.at"), "a point probe needs `at`"))?;
                components(&format!("{key}.at"), a, case.dim)?;
                if !inside(a) {
                    return Err(invalid(format!("{key}.at"), format!("{a:?} is outside the domain")));
                }
            }
            ProbeKind::Wall => {
                let f = p.from.as_deref().ok_or_else(|| invalid(format!("{key}.from"), "a wall probe needs `from` and `to`"))?;
                let t = p.to.as_deref().ok_or_else(|| invalid(format!("{key}.to"), "a wall probe needs `from` and `to`"))?;
                components(&format!("{key}.from"), f, case.dim)?;
                components(&format!("{key}.to"), t, case.dim)?;
                if case.dim == 3 && (0..3).all(|a| f[a] != t[a]) {
                    return Err(invalid(format!("{key}.to"), "a wall probe in 3D is a rectangle on a wall: `from` and `to` are opposite corners and share the wall's coordinate"));
                }
                if !inside(f) || !inside(t) {
                    return Err(invalid(key, "segment outside the domain"));
                }
            }
            ProbeKind::Gauge if case.dim == 3 => {
                // the vertical line through (x, y)
                let a = p.at.as_deref().ok_or_else(|| invalid(format!("{key}.at"), "a gauge in 3D needs `at = [x, y]`, where its vertical line stands"))?;
                components(&format!("{key}.at"), a, 2)?;
                if !(0..2).all(|k| a[k] >= d.min[k] && a[k] <= d.max[k]) {
                    return Err(invalid(format!("{key}.at"), format!("{a:?} is outside the domain")));
                }
            }
            ProbeKind::Gauge => {
                let x = p.x.ok_or_else(|| invalid(format!("{key}.x"), "a gauge needs `x`"))?;
                if !(x >= d.min[0] && x <= d.max[0]) {
                    return Err(invalid(format!("{key}.x"), format!("{x} is outside the domain")));
                }
            }
            ProbeKind::Front => {
                if let Some(x) = p.x {
                    if !(x >= d.min[0] && x <= d.max[0]) {
                        return Err(invalid(format!("{key}.x"), format!("{x} is outside the domain")));
                    }
                }
            }
        }
        if case.probe[..k].iter().any(|q| q.name == p.name) {
            return Err(invalid(format!("{key}.name"), format!("duplicate probe name `{}`", p.name)));
        }
        Ok(())
    }
}
