//! `[[wall]]`: polyline, box, plane and STL walls and their prescribed motions.

use super::{check::*, invalid, Case, CaseError};
use serde::{Deserialize, Serialize};

/// Which side of a wall polyline, looking along its direction of travel, is solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WallSide {
    /// solid on the left
    Left,
    /// solid on the right (default)
    #[default]
    Right,
}

/// Which side of a box wall is solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BoxSolid {
    /// a container: the solid lies outside the box, the fluid inside (default)
    #[default]
    Outside,
    /// an obstacle: the solid fills the box
    Inside,
}

/// A box wall: an axis-aligned container (some faces open) or obstacle, in 2D or 3D.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallBox {
    /// lower corner (m)
    pub min: Vec<f64>,
    /// upper corner (m)
    pub max: Vec<f64>,
    /// outside (a container, default) or inside (an obstacle)
    #[serde(default)]
    pub solid: BoxSolid,
    /// a container's faces that have no wall: "-x", "+x", "-y", "+y", "-z", "+z" (a tank
    /// open at the top: ["+z"] in 3D, ["+y"] in 2D)
    #[serde(default)]
    pub open: Vec<String>,
}

impl WallBox {
    /// The faces named in `open`, as (axis, upper side) pairs.
    pub fn open_faces(&self) -> Vec<(usize, bool)> {
        self.open.iter().filter_map(|f| face(f)).collect()
    }
}

/// "-x" → (0, false), "+z" → (2, true).
fn face(name: &str) -> Option<(usize, bool)> {
    let mut c = name.chars();
    let upper = match c.next()? {
        '+' => true,
        '-' => false,
        _ => return None,
    };
    let axis = match (c.next()?, c.next()) {
        ('x', None) => 0,
        ('y', None) => 1,
        ('z', None) => 2,
        _ => return None,
    };
    Some((axis, upper))
}

/// A plane wall (2D: a line; 3D: a plane) through `point` with `normal` pointing into the
/// fluid: its solid is the half-space behind it, clipped to the domain box (a bed, a slope).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallPlane {
    /// a point of the plane (m)
    pub point: Vec<f64>,
    /// the normal, pointing away from the solid into the fluid (any length but zero)
    pub normal: Vec<f64>,
}

impl WallPlane {
    /// A finite point and a finite, non-zero normal of the case's dimension.
    fn validate(&self, key: &str, case: &Case) -> Result<(), CaseError> {
        components(&format!("{key}.point"), &self.point, case.dim)?;
        components(&format!("{key}.normal"), &self.normal, case.dim)?;
        if self.normal.iter().all(|v| *v == 0.0) {
            return Err(invalid(format!("{key}.normal"), "must not be zero"));
        }
        Ok(())
    }
}

/// A wall read from a triangulated surface (STL, ASCII or binary; 3D): a closed surface,
/// its solid inside (an obstacle, default) or outside (a container).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallMesh {
    /// the STL file, relative to the case file
    pub file: String,
    /// inside (an obstacle, default) or outside (a container)
    #[serde(default = "inside")]
    pub solid: BoxSolid,
    /// factor from the file's units to metres (0.001 for a file in millimetres)
    #[serde(default = "one")]
    pub scale: f64,
    /// added to every vertex after scaling (m; default none)
    #[serde(default)]
    pub offset: Vec<f64>,
}

fn inside() -> BoxSolid {
    BoxSolid::Inside
}
fn one() -> f64 {
    1.0
}

impl WallMesh {
    /// A positive finite scale, an offset of three components.
    fn validate(&self, key: &str, case: &Case) -> Result<(), CaseError> {
        if case.dim != 3 {
            return Err(invalid(key.to_string(), "an STL wall is a 3D surface: the case needs dim = 3"));
        }
        if self.file.trim().is_empty() {
            return Err(invalid(format!("{key}.file"), "give the STL file"));
        }
        positive(&format!("{key}.scale"), self.scale)?;
        if !self.offset.is_empty() {
            components(&format!("{key}.offset"), &self.offset, 3)?;
        }
        Ok(())
    }

    /// The triangles of the file's mesh in metres: (v · scale + offset).
    pub fn place(&self, triangles: &[[[f64; 3]; 3]]) -> Vec<[[f64; 3]; 3]> {
        let off = |a: usize| self.offset.get(a).copied().unwrap_or(0.0);
        triangles.iter().map(|t| t.map(|v| std::array::from_fn(|a| v[a] * self.scale + off(a)))).collect()
    }
}

