//! HDF5 output.

use crate::CliError;
use sphi_core::filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter};
use sphi_core::{spectrum, KernelSpec};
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
    let max = sphi_core::kernel::max_order(w.kernel()).min(order);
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
