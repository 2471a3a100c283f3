//! What a case may watch besides its own outputs while it runs (`pfbench run` writes frames
//! and a GIF, a case with gauges their heights).

use pf_core::{StepRecord, Stepper};

use crate::error::Result;

/// What a case may watch besides its own outputs (`pfbench run` writes frames and a GIF).
pub(crate) trait Observer {
    /// The start state is built.
    fn built(&mut self, _stepper: &Stepper, _build_s: f64) -> Result<()> {
        Ok(())
    }

    /// A step is done.
    fn step(&mut self, _record: &StepRecord, _stepper: &Stepper) -> Result<()> {
        Ok(())
    }
}

/// Watches nothing.
pub(crate) struct NoObserver;

impl Observer for NoObserver {}
