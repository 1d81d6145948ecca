//! sphi-core: SPH-i, the de-filtered smoothed particle hydrodynamics of the thesis
//! (shared/thesis.txt). The library, no I/O:
//! * filters (ch. 3, app. B): `kernel` (one file per kernel), `filter`, `spectrum`, `table`,
//!   exact derivatives in `jet` and `laurent`;
//! * the solver: `case` → `setup` → [`world::World`], whose time loop runs
//!   {`neighbours` → `boundary` → `fit` → `dit` → integrate}, with `params`, `particles`,
//!   `kernel_table`, `motion`, `wavemaker` (with `stream_function`) and `diagnostics`;
//! * verification helpers: `lattice`, `stability`.
#![forbid(unsafe_code)]

pub mod boundary;
pub mod case;
pub mod diagnostics;
pub mod dit;
pub mod filter;
pub mod fit;
pub mod initial;
pub mod jet;
pub mod kernel;
pub mod kernel_table;
pub mod laurent;
pub mod lattice;
pub mod motion;
pub mod neighbours;
pub mod params;
pub mod particles;
pub mod quadrature;
pub mod setup;
pub mod shifting;
pub mod special;
pub mod stability;
pub mod stream_function;
pub mod spectrum;
pub mod table;
pub mod wavemaker;
pub mod world;

pub use filter::{ConvolutionFilter, Deconvolution, DeconvolutionFilter, FilterError, OperatorSeries};
pub use kernel::{Kernel, KernelError, KernelSpec};

/// sphi version string.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
