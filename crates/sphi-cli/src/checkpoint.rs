//! Checkpoints: the complete state of a run in `RUN_DIR/checkpoint.h5`, from which
//! `sphi resume RUN_DIR` continues bit-identically (issue 9).
//!
//! What "complete" means: the world's run state ([`sphi_core::time::RunState`]: the
//! particles, every field, and the scalars — clock, works, guard counters — which are
//! written and read by name through serde, so a new one cannot be missed); the
//! integrator's half-step storage is rebuilt from it at the start of the next step, and
//! the rates by one evaluation, both deterministically. The time loop adds its own state
//! (also by name): the next probe and snapshot times (accumulated sums, so stored, not
//! recomputed), and how much of each output had been written, so that rows and snapshots
//! written after the checkpoint (the final state of an interrupted run) are cut off on
//! resume.

use crate::output::{put_particles, unlocked};
use crate::CliError;
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use sphi_core::particles::{Kind, Particles, Vector};
use sphi_core::time::RunState;
use sphi_core::world::World;
use std::path::Path;

pub const FILE: &str = "checkpoint.h5";

/// The time loop's own state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoopState {
    pub next_probe: f64,
    pub next_snap: f64,
    pub last_probe_step: u64,
    /// fluid particles at the start of the run
    pub fluid0: u64,
    /// wall-clock seconds spent before this session
    pub wall_before: f64,
}

/// How much of each output a checkpoint covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Written {
    pub probe_bytes: u64,
    pub energy_bytes: u64,
    pub snapshots: u64,
}

/// A checkpoint as read back.
pub struct Checkpoint<const D: usize> {
    pub state: RunState<D>,
    pub loop_state: LoopState,
    pub written: Written,
    pub version: String,
}

impl<const D: usize> Checkpoint<D> {
    /// Put the checkpointed state into a world freshly built from the same case.
    pub fn restore(self, w: &mut World<D>) {
        let time = self.state.clock.time;
        w.state = self.state;
        // the rates at the checkpointed state, with time-dependent forcing at its time
        w.eval_time = time;
        w.evaluate();
    }
}

/// The named scalars of a value (its serde fields), as HDF5 attributes of `f`: integers as
/// u64, the others as f64.
fn put_scalars<T: Serialize>(f: &hdf5::File, value: &T, e: &impl Fn(hdf5::Error) -> CliError) -> Result<(), CliError> {
    let serde_json::Value::Object(map) = serde_json::to_value(value)? else { return Ok(()) };
    for (name, v) in map {
        match v.as_u64() {
            Some(u) => f.new_attr::<u64>().create(name.as_str()).and_then(|a| a.write_scalar(&u)).map_err(e)?,
            None => {
                let x = v.as_f64().unwrap_or(f64::NAN);
                f.new_attr::<f64>().create(name.as_str()).and_then(|a| a.write_scalar(&x)).map_err(e)?
            }
        }
    }
    Ok(())
}

/// Every numeric attribute of `f` by name (the inverse of [`put_scalars`]).
fn scalars(f: &hdf5::File, e: &impl Fn(hdf5::Error) -> CliError) -> Result<serde_json::Map<String, serde_json::Value>, CliError> {
    let mut map = serde_json::Map::new();
    for name in f.attr_names().map_err(e)? {
        let a = f.attr(&name).map_err(e)?;
        let ty = a.dtype().map_err(e)?;
        let v = if ty.is::<u64>() {
            serde_json::Value::from(a.read_scalar::<u64>().map_err(e)?)
        } else if ty.is::<f64>() {
            serde_json::Value::from(a.read_scalar::<f64>().map_err(e)?)
        } else {
            continue;
        };
        map.insert(name, v);
    }
    Ok(map)
}

/// A value from the named scalars (fields missing from an older checkpoint take their
/// serde defaults).
fn from_scalars<T: DeserializeOwned>(map: &serde_json::Map<String, serde_json::Value>, path: &Path) -> Result<T, CliError> {
    serde_json::from_value(serde_json::Value::Object(map.clone())).map_err(|x| CliError::Io(format!("{}: damaged checkpoint ({x})", path.display())))
}

fn err(path: &Path) -> impl Fn(hdf5::Error) -> CliError + '_ {
    move |source| CliError::Hdf5 { path: path.display().to_string(), source }
}

/// Write `RUN_DIR/checkpoint.h5` atomically (a temporary file renamed over the old one:
/// a crash while writing leaves the previous checkpoint intact).
pub fn write<const D: usize>(dir: &Path, w: &World<D>, ls: &LoopState, written: &Written) -> Result<(), CliError> {
    let path = dir.join(FILE);
    let tmp = dir.join("checkpoint.h5.tmp");
    let e = err(&tmp);
    {
        let f = unlocked().create(&tmp).map_err(&e)?;
        put_scalars(&f, &w.state, &e)?;
        put_scalars(&f, ls, &e)?;
        put_scalars(&f, written, &e)?;
        let vers = sphi_core::VERSION.parse::<hdf5::types::VarLenUnicode>().unwrap_or_default();
        f.new_attr::<hdf5::types::VarLenUnicode>().create("sphi_version").and_then(|a| a.write_scalar(&vers)).map_err(&e)?;
        put_particles(&f, &w.state.particles, true).map_err(&e)?;
        f.close().map_err(&e)?;
    }
    std::fs::rename(&tmp, &path).map_err(|x| CliError::Io(format!("{}: {x}", path.display())))
}

