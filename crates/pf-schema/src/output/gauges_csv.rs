//! `gauges.csv` on disk: the simulated time and one water height per gauge (m), a row at
//! the start and after every step, each row flushed as the case runs; read back whole by
//! the validation's collector.

use std::path::Path;

use super::error::FileError;

type Result<T> = std::result::Result<T, FileError>;

/// The file a case with gauges writes.
pub const GAUGES_CSV: &str = "gauges.csv";

/// Writes `gauges.csv` row by row.
pub struct GaugesCsv {
    writer: csv::Writer<std::fs::File>,
    path: std::path::PathBuf,
}

impl GaugesCsv {
    /// Creates the file with its header: `time_s` and the gauges' names.
    pub fn create(path: &Path, names: &[String]) -> Result<Self> {
        let mut writer =
            csv::Writer::from_path(path).map_err(FileError::csv(path, "cannot create"))?;
        let header = std::iter::once("time_s").chain(names.iter().map(String::as_str));
        writer
            .write_record(header)
            .map_err(FileError::csv(path, "cannot write"))?;
        Ok(Self {
            writer,
            path: path.to_path_buf(),
        })
    }

    /// Appends the heights at simulated time `t`.
    pub fn push(&mut self, t: f64, heights: &[f64]) -> Result<()> {
        let row = std::iter::once(t).chain(heights.iter().copied());
        self.writer
            .write_record(row.map(|v| v.to_string()))
            .and_then(|()| Ok(self.writer.flush()?))
            .map_err(FileError::csv(&self.path, "cannot write"))
    }
}

/// A `gauges.csv` read back: the gauge names and, per row, the time and the heights.
#[derive(Clone, Debug, PartialEq)]
pub struct GaugeSeries {
    /// The gauges, in column order.
    pub names: Vec<String>,
    /// Simulated times (s), increasing.
    pub times: Vec<f64>,
    /// `heights[g][k]`: gauge g at `times[k]` (m).
    pub heights: Vec<Vec<f64>>,
}

/// Reads a `gauges.csv`.
pub fn read_gauges(path: &Path) -> Result<GaugeSeries> {
    let mut reader = csv::Reader::from_path(path).map_err(FileError::csv(path, "cannot read"))?;
    let header = reader
        .headers()
        .map_err(FileError::csv(path, "cannot read the header"))?;
    if header.get(0) != Some("time_s") {
        return Err(FileError::invalid(path, "the first column must be time_s"));
    }
    let names: Vec<String> = header.iter().skip(1).map(str::to_string).collect();
    let mut series = GaugeSeries {
        heights: vec![Vec::new(); names.len()],
        names,
        times: Vec::new(),
    };
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(FileError::csv(path, format!("row {}", k + 1)))?;
        let values: Vec<f64> = record
            .iter()
            .map(|v| v.parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|source| FileError::Number {
                path: path.to_path_buf(),
                row: k + 1,
                source,
            })?;
        if values.len() != series.names.len() + 1 {
            let why = format!(
                "row {}: {} values, expected {}",
                k + 1,
                values.len(),
                series.names.len() + 1
            );
            return Err(FileError::invalid(path, why));
        }
        series.times.push(values[0]);
        for (g, h) in values[1..].iter().enumerate() {
            series.heights[g].push(*h);
        }
    }
    Ok(series)
}
