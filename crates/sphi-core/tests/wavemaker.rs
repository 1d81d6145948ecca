//! The piston wavemaker and the flume (thesis 8.3): geometry, the force and work of the
//! paddle against hydrostatics and energy, and the power-balance identities of ch. 7.

use sphi_core::case::Case;
use sphi_core::diagnostics::power_balance;
use sphi_core::particles::Kind;
use sphi_core::setup::build;

fn wave_case(overrides: &[&str]) -> Case {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Case::from_toml_str(include_str!("../../../cases/wave.toml"), &o).unwrap()
}

#[test]
fn the_flume_is_filled_above_the_bed_and_right_of_the_piston() {
    let case = wave_case(&[]);
    let f = case.flume.clone().unwrap();
    let w = build::<2>(&case).unwrap();
    let p = &w.state.particles;
    let dx = case.particles.spacing;
    let mut n = 0;
    for i in 0..p.len() {
        let x = p.pos[i];
        match p.kind[i] {
            Kind::Fluid => {
                n += 1;
                assert!(x[1] > f.bed(x[0]) && x[1] < f.depth && x[0] > 0.0, "fluid particle at {x:?}");
            }
            // the piston's particles are behind its face, flagged with its motion's key
            Kind::MovingBoundary => assert!(x[0] < 0.0 && p.flag[i] == 1, "piston particle at {x:?}"),
            _ => {}
        }
    }
    // water area: 3 m × h0 of flat bed plus the triangle over the slope up to the shoreline
    let area = f.toe * f.depth + 0.5 * f.depth * f.depth / f.slope;
    assert!((n as f64 * dx * dx / area - 1.0).abs() < 0.01, "{n} particles for {area} m²");
    assert_eq!(w.wall.motions.len(), 1);
    assert!(w.state.particles.count(Kind::MovingBoundary) > 100);
    // the stroke summary.json reports is the one the piston moves with
    let (_, d, xi) = case.wave_design().unwrap();
    let (disp, _) = w.wall.motions[0].1.at(0.5 * d.period);
    assert!((disp[0] - d.stroke).abs() < 1e-12 && (d.stroke - 0.1299).abs() < 1e-3, "{}", d.stroke);
    assert_eq!(sphi_core::waves::wavemaker::breaker_class(xi.unwrap()), "plunging");
}

/// cases/wave_case2.toml (a stream-function paddle): the world's paddle moves between 0 and
/// the designed stroke, returns to its start after each period, and, as a cnoidal wave's
/// flux does, pushes forward for less than half the period (the crest is narrower than the
/// trough) and faster than it comes back.
#[test]
fn a_stream_function_piston_moves_with_its_design() {
    let case = Case::from_toml_str(include_str!("../../../cases/wave_case2.toml"), &["particles.spacing=0.02".to_string()]).unwrap();
    let (_, d, _) = case.wave_design().unwrap();
    let nl = d.nonlinear.expect("a stream-function design");
    assert!(d.stroke < 0.8 * nl.linear_stroke && nl.wavelength > d.wavelength, "{d:?}");
    let w = build::<2>(&case).unwrap();
    let m = &w.wall.motions[0].1;
    let n = 2700;
    let (mut lo, mut hi, mut forward, mut vmax, mut vmin) = (f64::INFINITY, f64::NEG_INFINITY, 0, 0.0f64, 0.0f64);
    for i in 0..n {
        let (x, v) = m.at(d.period * i as f64 / n as f64);
        lo = lo.min(x[0]);
        hi = hi.max(x[0]);
        forward += (v[0] > 0.0) as usize;
        vmax = vmax.max(v[0]);
        vmin = vmin.min(v[0]);
        assert!(x[1].abs() < 1e-15);
    }
    assert!(lo > -1e-12 && (hi - d.stroke).abs() < 1e-6, "{lo} {hi} {}", d.stroke);
    assert!((m.at(3.0 * d.period).0[0] - m.at(0.0).0[0]).abs() < 1e-10);
    assert!(forward < n * 2 / 5 && vmax > 2.0 * vmin.abs(), "forward {forward}/{n}, {vmax} {vmin}");
}

#[test]
fn a_breaker_bump_raises_the_bed_and_displaces_water() {
    let plain = build::<2>(&wave_case(&["particles.spacing=0.02"])).unwrap();
    let case = wave_case(&["particles.spacing=0.02", "flume.breaker={x = 2.0, height = 0.06, width = 0.6}"]);
    let f = case.flume.clone().unwrap();
    assert!((f.bed(2.0) - 0.06).abs() < 1e-12 && f.bed(1.7) < 1e-12 && f.bed(2.3) < 1e-12);
    let bump = build::<2>(&case).unwrap();
    let p = &bump.state.particles;
    assert!((0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).all(|i| p.pos[i][1] > f.bed(p.pos[i][0])));
    // cos² bump: area height · width / 2 = 0.018 m² = 45 particles at dx = 0.02
    let lost = plain.state.particles.count(Kind::Fluid) as f64 - p.count(Kind::Fluid) as f64;
    assert!((lost - 45.0).abs() <= 6.0, "{lost}");
}

