//! Python bindings: the native module `sphi._sphi`. The public API is the pure-Python
//! package `sphi` (crates/sphi-py/python/sphi), which wraps these functions.
#![forbid(unsafe_code)]

use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphi_core::filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter};
use sphi_core::table::{MomentTable, SpectrumReport};
use sphi_core::{spectrum, KernelSpec};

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
        sphi_core::kernel::max_order(self.w.kernel())
    }
    fn w<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map(py, q, |x| self.w.w(x))
    }
    fn dw<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        map(py, q, |x| self.w.dw_dq(x))
    }
    fn laplacian<'py>(&self, py: Python<'py>, q: PyReadonlyArray1<'py, f64>, k: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if k > sphi_core::filter::MAX_LAPLACIAN_POWER {
            return Err(err(format!("k must be at most {}", sphi_core::filter::MAX_LAPLACIAN_POWER)));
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
/// exit code. The GIL is released while it runs.
#[pyfunction]
fn cli(py: Python<'_>, argv: Vec<String>) -> i32 {
    py.detach(|| sphi_cli::run(argv))
}

#[pymodule]
fn _sphi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", sphi_core::VERSION)?;
    // kernel names accepted everywhere a kernel is chosen
    m.add("KERNELS", pyo3::types::PyTuple::new(m.py(), sphi_core::kernel::KERNEL_NAMES)?)?;
    m.add_function(wrap_pyfunction!(filter_moments, m)?)?;
    m.add_function(wrap_pyfunction!(filter_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(cli, m)?)?;
    m.add_class::<PyFilter>()?;
    Ok(())
}
