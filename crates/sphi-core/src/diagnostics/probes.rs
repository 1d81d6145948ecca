//! Probes: point pressure, wall-averaged pressure, wave gauges and the surge front.

use crate::case::{Probe, ProbeKind};
use crate::particles::{Kind, Vector};
use crate::world::World;

/// Shepard-interpolated de-filtered pressure at x over fluid and boundary particles:
/// p(x) = Σ_j p_j w_h(x − x_j) dΩ_j / Σ_j w_h(x − x_j) dΩ_j; NaN where no particle is within
/// reach (the point is dry). Boundary particles count only when they carry the fluid's
/// pressure (`boundary.pressure = "extrapolated"`): with "none" their p = 0 is a convention,
/// not a pressure, and would pull the reading towards zero next to a wall.
pub fn pressure_at<const D: usize>(world: &World<D>, x: &Vector<D>) -> f64 {
    let pt = &world.state.particles;
    let h = world.scheme.h;
    let r = world.radius();
    let walls_carry_pressure = world.wall.pressure == crate::case::WallPressure::Extrapolated;
    let (mut num, mut den) = (0.0, 0.0);
    let mut fluid_weight = 0.0;
    for j in 0..pt.len() {
        if !(pt.kind[j].is_fluid() || (walls_carry_pressure && pt.kind[j].is_boundary())) {
            continue;
        }
        let d = world.periodic.displacement(x, &pt.pos[j]);
        let dn = d.norm();
        if dn >= r {
            continue;
        }
        let w = world.table.eval(dn / h).w * pt.mass[j] / pt.rho[j];
        num += pt.p[j] * w;
        den += w;
        if pt.kind[j] == Kind::Fluid {
            fluid_weight += w;
        }
    }
    if fluid_weight <= 0.0 || den <= 0.0 {
        f64::NAN
    } else {
        num / den
    }
}

/// Fluid "fraction" Σ_fluid w_h(x − x_j) dΩ_j normalised by h^{−ν} (≈ 1 inside the fluid
/// for a full support, 0 outside), over the candidate particles `js` in increasing order
/// (the sum over all particles when the candidates hold every one within reach).
fn fluid_fraction<const D: usize>(world: &World<D>, x: &Vector<D>, js: impl Iterator<Item = usize>) -> f64 {
    let pt = &world.state.particles;
    let h = world.scheme.h;
    let r = world.radius();
    let mut s = 0.0;
    for j in js {
        if !pt.kind[j].is_fluid() {
            continue;
        }
        let d = world.periodic.displacement(x, &pt.pos[j]);
        let dn = d.norm();
        if dn < r {
            s += world.table.eval(dn / h).w / crate::setup::cell_mass::<D>(1.0, h) * pt.mass[j] / pt.rho[j];
        }
    }
    s
}

/// Free-surface elevation at x (2D): the highest y where the fluid fraction reaches ½, scanned
/// down from the top in steps of Δx/4 (so isolated splash particles above do not count
/// unless they form a full layer) and interpolated linearly within the last step.
pub fn surface_elevation<const D: usize>(world: &World<D>, x: f64, ytop: f64, ybottom: f64) -> f64 {
    surface_elevation_at(world, &[x], ytop, ybottom)
}

/// [`surface_elevation`] on the vertical line through the horizontal position `at` (x in
/// 2D, (x, y) in 3D; the vertical is the last axis).
pub fn surface_elevation_at<const D: usize>(world: &World<D>, at: &[f64], ytop: f64, ybottom: f64) -> f64 {
    let step = 0.25 * world.scheme.dx;
    let up = D - 1;
    let point = |y: f64| Vector::<D>::from_fn(|a, _| if a == up { y } else { at.get(a).copied().unwrap_or(0.0) });
    // the fluid particles within reach of the vertical line: the scan's samples see no
    // others (a column instead of every particle at each of the samples)
    let r = world.radius();
    let pt = &world.state.particles;
    let column: Vec<usize> = (0..pt.len())
        .filter(|&j| {
            pt.kind[j].is_fluid() && {
                let d = world.periodic.displacement(&point(pt.pos[j][up]), &pt.pos[j]);
                if up == 1 {
                    d[0].abs() < r
                } else {
                    (0..up).map(|a| d[a] * d[a]).sum::<f64>() < r * r
                }
            }
        })
        .collect();
    let mut y = ytop;
    let mut above = 0.0;
    while y >= ybottom {
        let f = fluid_fraction(world, &point(y), column.iter().copied());
        if f >= 0.5 {
            // the ½ crossing between this sample and the one above, linearly: the
            // elevation then varies continuously with the particles, not in steps of Δx/4
            return if y < ytop && f > above { y + step * (f - 0.5) / (f - above) } else { y };
        }
        above = f;
        y -= step;
    }
    f64::NAN
}

