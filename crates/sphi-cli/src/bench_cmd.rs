//! `sphi bench`: where the time of a step goes, for standard SPH and SPH-i, at several
//! particle counts and thread counts (docs/BENCHMARKS.md).
//!
//! Every configuration is the benchmark case (by default the shipped
//! cases/bench_dambreak.toml) with the spacing scaled to the requested fluid-particle count
//! and the method keys of [`method_overrides`]; it is built and stepped inside a rayon pool
//! of the requested size. Two warm-up steps are not timed; then whole steps are timed until
//! `--seconds` have passed (at least `--min-steps`), in five blocks; the fastest block's
//! phase times are reported (on a shared machine noise only adds time).

use crate::CliError;
use sphi_core::case::Case;
use sphi_core::particles::Kind;
use sphi_core::world::{PhaseTimes, World};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Timed blocks per configuration.
const BLOCKS: usize = 5;

/// The shipped benchmark case, so that `sphi bench` works from any directory.
const BENCH_CASE: &str = include_str!("../../../cases/bench_dambreak.toml");

#[derive(clap::Args, Debug, Clone)]
pub struct BenchArgs {
    /// Case to time (default: the shipped cases/bench_dambreak.toml); a 3D case
    /// (e.g. cases/hydrostatic3d.toml) times the 3D passes
    #[arg(long)]
    pub case: Option<PathBuf>,
    /// Fluid-particle counts (approximate: the case's spacing is scaled to each)
    #[arg(long, value_delimiter = ',', default_value = "10000,50000,500000")]
    pub particles: Vec<usize>,
    /// Methods: `sph` (the case as written: standard SPH), `sph-<N_n>` (the same with N_n
    /// neighbours) and `sphi-n<order>-<N_n>` (SPH-i: the FIT, the rational kernel p = 9, the
    /// pressure equation with the thesis's dam-break α, ν = 1e-6, order n, N_n neighbours)
    #[arg(long, value_delimiter = ',', default_value = "sph,sphi-n1-21,sphi-n2-21,sph-91,sphi-n1-91,sphi-n2-91")]
    pub methods: Vec<String>,
    /// Thread counts
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Wall-clock seconds timed per configuration
    #[arg(long, default_value_t = 3.0)]
    pub seconds: f64,
    /// Fewest timed steps per configuration
    #[arg(long, default_value_t = 3)]
    pub min_steps: u64,
    /// Override a value of the case for every configuration (repeatable), after the
    /// method's keys: e.g. `--set sph.kernel=quintic-spline` for SPH-i in 3D, where the
    /// rational kernel is inconsistent (docs/THEORY.md, "Three dimensions")
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// The case keys of a method name.
pub fn method_overrides(method: &str) -> Result<Vec<String>, CliError> {
    let bad = || CliError::Usage(format!("unknown method {method:?}: use sph, sph-<neighbours> or sphi-n<order>-<neighbours>, e.g. sph-91, sphi-n1-21"));
    let count = |s: &str| -> Result<f64, CliError> {
        let nn: f64 = s.parse().map_err(|_| bad())?;
        if nn.is_finite() && nn > 0.0 {
            Ok(nn)
        } else {
            Err(bad())
        }
    };
    if method == "sph" {
        return Ok(Vec::new());
    }
    if let Some(nn) = method.strip_prefix("sph-") {
        return Ok(vec![format!("sph.neighbours={}", count(nn)?)]);
    }
    let rest = method.strip_prefix("sphi-n").ok_or_else(bad)?;
    let (n, nn) = rest.split_once('-').ok_or_else(bad)?;
    let n: usize = n.parse().map_err(|_| bad())?;
    let nn = count(nn)?;
    Ok(vec![
        "pressure.model=\"equation\"".into(),
        "sph.fit=true".into(),
        // the thesis's kernel (rational, p = 9: support 2h like Wendland C2, and smooth
        // enough for n = 2, which Wendland C2 is not)
        "sph.kernel=\"rational\"".into(),
        format!("sph.order={n}"),
        format!("sph.neighbours={nn}"),
        // the thesis's dam-break values (8.2): the diffusion terms of (5.30) and a viscosity
        "physics.alpha=0.00015".into(),
        "physics.nu=1e-6".into(),
    ])
}

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct Measurement {
    pub method: String,
    pub threads: usize,
    pub particles: usize,
    pub fluid: usize,
    /// directed neighbour pairs of the last evaluation (each pair counted from both sides)
    pub pairs: usize,
    /// steps of the fastest block, whose phases `times` holds
    pub steps: u64,
    /// timed steps over all blocks
    pub total_steps: u64,
    pub times: PhaseTimes,
    /// one energy row's diagnostics (turbulence, its totals, the power balance)
    pub diagnostics: Duration,
    pub bytes: usize,
    /// why the run stopped before all blocks were timed
    pub failed: Option<String>,
}

impl Measurement {
    pub fn seconds(&self) -> f64 {
        self.times.steps.as_secs_f64()
    }
    pub fn steps_per_s(&self) -> f64 {
        self.steps as f64 / self.seconds().max(1e-12)
    }
    pub fn particle_steps_per_s(&self) -> f64 {
        self.steps_per_s() * self.particles as f64
    }
    /// neighbour pairs per step (per particle, its neighbour count) × steps/s: the count
    /// DualSPHysics reports (each step has two right-hand-side evaluations here, as in its
    /// symplectic scheme)
    pub fn pairs_per_s(&self) -> f64 {
        self.steps_per_s() * self.pairs as f64
    }
    /// milliseconds per step of one phase
    fn ms(&self, d: Duration) -> f64 {
        1e3 * d.as_secs_f64() / self.steps.max(1) as f64
    }
}

/// The benchmark case with its spacing scaled to about `fluid` fluid particles.
fn scaled_case(text: &str, set: &[String], method: &[String], fluid: usize) -> Result<Case, CliError> {
    // the user's keys last: they change the method's too (`--set sph.kernel=...` for SPH-i)
    let mut keys: Vec<String> = method.to_vec();
    keys.extend_from_slice(set);
    let case = Case::from_toml_str(text, &keys).map_err(|e| CliError::Case(format!("benchmark case: {e}")))?;
    let n0 = match case.dim {
        3 => sphi_core::setup::build::<3>(&case).map(|w| w.particles().count(Kind::Fluid)),
        _ => sphi_core::setup::build::<2>(&case).map(|w| w.particles().count(Kind::Fluid)),
    }
    .map_err(CliError::Setup)?;
    if n0 == 0 {
        return Err(CliError::Case("benchmark case: it has no fluid particles".into()));
    }
    let dx = case.particles.spacing * (n0 as f64 / fluid as f64).powf(1.0 / case.dim as f64);
    keys.push(format!("particles.spacing={dx:e}"));
    Case::from_toml_str(text, &keys).map_err(|e| CliError::Case(format!("benchmark case: {e}")))
}

fn measure(a: &BenchArgs, text: &str, method: &str, threads: usize, fluid: usize) -> Result<Measurement, CliError> {
    let case = scaled_case(text, &a.set, &method_overrides(method)?, fluid)?;
    match case.dim {
        3 => measure_in::<3>(a, &case, method, threads),
        _ => measure_in::<2>(a, &case, method, threads),
    }
}

/// [`measure`] for a case of dimension D.
fn measure_in<const D: usize>(a: &BenchArgs, case: &Case, method: &str, threads: usize) -> Result<Measurement, CliError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Usage(format!("cannot start {threads} threads: {e}")))?;
    pool.install(|| {
        let mut w: World<D> = sphi_core::setup::build(case).map_err(CliError::Setup)?;
        // a method that diverges (SPH-i n ≥ 2, issue 3) is reported with the blocks timed
        // before it did, not an error that ends the table
        let mut failed: Option<String> = None;
        let mut step = |w: &mut World<D>| match w.step() {
            Ok(_) => true,
            Err(e) => {
                failed = Some(format!("diverged: {e}"));
                false
            }
        };
        let warm = (0..2).all(|_| step(&mut w));
        // the machines are shared and noisy: time BLOCKS blocks of steps and keep the
        // fastest block's phases (noise only ever adds time)
        let block_seconds = a.seconds / BLOCKS as f64;
        let block_steps = a.min_steps.div_ceil(BLOCKS as u64).max(1);
        let (mut best, mut best_steps, mut steps) = (PhaseTimes::default(), 0u64, 0u64);
        'blocks: for _ in 0..if warm { BLOCKS } else { 0 } {
            w.times = PhaseTimes::default();
            let started = Instant::now();
            let mut k = 0;
            while k < block_steps || started.elapsed().as_secs_f64() < block_seconds {
                if !step(&mut w) {
                    break 'blocks; // an unfinished block is not timed
                }
                k += 1;
            }
            steps += k;
            let per = |t: &PhaseTimes, k: u64| t.steps.as_secs_f64() / k.max(1) as f64;
            if best_steps == 0 || per(&w.times, k) < per(&best, best_steps) {
                (best, best_steps) = (w.times, k);
            }
        }
        let t = Instant::now();
        let turb = sphi_core::diagnostics::turbulence(&w, None);
        let _ = sphi_core::diagnostics::turbulence_totals(&w, &turb);
        let _ = sphi_core::diagnostics::power_balance(&w, false);
        let diagnostics = t.elapsed();
        Ok(Measurement {
            method: method.to_string(),
            threads,
            particles: w.state.particles.len(),
            fluid: w.state.particles.count(Kind::Fluid),
            pairs: w.neighbours.pairs(),
            steps: best_steps,
            total_steps: steps,
            times: best,
            diagnostics,
            bytes: w.memory_bytes(),
            failed,
        })
    })
}

