//! The charts of each report, built from the schema alone (so `pfbench plot` redraws them
//! from the JSON), and the parts of the chart layer too long to keep in `chart.rs`.

pub(crate) mod axes;
pub(crate) mod compare;
pub(crate) mod convergence;
pub(crate) mod frontier;
pub(crate) mod perf;
pub(crate) mod precision;
pub(crate) mod stability;
pub(crate) mod sweep;
pub(crate) mod validation;
