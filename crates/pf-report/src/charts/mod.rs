//! The charts of each report, built from the schema alone (so `pfbench plot` redraws them
//! from the JSON), and the parts of the chart layer too long to keep in `chart.rs`.

pub mod axes;
pub mod compare;
pub mod convergence;
pub mod stability;
pub mod sweep;
pub mod validation;
