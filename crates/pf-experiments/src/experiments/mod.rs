//! The experiments (docs/design.md §7): each builds a plan of cases from its arguments, runs
//! it with the runner and collects the case results into its report, which `render`
//! publishes; `diff` reads two reports back and matches them.

pub mod blow_up;
pub mod compare;
pub mod convergence;
pub mod defaults;
pub mod diff;
pub mod gauge_metrics;
pub mod options;
pub mod perf;
pub mod phases;
pub mod rho;
pub mod setup;
pub mod single_run;
pub mod snapshot;
pub mod spheric;
pub mod stability;
pub mod stats;
pub mod sweep_rho;
pub mod tune_rho;
pub mod validate;
