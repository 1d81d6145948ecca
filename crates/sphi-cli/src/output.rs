//! HDF5 output.

use crate::CliError;
use sphi_core::filters::filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter};
use sphi_core::filters::spectrum;
use sphi_core::KernelSpec;
use std::path::Path;

fn h5err(path: &Path) -> impl Fn(hdf5::Error) -> CliError + '_ {
    move |source| CliError::Hdf5 { path: path.display().to_string(), source }
}

/// Sampled filter profiles for plotting: `q`, `w`, `dw`, `phi` (n × q), `dphi`, and the
/// spectra `kstar`, `w_hat`, `phi_hat` (n × k), `identity` (n × k) = φ̂_n ŵ.
pub fn write_filter_profiles(
    path: &Path,
    spec: &KernelSpec,
    dim: usize,
    order: usize,
    kind: Deconvolution,
) -> Result<(), CliError> {
    let w = ConvolutionFilter::from_spec(spec, dim)?;
    let max = sphi_core::filters::kernel::max_order(w.kernel()).min(order);
    let nq = 401;
    let q: Vec<f64> = (0..nq).map(|i| w.support() * i as f64 / (nq - 1) as f64).collect();
    let k: Vec<f64> = (0..=400).map(|i| 0.05 * i as f64).collect();
    let wv: Vec<f64> = q.iter().map(|&x| w.w(x)).collect();
    let dw: Vec<f64> = q.iter().map(|&x| w.dw_dq(x)).collect();
    let what: Vec<f64> = k.iter().map(|&x| spectrum::fourier(&w, x)).collect();
    let mut phi = Vec::new();
    let mut dphi = Vec::new();
    let mut phat = Vec::new();
    let mut ident = Vec::new();
    for n in 0..=max {
        let f = DeconvolutionFilter::new(w.clone(), n, kind)?;
        for &x in &q {
            let (v, d) = f.phi_and_derivative(x);
            phi.push(v);
            dphi.push(d);
        }
        for (i, &x) in k.iter().enumerate() {
            let t = f.multiplier(x);
            phat.push(t * what[i]);
            ident.push(t * what[i] * what[i]);
        }
    }
    let e = h5err(path);
    let file = hdf5::File::create(path).map_err(&e)?;
    file.new_attr::<hdf5::types::VarLenUnicode>()
        .create("kernel")
        .and_then(|a| a.write_scalar(&w.kernel().name().parse::<hdf5::types::VarLenUnicode>().unwrap_or_default()))
        .map_err(&e)?;
    file.new_attr::<u64>().create("dim").and_then(|a| a.write_scalar(&(dim as u64))).map_err(&e)?;
    let rows = max + 1;
    let put = |name: &str, data: &[f64], shape: &[usize]| -> Result<(), CliError> {
        file.new_dataset::<f64>().shape(shape).create(name).and_then(|d| d.write_raw(data)).map_err(&e)
    };
    put("q", &q, &[nq])?;
    put("w", &wv, &[nq])?;
    put("dw", &dw, &[nq])?;
    put("phi", &phi, &[rows, nq])?;
    put("dphi", &dphi, &[rows, nq])?;
    put("kstar", &k, &[k.len()])?;
    put("w_hat", &what, &[k.len()])?;
    put("phi_hat", &phat, &[rows, k.len()])?;
    put("identity", &ident, &[rows, k.len()])?;
    Ok(())
}

/// Everything a run writes into its directory: particles.h5 + particles.xdmf (snapshots),
/// probes.csv, energy.csv, summary.json and case.toml (the resolved case).
pub struct RunOutput {
    dir: std::path::PathBuf,
    probes: std::io::BufWriter<std::fs::File>,
    energy: std::io::BufWriter<std::fs::File>,
    snapshots: Vec<(f64, u64, usize)>,
    last_step: Option<u64>,
    /// bytes written to probes.csv and energy.csv (for checkpoints)
    probe_bytes: u64,
    energy_bytes: u64,
    /// `output.reference_length`: √(g/H) and the divisor of each probe
    nondim: Option<(f64, Vec<f64>)>,
    /// the case's control volume Ω_b, if any
    control_volume: Option<sphi_core::case::ControlVolume>,
    /// the mixing cell size, with `[mixing]`
    mixing_cell: Option<f64>,
}

