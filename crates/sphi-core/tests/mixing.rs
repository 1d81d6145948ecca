//! The mixing diagnostics of two water bodies (thesis 8.4) on interfaces drawn into the
//! wet bed of a case: the tilt of straight interfaces at known angles, the flat interface of
//! reservoir water lying on bed water, the height limit, and the mixing measure's limits.

use sphi_core::case::Case;
use sphi_core::diagnostics::mixing;
use sphi_core::particles::Kind;
use sphi_core::setup::build;
use sphi_core::world::World;

/// The d = 0.07 m wet bed (2.48 m × 0.07 m of water on a bed at y = 0, 17 layers at
/// Δx = 0.004), the reservoir's particles unflagged, each bed particle flagged by `flag`.
fn bed(flag: impl Fn(f64, f64) -> i32) -> World<2> {
    let case = Case::from_toml_str(include_str!("../../../cases/wetbed_d070.toml"), &[]).unwrap();
    let mut w = build::<2>(&case).unwrap();
    w.evaluate();
    let p = &mut w.state.particles;
    for i in 0..p.len() {
        if p.kind[i] == Kind::Fluid {
            let [x, y] = [p.pos[i][0], p.pos[i][1]];
            p.flag[i] = if x < 0.39 { 0 } else { flag(x, y) };
        }
    }
    w
}

/// +1 upstream of a straight line through (x0, 0.035) leaning downstream by `deg` from the
/// vertical, −1 downstream of it.
fn leaning(deg: f64, x0: f64) -> World<2> {
    let (s, c) = deg.to_radians().sin_cos();
    bed(move |x, y| if -(x - x0) * c + (y - 0.035) * s > 0.0 { 1 } else { -1 })
}

#[test]
fn the_tilt_of_a_straight_interface_is_its_angle_from_the_vertical() {
    // the lattice draws the line as a staircase through 17 layers: the mean angle of its
    // steps is within a few degrees of the line's (measured: 3.7° off at 20°, < 1° mostly)
    for x0 in [1.2, 1.2013, 1.2031] {
        for deg in [-30.0, -10.0, 0.0, 20.0, 45.0, 70.0] {
            let m = mixing(&leaning(deg, x0), 0.016);
            assert!((m.tilt_deg - deg).abs() < 4.0, "{deg}° through x = {x0}: measured {}", m.tilt_deg);
            assert!(m.interface_particles > 50, "{}", m.interface_particles);
        }
    }
}

#[test]
fn reservoir_water_lying_on_bed_water_is_a_tilt_of_90_degrees() {
    // a layer of +1 on top of −1 from x = 0.8 m on, the two side by side before it
    let w = bed(|x, y| if x < 0.8 || y > 0.04 { 1 } else { -1 });
    let all = mixing(&w, 0.016);
    // the flat part is 2.08 m long, the vertical part 0.04 m: the length-weighted mean is
    // within a few degrees of 90
    assert!(all.tilt_deg > 80.0 && all.tilt_deg < 95.0, "{}", all.tilt_deg);
    // one body only: no interface to measure
    let one = mixing(&bed(|_, _| 1), 0.016);
    assert!(one.tilt_deg.is_nan() && one.interface_particles == 0 && one.measure == 0.0);
}

#[test]
fn a_film_of_bed_water_on_the_bed_does_not_count_for_the_tilt() {
    // the bodies side by side at x = 1.2, and a film of bed water two particles thick (the
    // lattice's rows y = 0 and 0.004) reaching 0.2 m upstream under the reservoir water (what
    // the bed keeps of it in the deep-bed runs): the film is within a support of the bed, so
    // only the vertical interface counts
    let w = bed(|x, y| if x < 1.2 && !(x > 1.0 && y < 0.006) { 1 } else { -1 });
    let m = mixing(&w, 0.016);
    assert!(m.tilt_deg.abs() < 5.0, "{}", m.tilt_deg);
    // a layer of reservoir water riding on the bed water away from the walls counts
    let riding = bed(|x, y| if x < 1.2 || (x < 1.4 && y > 0.058) { 1 } else { -1 });
    let m = mixing(&riding, 0.016);
    assert!(m.tilt_deg.abs() > 30.0, "{}", m.tilt_deg);
}

#[test]
fn the_mixing_measure_is_zero_for_separate_bodies_and_one_for_a_fine_mix() {
    // x = 1.21 cuts a column of cells (1.2 would run along cell edges: M = 0 exactly)
    let separate = mixing(&leaning(0.0, 1.21), 0.016);
    // only the cells the interface cuts hold both: 5 of the 26,000 particles' cells
    assert!(separate.measure > 0.0 && separate.measure < 0.05, "{}", separate.measure);
    // a checkerboard of single particles: every cell half and half
    let fine = bed(|x, y| if ((x / 0.004).floor() as i64 + (y / 0.004).floor() as i64) % 2 == 0 { 1 } else { -1 });
    let m = mixing(&fine, 0.016);
    assert!(m.measure > 0.95, "{}", m.measure);
    let flagged = (0..fine.state.particles.len()).filter(|&i| fine.state.particles.flag[i] != 0 && fine.state.particles.kind[i] == Kind::Fluid).count();
    assert_eq!(m.interface_particles, flagged);
}

#[test]
fn before_the_first_evaluation_there_is_only_the_measure() {
    // no neighbour lists yet: no interface, no tilt (and no panic); the cells need none
    let case = Case::from_toml_str(include_str!("../../../cases/wetbed_d070.toml"), &[]).unwrap();
    let mut w = build::<2>(&case).unwrap();
    for i in 0..w.state.particles.len() {
        let x = w.state.particles.pos[i][0];
        if w.state.particles.kind[i] == Kind::Fluid && x > 0.39 {
            w.state.particles.flag[i] = if x < 1.21 { 1 } else { -1 };
        }
    }
    let m = mixing(&w, 0.016);
    assert!(m.tilt_deg.is_nan() && m.interface_particles == 0 && m.measure > 0.0);
}
