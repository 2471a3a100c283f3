//! The charts of each report, built from the schema alone (so `pfbench plot` redraws them
//! from the JSON).

pub mod compare;
pub mod convergence;
pub mod stability;
pub mod sweep;
pub mod validation;