/// √(g/H) and each probe's scale (ρ0 g H for pressures, H for lengths), if the case sets
/// `output.reference_length` H.
fn nondim(case: &sphi_core::case::Case) -> Option<(f64, Vec<f64>)> {
    use sphi_core::case::ProbeKind;
    let h = case.output.reference_length?;
    let g = (case.physics.gravity[0].powi(2) + case.physics.gravity[1].powi(2)).sqrt();
    let scales = case
        .probe
        .iter()
        .map(|p| match p.kind {
            ProbeKind::Point | ProbeKind::Wall => case.physics.rho0 * g * h,
            ProbeKind::Gauge | ProbeKind::Front => h,
        })
        .collect();
    Some(((g / h).sqrt(), scales))
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::Io(format!("{}: {e}", path.display()))
}

/// Write a file atomically (temporary + rename), so a reader never sees half of it.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), CliError> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(io_err(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

impl RunOutput {
    pub fn create(dir: &Path, case: &sphi_core::case::Case) -> Result<Self, CliError> {
        use std::io::Write;
        std::fs::create_dir_all(dir).map_err(|e| CliError::Io(format!("cannot create the output directory {} (--out): {e}", dir.display())))?;
        write_atomic(&dir.join("case.toml"), &case.to_toml())?;
        let h5path = dir.join("particles.h5");
        let e = h5err(&h5path);
        let h5 = unlocked().create(&h5path).map_err(&e)?;
        let text = case.to_toml().parse::<hdf5::types::VarLenUnicode>().unwrap_or_default();
        h5.new_attr::<hdf5::types::VarLenUnicode>().create("case").and_then(|a| a.write_scalar(&text)).map_err(&e)?;
        let units = "position m; velocity m/s; density kg/m^3; pressure Pa; mass kg (per unit depth in 2D); time s"
            .parse::<hdf5::types::VarLenUnicode>()
            .unwrap_or_default();
        h5.new_attr::<hdf5::types::VarLenUnicode>().create("units").and_then(|a| a.write_scalar(&units)).map_err(&e)?;
        let vers = sphi_core::VERSION.parse::<hdf5::types::VarLenUnicode>().unwrap_or_default();
        h5.new_attr::<hdf5::types::VarLenUnicode>().create("sphi_version").and_then(|a| a.write_scalar(&vers)).map_err(&e)?;
        let ppath = dir.join("probes.csv");
        let mut probes = std::io::BufWriter::new(std::fs::File::create(&ppath).map_err(io_err(&ppath))?);
        let mut header = String::from("time");
        for p in &case.probe {
            header.push(',');
            header.push_str(&p.name);
        }
        if case.output.reference_length.is_some() {
            // t√(g/H), then each probe over ρ0 g H (pressures) or H (lengths)
            header.push_str(",tstar");
            for p in &case.probe {
                header.push_str(&format!(",{}_star", p.name));
            }
        }
        header.push('\n');
        probes.write_all(header.as_bytes()).map_err(io_err(&ppath))?;
        probes.flush().map_err(io_err(&ppath))?;
        let epath = dir.join("energy.csv");
        let mut energy = std::io::BufWriter::new(std::fs::File::create(&epath).map_err(io_err(&epath))?);
        let mut eheader = String::from(
            "time,kinetic,potential,boundary_work,fluid_particles,tke,dissipation,enstrophy_power,paddle_power,paddle_work,paddle_force_x,paddle_force_y,p_bf,p_nf,p_vf,p_hf,p_in,p_fs,p_rotation",
        );
        if case.control_volume.is_some() {
            eheader.push_str(",psi_particles,kinetic_b,p_in_b,accessible_power");
        }
        if case.mixing.is_some() {
            eheader.push_str(",mixing,interface_tilt_deg,interface_particles");
        }
        eheader.push('\n');
        energy.write_all(eheader.as_bytes()).map_err(io_err(&epath))?;
        energy.flush().map_err(io_err(&epath))?;
        drop(h5);
        Ok(RunOutput {
            dir: dir.to_path_buf(),
            probes,
            energy,
            snapshots: Vec::new(),
            last_step: None,
            probe_bytes: header.len() as u64,
            energy_bytes: eheader.len() as u64,
            nondim: nondim(case),
            control_volume: case.control_volume.clone(),
            mixing_cell: case.mixing.as_ref().map(|m| m.cell.unwrap_or(4.0 * case.particles.spacing)),
        })
    }

