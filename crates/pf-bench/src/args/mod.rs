//! The flags of every command (clap derives live here only), each turned into the plain
//! options the library takes (`From`).

pub(crate) mod bank;
pub(crate) mod compare;
pub(crate) mod convergence;
pub(crate) mod diff;
pub(crate) mod frontier;
pub(crate) mod output;
pub(crate) mod perf;
pub(crate) mod precision;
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

    pub(super) use super::output::{BoundArgs, DirArgs, OutputArgs};
    pub(super) use pf_experiments::BankOptions;
    pub(super) use pf_experiments::CompareOptions;
    pub(super) use pf_experiments::ConvergenceOptions;
    pub(super) use pf_experiments::PAPER_SOLVERS;
    pub(super) use pf_experiments::PerfOptions;
    pub(super) use pf_experiments::PrecisionOptions;
    pub(super) use pf_experiments::RunOptions;
    pub(super) use pf_experiments::SnapshotOptions;
    pub(super) use pf_experiments::SweepOptions;
    pub(super) use pf_experiments::TuneOptions;
    pub(super) use pf_experiments::ValidateOptions;
    pub(super) use pf_experiments::{
        BoundOptions, Grid, OutputOptions, Repeats, Taus, at_least_one, parse_formulation,
        parse_grid, parse_non_negative, parse_positive, parse_relaxation, parse_repeats,
        parse_seconds, parse_share, parse_stop_measure, parse_taus, parse_time_step,
    };
    pub(super) use pf_experiments::{FRONTIER_SOLVERS, FrontierOptions, default_axes};
    pub(super) use pf_experiments::{STABILITY_SOLVERS, StabilityOptions};
    pub(super) use pf_report::FrameFormat;
    pub(super) use pf_report::View;
    pub(super) use pf_scenes::format::{
        FormulationSpec, RelaxationSpec, StopMeasureSpec, TimeStepSpec,
    };
}
