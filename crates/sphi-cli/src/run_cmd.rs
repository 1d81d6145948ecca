//! `sphi run CASE` (or `sphi CASE`): the time loop with progress, probes, energies,
//! snapshots and the summary.

use crate::checkpoint::{self, Checkpoint, LoopState};
use crate::output::RunOutput;
use crate::CliError;
use sphi_core::case::Case;
use sphi_core::diagnostics;
use sphi_core::particles::Kind;
use sphi_core::time::Guard;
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
    /// Replace the results of an earlier run in the output directory
    #[arg(long)]
    pub overwrite: bool,
    /// Worker threads (default: RAYON_NUM_THREADS, else one per core); the results are the
    /// same bits for any number
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

#[derive(clap::Args, Debug, Clone)]
pub struct ResumeArgs {
    /// Run directory with a checkpoint.h5, e.g. runs/hydrostatic
    pub dir: PathBuf,
    /// Override a value of the run's case, e.g. --set time.end=30 to run further (repeatable)
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// No progress bar or log lines
    #[arg(long, short)]
    pub quiet: bool,
    /// Worker threads (default: RAYON_NUM_THREADS, else one per core); the results are the
    /// same bits for any number
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

/// Run `f` on a pool of `threads` workers, or on rayon's global pool (RAYON_NUM_THREADS,
/// else one per core) for `None`.
pub fn with_threads<R: Send>(threads: Option<u16>, f: impl FnOnce() -> Result<R, CliError> + Send) -> Result<R, CliError> {
    match threads {
        None => f(),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build()
            .map_err(|e| CliError::Usage(format!("cannot start {n} threads: {e}")))?
            .install(f),
    }
}

/// Load and validate a case file with overrides.
pub fn load_case(path: &Path, overrides: &[String]) -> Result<Case, CliError> {
    Ok(load_case_text(path, overrides)?.0)
}

/// [`load_case`], also returning the file's text (to locate later set-up errors in it).
fn load_case_text(path: &Path, overrides: &[String]) -> Result<(Case, String), CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::Usage(format!("cannot read case file {}: {e}", path.display())))?;
    let mut case = Case::from_toml_str(&text, overrides).map_err(|e| CliError::Case(format!("{}: {e}", path.display())))?;
    if case.name.is_none() {
        case.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok((case, text))
}

pub fn run(a: &RunArgs, stop: &mut dyn FnMut() -> bool) -> Result<(), CliError> {
    let (mut case, text) = load_case_text(&a.case, &a.set)?;
    // initial.file and STL walls are relative to the case file's directory
    let dir = a.case.parent().unwrap_or(Path::new(""));
    if let Some(f) = &case.initial.file {
        case.initial.file = Some(dir.join(f).display().to_string());
    }
    for w in &mut case.wall {
        if let Some(m) = &mut w.stl {
            m.file = dir.join(&m.file).display().to_string();
        }
    }
    let out_dir = a.out.clone().unwrap_or_else(|| match &case.output.dir {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from("runs").join(case.name.as_deref().unwrap_or("run")),
    });
    // set-up errors (geometry) name the case file like parse errors do
    check_fresh(&out_dir, a.overwrite, "--overwrite")?;
    simulate(&case, &out_dir, !a.quiet, stop).map_err(|e| match e {
        CliError::Setup(e) => CliError::Case(format!("{}: {}", a.case.display(), sphi_core::case::locate(&text, e))),
        e => e,
    })
}

/// The files a run writes into its directory (a directory holding any of them holds a run).
pub const RUN_FILES: [&str; 6] = ["summary.json", "probes.csv", "energy.csv", "particles.h5", "particles.xdmf", checkpoint::FILE];

