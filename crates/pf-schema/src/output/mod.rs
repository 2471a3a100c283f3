//! Where results go on disk (docs/design.md §6): result directories, atomic files, the
//! per-step CSV, the gauges' CSV, saved start states. Knows nothing of experiments.

pub(crate) mod dir;
pub(crate) mod error;
pub(crate) mod files;
pub(crate) mod gauges_csv;
pub(crate) mod inputs;
pub(crate) mod state;
pub(crate) mod steps_csv;
