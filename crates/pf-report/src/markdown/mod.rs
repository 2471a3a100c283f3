//! Markdown tables and printed text of every report, read from the schema only.

pub mod compare;
pub mod convergence;
pub mod diff;
pub mod numbers;
pub mod perf;
pub mod run;
pub mod stability;
pub mod steal;
pub mod sweep;
pub mod validation;
