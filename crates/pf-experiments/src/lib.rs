//! pf-experiments: pfbench's experiments as plans of independent cases (docs/design.md §1,
//! §7). Data flows one way:
//!
//! ```text
//! experiment options --Experiment::plan--> Plan { cases } (pf-schema)
//!   --execute::runner (here, a child process, another machine)--> case results (pf-schema)
//!   --Experiment::collect--> Report (pf-schema) --pf-report--> Markdown, CSV, JSON, charts
//! ```
//!
//! An experiment is one type implementing [`Experiment`], listed in [`Experiments`];
//! [`conduct`] drives every one of them the same way. `execute` runs cases and knows no
//! experiment.

pub mod commands;
pub mod conduct;
pub mod execute;
pub mod experiment;
pub mod experiments;
pub mod list;

pub use conduct::{AnyExperiment, Conducted, Env, Mode};
pub use experiment::{Context, Experiment, Planned};
pub use list::Experiments;
