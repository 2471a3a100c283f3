//! The spread of a figure over repeated trials (docs/design.md §5): the values, their
//! median, min and max, and a bootstrap 95% interval of the median.

use serde::{Deserialize, Serialize};

use super::real;

/// A figure over repeated trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// One value per trial, in trial order.
    #[serde(with = "real::vec")]
    pub values: Vec<f64>,
    /// Their median.
    #[serde(with = "real")]
    pub median: f64,
    /// Their smallest.
    #[serde(with = "real")]
    pub min: f64,
    /// Their largest.
    #[serde(with = "real")]
    pub max: f64,
    /// Lower end of the bootstrap 95% interval of the median.
    #[serde(with = "real")]
    pub ci_low: f64,
    /// Upper end of the bootstrap 95% interval of the median.
    #[serde(with = "real")]
    pub ci_high: f64,
}

impl Spread {
    /// Whether the two bootstrap intervals overlap (ties cannot be told apart).
    pub fn overlaps(&self, other: &Spread) -> bool {
        self.ci_low <= other.ci_high && other.ci_low <= self.ci_high
    }
}
