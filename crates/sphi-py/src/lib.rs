//! Python bindings: the native module `sphi._sphi`. The public API is the pure-Python
//! package `sphi` (crates/sphi-py/python/sphi), which wraps these functions.
#![forbid(unsafe_code)]

use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphi_core::filters::filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter};
use sphi_core::filters::table::{MomentTable, SpectrumReport};
use sphi_core::filters::spectrum;
use sphi_core::KernelSpec;

fn err(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn deconvolution(s: &str) -> PyResult<Deconvolution> {
    match s {
        "exact" => Ok(Deconvolution::Exact),
        "gaussian-series" => Ok(Deconvolution::GaussianSeries),
        o => Err(err(format!("unknown deconvolution `{o}` (known: exact, gaussian-series)"))),
    }
}

fn spec(kernel: &str, p: Option<u32>, cutoff: Option<f64>) -> PyResult<KernelSpec> {
    KernelSpec::from_name(kernel, p, cutoff).map_err(err)
}

/// Moments of the exact and approximate deconvolution filters (Fig 3.7).
#[pyfunction]
#[pyo3(signature = (kernel="rational", p=None, order=4, dim=2, deconvolution="exact", cutoff=None))]
fn filter_moments<'py>(
    py: Python<'py>,
    kernel: &str,
    p: Option<u32>,
    order: usize,
    dim: usize,
    deconvolution: &str,
    cutoff: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if !(2..=3).contains(&dim) {
        return Err(err(format!("dim must be 2 or 3, got {dim}")));
    }
    if order > 12 {
        return Err(err(format!("order must be at most 12, got {order}")));
    }
    let kind = self::deconvolution(deconvolution)?;
    let t = MomentTable::new(&spec(kernel, p, cutoff)?, dim, order, kind).map_err(err)?;
    let d = PyDict::new(py);
    d.set_item("kernel", &t.kernel)?;
    d.set_item("p", t.p)?;
    d.set_item("dim", t.dim)?;
    d.set_item("order", t.order)?;
    d.set_item("J", t.j.clone().into_pyarray(py))?;
    d.set_item("M", t.m.clone().into_pyarray(py))?;
    d.set_item("L_exact", t.l_exact.clone().into_pyarray(py))?;
    d.set_item("M_tilde", t.m_tilde.clone().into_pyarray(py))?;
    let rows: Vec<Vec<f64>> = t.l_approx.clone();
    let arr = PyArray2::from_vec2(py, &rows).map_err(err)?;
    d.set_item("L_approx", arr)?;
    d.set_item("warnings", t.warnings.clone())?;
    Ok(d)
}

/// c_dissip, c_instab (3.89)–(3.90), identity error and the positivity scan of ŵ.
#[pyfunction]
#[allow(clippy::too_many_arguments)] // mirrors the Python keyword arguments
#[pyo3(signature = (kernel="rational", p=None, order=4, dim=2, kc=std::f64::consts::PI, deconvolution="exact", cutoff=None))]
fn filter_spectrum<'py>(
    py: Python<'py>,
    kernel: &str,
    p: Option<u32>,
    order: usize,
    dim: usize,
    kc: f64,
    deconvolution: &str,
    cutoff: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if !(2..=3).contains(&dim) {
        return Err(err(format!("dim must be 2 or 3, got {dim}")));
    }
    if !(kc.is_finite() && kc > 0.0 && kc <= 40.0) {
        return Err(err(format!("kc must be in (0, 40], got {kc}")));
    }
    let kind = self::deconvolution(deconvolution)?;
    let s = spec(kernel, p, cutoff)?;
    let r = py.detach(|| SpectrumReport::new(&s, dim, order, kind, kc)).map_err(err)?;
    let d = PyDict::new(py);
    d.set_item("kernel", &r.kernel)?;
    d.set_item("dim", r.dim)?;
    d.set_item("kc", r.kc)?;
    d.set_item("c_dissip", r.c_dissip.clone().into_pyarray(py))?;
    d.set_item("c_instab", r.c_instab.clone().into_pyarray(py))?;
    d.set_item("identity_error", r.identity_error.clone().into_pyarray(py))?;
    d.set_item("positive_definite", r.positivity.positive_definite)?;
    d.set_item("w_hat_min", r.positivity.min_value)?;
    d.set_item("w_hat_min_at", r.positivity.min_at)?;
    d.set_item("first_negative", r.positivity.first_negative)?;
    Ok(d)
}

