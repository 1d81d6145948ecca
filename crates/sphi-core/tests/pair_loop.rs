//! The DIT's pair loop evaluates each pair of fluid particles in one block once, for both
//! sides (`passes::dit::run`). It must keep the gather's bits: every rate the same whatever
//! the block's length (a block of 1 is the gather: every pair is then taken from each side
//! in its list's order) and the number of threads, for every kind of pass the shipped
//! methods run (fused, pass A and B apart, the pre-passes of the density gradients and the
//! de-filtered viscous term, walls, a paddle, periodic axes, the FIT's φ_1 with either
//! surface-fallback pair rule). The particle shift and δ+'s free-surface detection run the
//! same loop (`passes::pair_loop::run`) and must keep the gather's state the same way.

use sphi_core::case::Case;
use sphi_core::world::World;

fn world(file: &str, set: &[&str]) -> World<2> {
    let path = format!("{}/../../cases/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let case = Case::from_toml_str(&text, &set).unwrap_or_else(|e| panic!("{file} {set:?}: {e}"));
    sphi_core::setup::build::<2>(&case).unwrap_or_else(|e| panic!("{file} {set:?}: {e}"))
}

/// Every rate of an evaluation at the world's state, to the bit (Debug prints an f64 so that
/// it reads back to the same bits, and −0 as −0).
fn rates(w: &mut World<2>, block: usize, threads: usize) -> String {
    w.pair_block = block;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| w.evaluate());
    format!("{:?}", w.rates)
}

#[test]
fn the_pair_loop_s_blocks_leave_every_rate_bit_for_bit() {
    let runs: &[(&str, &[&str])] = &[
        // fused pass: δ-SPH with the hydrostatic correction, artificial viscosity, walls
        ("bench_dambreak.toml", &["particles.spacing=0.03"]),
        // a moving paddle (its force and power from the pairs), a sloping bed
        ("wave.toml", &["particles.spacing=0.04"]),
        // periodic axes, pass A and B apart, Morris's term de-filtered, the gradient correction
        ("taylor_green.toml", &["particles.spacing=0.05"]),
        // SPH-i n = 1: the FIT, φ_1, the pressure equation, δ+ shifting
        ("dambreak.toml", &["particles.spacing=0.04", "sph.scheme=sph-i"]),
        // φ_1 with the particle's own surface-fallback weight: the pair's two sides differ
        ("dambreak.toml", &["particles.spacing=0.04", "sph.order=1", "sph.surface_fallback=0.9", "sph.surface_fallback_pair=particle"]),
        // Antuono et al.'s δ-SPH: the density gradients' pre-pass
        ("dambreak.toml", &["particles.spacing=0.04", "pressure.delta_gradients=true"]),
    ];
    for (file, set) in runs {
        let mut w = world(file, set);
        for _ in 0..20 {
            w.step().unwrap_or_else(|e| panic!("{file} {set:?}: {e}"));
        }
        let n = w.particles().len();
        let gather = rates(&mut w, 1, 1);
        for (block, threads) in [(1, 2), (3, 1), (64, 2), (sphi_core::passes::dit::BLOCK, 1), (sphi_core::passes::dit::BLOCK, 2), (n + 1, 1)] {
            let got = rates(&mut w, block, threads);
            assert!(got == gather, "{file} {set:?}: blocks of {block}, {threads} threads differ from the gather");
        }
        // the evaluation is not trivial: some particle accelerates, some density changes
        assert!(w.rates.momentum.iter().any(|r| r.acc.norm() > 0.0) && w.rates.continuity.iter().any(|r| r.drho != 0.0), "{file} {set:?}");
    }
}

/// The state after `steps` steps with the pair loop's blocks of `block` on `threads` threads.
fn state_after(file: &str, set: &[&str], steps: usize, block: usize, threads: usize) -> String {
    let mut w = world(file, set);
    w.pair_block = block;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        for _ in 0..steps {
            w.step().unwrap_or_else(|e| panic!("{file} {set:?}: {e}"));
        }
    });
    format!("{:?}", w.particles())
}

#[test]
fn the_shift_and_the_free_surface_detection_keep_the_gather_s_state_bit_for_bit() {
    let runs: &[(&str, &[&str])] = &[
        // shifting at the fluid's largest |u| on periodic axes, with the Taylor steps
        ("taylor_green.toml", &["particles.spacing=0.05"]),
        // δ+: the free surface and its vicinity, walls, the shift at each particle's |u|
        ("dambreak.toml", &["particles.spacing=0.04", "sph.scheme=sph-i"]),
        // δ+ with the volume relaxation on a periodic axis, a bed
        ("periodic_wave.toml", &["particles.spacing=0.05"]),
    ];
    for (file, set) in runs {
        let gather = state_after(file, set, 10, 1, 1);
        for (block, threads) in [(3, 1), (64, 2), (sphi_core::passes::pair_loop::BLOCK, 2)] {
            assert!(state_after(file, set, 10, block, threads) == gather, "{file} {set:?}: blocks of {block}, {threads} threads differ from the gather");
        }
        // the shift moved the particles: without it the state differs
        let mut unshifted = set.to_vec();
        unshifted.push("sph.shifting=0");
        // a δ+ key the periodic wave and the dam break set: it needs the shift
        unshifted.push("sph.shifting_volume_relaxation=0");
        assert!(state_after(file, &unshifted, 10, 1, 1) != gather, "{file} {set:?}: the shift did nothing");
    }
}
