//! A solver spec turned into a solver and the [`SolverInfo`] the reports keep: every
//! parameter resolved from the registry (docs/design.md §3).

use pf_core::Solver;
use pf_solvers::Registry;

use crate::error::{Context as _, Result};
use pf_schema::SolverInfo;

/// Parses and builds `spec` from `registry`, keeping its resolved parameters for the
/// reports.
pub(crate) fn build_solver(registry: &Registry, spec: &str) -> Result<(SolverInfo, Solver)> {
    let resolved = registry.resolve(spec).context("--solver")?;
    let solver = registry.build(spec).context("--solver")?;
    let params = |p: &pf_solvers::spec::Part| {
        p.values
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect()
    };
    let info = SolverInfo {
        spec: solver.spec().to_string(),
        backend: resolved.backend.entry.name.to_string(),
        backend_params: params(&resolved.backend),
        accelerator: resolved
            .accelerator
            .as_ref()
            .map(|a| a.entry.name.to_string()),
        accelerator_params: resolved
            .accelerator
            .as_ref()
            .map(params)
            .unwrap_or_default(),
        bytes_per_particle: solver.bytes_per_unknown(),
    };
    Ok((info, solver))
}

/// Checks that every spec builds from `registry`, naming the option in the error.
pub(crate) fn check_specs<'a>(
    registry: &Registry,
    option: &str,
    specs: impl IntoIterator<Item = &'a String>,
) -> Result<()> {
    for spec in specs {
        build_solver(registry, spec).with_context(|| format!("{option} '{spec}'"))?;
    }
    Ok(())
}
