//! A time step's phases against this machine's roofs (docs/design.md §5.14): what each phase
//! computes and moves (counted), what it attains, and how close it comes to its bound.

use serde::{Deserialize, Serialize};

use super::real;

/// A phase's mean arithmetic and traffic per step, counted from the work of a run's steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseWork {
    /// The phase (`neighbour search`, `local step`, `global step`, `rest of step`).
    pub phase: String,
    /// Floating-point operations per step.
    #[serde(with = "real")]
    pub flops: f64,
    /// Bytes per step with every array the phase touches read and written once.
    #[serde(with = "real")]
    pub compulsory_bytes: f64,
    /// Bytes per step of the phase's loops, each neighbour's data counted at every visit.
    #[serde(with = "real")]
    pub gathered_bytes: f64,
}

/// What a perf case measured of its phases besides their times: their counted work, and
/// the neighbour search's candidates with the rate of a sort and a gather of the same sizes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseCounts {
    /// Per phase, the mean per step (after the warm-up steps).
    pub phases: Vec<PhaseWork>,
    /// Candidate pairs the search tested per step.
    #[serde(with = "real")]
    pub pairs_tested: f64,
    /// Pairs per second of a counting sort of the fluid's records followed by a gather of
    /// as many candidate positions as the search tests, at the case's thread count.
    #[serde(with = "real")]
    pub search_bound_pairs_per_s: f64,
}

/// One phase of a perf row against the roofs of its thread count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseRoofline {
    /// The phase.
    pub phase: String,
    /// Wall time per step (ms).
    #[serde(with = "real")]
    pub ms: f64,
    /// Attained floating-point rate (GFLOP/s).
    #[serde(with = "real")]
    pub gflops: f64,
    /// Attained compulsory traffic (GB/s).
    #[serde(with = "real")]
    pub compulsory_gbs: f64,
    /// Attained gathered traffic (GB/s).
    #[serde(with = "real")]
    pub gathered_gbs: f64,
    /// Flops per compulsory byte.
    #[serde(with = "real")]
    pub intensity: f64,
    /// The roofline's least time for the phase (ms): its flops at the FMA roof or its
    /// compulsory bytes at the triad's bandwidth, whichever is longer; for the search, its
    /// candidates at the sort-and-gather rate.
    #[serde(with = "real")]
    pub bound_ms: f64,
    /// `bound_ms / ms`: the fraction of the bound the phase reaches (1: at the roof).
    #[serde(with = "real")]
    pub fraction_of_bound: f64,
}
