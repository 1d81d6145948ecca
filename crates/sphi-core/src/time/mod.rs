//! Time integration: the predictor–corrector ([`integrator`]), the time-step rule
//! ([`step_rule`]) and the checks after every step ([`guards`]).

pub mod guards;
pub mod integrator;
pub mod state;
pub mod step_rule;

pub use guards::{Guard, GuardRules, Removal, SolverError};
pub use integrator::Stepper;
pub use state::{Clock, Removed, RunState, Works};
pub use step_rule::StepRule;