/// The steady nonlinear wave of a stream-function paddle (sphi_core::waves::stream_function):
/// of period T, or (`period=None`) of the given wavelength, as a periodic box holds it.
#[pyfunction]
#[pyo3(signature = (period, depth, height, g=9.81, modes=sphi_core::waves::wavemaker::STREAM_MODES, wavelength=None))]
fn stream_wave<'py>(py: Python<'py>, period: Option<f64>, depth: f64, height: f64, g: f64, modes: usize, wavelength: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
    let (given, value) = match (period, wavelength) {
        (Some(t), None) => ("period", t),
        (None, Some(l)) => ("wavelength", l),
        _ => return Err(err("give the period or the wavelength (period=None), not both")),
    };
    for (name, v) in [(given, value), ("depth", depth), ("height", height), ("g", g)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(err(format!("{name} must be positive and finite, got {v}")));
        }
    }
    if !(4..=64).contains(&modes) {
        return Err(err(format!("modes must be in 4..=64, got {modes}")));
    }
    use sphi_core::waves::stream_function::StreamWave;
    let w = py
        .detach(|| if given == "period" { StreamWave::solve(value, depth, height, g, modes) } else { StreamWave::solve_for_wavelength(value, depth, height, g, modes) })
        .map_err(err)?;
    let d = PyDict::new(py);
    d.set_item("period", w.period)?;
    d.set_item("wavelength", w.wavelength())?;
    d.set_item("k", w.k)?;
    d.set_item("celerity", w.celerity)?;
    d.set_item("frame_speed", w.frame_speed)?;
    d.set_item("coefficients", w.e.clone().into_pyarray(py))?;
    d.set_item("stream_coefficients", w.b.clone().into_pyarray(py))?;
    d.set_item("bernoulli", w.bernoulli)?;
    d.set_item("x_start", w.up_crossing())?;
    d.set_item("stroke", w.paddle().stroke())?;
    // the stroke of (8.4) with (8.5), as summary.json's linear design gives it
    d.set_item("linear_stroke", sphi_core::waves::wavemaker::WaveDesign::new(w.period, depth, Some(height), None, g, 1000.0).stroke)?;
    d.set_item("series", PyStreamWave { w, g })?;
    Ok(d)
}

/// The Fourier series of a solved stream-function wave, evaluated on numpy arrays of X (m,
/// from a crest, in the wave's frame) and y (m above the bed): the one implementation of
/// the series, which the Python `StreamWave` broadcasts and shifts to the flume's x and t.
#[pyclass(name = "StreamWaveSeries", module = "sphi._sphi", frozen)]
struct PyStreamWave {
    w: sphi_core::waves::stream_function::StreamWave,
    g: f64,
}

/// f applied pairwise to two arrays of one length.
fn map2<'py, const K: usize>(x: PyReadonlyArray1<'py, f64>, y: PyReadonlyArray1<'py, f64>, f: impl Fn(f64, f64) -> [f64; K]) -> PyResult<[Vec<f64>; K]> {
    let (x, y) = (x.as_slice().map_err(err)?, y.as_slice().map_err(err)?);
    if x.len() != y.len() {
        return Err(err(format!("x and y have different lengths ({} and {})", x.len(), y.len())));
    }
    let mut out: [Vec<f64>; K] = std::array::from_fn(|_| Vec::with_capacity(x.len()));
    for (&a, &b) in x.iter().zip(y) {
        for (o, v) in out.iter_mut().zip(f(a, b)) {
            o.push(v);
        }
    }
    Ok(out)
}