/// A piston in a short tank, pushed slowly: the water's force on it starts at the
/// hydrostatic thrust, and the work it does is the water's gain of kinetic plus potential
/// energy (what is not dissipated).
#[test]
fn paddle_force_and_work_balance_the_water() {
    let text = r#"
        [domain]
        min = [-0.1, -0.05]
        max = [0.7, 0.3]
        [particles]
        spacing = 0.01
        [[fluid]]
        min = [0.0, 0.0]
        max = [0.6, 0.1]
        trim = true
        [[wall]]
        points = [[0.0, 0.25], [0.0, -0.03]]
        solid = "right"
        [wall.motion]
        kind = "piston"
        period = 1.0
        stroke = 0.04
        depth = 0.1
        [[wall]]
        points = [[-0.08, 0.0], [0.6, 0.0], [0.6, 0.25]]
        [physics]
        c = 10.0
        [sph]
        kernel = "wendland-c2"
        neighbours = 21
        [pressure]
        model = "tait"
        delta = 0.1
        [boundary]
        ks = 1.0e4
        [time]
        end = 1.0
        cfl = 0.25
    "#;
    let case = Case::from_toml_str(text, &[]).unwrap();
    let mut w = build::<2>(&case).unwrap();
    w.evaluate();
    let thrust: f64 = w.rates.momentum.iter().map(|m| m.paddle_force[0]).sum();
    let hydro = 0.5 * 1000.0 * 9.81 * 0.1 * 0.1;
    assert!((thrust / hydro - 1.0).abs() < 0.1, "thrust {thrust} N/m vs ρgh²/2 = {hydro}");
    let e0 = w.kinetic_energy() + w.potential_energy();
    while w.state.clock.time < 0.3 {
        w.step().unwrap();
    }
    let de = w.kinetic_energy() + w.potential_energy() - e0;
    assert!(w.state.works.paddle > 1.0, "{} J/m", w.state.works.paddle);
    assert!((de / w.state.works.paddle - 1.0).abs() < 0.05, "ΔE = {de} J/m, paddle work {} J/m", w.state.works.paddle);
}

/// (7.25)–(7.26) over a body without boundaries (a periodic box) vanish: the pair terms are
/// symmetric weights times the antisymmetric ∇φ_ij. Over part of the body (ψ) they do not.
#[test]
fn stress_powers_cancel_inside_a_body() {
    let text = r#"
        [domain]
        min = [0.0, 0.0]
        max = [0.2, 0.2]
        periodic = [true, true]
        [particles]
        spacing = 0.01
        [[fluid]]
        min = [0.0, 0.0]
        max = [0.2, 0.2]
        initial_pressure = "zero"
        [physics]
        c = 10.0
        nu = 1e-3
        gravity = [0.0, 0.0]
        [sph]
        kernel = "wendland-c4"
        order = 1
        neighbours = 40
        [time]
        end = 1.0
    "#;
    let case = Case::from_toml_str(text, &[]).unwrap();
    let mut w = build::<2>(&case).unwrap();
    let tau = 2.0 * std::f64::consts::PI / 0.2;
    for i in 0..w.state.particles.len() {
        let x = w.state.particles.pos[i];
        w.state.particles.vel[i] = sphi_core::particles::Vector::<2>::new(1.0 + (tau * x[1]).sin(), 0.5 * (tau * x[0]).cos());
        w.state.particles.p[i] = 50.0 + 100.0 * (tau * x[0]).cos();
        w.state.particles.psi[i] = x[0] < 0.1;
    }
    w.evaluate();
    let all = power_balance(&w, false);
    let half = power_balance(&w, true);
    // the half x < 0.1: p u_x = 150 W/m² flows in across x = 0 and −50 out across x = 0.1,
    // each over 0.2 m: P_nf = 40 W/m (to the discretisation error)
    assert!((half.normal / 40.0 - 1.0).abs() < 0.05, "{half:?}");
    let scale = half.normal.abs() + half.rotation.abs();
    assert!(all.normal.abs() < 1e-12 * scale, "{all:?}");
    assert!(all.viscous.abs() < 1e-12 * scale, "{all:?}");
    // no gravity: P_bf = 0; the enstrophy power is negative definite
    assert_eq!(all.body, 0.0);
    assert!(all.enstrophy < 0.0);
}

/// A wave gauge on still water reads the still depth, and follows a lift of the water
/// smaller than the scan step Δx/4 (the ½ crossing is interpolated).
#[test]
fn gauges_read_the_still_water_level_and_follow_small_changes() {
    let case = wave_case(&[]);
    let mut w = build::<2>(&case).unwrap();
    w.evaluate();
    let (lo, hi) = (case.domain.min[1], case.domain.max[1]);
    let dx = case.particles.spacing;
    let eta = |w: &sphi_core::world::World<2>, x: f64| sphi_core::diagnostics::surface_elevation(w, x, hi, lo);
    for x in [0.5, 1.2, 2.45] {
        assert!((eta(&w, x) - 0.2).abs() < 0.1 * dx, "x = {x}: {}", eta(&w, x));
    }
    let before = eta(&w, 1.2);
    for i in 0..w.state.particles.len() {
        if w.state.particles.kind[i] == Kind::Fluid {
            w.state.particles.pos[i][1] += 0.1 * dx;
        }
    }
    w.evaluate();
    let lift = eta(&w, 1.2) - before;
    assert!((lift / (0.1 * dx) - 1.0).abs() < 0.1, "lift {lift} for {}", 0.1 * dx);
}
