//! The one spelling of every status in the reports: how a run ended, how a step ended.
//! Each enum's serde name and its `name()` are the same word (a test checks it).

use serde::{Deserialize, Serialize};

/// How a run (a case) ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// Every step was done.
    Completed,
    /// A value became NaN or infinite, or the outer iteration blew up; the run stopped there.
    Diverged,
    /// The solver failed, or the case could not run; the run stopped.
    Failed,
    /// Ctrl-C (SIGINT) stopped the run after the steps done.
    Interrupted,
}

impl RunStatus {
    /// The word in reports.
    pub fn name(self) -> &'static str {
        match self {
            RunStatus::Completed => "completed",
            RunStatus::Diverged => "diverged",
            RunStatus::Failed => "failed",
            RunStatus::Interrupted => "interrupted",
        }
    }
}

/// How a time step ended (pf-core's [`pf_core::StepStatus`], as reports spell it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StepOutcome {
    /// The stop rule was met.
    #[default]
    Converged,
    /// `K_max` outer iterations were done without meeting the stop rule.
    MaxIterations,
    /// A position became NaN or infinite.
    NonFinite,
    /// The outer iteration blew up.
    Diverged,
    /// The study watching the step ended its iterations (it had what it measures).
    Stopped,
}

impl StepOutcome {
    /// The word in reports.
    pub fn name(self) -> &'static str {
        match self {
            StepOutcome::Converged => "converged",
            StepOutcome::MaxIterations => "max_iterations",
            StepOutcome::NonFinite => "non_finite",
            StepOutcome::Diverged => "diverged",
            StepOutcome::Stopped => "stopped",
        }
    }
}

impl From<pf_core::StepStatus> for StepOutcome {
    fn from(s: pf_core::StepStatus) -> Self {
        match s {
            pf_core::StepStatus::Converged => StepOutcome::Converged,
            pf_core::StepStatus::MaxIterations => StepOutcome::MaxIterations,
            pf_core::StepStatus::NonFinite => StepOutcome::NonFinite,
            pf_core::StepStatus::Diverged => StepOutcome::Diverged,
            pf_core::StepStatus::Stopped => StepOutcome::Stopped,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn json(v: impl Serialize) -> String {
        serde_json::to_string(&v).unwrap()
    }

    #[test]
    fn serde_names_are_the_report_names() {
        for s in [
            RunStatus::Completed,
            RunStatus::Diverged,
            RunStatus::Failed,
            RunStatus::Interrupted,
        ] {
            assert_eq!(json(s), format!("\"{}\"", s.name()));
        }
        for s in [
            StepOutcome::Converged,
            StepOutcome::MaxIterations,
            StepOutcome::NonFinite,
            StepOutcome::Diverged,
        ] {
            assert_eq!(json(s), format!("\"{}\"", s.name()));
        }
    }
}