#[pymethods]
impl PyStreamWave {
    /// Surface elevation above the mean level, η(X) − e_0.
    fn elevation<'py>(&self, py: Python<'py>, x: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map(py, x, |q| self.w.surface(q).0 - self.w.e[0])
    }
    /// Velocity (u, v) in the fixed flume.
    fn velocity<'py>(&self, py: Python<'py>, x: PyReadonlyArray1<'py, f64>, y: PyReadonlyArray1<'py, f64>) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        let [u, v] = map2(x, y, |a, b| {
            let (u, v) = self.w.velocity(a, b);
            [u, v]
        })?;
        Ok((u.into_pyarray(py), v.into_pyarray(py)))
    }
    /// Gauge pressure over density p/ρ (Bernoulli in the wave's frame).
    fn pressure_over_density<'py>(&self, py: Python<'py>, x: PyReadonlyArray1<'py, f64>, y: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let [p] = map2(x, y, |a, b| [self.w.pressure_over_density(a, b, self.g)])?;
        Ok(p.into_pyarray(py))
    }
}

/// A convolution filter w with its deconvolution filters φ_n, evaluated on numpy arrays.
#[pyclass(name = "Filter", module = "sphi._sphi", frozen)]
struct PyFilter {
    w: ConvolutionFilter,
}

impl PyFilter {
    fn deconvolution_filter(&self, n: usize, deconvolution: &str) -> PyResult<DeconvolutionFilter> {
        DeconvolutionFilter::new(self.w.clone(), n, self::deconvolution(deconvolution)?).map_err(err)
    }
}

fn map<'py>(py: Python<'py>, x: PyReadonlyArray1<'py, f64>, f: impl Fn(f64) -> f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v: Vec<f64> = x.as_slice().map_err(err)?.iter().map(|&q| f(q)).collect();
    Ok(v.into_pyarray(py))
}

#[pymethods]
impl PyFilter {
    #[new]
    #[pyo3(signature = (kernel="rational", p=None, dim=2, cutoff=None))]
    fn new(kernel: &str, p: Option<u32>, dim: usize, cutoff: Option<f64>) -> PyResult<Self> {
        if !(1..=3).contains(&dim) {
            return Err(err(format!("dim must be 1, 2 or 3, got {dim}")));
        }
        Ok(PyFilter { w: ConvolutionFilter::from_spec(&spec(kernel, p, cutoff)?, dim).map_err(err)? })
    }
    #[getter]
    fn name(&self) -> String {
        self.w.kernel().name()
    }
    #[getter]
    fn dim(&self) -> usize {
        self.w.dim()
    }
    #[getter]
    fn support(&self) -> f64 {
        self.w.support()
    }
    #[getter]
    fn alpha(&self) -> f64 {
        self.w.alpha()
    }
    #[getter]
    fn max_order(&self) -> usize {
        sphi_core::filters::kernel::max_order(self.w.kernel())
    }
    fn w<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map(py, q, |x| self.w.w(x))
    }
    fn dw<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map(py, q, |x| self.w.dw_dq(x))
    }
    fn laplacian<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>, k: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if k > sphi_core::filters::filter::MAX_LAPLACIAN_POWER {
            return Err(err(format!("k must be at most {}", sphi_core::filters::filter::MAX_LAPLACIAN_POWER)));
        }
        map(py, q, |x| self.w.laplacian_pow(x, k).0)
    }
    #[pyo3(signature = (q, n, deconvolution="exact"))]
    fn phi<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>, n: usize, deconvolution: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let f = self.deconvolution_filter(n, deconvolution)?;
        map(py, q, |x| f.phi(x))
    }
    #[pyo3(signature = (q, n, deconvolution="exact"))]
    fn dphi<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>, n: usize, deconvolution: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let f = self.deconvolution_filter(n, deconvolution)?;
        map(py, q, |x| f.dphi_dq(x))
    }
    fn w_hat<'py>(&self, py: Python<'py>, k: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map(py, k, |x| spectrum::fourier(&self.w, x))
    }
    #[pyo3(signature = (k, n, deconvolution="exact"))]
    fn phi_hat<'py>(&self, py: Python<'py>, k: PyReadonlyArray1<'py, f64>, n: usize, deconvolution: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let f = DeconvolutionFilter::new_unchecked(self.w.clone(), n, self::deconvolution(deconvolution)?);
        map(py, k, |x| spectrum::fourier_deconvolution(&f, x))
    }
    fn moments<'py>(&self, py: Python<'py>, kmax: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if kmax > 30 {
            return Err(err("kmax must be at most 30"));
        }
        Ok(self.w.moments(kmax).into_pyarray(py))
    }
    fn __repr__(&self) -> String {
        format!("Filter({}, dim={})", self.w.kernel().name(), self.w.dim())
    }
}

