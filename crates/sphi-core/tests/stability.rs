//! Short versions of the stability study (docs/THEORY.md, "Stability"); the full table is
//! `cargo run --release -p sphi-core --example stability`. Periodic 40×40 lattice, random
//! velocities 1e-3 c, linear EOS, no viscosity or diffusion, (5.20)/(5.21) with φ_n.

use sphi_core::params::Motion;
use sphi_core::stability::{run, Probe};
use sphi_core::KernelSpec;

fn probe(n: usize, nn: f64, steps: usize) -> Probe {
    let mut p = Probe::new(KernelSpec::Rational { p: 9 }, n, nn);
    p.steps = steps;
    p
}

#[test]
fn standard_sph_is_bounded_at_19_neighbours() {
    let o = run(&probe(0, 19.0, 600)).unwrap();
    assert!(o.bounded() && o.ke_ratio < 2.0, "{o:?}");
}

#[test]
fn third_order_diverges_at_19_neighbours() {
    let o = run(&probe(3, 19.0, 400)).unwrap();
    assert!(o.blew_up_at.is_some(), "{o:?}");
    assert!(o.blew_up_at.unwrap() < 300, "{o:?}");
}

/// N_n = 91, n = 1 grows; with frozen positions it does not (the growing mode is the
/// particles' motion, not the operators' spectrum or the integrator); moving the particles
/// with the smoothed velocity ũ removes it.
#[test]
fn first_order_growth_at_91_neighbours_is_positional() {
    let moving = run(&probe(1, 91.0, 800)).unwrap();
    assert!(moving.ke_ratio > 5.0 && moving.growth_rate > 0.02, "{moving:?}");
    let mut frozen = probe(1, 91.0, 800);
    frozen.motion = Motion::Frozen;
    let frozen = run(&frozen).unwrap();
    assert!(frozen.bounded() && frozen.ke_ratio < 1.5, "{frozen:?}");
    let mut smoothed = probe(1, 91.0, 800);
    smoothed.motion = Motion::Smoothed;
    let smoothed = run(&smoothed).unwrap();
    assert!(smoothed.bounded() && smoothed.ke_ratio < 1.5, "{smoothed:?}");
}
