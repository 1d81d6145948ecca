//! How far two water bodies have mixed, and the tilt of their interface (thesis 8.4).

use crate::particles::Vector;
use crate::world::World;

/// How far two water bodies flagged +1 and −1 have mixed (thesis 8.4).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mixing {
    /// M = Σ_cells n_c H(c_c) / (N ln 2) over square cells of the fluid, H(c) = −c ln c −
    /// (1 − c) ln(1 − c) the mixing entropy of the fraction c of +1 particles in the cell:
    /// 0 when every cell holds one body, 1 when every cell holds both in equal parts
    pub measure: f64,
    /// per fluid particle: 1 if a fluid particle of the other flag is within the kernel
    /// support (the interface), else 0
    pub interface: Vec<i32>,
    /// the interface's mean angle from the vertical (degrees) along its length, away from
    /// the walls: positive when the interface leans downstream (its upper end at larger x,
    /// the reservoir water over the bed water), 90 where the reservoir water lies flat on the
    /// bed water; NaN without such particles. See [`mixing`]
    pub tilt_deg: f64,
    /// number of particles marked 1 in [`Mixing::interface`]
    pub interface_particles: usize,
}

/// The mixing diagnostics of the fluid particles flagged ±1 (others are ignored), with
/// mixing cells of side `cell`, at the state of the last [`World::evaluate`] (its neighbour
/// lists; before the first, only the measure).
///
/// The tilt is measured from the colour field c (1 on the +1 body, 0 on the −1 body): at
/// each interface particle i the gradient of c, corrected so that it is exact for linear
/// fields at truncated supports (the bed, the free surface),
///   ∇c_i = M_i⁻¹ Σ_j (c_j − c_i) ∇_i w_ij dΩ_j,  M_i = Σ_j ∇_i w_ij ⊗ (r_j − r_i) dΩ_j,
/// gives the interface normal m = −∇c (from the +1 body into the −1 body) and its local angle
/// from the vertical θ_i = atan2(−m_y, m_x): 0 for a vertical interface with the +1 body
/// upstream, θ for a straight interface leaning downstream by θ, 90° where +1 lies on top of
/// −1. Weighting by |∇c_i| dΩ_i (their sum is the interface length, ∫|∇c| dA) makes the tilt
/// the mean of θ along the interface. It counts the interface between particles away from
/// the walls only (i and a partner of the other flag without a boundary particle within
/// their supports): in the deep-bed runs the bed keeps a film of bed water one or two
/// particles thick under the advancing reservoir water, whose flat interface would otherwise
/// dominate the mean (docs/THEORY.md, "Gates and mixing"). A sum of the normals
/// instead (the mean normal) would give the chord from the interface's lowest to its highest
/// end, which a thin layer riding on top dominates.
pub fn mixing<const D: usize>(world: &World<D>, cell: f64) -> Mixing {
    let pt = &world.state.particles;
    let body = |i: usize| pt.kind[i].is_fluid() && (pt.flag[i] == 1 || pt.flag[i] == -1);
    let mut out = Mixing { interface: vec![0; pt.len()], ..Default::default() };
    // the interface and the tilt read the neighbour lists and the packed state of the last
    // evaluation: none yet, none of them
    let evaluated = world.packed().len() == pt.len();
    for i in (0..pt.len()).filter(|_| evaluated) {
        if body(i) && world.neighbours.of(i).iter().any(|&j| body(j as usize) && pt.flag[j as usize] != pt.flag[i]) {
            out.interface[i] = 1;
            out.interface_particles += 1;
        }
    }
    let ctx = world.pair_kernel();
    let colour = |i: usize| if pt.flag[i] == 1 { 1.0 } else { 0.0 };
    let (mut sum_theta, mut length) = (0.0, 0.0);
    // away from the walls: no boundary particle within the support; an interface particle
    // counts if it and one of its partners of the other flag are
    let free = |i: usize| !world.neighbours.of(i).iter().any(|&j| !pt.kind[j as usize].is_fluid());
    let counts = |i: usize| {
        free(i) && world.neighbours.of(i).iter().any(|&j| body(j as usize) && pt.flag[j as usize] != pt.flag[i] && free(j as usize))
    };
    for i in (0..pt.len()).filter(|&i| out.interface[i] == 1 && counts(i)) {
        let (mut g, mut m) = (Vector::<D>::zeros(), crate::passes::rates::Matrix::<D>::zeros());
        for &j in world.neighbours.of(i) {
            let j = j as usize;
            if !body(j) {
                continue;
            }
            let q = ctx.pair(i, j);
            g += q.gw * ((colour(j) - colour(i)) * q.vol);
            m -= q.gw * q.dx.transpose() * q.vol; // dx = r_i − r_j
        }
        let Some(grad) = m.try_inverse().map(|mi| mi * g) else { continue };
        let w = grad.norm() * world.packed()[i].vol;
        if w > 0.0 && w.is_finite() {
            sum_theta += w * grad[1].atan2(-grad[0]).to_degrees(); // atan2(−m_y, m_x), m = −∇c
            length += w;
        }
    }
    out.tilt_deg = if length > 0.0 { sum_theta / length } else { f64::NAN };
    // cells: sort the particles' (cell, flag) keys and count runs
    let mut keys: Vec<(i64, i64, bool)> = (0..pt.len())
        .filter(|&i| body(i))
        .map(|i| ((pt.pos[i][0] / cell).floor() as i64, (pt.pos[i][1] / cell).floor() as i64, pt.flag[i] == 1))
        .collect();
    keys.sort_unstable();
    let total = keys.len();
    let mut k = 0;
    let mut acc = 0.0;
    while k < total {
        let (cx, cy) = (keys[k].0, keys[k].1);
        let mut m = k;
        let mut plus = 0usize;
        while m < total && keys[m].0 == cx && keys[m].1 == cy {
            plus += keys[m].2 as usize;
            m += 1;
        }
        let nc = (m - k) as f64;
        let c = plus as f64 / nc;
        let h = |c: f64| if c <= 0.0 || c >= 1.0 { 0.0 } else { -c * c.ln() - (1.0 - c) * (1.0 - c).ln() };
        acc += nc * h(c);
        k = m;
    }
    out.measure = if total > 0 { acc / (total as f64 * std::f64::consts::LN_2) } else { 0.0 };
    out
}

