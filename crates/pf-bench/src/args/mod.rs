//! The flags of every command (clap derives live here only), each turned into the plain
//! options the library takes (`From`).

pub(crate) mod compare;
pub(crate) mod convergence;
pub(crate) mod diff;
pub(crate) mod output;
pub(crate) mod perf;
pub(crate) mod single_run;
pub(crate) mod snapshot;
pub(crate) mod stability;
pub(crate) mod sweep_rho;
pub(crate) mod tune_rho;
pub(crate) mod validate;
pub(crate) mod work;

/// What the flag definitions use: the library's parsers, defaults and option types.
mod prelude {
    pub(super) use std::path::PathBuf;

    pub(super) use super::output::{BoundArgs, OutputArgs};
    pub(super) use pf_experiments::experiments::compare::CompareOptions;
    pub(super) use pf_experiments::experiments::convergence::ConvergenceOptions;
    pub(super) use pf_experiments::experiments::defaults::PAPER_SOLVERS;
    pub(super) use pf_experiments::experiments::options::*;
    pub(super) use pf_experiments::experiments::perf::PerfOptions;
    pub(super) use pf_experiments::experiments::single_run::RunOptions;
    pub(super) use pf_experiments::experiments::snapshot::SnapshotOptions;
    pub(super) use pf_experiments::experiments::stability::{STABILITY_SOLVERS, StabilityOptions};
    pub(super) use pf_experiments::experiments::sweep_rho::SweepOptions;
    pub(super) use pf_experiments::experiments::tune_rho::TuneOptions;
    pub(super) use pf_experiments::experiments::validate::ValidateOptions;
    pub(super) use pf_report::media::frames::FrameFormat;
    pub(super) use pf_report::media::picture::View;
    pub(super) use pf_scenes::format::{
        FormulationSpec, RelaxationSpec, StopMeasureSpec, TimeStepSpec,
    };
}