/// Run the `sphi` command line with the given arguments (argv[0] included); returns the
/// exit code. The GIL is released while it runs; SIGINT/SIGTERM end a run as in the binary
/// (this is the `sphi` console script's entry point).
#[pyfunction]
fn cli(py: Python<'_>, argv: Vec<String>) -> i32 {
    py.detach(|| sphi_cli::run(argv))
}

pyo3::create_exception!(_sphi, CaseError, PyValueError, "A case file or value is invalid; the message names the key.");

fn case_err(e: impl std::fmt::Display) -> PyErr {
    CaseError::new_err(e.to_string())
}

/// Parse, apply `overrides` ("dotted.key=value") and validate a case; returns the case as
/// complete TOML (every default written out). Raises CaseError naming the key.
#[pyfunction]
#[pyo3(signature = (text, overrides=Vec::new()))]
fn case_normalize(text: &str, overrides: Vec<String>) -> PyResult<String> {
    let case = sphi_core::case::Case::from_toml_str(text, &overrides).map_err(case_err)?;
    Ok(case.to_toml())
}

fn to_toml_value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyString, PyTuple};
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let k: String = k.extract().map_err(|_| case_err(format!("`{key}`: keys must be strings")))?;
            let sub = if key.is_empty() { k.clone() } else { format!("{key}.{k}") };
            t.insert(k, to_toml_value(&x, &sub)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            a.push(to_toml_value(&x?, &format!("{key}.{i}"))?);
        }
        return Ok(toml::Value::Array(a));
    }
    // numpy scalars and other numbers
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(case_err(format!("`{key}`: cannot put a {} into a case file", v.get_type().name()?)))
}

/// A case from a nested dict (the structure of the TOML file); returns complete TOML.
#[pyfunction]
fn case_from_dict(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let v = to_toml_value(d.as_any(), "")?;
    let text = toml::to_string(&v).map_err(case_err)?;
    case_normalize(&text, Vec::new())
}

/// A TOML value as a Python literal in TOML syntax (for `Case.set`).
#[pyfunction]
fn toml_literal(v: &Bound<'_, PyAny>) -> PyResult<String> {
    let v = to_toml_value(v, "value")?;
    Ok(v.to_string())
}