/// A new run must not replace an earlier run's results unasked: an error naming `flag`
/// (`--overwrite`, or the Python API's `overwrite=True`) and `sphi resume` if `out_dir`
/// holds any of [`RUN_FILES`], unless `overwrite`.
pub fn check_fresh(out_dir: &Path, overwrite: bool, flag: &str) -> Result<(), CliError> {
    if overwrite {
        return Ok(());
    }
    let found: Vec<&str> = RUN_FILES.iter().copied().filter(|f| out_dir.join(f).exists()).collect();
    if found.is_empty() {
        return Ok(());
    }
    let d = out_dir.display();
    Err(CliError::Usage(format!(
        "{d} holds the results of an earlier run ({}); pass {flag} to replace them, `sphi resume {d}` to continue that run, or --out for another directory",
        found.join(", ")
    )))
}

/// Run a validated case into `out_dir` (a set-up error is [`CliError::Setup`]). `stop` is asked after every step; when it returns
/// true the run ends cleanly (checkpoint, last snapshot, summary with status
/// "interrupted", files closed) and returns [`CliError::Interrupted`].
pub fn simulate(case: &Case, out_dir: &Path, progress: bool, stop: &mut dyn FnMut() -> bool) -> Result<(), CliError> {
    match case.dim {
        3 => time_loop::<3>(case, out_dir, progress, stop, None),
        _ => time_loop::<2>(case, out_dir, progress, stop, None),
    }
}

/// `sphi resume RUN_DIR`: continue a run from its checkpoint with its resolved case
/// (`RUN_DIR/case.toml`) and `overrides` (e.g. a later `time.end`), appending to its
/// outputs. Without overrides other than `time.end` and output keys, the result is
/// bit-identical to a run that was never stopped.
pub fn resume(dir: &Path, overrides: &[String], progress: bool, stop: &mut dyn FnMut() -> bool) -> Result<(), CliError> {
    checkpoint::check_exists(dir)?;
    let (case, text) = load_case_text(&dir.join("case.toml"), overrides)?;
    match case.dim {
        3 => resume_in::<3>(dir, &case, &text, progress, stop),
        _ => resume_in::<2>(dir, &case, &text, progress, stop),
    }
}

fn resume_in<const D: usize>(dir: &Path, case: &Case, text: &str, progress: bool, stop: &mut dyn FnMut() -> bool) -> Result<(), CliError> {
    let ck = checkpoint::read::<D>(dir)?;
    if ck.version != sphi_core::VERSION {
        eprintln!("sphi: warning: the checkpoint was written by sphi {}, this is {}: the continuation may differ from an uninterrupted run", ck.version, sphi_core::VERSION);
    }
    if progress {
        eprintln!("sphi: resuming {} at t = {:.6} s (step {})", dir.display(), ck.state.clock.time, ck.state.clock.step);
    }
    time_loop(case, dir, progress, stop, Some(ck)).map_err(|e| match e {
        CliError::Setup(e) => CliError::Case(format!("{}: {}", dir.join("case.toml").display(), sphi_core::case::locate(text, e))),
        e => e,
    })
}