#[cfg(test)]
mod tests {
    //! The tilt of interfaces whose angle is known by construction, drawn into a wall-free
    //! square lattice (no boundary particles: the whole interface counts). The reference is
    //! the angle the flags were drawn with, not another implementation of the sums.
    use super::*;
    use crate::filters::kernel::KernelSpec;
    use crate::setup::lattice::{periodic_box, quiet_case, smoothing_length, table};

    const N: usize = 64;
    const DX: f64 = 0.01;

    /// A 0.64 m × 0.64 m lattice of fluid at rest (64 × 64 particles, Wendland C2,
    /// N_n = 21, not periodic), each particle flagged by `flag(x, y)`, evaluated once (the
    /// neighbour lists and volumes the diagnostic reads).
    fn lattice(flag: impl Fn(f64, f64) -> i32) -> World<2> {
        let h = smoothing_length(21.0, DX);
        let mut w = periodic_box(N, N, DX, &quiet_case(DX, 10.0), h, table(&KernelSpec::WendlandC2, 2, 0).unwrap(), [false, false]);
        for i in 0..w.state.particles.len() {
            let [x, y] = [w.state.particles.pos[i][0], w.state.particles.pos[i][1]];
            w.state.particles.flag[i] = flag(x, y);
        }
        w.evaluate();
        w
    }

    /// +1 on the upstream side of the straight line through (x0, y0) whose upper end leans
    /// downstream by `deg` from the vertical, −1 on the other side: its tilt is `deg`.
    fn leaning(deg: f64, x0: f64, y0: f64) -> World<2> {
        let (s, c) = deg.to_radians().sin_cos();
        lattice(move |x, y| if -(x - x0) * c + (y - y0) * s > 0.0 { 1 } else { -1 })
    }

    #[test]
    fn the_tilt_of_a_straight_interface_is_the_angle_it_was_drawn_at() {
        // the lattice draws the line as a staircase: its mean angle is the line's within
        // 1.6° (measured: worst −10° through (0.32, 0.32), −11.57°), through three offsets
        // of the line against the lattice
        for (x0, y0) in [(0.32, 0.32), (0.3213, 0.3187), (0.3231, 0.3249)] {
            for deg in [-60.0, -30.0, -10.0, 5.0, 20.0, 37.0, 45.0, 70.0] {
                let m = mixing(&leaning(deg, x0, y0), 4.0 * DX);
                assert!((m.tilt_deg - deg).abs() < 2.0, "{deg}° through ({x0}, {y0}): measured {}", m.tilt_deg);
                // both sides of a line 0.64–0.91 m long, a support (2.6 Δx) deep each
                assert!(m.interface_particles > 250 && m.interface_particles < 400, "{}", m.interface_particles);
            }
            // the lattice's mirror symmetry makes these exact: vertical with the +1 body
            // upstream, +1 lying on −1, +1 under −1
            for deg in [0.0, 90.0, -90.0] {
                let m = mixing(&leaning(deg, x0, y0), 4.0 * DX);
                assert!((m.tilt_deg - deg).abs() < 1e-9, "{deg}° through ({x0}, {y0}): measured {}", m.tilt_deg);
            }
        }
    }

    #[test]
    fn the_tilt_is_the_mean_angle_along_the_interface() {
        // +1 everywhere but the lower right corner x > 0.48, y < 0.48: a vertical interface
        // 0.48 m long (0°) and a flat one 0.16 m long (90°), so the length-weighted mean is
        // 90 × 0.16/0.64 = 22.5° (measured 22.37°). The mean normal (the chord from one end
        // to the other) would give atan(0.16/0.48) = 18.4°.
        let m = mixing(&lattice(|x, y| if x < 0.48 || y > 0.48 { 1 } else { -1 }), 4.0 * DX);
        assert!((m.tilt_deg - 22.5).abs() < 1.0, "{}", m.tilt_deg);
        // one body only: no interface, no tilt, no mixing
        let one = mixing(&lattice(|_, _| -1), 4.0 * DX);
        assert!(one.tilt_deg.is_nan() && one.interface_particles == 0 && one.measure == 0.0);
    }
}