fn to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = pyo3::types::PyList::empty(py);
            for x in a {
                l.append(to_py(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A TOML document as nested dicts and lists.
#[pyfunction]
fn toml_to_dict<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let t: toml::Table = text.parse().map_err(case_err)?;
    to_py(py, &toml::Value::Table(t))
}

/// Run a case (complete TOML) into `out`. The GIL is released while the solver runs; every
/// 0.1 s of wall time the thread takes it back to let Python handle signals, so Ctrl-C ends
/// the run cleanly (checkpoint, last snapshot and summary written, files closed) and then
/// raises KeyboardInterrupt. Solver failures raise RuntimeError (the results so far stay on
/// disk). Into a directory that holds an earlier run's results it raises FileExistsError
/// unless `overwrite`.
#[pyfunction]
#[pyo3(signature = (text, out, progress=true, overwrite=false, threads=None))]
fn run_case(py: Python<'_>, text: &str, out: &str, progress: bool, overwrite: bool, threads: Option<i64>) -> PyResult<()> {
    let threads = thread_count(threads)?;
    let case = sphi_core::case::Case::from_toml_str(text, &[]).map_err(case_err)?;
    let dir = std::path::Path::new(out);
    sphi_cli::run_cmd::check_fresh(dir, overwrite, "overwrite=True").map_err(|e| pyo3::exceptions::PyFileExistsError::new_err(e.to_string()))?;
    with_signals(py, threads, |stop| sphi_cli::run_cmd::simulate(&case, dir, progress, stop))
}

/// Continue the run in `out` from its checkpoint, with `overrides` ("dotted.key=value")
/// applied to its case, appending to its outputs (as `sphi resume`).
#[pyfunction]
#[pyo3(signature = (out, overrides, progress=true, threads=None))]
fn resume_case(py: Python<'_>, out: &str, overrides: Vec<String>, progress: bool, threads: Option<i64>) -> PyResult<()> {
    let threads = thread_count(threads)?;
    with_signals(py, threads, |stop| sphi_cli::run_cmd::resume(std::path::Path::new(out), &overrides, progress, stop))
}

/// `threads=` of `run`/`resume`: None (rayon's default pool) or a count of 1 to 65535.
fn thread_count(threads: Option<i64>) -> PyResult<Option<u16>> {
    match threads {
        None => Ok(None),
        Some(n) => match u16::try_from(n) {
            Ok(n) if n >= 1 => Ok(Some(n)),
            _ => Err(PyValueError::new_err(format!("threads must be a count from 1 to 65535, got {n}"))),
        },
    }
}

/// Run `f` without the GIL on `threads` workers (None: rayon's default pool), with a stop
/// rule that lets Python handle signals every 0.1 s; CLI errors become Python exceptions.
/// Python runs its signal handlers on the main thread only, so with a pool of its own the
/// solver runs on a thread of that pool while this thread polls them.
fn with_signals<F>(py: Python<'_>, threads: Option<u16>, f: F) -> PyResult<()>
where
    F: FnOnce(&mut dyn FnMut() -> bool) -> Result<(), sphi_cli::CliError> + Send,
{
    use std::sync::atomic::{AtomicBool, Ordering};
    let mut pending: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut check = || {
            Python::attach(|py| py.check_signals()).map_err(|e| pending = Some(e)).is_err()
        };
        let Some(n) = threads else {
            let mut last = std::time::Instant::now();
            let mut stop = || {
                if last.elapsed().as_secs_f64() < 0.1 {
                    return false;
                }
                last = std::time::Instant::now();
                check()
            };
            return f(&mut stop);
        };
        let flag = AtomicBool::new(false);
        std::thread::scope(|s| {
            let solver = s.spawn(|| sphi_cli::run_cmd::with_threads(Some(n), || f(&mut || flag.load(Ordering::Relaxed))));
            let mut last = std::time::Instant::now();
            while !solver.is_finished() {
                std::thread::sleep(std::time::Duration::from_millis(10));
                if !flag.load(Ordering::Relaxed) && last.elapsed().as_secs_f64() >= 0.1 {
                    last = std::time::Instant::now();
                    if check() {
                        flag.store(true, Ordering::Relaxed);
                    }
                }
            }
            solver.join().unwrap_or_else(|_| Err(sphi_cli::CliError::Solver("the solver's thread panicked".into())))
        })
    });
    match result {
        Ok(()) => Ok(()),
        Err(sphi_cli::CliError::Interrupted { .. }) => {
            Err(pending.unwrap_or_else(|| pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted")))
        }
        Err(sphi_cli::CliError::Case(m)) => Err(case_err(m)),
        Err(sphi_cli::CliError::Setup(e)) => Err(case_err(e)),
        Err(sphi_cli::CliError::Usage(m)) => Err(pyo3::exceptions::PyFileNotFoundError::new_err(m)),
        Err(e) => Err(pyo3::exceptions::PyRuntimeError::new_err(e.to_string())),
    }
}

/// The snapshots of a particles.h5: list of (group, time, step).
#[pyfunction]
fn snapshot_index(path: &str) -> PyResult<Vec<(String, f64, u64)>> {
    sphi_cli::output::snapshot_index(std::path::Path::new(path)).map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
}

/// One snapshot's fields as numpy arrays.
#[pyfunction]
fn read_snapshot<'py>(py: Python<'py>, path: &str, group: &str) -> PyResult<Bound<'py, PyDict>> {
    use sphi_cli::output::FieldData;
    let fields = sphi_cli::output::read_snapshot(std::path::Path::new(path), group)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))?;
    let d = PyDict::new(py);
    for (name, data) in fields {
        match data {
            FieldData::F64(shape, v) => d.set_item(name, numpy::ndarray::Array::from_shape_vec(shape, v).map_err(err)?.into_pyarray(py))?,
            FieldData::I32(shape, v) => d.set_item(name, numpy::ndarray::Array::from_shape_vec(shape, v).map_err(err)?.into_pyarray(py))?,
        }
    }
    Ok(d)
}

