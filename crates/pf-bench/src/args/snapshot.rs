//! The flags of `pfbench snapshot`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench snapshot`.
#[derive(Clone, Debug, clap::Args)]
pub struct SnapshotArgs {
    /// A scene file (its initial state) or a run directory written with `--frames`.
    pub source: PathBuf,
    /// For a run directory: the step of the frame (default: the last frame).
    #[arg(long)]
    pub frame: Option<usize>,
    /// The direction of view.
    #[arg(long, value_enum, default_value_t = ViewArg::Iso)]
    pub view: ViewArg,
    /// The PNG to write; default: next to the run's frames, or under results/runs/.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl From<SnapshotArgs> for SnapshotOptions {
    fn from(a: SnapshotArgs) -> Self {
        Self {
            source: a.source,
            frame: a.frame,
            view: a.view.into(),
            out: a.out,
        }
    }
}

/// The direction of view, as `--view` spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewArg {
    /// Looking along -z: x to the right, y up.
    Front,
    /// Looking down along -y: x to the right, -z up.
    Top,
    /// Isometric: turned 35 degrees about y, tilted 30 degrees down.
    Iso,
}

impl From<ViewArg> for View {
    fn from(v: ViewArg) -> Self {
        match v {
            ViewArg::Front => View::Front,
            ViewArg::Top => View::Top,
            ViewArg::Iso => View::Iso,
        }
    }
}
