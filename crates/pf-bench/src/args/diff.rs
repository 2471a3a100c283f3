//! The flags of `pfbench diff`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench diff`.
#[derive(Clone, Debug, clap::Args)]
pub(crate) struct DiffArgs {
    /// The old report: a compare directory (its table.json) or the JSON file.
    pub old: PathBuf,
    /// The new report, the same way.
    pub new: PathBuf,
    /// Exit with status 3 when a row is slower by more than this share (0.05: 5%) beyond
    /// its noise: the ratio's whole interval above 1 + share.
    #[arg(long, value_name = "SHARE", value_parser = parse_share)]
    pub fail_above: Option<f64>,
}
