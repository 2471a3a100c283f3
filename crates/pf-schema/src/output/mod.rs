//! Where results go on disk (docs/design.md §6): result directories, atomic files, the
//! per-step CSV, the gauges' CSV. Knows nothing of experiments.

pub mod dir;
pub mod files;
pub mod gauges_csv;
pub mod inputs;
pub mod steps_csv;