    /// Reopen a run's outputs to continue them from a checkpoint: the CSV series are cut
    /// back to what the checkpoint covers and later snapshots are removed, so that the
    /// continued run appends exactly what an uninterrupted run would have written.
    pub fn reopen(dir: &Path, case: &sphi_core::case::Case, written: &crate::checkpoint::Written) -> Result<Self, CliError> {
        write_atomic(&dir.join("case.toml"), &case.to_toml())?;
        let open = |name: &str, len: u64| -> Result<std::io::BufWriter<std::fs::File>, CliError> {
            use std::io::Seek;
            let path = dir.join(name);
            let mut f = std::fs::OpenOptions::new().write(true).open(&path).map_err(io_err(&path))?;
            let have = f.metadata().map_err(io_err(&path))?.len();
            if have < len {
                return Err(CliError::Io(format!("{}: shorter ({have} bytes) than the checkpoint says ({len})", path.display())));
            }
            f.set_len(len).map_err(io_err(&path))?;
            f.seek(std::io::SeekFrom::End(0)).map_err(io_err(&path))?;
            Ok(std::io::BufWriter::new(f))
        };
        let probes = open("probes.csv", written.probe_bytes)?;
        let energy = open("energy.csv", written.energy_bytes)?;
        let h5path = dir.join("particles.h5");
        let e = h5err(&h5path);
        let index = snapshot_index(&h5path)?;
        let keep = written.snapshots as usize;
        if index.len() < keep {
            return Err(CliError::Io(format!("{}: {} snapshots, the checkpoint says {keep}", h5path.display(), index.len())));
        }
        let h5 = unlocked().append(&h5path).map_err(&e)?;
        let mut snapshots = Vec::with_capacity(keep);
        for (k, (name, t, step)) in index.iter().enumerate() {
            if k < keep {
                let n = h5.dataset(&format!("{name}/position")).map_err(&e)?.shape()[0];
                snapshots.push((*t, *step, n));
            } else {
                h5.unlink(name).map_err(&e)?;
            }
        }
        h5.close().map_err(&e)?;
        write_atomic(&dir.join("particles.xdmf"), &xdmf(&snapshots, case.mixing.is_some(), case.dim))?;
        let last_step = snapshots.last().map(|s| s.1);
        Ok(RunOutput {
            dir: dir.to_path_buf(),
            probes,
            energy,
            snapshots,
            last_step,
            probe_bytes: written.probe_bytes,
            energy_bytes: written.energy_bytes,
            nondim: nondim(case),
            control_volume: case.control_volume.clone(),
            mixing_cell: case.mixing.as_ref().map(|m| m.cell.unwrap_or(4.0 * case.particles.spacing)),
        })
    }

    /// How much has been written (for a checkpoint).
    pub fn written(&self) -> crate::checkpoint::Written {
        crate::checkpoint::Written { probe_bytes: self.probe_bytes, energy_bytes: self.energy_bytes, snapshots: self.snapshots.len() as u64 }
    }

    pub fn probe_row(&mut self, t: f64, values: &[f64]) -> Result<(), CliError> {
        use std::io::Write;
        let path = self.dir.join("probes.csv");
        let mut row = format!("{t:.9e}");
        for v in values {
            row.push_str(&format!(",{v:.9e}"));
        }
        if let Some((rate, scales)) = &self.nondim {
            row.push_str(&format!(",{:.9e}", t * rate));
            for (v, s) in values.iter().zip(scales) {
                row.push_str(&format!(",{:.9e}", v / s));
            }
        }
        row.push('\n');
        self.probes.write_all(row.as_bytes()).map_err(io_err(&path))?;
        self.probe_bytes += row.len() as u64;
        self.probes.flush().map_err(io_err(&path))
    }

