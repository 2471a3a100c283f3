//! `steps.csv` on disk: written row by row as a case runs (each row flushed, so a killed
//! run leaves the steps it did), read back whole by the collectors.

use std::path::Path;

use anyhow::{Context, Result};

use crate::steps::StepRow;

/// Writes `steps.csv` row by row.
pub struct StepsCsv {
    writer: csv::Writer<std::fs::File>,
    path: String,
}

impl StepsCsv {
    /// Creates the file (the header comes with the first row).
    pub fn create(path: &Path) -> Result<Self> {
        let shown = path.display().to_string();
        let writer =
            csv::Writer::from_path(path).with_context(|| format!("{shown}: cannot create"))?;
        Ok(Self {
            writer,
            path: shown,
        })
    }

    /// Appends one step.
    pub fn push(&mut self, row: &StepRow) -> Result<()> {
        self.writer
            .serialize(row)
            .and_then(|()| Ok(self.writer.flush()?))
            .with_context(|| format!("{}: cannot write", self.path))
    }
}

/// Reads a `steps.csv`.
pub fn read_steps(path: &Path) -> Result<Vec<StepRow>> {
    let mut reader =
        csv::Reader::from_path(path).with_context(|| format!("{}: cannot read", path.display()))?;
    reader
        .deserialize()
        .enumerate()
        .map(|(k, row)| row.with_context(|| format!("{}: row {}", path.display(), k + 1)))
        .collect()
}
