//! `pfbench plot DIR`: redraws every plot of a compare, sweep-rho, convergence or stability
//! directory from its JSON report, without rerunning anything.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::de::DeserializeOwned;

use crate::charts::{compare_charts, convergence_charts, stability_charts, sweep_charts};
use crate::compare::CompareReport;
use crate::convergence::ConvergenceReport;
use crate::plot::{Chart, write_chart};
use crate::stability::StabilityReport;
use crate::sweep::SweepReport;

/// Options of `pfbench plot`.
#[derive(Clone, Debug, clap::Args)]
pub struct PlotArgs {
    /// A directory written by `compare`, `sweep-rho`, `convergence` or `stability`.
    pub dir: PathBuf,
}

fn read_report<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let inner = e.inner();
        anyhow::anyhow!(
            "{}: line {}, column {}: {} (at {})",
            path.display(),
            inner.line(),
            inner.column(),
            inner,
            e.path()
        )
    })
}

/// The charts of the report found in `dir`.
pub fn charts_in(dir: &Path) -> Result<Vec<Chart>> {
    let file = |name: &str| dir.join(name);
    if file("table.json").exists() {
        Ok(compare_charts(&read_report::<CompareReport>(&file(
            "table.json",
        ))?))
    } else if file("sweep.json").exists() {
        Ok(sweep_charts(&read_report::<SweepReport>(&file(
            "sweep.json",
        ))?))
    } else if file("convergence.json").exists() {
        Ok(convergence_charts(&read_report::<ConvergenceReport>(
            &file("convergence.json"),
        )?))
    } else if file("stability.json").exists() {
        Ok(stability_charts(&read_report::<StabilityReport>(&file(
            "stability.json",
        ))?))
    } else {
        bail!(
            "{}: no table.json, sweep.json, convergence.json or stability.json (not a compare, sweep-rho, convergence or stability directory)",
            dir.display()
        )
    }
}

/// Runs `pfbench plot`.
pub fn plot(args: &PlotArgs) -> Result<()> {
    let charts = charts_in(&args.dir)?;
    for chart in &charts {
        let [png, svg] = write_chart(&args.dir, chart)?;
        println!("wrote {} and {}", png.display(), svg.display());
    }
    Ok(())
}