    pub fn energy_row<const D: usize>(&mut self, w: &sphi_core::world::World<D>) -> Result<(), CliError> {
        use std::io::Write;
        let path = self.dir.join("energy.csv");
        let turb = sphi_core::diagnostics::turbulence(w, eddy(w).as_deref());
        let tot = sphi_core::diagnostics::turbulence_totals(w, &turb);
        let row = format!(
            "{:.9e},{:.9e},{:.9e},{:.9e},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}\n",
            w.state.clock.time,
            w.kinetic_energy(),
            w.potential_energy(),
            w.state.works.boundary,
            w.state.particles.count(sphi_core::particles::Kind::Fluid),
            tot.tke,
            tot.dissipation,
            tot.enstrophy_power,
            w.rates.paddle_power(),
            w.state.works.paddle,
            w.rates.momentum.iter().map(|m| m.paddle_force[0]).sum::<f64>(),
            w.rates.momentum.iter().map(|m| m.paddle_force[1]).sum::<f64>()
        );
        // the power balance of ch. 7 over the whole fluid, and over Ω_b (ψ = 1)
        let pb = sphi_core::diagnostics::power_balance(w, false);
        let mut row = row.trim_end().to_string();
        for v in [pb.body, pb.normal, pb.viscous, pb.heat, pb.total(), pb.surface, pb.rotation] {
            row.push_str(&format!(",{v:.9e}"));
        }
        if let Some(cv) = &self.control_volume {
            let b = sphi_core::diagnostics::power_balance(w, true);
            let acc = cv.swept_height.map_or(0.0, |s| sphi_core::diagnostics::accessible_power(w, &cv.min, &cv.max, s));
            let n = w.state.particles.psi.iter().filter(|&&x| x).count();
            row.push_str(&format!(",{n},{:.9e},{:.9e},{acc:.9e}", b.kinetic, b.total()));
        }
        if let Some(cell) = self.mixing_cell {
            let m = sphi_core::diagnostics::mixing(w, cell);
            row.push_str(&format!(",{:.9e},{:.9e},{}", m.measure, m.tilt_deg, m.interface_particles));
        }
        row.push('\n');
        self.energy.write_all(row.as_bytes()).map_err(io_err(&path))?;
        self.energy_bytes += row.len() as u64;
        self.energy.flush().map_err(io_err(&path))
    }

    pub fn snapshot_if_new<const D: usize>(&mut self, w: &sphi_core::world::World<D>) -> Result<(), CliError> {
        if self.last_step != Some(w.state.clock.step) {
            self.snapshot(w)?;
        }
        Ok(())
    }