/// `[[wall]]`: a polyline (2D), box, plane or STL (3D) wall, its boundary particles on the solid side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// polyline vertices (m), at least two (2D)
    #[serde(default)]
    pub points: Vec<Vec<f64>>,
    /// a box instead of a polyline: container or obstacle (2D or 3D)
    #[serde(default, rename = "box")]
    pub shape_box: Option<WallBox>,
    /// a closed triangulated surface from an STL file instead (3D)
    #[serde(default)]
    pub stl: Option<WallMesh>,
    /// a plane (a line in 2D) instead, its solid behind it within the domain box
    #[serde(default)]
    pub plane: Option<WallPlane>,
    /// which side of the direction of travel is solid (default right: a tank drawn
    /// counter-clockwise … down the left wall, along the bottom, up the right wall)
    #[serde(default)]
    pub solid: WallSide,
    /// layers of boundary particles (default: enough to cover the kernel support)
    #[serde(default)]
    pub layers: Option<usize>,
    /// a prescribed motion: the wall's particles are moving boundaries (piston, gate)
    #[serde(default)]
    pub motion: Option<WallMotion>,
}

/// The kind of a wall's prescribed motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionKind {
    /// a piston wavemaker: x(t) along `direction` from (8.6) or (8.3)
    Piston,
    /// piecewise-linear displacement through the rows of `t` and `x`
    Table,
}

/// The stroke profile of a piston.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PistonProfile {
    /// x = S/2 (1 − cos ωt) (8.6): starts at rest, the thesis's choice
    #[default]
    Cosine,
    /// x = S/2 sin ωt (8.3)
    Sine,
    /// the paddle moves with the depth-averaged velocity of the steady nonlinear wave of
    /// height H (Fourier approximation, `stream_function`): for steep shallow-water waves
    StreamFunction,
}

/// The prescribed motion of a [[wall]]: one mechanism for pistons and gates.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallMotion {
    /// piston or table
    pub kind: MotionKind,
    /// piston: wave period T (s)
    #[serde(default)]
    pub period: Option<f64>,
    /// piston: target wave height H (m); the stroke follows from (8.4)–(8.5)
    #[serde(default)]
    pub height: Option<f64>,
    /// piston: the stroke S (m) instead of `height`
    #[serde(default)]
    pub stroke: Option<f64>,
    /// piston: still-water depth at the paddle h0 (m); default `flume.depth`
    #[serde(default)]
    pub depth: Option<f64>,
    /// piston: `cosine` (8.6), `sine` (8.3) or `stream-function` (a nonlinear wave's motion)
    #[serde(default)]
    pub profile: PistonProfile,
    /// piston: direction of the stroke (default +x)
    #[serde(default)]
    pub direction: Vec<f64>,
    /// table: times (s), increasing
    #[serde(default)]
    pub t: Vec<f64>,
    /// table: displacement from the initial position at each time (m)
    #[serde(default)]
    pub x: Vec<Vec<f64>>,
}

impl Wall {
    /// Wall `w`: at least two distinct finite points, a sensible layer count, a complete motion.
    pub(crate) fn validate(&self, w: usize, case: &Case) -> Result<(), CaseError> {
        let wall = self;
        let key = format!("wall[{w}].points");
        let given = [!wall.points.is_empty(), wall.shape_box.is_some(), wall.stl.is_some(), wall.plane.is_some()];
        if given.iter().filter(|&&g| g).count() > 1 {
            return Err(invalid(key, "give one of `points` (a polyline), `box`, `plane` and `stl`"));
        }
        match (&wall.shape_box, &wall.stl, &wall.plane) {
            (Some(b), _, _) => b.validate(&format!("wall[{w}].box"), case)?,
            (_, Some(m), _) => m.validate(&format!("wall[{w}].stl"), case)?,
            (_, _, Some(pl)) => pl.validate(&format!("wall[{w}].plane"), case)?,
            _ if case.dim != 2 => return Err(invalid(key, "polyline walls are 2D: in 3D give a `box`, a `plane` or an `stl` surface")),
            _ if wall.points.len() < 2 => return Err(invalid(key, "a wall needs at least two points (or a `box` or a `plane`)")),
            _ => {}
        }
        for p in &wall.points {
            components(&key, p, 2)?;
        }
        for s in wall.points.windows(2) {
            if (s[0][0] - s[1][0]).hypot(s[0][1] - s[1][1]) < 1e-12 {
                return Err(invalid(key, "repeated point (zero-length segment)"));
            }
        }
        if let Some(l) = wall.layers {
            if l == 0 || l > 50 {
                return Err(invalid(format!("wall[{w}].layers"), format!("must be in 1..=50, got {l}")));
            }
        }
        match &wall.motion {
            Some(m) => m.validate(&format!("wall[{w}].motion"), case),
            None => Ok(()),
        }
    }
}

