//! The states of a `Bank` case (docs/design.md §5.13): the start state of the first step at
//! or after each requested time, written to `states/` with the scene it continues, beside
//! whatever else watches the case.

use std::path::{Path, PathBuf};

use crate::error::{ExperimentError, Result};
use pf_core::{StepRecord, Stepper};

use super::observer::Observer;
use pf_schema::{BankState, SavedState, write_state};

/// The folder of a bank case's state files.
pub(crate) const STATES: &str = "states";

/// Saves the start states at the requested times, then hands each event to `inner`.
pub(crate) struct BankLog<'a> {
    inner: &'a mut dyn Observer,
    dir: PathBuf,
    scene: String,
    times: Vec<f64>,
    /// The states written, by time.
    pub(crate) states: Vec<BankState>,
}

impl<'a> BankLog<'a> {
    /// A log writing into `dir/states/` the states at `times` (ascending) of `scene` (its
    /// JSON text).
    pub(crate) fn create(
        dir: &Path,
        times: &[f64],
        scene: String,
        inner: &'a mut dyn Observer,
    ) -> Result<Self> {
        let states = dir.join(STATES);
        std::fs::create_dir_all(&states).map_err(ExperimentError::io(&states, "cannot create"))?;
        Ok(Self {
            inner,
            dir: dir.to_path_buf(),
            scene,
            times: times.to_vec(),
            states: Vec::new(),
        })
    }

    /// Saves the state if the next requested time is reached (the simulation loop's own
    /// margin: a time that is a whole number of steps does not round into one more).
    fn save_due(&mut self, stepper: &Stepper) -> Result<()> {
        while let Some(&t) = self.times.get(self.states.len()) {
            if stepper.time() < t * (1.0 - 1e-12) {
                break;
            }
            let file = format!("{STATES}/t{t:.3}.state");
            let saved = SavedState {
                scene: self.scene.clone(),
                state: stepper.start_state(),
            };
            let sha256 = write_state(&self.dir.join(&file), &saved)?;
            self.states.push(BankState {
                requested_s: t,
                time_s: stepper.time(),
                step: stepper.steps(),
                file,
                sha256,
                fluid_particles: stepper.fluid().len(),
            });
        }
        Ok(())
    }
}

impl Observer for BankLog<'_> {
    fn built(&mut self, stepper: &Stepper, build_s: f64) -> Result<()> {
        self.save_due(stepper)?;
        self.inner.built(stepper, build_s)
    }

    fn step(&mut self, record: &StepRecord, stepper: &Stepper) -> Result<()> {
        self.save_due(stepper)?;
        self.inner.step(record, stepper)
    }
}