/// The value of a probe now.
pub fn sample<const D: usize>(world: &World<D>, probe: &Probe, domain_min: &[f64], domain_max: &[f64]) -> f64 {
    let at = |v: &Option<Vec<f64>>| v.as_deref().map_or(Vector::<D>::zeros(), crate::scheme::vector::<D>);
    match probe.kind {
        ProbeKind::Point => pressure_at(world, &at(&probe.at)),
        ProbeKind::Wall if D == 3 => {
            // a rectangle: 11 × 11 points between opposite corners along the two axes in
            // which they differ; dry points count as zero (atmospheric) pressure
            let (a, b) = (at(&probe.from), at(&probe.to));
            let axes: Vec<usize> = (0..D).filter(|&k| a[k] != b[k]).collect();
            let (u, v) = (axes.first().copied().unwrap_or(0), axes.get(1).copied().unwrap_or(0));
            let mut sum = 0.0;
            for i in 0..11 {
                for j in 0..11 {
                    let mut x = a;
                    x[u] = a[u] + (b[u] - a[u]) * (i as f64 / 10.0);
                    x[v] = a[v] + (b[v] - a[v]) * (j as f64 / 10.0);
                    let p = pressure_at(world, &x);
                    if p.is_finite() {
                        sum += p;
                    }
                }
            }
            sum / 121.0
        }
        ProbeKind::Wall => {
            // average over 11 points of the segment; dry points count as zero (atmospheric) pressure
            let (a, b) = (at(&probe.from), at(&probe.to));
            let vals: Vec<f64> = (0..11).map(|k| pressure_at(world, &(a + (b - a) * (k as f64 / 10.0)))).collect();
            let wet: Vec<f64> = vals.into_iter().filter(|v| v.is_finite()).collect();
            if wet.is_empty() {
                0.0
            } else {
                wet.iter().sum::<f64>() / 11.0
            }
        }
        ProbeKind::Gauge if D == 3 => surface_elevation_at(world, probe.at.as_deref().unwrap_or(&[0.0, 0.0]), domain_max[D - 1], domain_min[D - 1]),
        ProbeKind::Gauge => surface_elevation(world, probe.x.unwrap_or(0.0), domain_max[1], domain_min[1]),
        ProbeKind::Front => front(world, probe.x),
    }
}

/// The surge front: the largest x of the fluid body that contains `start` (default the
/// leftmost fluid particle), where the body is the run of fluid particles, sorted by x,
/// with no gap wider than 2Δx between neighbours in x. A splash droplet ahead of the front
/// is more than 2Δx away and does not count; a jet still attached to the body does.
/// NaN without fluid.
pub fn front<const D: usize>(world: &World<D>, start: Option<f64>) -> f64 {
    let pt = &world.state.particles;
    let mut xs: Vec<f64> = (0..pt.len()).filter(|&i| pt.kind[i].is_fluid()).map(|i| pt.pos[i][0]).collect();
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    let gap = 2.0 * world.scheme.dx;
    // the body's part left of `start` does not matter, but `start` must lie in it
    let mut k = match start {
        Some(x0) => xs.partition_point(|&x| x < x0).min(xs.len() - 1),
        None => 0,
    };
    while k + 1 < xs.len() && xs[k + 1] - xs[k] <= gap {
        k += 1;
    }
    xs[k]
}