    /// Append snapshot k as group /snapshot_00000k and rewrite the XDMF index.
    pub fn snapshot<const D: usize>(&mut self, w: &sphi_core::world::World<D>) -> Result<(), CliError> {
        let path = self.dir.join("particles.h5");
        let e = h5err(&path);
        let k = self.snapshots.len();
        let name = format!("snapshot_{k:06}");
        // opened per snapshot and closed again, so that h5py and ParaView can read the
        // file while the run goes on (HDF5 locks a file that a writer holds open)
        let h5 = unlocked().append(&path).map_err(&e)?;
        let g = h5.create_group(&name).map_err(&e)?;
        g.new_attr::<f64>().create("time").and_then(|a| a.write_scalar(&w.state.clock.time)).map_err(&e)?;
        g.new_attr::<u64>().create("step").and_then(|a| a.write_scalar(&w.state.clock.step)).map_err(&e)?;
        put_particles(&g, &w.state.particles, false).map_err(&e)?;
        // turbulence diagnostics (4.15)–(4.19): per particle, zero on boundary particles
        let turb = sphi_core::diagnostics::turbulence(w, eddy(w).as_deref());
        let n = w.state.particles.len();
        let put1 = |nm: &str, data: &[f64]| g.new_dataset::<f64>().shape([n]).create(nm).and_then(|d| d.write_raw(data));
        put1("tke", &turb.tke).map_err(&e)?;
        put1("dissipation", &turb.dissipation).map_err(&e)?;
        put1("vorticity", &turb.vorticity).map_err(&e)?;
        if let Some(cell) = self.mixing_cell {
            let m = sphi_core::diagnostics::mixing(w, cell);
            g.new_dataset::<i32>().shape([n]).create("interface").and_then(|d| d.write_raw(&m.interface)).map_err(&e)?;
        }
        let nc = sphi_core::diagnostics::turbulence::sgs_components(D);
        let sgs: Vec<f64> = turb.sgs.iter().flat_map(|c| c[..nc].iter().copied()).collect();
        g.new_dataset::<f64>().shape([n, nc]).create("sgs").and_then(|d| d.write_raw(&sgs)).map_err(&e)?;
        drop(g);
        h5.close().map_err(&e)?;
        self.snapshots.push((w.state.clock.time, w.state.clock.step, w.state.particles.len()));
        self.last_step = Some(w.state.clock.step);
        write_atomic(&self.dir.join("particles.xdmf"), &xdmf(&self.snapshots, self.mixing_cell.is_some(), D))
    }

    pub fn summary<const D: usize>(
        &self,
        case: &sphi_core::case::Case,
        w: &sphi_core::world::World<D>,
        wall: f64,
        fluid0: usize,
        status: &str,
    ) -> Result<(), CliError> {
        use sphi_core::particles::Kind;
        let mut kinds = serde_json::Map::new();
        for k in Kind::ALL {
            kinds.insert(k.name().into(), w.state.particles.count(k).into());
        }
        // the kinds of Fig 8.22 that sphi does not create, counted as before so that
        // summary.json keeps its keys
        for k in ["ghost", "solid"] {
            kinds.insert(k.into(), 0.into());
        }
        let v = serde_json::json!({
            "case": case.name,
            "dim": D,
            "status": status,
            "particles": kinds,
            "fluid_particles_lost": fluid0 as i64 - w.state.particles.count(Kind::Fluid) as i64,
            "removed_by_guards": { "escaped": w.state.removed.escaped, "too_few_neighbours": w.state.removed.too_few_neighbours, "density_out": w.state.removed.density_out },
            "steps": w.state.clock.step,
            "simulated_time": w.state.clock.time,
            "wall_time_s": wall,
            "particle_steps_per_s": w.state.clock.step as f64 * w.state.particles.len() as f64 / wall.max(1e-9),
            "threads": rayon::current_num_threads(),
            "sphi_version": sphi_core::VERSION,
            "h": w.scheme.h,
            "dx": w.scheme.dx,
            "sound_speed": w.scheme.c,
            "kernel": case.sph.kernel,
            "order": case.sph.order,
            "scheme": w.scheme.name,
            "scheme_parts": w.scheme.describe(),
            "neighbour_search": w.neighbour_search_name(),
            "mean_neighbours": w.neighbours.pairs() as f64 / w.state.particles.len().max(1) as f64,
            "snapshots": self.snapshots.len(),
            // where this process's time went (a resumed run counts from the resume)
            "phase_seconds": {
                "neighbours": w.times.neighbours.as_secs_f64(),
                "walls": w.times.walls.as_secs_f64(),
                "fit": w.times.fit.as_secs_f64(),
                "dit_a": w.times.continuity.as_secs_f64(),
                "dit_b": w.times.momentum.as_secs_f64(),
                "integrate": w.times.integrate().as_secs_f64(),
                "steps": w.times.steps.as_secs_f64(),
                "evaluations": w.times.evaluations,
                "neighbour_searches": w.times.rebuilds,
            },
        });
        let mut v = v;
        // the measured part reads probes.csv and energy.csv back: only when the run ends,
        // not at every snapshot
        if let Some(wave) = crate::wave::summary(case, &self.dir, status != "running") {
            v["wave"] = wave;
        }
        write_atomic(&self.dir.join("summary.json"), &serde_json::to_string_pretty(&v)?)
    }
}

