//! Diagnostics sampled during a run: probes (point pressure, wall-averaged pressure, wave
//! gauges) and energies.

use crate::case::{Probe, ProbeKind};
use crate::particles::{Kind, Vector};
use crate::world::World;

/// Shepard-interpolated de-filtered pressure at x over fluid and boundary particles:
/// p(x) = Σ_j p_j w_h(x − x_j) dΩ_j / Σ_j w_h(x − x_j) dΩ_j; NaN where no particle is within
/// reach (the point is dry).
pub fn pressure_at(world: &World<2>, x: &Vector<2>) -> f64 {
    let pt = &world.particles;
    let h = world.params.h;
    let r = world.radius();
    let (mut num, mut den) = (0.0, 0.0);
    let mut fluid_weight = 0.0;
    for j in 0..pt.len() {
        if !(pt.kind[j].is_fluid() || pt.kind[j].is_boundary()) {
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
/// for a full support, 0 outside).
fn fluid_fraction(world: &World<2>, x: &Vector<2>) -> f64 {
    let pt = &world.particles;
    let h = world.params.h;
    let r = world.radius();
    let mut s = 0.0;
    for j in 0..pt.len() {
        if !pt.kind[j].is_fluid() {
            continue;
        }
        let d = world.periodic.displacement(x, &pt.pos[j]);
        let dn = d.norm();
        if dn < r {
            s += world.table.eval(dn / h).w / (h * h) * pt.mass[j] / pt.rho[j];
        }
    }
    s
}

/// Free-surface elevation at x: the highest y where the fluid fraction reaches ½, scanned
/// down from the top in steps of Δx/4 (so isolated splash particles above do not count
/// unless they form a full layer).
pub fn surface_elevation(world: &World<2>, x: f64, ytop: f64, ybottom: f64) -> f64 {
    let step = 0.25 * world.params.dx;
    let mut y = ytop;
    while y >= ybottom {
        if fluid_fraction(world, &Vector::<2>::new(x, y)) >= 0.5 {
            return y;
        }
        y -= step;
    }
    f64::NAN
}

/// The value of a probe now.
pub fn sample(world: &World<2>, probe: &Probe, domain_min: [f64; 2], domain_max: [f64; 2]) -> f64 {
    match probe.kind {
        ProbeKind::Point => {
            let a = probe.at.unwrap_or([0.0, 0.0]);
            pressure_at(world, &Vector::<2>::new(a[0], a[1]))
        }
        ProbeKind::Wall => {
            // average over 11 points of the segment; dry points count as zero (atmospheric) pressure
            let f = probe.from.unwrap_or([0.0, 0.0]);
            let t = probe.to.unwrap_or([0.0, 0.0]);
            let (a, b) = (Vector::<2>::new(f[0], f[1]), Vector::<2>::new(t[0], t[1]));
            let vals: Vec<f64> = (0..11).map(|k| pressure_at(world, &(a + (b - a) * (k as f64 / 10.0)))).collect();
            let wet: Vec<f64> = vals.into_iter().filter(|v| v.is_finite()).collect();
            if wet.is_empty() {
                0.0
            } else {
                wet.iter().sum::<f64>() / 11.0
            }
        }
        ProbeKind::Gauge => surface_elevation(world, probe.x.unwrap_or(0.0), domain_max[1], domain_min[1]),
    }
}