pub fn run(a: &BenchArgs) -> Result<(), CliError> {
    let text = match &a.case {
        Some(p) => std::fs::read_to_string(p).map_err(|e| CliError::Usage(format!("cannot read case file {}: {e}", p.display())))?,
        None => BENCH_CASE.to_string(),
    };
    for m in &a.methods {
        method_overrides(m)?;
    }
    if a.threads.contains(&0) || a.particles.contains(&0) {
        return Err(CliError::Usage("--threads and --particles must be positive".into()));
    }
    if !(a.seconds.is_finite() && a.seconds >= 0.0) {
        return Err(CliError::Usage("--seconds must be a non-negative number".into()));
    }
    println!("# sphi bench ({}, {} available threads)", env!("CARGO_PKG_VERSION"), std::thread::available_parallelism().map_or(0, |n| n.get()));
    println!();
    println!("| method | particles (fluid) | neighbours | threads | steps | particle-steps/s | pairs/s | neighbours ms | walls ms | FIT ms | DIT A ms | DIT B ms | integrate ms | step ms | diagnostics ms | bytes/particle | speed-up | notes |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for &n in &a.particles {
        for m in &a.methods {
            let mut first: Option<f64> = None;
            for &t in &a.threads {
                let r = measure(a, &text, m, t, n)?;
                let note = r.failed.clone().unwrap_or_default();
                if r.steps == 0 {
                    println!("| {m} | {} ({}) | — | {t} | 0 | — | — | — | — | — | — | — | — | — | — | — | — | {note} |", r.particles, r.fluid);
                    continue;
                }
                let rate = r.particle_steps_per_s();
                let speedup = match first {
                    None => {
                        first = Some(rate);
                        "1".to_string()
                    }
                    Some(r1) => format!("{:.2}", rate / r1),
                };
                let tm = &r.times;
                println!(
                    "| {} | {} ({}) | {:.1} | {} | {} | {:.3e} | {:.3e} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.0} | {} | {} |",
                    r.method,
                    r.particles,
                    r.fluid,
                    r.pairs as f64 / r.particles as f64,
                    r.threads,
                    r.total_steps,
                    rate,
                    r.pairs_per_s(),
                    r.ms(tm.neighbours),
                    r.ms(tm.walls),
                    r.ms(tm.fit),
                    r.ms(tm.continuity),
                    r.ms(tm.momentum),
                    r.ms(tm.integrate()),
                    r.ms(tm.steps),
                    1e3 * r.diagnostics.as_secs_f64(),
                    r.bytes as f64 / r.particles as f64,
                    speedup,
                    note
                );
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--set` comes after the method's keys: it can change an SPH-i method's kernel.
    #[test]
    fn the_users_keys_override_the_methods() {
        let method = method_overrides("sphi-n1-21").unwrap();
        let plain = scaled_case(BENCH_CASE, &[], &method, 3000).unwrap();
        assert_eq!(plain.sph.kernel, "rational");
        let set = scaled_case(BENCH_CASE, &["sph.kernel=\"quintic-spline\"".into()], &method, 3000).unwrap();
        assert_eq!(set.sph.kernel, "quintic-spline");
        assert_eq!(set.sph.order, 1, "the method's other keys stay");
    }
}
