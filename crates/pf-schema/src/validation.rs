//! `validate.json`: the simulated water heights of SPHERIC test 2 against the experiment's,
//! per (particle radius, solver) and gauge, and the resolution study (docs/design.md §5.10).

use serde::{Deserialize, Serialize};

use super::figures::RunFigures;
use super::metadata::Metadata;
use super::real;
use super::status::RunStatus;

/// A gauge as the experiment saw it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeasuredGauge {
    /// Name (H1-H4).
    pub name: String,
    /// Position along the tank (m).
    #[serde(with = "real")]
    pub x: f64,
    /// Position across the tank (m).
    #[serde(with = "real")]
    pub z: f64,
    /// The first wave's arrival in the record (s).
    #[serde(with = "real::option")]
    pub arrival_s: Option<f64>,
    /// The record's highest reading over the compared time (m).
    #[serde(with = "real")]
    pub peak_m: f64,
    /// The record's heights at the report's `sample_times` (m).
    #[serde(with = "real::vec")]
    pub heights: Vec<f64>,
}

/// One gauge of one run against the record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaugeError {
    /// The gauge's name.
    pub gauge: String,
    /// RMS of simulated minus measured height over the record's samples the run covers (m).
    #[serde(with = "real")]
    pub rms_m: f64,
    /// `rms_m` over the record's peak at this gauge.
    #[serde(with = "real")]
    pub rms_of_peak: f64,
    /// The simulated first wave's arrival (s).
    #[serde(with = "real::option")]
    pub arrival_s: Option<f64>,
    /// Simulated minus measured arrival (s).
    #[serde(with = "real::option")]
    pub arrival_error_s: Option<f64>,
    /// The simulated heights at the report's `sample_times` (m; NaN past the run's end).
    #[serde(with = "real::vec")]
    pub heights: Vec<f64>,
}

/// One run: a solver at a particle radius.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidationRun {
    /// The case id.
    pub case: String,
    /// The solver spec.
    pub solver: String,
    /// The particle radius (m).
    #[serde(with = "real")]
    pub particle_radius: f64,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// How the run ended.
    pub status: RunStatus,
    /// Why it ended early, if it did.
    pub message: Option<String>,
    /// The simulated time reached (s).
    #[serde(with = "real")]
    pub simulated_s: f64,
    /// The run's figures (timing, iterations, density error, escapes).
    pub figures: RunFigures,
    /// Per gauge, in the report's gauge order.
    pub gauges: Vec<GaugeError>,
}

/// The observed order of a solver's height error at a gauge over the radii.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObservedOrder {
    /// The solver spec.
    pub solver: String,
    /// The gauge's name.
    pub gauge: String,
    /// The slope of log RMS error against log radius (none with fewer than two radii).
    #[serde(with = "real::option")]
    pub order: Option<f64>,
}

/// A solver's solutions at three successive radii against each other at one gauge: how fast
/// they approach their limit and where that limit lies (docs/design.md eq. 5.10a, 5.10b).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolutionOrder {
    /// The solver spec.
    pub solver: String,
    /// The gauge's name.
    pub gauge: String,
    /// The three radii, coarsest first (m).
    #[serde(with = "real::vec")]
    pub radii: Vec<f64>,
    /// The RMS differences of the heights at the first and second radius, and at the second
    /// and third, over the compared time (m).
    #[serde(with = "real::vec")]
    pub differences_m: Vec<f64>,
    /// The order `p` of `h_r = h + C r^p` the two differences give; none unless they shrink.
    #[serde(with = "real::option")]
    pub order: Option<f64>,
    /// The heights extrapolated to radius 0 from the two finer radii at that order, at the
    /// report's `sample_times` (m; empty without an order).
    #[serde(with = "real::vec")]
    pub extrapolated: Vec<f64>,
    /// The extrapolated heights' RMS difference from the record (m).
    #[serde(with = "real::option")]
    pub extrapolated_rms_m: Option<f64>,
}

/// `validate.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ValidationReport {
    /// The schema version.
    pub schema_version: u32,
    /// Where and how.
    pub metadata: Metadata,
    /// The scene file.
    pub scene: String,
    /// The experimental record's file.
    pub record: String,
    /// The compared time, from the gate's release (s).
    #[serde(with = "real")]
    pub duration_s: f64,
    /// The rise that marks an arrival (m).
    #[serde(with = "real")]
    pub arrival_rise_m: f64,
    /// The times of the height series (s): every 0.01 s of the compared time.
    #[serde(with = "real::vec")]
    pub sample_times: Vec<f64>,
    /// The gauges, with the record's arrival and peak.
    pub gauges: Vec<MeasuredGauge>,
    /// The runs, radius by radius.
    pub runs: Vec<ValidationRun>,
    /// The resolution study: per solver and gauge (empty with one radius).
    pub orders: Vec<ObservedOrder>,
    /// The solutions against each other: per solver, gauge and three successive radii
    /// (empty with fewer than three radii).
    #[serde(default)]
    pub richardson: Vec<SolutionOrder>,
}
