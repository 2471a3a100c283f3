//! pf-schema: the results schema (docs/design.md §7): every file an experiment writes and reads back,
//! as typed serde structs read and written by the same types. Nothing here runs anything.

pub mod case;
pub mod compare;
pub mod convergence;
pub mod diff;
pub mod figures;
pub mod metadata;
pub mod output;
pub mod perf;
pub mod plan;
pub mod read;
pub mod real;
pub mod spread;
pub mod stability;
pub mod status;
pub mod steps;
pub mod sweep;
pub mod validation;

/// The version written into every report, summary and plan; readers accept it and older.
pub const SCHEMA_VERSION: u32 = 1;
