//! The flags of `pfbench single-run`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench run`.
#[derive(Clone, Debug, clap::Args)]
pub struct RunArgs {
    /// Scene file (JSON); without it, the built-in small dam break (about 5,000 particles).
    pub scene: Option<PathBuf>,
    /// Solver spec (see `pfbench solvers`); default: the scene's `solver`, else `diagonal`
    /// (selection) or `cg:precond=jacobi` (centered).
    #[arg(long)]
    pub solver: Option<String>,
    /// Override the scene's formulation (`selection` or `centered`).
    #[arg(long, value_parser = parse_formulation)]
    pub formulation: Option<FormulationSpec>,
    /// What the outer stop rule measures: `increment` (the paper's) or `residual` (the plain
    /// map's fixed-point residual; the same bound for every accelerator).
    #[arg(long, value_parser = parse_stop_measure)]
    pub stop_on: Option<StopMeasureSpec>,
    /// The correction and speed-gain bounds (off by default, the paper's method).
    #[command(flatten)]
    pub bounds: BoundArgs,
    /// Number of time steps; default: the scene's `steps`.
    #[arg(long, value_parser = at_least_one)]
    pub steps: Option<usize>,
    /// Exactly this many outer local/global passes per step, bypassing the scene's stop rule
    /// (tau = 0, K_max = PASSES), for a fixed cost per step; recorded in summary.json.
    #[arg(long, value_parser = at_least_one)]
    pub passes: Option<usize>,
    /// Steps left out of the timing figures (they stay in steps.csv).
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Write a frame of the fluid every this many steps (and the boundary once) to DIR/frames/.
    #[arg(long, value_parser = at_least_one, value_name = "EVERY")]
    pub frames: Option<usize>,
    /// File format of the frames.
    #[arg(long, value_enum, default_value_t = FormatArg::Vtk)]
    pub format: FormatArg,
    /// Write an animated GIF of the run (front view) to DIR/run.gif.
    #[arg(long)]
    pub gif: bool,
    /// Threads, output directory, --force, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<RunArgs> for RunOptions {
    fn from(a: RunArgs) -> Self {
        Self {
            scene: a.scene,
            solver: a.solver,
            formulation: a.formulation,
            stop_on: a.stop_on,
            bounds: a.bounds.into(),
            steps: a.steps,
            passes: a.passes,
            warmup: a.warmup,
            frames: a.frames,
            format: a.format.into(),
            gif: a.gif,
            output: a.output.into(),
        }
    }
}

/// The file format of frames, as `--format` spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// Legacy VTK, binary (ParaView).
    Vtk,
    /// PLY, binary little-endian (Blender, ParaView).
    Ply,
}

impl From<FormatArg> for FrameFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Vtk => FrameFormat::Vtk,
            FormatArg::Ply => FrameFormat::Ply,
        }
    }
}
