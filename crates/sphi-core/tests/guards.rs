//! The guards after every step (issue 9, item 3): escaped particles, particles with too
//! few neighbours and particles whose density leaves `guards.density_range` are removed and
//! counted or stop the run, naming the particle; a non-finite field stops the run with the
//! world back at the last good state.

use sphi_core::case::Case;
use sphi_core::case::GuardAction;
use sphi_core::particles::{Kind, Vector};
use sphi_core::time::{Guard, SolverError};
use sphi_core::world::World;

/// A 10 × 10 block falling freely (no walls) in a box whose floor is 2 cm below it.
fn falling(extra: &str) -> World<2> {
    let text = format!(
        r#"
[domain]
min = [0.0, 0.0]
max = [0.2, 0.2]
[particles]
spacing = 0.01
[[fluid]]
min = [0.05, 0.02]
max = [0.15, 0.12]
[physics]
c = 20.0
[sph]
kernel = "wendland-c2"
neighbours = 21
[pressure]
model = "tait"
[time]
end = 1.0
{extra}
"#
    );
    let case = Case::from_toml_str(&text, &[]).unwrap();
    sphi_core::setup::build::<2>(&case).unwrap()
}

fn fluid(w: &World<2>) -> usize {
    w.state.particles.count(Kind::Fluid)
}

/// The guards' counters: escaped, too few neighbours, density out.
fn counts(w: &World<2>) -> [u64; 3] {
    let r = &w.state.removed;
    [r.escaped, r.too_few_neighbours, r.density_out]
}

#[test]
fn escaped_particles_are_removed_and_counted() {
    let mut w = falling("[guards]\nmax_removed = 1.0");
    let n0 = fluid(&w);
    assert_eq!(n0, 100);
    let mut removals = Vec::new();
    // free fall from y ≥ 0.025 m: the bottom row leaves y = 0 after √(2·0.025/g) ≈ 0.071 s
    while w.state.clock.time < 0.1 {
        w.step().unwrap();
        removals.extend(w.drain_removals());
    }
    assert!(!removals.is_empty(), "nothing left the box by t = {}", w.state.clock.time);
    assert_eq!(counts(&w), [removals.len() as u64, 0, 0]);
    assert_eq!(fluid(&w), n0 - removals.len());
    for r in &removals {
        assert_eq!(r.guard, Guard::Escaped);
        assert!(r.pos[1] < 0.0, "removed at {:?}, inside the box", r.pos);
        assert!(r.time > 0.06 && r.time <= w.state.clock.time, "removed at t = {}", r.time);
    }
    // what is left is inside the box
    assert!(w.state.particles.pos.iter().all(|x| x[1] >= 0.0));
}

#[test]
fn losing_more_than_max_removed_stops_the_run() {
    // the default 5%: the falling block's bottom row is 10% of it
    let mut w = falling("");
    let err = loop {
        match w.step() {
            Ok(_) => assert!(w.state.clock.time < 0.2, "never stopped"),
            Err(e) => break e,
        }
    };
    let SolverError::TooManyRemoved { removed, initial, .. } = &err else { panic!("{err}") };
    assert_eq!(*initial, 100);
    assert!(*removed > 5 && *removed as usize == 100 - fluid(&w), "{err}");
    assert!(err.to_string().contains("guards.max_removed"), "{err}");
    // the stopped state is consistent for the output that follows: the neighbour lists and
    // the diagnostics see the particles that are left (they once indexed removed ones)
    let n = w.state.particles.len();
    assert!((0..n).all(|i| w.neighbours.of(i).iter().all(|&j| (j as usize) < n)));
    let t = sphi_core::diagnostics::turbulence(&w, None);
    assert_eq!(t.tke.len(), n);
}

#[test]
fn escaped_particle_can_stop_the_run() {
    let mut w = falling("[guards]\nescaped = \"stop\"");
    let err = loop {
        match w.step() {
            Ok(_) => assert!(w.state.clock.time < 0.2, "no particle left the box"),
            Err(e) => break e,
        }
    };
    let SolverError::Escaped { particle, pos, step, time } = &err else { panic!("{err}") };
    assert!(pos[1] < 0.0);
    assert_eq!(*step, w.state.clock.step);
    assert_eq!(*time, w.state.clock.time);
    assert_eq!(w.state.particles.pos[*particle][1], pos[1]);
    assert_eq!(fluid(&w), 100, "nothing removed");
    let msg = err.to_string();
    assert!(msg.contains(&format!("particle {particle}")) && msg.contains("left the domain"), "{msg}");
}

#[test]
fn too_few_neighbours_stops_or_removes() {
    // 21 neighbours inside the block, 5–11 at its corners and edges: asking for 9 trips it
    let mut w = falling("[guards]\nmin_neighbours = 9");
    let err = w.step().unwrap_err();
    let SolverError::TooFewNeighbours { particle, neighbours, min, .. } = err else { panic!("{err}") };
    assert_eq!(min, 9);
    assert!(neighbours < 9);
    assert_eq!(w.neighbours.of(particle).len(), neighbours);

    let mut w = falling("[guards]\nmin_neighbours = 9\ntoo_few_neighbours = \"remove\"");
    w.step().unwrap();
    let removals: Vec<_> = w.drain_removals().collect();
    let removed = removals.len();
    assert!(removed >= 4, "the four corners at least: {removed}");
    assert_eq!(counts(&w), [0, removed as u64, 0]);
    assert_eq!(fluid(&w), 100 - removed);
    assert!(removals.iter().all(|r| r.guard == Guard::TooFewNeighbours));
}

