//! Markdown tables and printed text of every report, read from the schema only.

pub(crate) mod compare;
pub(crate) mod convergence;
pub(crate) mod diff;
pub(crate) mod frontier;
pub(crate) mod numbers;
pub(crate) mod perf;
pub(crate) mod perf_roofline;
pub(crate) mod precision;
pub(crate) mod precision_groups;
pub(crate) mod run;
pub(crate) mod stability;
pub(crate) mod steal;
pub(crate) mod sweep;
pub(crate) mod validation;