/// Write the particle fields as datasets of `g`: those a snapshot shows, and with `all`
/// also the ones only a checkpoint needs (normal, completeness, dry).
pub(crate) fn put_particles<const D: usize>(g: &hdf5::Group, p: &sphi_core::particles::Particles<D>, all: bool) -> hdf5::Result<()> {
    let n = p.len();
    let vec2 = |v: &[sphi_core::particles::Vector<D>]| -> Vec<f64> { v.iter().flat_map(|x| x.iter().copied()).collect() };
    let put2 = |nm: &str, data: Vec<f64>| g.new_dataset::<f64>().shape([n, D]).create(nm).and_then(|d| d.write_raw(&data));
    let put1 = |nm: &str, data: &[f64]| g.new_dataset::<f64>().shape([n]).create(nm).and_then(|d| d.write_raw(data));
    let puti = |nm: &str, data: &[i32]| g.new_dataset::<i32>().shape([n]).create(nm).and_then(|d| d.write_raw(data));
    put2("position", vec2(&p.pos))?;
    put2("velocity", vec2(&p.vel))?;
    put2("velocity_smoothed", vec2(&p.vel_s))?;
    put1("density", &p.rho)?;
    put1("pressure", &p.p)?;
    put1("density_smoothed", &p.rho_s)?;
    put1("pressure_smoothed", &p.p_s)?;
    put1("mass", &p.mass)?;
    let kind: Vec<i32> = p.kind.iter().map(|k| *k as u8 as i32).collect();
    puti("kind", &kind)?;
    puti("flag", &p.flag)?;
    let psi: Vec<i32> = p.psi.iter().map(|&d| d as i32).collect();
    puti("psi", &psi)?;
    let id: Vec<i32> = p.id.iter().map(|&d| d as i32).collect();
    puti("id", &id)?;
    if all {
        put2("velocity_previous", vec2(&p.vel_prev))?;
        put1("density_previous", &p.rho_prev)?;
        put1("pressure_previous", &p.p_prev)?;
        put2("normal", vec2(&p.normal))?;
        put1("completeness", &p.completeness)?;
        let dry: Vec<i32> = p.dry.iter().map(|&d| d as i32).collect();
        puti("dry", &dry)?;
    }
    Ok(())
}

/// The eddy viscosity of each particle in an LES run (for the dissipation diagnostic).
fn eddy<const D: usize>(w: &sphi_core::world::World<D>) -> Option<Vec<f64>> {
    w.scheme.viscosity.filter(|v| v.smagorinsky > 0.0).map(|v| w.rates.continuity.iter().map(|r| v.eddy(&r.grad_u)).collect())
}

