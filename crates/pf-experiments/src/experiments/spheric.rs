//! SPHERIC benchmark test 2 (Kleefsman et al., J. Comput. Phys. 206 (2005) 363-393; the
//! MARIN dam break with a box): its water-height gauges and its experimental record
//! (bench-scenes/validation/, where `spheric_test2_sources.md` gives where each number
//! comes from).

use std::path::Path;

use crate::error::{Context as _, ExperimentError, Result, bail};

/// One gauge: its name, its position along the tank (m, from the wall behind the box) and
/// the record's column. The gauges lie on the tank's centre line, z = 0.5 m. The record's
/// columns are named by position because the official file's labels H1 and H3 are swapped.
pub(crate) const GAUGES: [(&str, f64, &str); 4] = [
    ("H1", 0.496, "H3file_at_x0.496_m"),
    ("H2", 0.992, "H2file_at_x0.992_m"),
    ("H3", 1.488, "H1file_at_x1.488_m"),
    ("H4", 2.638, "H4file_at_x2.638_m"),
];

/// The gauges' position across the tank (m).
pub(crate) const GAUGE_Z: f64 = 0.5;

/// The experiment's water heights: the sample times and one series per gauge of
/// [`GAUGES`], in that order.
#[derive(Clone, Debug)]
pub(crate) struct Record {
    /// Sample times (s), increasing.
    pub times: Vec<f64>,
    /// `heights[g][k]` (m).
    pub heights: Vec<Vec<f64>>,
}

/// Reads the record: the `t_s` column and the gauges' columns, by name.
pub(crate) fn read_record(path: &Path) -> Result<Record> {
    let shown = path.display();
    let mut reader = csv::Reader::from_path(path).map_err(ExperimentError::csv(
        path,
        "cannot read the experimental record",
    ))?;
    let header = reader
        .headers()
        .map_err(ExperimentError::csv(path, "no header"))?;
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("{shown}: no column `{name}`"))
    };
    let time = column("t_s")?;
    let columns: Vec<usize> = GAUGES.iter().map(|g| column(g.2)).collect::<Result<_>>()?;
    let mut record = Record {
        times: Vec::new(),
        heights: vec![Vec::new(); GAUGES.len()],
    };
    for (k, row) in reader.records().enumerate() {
        let row = row.map_err(ExperimentError::csv(path, format!("row {}", k + 2)))?;
        let value = |c: usize| -> Result<f64> {
            let text = row.get(c).unwrap_or("");
            text.parse().map_err(|source| ExperimentError::Number {
                path: path.to_path_buf(),
                row: k + 2,
                column: c + 1,
                text: text.to_string(),
                source,
            })
        };
        let t = value(time)?;
        if record.times.last().is_some_and(|&last| t <= last) {
            bail!("{shown}: row {}: the time {t} does not increase", k + 2);
        }
        record.times.push(t);
        for (g, &c) in columns.iter().enumerate() {
            record.heights[g].push(value(c)?);
        }
    }
    if record.times.is_empty() {
        bail!("{shown}: no samples");
    }
    Ok(record)
}
