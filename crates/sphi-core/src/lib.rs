//! sphi-core: SPH-i, the de-filtered smoothed particle hydrodynamics of the thesis
//! (shared/thesis.txt). This crate is the library: filters and kernels (ch. 3, app. B),
//! spectral analysis (3.7), and — in later modules — particles, neighbour search, the
//! FIT/DIT operators and the SPH-i equations. No I/O.
#![forbid(unsafe_code)]

pub mod filter;
pub mod jet;
pub mod kernel;
pub mod laurent;
pub mod quadrature;
pub mod special;
pub mod spectrum;
pub mod table;

pub use filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter, FilterError, OperatorSeries};
pub use kernel::{Kernel, KernelError, KernelSpec};

/// sphi version string.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
