//! The experiments (docs/design.md §7): each builds a plan of cases from its arguments, runs
//! it with the runner and collects the case results into its report, which `render`
//! publishes; `diff` reads two reports back and matches them.

pub(crate) mod bank;
pub(crate) mod blow_up;
pub(crate) mod compare;
pub(crate) mod convergence;
pub(crate) mod defaults;
pub(crate) mod diff;
pub(crate) mod frontier;
pub(crate) mod frontier_axes;
pub(crate) mod frontier_search;
pub(crate) mod gauge_metrics;
pub(crate) mod options;
pub(crate) mod perf;
pub(crate) mod perf_limits;
pub(crate) mod perf_roofline;
pub(crate) mod phases;
pub(crate) mod precision;
pub(crate) mod precision_diff;
pub(crate) mod rho;
pub(crate) mod setup;
pub(crate) mod single_run;
pub(crate) mod snapshot;
pub(crate) mod spheric;
pub(crate) mod stability;
pub(crate) mod stats;
pub(crate) mod sweep_rho;
pub(crate) mod tune_rho;
pub(crate) mod validate;
pub(crate) mod verdict;
pub(crate) mod work_precision;
