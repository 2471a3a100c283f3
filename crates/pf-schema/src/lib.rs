//! pf-schema: the results schema (docs/design.md §7): every file an experiment writes and reads back,
//! as typed serde structs read and written by the same types. Nothing here runs anything.

mod case;
mod compare;
mod convergence;
mod diff;
mod figures;
mod frontier;
mod machine_peaks;
mod metadata;
mod output;
mod perf;
mod plan;
mod precision;
mod read;
mod real;
mod roofline;
mod spread;
mod stability;
mod status;
mod steps;
mod sweep;
mod validation;

/// The version written into every report, summary and plan; readers accept it and older.
pub const SCHEMA_VERSION: u32 = 1;

pub use case::{CaseSummary, FluidStart, IteratePoint, SolverInfo, TaskOutput};
pub use compare::{
    BlowUp, Bounds, CompareReport, Phase, Ranking, ReferenceConvergence, RunResult, SceneResult,
    StepSeries, Timing,
};
pub use convergence::{ConvergenceReport, Curve, FixedPoint};
pub use diff::{DiffReport, DiffRow, DiffSide, Verdict as DiffVerdict};
pub use figures::{RunFigures, mean, median};
pub use frontier::{Frontier, FrontierAxis, FrontierEdge, FrontierProbe, FrontierReport};
pub use machine_peaks::MachinePeaks;
pub use metadata::{MachineState, Metadata, distinct, peak_rss_mib};
pub use output::dir::{create_result_dir, path_safe, scratch_dir};
pub use output::error::FileError;
pub use output::files::{
    read_positions, read_text, rename_into_place, temporary_beside, write_atomic, write_csv,
    write_json, write_positions,
};
pub use output::gauges_csv::{GAUGES_CSV, GaugesCsv, read_gauges};
pub use output::inputs::{INPUTS, copy_inputs};
pub use output::state::{SavedState, read_state, read_state_scene, sha256_hex, write_state};
pub use output::steps_csv::{StepsCsv, read_steps};
pub use perf::{PerfFailure, PerfReport, PerfRow};
pub use plan::{Case, GaugeSpec, Plan, PlanOrigin, SceneOverrides, SceneSource, Stop, Task};
pub use precision::{
    AccuracyMeasure, BankReport, BankScene, BankState, Certificate, CostMeasure, CountedWork,
    EqualAccuracy, PrecisionCurve, PrecisionPoint, PrecisionReport, Problem, ProfileCurve,
    Profiles, ReachedCost, SolverGroup, Target,
};
pub use read::{ReadError, from_text, read};
pub use roofline::{PhaseCounts, PhaseRoofline, PhaseWork};
pub use spread::Spread;
pub use stability::{
    CaseInfo, StabilityBounds, StabilityReport, StabilityResult, Verdict as StabilityVerdict, find,
};
pub use status::{RunStatus, StepOutcome};
pub use steps::StepRow;
pub use sweep::{SweepBest, SweepPoint, SweepReport, TuneReport};
pub use validation::{
    GaugeError, MeasuredGauge, ObservedOrder, SolutionOrder, ValidationReport, ValidationRun,
};