/// The XDMF 3 index of all snapshots: a temporal collection of polyvertex grids whose
/// arrays live in particles.h5 (ParaView: "Xdmf3ReaderT" / "XDMF Reader").
/// The XDMF index of the snapshots of a `dim`-dimensional run; `interface`: they hold the
/// mixing interface marker.
pub fn xdmf(snaps: &[(f64, u64, usize)], interface: bool, dim: usize) -> String {
    let geometry = if dim == 3 { "XYZ" } else { "XY" };
    let mut s = String::from(
        "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
    );
    for (k, (t, _step, n)) in snaps.iter().enumerate() {
        let g = format!("snapshot_{k:06}");
        s.push_str(&format!("      <Grid Name=\"{g}\" GridType=\"Uniform\">\n        <Time Value=\"{t:.9e}\"/>\n"));
        s.push_str(&format!("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\"/>\n"));
        s.push_str(&format!(
            "        <Geometry GeometryType=\"{geometry}\">\n          <DataItem Dimensions=\"{n} {dim}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">particles.h5:/{g}/position</DataItem>\n        </Geometry>\n"
        ));
        for (name, ty, comps, nt) in [
            ("velocity", "Vector", dim, "Float"),
            ("velocity_smoothed", "Vector", dim, "Float"),
            ("density", "Scalar", 1, "Float"),
            ("pressure", "Scalar", 1, "Float"),
            ("density_smoothed", "Scalar", 1, "Float"),
            ("pressure_smoothed", "Scalar", 1, "Float"),
            ("mass", "Scalar", 1, "Float"),
            ("kind", "Scalar", 1, "Int"),
            ("flag", "Scalar", 1, "Int"),
            ("psi", "Scalar", 1, "Int"),
            ("id", "Scalar", 1, "Int"),
            ("tke", "Scalar", 1, "Float"),
            ("dissipation", "Scalar", 1, "Float"),
            ("vorticity", "Scalar", 1, "Float"),
            ("sgs", if dim == 3 { "Tensor6" } else { "Vector" }, sphi_core::diagnostics::turbulence::sgs_components(dim), "Float"),
            ("interface", "Scalar", 1, "Int"),
        ] {
            if name == "interface" && !interface {
                continue;
            }
            let dims = if comps == 1 { format!("{n}") } else { format!("{n} {comps}") };
            let prec = if nt == "Int" { 4 } else { 8 };
            s.push_str(&format!(
                "        <Attribute Name=\"{name}\" AttributeType=\"{ty}\" Center=\"Node\">\n          <DataItem Dimensions=\"{dims}\" NumberType=\"{nt}\" Precision=\"{prec}\" Format=\"HDF\">particles.h5:/{g}/{name}</DataItem>\n        </Attribute>\n"
            ));
        }
        s.push_str("      </Grid>\n");
    }
    s.push_str("    </Grid>\n  </Domain>\n</Xdmf>\n");
    s
}

/// HDF5 file options without file locking: a notebook holding `particles.h5` open (h5py,
/// ParaView) must not make the running simulation's next snapshot fail, nor the other way
/// round. Safe here: one writer, which only appends whole groups.
pub(crate) fn unlocked() -> hdf5::FileBuilder {
    let mut b = hdf5::File::with_options();
    b.with_fapl(|p| p.file_locking(false));
    b
}

/// One dataset of a snapshot, as read back.
pub enum FieldData {
    F64(Vec<usize>, Vec<f64>),
    I32(Vec<usize>, Vec<i32>),
}

/// The snapshots of a `particles.h5`: (group name, time, step), in the order written.
/// The file is opened read-only and closed again, so a running simulation can be read.
pub fn snapshot_index(path: &Path) -> Result<Vec<(String, f64, u64)>, CliError> {
    let e = h5err(path);
    let f = unlocked().open(path).map_err(&e)?;
    let mut names = f.member_names().map_err(&e)?;
    names.retain(|n| n.starts_with("snapshot_"));
    names.sort();
    let mut out = Vec::with_capacity(names.len());
    for n in names {
        let g = f.group(&n).map_err(&e)?;
        let t: f64 = g.attr("time").and_then(|a| a.read_scalar()).map_err(&e)?;
        let s: u64 = g.attr("step").and_then(|a| a.read_scalar()).map_err(&e)?;
        out.push((n, t, s));
    }
    Ok(out)
}

/// Every dataset of snapshot group `name`: (field name, data).
pub fn read_snapshot(path: &Path, name: &str) -> Result<Vec<(String, FieldData)>, CliError> {
    let e = h5err(path);
    let f = unlocked().open(path).map_err(&e)?;
    let g = f.group(name).map_err(&e)?;
    let mut out = Vec::new();
    for n in g.member_names().map_err(&e)? {
        let d = g.dataset(&n).map_err(&e)?;
        let shape = d.shape();
        let data = if d.dtype().map_err(&e)?.is::<i32>() {
            FieldData::I32(shape, d.read_raw::<i32>().map_err(&e)?)
        } else {
            FieldData::F64(shape, d.read_raw::<f64>().map_err(&e)?)
        };
        out.push((n, data));
    }
    Ok(out)
}