/// An error unless `RUN_DIR/checkpoint.h5` exists.
pub fn check_exists(dir: &Path) -> Result<(), CliError> {
    if dir.join(FILE).exists() {
        return Ok(());
    }
    Err(CliError::Usage(format!(
        "{} has no {FILE}: nothing to resume (a run writes one every output.checkpoint_every_minutes and when it ends)",
        dir.display()
    )))
}

/// Read `RUN_DIR/checkpoint.h5` of a D-dimensional run.
pub fn read<const D: usize>(dir: &Path) -> Result<Checkpoint<D>, CliError> {
    let path = dir.join(FILE);
    check_exists(dir)?;
    let e = err(&path);
    let f = unlocked().open(&path).map_err(&e)?;
    let d1 = |name: &str| -> Result<Vec<f64>, CliError> { f.dataset(name).and_then(|d| d.read_raw::<f64>()).map_err(&e) };
    let di = |name: &str| -> Result<Vec<i32>, CliError> { f.dataset(name).and_then(|d| d.read_raw::<i32>()).map_err(&e) };
    let d2 = |name: &str| -> Result<Vec<Vector<D>>, CliError> {
        let v = d1(name)?;
        if v.len() % D != 0 {
            return Err(CliError::Io(format!("{}: damaged checkpoint ({name} is not {D}D)", path.display())));
        }
        Ok(v.chunks_exact(D).map(Vector::<D>::from_column_slice).collect())
    };
    let version = f
        .attr("sphi_version")
        .and_then(|a| a.read_scalar::<hdf5::types::VarLenUnicode>())
        .map(|s| s.as_str().to_string())
        .map_err(&e)?;
    let bad = |what: &str| CliError::Io(format!("{}: damaged checkpoint ({what})", path.display()));
    let kind = di("kind")?
        .into_iter()
        .map(|k| usize::try_from(k).ok().and_then(|k| Kind::ALL.get(k).copied()).ok_or_else(|| bad("particle kind")))
        .collect::<Result<Vec<_>, _>>()?;
    let kind_len = kind.len();
    let (vel, rho, pr) = (d2("velocity")?, d1("density")?, d1("pressure")?);
    // a checkpoint written before the Verlet integrator has no previous state; it has no
    // `verlet_steps` either, so a resumed Verlet run starts with an Euler step, which does
    // not read it
    let (vel_prev, rho_prev, p_prev) = if f.link_exists("velocity_previous") {
        (d2("velocity_previous")?, d1("density_previous")?, d1("pressure_previous")?)
    } else {
        (vel.clone(), rho.clone(), pr.clone())
    };
    let p = Particles {
        pos: d2("position")?,
        vel,
        rho,
        p: pr,
        vel_prev,
        rho_prev,
        p_prev,
        mass: d1("mass")?,
        kind,
        flag: di("flag")?,
        rho_s: d1("density_smoothed")?,
        p_s: d1("pressure_smoothed")?,
        vel_s: d2("velocity_smoothed")?,
        normal: d2("normal")?,
        completeness: d1("completeness")?,
        dry: di("dry")?.into_iter().map(|d| d != 0).collect(),
        // ψ and id came with sphi 0.1.0's wave work: a checkpoint written before has
        // neither (no particle had entered a control volume; ids are the set-up order)
        psi: if f.link_exists("psi") { di("psi")?.into_iter().map(|d| d != 0).collect() } else { vec![false; kind_len] },
        id: if f.link_exists("id") { di("id")?.into_iter().map(|d| d as u32).collect() } else { (0..kind_len as u32).collect() },
    };
    let n = p.pos.len();
    let lens = [p.vel.len(), p.rho.len(), p.p.len(), p.mass.len(), p.kind.len(), p.flag.len(), p.rho_s.len(), p.p_s.len()];
    let lens2 = [p.vel_s.len(), p.normal.len(), p.completeness.len(), p.dry.len(), p.psi.len(), p.id.len(), p.vel_prev.len(), p.rho_prev.len(), p.p_prev.len()];
    if lens.iter().chain(lens2.iter()).any(|&l| l != n) {
        return Err(bad("fields of different lengths"));
    }
    let map = scalars(&f, &e)?;
    let mut state: RunState<D> = from_scalars(&map, &path)?;
    state.particles = p;
    Ok(Checkpoint { state, loop_state: from_scalars(&map, &path)?, written: from_scalars(&map, &path)?, version })
}
