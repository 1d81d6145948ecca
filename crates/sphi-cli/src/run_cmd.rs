//! `sphi run CASE` (or `sphi CASE`): the time loop with progress, probes, energies,
//! snapshots and the summary.

use crate::output::RunOutput;
use crate::CliError;
use sphi_core::case::Case;
use sphi_core::diagnostics;
use sphi_core::particles::Kind;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Case file (TOML), e.g. cases/hydrostatic.toml
    pub case: PathBuf,
    /// Override a case value, e.g. --set time.end=2 --set sph.order=1 (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory (default: output.dir of the case, else runs/<case name>)
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar or log lines
    #[arg(long, short)]
    pub quiet: bool,
}

/// Load and validate a case file with overrides.
pub fn load_case(path: &Path, overrides: &[String]) -> Result<Case, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::Usage(format!("cannot read case file {}: {e}", path.display())))?;
    let mut case = Case::from_toml_str(&text, overrides).map_err(|e| CliError::Case(format!("{}: {e}", path.display())))?;
    if case.name.is_none() {
        case.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok(case)
}

pub fn run(a: &RunArgs, stop: &mut dyn FnMut() -> bool) -> Result<(), CliError> {
    let case = load_case(&a.case, &a.set)?;
    let out_dir = a.out.clone().unwrap_or_else(|| match &case.output.dir {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from("runs").join(case.name.as_deref().unwrap_or("run")),
    });
    // set-up errors (geometry) name the case file like parse errors do
    simulate(&case, &out_dir, !a.quiet, stop).map_err(|e| match e {
        CliError::Case(m) => CliError::Case(format!("{}: {m}", a.case.display())),
        e => e,
    })
}

/// Run a validated case into `out_dir`. `stop` is asked after every step; when it returns
/// true the run ends cleanly (last snapshot, summary with status "interrupted", files
/// closed) and returns [`CliError::Interrupted`].
pub fn simulate(case: &Case, out_dir: &Path, progress: bool, stop: &mut dyn FnMut() -> bool) -> Result<(), CliError> {
    let mut world = sphi_core::setup::build(case).map_err(|e| CliError::Case(e.to_string()))?;
    let mut out = RunOutput::create(out_dir, case)?;
    let end = case.time.end;
    let snap_every = case.output.snapshot_every.unwrap_or(end / 50.0);
    let probe_every = case.output.probe_every.unwrap_or(end / 1000.0);
    let started = Instant::now();
    world.evaluate();
    let sample = |w: &sphi_core::world::World<2>| -> Vec<f64> {
        case.probe.iter().map(|p| diagnostics::sample(w, p, case.domain.min, case.domain.max)).collect()
    };
    out.probe_row(world.time, &sample(&world))?;
    out.energy_row(&world)?;
    out.snapshot(&world)?;
    let mut last_probe_step = world.step;
    let mut next_snap = snap_every;
    let mut next_probe = probe_every;
    let tty = progress && std::io::stderr().is_terminal();
    let bar = if tty {
        let b = indicatif::ProgressBar::new((end * 1000.0).round() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let mut last_log = Instant::now();
    let fluid0 = world.particles.count(Kind::Fluid);
    let result = loop {
        if world.time >= end - 1e-12 {
            break Ok(());
        }
        if let Err(e) = world.step() {
            break Err(CliError::Solver(e.to_string()));
        }
        if stop() {
            break Err(CliError::Interrupted { time: world.time, dir: out_dir.display().to_string() });
        }
        if world.time + 1e-12 >= next_probe {
            out.probe_row(world.time, &sample(&world))?;
            out.energy_row(&world)?;
            last_probe_step = world.step;
            next_probe += probe_every;
        }
        if world.time + 1e-12 >= next_snap {
            out.snapshot(&world)?;
            out.summary(case, &world, started.elapsed().as_secs_f64(), fluid0, "running")?;
            next_snap += snap_every;
        }
        let rate = world.step as f64 / started.elapsed().as_secs_f64().max(1e-9);
        if let Some(b) = &bar {
            b.set_position((world.time * 1000.0) as u64);
            b.set_message(format!("{:.4} s / {end} s, {:.0} steps/s, Δt {:.2e}", world.time, rate, world.dt));
        } else if progress && last_log.elapsed().as_secs_f64() > 10.0 {
            eprintln!("sphi: t = {:.4} / {end} s, step {}, {:.0} steps/s, Δt {:.2e}", world.time, world.step, rate, world.dt);
            last_log = Instant::now();
        }
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let wall = started.elapsed().as_secs_f64();
    // the series end at the last state, however the run ended
    if world.step != last_probe_step {
        out.probe_row(world.time, &sample(&world))?;
        out.energy_row(&world)?;
    }
    match result {
        Ok(()) => {
            out.snapshot_if_new(&world)?;
            out.summary(case, &world, wall, fluid0, "completed")?;
            if progress {
                eprintln!(
                    "sphi: {} steps to t = {:.4} s in {:.1} s ({:.0} particle-steps/s); results in {}",
                    world.step,
                    world.time,
                    wall,
                    world.step as f64 * world.particles.len() as f64 / wall.max(1e-9),
                    out_dir.display()
                );
            }
            Ok(())
        }
        Err(e) => {
            out.snapshot_if_new(&world)?;
            let status = match &e {
                CliError::Interrupted { .. } => "interrupted".to_string(),
                e => format!("failed: {e}"),
            };
            out.summary(case, &world, wall, fluid0, &status)?;
            Err(e)
        }
    }
}
