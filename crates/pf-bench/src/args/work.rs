//! The flags of `pfbench work`.

use std::path::PathBuf;

use pf_experiments::parse_shard;

/// Options of `pfbench work`.
#[derive(clap::Args)]
pub(crate) struct WorkArgs {
    /// The experiment directory (written by `pfbench plan`, or by any experiment).
    pub dir: PathBuf,
    /// Run this case alone, in this process.
    #[arg(long, conflicts_with_all = ["shard", "array"])]
    pub case: Option<String>,
    /// Run shard K of N: the groups whose index is K-1 modulo N.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with = "array")]
    pub shard: Option<(usize, usize)>,
    /// Run the group given by SLURM_ARRAY_TASK_ID (one array task per group).
    #[arg(long)]
    pub array: bool,
    /// List the selected cases that are not complete before running them.
    #[arg(long)]
    pub missing: bool,
    /// Print the plan's groups (index, threads, cases complete, cases, ids) and run nothing.
    #[arg(long, conflicts_with_all = ["case", "shard", "array", "missing"])]
    pub groups: bool,
    /// Run even when this binary is not the build that wrote the plan.
    #[arg(long)]
    pub any_build: bool,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
}