/// The fluid particles of a case after set-up (blocks or layout, initial fields applied),
/// in set-up order: position and velocity (N×dim), x, y (and z in 3D), pressure, density,
/// mass, flag.
#[pyfunction]
fn case_particles<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyDict>> {
    let case = sphi_core::case::Case::from_toml_str(text, &[]).map_err(case_err)?;
    let init = match &case.initial.file {
        Some(f) => Some(sphi_cli::initial::load(std::path::Path::new(f)).map_err(case_err)?),
        None => None,
    };
    let meshes = sphi_cli::mesh::load(&case).map_err(case_err)?;
    match case.dim {
        3 => particles_dict(py, &sphi_core::setup::build_from::<3>(&case, init.as_ref(), &meshes).map_err(case_err)?),
        _ => particles_dict(py, &sphi_core::setup::build_from::<2>(&case, init.as_ref(), &meshes).map_err(case_err)?),
    }
}

/// [`case_particles`]'s dictionary of a world's fluid particles.
fn particles_dict<'py, const D: usize>(py: Python<'py>, w: &sphi_core::world::World<D>) -> PyResult<Bound<'py, PyDict>> {
    let p = &w.state.particles;
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i].is_fluid()).collect();
    let n = fluid.len();
    let col = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { fluid.iter().map(|&i| f(i)).collect() };
    let rows = |v: &[sphi_core::particles::Vector<D>]| -> Vec<f64> { fluid.iter().flat_map(|&i| v[i].iter().copied()).collect() };
    let d = PyDict::new(py);
    let arr = |v: Vec<f64>| numpy::ndarray::Array::from_shape_vec((n, D), v).map(|a| a.into_pyarray(py)).map_err(err);
    d.set_item("position", arr(rows(&p.pos))?)?;
    d.set_item("velocity", arr(rows(&p.vel))?)?;
    for (a, name) in ["x", "y", "z"].iter().enumerate().take(D) {
        d.set_item(*name, col(&|i| p.pos[i][a]).into_pyarray(py))?;
    }
    d.set_item("pressure", col(&|i| p.p[i]).into_pyarray(py))?;
    d.set_item("density", col(&|i| p.rho[i]).into_pyarray(py))?;
    d.set_item("mass", col(&|i| p.mass[i]).into_pyarray(py))?;
    let flag: Vec<i32> = fluid.iter().map(|&i| p.flag[i]).collect();
    d.set_item("flag", flag.into_pyarray(py))?;
    Ok(d)
}

#[pymodule]
fn _sphi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", sphi_core::VERSION)?;
    // kernel names accepted everywhere a kernel is chosen
    m.add("KERNELS", pyo3::types::PyTuple::new(m.py(), sphi_core::filters::kernel::KERNEL_NAMES)?)?;
    m.add_function(wrap_pyfunction!(filter_moments, m)?)?;
    m.add_function(wrap_pyfunction!(filter_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(cli, m)?)?;
    m.add_class::<PyFilter>()?;
    m.add_class::<PyStreamWave>()?;
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    for f in [
        wrap_pyfunction!(case_normalize, m)?,
        wrap_pyfunction!(case_from_dict, m)?,
        wrap_pyfunction!(toml_literal, m)?,
        wrap_pyfunction!(toml_to_dict, m)?,
        wrap_pyfunction!(run_case, m)?,
        wrap_pyfunction!(resume_case, m)?,
        wrap_pyfunction!(case_particles, m)?,
        wrap_pyfunction!(snapshot_index, m)?,
        wrap_pyfunction!(read_snapshot, m)?,
        wrap_pyfunction!(stream_wave, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