impl WallMotion {
    /// A piston with its period, one of height and stroke, a depth and a direction; or a
    /// table of increasing times with as many displacements.
    fn validate(&self, key: &str, case: &Case) -> Result<(), CaseError> {
        let m = self;
        match m.kind {
            MotionKind::Piston => {
                let t = m.period.ok_or_else(|| invalid(format!("{key}.period"), "a piston needs its wave period"))?;
                positive(&format!("{key}.period"), t)?;
                match (m.height, m.stroke) {
                    (Some(h), None) => positive(&format!("{key}.height"), h)?,
                    (None, Some(st)) => positive(&format!("{key}.stroke"), st)?,
                    _ => return Err(invalid(format!("{key}.height"), "give the target wave height or the stroke, one of them")),
                }
                let depth = match (m.depth, &case.flume) {
                    (Some(h), _) => {
                        positive(&format!("{key}.depth"), h)?;
                        h
                    }
                    (None, Some(f)) => f.depth,
                    (None, None) => return Err(invalid(format!("{key}.depth"), "needed (the still-water depth at the paddle), unless a [flume] gives it")),
                };
                if m.profile == PistonProfile::StreamFunction {
                    let h = m.height.ok_or_else(|| invalid(format!("{key}.stroke"), "profile = \"stream-function\" designs the stroke from the target `height`; give `height`"))?;
                    let g = case.physics.g();
                    // (a bad gravity is reported later, under its own key)
                    if g.is_finite() && g > 0.0 {
                        crate::waves::stream_function::StreamWave::solve(t, depth, h, g, crate::waves::wavemaker::STREAM_MODES).map_err(|e| invalid(format!("{key}.height"), e.to_string()))?;
                    }
                }
                components(&format!("{key}.direction"), &m.direction, case.dim)?;
                if m.direction.iter().map(|x| x * x).sum::<f64>().sqrt() < 1e-12 {
                    return Err(invalid(format!("{key}.direction"), "must not be zero"));
                }
                if !m.t.is_empty() || !m.x.is_empty() {
                    return Err(invalid(format!("{key}.t"), "`t` and `x` belong to kind = \"table\""));
                }
            }
            MotionKind::Table => {
                if m.t.len() < 2 || m.t.len() != m.x.len() {
                    return Err(invalid(format!("{key}.t"), format!("a table needs ≥ 2 times and as many displacements (got {} and {})", m.t.len(), m.x.len())));
                }
                for (r, (t, x)) in m.t.iter().zip(&m.x).enumerate() {
                    finite(&format!("{key}.t"), *t)?;
                    components(&format!("{key}.x"), x, case.dim)?;
                    if r > 0 && *t <= m.t[r - 1] {
                        return Err(invalid(format!("{key}.t"), "times must increase"));
                    }
                }
                if m.period.is_some() || m.height.is_some() || m.stroke.is_some() || m.depth.is_some() {
                    return Err(invalid(format!("{key}.kind"), "period/height/stroke/depth belong to kind = \"piston\""));
                }
            }
        }
        Ok(())
    }
}

impl WallBox {
    /// Finite corners of the case's dimension, max > min, open faces named as "+z" on the
    /// case's axes (a container only).
    fn validate(&self, key: &str, case: &Case) -> Result<(), CaseError> {
        components(&format!("{key}.min"), &self.min, case.dim)?;
        components(&format!("{key}.max"), &self.max, case.dim)?;
        if (0..case.dim).any(|k| self.max[k] <= self.min[k]) {
            return Err(invalid(format!("{key}.max"), "must exceed min on every axis"));
        }
        for f in &self.open {
            match face(f) {
                Some((axis, _)) if axis < case.dim => {}
                _ => return Err(invalid(format!("{key}.open"), format!("`{f}` is not a face: use \"-x\", \"+x\", \"-y\", \"+y\"{}", if case.dim == 3 { ", \"-z\", \"+z\"" } else { "" }))),
            }
        }
        if self.solid == BoxSolid::Inside && !self.open.is_empty() {
            return Err(invalid(format!("{key}.open"), "an obstacle (solid = \"inside\") has no open faces"));
        }
        Ok(())
    }
}