/// The hydrostatic tank 40 steps after its start from ρ = ρ0 (the column is settling: the
/// density rises towards the bed), without the density guard; `last` is applied before the
/// 40th step.
fn tank_steps(last: impl FnOnce(&mut World<2>)) -> (World<2>, Result<f64, SolverError>) {
    let text = include_str!("../../../cases/hydrostatic.toml");
    let o = ["guards.max_removed=1.0".to_string(), "guards.density_range=[0.0, inf]".to_string()];
    let mut w = sphi_core::setup::build::<2>(&Case::from_toml_str(text, &o).unwrap()).unwrap();
    for _ in 0..39 {
        w.step().unwrap();
    }
    last(&mut w);
    let r = w.step();
    (w, r)
}

#[test]
fn density_guard_removes_exactly_the_particles_outside_its_range() {
    // without the guard: the densities after the step, and their 80th percentile as the top
    let (free, r) = tank_steps(|_| {});
    r.unwrap();
    let p = &free.state.particles;
    let mut fluid_rho: Vec<f64> = (0..p.len()).filter(|&i| p.kind[i].is_fluid()).map(|i| p.rho[i]).collect();
    fluid_rho.sort_by(f64::total_cmp);
    let top = fluid_rho[fluid_rho.len() * 4 / 5];
    assert!(top > 1000.0 * 1.0001 && top < 1000.0 * 1.05, "80th percentile of the density {top}");
    let above: Vec<_> = (0..p.len()).filter(|&i| p.kind[i].is_fluid() && p.rho[i] > top).map(|i| p.pos[i]).collect();
    assert!(above.len() > 100 && above.len() < fluid_rho.len() / 4, "{} above the top", above.len());
    let guard = |action: GuardAction| {
        move |w: &mut World<2>| {
            w.guards.density = [500.0, top];
            w.guards.density_out = action;
        }
    };

    // removing: the same step, then exactly those particles are gone (the guard runs on the
    // stepped state, before anything else changes it)
    let (mut w, r) = tank_steps(guard(GuardAction::Remove));
    r.unwrap();
    assert_eq!(counts(&w), [0, 0, above.len() as u64]);
    let removals: Vec<_> = w.drain_removals().collect();
    let mut removed: Vec<_> = removals.iter().inspect(|r| assert_eq!(r.guard, Guard::DensityOut)).map(|r| r.pos).collect();
    let key = |a: &Vector<2>, b: &Vector<2>| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1]));
    removed.sort_by(key);
    let mut expected = above.clone();
    expected.sort_by(key);
    assert_eq!(removed, expected);
    assert_eq!(fluid(&w), fluid_rho.len() - above.len());
    assert!((0..w.state.particles.len()).all(|i| !w.state.particles.kind[i].is_fluid() || w.state.particles.rho[i] <= top));

    // stopping: names a particle whose density is outside the range, and removes none
    let (w, r) = tank_steps(guard(GuardAction::Stop));
    let err = r.unwrap_err();
    let SolverError::DensityOut { particle, rho, max, .. } = &err else { panic!("{err}") };
    assert_eq!(*max, top);
    assert!(*rho > top && w.state.particles.rho[*particle] == *rho);
    assert_eq!(fluid(&w), fluid_rho.len());
    assert!(err.to_string().contains("guards.density_range"), "{err}");
}

#[test]
fn a_non_finite_field_leaves_the_last_good_state() {
    // the tank with a fixed Δt 10× its acoustic limit: it blows up within a few steps; the
    // whole evolved state (Verlet's previous one too) is the one before the failed step
    for integrator in ["predictor-corrector", "verlet"] {
        let mut w = falling_dt(integrator);
        let fields = |w: &World<2>| {
            let p = &w.state.particles;
            (p.pos.clone(), p.vel.clone(), p.rho.clone(), p.p.clone(), p.vel_prev.clone(), p.rho_prev.clone(), p.p_prev.clone())
        };
        let (err, good) = loop {
            let good = fields(&w);
            let (t, s) = (w.state.clock.time, w.state.clock.step);
            match w.step() {
                Ok(_) => assert!(w.state.clock.step < 2000, "{integrator}: no blow-up"),
                Err(e) => {
                    assert!(s > 1, "{integrator}: blew up at the first step");
                    assert_eq!((w.state.clock.time, w.state.clock.step), (t, s), "{integrator}: time and step back at the last good state");
                    break (e, good);
                }
            }
        };
        assert!(matches!(err, SolverError::NonFinite { .. }), "{integrator}: {err}");
        assert!(fields(&w) == good, "{integrator}: the state back at the last good one");
        assert!(w.state.particles.vel.iter().all(|v| v.iter().all(|x| x.is_finite())));
    }
}

/// The hydrostatic tank with Δt = 2 ms (its acoustic limit is 0.2 Δx/c ≈ 1.2e-4 s).
fn falling_dt(integrator: &str) -> World<2> {
    let text = include_str!("../../../cases/hydrostatic.toml");
    // without the density guard, which would remove the first particles to blow up
    let keys = ["time.dt=2e-3".into(), "guards.density_range=[0.0, inf]".into(), format!("time.integrator={integrator:?}")];
    let case = Case::from_toml_str(text, &keys).unwrap();
    sphi_core::setup::build::<2>(&case).unwrap()
}
