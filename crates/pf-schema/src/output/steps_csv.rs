//! `steps.csv` on disk: written row by row as a case runs (each row flushed, so a killed
//! run leaves the steps it did), read back whole by the collectors.

use std::path::Path;

use super::error::FileError;
use crate::steps::StepRow;

type Result<T> = std::result::Result<T, FileError>;

/// Writes `steps.csv` row by row.
pub struct StepsCsv {
    writer: csv::Writer<std::fs::File>,
    path: std::path::PathBuf,
}

impl StepsCsv {
    /// Creates the file (the header comes with the first row).
    pub fn create(path: &Path) -> Result<Self> {
        let writer = csv::Writer::from_path(path).map_err(FileError::csv(path, "cannot create"))?;
        Ok(Self {
            writer,
            path: path.to_path_buf(),
        })
    }

    /// Appends one step.
    pub fn push(&mut self, row: &StepRow) -> Result<()> {
        self.writer
            .serialize(row)
            .and_then(|()| Ok(self.writer.flush()?))
            .map_err(FileError::csv(&self.path, "cannot write"))
    }
}

/// Reads a `steps.csv`.
pub fn read_steps(path: &Path) -> Result<Vec<StepRow>> {
    let mut reader = csv::Reader::from_path(path).map_err(FileError::csv(path, "cannot read"))?;
    reader
        .deserialize()
        .enumerate()
        .map(|(k, row)| row.map_err(FileError::csv(path, format!("row {}", k + 1))))
        .collect()
}