fn time_loop<const D: usize>(case: &Case, out_dir: &Path, progress: bool, stop: &mut dyn FnMut() -> bool, from: Option<Checkpoint<D>>) -> Result<(), CliError> {
    let init = match &case.initial.file {
        Some(f) => Some(crate::initial::load(Path::new(f)).map_err(CliError::Setup)?),
        None => None,
    };
    let meshes = crate::mesh::load(case).map_err(CliError::Setup)?;
    let mut world = sphi_core::setup::build_from::<D>(case, init.as_ref(), &meshes).map_err(CliError::Setup)?;
    // a new run keeps a copy of its initial file and STL surfaces, and its case.toml points
    // there: the run directory is complete (and `sphi resume` finds them)
    let resolved;
    let has_stl = case.wall.iter().any(|w| w.stl.is_some());
    let case = if from.is_none() && (case.initial.file.is_some() || has_stl) {
        std::fs::create_dir_all(out_dir).map_err(|e| CliError::Io(format!("cannot create the output directory {} (--out): {e}", out_dir.display())))?;
        let keep = |src: &str, name: String| -> Result<String, CliError> {
            let src = Path::new(src);
            let dst = std::path::absolute(out_dir.join(&name)).map_err(|e| CliError::Io(format!("{}: {e}", out_dir.display())))?;
            if std::path::absolute(src).ok().as_deref() != Some(dst.as_path()) {
                std::fs::copy(src, &dst).map_err(|e| CliError::Io(format!("copying {} to {}: {e}", src.display(), dst.display())))?;
            }
            Ok(dst.display().to_string())
        };
        let mut c = case.clone();
        if let Some(f) = &case.initial.file {
            let ext = Path::new(f).extension().and_then(|e| e.to_str()).unwrap_or("csv").to_string();
            c.initial.file = Some(keep(f, format!("initial.{ext}"))?);
        }
        for (k, w) in c.wall.iter_mut().enumerate() {
            if let Some(m) = &mut w.stl {
                m.file = keep(&m.file, format!("wall{k}.stl"))?;
            }
        }
        resolved = c;
        &resolved
    } else {
        case
    };
    let end = case.time.end;
    let snap_every = case.output.snapshot_every.unwrap_or(end / 50.0);
    let probe_every = case.output.probe_every.unwrap_or(end / 1000.0);
    let ck_steps = case.output.checkpoint_every_steps;
    let ck_wall = case.output.checkpoint_every_minutes.unwrap_or(10.0) * 60.0;
    let started = Instant::now();
    let sample = |w: &sphi_core::world::World<D>| -> Vec<f64> {
        case.probe.iter().map(|p| diagnostics::sample(w, p, &case.domain.min, &case.domain.max)).collect()
    };
    let (mut out, mut ls) = match from {
        None => {
            let mut out = RunOutput::create(out_dir, case)?;
            world.evaluate();
            if let Some(cv) = &case.control_volume {
                world.mark_control_volume(&cv.min, &cv.max);
            }
            out.probe_row(world.state.clock.time, &sample(&world))?;
            out.energy_row(&world)?;
            out.snapshot(&world)?;
            let fluid0 = world.state.particles.count(Kind::Fluid) as u64;
            (out, LoopState { next_probe: probe_every, next_snap: snap_every, last_probe_step: 0, fluid0, wall_before: 0.0 })
        }
        Some(ck) => {
            let out = RunOutput::reopen(out_dir, case, &ck.written)?;
            let ls = ck.loop_state;
            ck.restore(&mut world);
            (out, ls)
        }
    };
    let wall = |ls: &LoopState| ls.wall_before + started.elapsed().as_secs_f64();
    let steps0 = world.state.clock.step;
    let tty = progress && std::io::stderr().is_terminal();
    let bar = if tty {
        let b = indicatif::ProgressBar::new((end * 1000.0).round() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_position((world.state.clock.time * 1000.0) as u64);
        b.reset_eta();
        Some(b)
    } else {
        None
    };
    let mut last_log = Instant::now();
    let mut last_checkpoint = Instant::now();
    let mut reported = 0usize;
    let result = loop {
        if world.state.clock.time >= end - 1e-12 {
            break Ok(());
        }
        let stepped = world.step();
        if let Some(cv) = &case.control_volume {
            world.mark_control_volume(&cv.min, &cv.max);
        }
        // guard removals: one line each for the first few, then a count in the summary
        for r in world.drain_removals() {
            reported += 1;
            if reported <= MAX_REMOVAL_LINES && progress {
                let why = match r.guard {
                    Guard::Escaped => "left the domain",
                    Guard::TooFewNeighbours => "had too few neighbours",
                    Guard::DensityOut => "left guards.density_range",
                };
                let at: Vec<String> = r.pos.iter().map(|x| format!("{x:.4}")).collect();
                let msg = format!("sphi: removed fluid particle {} that {why} at ({}), step {}, t = {:.6} s", r.particle, at.join(", "), r.step, r.time);
                match &bar {
                    Some(b) => b.println(msg),
                    None => eprintln!("{msg}"),
                }
                if reported == MAX_REMOVAL_LINES {
                    eprintln!("sphi: (further removals are counted in summary.json, not listed)");
                }
            }
        }
        if let Err(e) = stepped {
            break Err(CliError::Solver(e.to_string()));
        }
        if world.state.clock.time + 1e-12 >= ls.next_probe {
            out.probe_row(world.state.clock.time, &sample(&world))?;
            out.energy_row(&world)?;
            ls.last_probe_step = world.state.clock.step;
            ls.next_probe += probe_every;
        }
        if world.state.clock.time + 1e-12 >= ls.next_snap {
            out.snapshot(&world)?;
            out.summary(case, &world, wall(&ls), ls.fluid0 as usize, "running")?;
            ls.next_snap += snap_every;
        }
        if ck_steps.is_some_and(|n| world.state.clock.step % n == 0) || last_checkpoint.elapsed().as_secs_f64() >= ck_wall {
            checkpoint::write(out_dir, &world, &LoopState { wall_before: wall(&ls), ..ls }, &out.written())?;
            last_checkpoint = Instant::now();
        }
        if stop() {
            break Err(CliError::Interrupted { time: world.state.clock.time, dir: out_dir.display().to_string() });
        }
        let rate = (world.state.clock.step - steps0) as f64 / started.elapsed().as_secs_f64().max(1e-9);
        if let Some(b) = &bar {
            b.set_position((world.state.clock.time * 1000.0) as u64);
            b.set_message(format!("{:.4} s / {end} s, {:.0} steps/s, Δt {:.2e}", world.state.clock.time, rate, world.state.clock.dt));
        } else if progress && last_log.elapsed().as_secs_f64() > 10.0 {
            eprintln!("sphi: t = {:.4} / {end} s, step {}, {:.0} steps/s, Δt {:.2e}", world.state.clock.time, world.state.clock.step, rate, world.state.clock.dt);
            last_log = Instant::now();
        }
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    // the state the run ends in (after a non-finite field: the last good state, which the
    // world went back to), before the final rows below, which a resume cuts off again
    checkpoint::write(out_dir, &world, &LoopState { wall_before: wall(&ls), ..ls }, &out.written())?;
    let wall = wall(&ls);
    // the series end at the last state, however the run ended
    if world.state.clock.step != ls.last_probe_step {
        out.probe_row(world.state.clock.time, &sample(&world))?;
        out.energy_row(&world)?;
    }
    out.snapshot_if_new(&world)?;
    let fluid0 = ls.fluid0 as usize;
    match result {
        Ok(()) => {
            out.summary(case, &world, wall, fluid0, "completed")?;
            if progress {
                let steps = world.state.clock.step - steps0;
                eprintln!(
                    "sphi: {} steps to t = {:.4} s in {:.1} s ({:.0} particle-steps/s); results in {}",
                    steps,
                    world.state.clock.time,
                    started.elapsed().as_secs_f64(),
                    steps as f64 * world.state.particles.len() as f64 / started.elapsed().as_secs_f64().max(1e-9),
                    out_dir.display()
                );
            }
            Ok(())
        }
        Err(e) => {
            let status = match &e {
                CliError::Interrupted { .. } => "interrupted".to_string(),
                e => format!("failed: {e}"),
            };
            out.summary(case, &world, wall, fluid0, &status)?;
            Err(match e {
                CliError::Solver(m) => CliError::Solver(format!(
                    "{m}; the last good state (t = {:.6} s) is in {}/{}, and `sphi resume {1}` continues from it (with --set to change the case, e.g. time.cfl)",
                    world.state.clock.time,
                    out_dir.display(),
                    checkpoint::FILE
                )),
                e => e,
            })
        }
    }
}

/// Removals listed one per line before only counting them.
const MAX_REMOVAL_LINES: usize = 10;
