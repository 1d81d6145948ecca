//! The `sphi` command line. `main` is a thin wrapper around [`run`], which the Python
//! module also calls for its `sphi` console command.

pub mod bench_cmd;
pub mod checkpoint;
mod filter_cmd;
pub mod initial;
pub mod mesh;
pub mod output;
pub mod run_cmd;
pub mod wave;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "sphi",
    version,
    about = "SPH-i: de-filtered smoothed particle hydrodynamics",
    long_about = None,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// `sphi CASE.toml [--set k=v] [--out DIR]` is `sphi run CASE.toml ...`
    #[command(flatten)]
    pub run: Option<run_cmd::RunArgs>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a case file
    Run(run_cmd::RunArgs),
    /// Continue a run from its checkpoint (RUN_DIR/checkpoint.h5), appending to its outputs
    Resume(run_cmd::ResumeArgs),
    /// Moments, deconvolution coefficients and spectra of a filter (thesis ch. 3, Fig 3.7)
    Filter(filter_cmd::FilterArgs),
    /// Time the phases of a step for standard SPH and SPH-i at several particle and thread
    /// counts (docs/BENCHMARKS.md)
    Bench(bench_cmd::BenchArgs),
}

/// Run the CLI on `args` (including the program name); returns the process exit code.
/// Errors are printed as one line on stderr, never a panic. SIGINT and SIGTERM end a run
/// cleanly after the current step (last snapshot, series and summary written, files
/// closed; exit code 130); a second signal ends the process at once.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let flag = Arc::new(AtomicBool::new(false));
    let mut registered = false;
    // the handlers go in when a time loop first asks (other commands keep the default
    // action); a second signal while the first is being handled ends the process at once
    let mut stop = move || {
        if !registered {
            registered = true;
            for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
                // if registration fails the default action remains: still stops, less tidily
                let _ = signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&flag));
                let _ = signal_hook::flag::register(sig, Arc::clone(&flag));
            }
        }
        flag.load(Ordering::Relaxed)
    };
    run_with(args, &mut stop)
}

/// [`run`] with a caller's stop rule instead of the signal handlers.
pub fn run_with<I, T>(args: I, stop: &mut (dyn FnMut() -> bool + Send)) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let result = match (cli.command, cli.run) {
        (Some(Command::Filter(a)), _) => filter_cmd::run(&a),
        (Some(Command::Bench(a)), _) => bench_cmd::run(&a),
        (Some(Command::Run(a)), _) | (None, Some(a)) => run_cmd::with_threads(a.threads, || run_cmd::run(&a, stop)),
        (Some(Command::Resume(a)), _) => run_cmd::with_threads(a.threads, || run_cmd::resume(&a.dir, &a.set, !a.quiet, stop)),
        (None, None) => Err(CliError::Usage("give a case file (sphi CASE.toml) or a command; see sphi --help".into())),
    };
    match result {
        Ok(()) => 0,
        Err(e @ CliError::Interrupted { .. }) => {
            eprintln!("sphi: {e}");
            130
        }
        Err(e) => {
            eprintln!("sphi: error: {e}");
            1
        }
    }
}

/// Errors of the CLI.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Filter(#[from] sphi_core::FilterError),
    #[error(transparent)]
    Kernel(#[from] sphi_core::KernelError),
    #[error("{0}")]
    Usage(String),
    #[error("writing {path}: {source}")]
    Hdf5 { path: String, source: hdf5::Error },
    #[error("{0}")]
    Json(#[from] serde_json::Error),
    #[error("{0}")]
    Case(String),
    /// the case's geometry cannot be built (from [`run_cmd::simulate`])
    #[error("{0}")]
    Setup(sphi_core::case::CaseError),
    #[error("{0}")]
    Solver(String),
    #[error("{0}")]
    Io(String),
    #[error("interrupted at t = {time:.6} s; the results so far are in {dir}; continue with: sphi resume {dir}")]
    Interrupted { time: f64, dir: String },
}
